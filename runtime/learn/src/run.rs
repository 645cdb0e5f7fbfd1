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
//!    by whether the cube ended out of the tube, as perception sees it; the
//!    trial is positive when at least half the repeats succeeded, negative
//!    when none did, and no example between (see [`Labels`]; the
//!    majority's label is the other choice); its success rate is recorded
//!    (the paper's "negative (100%)"). The real medium runs once.
//! 5. The example is the concept's atom in the state the pose was solved
//!    in, with the tool's parts where the solver put them (the intended
//!    placement: what the experiment tested). A positive generalises hs by
//!    LGG; hg is then the negative-based reduction of hs against every
//!    negative so far (so hg stays more general than hs and excludes every
//!    negative it can).
//! 6. After a success the cube moves to another place ([`Places`]: by
//!    default where no positive has been seen yet, the nearest such, so
//!    that the next trial tests one generalisation; or drawn with the
//!    trial's seed, as in the paper), after a failure it stays. A medium ends after
//!    `consecutive` successes in a row, or after `trials` trials (with
//!    `--experiments fit`, a trial in which no offered tool fits tested
//!    nothing and does not end a run of successes; see [`Policy::fit`]).
//!
//! Everything random is drawn from the run's seed and the trial's number,
//! never from a running stream, so a run killed after any trial resumes
//! from its [`Checkpoint`] to the same end: a resumed run replays the
//! recorded trials' outcomes (no physics) and goes on live.

use crate::{Background, LearnError, clause, ebl, experiment, lgg, reduce, select};
use faber_ir::ir::{
    Clause, Domain, Example, Extent, Hypothesis, Label, LearnTask, Medium, Scene, Shape, State,
    Symbol, Term,
};
use faber_solve::rng::{SplitMix64, shuffle};
use faber_world::{Backend, Halt, Trace};
use serde::{Deserialize, Serialize};

pub use faber_world::Worlds;

/// One repeat of a trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Repeat {
    /// Its seed.
    pub seed: u64,
    /// The cube ended out of the tube.
    pub success: bool,
    /// Why the run stopped early, if it did.
    pub stop: Option<String>,
    /// The solved pose (x, y, yaw), if one was.
    pub pose: Option<[f64; 3]>,
}

/// The outcome of one trial's physics, all a replay needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Outcome {
    /// The tool chosen, if one qualified.
    pub tool: Option<String>,
    /// The repeats.
    pub repeats: Vec<Repeat>,
    /// The example's state (object, extent), from the first repeat with a
    /// solved pose.
    pub state: Option<Vec<(String, [f64; 4])>>,
}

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
    pub outcome: Outcome,
    /// The label, when the trial made an example.
    pub label: Option<Label>,
    /// Successes over repeats.
    pub success: f64,
    /// hs literals removed and added, as text.
    pub hs_change: Vec<String>,
    /// hg literals removed and added, as text.
    pub hg_change: Vec<String>,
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
}

/// Why a run cannot start.
#[derive(Debug, Clone, PartialEq)]
pub enum RunError {
    /// From the version-space core.
    Learn(LearnError),
    /// The task's problem, scene or places are missing.
    Setup(String),
}

impl std::fmt::Display for RunError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            RunError::Learn(e) => write!(f, "{e}"),
            RunError::Setup(m) => write!(f, "{m}"),
        }
    }
}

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

fn mix(seed: u64, a: u64, b: u64) -> u64 {
    let mut r = SplitMix64::new(
        seed ^ a.wrapping_mul(0x9e37_79b9_7f4a_7c15) ^ b.wrapping_mul(0xc2b2_ae3d_27d4_eb4f),
    );
    r.next_u64()
}

/// The places of the task: `(place, x, y)` from the `place_centre` facts.
pub fn places(domain: &Domain) -> Vec<(Symbol, f64, f64)> {
    let Some(pc) = domain.symbols.get("place_centre") else {
        return vec![];
    };
    let num = |t: &Term| match t {
        Term::Float(x) => Some(*x),
        Term::Int(i) => Some(*i as f64),
        _ => None,
    };
    domain
        .clauses
        .iter()
        .filter_map(|c| match (&c.head, c.is_fact()) {
            (Term::Compound(f, a), true) if *f == pc && a.len() == 3 => {
                match (&a[0], num(&a[1]), num(&a[2])) {
                    (Term::Atom(p), Some(x), Some(y)) => Some((*p, x, y)),
                    _ => None,
                }
            }
            _ => None,
        })
        .collect()
}

