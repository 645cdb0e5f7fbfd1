//! The executive on the tube_pull domain through a recording test double:
//! the plan of `cube_out` with the paper's final hypothesis gives the
//! grasp, the solved placement and the pull, in order; a failure stops the
//! run at its step; a behaviour the backend lacks is an error when the
//! world is built; seed 11's run is pinned; a tool with two hooks is
//! placed with the hook its hypothesis can use.

use faber_compiler::ir::{Domain, Scene, State, Term};
use faber_plan::{Outcome as PlanOutcome, Step};
use faber_solve::holds_at;
use faber_world::{
    Arg, Backend, Call, CallOutcome, Failure, Halt, Options, Trace, WorldError, execute,
};

/// A TEST DOUBLE, not a world: it observes a fixed state (the teacher's),
/// records every call and the resets, and fails the calls of one behaviour
/// when told to.
struct Recorder {
    state: State,
    names: Vec<String>,
    fail: Option<(String, Failure)>,
    calls: Vec<Call>,
    resets: Vec<u64>,
    domain: Domain,
    /// The actuator noise it says it has.
    noise: Option<f64>,
}

impl Recorder {
    fn new(domain: &Domain, state: &str) -> Recorder {
        let s = domain.symbols.get(state).expect("state name");
        Recorder {
            state: domain
                .states
                .iter()
                .find(|t| t.name == s)
                .expect("state")
                .clone(),
            names: ["grasp", "open_hand", "move_held", "place_tool", "pull_back"]
                .map(String::from)
                .to_vec(),
            fail: None,
            calls: vec![],
            resets: vec![],
            domain: domain.clone(),
            noise: None,
        }
    }
}

impl Backend for Recorder {
    fn reset(&mut self, _scene: &Scene, seed: u64) -> Result<(), WorldError> {
        self.resets.push(seed);
        Ok(())
    }
    fn observe(&mut self) -> Result<State, WorldError> {
        Ok(self.state.clone())
    }
    fn perform(&mut self, call: &Call) -> Result<CallOutcome, WorldError> {
        self.calls.push(call.clone());
        match &self.fail {
            Some((b, f)) if b == self.domain.name(call.behaviour) => {
                Ok(CallOutcome::Failed(f.clone()))
            }
            _ => Ok(CallOutcome::Completed),
        }
    }
    fn behaviours(&self) -> Vec<String> {
        self.names.clone()
    }
    fn actuator_noise(&self) -> Option<f64> {
        self.noise
    }
}

fn compile(rel: &str) -> Domain {
    faber_tests::compile_shipped(rel)
}

/// The final hypothesis' domain (it uses tube_pull.fab, so it has its
/// problem and scene) and the index of `cube_out`.
fn final_domain() -> (Domain, usize) {
    let d = compile("domains/tube_pull/expected/final.fab");
    let s = d.symbols.get("cube_out").expect("cube_out");
    let i = d
        .problems
        .iter()
        .position(|p| p.name == s)
        .expect("problem");
    (d, i)
}

fn plan(d: &Domain, problem: usize) -> Vec<Step> {
    let r = faber_plan::plan(d, &d.problems[problem], &faber_plan::Options::default())
        .unwrap_or_else(|e| panic!("{e:?}"));
    match r.outcome {
        PlanOutcome::Solved(steps) => steps,
        o => panic!("cube_out has a plan: {o:?}"),
    }
}

fn run(d: &Domain, problem: usize, backend: &mut Recorder, seed: u64) -> Trace {
    let steps = plan(d, problem);
    let options = Options {
        seed,
        ..Options::default()
    };
    execute(d, problem, &steps, backend, &d.hypotheses, &options).unwrap_or_else(|e| panic!("{e}"))
}

fn text(d: &Domain, call: &Call) -> String {
    let args: Vec<String> = call
        .args
        .iter()
        .map(|a| match a {
            Arg::Object(s) => d.name(*s).to_string(),
            Arg::Number(x) => format!("{x}"),
            Arg::Pose(_) => "<pose>".to_string(),
        })
        .collect();
    format!("{}({})", d.name(call.behaviour), args.join(", "))
}

