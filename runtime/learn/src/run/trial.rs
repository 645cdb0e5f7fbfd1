//! One trial's physics: the experiment's tool ([`choose_tool`]), one
//! attempt of its plan through a backend ([`attempt`]), and a trial's
//! repeats in parallel ([`physics`]); why an attempt stopped, as a typed
//! cause ([`Stop`]).

use super::{RunError, Setup, mix};
use crate::scenario::Scenario;
use crate::{Background, LearnError, experiment, select};
use faber_ir::ir::{Clause, Domain, Hypothesis, Medium, Scene, State, Symbol, Term};
use faber_world::{Backend, Failure, Halt, Shown, Trace, WorldError, Worlds};
use serde::{Deserialize, Serialize};

/// Why an attempt stopped before its plan's end.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case", tag = "stop")]
pub enum Stop {
    /// A behaviour failed at plan step `step` (from 1).
    Failed {
        /// The step.
        step: usize,
        /// Why.
        cause: Failure,
    },
    /// No pose made hg true at plan step `step`.
    NoPose {
        /// The step.
        step: usize,
    },
    /// The executive halted at plan step `step` for another reason.
    Halted {
        /// The step.
        step: usize,
        /// Why, as the world words it.
        reason: String,
    },
    /// The problem has no plan.
    NoPlan {
        /// The planner's reason.
        reason: String,
    },
    /// A cause recorded as text by an earlier build (read from an old
    /// checkpoint or log).
    Text(String),
}

impl std::fmt::Display for Stop {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Stop::Failed { step, cause } => write!(f, "step {step}: {cause}"),
            Stop::NoPose { step } => write!(f, "step {step}: no pose makes hg true"),
            Stop::Halted { step, reason } => write!(f, "step {step}: {reason}"),
            Stop::NoPlan { reason } => write!(f, "no plan: {reason}"),
            Stop::Text(t) => write!(f, "{t}"),
        }
    }
}

/// A stop as serde reads it: today's tagged form, or an earlier build's
/// text (`step 2: MissedGrasp`, `step 3: Collision { with: "tube" }`,
/// `step 2: no pose makes hg true`).
#[derive(Deserialize)]
#[serde(untagged)]
enum StopRecord {
    Typed(Stop),
    Text(String),
}

impl Stop {
    /// The stop that an earlier build wrote as `text`.
    pub fn from_text(text: &str) -> Stop {
        let Some((step, rest)) = text
            .strip_prefix("step ")
            .and_then(|r| r.split_once(": "))
            .and_then(|(n, rest)| Some((n.parse::<usize>().ok()?, rest)))
        else {
            return Stop::Text(text.to_string());
        };
        let cause = match rest {
            "Unreachable" => Failure::Unreachable,
            "MissedGrasp" => Failure::MissedGrasp,
            "LostGrip" => Failure::LostGrip,
            "Timeout" => Failure::Timeout,
            "no pose makes hg true" => return Stop::NoPose { step },
            r => match r
                .strip_prefix("Collision { with: \"")
                .and_then(|w| w.strip_suffix("\" }"))
            {
                Some(with) => Failure::Collision {
                    with: with.to_string(),
                },
                None => return Stop::Text(text.to_string()),
            },
        };
        Stop::Failed { step, cause }
    }
}

/// Reads an optional [`Stop`] in either form (for `#[serde(deserialize_with)]`).
pub fn read_stop<'de, D: serde::Deserializer<'de>>(d: D) -> Result<Option<Stop>, D::Error> {
    Ok(Option::<StopRecord>::deserialize(d)?.map(|r| match r {
        StopRecord::Typed(s) => s,
        StopRecord::Text(t) => Stop::from_text(&t),
    }))
}

/// One repeat of a trial.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Repeat {
    /// Its seed.
    pub seed: u64,
    /// The trial's success test held at its end ([`Scenario::success`]).
    pub success: bool,
    /// Why the run stopped early, if it did.
    #[serde(default, deserialize_with = "read_stop")]
    pub stop: Option<Stop>,
    /// The solved pose (x, y, yaw), if one was.
    pub pose: Option<[f64; 3]>,
    /// How far the scenario's target moved in the plane between where the
    /// scene places it and where it ended (metres), by the world's true
    /// state: for the tables of causes only, never for the learner. None
    /// when the world knows no truth or the plan stopped early.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moved: Option<f64>,
}

