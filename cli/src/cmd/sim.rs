//! `faber sim DOMAIN`: one trial in the simulated world. The domain's
//! problem is planned and the plan executed through the simulator
//! (`faber_world::execute` on a `faber_sim::sim::Sim`), each `solve`
//! argument solved with the concept's hypothesis; or, with `--pose`, the
//! behaviours `grasp`, `place_tool` and `pull_back` run directly at that
//! pose. The report: each step and behaviour call with its outcome, each
//! solved pose with the literals kept and dropped, whether the cube ended
//! out of the tube (read from its true final pose only), the perceived and
//! true extents after the trial with their error, the trajectory digest,
//! the simulated time and the wall time.
//!
//! Progress goes to standard error, a line per behaviour as the physics
//! runs. Exit codes: 0 the trial ran and the cube is out, 1 a finding (a
//! behaviour failed, no pose, no plan, the cube stayed in, or errors in the
//! input), 2 a usage problem.

use super::Exit;
use faber_compiler::ir::Interner;
use faber_compiler::ir::{self, Domain, Extent, Hypothesis, Scene, State, Symbol, Term};
use faber_driver::{FsLoader, write_atomic};
use faber_sim::perceive::{Class, Perceived, Role, roles};
use faber_sim::sim::{Options as SimOptions, Sim};
use faber_world::{
    Arg, Backend, Call, CallTrace, Failure, Halt, Outcome, Pose, SolvedPose, Trace, WorldError,
};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `faber sim`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
    faber sim domains/tube_pull --seed 3\n  \
    faber sim domains/tube_pull --tool hook_n3 --place right_back --image out/\n  \
    faber sim domains/tube_pull --tool hook_n3 --pose 0.015,0.562,0 --json\n\n\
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
    /// Skip the planner and solver: grasp the tool, place its handle's
    /// centre at X,Y (metres) with YAW (degrees), pull it back.
    #[arg(long, value_name = "X,Y,YAW", allow_hyphen_values = true)]
    pub pose: Option<String>,
    /// The seed of every random draw (noise, the solver's literal order).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// A file that `use`s the domain and defines the concept's `hypothesis`.
    #[arg(long, value_name = "FILE.fab")]
    pub hypothesis: Option<PathBuf>,
    /// Write before.png and after.png (the camera's view with the
    /// perceived extents drawn) into this folder.
    #[arg(long, value_name = "DIR")]
    pub image: Option<PathBuf>,
    /// Solve poses in the true state instead of the perceived one (to tell
    /// perception's errors from the physics').
    #[arg(long)]
    pub no_perception: bool,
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

/// A step as shown: its text and its calls.
struct ShownStep {
    text: String,
    calls: Vec<CallTrace>,
}

/// What a trial did, for the report.
struct Report {
    steps: Vec<ShownStep>,
    /// The step it stopped at and why.
    stop: Option<(usize, String)>,
}

