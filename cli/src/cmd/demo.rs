//! `faber demo DOMAIN --tool T [--place P] [--pose X,Y,YAW] -o FILE.fab`: a
//! teacher's demonstration recorded in simulation. The arm grasps the tool
//! and places it (at `--pose`, else where the solver puts it from the
//! hypothesis, as `faber sim` does), the camera looks, and the file gets
//! the perceived state and a `demo` block naming the placing action.

use super::Exit;
use crate::progress::progressln;
use crate::setup::{self, world_error};
use clap::Parser;
use faber_compiler::ir::{Domain, State, Symbol};
use faber_driver::write_atomic;
use faber_learn::scenario::Scenario;
use faber_sim::sim::{Options as SimOptions, Sim};
use faber_world::{Backend, Shown};
use std::path::{Path, PathBuf};

/// How many views `faber demo` takes at most to see the placed tool.
const VIEWS: usize = 10;

/// Arguments of `faber demo`.
#[derive(Debug, Parser)]
#[command(after_help = "Examples:\n  \
    faber demo domains/tube_pull --tool hook_n3 --place right_back -o demos/teacher.fab\n  \
    faber demo domains/tube_pull --tool hook_n4 --place left_back --pose -0.015,0.562,0 -o left.fab\n  \
    faber demo domains/tube_pull --tool hook_n3 -o demos/teacher.fab --json\n\n\
    The written file `use`s the domain, holds `state NAME_placed { … }` (what the\n\
    camera saw with the tool placed) and `demo NAME { scene …; action …; state …; }`;\n\
    a `learn … from NAME { … }` block in it (or in a file that uses it) learns from it.")]
