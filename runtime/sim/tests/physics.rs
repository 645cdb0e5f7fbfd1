//! Physics through the whole robot: grasp, place, pull, read from the
//! cube's final pose.

use faber_compiler::ir::{Domain, Scene};
use faber_sim::sim::{Options, Sim};
use faber_world::{Arg, Backend, Call, Outcome, Pose};

fn domain() -> Domain {
    faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab")
}

fn urdf() -> String {
    std::fs::read_to_string(concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../../domains/robots/baxter_left_arm.urdf"
    ))
    .expect("the URDF is shipped")
}

fn scene(d: &Domain) -> Scene {
    d.scenes[0].clone()
}

fn call(d: &Domain, b: &str, args: Vec<Arg>) -> Call {
    Call {
        behaviour: d.symbols.get(b).expect("behaviour"),
        args,
    }
}

#[test]
fn the_teachers_pose_pulls_the_cube_out() {
    let d = domain();
    let s = scene(&d);
    let mut sim = Sim::new(d.clone(), Some(urdf()), Options::default());
    sim.reset(&s, 1).expect("reset");
    let tool = d.symbols.get("hook_n3").expect("tool");
    let cube = d.symbols.get("cube").expect("cube");
    let t0 = std::time::Instant::now();
    let o = sim.perform(&call(&d, "grasp", vec![Arg::Object(tool)]));
    eprintln!("grasp {o:?} {:?}", t0.elapsed());
    assert_eq!(o, Outcome::Completed);
    let o = sim.perform(&call(
        &d,
        "place_tool",
        vec![Arg::Object(tool), Arg::Pose(Pose { x: 0.015, y: 0.562, yaw: 0.0 })],
    ));
    eprintln!("place {o:?} {:?}", t0.elapsed());
    let gt = sim.ground_truth().expect("truth");
    for (o, e) in &gt.extents {
        eprintln!("{} {:?}", d.name(*o), e);
    }
    assert_eq!(o, Outcome::Completed);
    let o = sim.perform(&call(&d, "pull_back", vec![Arg::Object(tool), Arg::Number(0.3)]));
    eprintln!("pull {o:?} {:?}", t0.elapsed());
    let gt = sim.ground_truth().expect("truth");
    let e = gt.extents.iter().find(|(o, _)| *o == cube).expect("cube").1;
    eprintln!("cube {e:?}");
    assert_eq!(o, Outcome::Completed);
    assert!(e.ymax < 0.5, "the cube is out of the tube: {e:?}");
}