fn trial(args: &Args) -> Result<Exit, Exit> {
    let start = Instant::now();
    let json = args.json;
    let (path, mut d, sources) = super::compile_world_domain(&args.domain, json)?;
    let problem = choose_problem(&d, args.problem.as_deref())?;
    let scene_index = choose_scene(&mut d, problem, args.scene.as_deref())?;
    if let Some(t) = &args.tool {
        restrict_tools(&mut d, problem, t)?;
    }
    if let Some(p) = &args.place {
        move_cube(&mut d, scene_index, p)?;
    }
    let (hypotheses, hyp_file) = hypotheses(&d, &path, args.hypothesis.as_deref(), json)?;
    let hypotheses: Vec<Hypothesis> = match hyp_file {
        Some((h, symbols)) => h
            .iter()
            .map(|h| h.translated(&symbols, &mut d.symbols))
            .collect(),
        None => hypotheses,
    };
    let scene = d.scenes[scene_index].clone();
    let loader = FsLoader::new();
    let urdf = faber_driver::robot_urdf(&sources, &loader, &scene, &path)
        .map_err(|e| super::report(&sources, e, json))?;
    let pose = args
        .pose
        .as_deref()
        .map(parse_pose)
        .transpose()
        .map_err(super::usage)?;
    let options = SimOptions {
        perceive: !args.no_perception,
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
    let shown = match pose {
        Some(p) => by_hand(&d, problem, &scene, args, p, &mut sim)?,
        None => planned(&d, problem, args, &hypotheses, &mut sim)?,
    };
    let truth = sim.ground_truth();
    let after = sim.perceive_view().map_err(world_error)?;
    if let Some(dir) = &args.image {
        write_images(&d, dir, &scene, before.as_ref(), after.as_ref())?;
    }
    let out = cube_out(&d, &scene, truth.as_ref());
    let rows = compare(&d, truth.as_ref(), after.as_ref().map(|(_, p)| &p.state));
    let simulated = sim.steps() as f64 * faber_sim::world::DT;
    let wall = start.elapsed().as_secs_f64();
    let head = Head {
        domain: path.display().to_string(),
        scene: d.name(scene.name).to_string(),
        problem: d.name(d.problems[problem].name).to_string(),
        seed: args.seed,
    };
    if json {
        let v = json_report(
            &d,
            &head,
            &shown,
            out.as_ref(),
            &rows,
            &sim,
            simulated,
            wall,
        );
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        print_report(
            &d,
            &head,
            &shown,
            out.as_ref(),
            &rows,
            &sim,
            simulated,
            wall,
        );
    }
    let ok = shown.stop.is_none() && out.as_ref().is_none_or(|o| o.out);
    Ok(if ok { Exit::Ok } else { Exit::Finding })
}

/// What names the run.
struct Head {
    domain: String,
    scene: String,
    problem: String,
    seed: u64,
}

/// A world error: the input cannot be simulated (exit 1).
pub(super) fn world_error(e: WorldError) -> Exit {
    match &e {
        WorldError::MissingBehaviour { .. } | WorldError::Backend(_) => {
            eprintln!("faber: {e}");
            Exit::Finding
        }
        _ => super::usage(e),
    }
}

/// The problem `name`, or the first.
pub(super) fn choose_problem(d: &Domain, name: Option<&str>) -> Result<usize, Exit> {
    let names: Vec<&str> = d.problems.iter().map(|p| d.name(p.name)).collect();
    match name {
        Some(n) => names
            .iter()
            .position(|m| *m == n)
            .ok_or_else(|| super::usage(super::unknown_name("problem", n, &names))),
        None if names.is_empty() => Err(super::usage("the domain has no `problem` item")),
        None => Ok(0),
    }
}

/// The scene the problem runs in: `name` (which the problem is then set to
/// run in), else the problem's, else the domain's first.
pub(super) fn choose_scene(
    d: &mut Domain,
    problem: usize,
    name: Option<&str>,
) -> Result<usize, Exit> {
    let names: Vec<String> = d
        .scenes
        .iter()
        .map(|s| d.name(s.name).to_string())
        .collect();
    let index = match name {
        Some(n) => names.iter().position(|m| m == n).ok_or_else(|| {
            let names: Vec<&str> = names.iter().map(String::as_str).collect();
            super::usage(super::unknown_name("scene", n, &names))
        })?,
        None => {
            let named = d.problems[problem].scene;
            match named.and_then(|s| d.scenes.iter().position(|sc| sc.name == s)) {
                Some(i) => i,
                None if d.scenes.is_empty() => {
                    return Err(super::usage("the domain has no `scene` to simulate"));
                }
                None => 0,
            }
        }
    };
    d.problems[problem].scene = Some(d.scenes[index].name);
    Ok(index)
}

/// Takes every tool but `tool` off the problem's table (its `on_table`
/// atoms), and puts `tool` on it.
pub(super) fn restrict_tools(d: &mut Domain, problem: usize, tool: &str) -> Result<(), Exit> {
    let names: Vec<&str> = d.tools.iter().map(|t| d.name(t.name)).collect();
    let Some(t) = d
        .tools
        .iter()
        .find(|t| d.name(t.name) == tool)
        .map(|t| t.name)
    else {
        return Err(super::usage(super::unknown_name("tool", tool, &names)));
    };
    let tools: Vec<Symbol> = d.tools.iter().map(|t| t.name).collect();
    let on_table = d.symbols.intern("on_table");
    let p = &mut d.problems[problem];
    p.init.retain(|a| match a {
        Term::Compound(f, args) if *f == on_table && args.len() == 1 => {
            !matches!(&args[0], Term::Atom(o) if tools.contains(o) && *o != t)
        }
        _ => true,
    });
    let mine = Term::Compound(on_table, vec![Term::Atom(t)]);
    if !p.init.contains(&mine) {
        p.init.push(mine);
    }
    Ok(())
}

/// A number term's value.
fn number(t: &Term) -> Option<f64> {
    match t {
        Term::Int(i) => Some(*i as f64),
        Term::Float(x) => Some(*x),
        _ => None,
    }
}

/// Moves the scene's cube to the centre the domain's `place_centre(P, X, Y)`
/// fact gives `place`.
pub(super) fn move_cube(d: &mut Domain, scene: usize, place: &str) -> Result<(), Exit> {
    let mut places = vec![];
    let mut centre = None;
    for c in &d.clauses {
        if let Term::Compound(f, a) = &c.head
            && d.name(*f) == "place_centre"
            && a.len() == 3
            && let (Term::Atom(p), Some(x), Some(y)) = (&a[0], number(&a[1]), number(&a[2]))
        {
            places.push(d.name(*p).to_string());
            if d.name(*p) == place {
                centre = Some((x, y));
            }
        }
    }
    let Some((x, y)) = centre else {
        if places.is_empty() {
            return Err(super::usage(
                "the domain has no `place_centre(P, X, Y)` facts to find places in",
            ));
        }
        let names: Vec<&str> = places.iter().map(String::as_str).collect();
        return Err(super::usage(super::unknown_name("place", place, &names)));
    };
    let sc = &d.scenes[scene];
    let cube = roles(d, sc).iter().position(|r| *r == Role::Cube);
    let Some(i) = cube else {
        return Err(super::usage(format!(
            "scene `{}` has no cube to move",
            d.name(sc.name)
        )));
    };
    let p = &mut d.scenes[scene].placements[i];
    p.position[0] = x;
    p.position[1] = y;
    Ok(())
}

/// The hypotheses to solve with: from `--hypothesis FILE` (compiled on its
/// own: its hypotheses and the symbols they are in), else the domain's
/// own, else from `expected/final.fab` beside the domain when it exists.
#[allow(clippy::type_complexity)]
pub(super) fn hypotheses(
    d: &Domain,
    domain_file: &Path,
    flag: Option<&Path>,
    json: bool,
) -> Result<(Vec<Hypothesis>, Option<(Vec<Hypothesis>, Interner)>), Exit> {
    let file = match flag {
        Some(f) => Some(f.to_path_buf()),
        None if !d.hypotheses.is_empty() => None,
        None => {
            let beside = domain_file
                .parent()
                .unwrap_or(Path::new(""))
                .join("expected")
                .join("final.fab");
            beside.is_file().then_some(beside)
        }
    };
    let Some(file) = file else {
        return Ok((d.hypotheses.clone(), None));
    };
    let (h, _) = super::compile_domain(&file, json)?;
    Ok((vec![], Some((h.hypotheses, h.symbols))))
}

/// `X,Y,YAW`.
pub(super) fn parse_pose(s: &str) -> Result<Pose, String> {
    let v: Vec<f64> = s
        .split(',')
        .map(|x| x.trim().parse::<f64>())
        .collect::<Result<_, _>>()
        .map_err(|_| format!("--pose takes X,Y,YAW (three numbers), not `{s}`"))?;
    match v.as_slice() {
        [x, y, yaw] if v.iter().all(|n| n.is_finite()) => Ok(Pose {
            x: *x,
            y: *y,
            yaw: *yaw,
        }),
        _ => Err(format!("--pose takes X,Y,YAW (three numbers), not `{s}`")),
    }
}

/// The simulator with a progress line on standard error per behaviour.
struct Progress<'a> {
    sim: &'a mut Sim,
    domain: &'a Domain,
}