pub struct Args {
    /// The domain: a `.fab` file, or a folder holding one named after it.
    pub domain: PathBuf,
    /// The tool the teacher uses.
    #[arg(long, value_name = "T")]
    pub tool: String,
    /// Move the cube to this place first (the domain's `place_centre` facts).
    #[arg(long, value_name = "P")]
    pub place: Option<String>,
    /// Place the handle's centre at X,Y (metres) with YAW (degrees) instead
    /// of solving the pose from the hypothesis.
    #[arg(long, value_name = "X,Y,YAW", allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// A file that `use`s the domain and defines the concept's hypothesis
    /// (for the solved pose; default as `faber sim`).
    #[arg(long, value_name = "FILE.fab")]
    pub hypothesis: Option<PathBuf>,
    /// The demonstration's name.
    #[arg(long, default_value = "recorded")]
    pub name: String,
    /// The seed of the noise.
    #[arg(long, default_value_t = 0)]
    pub seed: u64,
    /// Where the demonstration goes.
    #[arg(short, long, value_name = "FILE.fab")]
    pub output: PathBuf,
    /// Print a JSON document: the file written, the tool, the action shown
    /// and the state the camera saw.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber demo`.
pub fn run(args: &Args) -> Exit {
    match go(args) {
        Ok(e) | Err(e) => e,
    }
}

/// The action a demonstration shows (see `go`).
fn shown_action(d: &Domain) -> Option<usize> {
    let concept = match d.learning.first() {
        Some(t) => Some(d.predicates.get(t.concept.0 as usize)?.name),
        None => None,
    };
    d.actions.iter().position(|a| match concept {
        Some(c) => a.add.iter().any(|e| e.key().is_some_and(|(f, _)| f == c)),
        None => a.does.iter().any(|call| {
            call.args
                .iter()
                .any(|x| matches!(x, faber_compiler::ir::BehaviourArg::Solve(_)))
        }),
    })
}

fn go(args: &Args) -> Result<Exit, Exit> {
    if args.json {
        crate::document::begin("demo");
    }
    let (path, d, sources) = super::compile_world_domain(&args.domain, args.json)?;
    let mut scenario = Scenario::of_problem(d, None, None).map_err(setup::scenario_error)?;
    let problem = scenario.problem_or_err().map_err(setup::scenario_error)?;
    let tool = scenario
        .restrict_tools(&args.tool)
        .map_err(setup::scenario_error)?;
    if let Some(p) = &args.place {
        scenario.place_target(p).map_err(setup::scenario_error)?;
    }
    let urdf = setup::robot(&sources, &scenario, &path, args.json)?;
    // The action shown: the one that adds the learning task's concept;
    // without a learning task, the first whose behaviour solves a literal
    // (`does: place_tool(t, solve c(…))`), and its literal is the concept.
    let d = scenario.domain();
    let action = shown_action(d).ok_or_else(|| {
        super::usage(if d.learning.is_empty() {
            "the domain has no action whose behaviour solves a literal (`does: b(…, solve c(…))`) to demonstrate"
        } else {
            "the domain has no action that adds the learning task's concept"
        })
    })?;
    let mut sim = Sim::new(d.clone(), urdf, SimOptions::default());
    match &args.pose {
        Some(p) => {
            let pose = setup::parse_pose(p).map_err(super::usage)?;
            by_plan(d, problem, action, (&[], Some(pose)), args.seed, &mut sim)?;
        }
        None => {
            let hyps = setup::hypotheses(
                scenario.domain_mut(),
                &path,
                args.hypothesis.as_deref(),
                args.json,
            )?;
            let d = scenario.domain();
            by_plan(d, problem, action, (&hyps, None), args.seed, &mut sim)?;
        }
    }
    let d = scenario.domain();
    let state = look(d, tool, &args.tool, &mut sim)?;
    let text = source(args, &path, &scenario, tool, action, &state);
    super::make_folder_of(&args.output).map_err(super::usage)?;
    write_atomic(&args.output, &text).map_err(super::usage)?;
    eprintln!("wrote {}", args.output.display());
    if args.json {
        let seen: serde_json::Map<String, serde_json::Value> = state
            .extents
            .iter()
            .map(|(o, e)| {
                (
                    d.name(*o).to_string(),
                    serde_json::json!([e.xmin, e.ymin, e.xmax, e.ymax]),
                )
            })
            .collect();
        crate::document::finish(serde_json::json!({
            "output": args.output.display().to_string(),
            "demo": args.name,
            "tool": args.tool,
            "action": d.name(d.actions[action].name),
            "seed": args.seed,
            "state": seen,
        }));
    }
    Ok(Exit::Ok)
}

/// The teacher runs the problem's plan up to the step of `action` (the
/// one that places the tool), at `pose` when one is given, else solving
/// the pose with `hyps`.
fn by_plan(
    d: &Domain,
    problem: usize,
    action: usize,
    (hyps, pose): (&[faber_compiler::ir::Hypothesis], Option<faber_world::Pose>),
    seed: u64,
    sim: &mut Sim,
) -> Result<(), Exit> {
    let p = &d.problems[problem];
    let report = faber_plan::plan(d, p, &faber_plan::Options::default())
        .map_err(|e| super::usage(format!("cannot ground the problem: {e}")))?;
    let Some(steps) = report.outcome.plan() else {
        eprintln!("faber: no plan for the domain's problem");
        return Err(Exit::Finding);
    };
    let upto = steps
        .iter()
        .position(|s| s.schema == action)
        .map_or(steps.len(), |i| i + 1);
    let options = faber_world::Options {
        seed,
        solver: faber_solve::Options::default(),
        pose,
        seen_yaws: true,
    };
    progressln!("demo: running the plan up to the placing step …");
    let trace = faber_world::execute(d, problem, &steps[..upto], sim, hyps, &options)
        .map_err(world_error)?;
    if let Some(stop) = &trace.stop {
        eprintln!(
            "faber: the teacher's placement failed at step {}: {}",
            stop.step + 1,
            stop.reason.shown(d)
        );
        return Err(Exit::Finding);
    }
    Ok(())
}

/// What the camera sees with the tool placed. The teacher's tool touches
/// the cube, perception's weakest case under noise: look again (fresh
/// noise) until its parts are seen, at most [`VIEWS`] times.
fn look(d: &Domain, tool: Symbol, name: &str, sim: &mut Sim) -> Result<State, Exit> {
    let parts: Vec<_> = d
        .tools
        .iter()
        .find(|t| t.name == tool)
        .map(|t| t.parts.iter().map(|p| p.object).collect())
        .unwrap_or_default();
    let all_seen = |s: &State| parts.iter().all(|p| s.extents.iter().any(|(o, _)| o == p));
    let mut state = sim.observe().map_err(world_error)?;
    for _ in 0..VIEWS {
        if all_seen(&state) {
            return Ok(state);
        }
        state = sim.observe().map_err(world_error)?;
    }
    if all_seen(&state) {
        return Ok(state);
    }
    eprintln!(
        "faber: perception did not find all of {name}'s parts in {VIEWS} views; the demonstration is not written"
    );
    Err(Exit::Finding)
}

/// The demonstration as faber source: the state seen and the `demo` block
/// naming the placing action with the tool, its handle and the target.
fn source(
    args: &Args,
    path: &Path,
    scenario: &Scenario,
    tool: Symbol,
    action: usize,
    state: &State,
) -> String {
    let d = scenario.domain();
    let handle = d
        .tools
        .iter()
        .find(|t| t.name == tool)
        .and_then(|t| t.parts.first())
        .map(|p| d.name(p.object).to_string())
        .unwrap_or_default();
    let schema = &d.actions[action];
    let cube = scenario
        .target()
        .map_or_else(|| "cube".to_string(), |c| d.name(c).to_string());
    let params: Vec<String> = schema
        .params
        .iter()
        .map(|p| match d.name(d.sort(p.sort).name) {
            "tool" => args.tool.clone(),
            "part" => handle.clone(),
            _ => cube.clone(),
        })
        .collect();
    let name = &args.name;
    let mut text = format!(
        "% A teacher's demonstration recorded in simulation by `faber demo` (seed {}):\n\
         % {} placed by the arm, then seen by the scene's camera.\nuse \"{}\";\n\n\
         state {name}_placed {{\n",
        args.seed,
        args.tool,
        setup::relative(&args.output, path)
    );
    for (o, e) in &state.extents {
        text.push_str(&format!(
            "    {}: ({:.4}, {:.4}, {:.4}, {:.4});\n",
            d.name(*o),
            e.xmin,
            e.ymin,
            e.xmax,
            e.ymax
        ));
    }
    text.push_str(&format!(
        "}}\n\ndemo {name} {{\n    scene {};\n    action {}({});\n    state {name}_placed;\n}}\n",
        d.name(scenario.scene().name),
        d.name(schema.name),
        params.join(", ")
    ));
    text
}
