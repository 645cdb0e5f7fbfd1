//! The arm's kinematics on the shipped URDF: reach over the tabletop and
//! joint limits.

use faber_sim::kin::{Chain, Target};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};

fn chain(at: [f64; 3], yaw: f64) -> Chain {
    let text = std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../domains/robots/baxter_left_arm.urdf"
    ))
    .expect("the URDF is shipped");
    let robot = urdf_rs::read_from_string(&text).expect("valid URDF");
    let base = Isometry3::from_parts(
        Translation3::new(at[0], at[1], at[2]),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians()),
    );
    Chain::from_urdf(&robot, "hand", base).expect("a 7-joint arm")
}

/// Every point the trials of `tube_world` need, with the mount the scene
/// gives the arm (0, -0.25, 0.3), facing +y: the grasp points of the tools
/// in their row (0.1 m from each handle's front end), the hand over the
/// handle at each of the four cube places (right: the handle at x 0.015,
/// left at -0.015; back: its centre at y 0.562, front 0.412) and the end of
/// the 0.3 m pull, at the grasping height and the carrying height.
#[test]
fn the_arm_reaches_every_point_a_trial_needs() {
    let c = chain([0.0, -0.25, 0.3], 90.0);
    let home = [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0];
    let mut points = vec![];
    for i in 0..10 {
        points.push((-0.4275 + 0.095 * f64::from(i), 0.18));
    }
    for x in [-0.015, 0.015] {
        for y in [0.562, 0.412] {
            points.push((x, y - 0.1));
            points.push((x, y - 0.1 - 0.3));
        }
    }
    let mut missed = vec![];
    for (x, y) in points {
        for z in [0.014, 0.16] {
            let t = Target {
                position: Vector3::new(x, y, z),
                rotation: Chain::down(0.0),
            };
            match c.solve(&t, &home) {
                Some(q) => {
                    let at = c.tcp(&q).translation.vector;
                    assert!((at - t.position).norm() < 1e-3, "solved within 1 mm");
                    for (v, j) in q.iter().zip(&c.joints) {
                        assert!(
                            *v >= j.lower && *v <= j.upper,
                            "{} within its limits",
                            j.name
                        );
                    }
                }
                // The carrying height right over the mount is not needed.
                None if z > 0.1 && y < 0.05 => {}
                None => missed.push((x, y, z)),
            }
        }
    }
    assert!(missed.is_empty(), "unreachable: {missed:?}");
}

#[test]
fn a_point_beyond_the_arms_length_is_unreachable() {
    let c = chain([0.0, -0.25, 0.3], 90.0);
    for (x, y) in [(0.0, 1.4), (1.2, 0.3), (0.0, -0.9)] {
        let t = Target {
            position: Vector3::new(x, y, 0.02),
            rotation: Chain::down(0.0),
        };
        assert_eq!(c.solve(&t, &[0.0; 7]), None, "({x}, {y}) is out of reach");
    }
}

/// The URDF's velocity and effort limits reach the chain (the motors cap
/// their force at the effort, and no joint is streamed faster than its
/// velocity: `arm.rs`).
#[test]
fn the_chain_carries_the_urdfs_velocity_and_effort_limits() {
    let c = chain([0.0, -0.25, 0.3], 90.0);
    let limits: Vec<(&str, f64, f64)> = c
        .joints
        .iter()
        .map(|j| (j.name.as_str(), j.velocity, j.effort))
        .collect();
    assert_eq!(
        limits,
        vec![
            ("s0", 2.5, 60.0),
            ("s1", 2.5, 60.0),
            ("e0", 2.5, 60.0),
            ("e1", 2.5, 60.0),
            ("w0", 5.0, 20.0),
            ("w1", 5.0, 20.0),
            ("w2", 5.0, 20.0),
        ]
    );
}

/// `Backend::reachable`, which the learner asks before it turns a tool to
/// a yaw no example shows: in tube_pull, a left hook turned half round to
/// serve the tube's right half lies with its handle out of the tube's back
/// end, and its grip (0.1 m from the handle's front end, now the far one)
/// is beyond the arm; at the teacher's yaw, where the teacher's hook lay,
/// the arm takes it.
#[test]
fn the_simulated_arm_cannot_take_a_hook_turned_half_round_behind_the_cube() {
    use faber_world::Backend;
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let mut sim = faber_sim::sim::Sim::new(
        d.clone(),
        Some(crate::common::urdf()),
        faber_sim::sim::Options::default(),
    );
    let hook = crate::common::sym(&d, "hook_n4");
    assert_eq!(sim.reachable(hook, [0.015, 0.95, 180.0]), None, "not reset");
    sim.reset(&d.scenes[0], 1).expect("reset");
    assert_eq!(sim.reachable(hook, [0.015, 0.95, 180.0]), Some(false));
    assert_eq!(sim.reachable(hook, [0.015, 0.562, 0.0]), Some(true));
}
