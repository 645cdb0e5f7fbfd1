//! Physics through the whole robot, not a floating tool: the arm grasps the
//! tool, the constraint solver places it from the paper's final hs, the arm
//! pulls; success is read from the cube's final pose only.

use crate::common::{cube_out, extent, scene_at, sym, trial, urdf};
use faber_compiler::ir::{Domain, Scene};
use faber_sim::sim::{GripModel, Options, Sim};
use faber_world::{Arg, Backend, Call, CallOutcome, Failure, Pose};

fn final_domain() -> Domain {
    faber_tests::compile_shipped("domains/tube_pull/expected/final.fab")
}

#[test]
fn a_hook_pointing_to_the_cubes_side_pulls_it_out_from_each_place() {
    let d = final_domain();
    for (place, tool) in [
        ("right_back", "hook_n3"),
        ("right_front", "hook_w3"),
        ("left_back", "hook_n4"),
        ("left_front", "hook_w4"),
    ] {
        let (trace, sim) = trial(&d, scene_at(&d, place), tool, 11);
        let (out, c) = cube_out(&sim, &d);
        if trace.stop.is_some() {
            let st = sim.ground_truth().expect("truth");
            for part in ["handle", "hook"] {
                eprintln!(
                    "{place} {tool}_{part}: {:?}",
                    extent(&st, &d, &format!("{tool}_{part}"))
                );
            }
            for s in &trace.steps {
                for c in &s.calls {
                    for p in &c.poses {
                        eprintln!("solved {:?}", (p.solution.x, p.solution.y, p.solution.yaw));
                    }
                }
            }
        }
        assert_eq!(trace.stop, None, "{place} with {tool}: {:?}", trace.stop);
        assert!(
            out,
            "{place} with {tool}: the cube stayed in the tube at {c:?}"
        );
    }
}

fn perform(sim: &mut Sim, d: &Domain, b: &str, args: Vec<Arg>) -> CallOutcome {
    sim.perform(&Call {
        behaviour: sym(d, b),
        args,
    })
    .expect("a reset world with a robot")
}

/// Grasps `tool`, places it at `pose` and pulls it back 0.3 m: the
/// outcomes. With perfect sight (perception off: the behaviours act on the
/// true poses), so that what these tests pin is the contacts' doing, not
/// perception's millimetre (`acting.rs` tests acting on what is seen).
fn by_hand(d: &Domain, scene: &Scene, tool: &str, pose: Pose) -> (Vec<CallOutcome>, Sim) {
    let options = Options {
        perceive: false,
        ..Options::default()
    };
    by_hand_with(d, scene, options, tool, pose)
}

/// [`by_hand`] with these options.
fn by_hand_with(
    d: &Domain,
    scene: &Scene,
    options: Options,
    tool: &str,
    pose: Pose,
) -> (Vec<CallOutcome>, Sim) {
    let mut sim = Sim::new(d.clone(), Some(urdf()), options);
    sim.reset(scene, 5).expect("reset");
    let t = Arg::Object(sym(d, tool));
    let mut out = vec![perform(&mut sim, d, "grasp", vec![t.clone()])];
    out.push(perform(
        &mut sim,
        d,
        "place_tool",
        vec![t.clone(), Arg::Pose(pose)],
    ));
    out.push(perform(&mut sim, d, "pull_back", vec![t, Arg::Number(0.3)]));
    (out, sim)
}

#[test]
fn the_same_tool_at_the_mirrored_place_misses() {
    let d = final_domain();
    // The right hook with its handle on the cube's right flank: the hook
    // points away from the cube, along the tube's wall side.
    let scene = scene_at(&d, "left_back");
    // Cube at x -0.075..-0.025; the handle's left face 5 mm right of it.
    let (outcomes, sim) = by_hand(
        &d,
        &scene,
        "hook_n3",
        Pose {
            x: -0.01,
            y: 0.562,
            yaw: 0.0,
        },
    );
    let (out, c) = cube_out(&sim, &d);
    assert!(
        outcomes.iter().all(|o| *o == CallOutcome::Completed),
        "the motions complete: {outcomes:?}"
    );
    assert!(
        !out,
        "a hook pointing away leaves the cube in the tube: {c:?}"
    );
}

#[test]
fn a_hook_too_short_to_reach_behind_the_cube_misses() {
    let d = final_domain();
    let scene = scene_at(&d, "right_back");
    // hook_w1's hook reaches 0.03 m right of its handle; with the handle at
    // x -0.03..-0.01 the hook ends at x 0.02, short of the cube's left face
    // (0.025): it passes beside the cube.
    let (outcomes, sim) = by_hand(
        &d,
        &scene,
        "hook_w1",
        Pose {
            x: -0.02,
            y: 0.562,
            yaw: 0.0,
        },
    );
    let (out, c) = cube_out(&sim, &d);
    assert!(
        outcomes.iter().all(|o| *o == CallOutcome::Completed),
        "the motions complete: {outcomes:?}"
    );
    assert!(!out, "a short hook passes beside the cube: {c:?}");
    assert!(c.ymin > 0.69, "the cube did not move: {c:?}");
}

