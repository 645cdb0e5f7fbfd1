//! `faber sim DOMAIN`: one trial in the simulated world. The domain's
//! problem is planned and the plan executed through the simulator
//! (`faber_world::execute` on a `faber_sim::sim::Sim`), each `solve`
//! argument solved with the concept's hypothesis; or, with `--pose`, every
//! `solve` argument given that pose instead (no hypothesis needed, whatever
//! the domain's actions and behaviours are). The report: each step and behaviour call with its outcome, each
//! solved pose with the literals kept and dropped, whether the problem's
//! goal holds (the scenario's success test: on the perceived final state,
//! which decides, and on the true one beside it), the objects the plan
//! does not name that the trial moved (a neighbour the pulled tool knocked
//! aside, by the world's truth: `report::knocked`), the perceived and
//! true extents after the trial with their error, the trajectory digest,
//! the simulated time and the wall time. A plan with a `solve` argument
//! the hypotheses cannot solve is refused before the physics runs.
//!
//! Progress goes to standard error, a line per behaviour as the physics
//! runs. Exit codes: 0 the trial ran and its goal holds as seen, 1 a
//! finding (a behaviour failed, no pose, no plan, the goal not reached, or
//! errors in the
//! input), 2 a usage problem.

mod report;

use super::Exit;
use crate::progress::{progress, progressln};
use crate::setup::{self, world_error};
use faber_compiler::ir::{Domain, Hypothesis, Scene, State};
use faber_learn::scenario::Scenario;
use faber_sim::sim::{GripModel, Options as SimOptions, Sim};
use faber_world::{Backend, Call, CallOutcome, Halt, Pose, Shown, Trace, WorldError};
use report::{ShownStep, TrialReport};
use std::path::PathBuf;
use std::time::Instant;

/// Arguments of `faber sim`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
    faber sim domains/tube_pull --seed 3\n  \
    faber sim domains/tube_pull --tool hook_n3 --place right_back --image out/\n  \
    faber sim domains/tube_pull --seed 3 --svg pose.svg\n  \
    faber sim domains/tube_pull --tool hook_n3 --pose 0.015,0.562,0 --json\n  \
    faber sim domains/tube_pull --tool hook_n3 --pose 0.007,0.570,0 --grip friction\n\n\
    The hypothesis for each `solve` argument comes from --hypothesis, else\n\
    the domain's own `hypothesis` items, else expected/final.fab beside the\n\
    domain. The wall time is printed last, on its own line.")]
