//! Simulation speed: a whole trial (grasp, place from the paper's final hs,
//! pull) in simulated seconds per wall second, against bare rapier stepping
//! of the same world (the same bodies, colliders and arm, motors holding,
//! no faber layer: no IK, no contact checks, no streaming), and the effect
//! of the step size and the solver's iterations.
//!
//! `cargo bench -p faber-sim --bench sim` (release, one core). Prints a
//! table; `--json` prints one JSON object.

use faber_compiler::ir::{Domain, Scene};
use faber_plan::Step;
use faber_sim::sim::{Options, Sim};
use faber_sim::world::{DT, World};
use faber_world::{Backend, execute};
use std::time::Instant;

fn urdf() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../domains/robots/baxter_left_arm.urdf"
    ))
    .expect("the URDF is shipped")
}

fn sym(d: &Domain, s: &str) -> faber_compiler::ir::Symbol {
    d.symbols.get(s).unwrap_or_else(|| panic!("no symbol {s}"))
}

/// One trial as the learner runs it: the plan pick_up → position_tool →
/// pull for hook_n3 through the executive, the pose solved from the
/// paper's final hs against the true state; (physics steps, wall seconds,
/// completed with the cube out of the tube, seconds inside rapier's steps).
fn trial(d: &Domain, urdf: &str, seed: u64) -> (u64, f64, bool, f64) {
    let schema = |n: &str| {
        let s = sym(d, n);
        d.actions.iter().position(|a| a.name == s).expect("action")
    };
    let (t, h, c) = (sym(d, "hook_n3"), sym(d, "hook_n3_handle"), sym(d, "cube"));
    let steps = vec![
        Step {
            schema: schema("pick_up"),
            args: vec![t],
        },
        Step {
            schema: schema("position_tool"),
            args: vec![t, h, c],
        },
        Step {
            schema: schema("pull"),
            args: vec![t, h, c],
        },
    ];
    let problem = d
        .problems
        .iter()
        .position(|p| d.name(p.name) == "cube_out")
        .expect("cube_out");
    let mut sim = Sim::new(
        d.clone(),
        Some(urdf.to_string()),
        Options {
            perceive: false,
            ..Options::default()
        },
    );
    let options = faber_world::Options {
        seed,
        ..faber_world::Options::default()
    };
    let t0 = Instant::now();
    let trace = execute(d, problem, &steps, &mut sim, &d.hypotheses, &options).expect("trial");
    let wall = t0.elapsed().as_secs_f64();
    let out = sim.ground_truth().is_some_and(|st| {
        let e = |o| {
            st.extents
                .iter()
                .find(|(x, _)| *x == o)
                .map(|(_, e)| *e)
                .expect("extent")
        };
        let (cube, tube) = (e(c), e(sym(d, "tube")));
        cube.ymax <= tube.ymin || cube.ymin >= tube.ymax
    });
    let stepping = sim.world().map_or(0.0, |w| w.stepping.as_secs_f64());
    (sim.steps(), wall, trace.stop.is_none() && out, stepping)
}

/// Bare stepping of the same world for `steps` steps: wall seconds.
/// With `sleep`, the cube and the tools may fall asleep once at rest (faber
/// keeps them awake: see the README).
fn bare(
    d: &Domain,
    scene: &Scene,
    urdf: &str,
    steps: u64,
    (dt, iterations, sleep): (f64, usize, bool),
) -> f64 {
    let mut w = World::build(d, scene, Some(urdf)).expect("world");
    if sleep {
        let handles: Vec<_> = w.bodies.iter().map(|b| b.body).collect();
        for h in handles {
            if let Some(rb) = w.physics.bodies.get_mut(h)
                && rb.is_dynamic()
            {
                let a = rb.activation_mut();
                a.normalized_linear_threshold =
                    rapier3d::prelude::RigidBodyActivation::default_normalized_linear_threshold();
                a.angular_threshold =
                    rapier3d::prelude::RigidBodyActivation::default_angular_threshold();
            }
        }
    }
    w.physics.integration_parameters.dt = dt as f32;
    w.physics.integration_parameters.num_solver_iterations = iterations;
    let q = [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0];
    w.teleport_arm(&q);
    let t0 = Instant::now();
    for _ in 0..steps {
        w.physics.step();
    }
    t0.elapsed().as_secs_f64()
}