/// How far (metres) a target must move to count as moved in a failure's
/// cause ([`Repeat::moved`]).
pub const MOVED: f64 = 0.01;

/// What one trial's physics gave: all a replay needs.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct TrialOutcome {
    /// The tool chosen, if one qualified.
    pub tool: Option<String>,
    /// The repeats.
    pub repeats: Vec<Repeat>,
    /// The example's state (object, extent), from the first repeat with a
    /// solved pose.
    pub state: Option<Vec<(String, [f64; 4])>>,
    /// What perception was not sure of in the look before the robot acted
    /// ([`faber_world::Backend::observation_warnings`]): a tool in doubt is
    /// left out of the state, so it is not chosen.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
    /// The yaw the experiment turned the tool to (degrees), when no yaw
    /// the hypothesis' examples show let an offered tool be placed and
    /// another of the solver's candidates did, within the arm's reach
    /// ([`choose_turned`]); None when the tool was placed at a seen yaw.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub turned: Option<f64>,
}

/// How the learner's plans are executed with `seed`: a tool is placed at
/// the yaws its hypothesis' positive examples show (the teacher's, and
/// those of the experiments that succeeded, read among the solver's
/// candidates; `faber_world::yaw`), so the yaw is what the demonstration
/// showed, not a convention of the runtime's. Trying other yaws than the
/// examples' is the experiment's choice when none of those places a tool
/// ([`choose_turned`]), not the executive's. The solver keeps parts from
/// walls by the clearance of `actuator_noise` (the world's,
/// [`faber_world::clearance_for`]), as the executive will when it runs the
/// plan in that world.
pub fn execute_options(seed: u64, actuator_noise: Option<f64>) -> faber_world::Options {
    faber_world::Options {
        seed,
        solver: faber_solve::Options {
            clearance: faber_world::clearance_for(actuator_noise),
            ..faber_solve::Options::default()
        },
        pose: None,
        seen_yaws: true,
    }
}