/// A learning run's fixed parts.
struct Setup<'a> {
    domain: &'a Domain,
    task: &'a LearnTask,
    scene: &'a Scene,
    problem: usize,
    cube: Symbol,
    tube: Option<Symbol>,
    pool: Vec<Symbol>,
    offer: usize,
    places: Vec<(Symbol, f64, f64)>,
    seed: u64,
}

impl Setup<'_> {
    /// The trial's tools on offer, in the scene's order.
    fn offered(&self, trial: u32) -> Vec<Symbol> {
        let mut rng = SplitMix64::new(mix(self.seed, u64::from(trial), 1));
        let mut pool = self.pool.clone();
        shuffle(&mut pool, &mut rng);
        pool.truncate(self.offer);
        self.pool
            .iter()
            .copied()
            .filter(|t| pool.contains(t))
            .collect()
    }

    /// The trial's scene: the cube at `place`, only `offered` tools.
    fn scene(&self, place: usize, offered: &[Symbol]) -> Scene {
        let (_, x, y) = self.places[place];
        trial_scene(self.scene, self.cube, (x, y), offered)
    }

    /// The domain a trial plans and runs in: its scene first, the problem
    /// with only `tool` on the table.
    fn trial_domain(&self, scene: Scene, tool: Symbol) -> Domain {
        trial_domain(self.domain, self.problem, scene, tool)
    }
}

/// A trial's scene: `scene` with the cube at `at` (x, y) and only the
/// `offered` tools left on the table.
pub fn trial_scene(scene: &Scene, cube: Symbol, at: (f64, f64), offered: &[Symbol]) -> Scene {
    let mut s = scene.clone();
    s.placements
        .retain(|p| p.shape != Shape::Tool || offered.contains(&p.object));
    if let Some(p) = s.placements.iter_mut().find(|p| p.object == cube) {
        p.position[0] = at.0;
        p.position[1] = at.1;
    }
    s
}

/// The domain a trial plans and runs in: `domain` with `scene` in place of
/// the scene of that name, and its problem number `problem` set in that
/// scene with only `tool` on the table.
pub fn trial_domain(domain: &Domain, problem: usize, scene: Scene, tool: Symbol) -> Domain {
    let mut d = domain.clone();
    let on_table = d.symbols.get("on_table");
    let tools: Vec<Symbol> = d.tools.iter().map(|t| t.name).collect();
    if let Some(p) = d.problems.get_mut(problem) {
        p.init.retain(|a| match a {
            Term::Compound(f, args) if Some(*f) == on_table && args.len() == 1 => {
                !matches!(&args[0], Term::Atom(t) if tools.contains(t) && *t != tool)
            }
            _ => true,
        });
        if !p.init.iter().any(|a| {
            matches!(a, Term::Compound(f, args) if Some(*f) == on_table && args.first() == Some(&Term::Atom(tool)))
        }) && let Some(f) = on_table
        {
            p.init.push(Term::Compound(f, vec![Term::Atom(tool)]));
        }
        p.scene = Some(scene.name);
    }
    if let Some(s) = d.scenes.iter_mut().find(|s| s.name == scene.name) {
        *s = scene;
    }
    d
}

/// How the learner's plans are executed with `seed`. The pull draws the
/// held tool toward the robot along −y: only yaw 0 (the handle along y,
/// its back end away from the robot) can pull, so the learner's
/// experiments place tools at yaw 0 only.
fn execute_options(seed: u64) -> faber_world::Options {
    faber_world::Options {
        seed,
        solver: faber_solve::Options {
            yaws: vec![0.0],
            ..faber_solve::Options::default()
        },
    }
}

/// The tool of an experiment. Of the `offered` tools that qualify
/// ([`select::ranked`]), those that the constraint solver can place for
/// `cube` in `state` (what the robot saw before it acts, with the solver's
/// `seed` and `scene`'s solids, as the plan's `solve` will); of those the
/// most similar, then the one whose pose keeps the most of the
/// hypothesis' spatial literals, then the one placed with the most room
/// (the solver's slack: a long hook squeezed between the cube and a wall
/// is lowered into a gap of a millimetre), then the first in `offered`'s
/// order. A tool that no pose fits would only be picked up to be put back.
/// With no state, the most similar. `None` when no offered tool qualifies
/// or none can be placed: no tool fits.
pub fn choose_tool(
    bg: &mut Background,
    hyp: &Hypothesis,
    offered: &[Symbol],
    scene: &Scene,
    state: Option<&State>,
    cube: Symbol,
    seed: u64,
) -> Result<Option<Symbol>, LearnError> {
    let ranked = select::ranked(bg, &hyp.hs, &hyp.hg, offered)?;
    Ok(match state {
        Some(state) => placeable(bg.domain(), hyp, &ranked, scene, state, cube, seed),
        None => ranked.first().map(|(t, _)| *t),
    })
}

