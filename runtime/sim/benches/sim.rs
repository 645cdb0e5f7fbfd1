//! Simulation speed: a whole trial (grasp, place from the paper's final hs,
//! pull) in simulated seconds per wall second, against bare rapier stepping
//! of the same world (the same bodies, colliders and arm, motors holding,
//! no faber layer: no IK, no contact checks, no streaming), and the effect
//! of the step size and the solver's iterations.
//!
//! `cargo bench -p faber-sim --bench sim` (release, one core). Prints a
//! table; `--json` prints one JSON object.

use faber_compiler::ir::{Domain, Scene};
use faber_sim::sim::{Options, Sim};
use faber_sim::world::{DT, World};
use faber_world::{Arg, Backend, Call, Pose};
use std::time::Instant;

fn urdf() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../domains/robots/baxter_left_arm.urdf"
    ))
    .expect("the URDF is shipped")
}

fn call(d: &Domain, b: &str, args: Vec<Arg>) -> Call {
    Call {
        behaviour: d.symbols.get(b).expect("behaviour"),
        args,
    }
}

/// One trial by the behaviours; (physics steps, wall seconds, completed,
/// seconds inside rapier's steps).
fn trial(d: &Domain, scene: &Scene, urdf: &str, seed: u64) -> (u64, f64, bool, f64) {
    let mut sim = Sim::new(
        d.clone(),
        Some(urdf.to_string()),
        Options {
            perceive: false,
            ..Options::default()
        },
    );
    let t0 = Instant::now();
    sim.reset(scene, seed).expect("reset");
    let tool = Arg::Object(d.symbols.get("hook_n3").expect("tool"));
    let ok = [
        call(d, "grasp", vec![tool.clone()]),
        call(
            d,
            "place_tool",
            vec![
                tool.clone(),
                Arg::Pose(Pose {
                    x: 0.015,
                    y: 0.562,
                    yaw: 0.0,
                }),
            ],
        ),
        call(d, "pull_back", vec![tool, Arg::Number(0.3)]),
    ]
    .iter()
    .all(|c| sim.perform(c) == faber_world::Outcome::Completed);
    let wall = t0.elapsed().as_secs_f64();
    let stepping = sim.world().map_or(0.0, |w| w.stepping.as_secs_f64());
    (sim.steps(), wall, ok, stepping)
}

/// Bare stepping of the same world for `steps` steps: wall seconds.
fn bare(d: &Domain, scene: &Scene, urdf: &str, steps: u64, dt: f64, iterations: usize) -> f64 {
    let mut w = World::build(d, scene, Some(urdf)).expect("world");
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
    let _ = trial(&d, &scene, &urdf, 0);
    let mut best = (0u64, f64::INFINITY, true, 0.0);
    for seed in 1..=5 {
        let t = trial(&d, &scene, &urdf, seed);
        if t.1 < best.1 {
            best = t;
        }
    }
    let (steps, wall, ok, stepping) = best;
    let sim_seconds = steps as f64 * DT;
    let bare_wall = (0..3)
        .map(|_| bare(&d, &scene, &urdf, steps, DT, iterations))
        .fold(f64::INFINITY, f64::min);
    // faber's layers (IK, paths, streaming, contact checks, building the
    // world) over the time rapier's steps took in the same trial.
    let overhead = wall / stepping - 1.0;
    let variants: Vec<(String, f64)> = [
        ("dt 1/240, solver iterations 1".to_string(), DT, 1usize),
        (
            "dt 1/120 (same simulated time)".to_string(),
            1.0 / 120.0,
            iterations,
        ),
        (
            "dt 1/60 (same simulated time)".to_string(),
            1.0 / 60.0,
            iterations,
        ),
    ]
    .into_iter()
    .map(|(name, dt, it)| {
        let n = (sim_seconds / dt).round() as u64;
        let wall = (0..3)
            .map(|_| bare(&d, &scene, &urdf, n, dt, it))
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
    println!("whole trial (grasp, place, pull; hook_n3, cube right-back), best of 5, release:");
    println!("  completed            {ok}");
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
