//! The experiment loop (the paper's algorithm 1): trials in each medium in
//! turn, each an experiment chosen from the hypothesis, run through a
//! backend, labelled from the cube's final perceived pose, and learned from.
//!
//! A trial:
//! 1. The scene is the demonstration's, with the cube at the trial's place
//!    and only the tools offered this trial (`offer` of the pool, drawn
//!    with the trial's seed) left on the table.
//! 2. The tool is chosen by structural similarity ([`crate::select`]):
//!    the best of those the constraint solver can place in the state the
//!    robot sees before it acts ([`choose_tool`]).
//! 3. The planner plans the task's problem with only that tool on the
//!    table (`pick_up` → `position_tool` → `pull`); the executive runs the
//!    plan through a fresh backend, solving the `solve` pose from hg's
//!    spatial literals, then hs's in a seeded shuffle (algorithm 3).
//! 4. In simulation the trial is repeated (`repeats`) with fresh seeds
//!    (noise, the solver's shuffle) in parallel; each repeat is labelled
//!    by the scenario's success test ([`crate::scenario::Scenario::judge`]:
//!    the cube ended out of the tube), as perception sees it; the
//!    trial is positive when at least half the repeats succeeded, negative
//!    when none did, and no example between (see [`Labels`]; the
//!    majority's label is the other choice); its success rate is recorded
//!    (the paper's "negative (100%)"). The real medium runs once.
//! 5. The example is the concept's atom in the state the pose was solved
//!    in, with the tool's parts where the solver put them (the intended
//!    placement: what the experiment tested). A positive generalises hs by
//!    LGG; hg is then the negative-based reduction of hs against every
//!    negative so far (so hg stays more general than hs and excludes every
//!    negative it can). A negative that hg still covers is one the learner
//!    cannot explain: it is marked on its example with the reason
//!    ([`Why`]: usually that hs covers it too, so no literal true of every
//!    positive separates it from them), and the trial that left it so says
//!    it ([`TrialRecord::unexplained`]).
//! 6. After a success the cube moves to another place ([`Places`]: by
//!    default where no positive has been seen yet, the nearest such, so
//!    that the next trial tests one generalisation; or drawn with the
//!    trial's seed, as in the paper), after a failure it stays. A medium ends after
//!    `consecutive` successes in a row, or after `trials` trials (with
//!    [`Experiments::Fit`], a trial in which no offered tool fits tested
//!    nothing and does not end a run of successes).
//!
//! The run is a [`Learner`]: [`Learner::new`] sets it up from
//! [`LearnOptions`] (or refuses a resume made otherwise), and each
//! [`Learner::step`] runs one trial and learns from it, so a caller can
//! drive it a trial at a time; [`learn`] drives it to the end.
//!
//! Everything random is drawn from the run's seed and the trial's number,
//! never from a running stream, so a run killed after any trial resumes
//! from its [`Checkpoint`] to the same end: a resumed run replays the
//! recorded trials' outcomes (no physics) and goes on live.

mod policy;
mod trial;

pub use policy::{Experiments, Labels, Places, Policy, label_of, next_place, tally};
pub use trial::{
    MOVED, Repeat, Stop, TrialOutcome, attempt, choose_tool, choose_turned, execute_options,
    placeable, read_stop, unseen_yaws,
};

use crate::scenario::{Scenario, ScenarioError};
use crate::{Background, LearnError, clause, ebl, lgg, reduce};
use faber_compiler::diff::ClauseDiff;
use faber_ir::ir::{
    Clause, Domain, Example, Extent, Hypothesis, Label, Medium, State, Symbol, Term,
};
use faber_solve::rng::{SplitMix64, shuffle};
use serde::{Deserialize, Serialize};

pub use faber_world::Worlds;