/// The second half of [`choose_tool`], which needs no engine (so it can
/// run on many situations at once): of the `ranked` tools (with their
/// similarity scores, best first), the one chosen by the poses the solver
/// finds in `state`. `d` is the learner's domain (the hypothesis' symbols).
pub fn placeable(
    d: &Domain,
    hyp: &Hypothesis,
    ranked: &[(Symbol, usize)],
    scene: &Scene,
    state: &State,
    cube: Symbol,
    seed: u64,
) -> Option<Symbol> {
    let options = execute_options(seed);
    // (score, literals kept, slack) of the best so far, compared in turn.
    let mut best: Option<(Symbol, (usize, usize, f64))> = None;
    for &(t, score) in ranked {
        if best.is_some_and(|(_, b)| score < b.0) {
            break;
        }
        let Some(tool) = d.tools.iter().find(|x| x.name == t) else {
            continue;
        };
        let Some(handle) = tool.parts.first() else {
            continue;
        };
        let atom = Term::Compound(
            hyp.concept,
            vec![Term::Atom(handle.object), Term::Atom(cube)],
        );
        let Ok(p) = faber_world::pose_for(d, scene, hyp, atom, tool, state.clone(), &options)
        else {
            continue;
        };
        let key = (score, p.solution.kept.len(), p.solution.slack);
        let better = best.is_none_or(|(_, b)| {
            (key.0, key.1) > (b.0, b.1) || ((key.0, key.1) == (b.0, b.1) && key.2 > b.2 + 1e-9)
        });
        if better {
            best = Some((t, key));
        }
    }
    best.map(|(t, _)| t)
}

/// Whether the cube is out of the tube in `state`: its extent no longer
/// overlaps the tube's along y (None when either is not seen).
pub fn cube_out(state: &State, cube: Symbol, tube: Symbol) -> Option<bool> {
    let get = |o: Symbol| state.extents.iter().find(|(s, _)| *s == o).map(|(_, e)| *e);
    let (c, t): (Extent, Extent) = (get(cube)?, get(tube)?);
    Some(c.ymax <= t.ymin || c.ymin >= t.ymax)
}

/// Runs one attempt (a repeat of a trial): plans problem number `problem`
/// of `d`, executes the plan through `backend` with `hypothesis` for the
/// `solve` poses (yaw 0 only), and observes whether the cube ended out of
/// the tube. Also returns the state the pose was solved in, with the tool's
/// parts where the solver put them (the example's state), when a pose was
/// solved.
pub fn attempt(
    d: &Domain,
    problem: usize,
    hypothesis: &Hypothesis,
    backend: &mut dyn Backend,
    seed: u64,
    cube: Symbol,
    tube: Option<Symbol>,
) -> (Repeat, Option<State>) {
    let failed = |stop: String| {
        (
            Repeat {
                seed,
                success: false,
                stop: Some(stop),
                pose: None,
            },
            None,
        )
    };
    let Some(p) = d.problems.get(problem) else {
        return failed("no problem".into());
    };
    let steps = match faber_plan::plan(d, p, &faber_plan::Options::default()) {
        Ok(r) => match r.outcome {
            faber_plan::Outcome::Solved(steps) => steps,
            o => return failed(format!("no plan: {o:?}")),
        },
        Err(e) => return failed(format!("grounding: {e:?}")),
    };
    let options = execute_options(seed);
    let trace: Trace = match faber_world::execute(
        d,
        problem,
        &steps,
        backend,
        std::slice::from_ref(hypothesis),
        &options,
    ) {
        Ok(t) => t,
        Err(e) => return failed(e.to_string()),
    };
    let solved = trace
        .steps
        .iter()
        .flat_map(|s| s.calls.iter())
        .flat_map(|c| c.poses.iter())
        .next();
    let example_state = solved.map(|p| {
        let mut st = p.state.clone();
        for (part, e) in &p.solution.parts {
            match st.extents.iter_mut().find(|(o, _)| o == part) {
                Some((_, old)) => *old = *e,
                None => st.extents.push((*part, *e)),
            }
        }
        st
    });
    let stop = trace.stop.as_ref().map(|s| match &s.reason {
        Halt::Failed(f) => format!("step {}: {f:?}", s.step + 1),
        Halt::NoPose { .. } => format!("step {}: no pose makes hg true", s.step + 1),
        other => format!("step {}: {other:?}", s.step + 1),
    });
    let success = trace.stop.is_none()
        && backend
            .observe()
            .ok()
            .zip(tube)
            .and_then(|(st, t)| cube_out(&st, cube, t))
            .unwrap_or(false);
    (
        Repeat {
            seed,
            success,
            stop,
            pose: solved.map(|p| [p.solution.x, p.solution.y, p.solution.yaw]),
        },
        example_state,
    )
}

