//! The `real` medium's world differs from the scene as a real robot does
//! (`faber_sim::Realism`, set by `real { … }` or `REAL_DEFAULTS`): each
//! difference shows where it should, is drawn from the reset's seed, and
//! is absent in the simulator's world.

use crate::common::{extent, scene_at, sym, urdf};
use faber_compiler::ir::{Domain, Extent};
use faber_sim::sim::{Options, Realism, Sim};
use faber_sim::world::{SimScene, Variation};
use faber_world::Backend;

fn domain() -> Domain {
    faber_tests::compile_shipped("domains/tube_pull/expected/final.fab")
}

fn sim(d: &Domain, real: Realism, seed: u64) -> Sim {
    let mut s = Sim::new(
        d.clone(),
        Some(urdf()),
        Options {
            real,
            ..Options::default()
        },
    );
    s.reset(&scene_at(d, "right_back"), seed).expect("reset");
    s
}

fn centre(e: &Extent) -> [f64; 2] {
    e.centre()
}

/// What perception makes of the right-back scene (seed 5) in a world
/// that differs by `real`: the cube's centre and the table's extent.
fn seen(d: &Domain, real: Realism) -> ([f64; 2], Extent) {
    let mut s = sim(d, real, 5);
    let st = s.observe().expect("a look");
    (centre(&extent(&st, d, "cube")), extent(&st, d, "bench"))
}

#[test]
fn objects_are_laid_out_within_the_placement_jitter() {
    let d = domain();
    let truth = |real, seed| {
        let s = sim(&d, real, seed);
        let st = s.ground_truth().expect("truth");
        (centre(&extent(&st, &d, "cube")), extent(&st, &d, "bench"))
    };
    let (exact, bench) = truth(Realism::default(), 3);
    let jitter = Realism {
        placement_jitter: 0.005,
        ..Realism::default()
    };
    let (moved, bench_moved) = truth(jitter, 3);
    let shift = ((moved[0] - exact[0]).powi(2) + (moved[1] - exact[1]).powi(2)).sqrt();
    assert!(shift > 1e-4 && shift < 0.025, "the cube moved {shift} m");
    assert!(
        (bench.xmin - bench_moved.xmin).abs() < 1e-6,
        "the table stays"
    );
    assert_eq!(truth(jitter, 3).0, moved, "the same seed, the same layout");
    assert_ne!(truth(jitter, 4).0, moved, "another seed, another layout");
}

#[test]
fn tools_are_made_within_their_tolerance_and_masses_scaled() {
    let d = domain();
    let scene = scene_at(&d, "right_back");
    let exact = SimScene::build(&d, &scene, Some(&urdf())).expect("world");
    let vary = Variation {
        mass: 1.25,
        tool_tolerance: 0.002,
        seed: 9,
    };
    let made = SimScene::build_varied(&d, &scene, Some(&urdf()), &vary).expect("world");
    let cube = sym(&d, "cube");
    let ratio = made.mass_of(cube).expect("mass") / exact.mass_of(cube).expect("mass");
    assert!((ratio - 1.25).abs() < 1e-4, "{ratio}");
    // The states' name does not matter here.
    let (a, b) = (
        faber_sim::sim::true_extents(&exact, cube),
        faber_sim::sim::true_extents(&made, cube),
    );
    let part = |st, p: &str| extent(st, &d, p);
    let mut differ = 0;
    for p in ["hook_n3_handle", "hook_n3_hook", "hook_w1_handle"] {
        let (x, y) = (part(&a, p), part(&b, p));
        let dw = ((y.xmax - y.xmin) - (x.xmax - x.xmin)).abs();
        let dl = ((y.ymax - y.ymin) - (x.ymax - x.ymin)).abs();
        assert!(dw <= 0.002 + 1e-9 && dl <= 0.002 + 1e-9, "{p}: {dw} {dl}");
        if dw > 1e-5 || dl > 1e-5 {
            differ += 1;
        }
    }
    assert!(differ > 0, "the tolerance changes some part");
}