/// One trial, for the table, the log and the output file.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialRecord {
    /// Trial number (the demonstration is trial 1).
    pub trial: u32,
    /// The medium.
    pub medium: Medium,
    /// The medium's world's name.
    pub world: String,
    /// The cube's place.
    pub place: String,
    /// The tools offered.
    pub offered: Vec<String>,
    /// What the physics gave.
    pub outcome: TrialOutcome,
    /// The label, when the trial made an example.
    pub label: Option<Label>,
    /// Successes over repeats.
    pub success: f64,
    /// hs literals removed and added, as text.
    pub hs_change: Vec<String>,
    /// hg literals removed and added, as text.
    pub hg_change: Vec<String>,
    /// The negatives this trial left unexplained (covered by hg although
    /// they were excluded before, or this trial's own negative when hg
    /// cannot exclude it), in trial order; empty in records written
    /// before this was recorded.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub unexplained: Vec<NotExcluded>,
    /// The literals of hs and of hg after the trial: how far apart the
    /// version space's boundaries stand (a study's learning curve); 0 in
    /// records written before this was recorded.
    #[serde(default)]
    pub hs_literals: usize,
    /// See `hs_literals`.
    #[serde(default)]
    pub hg_literals: usize,
    /// How hs changed, as `faber diff` compares clauses (literals paired
    /// modulo renaming: `right` generalised to `Side` in three literals,
    /// rather than three removed and three added); the clauses' own texts
    /// left out. None when hs did not change, and in records written
    /// before this was recorded (`hs_change` says it then).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hs_diff: Option<ClauseDiff>,
    /// See `hs_diff`.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub hg_diff: Option<ClauseDiff>,
}

/// A negative example that hg covers: the learner cannot explain it.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub struct NotExcluded {
    /// The negative's trial.
    pub trial: u32,
    /// Why it is not excluded.
    pub why: Why,
}

/// Why a negative example is not excluded by hg.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Why {
    /// hs covers it too: every literal true of all the positives is true
    /// of it, so no literal of the language separates it from them (the
    /// trial failed for a reason the language does not describe).
    Inseparable,
    /// hs excludes it but no reduction of hg does.
    Unreduced,
}

impl Why {
    /// The reason in words, of one example (`it`) or of several (`them`).
    pub fn text(self, several: bool) -> String {
        let it = if several { "them" } else { "it" };
        match self {
            Why::Inseparable => {
                format!("no literal separates {it} from the positives (covered by hs and hg)")
            }
            Why::Unreduced => format!("no reduction of hg excludes {it} (covered by hg only)"),
        }
    }
}

/// Where a run stands after a trial: enough to resume it.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Checkpoint {
    /// The run's seed.
    pub seed: u64,
    /// How the run chose experiments and labelled trials; a checkpoint
    /// written before this was recorded reads as [`Policy::legacy`].
    #[serde(default = "Policy::legacy")]
    pub policy: Policy,
    /// Every trial so far.
    pub trials: Vec<TrialRecord>,
    /// What the run learns from (a digest of the compiled domain, and of
    /// the `--from` hypothesis), when its caller recorded it: a resume
    /// from another is refused. A checkpoint written before this was
    /// recorded has none, and is not checked.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub provenance: Option<Provenance>,
}

/// What a learning run learns from, as digests (see
/// [`Checkpoint::provenance`]).
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Provenance {
    /// A digest of the compiled domain.
    pub domain: String,
    /// A digest of the hypothesis the run started from (`--from`), if any.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub from: Option<String>,
}

/// FNV-1a over `bytes`, as 16 hex digits: a digest stable across runs and
/// machines (for [`Provenance`]).
pub fn digest(bytes: &[u8]) -> String {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for b in bytes {
        h ^= u64::from(*b);
        h = h.wrapping_mul(0x0100_0000_01b3);
    }
    format!("{h:016x}")
}