#[test]
fn a_target_outside_the_arms_workspace_is_unreachable() {
    let d = final_domain();
    let scene = scene_at(&d, "right_back");
    let mut sim = Sim::new(d.clone(), Some(urdf()), Options::default());
    sim.reset(&scene, 5).expect("reset");
    let t = Arg::Object(sym(&d, "hook_n3"));
    assert_eq!(
        perform(&mut sim, &d, "grasp", vec![t.clone()]),
        CallOutcome::Completed
    );
    let far = Pose {
        x: 0.5,
        y: 1.4,
        yaw: 0.0,
    };
    assert_eq!(
        perform(&mut sim, &d, "place_tool", vec![t, Arg::Pose(far)]),
        CallOutcome::Failed(Failure::Unreachable)
    );
}

#[test]
fn the_same_seed_gives_the_same_trajectory_and_perceived_state() {
    let d = final_domain();
    let run = |seed| {
        let (trace, mut sim) = trial(&d, scene_at(&d, "right_back"), "hook_n3", seed);
        let seen = sim.observe().expect("observe");
        (sim.digest(), seen, format!("{:?}", trace.stop))
    };
    let a = run(21);
    let b = run(21);
    assert_eq!(a.0, b.0, "same digest");
    // Seed 21's trajectory, committed: a change to the physics, the arm or
    // the behaviours that moves any body shows here, and so does a rapier
    // that steps otherwise. Pinned on x86_64 with this workspace's pinned
    // rapier; rapier's `enhanced-determinism` is not enabled, so another
    // architecture may step otherwise (the README says so).
    assert_eq!(a.0, 0xc287_98d9_311d_001c, "seed 21's committed digest");
    assert_eq!(a.1, b.1, "same perceived state");
    let c = run(22);
    assert_ne!(
        a.0, c.0,
        "another seed, another trajectory (actuator noise)"
    );
}

#[test]
fn a_world_not_reset_or_without_a_robot_is_an_error_not_an_outcome() {
    let d = final_domain();
    let grasp = Call {
        behaviour: sym(&d, "grasp"),
        args: vec![Arg::Object(sym(&d, "hook_n3"))],
    };
    let mut sim = Sim::new(d.clone(), Some(urdf()), Options::default());
    assert_eq!(sim.perform(&grasp), Err(faber_world::WorldError::NotReset));
    // The scene without its robot.
    let mut bare = scene_at(&d, "right_back");
    bare.robot = None;
    let mut armless = Sim::new(d.clone(), None, Options::default());
    armless.reset(&bare, 1).expect("resets");
    assert_eq!(
        armless.perform(&grasp),
        Err(faber_world::WorldError::NoRobot)
    );
}

#[test]
fn the_held_tool_moves_as_push_forward_and_slide_say() {
    let mut d = final_domain();
    for b in ["push_forward", "slide"] {
        d.symbols.intern(b);
    }
    let scene = scene_at(&d, "left_back");
    let mut sim = Sim::new(d.clone(), Some(urdf()), Options::default());
    sim.reset(&scene, 5).expect("reset");
    let t = Arg::Object(sym(&d, "hook_n3"));
    // The teacher's pose in the tube's empty right half (the cube is in
    // the left back).
    let pose = Pose {
        x: 0.015,
        y: 0.562,
        yaw: 0.0,
    };
    let handle = |sim: &Sim| {
        let st = sim.ground_truth().expect("truth");
        extent(&st, &d, "hook_n3_handle")
    };
    assert_eq!(
        perform(&mut sim, &d, "grasp", vec![t.clone()]),
        CallOutcome::Completed
    );
    let placed = perform(&mut sim, &d, "place_tool", vec![t.clone(), Arg::Pose(pose)]);
    assert_eq!(placed, CallOutcome::Completed);
    // The arm lags under load and the move ends when its path does, so the
    // tool ends within about a centimetre of the commanded displacement.
    let near = |a: f64, b: f64| (a - b).abs() < 0.015;
    let at = handle(&sim);
    let pushed = perform(
        &mut sim,
        &d,
        "push_forward",
        vec![t.clone(), Arg::Number(0.05)],
    );
    assert_eq!(pushed, CallOutcome::Completed);
    let there = handle(&sim);
    assert!(
        near(there.ymin - at.ymin, 0.05) && near(there.xmin, at.xmin),
        "pushed 5 cm away from the robot: {at:?} → {there:?}"
    );
    let slid = perform(
        &mut sim,
        &d,
        "slide",
        vec![t.clone(), Arg::Number(-0.02), Arg::Number(-0.05)],
    );
    assert_eq!(slid, CallOutcome::Completed);
    let last = handle(&sim);
    assert!(
        near(last.xmin - there.xmin, -0.02) && near(last.ymin - there.ymin, -0.05),
        "slid 2 cm left and 5 cm toward the robot: {there:?} → {last:?}"
    );
    let bad = perform(
        &mut sim,
        &d,
        "slide",
        vec![t, Arg::Number(2.0), Arg::Number(0.0)],
    );
    assert!(
        matches!(&bad, CallOutcome::Failed(Failure::BadCall(m)) if m.contains("from -1 to 1")),
        "{bad:?}"
    );
}

