//! Shared by the physics tests and the sim bench (`#[path]`-included there):
//! the shipped arm, symbol and extent lookups, the scenario's success test,
//! and one trial of the learner's plan (pick_up, position_tool, pull, with
//! the pose solved from the domain's hypotheses), so that what the bench
//! times is what the tests check. Unlike the learner, the trial's plan is
//! written here rather than planned, the executive reads the true state
//! (perception is measured on its own), and the solver may try every yaw.

#![allow(dead_code)]

use faber_compiler::ir::{Domain, Extent, Scene, State, Symbol};
use faber_learn::scenario::Scenario;
use faber_plan::Step;
use faber_sim::sim::{Options, Sim};
use faber_world::{Backend, Trace, execute};

/// The shipped Baxter-like arm.
pub fn urdf() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../domains/robots/baxter_left_arm.urdf"
    ))
    .expect("the URDF is shipped")
}

/// A symbol the domain must have.
pub fn sym(d: &Domain, s: &str) -> Symbol {
    d.symbols.get(s).unwrap_or_else(|| panic!("no symbol {s}"))
}

/// `o`'s extent in `st`.
pub fn extent(st: &State, d: &Domain, o: &str) -> Extent {
    let s = sym(d, o);
    st.extents
        .iter()
        .find(|(x, _)| *x == s)
        .map(|(_, e)| *e)
        .expect("extent")
}

/// The domain's `cube_out` scenario.
pub fn scenario(d: &Domain) -> Scenario {
    Scenario::of_problem(d.clone(), Some("cube_out"), None).expect("the cube_out scenario")
}

/// The scene with the cube at `place` (one of the domain's `place_centre`
/// facts).
pub fn scene_at(d: &Domain, place: &str) -> Scene {
    let mut s = scenario(d);
    s.place_target(place).expect("a place");
    s.scene().clone()
}

/// The scenario's success test on the true final state (the problem's
/// goal: the cube out of the tube), and the cube's extent.
pub fn cube_out(sim: &Sim, d: &Domain) -> (bool, Extent) {
    let st = sim.ground_truth().expect("a simulator knows the truth");
    let s = scenario(d);
    let j = s.judge(&st).expect("the truth shows the goal's objects");
    let cube = s.target().expect("a target");
    let e = st
        .extents
        .iter()
        .find(|(o, _)| *o == cube)
        .map(|(_, e)| *e)
        .expect("the truth shows the cube");
    (j.achieved, e)
}

/// The plan pick_up → position_tool → pull for `tool` in `scene`, as the
/// planner gives it: the domain with `scene` as its first, the
/// `cube_out` problem's index, and the steps.
pub fn trial_plan(d: &Domain, scene: Scene, tool: &str) -> (Domain, usize, Vec<Step>) {
    let mut d2 = d.clone();
    let name = d2.scenes[0].name;
    d2.scenes[0] = Scene { name, ..scene };
    let t = sym(&d2, tool);
    let handle = sym(&d2, &format!("{tool}_handle"));
    let cube = sym(&d2, "cube");
    let tube = sym(&d2, "tube");
    let schema = |n: &str| {
        let s = sym(&d2, n);
        d2.actions.iter().position(|a| a.name == s).expect("action")
    };
    let steps = vec![
        Step {
            schema: schema("pick_up"),
            args: vec![t],
        },
        Step {
            schema: schema("position_tool"),
            args: vec![t, handle, cube],
        },
        Step {
            schema: schema("pull"),
            args: vec![t, handle, cube, tube],
        },
    ];
    let problem = d2
        .problems
        .iter()
        .position(|p| d2.name(p.name) == "cube_out")
        .expect("cube_out");
    (d2, problem, steps)
}

/// [`trial_plan`] run through the executive with the domain's
/// hypotheses (the pose solved from hs and hg); the executive reads the
/// true state (perception is measured on its own). `options` are the
/// simulator's.
pub fn trial_with(
    d: &Domain,
    scene: Scene,
    tool: &str,
    seed: u64,
    options: Options,
) -> (Trace, Sim) {
    let (d2, problem, steps) = trial_plan(d, scene, tool);
    let mut sim = Sim::new(
        d2.clone(),
        Some(urdf()),
        Options {
            perceive: false,
            ..options
        },
    );
    let options = faber_world::Options {
        seed,
        ..faber_world::Options::default()
    };
    let trace = execute(&d2, problem, &steps, &mut sim, &d2.hypotheses, &options)
        .unwrap_or_else(|e| panic!("{e}"));
    (trace, sim)
}

/// [`trial_with`] at the simulator's default options.
pub fn trial(d: &Domain, scene: Scene, tool: &str, seed: u64) -> (Trace, Sim) {
    trial_with(d, scene, tool, seed, Options::default())
}