impl Backend for Progress<'_> {
    fn reset(&mut self, scene: &Scene, seed: u64) -> Result<(), WorldError> {
        self.sim.reset(scene, seed)
    }
    fn observe(&mut self) -> Result<State, WorldError> {
        self.sim.observe()
    }
    fn perform(&mut self, call: &Call) -> Outcome {
        eprint!("sim: {} …", call_text(self.domain, call));
        let out = self.sim.perform(call);
        eprintln!(
            " {} (at {:.2} s simulated)",
            outcome_text(self.domain, &out),
            self.sim.steps() as f64 * faber_sim::world::DT
        );
        out
    }
    fn behaviours(&self) -> Vec<String> {
        self.sim.behaviours()
    }
    fn ground_truth(&self) -> Option<State> {
        self.sim.ground_truth()
    }
}

/// Plans the problem and executes the plan.
fn planned(
    d: &Domain,
    problem: usize,
    args: &Args,
    hypotheses: &[Hypothesis],
    sim: &mut Sim,
) -> Result<Report, Exit> {
    let p = &d.problems[problem];
    let report = faber_plan::plan(d, p, &faber_plan::Options::default())
        .map_err(|e| super::usage(format!("cannot ground problem `{}`: {e}", d.name(p.name))))?;
    let Some(steps) = report.outcome.plan() else {
        let why = report.outcome.reason().unwrap_or_default();
        eprintln!("faber: no plan for `{}`: {why}", d.name(p.name));
        return Err(Exit::Finding);
    };
    let options = faber_world::Options {
        seed: args.seed,
        solver: faber_solve::Options::default(),
    };
    let mut backend = Progress { sim, domain: d };
    let trace = faber_world::execute(d, problem, steps, &mut backend, hypotheses, &options)
        .map_err(world_error)?;
    Ok(shown_trace(d, &trace))
}