/// What a run came to.
#[derive(Debug, Clone)]
pub struct Learned {
    /// The final hypothesis.
    pub hypothesis: Hypothesis,
    /// The symbols its clauses are written in (the domain's, with the
    /// learner's variable names appended).
    pub symbols: faber_ir::ir::Interner,
    /// Every trial.
    pub trials: Vec<TrialRecord>,
    /// Per medium: trials run and whether it ended by `consecutive` successes.
    pub media: Vec<(Medium, u32, bool)>,
    /// The hypothesis as each medium ended, in the media's order (the
    /// last is `hypothesis`): what learning in simulation alone gave,
    /// before the second medium refined it.
    pub after_media: Vec<Hypothesis>,
}

/// Why a run cannot start.
#[derive(Debug, Clone, PartialEq)]
pub enum RunError {
    /// From the version-space core.
    Learn(LearnError),
    /// The task's problem, scene or places are missing.
    Scenario(ScenarioError),
    /// A resume that does not match the run asked for.
    Resume(String),
    /// A world that cannot act (not reset, no robot): a setup fault, not
    /// an outcome to learn from.
    World(faber_world::WorldError),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Learn(e) => write!(f, "{e}"),
            RunError::Scenario(e) => write!(f, "{e}"),
            RunError::Resume(m) => write!(f, "{m}"),
            RunError::World(e) => write!(f, "{e}"),
        }
    }
}

impl std::error::Error for RunError {}

/// Events for a progress display.
#[derive(Debug, Clone)]
pub enum Event<'a> {
    /// A trial starts.
    Trial {
        /// Its number.
        trial: u32,
        /// Its medium's world.
        world: &'a str,
    },
    /// A trial ended.
    Done(&'a TrialRecord),
}

/// A seeded draw for trial `a`'s purpose `b` under the run's `seed`: every
/// random choice of a run is drawn from these, never from a running stream.
pub(crate) fn mix(seed: u64, a: u64, b: u64) -> u64 {
    let mut r = SplitMix64::new(
        seed ^ a.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ b.wrapping_mul(0xc2b2_ae3d_27d4_eb4f),
    );
    r.next_u64()
}

/// How a learning run is set up (its task is its [`Scenario`]'s).
#[derive(Debug, Clone, Copy, Default)]
pub struct LearnOptions<'a> {
    /// The run's seed (default: the task's `seed`, else 0).
    pub seed: Option<u64>,
    /// A hypothesis learned before to start from (cumulative learning):
    /// its hg, hs and examples are where the run starts, in place of the
    /// demonstration's initial hypothesis, and its negatives count for hg.
    /// A hypothesis that is right is only confirmed; one the scene proves
    /// wrong is refined. Its symbols must be the domain's.
    pub start: Option<&'a Hypothesis>,
    /// A checkpoint to go on from: its trials are replayed, not rerun.
    pub resume: Option<&'a Checkpoint>,
    /// How experiments are chosen and trials labelled.
    pub policy: Policy,
    /// What the run learns from, recorded in every checkpoint and checked
    /// against a resumed one's.
    pub provenance: Option<&'a Provenance>,
}

/// A learning run's fixed parts.
pub(crate) struct Setup {
    pub(crate) scenario: Scenario,
    pub(crate) seed: u64,
}

impl Setup {
    /// The trial's tools on offer, in the scene's order.
    fn offered(&self, trial: u32) -> Vec<Symbol> {
        let mut rng = SplitMix64::new(mix(self.seed, u64::from(trial), 1));
        let all = self.scenario.pool();
        let mut pool = all.to_vec();
        shuffle(&mut pool, &mut rng);
        pool.truncate(self.scenario.offer());
        all.iter().copied().filter(|t| pool.contains(t)).collect()
    }
}

/// Where the run stands within the medium it is in.
#[derive(Debug, Clone, Copy, Default)]
struct InMedium {
    /// The medium's index in the task's media.
    index: usize,
    /// Successes in a row.
    consecutive: u32,
    /// Trials run in it.
    run: u32,
    /// Failures since the cube last moved: which guess the experiment
    /// makes (see [`crate::experiment`]).
    failures: usize,
}

