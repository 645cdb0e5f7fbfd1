//! Simulation speed: a whole trial (grasp, place from the paper's final hs,
//! pull) in simulated seconds per wall second, against bare rapier stepping
//! of the same world (the same bodies, colliders and arm, motors holding,
//! no faber layer: no IK, no contact checks, no streaming), and the effect
//! of the step size and the solver's iterations (bare, and in whole trials).
//!
//! `cargo bench -p faber-sim-tests --bench sim` (release, one core). Prints a
//! table; `--json` prints one JSON object.

#[path = "../tests/common/mod.rs"]
mod common;

use common::{cube_out, trial_plan, trial_with, urdf};
use faber_compiler::ir::{Domain, Scene};
use faber_sim::sim::Options;
use faber_sim::world::{DT, SimScene};
use std::time::Instant;

/// One trial as the learner runs it ([`common::trial_with`]: the plan
/// pick_up → position_tool → pull for hook_n3 through the executive, the
/// pose solved from the paper's final hs against the true state) at the
/// simulator's `options`: (physics steps, wall seconds, completed with the
/// cube out of the tube, seconds inside rapier's steps).
fn trial(d: &Domain, seed: u64, options: Options) -> (u64, f64, bool, f64) {
    let t0 = Instant::now();
    let (trace, sim) = trial_with(d, d.scenes[0].clone(), "hook_n3", seed, options);
    let wall = t0.elapsed().as_secs_f64();
    let out = cube_out(&sim, d).0;
    let stepping = sim.world().map_or(0.0, |w| w.steps_taken().1.as_secs_f64());
    (sim.steps(), wall, trace.stop.is_none() && out, stepping)
}

/// The same trial as the learner runs it, perceiving: the executive reads
/// the camera's state, the grasp comes down where a view finds the handle
/// and the in-hand view looks at the held tool before it is placed
/// (`Options::default()`): (physics steps, wall seconds, completed with
/// the cube out).
fn trial_seeing(d: &Domain, seed: u64) -> (u64, f64, bool) {
    let t0 = Instant::now();
    let (d2, problem, steps) = trial_plan(d, d.scenes[0].clone(), "hook_n3");
    let mut sim = faber_sim::Sim::new(d2.clone(), Some(urdf()), Options::default());
    let options = faber_world::Options {
        seed,
        ..faber_world::Options::default()
    };
    let trace = faber_world::execute(&d2, problem, &steps, &mut sim, &d2.hypotheses, &options)
        .unwrap_or_else(|e| panic!("{e}"));
    let wall = t0.elapsed().as_secs_f64();
    let out = cube_out(&sim, &d2).0;
    (sim.steps(), wall, trace.stop.is_none() && out)
}

/// The best (fastest) of five trials at `options` after a warm-up, and how
/// many of the five completed with the cube out.
fn best_of_five(d: &Domain, options: Options) -> ((u64, f64, bool, f64), usize) {
    let _ = trial(d, 0, options);
    let mut best = (0u64, f64::INFINITY, true, 0.0);
    let mut completed = 0;
    for seed in 1..=5 {
        let t = trial(d, seed, options);
        completed += usize::from(t.2);
        if t.1 < best.1 {
            best = t;
        }
    }
    (best, completed)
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
    let mut w = SimScene::build(d, scene, Some(urdf)).expect("world");
    if sleep {
        w.let_bodies_sleep();
    }
    w.set_stepping(dt, iterations);
    let q = [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0];
    w.teleport_arm(&q);
    let t0 = Instant::now();
    for _ in 0..steps {
        w.step();
    }
    t0.elapsed().as_secs_f64()
}

fn main() {
    let json = std::env::args().any(|a| a == "--json");
    let d = faber_tests::compile_shipped("domains/tube_pull/expected/final.fab");
    let scene = d.scenes[0].clone();
    let urdf = common::urdf();
    let iterations = faber_sim::world::SimScene::build(&d, &scene, Some(&urdf))
        .expect("world")
        .stepping_with()
        .1;
    // Warm up, then the best of five trials.
    let (best, completed) = best_of_five(&d, Options::default());
    let (steps, wall, _, stepping) = best;
    let ok = completed == 5;
    let sim_seconds = steps as f64 * DT;
    let bare_wall = (0..3)
        .map(|_| bare(&d, &scene, &urdf, steps, (DT, iterations, false)))
        .fold(f64::INFINITY, f64::min);
    // The same trial perceiving, in the same run.
    let _ = trial_seeing(&d, 0);
    let seeing: Vec<(u64, f64, bool)> = (1..=5).map(|s| trial_seeing(&d, s)).collect();
    let seeing_ok = seeing.iter().filter(|t| t.2).count();
    let (seeing_steps, seeing_wall) = seeing
        .iter()
        .map(|t| (t.0, t.1))
        .fold((0, f64::INFINITY), |a, b| if b.1 < a.1 { b } else { a });
    let seeing_rt = seeing_steps as f64 * DT / seeing_wall;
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
    // The same whole trial at rapier's default 4 solver iterations (faber
    // uses `SOLVER_ITERATIONS`) and at 1: what it costs or gains, and whether
    // the grasp, the place and the pull still work.
    let whole: Vec<(usize, f64, f64, usize)> = [4usize, 1]
        .into_iter()
        .map(|n| {
            let options = Options {
                solver_iterations: Some(n),
                ..Options::default()
            };
            let ((steps, wall, _, _), completed) = best_of_five(&d, options);
            (n, steps as f64 / wall, steps as f64 * DT / wall, completed)
        })
        .collect();
    if json {
        let ws: Vec<String> = whole
            .iter()
            .map(|(n, sps, rt, c)| {
                format!("{{\"solver_iterations\":{n},\"steps_per_s\":{sps:.0},\"realtime\":{rt:.1},\"completed_of_5\":{c}}}")
            })
            .collect();
        let vs: Vec<String> = variants
            .iter()
            .map(|(n, r)| format!("{{\"variant\":\"{n}\",\"realtime\":{r:.1}}}"))
            .collect();
        println!(
            "{{\"seeing\":{{\"steps\":{seeing_steps},\"wall_s\":{seeing_wall:.4},\"realtime\":{seeing_rt:.1},\"completed_of_5\":{seeing_ok}}},\"trial_completed\":{ok},\"steps\":{steps},\"simulated_s\":{sim_seconds:.3},\"wall_s\":{wall:.4},\"steps_per_s\":{:.0},\"realtime\":{:.1},\"bare_steps_per_s\":{:.0},\"stepping_s\":{stepping:.4},\"overhead\":{overhead:.4},\"variants\":[{}],\"whole_trial_variants\":[{}]}}",
            steps as f64 / wall,
            sim_seconds / wall,
            steps as f64 / bare_wall,
            vs.join(","),
            ws.join(",")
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
        "the same trial perceiving (the executive reads the camera; the grasp and the in-hand view look), best of 5:"
    );
    println!("  completed, cube out  {seeing_ok} of 5");
    println!(
        "  physics steps        {seeing_steps} ({:.2} s simulated)",
        seeing_steps as f64 * DT
    );
    println!("  wall                 {seeing_wall:.3} s");
    println!("  simulated s / wall s {seeing_rt:.1}");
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
    println!(
        "the whole trial at other solver iterations (faber uses {}; best of 5):",
        faber_sim::world::SOLVER_ITERATIONS
    );
    for (n, sps, rt, c) in &whole {
        println!(
            "  solver iterations {n}: {sps:.0} steps/s, {rt:.1} simulated s / wall s, completed with the cube out {c} of 5"
        );
    }
}
