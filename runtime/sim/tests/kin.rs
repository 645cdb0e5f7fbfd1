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

#[test]
fn reach_over_the_table() {
    for mount in [
        [0.0, -0.3, 0.3],
        [0.0, -0.35, 0.35],
        [0.0, -0.25, 0.3],
        [0.0, -0.3, 0.4],
    ] {
        let c = chain(mount, 90.0);
        let mut missed = vec![];
        let mut n = 0;
        for xi in -6..=6 {
            for yi in 0..=9 {
                let (x, y) = (xi as f64 * 0.1, yi as f64 * 0.05);
                for z in [0.004, 0.15] {
                    n += 1;
                    let t = Target {
                        position: Vector3::new(x, y, z),
                        rotation: Chain::down(0.0),
                    };
                    if c.solve(&t, &[0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0])
                        .is_none()
                    {
                        missed.push((x, y, z));
                    }
                }
            }
        }
        eprintln!("mount {mount:?}: missed {}/{n}: {missed:?}", missed.len());
    }
}