#[test]
fn a_hook_that_brushes_the_tubes_wall_still_pulls_the_cube_out() {
    let d = final_domain();
    let scene = scene_at(&d, "right_back");
    // hook_n3's 6 cm hook from the handle's right face: with the handle's
    // centre at x 0.0205 the hook's tip is commanded to x 0.0905, half a
    // millimetre into the right wall (x 0.09..0.1). The simulator once
    // stopped any lowering within 0.5 mm of a wall; now the contact decides,
    // and the hook slides past the wall's face (seed 5 pinned).
    let pose = Pose {
        x: 0.0205,
        y: 0.562,
        yaw: 0.0,
    };
    let tip = pose.x + 0.01 + 0.06;
    assert!(tip > 0.09, "the commanded tip is in the wall: {tip}");
    let (outcomes, sim) = by_hand(&d, &scene, "hook_n3", pose);
    assert!(
        outcomes.iter().all(|o| *o == CallOutcome::Completed),
        "the motions complete: {outcomes:?}"
    );
    let (out, c) = cube_out(&sim, &d);
    assert!(out, "the cube comes out: {c:?}");
}

#[test]
fn a_tool_lowered_onto_the_tubes_wall_jams_there() {
    let d = final_domain();
    let scene = scene_at(&d, "right_back");
    // The handle's centre over the right wall: it comes to rest on the
    // wall's top, 8 cm above the table, and the lowering cannot finish.
    let (outcomes, _) = by_hand(
        &d,
        &scene,
        "hook_n3",
        Pose {
            x: 0.095,
            y: 0.562,
            yaw: 0.0,
        },
    );
    assert_eq!(outcomes[0], CallOutcome::Completed, "{outcomes:?}");
    assert_eq!(
        outcomes[1],
        CallOutcome::Failed(Failure::Jammed {
            against: "the tube's wall".into()
        }),
        "{outcomes:?}"
    );
}

#[test]
fn a_hand_that_passes_close_to_the_tube_without_pressing_on_it_goes_on() {
    let d = final_domain();
    let scene = scene_at(&d, "right_back");
    // hook_w5 (a 7.5 cm hook) with its handle well left of the cube: the
    // hand comes down just in front of the tube's front end, in a contact
    // the physics predicts at no force and no depth. That stopped the
    // motion as a collision (a held-out failure of seed 1's hypothesis);
    // only pressing on the tube does now (seed 5 pinned).
    let (outcomes, sim) = by_hand(
        &d,
        &scene,
        "hook_w5",
        Pose {
            x: -0.0395,
            y: 0.5692,
            yaw: 0.0,
        },
    );
    assert!(
        outcomes.iter().all(|o| *o == CallOutcome::Completed),
        "the motions complete: {outcomes:?}"
    );
    let (out, c) = cube_out(&sim, &d);
    assert!(out, "the cube comes out: {c:?}");
}

/// [`by_hand`] with the grasp held by the pads' friction
/// (`GripModel::Friction`), the cube at `place` made `mass` kilograms and
/// `friction` rough.
fn by_hand_by_friction(
    d: &Domain,
    place: &str,
    (mass, friction): (f64, f64),
    tool: &str,
    pose: Pose,
) -> (Vec<CallOutcome>, Sim) {
    let mut scene = scene_at(d, place);
    let cube = sym(d, "cube");
    for p in scene.placements.iter_mut().filter(|p| p.object == cube) {
        p.mass = Some(mass);
        p.friction = friction;
    }
    let options = Options {
        perceive: false,
        grip: GripModel::Friction,
        ..Options::default()
    };
    by_hand_with(d, &scene, options, tool, pose)
}

/// How far the held tool has turned and slid in the pads since the grasp
/// (degrees, metres).
fn slipped(sim: &Sim) -> (f64, f64) {
    let g = sim
        .world()
        .and_then(|w| w.grip())
        .expect("the hand holds the tool by friction");
    (g.turned, g.slid)
}