/// A learning run in progress (the paper's algorithm 1, a trial a
/// [`Learner::step`]).
pub struct Learner {
    setup: Setup,
    bg: Background,
    policy: Policy,
    hyp: Hypothesis,
    negatives: Vec<Example>,
    /// The cube's place, and whether a positive was seen at each.
    place: usize,
    seen: Vec<bool>,
    /// The last trial's number.
    trial: u32,
    replay: Vec<TrialRecord>,
    records: Vec<TrialRecord>,
    media: Vec<(Medium, u32, bool)>,
    after_media: Vec<Hypothesis>,
    now: InMedium,
    provenance: Option<Provenance>,
}

impl Learner {
    /// Sets up the learning task of `scenario` (one made by
    /// [`Scenario::of_task`]): the initial hypothesis (the
    /// demonstration's, or `options.start`), and the cube at the place
    /// nearest the demonstration's. A resume made with another seed or
    /// policy is refused here, before any world is built.
    pub fn new(scenario: Scenario, options: &LearnOptions) -> Result<Learner, RunError> {
        let t = scenario
            .task()
            .ok_or(RunError::Scenario(ScenarioError::None("learning task")))?
            .clone();
        scenario.judgeable().map_err(RunError::Scenario)?;
        let domain = scenario.domain();
        let mut bg = Background::new(domain).map_err(RunError::Learn)?;
        let initial = ebl::initial_for_task(&mut bg, &t).map_err(RunError::Learn)?;
        let hyp = match options.start {
            Some(h) => Hypothesis {
                examples: if h.examples.is_empty() {
                    initial.examples.clone()
                } else {
                    h.examples.clone()
                },
                ..h.clone()
            },
            None => initial,
        };
        let seed = options.seed.or(t.seed).unwrap_or(0);
        if let Some(c) = options.resume {
            check_resume(c, seed, options.policy, options.provenance)?;
        }
        let demo = domain.demos.iter().find(|d| d.name == t.demo);
        let place = demo.map_or(0, |d| scenario.nearest_place(&d.state));
        // Where positives have been seen: the demonstration's place and the
        // places of the positives of a hypothesis learned before.
        let mut seen: Vec<bool> = scenario
            .places()
            .iter()
            .map(|p| {
                hyp.examples
                    .iter()
                    .any(|e| e.label == Label::Positive && e.place == Some(p.name))
            })
            .collect();
        if let Some(s) = seen.get_mut(place) {
            *s = true;
        }
        let negatives = hyp
            .examples
            .iter()
            .filter(|e| e.label == Label::Negative)
            .cloned()
            .collect();
        let trial = hyp.examples.iter().map(|e| e.trial).max().unwrap_or(1);
        Ok(Learner {
            setup: Setup { scenario, seed },
            bg,
            policy: options.policy,
            hyp,
            negatives,
            place,
            seen,
            trial,
            replay: options.resume.map(|c| c.trials.clone()).unwrap_or_default(),
            records: vec![],
            media: vec![],
            after_media: vec![],
            now: InMedium::default(),
            provenance: options.provenance.cloned(),
        })
    }

    /// The next trial's number and medium, or None when the run is over
    /// (every medium ended by its run of successes or its trial budget).
    pub fn next_trial(&mut self) -> Option<(u32, Medium)> {
        loop {
            let t = self.setup.scenario.task()?;
            let medium = *t.media.get(self.now.index)?;
            if self.now.consecutive < t.consecutive && self.now.run < t.trials {
                return Some((self.trial + 1, medium));
            }
            self.close_medium();
        }
    }

    /// Records the medium the run is in as ended where it stands (its
    /// trials, and whether its run of successes was reached) and moves to
    /// the next.
    fn close_medium(&mut self) {
        let Some(t) = self.setup.scenario.task() else {
            return;
        };
        if let Some(&medium) = t.media.get(self.now.index) {
            let done = self.now.consecutive >= t.consecutive;
            self.media.push((medium, self.now.run, done));
            self.after_media.push(self.hyp.clone());
        }
        self.now = InMedium {
            index: self.now.index + 1,
            ..InMedium::default()
        };
    }