fn portable(d: &Domain, st: &State) -> Vec<(String, [f64; 4])> {
    st.extents
        .iter()
        .map(|(o, e)| (d.name(*o).to_string(), [e.xmin, e.ymin, e.xmax, e.ymax]))
        .collect()
}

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

/// Runs the learning task `task` of `domain` through `worlds`, from
/// `resume` if given (its trials are replayed, not rerun); `on_trial` is
/// called with the checkpoint after every trial and `progress` with events.
pub fn learn(
    domain: &Domain,
    task: usize,
    worlds: &dyn Worlds,
    seed: Option<u64>,
    resume: Option<&Checkpoint>,
    on_trial: &mut dyn FnMut(&Checkpoint),
    progress: &mut dyn FnMut(Event),
) -> Result<Learned, RunError> {
    learn_from(domain, task, worlds, seed, None, resume, on_trial, progress)
}

/// [`learn`] from a hypothesis learned before (cumulative learning): its
/// hg, hs and examples are where the run starts, in place of the
/// demonstration's initial hypothesis, and its negatives count for hg. A
/// hypothesis that is right is only confirmed (`consecutive` successes per
/// medium, no change); one the scene proves wrong is refined. Its symbols
/// must be `domain`'s (the caller translates a file's).
#[allow(clippy::too_many_arguments)]
pub fn learn_from(
    domain: &Domain,
    task: usize,
    worlds: &dyn Worlds,
    seed: Option<u64>,
    start: Option<&Hypothesis>,
    resume: Option<&Checkpoint>,
    on_trial: &mut dyn FnMut(&Checkpoint),
    progress: &mut dyn FnMut(Event),
) -> Result<Learned, RunError> {
    learn_with(
        domain,
        task,
        worlds,
        seed,
        start,
        resume,
        Policy::default(),
        on_trial,
        progress,
    )
}

/// How the learner chooses its experiments and labels its trials.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Policy {
    /// With `carry` the hypothesis is carried over to the cube's new place
    /// ([`crate::experiment`]); without it, as the paper's algorithm 1
    /// reads, the tool and the pose come from hs and hg as they stand.
    pub carry: bool,
    /// With `fit` (and `carry`) the learner tries the carried guesses in
    /// turn, before the robot acts, until one lets an offered tool be
    /// placed by the solver ([`choose_tool`]), so that no trial is spent on
    /// a guess that no offered tool can test; a trial whose tools fit no
    /// guess tested nothing, and leaves the run of successes as it stands
    /// (it still counts as a trial). Without it, a guess that no tool fits
    /// is a trial with no tool that ends the run of successes, and the next
    /// trial takes the next guess. A policy recorded before this was reads
    /// as without.
    #[serde(default)]
    pub fit: bool,
    /// How a repeated trial is labelled.
    pub labels: Labels,
    /// Where the cube goes after a success; a policy recorded before this
    /// was reads as [`Places::Random`], which every run then used.
    #[serde(default = "Places::random")]
    pub places: Places,
}

impl std::fmt::Display for Policy {
    /// As the command line's options:
    /// `--experiments carry --labels clear --places cover`.
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        let experiments = EXPERIMENTS
            .iter()
            .find(|(_, carry, fit)| *carry == self.carry && (*fit == self.fit || !self.carry))
            .map_or("paper", |(name, _, _)| *name);
        let labels = match self.labels {
            Labels::Clear => "clear",
            Labels::Majority => "majority",
        };
        let places = match self.places {
            Places::Cover => "cover",
            Places::Random => "random",
        };
        write!(
            f,
            "--experiments {experiments} --labels {labels} --places {places}"
        )
    }
}

impl Default for Policy {
    fn default() -> Policy {
        Policy {
            carry: true,
            fit: false,
            labels: Labels::Clear,
            places: Places::Cover,
        }
    }
}

/// The experiments as the command line names them, with their
/// [`Policy::carry`] and [`Policy::fit`].
const EXPERIMENTS: [(&str, bool, bool); 3] = [
    ("carry", true, false),
    ("fit", true, true),
    ("paper", false, false),
];