fn shown_trace(d: &Domain, trace: &Trace) -> Report {
    let steps = trace
        .steps
        .iter()
        .map(|s| ShownStep {
            text: s.step.text(d, None),
            calls: s.calls.clone(),
        })
        .collect();
    let stop = trace
        .stop
        .as_ref()
        .map(|s| (s.step, halt_text(d, &s.reason)));
    Report { steps, stop }
}

/// `grasp(T)`, `place_tool(T, pose)`, `pull_back(T, d)` performed
/// directly, `d` from the domain's `pull` action.
fn by_hand(
    d: &Domain,
    problem: usize,
    scene: &Scene,
    args: &Args,
    pose: Pose,
    sim: &mut Sim,
) -> Result<Report, Exit> {
    let tool = match &args.tool {
        Some(t) => d.symbols.get(t),
        None => first_tool(d, problem),
    };
    let Some(tool) = tool else {
        return Err(super::usage(
            "--pose needs a tool: name one with --tool T (the problem puts none on the table)",
        ));
    };
    let distance = pull_distance(d).ok_or_else(|| {
        super::usage("--pose pulls by the distance of the domain's `pull` action's `pull_back`, and the domain has none")
    })?;
    faber_world::check_behaviours(d, sim).map_err(world_error)?;
    let mut backend = Progress { sim, domain: d };
    backend.reset(scene, args.seed).map_err(world_error)?;
    let behaviour = |n: &str| {
        d.symbols
            .get(n)
            .ok_or_else(|| super::usage(format!("the domain has no behaviour `{n}`")))
    };
    let calls = [
        Call {
            behaviour: behaviour("grasp")?,
            args: vec![Arg::Object(tool)],
        },
        Call {
            behaviour: behaviour("place_tool")?,
            args: vec![Arg::Object(tool), Arg::Pose(pose)],
        },
        Call {
            behaviour: behaviour("pull_back")?,
            args: vec![Arg::Object(tool), Arg::Number(distance)],
        },
    ];
    let mut done = vec![];
    let mut stop = None;
    for call in calls {
        let outcome = backend.perform(&call);
        let failed = match &outcome {
            Outcome::Failed(f) => Some(failure_text(d, f)),
            Outcome::Completed => None,
        };
        done.push(CallTrace {
            call,
            poses: vec![],
            outcome,
        });
        if let Some(f) = failed {
            stop = Some((0, f));
            break;
        }
    }
    Ok(Report {
        steps: vec![ShownStep {
            text: format!("behaviours at --pose {},{},{}", pose.x, pose.y, pose.yaw),
            calls: done,
        }],
        stop,
    })
}

/// The first tool the problem puts on the table.
fn first_tool(d: &Domain, problem: usize) -> Option<Symbol> {
    d.problems[problem].init.iter().find_map(|a| match a {
        Term::Compound(f, args) if d.name(*f) == "on_table" => match args.first() {
            Some(Term::Atom(o)) if d.tools.iter().any(|t| t.name == *o) => Some(*o),
            _ => None,
        },
        _ => None,
    })
}

