//! `faber demo DOMAIN --tool T [--place P] [--pose X,Y,YAW] -o FILE.fab`: a
//! teacher's demonstration recorded in simulation. The arm grasps the tool
//! and places it (at `--pose`, else where the solver puts it from the
//! hypothesis, as `faber sim` does), the camera looks, and the file gets
//! the perceived state and a `demo` block naming the placing action.

use super::Exit;
use super::sim::{
    choose_problem, choose_scene, hypotheses, move_cube, parse_pose, restrict_tools, world_error,
};
use clap::Parser;
use faber_compiler::ir::Hypothesis;
use faber_driver::{FsLoader, write_atomic};
use faber_sim::sim::{Options as SimOptions, Sim};
use faber_world::{Arg, Backend, Call, Outcome};
use std::path::PathBuf;

/// How many views `faber demo` takes at most to see the placed tool.
const VIEWS: usize = 10;

/// Arguments of `faber demo`.
#[derive(Debug, Parser)]
#[command(after_help = "Examples:\n  \
    faber demo domains/tube_pull --tool hook_n3 --place right_back -o demos/teacher.fab\n  \
    faber demo domains/tube_pull --tool hook_n4 --place left_back --pose -0.015,0.562,0 -o left.fab\n\n\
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
}

/// Runs `faber demo`.
pub fn run(args: &Args) -> Exit {
    match go(args) {
        Ok(e) | Err(e) => e,
    }
}

fn go(args: &Args) -> Result<Exit, Exit> {
    let (path, mut d, sources) = super::compile_world_domain(&args.domain, false)?;
    let problem = choose_problem(&d, None)?;
    let scene_index = choose_scene(&mut d, problem, None)?;
    restrict_tools(&mut d, problem, &args.tool)?;
    if let Some(p) = &args.place {
        move_cube(&mut d, scene_index, p)?;
    }
    let tool = d
        .symbols
        .get(&args.tool)
        .ok_or_else(|| super::usage(format!("the domain has no tool `{}`", args.tool)))?;
    let scene = d.scenes[scene_index].clone();
    let urdf = faber_driver::robot_urdf(&sources, &FsLoader::new(), &scene, &path)
        .map_err(|e| super::report(&sources, e, false))?;
    // The action that adds the learning task's concept: the one shown.
    let concept = d
        .learning
        .first()
        .and_then(|t| d.predicates.get(t.concept.0 as usize))
        .map(|p| p.name)
        .or_else(|| d.symbols.get("tool_pose"));
    let action = d
        .actions
        .iter()
        .position(|a| {
            a.add
                .iter()
                .any(|e| e.key().is_some_and(|(f, _)| Some(f) == concept))
        })
        .ok_or_else(|| {
            super::usage("the domain has no action that adds the learning task's concept")
        })?;
    let mut sim = Sim::new(d.clone(), urdf, SimOptions::default());
    match &args.pose {
        Some(p) => {
            let pose = parse_pose(p).map_err(super::usage)?;
            sim.reset(&scene, args.seed).map_err(world_error)?;
            let call = |b: &str, a: Vec<Arg>| -> Result<Call, Exit> {
                Ok(Call {
                    behaviour: d.symbols.get(b).ok_or_else(|| {
                        super::usage(format!("the domain has no behaviour `{b}`"))
                    })?,
                    args: a,
                })
            };
            for c in [
                call("grasp", vec![Arg::Object(tool)])?,
                call("place_tool", vec![Arg::Object(tool), Arg::Pose(pose)])?,
            ] {
                eprintln!("demo: {} …", d.name(c.behaviour));
                if let Outcome::Failed(f) = sim.perform(&c) {
                    eprintln!("faber: the teacher's {} failed: {f:?}", d.name(c.behaviour));
                    return Err(Exit::Finding);
                }
            }
        }
        None => {
            let (hyps, file) = hypotheses(&d, &path, args.hypothesis.as_deref(), false)?;
            let hyps: Vec<Hypothesis> = match file {
                Some((h, symbols)) => h
                    .iter()
                    .map(|h| h.translated(&symbols, &mut d.symbols))
                    .collect(),
                None => hyps,
            };
            let p = &d.problems[problem];
            let report = faber_plan::plan(&d, p, &faber_plan::Options::default())
                .map_err(|e| super::usage(format!("cannot ground the problem: {e}")))?;
            let Some(steps) = report.outcome.plan() else {
                eprintln!("faber: no plan for the domain's problem");
                return Err(Exit::Finding);
            };
            // The plan up to the step that places the tool.
            let upto = steps
                .iter()
                .position(|s| s.schema == action)
                .map_or(steps.len(), |i| i + 1);
            let options = faber_world::Options {
                seed: args.seed,
                solver: faber_solve::Options::default(),
            };
            eprintln!("demo: running the plan up to the placing step …");
            let trace =
                faber_world::execute(&d, problem, &steps[..upto], &mut sim, &hyps, &options)
                    .map_err(world_error)?;
            if let Some(stop) = &trace.stop {
                eprintln!(
                    "faber: the teacher's placement failed at step {}: {:?}",
                    stop.step + 1,
                    stop.reason
                );
                return Err(Exit::Finding);
            }
        }
    }
    // The teacher's tool touches the cube, perception's weakest case under
    // noise: look again (fresh noise) until its parts are seen.
    let parts: Vec<_> = d
        .tools
        .iter()
        .find(|t| t.name == tool)
        .map(|t| t.parts.iter().map(|p| p.object).collect())
        .unwrap_or_default();
    let mut state = sim.observe().map_err(world_error)?;
    for _ in 0..VIEWS {
        if parts
            .iter()
            .all(|p| state.extents.iter().any(|(o, _)| o == p))
        {
            break;
        }
        state = sim.observe().map_err(world_error)?;
    }
    if !parts
        .iter()
        .all(|p| state.extents.iter().any(|(o, _)| o == p))
    {
        eprintln!(
            "faber: perception did not find all of {}'s parts in {VIEWS} views; the demonstration is not written",
            args.tool
        );
        return Err(Exit::Finding);
    }
    let handle = d
        .tools
        .iter()
        .find(|t| t.name == tool)
        .and_then(|t| t.parts.first())
        .map(|p| d.name(p.object).to_string())
        .unwrap_or_default();
    let schema = &d.actions[action];
    let cube = scene
        .placements
        .iter()
        .find(|p| p.mass.is_some() && p.shape == faber_compiler::ir::Shape::Box)
        .map(|p| d.name(p.object).to_string())
        .unwrap_or_else(|| "cube".into());
    let params: Vec<String> = schema
        .params
        .iter()
        .map(|p| {
            let sort = d.name(d.sort(p.sort).name);
            match sort {
                "tool" => args.tool.clone(),
                "part" => handle.clone(),
                _ => cube.clone(),
            }
        })
        .collect();
    let name = &args.name;
    let mut text = format!(
        "% A teacher's demonstration recorded in simulation by `faber demo` (seed {}):\n\
         % {} placed by the arm, then seen by the scene's camera.\nuse \"{}\";\n\n\
         state {name}_placed {{\n",
        args.seed,
        args.tool,
        super::learn::relative(&args.output, &path)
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
        d.name(scene.name),
        d.name(schema.name),
        params.join(", ")
    ));
    if let Some(parent) = args.output.parent()
        && !parent.as_os_str().is_empty()
    {
        std::fs::create_dir_all(parent)
            .map_err(|e| super::usage(format!("{}: {e}", parent.display())))?;
    }
    write_atomic(&args.output, &text).map_err(super::usage)?;
    eprintln!("wrote {}", args.output.display());
    Ok(Exit::Ok)
}