impl Policy {
    /// The policy with the experiments named as the command line names
    /// them: `carry`, `fit` or `paper`.
    pub fn with_experiments(self, name: &str) -> Result<Policy, String> {
        let Some(&(_, carry, fit)) = EXPERIMENTS.iter().find(|(n, _, _)| *n == name) else {
            return Err(format!("`carry`, `fit` or `paper`, not `{name}`"));
        };
        Ok(Policy { carry, fit, ..self })
    }

    /// The policy of a checkpoint written before policies were recorded:
    /// the default's experiments and labels, with the cube's places drawn
    /// at random (the only choice then).
    pub fn legacy() -> Policy {
        Policy {
            places: Places::Random,
            ..Policy::default()
        }
    }
}

/// Where the cube goes after a success (the experiment's situation: which
/// generalisation the next trial tests).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Places {
    /// Another place drawn with the trial's seed (the paper's).
    Random,
    /// A place where no positive has been seen yet, the nearest such to
    /// those where positives were seen (so that it differs from them in as
    /// little as it can: one generalisation tested at a time; ties drawn
    /// with the trial's seed); once every place has its positive, another
    /// drawn at random. A success where a positive was already seen can
    /// teach hs nothing new (its bottom clause holds the same constants),
    /// so this puts each trial where a success generalises.
    Cover,
}

impl Places {
    /// [`Places::Random`], for serde's default.
    pub fn random() -> Places {
        Places::Random
    }
}

/// The cube's next place after a success at `place`, under `places`:
/// `centres` are the places' centres, `seen` whether a positive has been
/// seen at each, `draw` a seeded number.
pub fn next_place(
    places: Places,
    place: usize,
    centres: &[(f64, f64)],
    seen: &[bool],
    draw: u64,
) -> usize {
    let k = centres.len();
    if k < 2 {
        return place;
    }
    let random = (place + 1 + (draw % (k as u64 - 1)) as usize) % k;
    if places == Places::Random {
        return random;
    }
    let near = |i: usize| {
        (0..k)
            .filter(|&j| seen[j] || j == place)
            .map(|j| (centres[i].0 - centres[j].0).hypot(centres[i].1 - centres[j].1))
            .fold(f64::INFINITY, f64::min)
    };
    let open: Vec<usize> = (0..k).filter(|&i| i != place && !seen[i]).collect();
    let Some(best) = open.iter().map(|&i| near(i)).min_by(f64::total_cmp) else {
        return random;
    };
    let ties: Vec<usize> = open
        .into_iter()
        .filter(|&i| near(i) <= best + 1e-9)
        .collect();
    ties[(draw % ties.len() as u64) as usize]
}

/// The run of successes and the failures since the cube last moved (the
/// pair given), after a trial labelled `label` in which a tool was run or
/// not (`ran`): a positive adds to the run and clears the failures; with
/// [`Policy::fit`] (which carries, [`Policy::carry`]) a trial in which no offered tool fits tested nothing and
/// leaves both as they are; anything else ends the run and counts a
/// failure (the next guess, see [`crate::experiment`]).
pub fn tally(
    policy: Policy,
    label: Option<Label>,
    ran: bool,
    (consecutive, failures): (u32, usize),
) -> (u32, usize) {
    if label == Some(Label::Positive) {
        (consecutive + 1, 0)
    } else if policy.carry && policy.fit && !ran {
        (consecutive, failures)
    } else {
        (0, failures + 1)
    }
}

/// How a trial repeated with fresh noise is labelled from its success rate.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Labels {
    /// The majority's label: positive at 50 % or more, negative below.
    Majority,
    /// Positive at 50 % or more; negative only when every repeat failed; a
    /// rate between is no example (the action works sometimes, so a
    /// failure says more about the noise than about the hypothesis, and hg
    /// is not specialised on it). A trial run once is labelled as it ends.
    Clear,
}

/// The label of a trial whose `repeats` repeats succeeded at rate
/// `success`, under `labels`; `None` for no example.
pub fn label_of(success: f64, repeats: usize, labels: Labels) -> Option<Label> {
    if success >= 0.5 {
        Some(Label::Positive)
    } else if labels == Labels::Clear && repeats > 1 && success > 0.0 {
        None
    } else {
        Some(Label::Negative)
    }
}

