//! The executive on the tube_pull domain through a recording test double:
//! the plan of `cube_out` with the paper's final hypothesis gives the
//! grasp, the solved placement and the pull, in order; a failure stops the
//! run at its step; a behaviour the backend lacks is an error when the
//! world is built; seed 11's run is pinned.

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