/// The distance of the `pull` action's `pull_back(t, d)`.
fn pull_distance(d: &Domain) -> Option<f64> {
    let pull = d.actions.iter().find(|a| d.name(a.name) == "pull")?;
    pull.does.iter().find_map(|c| {
        (d.name(c.behaviour) == "pull_back")
            .then(|| {
                c.args.iter().find_map(|a| match a {
                    ir::BehaviourArg::Term(t) => number(t),
                    ir::BehaviourArg::Solve(_) => None,
                })
            })
            .flatten()
    })
}

/// A metre figure: four decimals.
fn m4(v: f64) -> String {
    format!("{v:.4}")
}

/// A ground call for people: `place_tool(hook_n3, pose(0.0150, 0.5620, 0))`.
fn call_text(d: &Domain, call: &Call) -> String {
    let args: Vec<String> = call
        .args
        .iter()
        .map(|a| match a {
            Arg::Object(s) => d.name(*s).to_string(),
            Arg::Number(x) => format!("{x}"),
            Arg::Pose(p) => format!("pose({}, {}, {})", m4(p.x), m4(p.y), p.yaw),
        })
        .collect();
    format!("{}({})", d.name(call.behaviour), args.join(", "))
}

fn failure_text(d: &Domain, f: &Failure) -> String {
    match f {
        Failure::Unreachable => "unreachable: no joint solution within the arm's limits".into(),
        Failure::Collision { with } => format!("collision with {with}"),
        Failure::MissedGrasp => "missed grasp: the fingers did not both close on the tool".into(),
        Failure::LostGrip => "lost grip".into(),
        Failure::Timeout => "timeout".into(),
        Failure::Unsupported(b) => format!("the backend does not implement `{}`", d.name(*b)),
        Failure::BadCall(m) => format!("bad call: {m}"),
    }
}

fn outcome_text(d: &Domain, o: &Outcome) -> String {
    match o {
        Outcome::Completed => "completed".into(),
        Outcome::Failed(f) => format!("failed: {}", failure_text(d, f)),
    }
}

fn halt_text(d: &Domain, h: &Halt) -> String {
    let t = |t: &Term| faber_solve::literal_text(d, t);
    match h {
        Halt::Failed(f) => failure_text(d, f),
        Halt::NoPose {
            literal,
            infeasible,
        } => {
            let why: Vec<String> = infeasible
                .yaws
                .iter()
                .map(|(yaw, f)| match f {
                    faber_solve::YawFailure::Hg { literal, .. } => {
                        format!("yaw {yaw}: hg literal {literal} cannot hold")
                    }
                    faber_solve::YawFailure::Unsolved => format!("yaw {yaw}: the LP failed"),
                    faber_solve::YawFailure::Collision { part, obstacle } => {
                        format!("yaw {yaw}: {} cannot keep out of {obstacle}", d.name(*part))
                    }
                })
                .collect();
            format!("no pose makes {} true ({})", t(literal), why.join("; "))
        }
        Halt::NoHypothesis(c) => format!(
            "no hypothesis for `{}` to solve with (give one with --hypothesis FILE)",
            d.name(*c)
        ),
        Halt::NoTool(term) => format!("no tool to place in {}", t(term)),
        Halt::BadArgument(term) => format!("cannot ground the argument {}", t(term)),
        Halt::Observe(e) => format!("cannot observe the world: {e}"),
    }
}

/// The solver's account of a pose (`Solution::describe`).
fn account(d: &Domain, p: &SolvedPose) -> Vec<String> {
    let Some(tool) = d.tools.iter().find(|t| t.name == p.tool) else {
        return vec![];
    };
    let problem = faber_solve::Problem {
        domain: d,
        tool,
        state: &p.state,
        hg: p.hg.clone(),
        hs: p.hs.clone(),
        obstacles: vec![],
    };
    p.solution.describe(&problem)
}

/// Whether the cube ended out of the tube, from the true final state.
struct CubeOut {
    out: bool,
    cube: Extent,
    tube: Extent,
}