#[test]
fn a_camera_off_its_calibration_shifts_what_perception_sees() {
    let d = domain();
    let (calibrated, _) = seen(&d, Realism::default());
    let (off, _) = seen(
        &d,
        Realism {
            camera_offset: [0.01, -0.006, 0.0],
            ..Realism::default()
        },
    );
    // The camera 1 cm to the right sees the cube 1 cm to the left of it.
    let (dx, dy) = (off[0] - calibrated[0], off[1] - calibrated[1]);
    assert!((dx + 0.01).abs() < 0.002, "dx {dx}");
    assert!((dy - 0.006).abs() < 0.002, "dy {dy}");
}

#[test]
fn a_focal_length_off_its_calibration_scales_what_perception_sees() {
    // A focal length 3 % longer than calibrated: everything is seen 3 %
    // farther from the point under the camera (0, 0.5), the cube at the
    // right back about 23 cm out, so about 7 mm farther; and the table's
    // width 3 % more.
    let d = domain();
    let (calibrated, bench) = seen(&d, Realism::default());
    let (long, bench_long) = seen(
        &d,
        Realism {
            camera_focal: 1.03,
            ..Realism::default()
        },
    );
    let out = |p: [f64; 2]| p[0].hypot(p[1] - 0.5);
    let ratio = out(long) / out(calibrated);
    assert!(
        (ratio - 1.03).abs() < 0.01,
        "the cube {ratio:.4}× as far out"
    );
    let width = |e: &Extent| e.xmax - e.xmin;
    let w = width(&bench_long) / width(&bench);
    assert!((w - 1.03).abs() < 0.003, "the table {w:.4}× as wide");
}

#[test]
fn joint_offsets_put_the_hand_where_the_encoders_do_not_say() {
    let d = domain();
    let gap = |real| {
        let s = sim(&d, real, 2);
        let w = s.world().expect("a world");
        let (said, is) = (
            w.tool_point().expect("arm").translation.vector,
            w.true_tool_point().expect("arm").translation.vector,
        );
        (said - is).norm()
    };
    assert!(gap(Realism::default()) < 1e-9);
    let off = gap(Realism {
        joint_offset: 0.5,
        ..Realism::default()
    });
    assert!(off > 0.001 && off < 0.05, "{off} m");
}

#[test]
fn latency_delays_and_backlash_offsets_a_motion() {
    use faber_sim::kin::{Chain, Target};
    use nalgebra::Vector3;
    let d = domain();
    let goal = Target {
        position: Vector3::new(0.0, 0.25, 0.16),
        rotation: Chain::down(0.0),
    };
    // From beside the goal to it: the steps the move took, and how far
    // the base joint (s0, turning about the vertical, which gravity does
    // not load) stopped from the goal's solution.
    let run = |real: Realism, from_x: f64| {
        let mut s = sim(&d, real, 1);
        let w = s.world_mut().expect("a world");
        let start = Target {
            position: Vector3::new(from_x, 0.25, 0.16),
            ..goal
        };
        w.move_in_free_space(&start, false).expect("to the start");
        let q = w.arm_solution(&goal).expect("reachable");
        let (steps0, _) = w.steps_taken();
        w.move_in_free_space(&goal, false).expect("to the goal");
        let (steps1, _) = w.steps_taken();
        // Held there for 2 s: where the joint comes to rest.
        for _ in 0..480 {
            w.step();
        }
        (steps1 - steps0, (w.arm_joints()[0] - q[0]).to_degrees())
    };
    let (plain, _) = run(Realism::default(), -0.1);
    let (late, _) = run(
        Realism {
            latency: 0.1,
            ..Realism::default()
        },
        -0.1,
    );
    assert!(
        late >= plain + 20,
        "{plain} steps, {late} with 100 ms of latency"
    );
    let slack = Realism {
        backlash: 1.0,
        ..Realism::default()
    };
    // Against the same move without it.
    let short = |x| run(slack, x).1 - run(Realism::default(), x).1;
    let (a, b) = (short(-0.1), short(0.1));
    for (x, s) in [(-0.1, a), (0.1, b)] {
        assert!(
            (s.abs() - 0.5).abs() < 0.2,
            "from x {x}: s0 a further {s} degrees off with 1 degree of backlash"
        );
    }
    assert!(a * b < 0.0, "short on the side it came from: {a}, {b}");
}