#[test]
fn the_plan_runs_grasp_place_and_pull_with_the_objects_bound_and_a_solved_pose() {
    let (d, p) = final_domain();
    let mut b = Recorder::new(&d, "teacher_placed");
    let trace = run(&d, p, &mut b, 7);
    assert_eq!(trace.stop, None, "{trace:#?}");
    let calls: Vec<String> = b.calls.iter().map(|c| text(&d, c)).collect();
    let tool = match b.calls[0].args[0] {
        Arg::Object(s) => d.name(s).to_string(),
        ref a => panic!("grasp takes an object: {a:?}"),
    };
    assert_eq!(
        calls,
        vec![
            format!("grasp({tool})"),
            format!("place_tool({tool}, <pose>)"),
            format!("pull_back({tool}, 0.3)"),
        ]
    );
    let pose = &trace.steps[1].calls[0].poses;
    assert_eq!(pose.len(), 1, "position_tool solves one pose");
    let solved = &pose[0];
    assert_eq!(
        solved.hs.len(),
        8,
        "every spatial literal of the hs is bound: {:?}",
        solved.hs
    );
    assert!(solved.solution.dropped.is_empty(), "{:?}", solved.solution);
    for &i in &solved.solution.kept {
        let lit: &Term = solved.hg.iter().chain(&solved.hs).nth(i).expect("index");
        assert_eq!(
            holds_at(&d, &solved.state, &solved.solution.parts, lit),
            Some(true),
            "{}",
            faber_solve::literal_text(&d, lit)
        );
    }
    let Arg::Pose(at) = b.calls[1].args[1] else {
        panic!("place_tool gets a pose")
    };
    assert_eq!(
        (at.x, at.y, at.yaw),
        (solved.solution.x, solved.solution.y, solved.solution.yaw)
    );
}

#[test]
fn a_failure_at_the_second_step_stops_the_run_there_with_its_reason() {
    let (d, p) = final_domain();
    let mut b = Recorder::new(&d, "teacher_placed");
    b.fail = Some(("place_tool".into(), Failure::Unreachable));
    let trace = run(&d, p, &mut b, 7);
    let stop = trace.stop.expect("the run stops");
    assert_eq!(stop.step, 1);
    assert_eq!(stop.reason, Halt::Failed(Failure::Unreachable));
    assert_eq!(trace.steps.len(), 2);
    assert_eq!(b.calls.len(), 2, "pull_back is never performed");
}

#[test]
fn a_behaviour_the_backend_lacks_is_an_error_before_anything_runs() {
    let (d, p) = final_domain();
    let mut b = Recorder::new(&d, "teacher_placed");
    b.names.retain(|n| n != "pull_back");
    let steps = plan(&d, p);
    let e = execute(&d, p, &steps, &mut b, &d.hypotheses, &Options::default())
        .expect_err("pull_back is missing");
    let WorldError::MissingBehaviour {
        behaviour, span, ..
    } = &e
    else {
        panic!("{e:?}")
    };
    assert_eq!(behaviour, "pull_back");
    assert!(span.is_some(), "the declaration's span is given");
    assert!(e.to_string().contains("`pull_back`"), "{e}");
    assert!(b.resets.is_empty() && b.calls.is_empty());
}

/// Seed 11's run, committed as printed once from the current code: a
/// checkpoint written today must replay the same draws tomorrow. The
/// backend is reset with the seed, the calls and the pose are pinned, and
/// the solver's literal order is the part the seed draws.
#[test]
fn seed_11_gives_its_committed_trace() {
    let (d, p) = final_domain();
    let mut b = Recorder::new(&d, "teacher_placed");
    let trace = run(&d, p, &mut b, 11);
    assert_eq!(trace.stop, None, "{trace:#?}");
    assert_eq!(trace.steps.len(), 3);
    assert_eq!(b.resets, [11]);
    let calls: Vec<String> = b.calls.iter().map(|c| text(&d, c)).collect();
    assert_eq!(
        calls,
        [
            "grasp(hook_w1)",
            "place_tool(hook_w1, <pose>)",
            "pull_back(hook_w1, 0.3)"
        ]
    );
    let close = |got: f64, want: f64| (got - want).abs() < 1e-9;
    let Arg::Pose(at) = b.calls[1].args[1] else {
        panic!("place_tool gets a pose")
    };
    assert!(
        close(at.x, 0.015) && close(at.y, 0.57) && close(at.yaw, 0.0),
        "{at:?}"
    );
    let poses = &trace.steps[1].calls[0].poses;
    assert_eq!(poses.len(), 1, "position_tool solves one pose");
    let s = &poses[0].solution;
    assert!(
        close(s.x, at.x) && close(s.y, at.y) && close(s.yaw, at.yaw) && close(s.slack, 0.01),
        "{s:?}"
    );
    assert_eq!(s.order, [2, 7, 1, 4, 0, 6, 3, 5], "{s:?}");
    assert_eq!(s.kept, s.order, "every literal is kept: {s:?}");
}