fn cube_out(d: &Domain, scene: &Scene, truth: Option<&State>) -> Option<CubeOut> {
    let truth = truth?;
    let r = roles(d, scene);
    let find = |role: Role| {
        let i = r.iter().position(|x| *x == role)?;
        let o = scene.placements[i].object;
        truth.extents.iter().find(|(s, _)| *s == o).map(|(_, e)| *e)
    };
    let (cube, tube) = (find(Role::Cube)?, find(Role::Tube)?);
    Some(CubeOut {
        out: cube.ymax <= tube.ymin || cube.ymin >= tube.ymax,
        cube,
        tube,
    })
}

/// One object's true and perceived extents.
struct Row {
    object: String,
    truth: Extent,
    seen: Option<Extent>,
}

impl Row {
    /// The largest coordinate error (mm).
    fn error_mm(&self) -> Option<f64> {
        let (t, s) = (self.truth, self.seen?);
        let e = [
            t.xmin - s.xmin,
            t.ymin - s.ymin,
            t.xmax - s.xmax,
            t.ymax - s.ymax,
        ]
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()));
        Some(e * 1000.0)
    }
}

fn compare(d: &Domain, truth: Option<&State>, seen: Option<&State>) -> Vec<Row> {
    let Some(truth) = truth else { return vec![] };
    truth
        .extents
        .iter()
        .map(|(o, e)| Row {
            object: d.name(*o).to_string(),
            truth: *e,
            seen: seen.and_then(|s| s.extents.iter().find(|(x, _)| x == o).map(|(_, e)| *e)),
        })
        .collect()
}

fn ext(e: &Extent) -> String {
    format!(
        "({:.3}, {:.3}, {:.3}, {:.3})",
        e.xmin, e.ymin, e.xmax, e.ymax
    )
}

fn ext_json(e: &Extent) -> Value {
    let r = |v: f64| (v * 1e6).round() / 1e6;
    json!({ "xmin": r(e.xmin), "ymin": r(e.ymin), "xmax": r(e.xmax), "ymax": r(e.ymax) })
}

/// The view with the perceived extents drawn, as PNG bytes.
fn png(d: &Domain, scene: &Scene, view: &(image::GrayImage, Perceived)) -> Result<Vec<u8>, String> {
    let Some(camera) = &scene.camera else {
        return Err("the scene has no camera".into());
    };
    let (image, p) = view;
    let mut boxes = vec![];
    for det in &p.detections {
        if det.class == Class::Tool && !det.parts.is_empty() {
            for (part, e) in &det.parts {
                boxes.push((d.name(*part).to_string(), *e, det.z));
            }
        } else {
            boxes.push((det.name.clone(), det.extent, det.z));
        }
    }
    let rgb = faber_sim::camera::draw_extents(image, camera, &boxes);
    let mut bytes = std::io::Cursor::new(Vec::new());
    rgb.write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(bytes.into_inner())
}