/// The tool of an experiment. Of the `offered` tools that qualify
/// ([`select::ranked`]) and that `state` shows (the robot picks up only a
/// tool it sees), those that the constraint solver can place for
/// `cube` in `state` (what the robot saw before it acts, with `options`'
/// seed and clearance and `scene`'s solids, as the plan's `solve` will:
/// [`execute_options`]); of those the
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
    options: &faber_world::Options,
) -> Result<Option<Symbol>, LearnError> {
    let ranked = select::ranked(bg, &hyp.hs, &hyp.hg, offered)?;
    Ok(match state {
        Some(state) => placeable(bg.domain(), hyp, &ranked, scene, state, cube, options),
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
    options: &faber_world::Options,
) -> Option<Symbol> {
    placed(d, hyp, ranked, (scene, state, cube), options, &|_, _| true).map(|(t, _)| t)
}

/// [`placeable`]'s choice with its solved pose, among the tools whose pose
/// `accept` takes (the turned experiment's reach: [`choose_turned`]); each
/// tool is solved once.
fn placed(
    d: &Domain,
    hyp: &Hypothesis,
    ranked: &[(Symbol, usize)],
    (scene, state, cube): (&Scene, &State, Symbol),
    options: &faber_world::Options,
    accept: &dyn Fn(Symbol, &faber_world::SolvedPose) -> bool,
) -> Option<(Symbol, faber_world::SolvedPose)> {
    // (score, literals kept, slack) of the best so far, compared in turn.
    let mut best: Option<(Symbol, (usize, usize, f64), faber_world::SolvedPose)> = None;
    for &(t, score) in ranked {
        if best.as_ref().is_some_and(|(_, b, _)| score < b.0) {
            break;
        }
        let Some(tool) = d.tools.iter().find(|x| x.name == t) else {
            continue;
        };
        let Some(handle) = tool.parts.first() else {
            continue;
        };
        // The robot chooses among the tools it sees: an offered tool of
        // which the state shows no part (out of view, or left out by
        // perception as in doubt) is not picked up.
        let seen = tool
            .parts
            .iter()
            .any(|p| state.extents.iter().any(|(o, _)| *o == p.object));
        if !seen {
            continue;
        }
        let atom = Term::Compound(
            hyp.concept,
            vec![Term::Atom(handle.object), Term::Atom(cube)],
        );
        let Ok(p) = faber_world::pose_for(d, scene, hyp, atom, tool, state.clone(), options) else {
            continue;
        };
        if !accept(t, &p) {
            continue;
        }
        let key = (score, p.solution.kept.len(), p.solution.slack);
        let better = best.as_ref().is_none_or(|(_, b, _)| {
            (key.0, key.1) > (b.0, b.1) || ((key.0, key.1) == (b.0, b.1) && key.2 > b.2 + 1e-9)
        });
        if better {
            best = Some((t, key, p));
        }
    }
    best.map(|(t, _, p)| (t, p))
}

/// Runs one attempt (a repeat of a trial): plans `scenario`'s problem in
/// `d` (the trial's domain), executes the plan through `backend` with
/// `hypothesis` for the `solve` poses (at its examples' yaws), and judges the state
/// observed at its end by the scenario's success test. Also returns the
/// state the pose was solved in, with the tool's parts where the solver
/// put them (the example's state), when a pose was solved. A world that
/// cannot run the plan at all (not reset, no robot, no problem) is an
/// error, not a repeat: nothing is learned from it.
pub fn attempt(
    d: &Domain,
    scenario: &Scenario,
    hypothesis: &Hypothesis,
    backend: &mut dyn Backend,
    seed: u64,
    turned: Option<f64>,
) -> Result<(Repeat, Option<State>), WorldError> {
    let failed = |stop: Stop| {
        Ok((
            Repeat {
                seed,
                success: false,
                stop: Some(stop),
                pose: None,
                moved: None,
            },
            None,
        ))
    };
    let problem = scenario.problem().unwrap_or(0);
    let p = d
        .problems
        .get(problem)
        .ok_or(WorldError::NoProblem(problem))?;
    let steps = match faber_plan::plan(d, p, &faber_plan::Options::default()) {
        Ok(r) => match r.outcome {
            faber_plan::Outcome::Solved(steps) => steps,
            o => {
                return failed(Stop::NoPlan {
                    reason: o.reason().unwrap_or_default(),
                });
            }
        },
        Err(e) => {
            return failed(Stop::NoPlan {
                reason: format!("cannot ground: {e}"),
            });
        }
    };
    let mut options = execute_options(seed, backend.actuator_noise());
    if let Some(yaw) = turned {
        turn_to(&mut options, yaw);
    }
    let trace: Trace = faber_world::execute(
        d,
        problem,
        &steps,
        backend,
        std::slice::from_ref(hypothesis),
        &options,
    )?;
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
    let stop = trace.stop.as_ref().map(|s| {
        let step = s.step + 1;
        match &s.reason {
            Halt::Failed(f) => Stop::Failed {
                step,
                cause: f.clone(),
            },
            Halt::NoPose { .. } => Stop::NoPose { step },
            other => Stop::Halted {
                step,
                reason: other.shown(d).to_string(),
            },
        }
    });
    let success = trace.stop.is_none()
        && backend
            .observe()
            .ok()
            .is_some_and(|st| scenario.success(&st));
    let moved = if trace.stop.is_none() {
        target_moved(d, problem, scenario, backend)
    } else {
        None
    };
    Ok((
        Repeat {
            seed,
            success,
            stop,
            pose: solved.map(|p| [p.solution.x, p.solution.y, p.solution.yaw]),
            moved,
        },
        example_state,
    ))
}

/// How far the scenario's target moved: from its placement in the
/// problem's scene to its extent's centre in the world's true state now.
fn target_moved(
    d: &Domain,
    problem: usize,
    scenario: &Scenario,
    backend: &dyn Backend,
) -> Option<f64> {
    let target = scenario.target()?;
    let scene = faber_world::scene_of(d, problem).ok()?;
    let placed = scene.placements.iter().find(|p| p.object == target)?;
    let truth = backend.ground_truth()?;
    let (_, e) = truth.extents.iter().find(|(o, _)| *o == target)?;
    let [x, y] = e.centre();
    Some((x - placed.position[0]).hypot(y - placed.position[1]))
}

/// A trial's physics: the situation seen, the experiment's tool, and the
/// repeats run in parallel. `guess` is which carried guess the experiment
/// makes (None when the hypothesis is not carried, see
/// [`crate::experiment`]); `fit` tries the guesses in turn until one lets
/// an offered tool be placed.
#[derive(Clone, Copy)]
pub(super) struct Trial<'a> {
    /// The trial's number.
    pub trial: u32,
    /// Its medium.
    pub medium: Medium,
    /// Its scene (the cube at its place, the offered tools).
    pub scene: &'a Scene,
    /// The tools offered.
    pub offered: &'a [Symbol],
    /// The guess the experiment makes, when carried.
    pub guess: Option<usize>,
    /// Whether the guesses are tried in turn.
    pub fit: bool,
}

/// Runs `t`'s physics in `worlds`.
pub(super) fn physics(
    setup: &Setup,
    bg: &mut Background,
    hyp: &Hypothesis,
    worlds: &dyn Worlds,
    t: Trial,
) -> Result<TrialOutcome, RunError> {
    let scenario = &setup.scenario;
    let Some(cube) = scenario.target() else {
        return Ok(TrialOutcome {
            tool: None,
            repeats: vec![],
            state: None,
            warnings: vec![],
            turned: None,
        });
    };
    // The situation as the robot sees it before it acts, and the
    // experiment for it.
    let mut look = worlds.backend(t.medium);
    let situation = look
        .reset(t.scene, mix(setup.seed, u64::from(t.trial), 3))
        .and_then(|()| look.observe());
    let noise = look.actuator_noise();
    let warnings = look.observation_warnings();
    let Some((hyp, tool, turned)) =
        experiment_tool(setup, bg, hyp, (&situation, noise), cube, t, look.as_ref())
            .map_err(RunError::Learn)?
    else {
        return Ok(TrialOutcome {
            tool: None,
            repeats: vec![],
            state: None,
            warnings,
            turned: None,
        });
    };
    let hyp = &hyp;
    let mut d = scenario.trial_domain(t.scene.clone(), tool);
    // The hypothesis' variable names live in the learner's symbol table.
    d.symbols = bg.domain().symbols.clone();
    let task = scenario.task();
    let n = match t.medium {
        Medium::Sim => task.map_or(1, |x| x.repeats.max(1)),
        Medium::Real => 1,
    };
    use rayon::prelude::*;
    let results: Vec<(Repeat, Option<State>)> = (0..n)
        .into_par_iter()
        .map(|j| {
            let mut b = worlds.backend(t.medium);
            let seed = mix(setup.seed, u64::from(t.trial), 100 + u64::from(j));
            attempt(&d, scenario, hyp, b.as_mut(), seed, turned)
        })
        .collect::<Result<_, _>>()
        .map_err(RunError::World)?;
    let state = results
        .iter()
        .find_map(|(_, s)| s.as_ref().filter(|s| scenario.shows(s)))
        .map(|s| super::portable(&d, s));
    Ok(TrialOutcome {
        tool: Some(scenario.domain().name(tool).to_string()),
        repeats: results.into_iter().map(|(r, _)| r).collect(),
        state,
        warnings,
        turned,
    })
}

/// The experiment in the `situation` seen: the hypothesis carried with the
/// trial's guess (then, with `fit`, the others in turn) and the tool
/// chosen for it, at a yaw its examples show; when none fits so, in a
/// simulator's trial, a tool turned to another of the solver's yaws that
/// `look` (the world the situation was seen in) can reach
/// ([`choose_turned`]), with that yaw.
/// None when no offered tool fits any guess tried at any yaw.
fn experiment_tool(
    setup: &Setup,
    bg: &mut Background,
    hyp: &Hypothesis,
    (situation, noise): (&Result<State, faber_world::WorldError>, Option<f64>),
    cube: Symbol,
    t: Trial,
    look: &dyn Backend,
) -> Result<Option<(Hypothesis, Symbol, Option<f64>)>, LearnError> {
    let guesses: Vec<Option<usize>> = match (situation, t.guess) {
        (Ok(_), Some(g)) if t.fit => (0..experiment::GUESSES).map(|k| Some(g + k)).collect(),
        (Ok(_), Some(g)) => vec![Some(g)],
        _ => vec![None],
    };
    let first = mix(setup.seed, u64::from(t.trial), 100);
    let options = execute_options(first, noise);
    let mut tried: Vec<(Clause, Clause)> = vec![];
    let mut hyps: Vec<Hypothesis> = vec![];
    for g in guesses {
        let h = match (situation, g) {
            (Ok(state), Some(g)) => experiment::carry(bg, hyp, cube, state, g)?.0,
            _ => hyp.clone(),
        };
        // Guesses that carry hs and hg alike are one experiment.
        let carried = (h.hs.clone(), h.hg.clone());
        if tried.contains(&carried) {
            continue;
        }
        tried.push(carried);
        let seen = situation.as_ref().ok();
        if let Some(tool) = choose_tool(bg, &h, t.offered, t.scene, seen, cube, &options)? {
            return Ok(Some((h, tool, None)));
        }
        hyps.push(h);
    }
    // Turning is an experiment of the simulator's trials: in the world a
    // tool is tried only at a yaw an example has shown.
    let (Ok(state), Medium::Sim) = (situation, t.medium) else {
        return Ok(None);
    };
    for h in hyps {
        let ranked = select::ranked(bg, &h.hs, &h.hg, t.offered)?;
        let turned = choose_turned(
            bg.domain(),
            &h,
            &ranked,
            (t.scene, state, cube),
            &options,
            look,
        );
        if let Some((tool, [_, _, yaw])) = turned {
            return Ok(Some((h, tool, Some(yaw))));
        }
    }
    Ok(None)
}

/// `options` with the solver's candidates cut to `yaw` alone, whatever
/// the examples show: an experiment that turned its tool.
fn turn_to(options: &mut faber_world::Options, yaw: f64) {
    options.seen_yaws = false;
    options.solver.yaws = vec![yaw];
}

/// The yaws a tool is turned to when none of those `hyp`'s examples (or
/// the domain's demonstrations) show lets a tool be placed: the solver's
/// other candidates, in their order.
pub fn unseen_yaws(d: &Domain, hyp: &Hypothesis, options: &faber_world::Options) -> Vec<f64> {
    let candidates = &options.solver.yaws;
    let seen = faber_world::yaw::seen_yaws(d, hyp, candidates);
    candidates
        .iter()
        .copied()
        .filter(|y| !seen.contains(y))
        .collect()
}

/// The experiment that turns its tool: at each unseen yaw in turn
/// ([`unseen_yaws`]), the tool [`placeable`] chooses among `ranked` with
/// the solver's candidates cut to that yaw, among those `look` does not
/// say the arm cannot take there ([`Backend::reachable`]: a pose the arm
/// cannot reach would only teach that the arm is short); with its pose
/// (x, y, yaw). A yaw that succeeds becomes a yaw an example shows, so
/// later trials place tools at it as at the teacher's. `d` is the
/// learner's domain.
pub fn choose_turned(
    d: &Domain,
    hyp: &Hypothesis,
    ranked: &[(Symbol, usize)],
    situation: (&Scene, &State, Symbol),
    options: &faber_world::Options,
    look: &dyn Backend,
) -> Option<(Symbol, [f64; 3])> {
    let pose = |p: &faber_world::SolvedPose| [p.solution.x, p.solution.y, p.solution.yaw];
    let reached =
        |t: Symbol, p: &faber_world::SolvedPose| look.reachable(t, pose(p)) != Some(false);
    unseen_yaws(d, hyp, options).into_iter().find_map(|yaw| {
        let mut turned = options.clone();
        turn_to(&mut turned, yaw);
        placed(d, hyp, ranked, situation, &turned, &reached).map(|(t, p)| (t, pose(&p)))
    })
}