fn main() {
    let json = std::env::args().any(|a| a == "--json");
    let d = faber_tests::compile_shipped("domains/tube_pull/expected/final.fab");
    let scene = d.scenes[0].clone();
    let urdf = urdf();
    let iterations = faber_sim::world::World::build(&d, &scene, Some(&urdf))
        .expect("world")
        .physics
        .integration_parameters
        .num_solver_iterations;
    // Warm up, then the best of five trials.
    let _ = trial(&d, &urdf, 0);
    let mut best = (0u64, f64::INFINITY, true, 0.0);
    let mut completed = 0;
    for seed in 1..=5 {
        let t = trial(&d, &urdf, seed);
        completed += usize::from(t.2);
        if t.1 < best.1 {
            best = t;
        }
    }
    let (steps, wall, _, stepping) = best;
    let ok = completed == 5;
    let sim_seconds = steps as f64 * DT;
    let bare_wall = (0..3)
        .map(|_| bare(&d, &scene, &urdf, steps, (DT, iterations, false)))
        .fold(f64::INFINITY, f64::min);
    // faber's layers (IK, paths, streaming, contact checks, building the
    // world) over the time rapier's steps took in the same trial.
    let overhead = wall / stepping - 1.0;
    let variants: Vec<(String, f64)> = [
        (
            "dt 1/240, solver iterations 1".to_string(),
            DT,
            1usize,
            false,
        ),
        (
            "idle cube and tools asleep".to_string(),
            DT,
            iterations,
            true,
        ),
        (
            "dt 1/120 (same simulated time)".to_string(),
            1.0 / 120.0,
            iterations,
            false,
        ),
        (
            "dt 1/60 (same simulated time)".to_string(),
            1.0 / 60.0,
            iterations,
            false,
        ),
    ]
    .into_iter()
    .map(|(name, dt, it, sleep)| {
        let n = (sim_seconds / dt).round() as u64;
        let wall = (0..3)
            .map(|_| bare(&d, &scene, &urdf, n, (dt, it, sleep)))
            .fold(f64::INFINITY, f64::min);
        (name, sim_seconds / wall)
    })
    .collect();
    if json {
        let vs: Vec<String> = variants
            .iter()
            .map(|(n, r)| format!("{{\"variant\":\"{n}\",\"realtime\":{r:.1}}}"))
            .collect();
        println!(
            "{{\"trial_completed\":{ok},\"steps\":{steps},\"simulated_s\":{sim_seconds:.3},\"wall_s\":{wall:.4},\"steps_per_s\":{:.0},\"realtime\":{:.1},\"bare_steps_per_s\":{:.0},\"stepping_s\":{stepping:.4},\"overhead\":{overhead:.4},\"variants\":[{}]}}",
            steps as f64 / wall,
            sim_seconds / wall,
            steps as f64 / bare_wall,
            vs.join(",")
        );
        return;
    }
    println!(
        "whole trial (plan pick_up, position_tool, pull through the executive; hook_n3, cube right-back, pose from the final hs), best of 5, release:"
    );
    println!("  completed, cube out  {completed} of 5");
    println!("  physics steps        {steps} (dt 1/240, {sim_seconds:.2} s simulated)");
    println!("  wall                 {:.3} s", wall);
    println!("  steps per second     {:.0}", steps as f64 / wall);
    println!("  simulated s / wall s {:.1}", sim_seconds / wall);
    println!("  inside rapier's step {:.3} s", stepping);
    println!(
        "faber's overhead over the trial's own rapier steps: {:.1} %",
        overhead * 100.0
    );
    println!("bare rapier, the same world as many steps, the arm at rest:");
    println!("  steps per second     {:.0}", steps as f64 / bare_wall);
    println!("what would make it faster (bare stepping, simulated s / wall s):");
    for (n, r) in &variants {
        println!("  {n:<34} {r:.1}");
    }
}