fn write_images(
    d: &Domain,
    dir: &Path,
    scene: &Scene,
    before: Option<&(image::GrayImage, Perceived)>,
    after: Option<&(image::GrayImage, Perceived)>,
) -> Result<(), Exit> {
    if before.is_none() && after.is_none() {
        return Err(super::usage("--image: the scene has no camera"));
    }
    std::fs::create_dir_all(dir).map_err(|e| super::usage(format!("{}: {e}", dir.display())))?;
    for (name, view) in [("before.png", before), ("after.png", after)] {
        let Some(view) = view else { continue };
        let bytes = png(d, scene, view).map_err(super::usage)?;
        let path = dir.join(name);
        write_atomic(&path, &bytes).map_err(super::usage)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

#[allow(clippy::too_many_arguments)]
fn print_report(
    d: &Domain,
    head: &Head,
    shown: &Report,
    out: Option<&CubeOut>,
    rows: &[Row],
    sim: &Sim,
    simulated: f64,
    wall: f64,
) {
    println!(
        "trial: {} scene `{}`, problem `{}`, seed {}",
        head.domain, head.scene, head.problem, head.seed
    );
    for (i, s) in shown.steps.iter().enumerate() {
        println!("  {:>2}. {}", i + 1, s.text);
        for c in &s.calls {
            for p in &c.poses {
                println!("      solved {}:", faber_solve::literal_text(d, &p.literal));
                for line in account(d, p) {
                    println!("        {line}");
                }
            }
            println!(
                "      {}: {}",
                call_text(d, &c.call),
                outcome_text(d, &c.outcome)
            );
        }
    }
    if let Some((i, why)) = &shown.stop {
        println!("stopped at step {}: {why}", i + 1);
    }
    match out {
        Some(o) => println!(
            "cube: {} (true y {:.3}..{:.3}; the tube's y {:.3}..{:.3})",
            if o.out {
                "out of the tube"
            } else {
                "still in the tube"
            },
            o.cube.ymin,
            o.cube.ymax,
            o.tube.ymin,
            o.tube.ymax
        ),
        None => println!("cube: the scene has no cube and tube to judge by"),
    }
    if !rows.is_empty() {
        let w = rows.iter().map(|r| r.object.len()).max().unwrap_or(0);
        println!("extents after the trial:");
        println!(
            "  {:w$}  {:32}  {:32}  error",
            "object", "perceived", "true"
        );
        for r in rows {
            let seen = r.seen.as_ref().map_or("not seen".to_string(), ext);
            let err = r
                .error_mm()
                .map_or("-".to_string(), |e| format!("{e:.1} mm"));
            println!("  {:w$}  {seen:32}  {:32}  {err}", r.object, ext(&r.truth));
        }
    }
    println!("digest: {:016x}", sim.digest());
    println!("simulated: {simulated:.2} s ({} steps)", sim.steps());
    println!(
        "wall time: {wall:.2} s ({:.1}x real time)",
        if wall > 0.0 { simulated / wall } else { 0.0 }
    );
}

#[allow(clippy::too_many_arguments)]
fn json_report(
    d: &Domain,
    head: &Head,
    shown: &Report,
    out: Option<&CubeOut>,
    rows: &[Row],
    sim: &Sim,
    simulated: f64,
    wall: f64,
) -> Value {
    let steps: Vec<Value> = shown
        .steps
        .iter()
        .map(|s| {
            let calls: Vec<Value> = s
                .calls
                .iter()
                .map(|c| {
                    let poses: Vec<Value> = c
                        .poses
                        .iter()
                        .map(|p| {
                            let names = |v: &[usize]| -> Vec<String> {
                                v.iter()
                                    .filter_map(|&i| {
                                        let n = p.hg.len();
                                        let t = if i < n { p.hg.get(i) } else { p.hs.get(i - n) };
                                        t.map(|t| faber_solve::literal_text(d, t))
                                    })
                                    .collect()
                            };
                            let dropped: Vec<usize> =
                                p.solution.dropped.iter().map(|(i, _)| *i).collect();
                            json!({
                                "literal": faber_solve::literal_text(d, &p.literal),
                                "x": p.solution.x,
                                "y": p.solution.y,
                                "yaw": p.solution.yaw,
                                "slack": p.solution.slack,
                                "kept": names(&p.solution.kept),
                                "dropped": names(&dropped),
                                "account": account(d, p),
                            })
                        })
                        .collect();
                    let (outcome, reason) = match &c.outcome {
                        Outcome::Completed => ("completed", None),
                        Outcome::Failed(f) => ("failed", Some(failure_text(d, f))),
                    };
                    json!({
                        "call": call_text(d, &c.call),
                        "outcome": outcome,
                        "reason": reason,
                        "poses": poses,
                    })
                })
                .collect();
            json!({ "step": s.text, "calls": calls })
        })
        .collect();
    let extents: Vec<Value> = rows
        .iter()
        .map(|r| {
            json!({
                "object": r.object,
                "perceived": r.seen.as_ref().map(ext_json),
                "true": ext_json(&r.truth),
                "error_mm": r.error_mm().map(|e| (e * 100.0).round() / 100.0),
            })
        })
        .collect();
    json!({
        "domain": head.domain,
        "scene": head.scene,
        "problem": head.problem,
        "seed": head.seed,
        "steps": steps,
        "stop": shown.stop.as_ref().map(|(i, why)| json!({ "step": i + 1, "reason": why })),
        "cube_out": out.map(|o| o.out),
        "cube": out.map(|o| ext_json(&o.cube)),
        "tube": out.map(|o| ext_json(&o.tube)),
        "extents": extents,
        "digest": format!("{:016x}", sim.digest()),
        "physics_steps": sim.steps(),
        "simulated_seconds": (simulated * 1000.0).round() / 1000.0,
        "wall_seconds": wall,
    })
}