/// The two-hook tool of `runtime/world/tests/data/two_hooks.fab` placed
/// for `cube` with the hypothesis of `file`, at yaw 0.
/// Also the hooks `Hook` is bound to, one per grounding of hs.
fn place_double(file: &str) -> (Domain, faber_world::SolvedPose, Vec<String>) {
    let d = compile(&format!("runtime/world/tests/data/{file}.fab"));
    let sym = |n: &str| d.symbols.get(n).unwrap_or_else(|| panic!("{n}"));
    let tool = d
        .tools
        .iter()
        .find(|t| t.name == sym("double"))
        .expect("the two-hook tool");
    let state = d
        .states
        .iter()
        .find(|s| s.name == sym("seen"))
        .expect("the state seen")
        .clone();
    let atom = Term::Compound(
        sym("tool_pose"),
        vec![Term::Atom(sym("double_handle")), Term::Atom(sym("cube"))],
    );
    let options = Options {
        solver: faber_solve::Options {
            yaws: vec![0.0],
            ..faber_solve::Options::default()
        },
        ..Options::default()
    };
    let pose = faber_world::pose_for(
        &d,
        &d.scenes[0],
        &d.hypotheses[0],
        atom.clone(),
        tool,
        state.clone(),
        &options,
    )
    .unwrap_or_else(|h| panic!("{h:?}"));
    let parts: Vec<_> = tool.parts.iter().map(|p| p.object).collect();
    let hooks = faber_world::bind::groundings(&d, &d.hypotheses[0].hs, &atom, &state, &parts)
        .iter()
        .map(|g| {
            g.iter()
                .find(|(v, _)| v == "Hook")
                .map(|(_, o)| o.clone())
                .expect("Hook is bound")
        })
        .collect();
    (d, pose, hooks)
}

/// Whether a ground spatial literal holds at the solved pose.
fn holds_at_pose(d: &Domain, pose: &faber_world::SolvedPose, pred: &str, args: &[&str]) -> bool {
    let sym = |n: &str| d.symbols.get(n).unwrap_or_else(|| panic!("{n}"));
    let lit = Term::Compound(sym(pred), args.iter().map(|a| Term::Atom(sym(a))).collect());
    holds_at(d, &pose.state, &pose.solution.parts, &lit) == Some(true)
}

#[test]
fn a_hypothesis_about_a_left_hook_places_the_tools_left_hook_not_its_first() {
    let (d, pose, hooks) = place_double("two_hooks_side");
    // `attached(Handle, Hook)` matches both hooks, the right one first;
    // `attached_side(Handle, Hook, left)` leaves the left one.
    assert_eq!(hooks, ["double_front_hook"]);
    let text: Vec<String> = pose
        .hg
        .iter()
        .map(|t| faber_solve::literal_text(&d, t))
        .collect();
    assert_eq!(text, ["touching(double_front_hook, cube, back)"]);
    assert!(pose.solution.dropped.is_empty(), "{:?}", pose.solution);
    assert!(holds_at_pose(
        &d,
        &pose,
        "touching",
        &["double_front_hook", "cube", "back"]
    ));
}

#[test]
fn of_two_hooks_the_one_that_keeps_more_literals_is_placed() {
    let (d, pose, hooks) = place_double("two_hooks_reach");
    assert_eq!(hooks, ["double_back_hook", "double_front_hook"]);
    // With the right hook, the handle on the cube's right leaves the hook
    // beside the wall, not behind the cube: one literal is dropped. The
    // left hook keeps both.
    assert!(pose.solution.dropped.is_empty(), "{:?}", pose.solution);
    assert!(holds_at_pose(
        &d,
        &pose,
        "touching",
        &["double_front_hook", "cube", "back"]
    ));
    assert!(holds_at_pose(
        &d,
        &pose,
        "touching",
        &["double_handle", "cube", "left"]
    ));
}

/// The paper's final hypothesis' teacher example, its state turned by
/// `yaw` degrees about the handle's centre (extents of the turned boxes).
fn teacher_turned(d: &Domain, yaw: f64) -> faber_compiler::ir::Example {
    let h = &d.hypotheses[0];
    let mut e = h.examples[0].clone();
    let handle = d.symbols.get("hook_n3_handle").expect("the handle");
    let c = e
        .state
        .extents
        .iter()
        .find(|(o, _)| *o == handle)
        .map(|(_, x)| [(x.xmin + x.xmax) / 2.0, (x.ymin + x.ymax) / 2.0])
        .expect("the handle is seen");
    let (s, k) = yaw.to_radians().sin_cos();
    for (_, x) in &mut e.state.extents {
        let m = [
            (x.xmin + x.xmax) / 2.0 - c[0],
            (x.ymin + x.ymax) / 2.0 - c[1],
        ];
        let half = [(x.xmax - x.xmin) / 2.0, (x.ymax - x.ymin) / 2.0];
        let m = [k * m[0] - s * m[1], s * m[0] + k * m[1]];
        let half = [
            (k * half[0]).abs() + (s * half[1]).abs(),
            (s * half[0]).abs() + (k * half[1]).abs(),
        ];
        *x = faber_compiler::ir::Extent {
            xmin: c[0] + m[0] - half[0],
            ymin: c[1] + m[1] - half[1],
            xmax: c[0] + m[0] + half[0],
            ymax: c[1] + m[1] + half[1],
        };
    }
    e
}