pub struct Args {
    /// The domain: a `.fab` file, or a folder holding one named after it.
    pub domain: PathBuf,
    /// Run in this scene (default: the problem's, else the domain's first).
    #[arg(long, value_name = "S")]
    pub scene: Option<String>,
    /// The problem to plan (default: the domain's first).
    #[arg(long, value_name = "P")]
    pub problem: Option<String>,
    /// Use only this tool: the problem's other tools are taken off the table.
    #[arg(long, value_name = "T")]
    pub tool: Option<String>,
    /// Move the cube to this place first (the domain's `place_centre` facts).
    #[arg(long, value_name = "P")]
    pub place: Option<String>,
    /// Skip the solver: every `solve` argument of the plan is this pose,
    /// the handle's centre at X,Y (metres) with YAW (degrees).
    #[arg(long, value_name = "X,Y,YAW", allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// The seed of every random draw (noise, the solver's literal order).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// A file that `use`s the domain and defines the concept's `hypothesis`.
    #[arg(long, value_name = "FILE.fab")]
    pub hypothesis: Option<PathBuf>,
    /// Write before.png and after.png into this folder: the camera's view
    /// with the perceived extents drawn and named, labelled with the tool,
    /// the pose and the outcome (compressed PNG).
    #[arg(long, value_name = "DIR")]
    pub image: Option<PathBuf>,
    /// Write a top-down SVG of the solved pose over the scene the robot
    /// perceived: the tool's parts where the solver put them, the tube,
    /// the cube and the other objects seen, the outcome in the title.
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
    /// Solve poses in the true state instead of the perceived one (to tell
    /// perception's errors from the physics').
    #[arg(long)]
    pub no_perception: bool,
    /// How a grasp holds the tool: `welded` (a fixed joint once both
    /// fingers touch it: the default, and what `learn`, `eval` and `study`
    /// use) or `friction` (the pads' friction: the tool can slip and turn
    /// in the hand, the grip is lost when the pads touch nothing of it, the
    /// placement is lowered as a guarded move on the wrist's load).
    #[arg(long, value_name = "welded|friction", default_value = "welded", value_parser = ["welded", "friction"])]
    pub grip: String,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber sim`.
pub fn run(args: &Args) -> Exit {
    match trial(args) {
        Ok(e) | Err(e) => e,
    }
}

/// What a trial did, for the report.
struct Done {
    steps: Vec<ShownStep>,
    /// The step it stopped at and why.
    stop: Option<(usize, String)>,
    /// The true state once the world was reset (before the plan ran).
    initial: Option<State>,
    /// The objects the plan names (the tool it uses, the target, …).
    named: Vec<faber_compiler::ir::Symbol>,
}

/// The scenario of the command line (the problem and scene named, only
/// `--tool` on the table, the cube at `--place`) and its problem.
fn scenario(args: &Args, d: Domain) -> Result<(Scenario, usize), Exit> {
    let mut s = Scenario::of_problem(d, args.problem.as_deref(), args.scene.as_deref())
        .map_err(setup::scenario_error)?;
    let problem = s.problem_or_err().map_err(setup::scenario_error)?;
    if let Some(t) = &args.tool {
        s.restrict_tools(t).map_err(setup::scenario_error)?;
    }
    if let Some(p) = &args.place {
        s.place_target(p).map_err(setup::scenario_error)?;
    }
    Ok((s, problem))
}

fn trial(args: &Args) -> Result<Exit, Exit> {
    let start = Instant::now();
    let json = args.json;
    if json {
        crate::document::begin("sim");
    }
    let (path, d, sources) = super::compile_world_domain(&args.domain, json)?;
    let (mut scenario, problem) = scenario(args, d)?;
    let hypotheses = setup::hypotheses(
        scenario.domain_mut(),
        &path,
        args.hypothesis.as_deref(),
        json,
    )?;
    let urdf = setup::robot(&sources, &scenario, &path, json)?;
    let d = scenario.domain();
    let scene = scenario.scene().clone();
    let pose = args
        .pose
        .as_deref()
        .map(setup::parse_pose)
        .transpose()
        .map_err(super::usage)?;
    let options = SimOptions {
        perceive: !args.no_perception,
        grip: if args.grip == "friction" {
            GripModel::Friction
        } else {
            GripModel::Welded
        },
        ..SimOptions::default()
    };
    let mut sim = Sim::new(d.clone(), urdf.clone(), options);
    let before = match &args.image {
        Some(_) => {
            let mut first = Sim::new(d.clone(), urdf.clone(), options);
            first.reset(&scene, args.seed).map_err(world_error)?;
            first.perceive_view().map_err(world_error)?
        }
        None => None,
    };
    let done = planned(d, problem, args, &hypotheses, pose, &mut sim)?;
    let truth = sim.ground_truth();
    let after = sim.perceive_view().map_err(world_error)?;
    let simulated = sim.steps() as f64 * faber_sim::world::DT;
    let report = TrialReport {
        domain: path.display().to_string(),
        scene: d.name(scene.name).to_string(),
        problem: d.name(d.problems[problem].name).to_string(),
        seed: args.seed,
        steps: done.steps,
        stop: done.stop,
        seen: judged(
            &scenario,
            after.as_ref().map(|(_, p)| &p.state).or(truth.as_ref()),
        ),
        truth: judged(&scenario, truth.as_ref()),
        rows: report::compare(d, truth.as_ref(), after.as_ref().map(|(_, p)| &p.state)),
        knocked: report::knocked(d, done.initial.as_ref(), truth.as_ref(), &done.named),
        warnings: after
            .as_ref()
            .map(|(_, p)| p.warnings.clone())
            .unwrap_or_default(),
        digest: sim.digest(),
        physics_steps: sim.steps(),
        simulated,
        wall: start.elapsed().as_secs_f64(),
    };
    if let Some(dir) = &args.image {
        let caption = report::caption(d, &report);
        report::write_images(d, dir, &scene, before.as_ref(), after.as_ref(), &caption)?;
    }
    if let Some(file) = &args.svg {
        let seen = after.as_ref().map(|(_, p)| &p.state);
        let drawing = report::pose_drawing(d, &report, seen.or(truth.as_ref()));
        super::write_output(Some(file), &crate::svg::render(&drawing)).map_err(super::usage)?;
    }
    if json {
        crate::document::finish(report.json(d));
    } else {
        report.print(d);
    }
    let ok = report.stop.is_none() && report.achieved();
    Ok(if ok { Exit::Ok } else { Exit::Finding })
}

/// The problem's goal judged on `state` (none: the world shows no state).
fn judged(
    scenario: &Scenario,
    state: Option<&State>,
) -> Result<faber_learn::scenario::Judgement, String> {
    let state = state.ok_or_else(|| "the world shows no state".to_string())?;
    scenario.judge(state).map_err(|e| e.to_string())
}

/// The simulator with a progress line on standard error per behaviour.
struct Progress<'a> {
    sim: &'a mut Sim,
    domain: &'a Domain,
    /// The true state right after the reset (for what the trial moved).
    initial: Option<State>,
}

impl Backend for Progress<'_> {
    fn reset(&mut self, scene: &Scene, seed: u64) -> Result<(), WorldError> {
        self.sim.reset(scene, seed)?;
        self.initial = self.sim.ground_truth();
        Ok(())
    }
    fn observe(&mut self) -> Result<State, WorldError> {
        self.sim.observe()
    }
    fn perform(&mut self, call: &Call) -> Result<CallOutcome, WorldError> {
        progress!("sim: {} …", call.shown(self.domain));
        let out = self
            .sim
            .perform(call)
            .inspect_err(|e| progressln!(" {e}"))?;
        progressln!(
            " {} (at {:.2} s simulated)",
            out.shown(self.domain),
            self.sim.steps() as f64 * faber_sim::world::DT
        );
        Ok(out)
    }
    fn behaviours(&self) -> Vec<String> {
        self.sim.behaviours()
    }
    fn ground_truth(&self) -> Option<State> {
        self.sim.ground_truth()
    }
}

/// Plans the problem and executes the plan, each `solve` argument at
/// `pose` when one is given, else solved from the hypotheses.
fn planned(
    d: &Domain,
    problem: usize,
    args: &Args,
    hypotheses: &[Hypothesis],
    pose: Option<Pose>,
    sim: &mut Sim,
) -> Result<Done, Exit> {
    let p = &d.problems[problem];
    let report = faber_plan::plan(d, p, &faber_plan::Options::default())
        .map_err(|e| super::usage(format!("cannot ground problem `{}`: {e}", d.name(p.name))))?;
    let Some(steps) = report.outcome.plan() else {
        let why = report.outcome.reason().unwrap_or_default();
        return Err(super::finding(format!(
            "no plan for `{}`: {why}",
            d.name(p.name)
        )));
    };
    // Refused before any physics runs: a step the plan cannot solve.
    if pose.is_none()
        && let Some((i, concept)) = faber_world::unsolvable(d, steps, hypotheses)
    {
        return Err(super::usage(format!(
            "step {} `{}` solves `{}`, which has no hypothesis: give one with --hypothesis FILE, or a pose with --pose X,Y,YAW",
            i + 1,
            steps[i].text(d),
            d.name(concept)
        )));
    }
    let options = faber_world::Options {
        seed: args.seed,
        solver: faber_solve::Options::default(),
        pose,
        seen_yaws: true,
    };
    let mut backend = Progress {
        sim,
        domain: d,
        initial: None,
    };
    let trace = faber_world::execute(d, problem, steps, &mut backend, hypotheses, &options)
        .map_err(world_error)?;
    let mut done = shown_trace(d, &trace);
    done.initial = backend.initial.take();
    done.named = steps.iter().flat_map(|s| s.args.iter().copied()).collect();
    Ok(done)
}

/// The trace's steps as text, and where and why it stopped.
fn shown_trace(d: &Domain, trace: &Trace) -> Done {
    let steps = trace
        .steps
        .iter()
        .map(|s| ShownStep {
            text: s.step.text(d),
            calls: s.calls.clone(),
        })
        .collect();
    let stop = trace.stop.as_ref().map(|s| {
        let hint = match s.reason {
            Halt::NoHypothesis(_) => " (give one with --hypothesis FILE)",
            _ => "",
        };
        (s.step, format!("{}{hint}", s.reason.shown(d)))
    });
    Done {
        steps,
        stop,
        initial: None,
        named: vec![],
    }
}