    /// Runs the next trial in `worlds` (replayed from the checkpoint
    /// resumed, when it holds it) and learns from it: its record, or None
    /// when the run is over.
    pub fn step(&mut self, worlds: &dyn Worlds) -> Result<Option<&TrialRecord>, RunError> {
        let Some((trial, medium)) = self.next_trial() else {
            return Ok(None);
        };
        self.now.run += 1;
        self.trial = trial;
        let offered = self.setup.offered(trial);
        let scene = self.setup.scenario.trial_scene(self.place, &offered);
        let recorded = self.replay.iter().find(|r| r.trial == trial).cloned();
        let outcome = match &recorded {
            Some(r) => {
                let d = self.bg.domain();
                let names: Vec<&str> = offered.iter().map(|o| d.name(*o)).collect();
                check_recorded(d, r, &names)?;
                r.outcome.clone()
            }
            None => {
                let t = trial::Trial {
                    trial,
                    medium,
                    scene: &scene,
                    offered: &offered,
                    guess: self.policy.carries().then_some(self.now.failures),
                    fit: self.policy.experiments == Experiments::Fit,
                };
                trial::physics(&self.setup, &mut self.bg, &self.hyp, worlds, t)?
            }
        };
        let record = self.learn_from(trial, medium, worlds.name(medium), offered, outcome)?;
        if let Some(r) = &recorded {
            check_replayed(r, &record)?;
        }
        (self.now.consecutive, self.now.failures) = tally(
            self.policy,
            record.label,
            record.outcome.tool.is_some(),
            (self.now.consecutive, self.now.failures),
        );
        if record.label == Some(Label::Positive) {
            // Another place (see `Places`), drawn with the trial's seed.
            self.seen[self.place] = true;
            let draw = SplitMix64::new(mix(self.setup.seed, u64::from(trial), 2)).next_u64();
            let centres: Vec<(f64, f64)> = self
                .setup
                .scenario
                .places()
                .iter()
                .map(|p| (p.x, p.y))
                .collect();
            self.place = next_place(self.policy.places, self.place, &centres, &self.seen, draw);
        }
        self.records.push(record);
        Ok(self.records.last())
    }

    /// Labels trial `trial`'s `outcome` and updates the version space: a
    /// positive generalises hs, and hg is reduced anew against every
    /// negative.
    fn learn_from(
        &mut self,
        trial: u32,
        medium: Medium,
        world: String,
        offered: Vec<Symbol>,
        outcome: TrialOutcome,
    ) -> Result<TrialRecord, RunError> {
        let success = if outcome.repeats.is_empty() {
            0.0
        } else {
            outcome.repeats.iter().filter(|r| r.success).count() as f64
                / outcome.repeats.len() as f64
        };
        let before = self.hyp.clone();
        let bg = &mut self.bg;
        let part = outcome.tool.as_ref().and_then(|tool| {
            let d = bg.domain();
            d.tools
                .iter()
                .find(|t| d.name(t.name) == tool)
                .and_then(|t| t.parts.first())
                .map(|p| p.object)
        });
        let scenario = &self.setup.scenario;
        let place = scenario.places()[self.place].name;
        let label = label_of(success, outcome.repeats.len(), self.policy.labels);
        let mut made = None;
        if let (Some(st), Some(part), Some(l), Some(cube)) =
            (&outcome.state, part, label, scenario.target())
        {
            let st = unportable(bg.domain(), scenario.scene().name, st);
            let atom = Term::Compound(self.hyp.concept, vec![Term::Atom(part), Term::Atom(cube)]);
            let ex = Example {
                label: l,
                trial,
                medium,
                atom: atom.clone(),
                state: st.clone(),
                place: Some(place),
                tools: offered.clone(),
                success: Some(success),
                unexplained: None,
            };
            if l == Label::Positive {
                let bottom = ebl::saturate(bg, &atom, &st).map_err(RunError::Learn)?;
                self.hyp.hs = lgg::generalise(bg, &self.hyp.hs, &bottom);
            } else {
                self.negatives.push(ex.clone());
            }
            self.hyp.hg = reduce_all(bg, &self.hyp.hs, &self.negatives).map_err(RunError::Learn)?;
            self.hyp.examples.push(ex);
            made = Some(l);
        }
        let unexplained = if made.is_some() {
            mark_unexplained(bg, &mut self.hyp).map_err(RunError::Learn)?
        } else {
            Vec::new()
        };
        let d = bg.domain();
        Ok(TrialRecord {
            trial,
            medium,
            world,
            place: d.name(place).to_string(),
            offered: offered.iter().map(|o| d.name(*o).to_string()).collect(),
            outcome,
            label: made,
            success,
            hs_change: changes(bg, &before.hs, &self.hyp.hs),
            hg_change: changes(bg, &before.hg, &self.hyp.hg),
            unexplained,
            hs_literals: clause::literals(bg, &self.hyp.hs.body).len(),
            hg_literals: clause::literals(bg, &self.hyp.hg.body).len(),
            hs_diff: clause_diff(bg, &before.hs, &self.hyp.hs),
            hg_diff: clause_diff(bg, &before.hg, &self.hyp.hg),
        })
    }

