//! Transit moves planned in joint space (`faber_sim::transit`): a move
//! whose straight joint line would sweep the hand through the tube's wall
//! goes around it, in the physics, without pressing on anything; a move
//! with nothing in its way is the straight line.

use crate::common::{scene_at, sym, urdf};
use faber_sim::kin::{Chain, Target};
use faber_sim::world::SimScene;
use faber_world::Failure;
use nalgebra::Vector3;

/// The tube_pull world with the arm's tool point at `start` (hand down),
/// settled there.
fn world_at(start: Vector3<f64>) -> (faber_compiler::ir::Domain, SimScene) {
    let d = faber_tests::compile_shipped("domains/tube_pull/expected/final.fab");
    let scene = scene_at(&d, "right_back");
    let mut w = SimScene::build(&d, &scene, Some(&urdf())).expect("the world");
    let home = [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0];
    w.teleport_arm(&home);
    let q = w
        .arm_solution(&Target {
            position: start,
            rotation: Chain::down(0.0),
        })
        .expect("the start is reachable");
    w.teleport_arm(&q);
    for _ in 0..240 {
        w.step();
    }
    (d, w)
}

/// Low beside the tube's left wall, near its open front end (the walls
/// are 8 cm high, at x ±0.1, from y 0.5).
const LEFT: [f64; 3] = [-0.15, 0.52, 0.07];
/// Low beside its right wall.
const RIGHT: [f64; 3] = [0.15, 0.52, 0.07];

fn target(p: [f64; 3]) -> Target {
    Target {
        position: Vector3::new(p[0], p[1], p[2]),
        rotation: Chain::down(0.0),
    }
}

#[test]
fn a_transit_goes_around_the_tube_where_the_straight_line_hits_it() {
    let goal = target(RIGHT);
    // The straight joint line: the model sees the tube in its way, and the
    // physics agrees: followed, the arm presses on the tube.
    let (d, mut straight) = world_at(Vector3::from(LEFT));
    let hit = straight
        .straight_transit_hits(&goal, None)
        .expect("the straight line passes the tube");
    assert_eq!(hit.1, sym(&d, "tube"), "{hit:?}");
    match straight.move_in_free_space(&goal, false) {
        Err(Failure::Collision { with }) => {
            assert!(with.contains(&format!("#{}", sym(&d, "tube").0)), "{with}");
        }
        other => panic!("the straight line should press on the tube: {other:?}"),
    }
    // Planned: around it, all the way, nothing pressed; the same path
    // twice from the same state (the planner's draws are seeded).
    let (_, mut planned) = world_at(Vector3::from(LEFT));
    let first = planned.plan_transit(&goal, None).expect("a path");
    let (_, again) = world_at(Vector3::from(LEFT));
    assert_eq!(again.plan_transit(&goal, None).expect("a path"), first);
    assert!(first.detour, "the path leaves the straight line");
    let t = planned
        .move_in_free_space(&goal, true)
        .expect("no collision on the way");
    assert!(t.detour);
    let end = planned.tool_point().expect("an arm").translation.vector;
    assert!(
        (end - goal.position).norm() < 0.015,
        "the tool point ends at the goal (sag aside): {end:?}"
    );
}

#[test]
fn a_transit_with_nothing_in_its_way_is_the_straight_line() {
    let (_, w) = world_at(Vector3::new(-0.2, 0.3, 0.16));
    let goal = target([0.2, 0.3, 0.16]);
    assert!(w.straight_transit_hits(&goal, None).is_none());
    let t = w.plan_transit(&goal, None).expect("a path");
    assert!(!t.detour);
    // Joint steps of at most 0.02 rad, ending at the solution.
    let q = w.arm_solution(&goal).expect("reachable");
    let last = t.path.last().expect("a path");
    assert!(faber_sim::kin::dist(last, &q) < 1e-9);
}