#[test]
fn a_grasp_held_by_friction_slips_when_the_hook_pulls_hard() {
    let d = final_domain();
    // hook_n3 6 mm behind the cube at right_back and 8 mm left of it,
    // pulled back 0.3 m: the cube (0.1 kg) comes out and the tool stays
    // where the fingers took it; made 10 kg and rough (friction 1), the
    // cube resists with about 100 N at the hook, 3.5 cm off the handle's
    // axis: more than the pads' friction holds (about 70 N along the
    // handle, 0.7 N·m about the approach axis, at the fingers' 50 N each),
    // and the tool turns in the hand (seed 5 pinned).
    let pose = Pose {
        x: 0.007,
        y: 0.570,
        yaw: 0.0,
    };
    let (light, sim) = by_hand_by_friction(&d, "right_back", (0.1, 0.5), "hook_n3", pose);
    assert!(
        light.iter().all(|o| *o == CallOutcome::Completed),
        "{light:?}"
    );
    let (turned, slid) = slipped(&sim);
    assert!(turned < 1.0 && slid < 0.002, "held: {turned}° {slid} m");
    assert!(cube_out(&sim, &d).0, "the light cube comes out");
    let (heavy, sim) = by_hand_by_friction(&d, "right_back", (10.0, 1.0), "hook_n3", pose);
    assert_eq!(heavy[..2], [CallOutcome::Completed, CallOutcome::Completed]);
    let (turned, slid) = slipped(&sim);
    assert!(
        turned > 5.0,
        "the tool turns in the hand: {turned}° ({slid} m), {heavy:?}"
    );
    assert!(!cube_out(&sim, &d).0, "the heavy cube stays");
}

#[test]
fn a_tool_out_of_the_fingers_is_a_lost_grip() {
    let d = final_domain();
    let scene = scene_at(&d, "right_back");
    let options = Options {
        perceive: false,
        grip: GripModel::Friction,
        ..Options::default()
    };
    let mut sim = Sim::new(d.clone(), Some(urdf()), options);
    sim.reset(&scene, 5).expect("reset");
    let t = Arg::Object(sym(&d, "hook_n3"));
    assert_eq!(
        perform(&mut sim, &d, "grasp", vec![t.clone()]),
        CallOutcome::Completed
    );
    // The tool moved 0.3 m along its handle, out from between the pads:
    // they touch nothing of it, and the next motion says so.
    sim.slip(0.0, 0.3, 0.0).expect("held");
    assert_eq!(
        perform(&mut sim, &d, "pull_back", vec![t, Arg::Number(0.05)]),
        CallOutcome::Failed(Failure::LostGrip)
    );
    assert!(sim.world().and_then(|w| w.grip()).is_some_and(|g| g.lost));
}

#[test]
fn a_hook_held_by_friction_that_brushes_the_wall_still_pulls_the_cube_out() {
    let d = final_domain();
    // hook_n5's 7.5 cm hook from the handle's left face: with the handle's
    // centre at x -0.0055 the hook's tip is commanded to x -0.0905, half a
    // millimetre into the left wall (x -0.1..-0.09), the handle 9.5 mm
    // from the cube and the hook 6 mm behind it. The lowering feels the
    // hook meet the wall's top, presses less than its bound, slides down
    // the wall's face, and the pull goes on (seed 5 pinned).
    let pose = Pose {
        x: -0.0055,
        y: 0.568,
        yaw: 0.0,
    };
    let tip = pose.x - 0.01 - 0.075;
    assert!(tip < -0.09, "the commanded tip is in the wall: {tip}");
    let (outcomes, sim) = by_hand_by_friction(&d, "left_back", (0.1, 0.5), "hook_n5", pose);
    assert!(
        outcomes.iter().all(|o| *o == CallOutcome::Completed),
        "the motions complete: {outcomes:?}"
    );
    let (out, c) = cube_out(&sim, &d);
    assert!(out, "the cube comes out: {c:?}");
}

#[test]
fn a_tool_held_by_friction_lowered_onto_the_cube_jams_on_it() {
    let d = final_domain();
    // hook_n3's hook over the cube's back half (its near edge 1.5 cm in
    // front of the cube's back face): the lowering meets the cube's top,
    // presses on it harder than its bound, and stops (seed 5 pinned). With
    // the weld the hook pushed the cube aside.
    let pose = Pose {
        x: 0.007,
        y: 0.547,
        yaw: 0.0,
    };
    let (outcomes, _) = by_hand_by_friction(&d, "right_back", (0.1, 0.5), "hook_n3", pose);
    assert_eq!(outcomes[0], CallOutcome::Completed, "{outcomes:?}");
    assert_eq!(
        outcomes[1],
        CallOutcome::Failed(Failure::Jammed {
            against: "`cube`".into()
        }),
        "{outcomes:?}"
    );
}