    /// Where the run stands: enough to resume it.
    pub fn checkpoint(&self) -> Checkpoint {
        Checkpoint {
            seed: self.setup.seed,
            policy: self.policy,
            trials: self.records.clone(),
            provenance: self.provenance.clone(),
        }
    }

    /// The hypothesis as it stands.
    pub fn hypothesis(&self) -> &Hypothesis {
        &self.hyp
    }

    /// The run's scenario.
    pub fn scenario(&self) -> &Scenario {
        &self.setup.scenario
    }

    /// The cube's place for the next trial (its index in the scenario's
    /// places).
    pub fn place(&self) -> usize {
        self.place
    }

    /// What the run came to; the media not yet ended are closed as they
    /// stand.
    pub fn finish(mut self) -> Learned {
        while self.next_trial().is_some() {
            self.close_medium();
        }
        Learned {
            hypothesis: self.hyp,
            symbols: self.bg.domain().symbols.clone(),
            trials: self.records,
            media: self.media,
            after_media: self.after_media,
        }
    }
}

/// Refuses a recorded trial whose outcome this run could not have had
/// (a checkpoint edited by hand, or damaged): a tool that was not offered,
/// an object the domain lacks in its state, an extent that is no box, a
/// rate outside 0 to 1.
fn check_recorded(d: &Domain, r: &TrialRecord, offered: &[&str]) -> Result<(), RunError> {
    let refuse = |what: String| {
        Err(RunError::Resume(format!(
            "the checkpoint's trial {} does not validate: {what}; was it edited? start afresh",
            r.trial
        )))
    };
    if let Some(tool) = &r.outcome.tool
        && !offered.contains(&tool.as_str())
    {
        return refuse(format!(
            "it used `{tool}`, which the trial did not offer (it offered {})",
            offered.join(", ")
        ));
    }
    if let Some(st) = &r.outcome.state
        && let Some((o, _)) = st.iter().find(|(o, _)| d.symbols.get(o).is_none())
    {
        return refuse(format!("its state names `{o}`, which the domain lacks"));
    }
    if let Some((o, _)) = r
        .outcome
        .state
        .iter()
        .flatten()
        .find(|(_, e)| e.iter().any(|v| !v.is_finite()) || e[0] > e[2] || e[1] > e[3])
    {
        return refuse(format!("the extent of `{o}` in its state is not a box"));
    }
    if !(0.0..=1.0).contains(&r.success) {
        return refuse(format!(
            "its success rate {} is not between 0 and 1",
            r.success
        ));
    }
    Ok(())
}