/// [`learn_from`] with a [`Policy`] of its own (for the side-by-side
/// counts of trials); [`learn_from`] uses [`Policy::default`].
#[allow(clippy::too_many_arguments)]
pub fn learn_with(
    domain: &Domain,
    task: usize,
    worlds: &dyn Worlds,
    seed: Option<u64>,
    start: Option<&Hypothesis>,
    resume: Option<&Checkpoint>,
    policy: Policy,
    on_trial: &mut dyn FnMut(&Checkpoint),
    progress: &mut dyn FnMut(Event),
) -> Result<Learned, RunError> {
    let carry = policy.carry;
    let t = domain
        .learning
        .get(task)
        .ok_or_else(|| RunError::Setup(format!("no learning task number {task}")))?;
    let mut bg = Background::new(domain).map_err(RunError::Learn)?;
    let initial = ebl::initial_for_task(&mut bg, t).map_err(RunError::Learn)?;
    let mut hyp = match start {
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
    let demo = domain
        .demos
        .iter()
        .find(|d| d.name == t.demo)
        .ok_or_else(|| RunError::Setup("the task's demonstration is missing".into()))?;
    let scene = demo
        .scene
        .and_then(|s| domain.scenes.iter().find(|x| x.name == s))
        .or(domain.scenes.first())
        .ok_or_else(|| RunError::Setup("the demonstration names no scene".into()))?;
    if domain.problems.is_empty() {
        return Err(RunError::Setup("the domain has no problem to plan".into()));
    }
    let problem = 0;
    let cube = match hyp.examples.first().map(|e| &e.atom) {
        Some(Term::Compound(_, args)) if args.len() == 2 => match &args[1] {
            Term::Atom(b) => *b,
            _ => {
                return Err(RunError::Setup(
                    "the demonstration's atom has no object".into(),
                ));
            }
        },
        _ => return Err(RunError::Setup("the demonstration gives no example".into())),
    };
    let tube = scene
        .placements
        .iter()
        .find(|p| matches!(p.shape, Shape::Tube { .. }))
        .map(|p| p.object);
    let pool: Vec<Symbol> = if t.tools.is_empty() {
        scene
            .placements
            .iter()
            .filter(|p| p.shape == Shape::Tool)
            .map(|p| p.object)
            .collect()
    } else {
        t.tools.clone()
    };
    let mut all_places = places(domain);
    if !t.places.is_empty() {
        all_places.retain(|(p, _, _)| t.places.contains(p));
    }
    if all_places.is_empty() {
        return Err(RunError::Setup(
            "the domain gives no places for the cube (`place_centre(P, X, Y)` facts)".into(),
        ));
    }
    let seed = seed.or(t.seed).unwrap_or(0);
    if let Some(c) = resume {
        if c.seed != seed {
            return Err(RunError::Setup(format!(
                "the checkpoint was made with seed {}, not {seed}; resume with --seed {} or start afresh",
                c.seed, c.seed
            )));
        }
        if c.policy != policy {
            return Err(RunError::Setup(format!(
                "the checkpoint was made with {}, not {}; resume with those options or start afresh",
                c.policy, policy
            )));
        }
    }
    let offer = if t.offer == 0 {
        pool.len()
    } else {
        t.offer as usize
    };
    let setup = Setup {
        domain,
        task: t,
        scene,
        problem,
        cube,
        tube,
        offer: offer.min(pool.len()),
        pool,
        places: all_places,
        seed,
    };
    // The cube starts at the place nearest the demonstration's.
    let demo_cube = demo
        .state
        .extents
        .iter()
        .find(|(o, _)| *o == cube)
        .map(|(_, e)| *e);
    let mut place = demo_cube.map_or(0, |e| {
        let (cx, cy) = ((e.xmin + e.xmax) / 2.0, (e.ymin + e.ymax) / 2.0);
        (0..setup.places.len())
            .min_by(|&a, &b| {
                let d = |i: usize| (setup.places[i].1 - cx).hypot(setup.places[i].2 - cy);
                d(a).total_cmp(&d(b))
            })
            .unwrap_or(0)
    });
    // Where positives have been seen: the demonstration's place and the
    // places of the positives of a hypothesis learned before.
    let centres: Vec<(f64, f64)> = setup.places.iter().map(|&(_, x, y)| (x, y)).collect();
    let mut seen: Vec<bool> = setup
        .places
        .iter()
        .map(|(p, _, _)| {
            hyp.examples
                .iter()
                .any(|e| e.label == Label::Positive && e.place == Some(*p))
        })
        .collect();
    if let Some(s) = seen.get_mut(place) {
        *s = true;
    }
    let mut negatives: Vec<Example> = hyp
        .examples
        .iter()
        .filter(|e| e.label == Label::Negative)
        .cloned()
        .collect();
    let mut records: Vec<TrialRecord> = vec![];
    let mut media = vec![];
    let mut trial = hyp.examples.iter().map(|e| e.trial).max().unwrap_or(1);
    let replay: Vec<TrialRecord> = resume.map(|c| c.trials.clone()).unwrap_or_default();
    for &medium in &setup.task.media {
        let world = worlds.name(medium);
        let mut consecutive = 0;
        let mut run = 0;
        // Failures since the cube last moved: which guess the experiment
        // makes (see `experiment`).
        let mut failures = 0usize;
        while consecutive < setup.task.consecutive && run < setup.task.trials {
            run += 1;
            trial += 1;
            progress(Event::Trial {
                trial,
                world: &world,
            });
            let offered = setup.offered(trial);
            let scene_t = setup.scene(place, &offered);
            let outcome = match replay.iter().find(|r| r.trial == trial) {
                Some(r) => r.outcome.clone(),
                None => live(
                    &setup,
                    &mut bg,
                    &hyp,
                    &scene_t,
                    &offered,
                    medium,
                    worlds,
                    trial,
                    carry.then_some(failures),
                    policy.fit,
                )
                .map_err(RunError::Learn)?,
            };
            let success = if outcome.repeats.is_empty() {
                0.0
            } else {
                outcome.repeats.iter().filter(|r| r.success).count() as f64
                    / outcome.repeats.len() as f64
            };
            let before = hyp.clone();
            let mut label = None;
            let part = outcome.tool.as_ref().and_then(|tool| {
                let d = bg.domain();
                d.tools
                    .iter()
                    .find(|t| d.name(t.name) == tool)
                    .and_then(|t| t.parts.first())
                    .map(|p| p.object)
            });
            let l = label_of(success, outcome.repeats.len(), policy.labels);
            if let (Some(st), Some(part), Some(l)) = (&outcome.state, part, l) {
                let st = unportable(bg.domain(), scene.name, st);
                let atom = Term::Compound(hyp.concept, vec![Term::Atom(part), Term::Atom(cube)]);
                let ex = Example {
                    label: l,
                    trial,
                    medium,
                    atom: atom.clone(),
                    state: st.clone(),
                    place: Some(setup.places[place].0),
                    tools: offered.clone(),
                    success: Some(success),
                };
                if l == Label::Positive {
                    let bottom = ebl::saturate(&mut bg, &atom, &st).map_err(RunError::Learn)?;
                    hyp.hs = lgg::generalise(&bg, &hyp.hs, &bottom);
                } else {
                    negatives.push(ex.clone());
                }
                hyp.hg = reduce_all(&mut bg, &hyp.hs, &negatives).map_err(RunError::Learn)?;
                hyp.examples.push(ex);
                label = Some(l);
            }
            let d = bg.domain();
            let record = TrialRecord {
                trial,
                medium,
                world: world.clone(),
                place: d.name(setup.places[place].0).to_string(),
                offered: offered.iter().map(|o| d.name(*o).to_string()).collect(),
                outcome,
                label,
                success,
                hs_change: changes(&bg, &before.hs, &hyp.hs),
                hg_change: changes(&bg, &before.hg, &hyp.hg),
            };
            (consecutive, failures) = tally(
                policy,
                label,
                record.outcome.tool.is_some(),
                (consecutive, failures),
            );
            if label == Some(Label::Positive) {
                // Another place (see `Places`), drawn with the trial's seed.
                seen[place] = true;
                let draw = SplitMix64::new(mix(seed, u64::from(trial), 2)).next_u64();
                place = next_place(policy.places, place, &centres, &seen, draw);
            }
            progress(Event::Done(&record));
            records.push(record);
            on_trial(&Checkpoint {
                seed,
                policy,
                trials: records.clone(),
            });
        }
        media.push((medium, run, consecutive >= setup.task.consecutive));
    }
    Ok(Learned {
        hypothesis: hyp,
        symbols: bg.domain().symbols.clone(),
        trials: records,
        media,
    })
}

/// Runs a trial's physics: the tool chosen, the repeats in parallel.
#[allow(clippy::too_many_arguments)]
fn live(
    setup: &Setup,
    bg: &mut Background,
    hyp: &Hypothesis,
    scene: &Scene,
    offered: &[Symbol],
    medium: Medium,
    worlds: &dyn Worlds,
    trial: u32,
    guess: Option<usize>,
    fit: bool,
) -> Result<Outcome, LearnError> {
    // The situation as the robot sees it before it acts, and the
    // experiment for it.
    let mut look = worlds.backend(medium);
    let situation = look
        .reset(scene, mix(setup.seed, u64::from(trial), 3))
        .and_then(|()| look.observe());
    // The guesses to try: the trial's, then (with `fit`) the others in
    // turn, until one lets an offered tool be placed.
    let guesses: Vec<Option<usize>> = match (&situation, guess) {
        (Ok(_), Some(g)) if fit => (0..experiment::GUESSES).map(|k| Some(g + k)).collect(),
        (Ok(_), Some(g)) => vec![Some(g)],
        _ => vec![None],
    };
    let first = mix(setup.seed, u64::from(trial), 100);
    let mut chosen = None;
    let mut tried: Vec<(Clause, Clause)> = vec![];
    for g in guesses {
        let h = match (&situation, g) {
            (Ok(state), Some(g)) => experiment::carry(bg, hyp, setup.cube, state, g)?.0,
            _ => hyp.clone(),
        };
        // Guesses that carry hs and hg alike are one experiment.
        let carried = (h.hs.clone(), h.hg.clone());
        if tried.contains(&carried) {
            continue;
        }
        tried.push(carried);
        if let Some(tool) = choose_tool(
            bg,
            &h,
            offered,
            scene,
            situation.as_ref().ok(),
            setup.cube,
            first,
        )? {
            chosen = Some((h, tool));
            break;
        }
    }
    let Some((hyp, tool)) = chosen else {
        return Ok(Outcome {
            tool: None,
            repeats: vec![],
            state: None,
        });
    };
    let hyp = &hyp;
    let mut d = setup.trial_domain(scene.clone(), tool);
    // The hypothesis' variable names live in the learner's symbol table.
    d.symbols = bg.domain().symbols.clone();
    let n = match medium {
        Medium::Sim => setup.task.repeats.max(1),
        Medium::Real => 1,
    };
    use rayon::prelude::*;
    let results: Vec<(Repeat, Option<State>)> = (0..n)
        .into_par_iter()
        .map(|j| {
            let mut b = worlds.backend(medium);
            let seed = mix(setup.seed, u64::from(trial), 100 + u64::from(j));
            attempt(
                &d,
                setup.problem,
                hyp,
                b.as_mut(),
                seed,
                setup.cube,
                setup.tube,
            )
        })
        .collect();
    // An example is learned from only when its state shows the cube and
    // the tube (perception can miss an object under noise).
    let seen = |s: &State| {
        let has = |o: Symbol| s.extents.iter().any(|(x, _)| *x == o);
        has(setup.cube) && setup.tube.is_none_or(has)
    };
    let state = results
        .iter()
        .find_map(|(_, s)| s.as_ref().filter(|s| seen(s)))
        .map(|s| portable(&d, s));
    Ok(Outcome {
        tool: Some(setup.domain.name(tool).to_string()),
        repeats: results.into_iter().map(|(r, _)| r).collect(),
        state,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn under_fit_a_trial_with_no_tool_leaves_the_run_of_successes() {
        let carry = Policy::default();
        let fit = carry.with_experiments("fit").expect("fit");
        let pos = Some(Label::Positive);
        let neg = Some(Label::Negative);
        for p in [carry, fit] {
            assert_eq!(tally(p, pos, true, (2, 1)), (3, 0), "{p}");
            assert_eq!(tally(p, neg, true, (2, 0)), (0, 1), "{p}");
            // A tool ran but made no example (a partial success): the run ends.
            assert_eq!(tally(p, None, true, (3, 0)), (0, 1), "{p}");
        }
        // No tool fits: under carry the run ends and the next guess is
        // taken; under fit every guess was tried and nothing was tested.
        assert_eq!(tally(carry, None, false, (3, 0)), (0, 1));
        assert_eq!(tally(fit, None, false, (3, 0)), (3, 0));
    }

    #[test]
    fn clear_labels_make_no_example_of_a_partial_failure() {
        // Five repeats: 2 of 5 is no example under `Clear`, a negative
        // under `Majority`; 0 of 5 is a negative and 3 of 5 a positive
        // under both; a single run is labelled as it ends.
        assert_eq!(label_of(0.4, 5, Labels::Clear), None);
        assert_eq!(label_of(0.4, 5, Labels::Majority), Some(Label::Negative));
        assert_eq!(label_of(0.0, 5, Labels::Clear), Some(Label::Negative));
        assert_eq!(label_of(0.6, 5, Labels::Clear), Some(Label::Positive));
        assert_eq!(label_of(0.6, 5, Labels::Majority), Some(Label::Positive));
        assert_eq!(label_of(0.0, 1, Labels::Clear), Some(Label::Negative));
        assert_eq!(label_of(1.0, 1, Labels::Clear), Some(Label::Positive));
    }
}