#[test]
fn the_yaw_a_tool_is_placed_at_is_the_one_its_positive_examples_show() {
    let (d, _) = final_domain();
    let candidates = [0.0, 90.0, 180.0, 270.0];
    for yaw in candidates {
        assert_eq!(
            faber_world::yaw::seen_yaw(&d, &teacher_turned(&d, yaw), &candidates),
            Some(yaw),
            "turned by {yaw}"
        );
    }
    // A state without the hook shows no yaw; a yaw no candidate has, none.
    let mut partial = teacher_turned(&d, 0.0);
    partial
        .state
        .extents
        .retain(|(o, _)| d.name(*o) != "hook_n3_hook");
    assert_eq!(faber_world::yaw::seen_yaw(&d, &partial, &candidates), None);
    assert_eq!(
        faber_world::yaw::seen_yaw(&d, &teacher_turned(&d, 45.0), &candidates),
        None
    );
    // The executive then solves at that yaw only: turned, the teacher's
    // example makes the solver place the tool turned.
    let mut h = d.hypotheses[0].clone();
    h.examples = vec![teacher_turned(&d, 90.0)];
    assert_eq!(faber_world::yaw::example_yaws(&d, &h, &candidates), [90.0]);
    let tool = d
        .tools
        .iter()
        .find(|t| d.name(t.name) == "hook_n3")
        .expect("hook_n3");
    let atom = h.examples[0].atom.clone();
    let options = Options {
        seen_yaws: true,
        ..Options::default()
    };
    let pose = faber_world::pose_for(
        &d,
        &d.scenes[0],
        &h,
        atom,
        tool,
        d.hypotheses[0].examples[0].state.clone(),
        &options,
    );
    match pose {
        Ok(p) => assert_eq!(p.solution.yaw, 90.0),
        Err(Halt::NoPose { infeasible, .. }) => {
            assert_eq!(
                infeasible.yaws.iter().map(|(y, _)| *y).collect::<Vec<_>>(),
                [90.0],
                "only the seen yaw is tried"
            );
        }
        Err(h) => panic!("{h:?}"),
    }
}

#[test]
fn the_solvers_clearance_from_the_walls_follows_the_backends_actuator_noise() {
    let (mut d, p) = final_domain();
    // Only the teacher's hook on the table: its 6 cm hook, behind the
    // cube, ends 5 mm from the tube's right wall.
    let (w1, w3) = (
        d.symbols.get("hook_w1").expect("hook_w1"),
        d.symbols.get("hook_w3").expect("hook_w3"),
    );
    d.problems[p].init.retain(|t| match t {
        Term::Compound(_, args) => {
            !args.contains(&Term::Atom(w1)) && !args.contains(&Term::Atom(w3))
        }
        _ => true,
    });
    let d = d;
    let scene = d.scenes.first().expect("the scene");
    // The nearest any part of the solved pose comes to the tube's walls,
    // with the backend saying `noise`.
    let nearest = |noise: Option<f64>| {
        let mut b = Recorder::new(&d, "teacher_placed");
        b.noise = noise;
        let trace = run(&d, p, &mut b, 7);
        let pose = trace
            .steps
            .iter()
            .flat_map(|s| &s.calls)
            .flat_map(|c| &c.poses)
            .next()
            .expect("a solved pose")
            .clone();
        assert_eq!(d.name(pose.tool), "hook_n3");
        let walls: Vec<_> = faber_solve::obstacles::from_scene(&d, scene, &pose.state)
            .into_iter()
            .filter(|o| o.fixed)
            .collect();
        assert_eq!(walls.len(), 2, "the tube's two walls");
        let tool = d
            .tools
            .iter()
            .find(|t| t.name == pose.tool)
            .expect("the tool");
        let parts = faber_solve::pose::placed_parts(&d, tool, pose.solution.yaw);
        parts
            .iter()
            .flat_map(|part| {
                walls.iter().map(move |w| {
                    faber_solve::obstacles::part_gap(
                        part,
                        (pose.solution.x, pose.solution.y),
                        &w.extent,
                    )
                })
            })
            .fold(f64::INFINITY, f64::min)
    };
    assert_eq!(faber_world::clearance_for(Some(0.002)), 0.006);
    let default = nearest(None);
    let noisy = nearest(Some(0.002));
    // The teacher's hook ends 5 mm from the right wall: the default 3 mm
    // keeps it; an arm twice as noisy needs 6 mm, and gets it.
    assert!(
        (faber_solve::CLEARANCE - 1e-9..0.006).contains(&default),
        "{default}"
    );
    assert!(noisy >= 0.006 - 1e-9, "{noisy}");
}