/// Refuses a replayed trial that comes out otherwise than its record says:
/// the label, the place, the tools offered or the changes to hs and hg it
/// records are not what its recorded outcome gives (an edited checkpoint,
/// or one written by a faber that learned otherwise).
fn check_replayed(recorded: &TrialRecord, replayed: &TrialRecord) -> Result<(), RunError> {
    let word = |l: Option<Label>| match l {
        Some(Label::Positive) => "positive",
        Some(Label::Negative) => "negative",
        None => "no example",
    };
    let differs = if recorded.medium != replayed.medium {
        Some("medium".to_string())
    } else if recorded.place != replayed.place {
        Some(format!(
            "place: recorded `{}`, replayed `{}`",
            recorded.place, replayed.place
        ))
    } else if recorded.offered != replayed.offered {
        Some(format!(
            "tools offered: recorded {}, replayed {}",
            recorded.offered.join(", "),
            replayed.offered.join(", ")
        ))
    } else if recorded.label != replayed.label {
        Some(format!(
            "label: recorded {}, its repeats give {}",
            word(recorded.label),
            word(replayed.label)
        ))
    } else if (recorded.success - replayed.success).abs() > 1e-9 {
        Some(format!(
            "success rate: recorded {}, its repeats give {}",
            recorded.success, replayed.success
        ))
    } else if recorded.hs_change != replayed.hs_change || recorded.hg_change != replayed.hg_change {
        Some("the changes to hs and hg it records".to_string())
    } else {
        None
    };
    match differs {
        None => Ok(()),
        Some(what) => Err(RunError::Resume(format!(
            "the checkpoint's trial {} does not replay ({what}); was it edited? start afresh",
            recorded.trial
        ))),
    }
}

/// Refuses a resume from `c` by a run with another seed or policy: its
/// replayed trials would have been chosen and labelled otherwise.
fn check_resume(
    c: &Checkpoint,
    seed: u64,
    policy: Policy,
    provenance: Option<&Provenance>,
) -> Result<(), RunError> {
    if let (Some(was), Some(now)) = (&c.provenance, provenance) {
        if was.domain != now.domain {
            return Err(RunError::Resume(format!(
                "the checkpoint was made from another domain (digest {}, this one's is {}): the domain changed since; start afresh",
                was.domain, now.domain
            )));
        }
        if was.from != now.from {
            let said = |f: &Option<String>| {
                f.as_ref().map_or("no --from".to_string(), |d| {
                    format!("--from a hypothesis with digest {d}")
                })
            };
            return Err(RunError::Resume(format!(
                "the checkpoint was made with {}, not {}; resume as it was started or start afresh",
                said(&was.from),
                said(&now.from)
            )));
        }
    }
    if c.seed != seed {
        return Err(RunError::Resume(format!(
            "the checkpoint was made with seed {}, not {seed}; resume with seed {} or start afresh",
            c.seed, c.seed
        )));
    }
    if c.policy != policy {
        return Err(RunError::Resume(format!(
            "the checkpoint was made with {}, not {policy}; resume with that policy or start afresh",
            c.policy
        )));
    }
    Ok(())
}

/// Runs the learning task of `scenario` to its end through `worlds`:
/// `on_trial` is called with the checkpoint after every trial and
/// `progress` with events.
pub fn learn(
    scenario: Scenario,
    worlds: &dyn Worlds,
    options: &LearnOptions,
    on_trial: &mut dyn FnMut(&Checkpoint),
    progress: &mut dyn FnMut(Event),
) -> Result<Learned, RunError> {
    let mut learner = Learner::new(scenario, options)?;
    while let Some((trial, medium)) = learner.next_trial() {
        let world = worlds.name(medium);
        progress(Event::Trial {
            trial,
            world: &world,
        });
        if let Some(r) = learner.step(worlds)? {
            progress(Event::Done(r));
        }
        on_trial(&learner.checkpoint());
    }
    Ok(learner.finish())
}

/// A state as names and numbers (for a checkpoint: symbols are not stable
/// across builds of a domain).
fn portable(d: &Domain, st: &State) -> Vec<(String, [f64; 4])> {
    st.extents
        .iter()
        .map(|(o, e)| (d.name(*o).to_string(), [e.xmin, e.ymin, e.xmax, e.ymax]))
        .collect()
}

/// [`portable`]'s state back in `d`'s symbols, named `name`.
fn unportable(d: &Domain, name: Symbol, st: &[(String, [f64; 4])]) -> State {
    State {
        name,
        extents: st
            .iter()
            .filter_map(|(o, e)| Some((d.symbols.get(o)?, e)))
            .map(|(o, e)| {
                (
                    o,
                    Extent {
                        xmin: e[0],
                        ymin: e[1],
                        xmax: e[2],
                        ymax: e[3],
                    },
                )
            })
            .collect(),
    }
}

/// The body literals of a clause as text, for change lists.
fn literal_texts(bg: &Background, c: &Clause) -> Vec<String> {
    let d = bg.domain();
    clause::literals(bg, &c.body)
        .iter()
        .map(|l| {
            faber_compiler::print::term(&faber_compiler::unlower::term(
                l,
                &d.symbols,
                faber_compiler::unlower::VarNames::Table(&c.var_names),
            ))
        })
        .collect()
}

/// The literals `after` lost (`-l`) and gained (`+l`) against `before`.
fn changes(bg: &Background, before: &Clause, after: &Clause) -> Vec<String> {
    let (a, b) = (literal_texts(bg, before), literal_texts(bg, after));
    let mut out: Vec<String> = a
        .iter()
        .filter(|l| !b.contains(l))
        .map(|l| format!("-{l}"))
        .collect();
    out.extend(b.iter().filter(|l| !a.contains(l)).map(|l| format!("+{l}")));
    out
}

/// How `after` differs from `before` as `faber diff` pairs their
/// literals ([`faber_compiler::diff::diff_clauses`]), without the clauses'
/// texts; None when they are the same.
fn clause_diff(bg: &Background, before: &Clause, after: &Clause) -> Option<ClauseDiff> {
    let symbols = &bg.domain().symbols;
    let d = faber_compiler::diff::diff_clauses(before, symbols, after, symbols);
    (!d.is_empty()).then(|| ClauseDiff {
        a: String::new(),
        b: String::new(),
        ..d
    })
}

/// Marks every negative example of `h` that hg covers with the reason
/// ([`Why`]) and clears the mark of those it excludes: the negatives newly
/// marked, in trial order.
fn mark_unexplained(
    bg: &mut Background,
    h: &mut Hypothesis,
) -> Result<Vec<NotExcluded>, LearnError> {
    let mut out = Vec::new();
    for e in &mut h.examples {
        if e.label != Label::Negative {
            continue;
        }
        let why = if !bg.covers(&h.hg, &e.atom, &e.state)? {
            None
        } else if bg.covers(&h.hs, &e.atom, &e.state)? {
            Some(Why::Inseparable)
        } else {
            Some(Why::Unreduced)
        };
        let mark = why.map(|w| w.text(false));
        if let Some(why) = why
            && e.unexplained != mark
        {
            out.push(NotExcluded {
                trial: e.trial,
                why,
            });
        }
        e.unexplained = mark;
    }
    Ok(out)
}

/// hg anew from hs: `true` specialised against each negative in turn by
/// negative-based reduction of hs, so that it stays more general than hs
/// (its literals are hs's) and excludes every negative it can.
fn reduce_all(
    bg: &mut Background,
    hs: &Clause,
    negatives: &[Example],
) -> Result<Clause, LearnError> {
    let mut hg = Clause {
        head: hs.head.clone(),
        body: Vec::new(),
        var_names: hs.var_names.clone(),
        span: None,
    };
    for n in negatives {
        hg = reduce::specialise(bg, &hg, hs, n)?.clause;
    }
    Ok(hg)
}
