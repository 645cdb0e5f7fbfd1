//! The robot acts on what it sees: the grasp on the handle as the camera
//! finds it, the held tool's pose from the in-hand view (`faber_sim::look`)
//! before it is placed; and no behaviour reads the world's true poses.

use crate::common::{cube_out, extent, scene_at, sym, trial_plan, urdf};
use faber_compiler::ir::{Domain, Scene, State};
use faber_sim::sim::{Options, Sim};
use faber_world::{Backend, Call, CallOutcome, Failure, Trace, WorldError, execute};

fn domain() -> Domain {
    faber_tests::compile_shipped("domains/tube_pull/expected/final.fab")
}

/// The simulator, with the held tool moved in the hand by `slip` (dx, dy
/// metres and dyaw degrees in the tool's frame) once each grasp has
/// closed: a grasp that shifted the tool. It keeps the true state after
/// the last placement.
struct Slipping {
    sim: Sim,
    slip: [f64; 3],
    placed: Option<State>,
}

impl Backend for Slipping {
    fn reset(&mut self, scene: &Scene, seed: u64) -> Result<(), WorldError> {
        self.sim.reset(scene, seed)
    }
    fn observe(&mut self) -> Result<State, WorldError> {
        self.sim.observe()
    }
    fn perform(&mut self, call: &Call) -> Result<CallOutcome, WorldError> {
        let out = self.sim.perform(call)?;
        let name = self.sim.domain().name(call.behaviour).to_string();
        if name == "grasp" && out == CallOutcome::Completed {
            let [dx, dy, dyaw] = self.slip;
            self.sim
                .slip(dx, dy, dyaw)
                .map_err(|f| WorldError::Backend(f.to_string()))?;
        }
        if name == "place_tool" {
            self.placed = self.sim.ground_truth();
        }
        Ok(out)
    }
    fn behaviours(&self) -> Vec<String> {
        self.sim.behaviours()
    }
    fn ground_truth(&self) -> Option<State> {
        self.sim.ground_truth()
    }
    fn actuator_noise(&self) -> Option<f64> {
        self.sim.actuator_noise()
    }
}

/// The trial (pick_up, position_tool, pull) with `tool` at `place`,
/// perceiving, the tool slipped by `slip` in the hand after the grasp,
/// with the in-hand view or without: its trace, whether the cube came out,
/// and how far the placed handle's centre lay from its target (metres;
/// infinite when the placement did not run).
fn slipped_trial(
    d: &Domain,
    place: &str,
    tool: &str,
    slip: [f64; 3],
    view: bool,
) -> (Trace, bool, f64) {
    let (d2, problem, steps) = trial_plan(d, scene_at(d, place), tool);
    let options = Options {
        in_hand_view: view,
        ..Options::default()
    };
    let mut b = Slipping {
        sim: Sim::new(d2.clone(), Some(urdf()), options),
        slip,
        placed: None,
    };
    let options = faber_world::Options {
        seed: 7,
        ..faber_world::Options::default()
    };
    let trace = execute(&d2, problem, &steps, &mut b, &d2.hypotheses, &options)
        .unwrap_or_else(|e| panic!("{e}"));
    let (out, _) = cube_out(&b.sim, &d2);
    // Placed: the handle's true centre against the target's.
    let target = trace.steps.iter().flat_map(|s| &s.calls).find_map(|c| {
        c.call.args.iter().find_map(|a| match a {
            faber_world::Arg::Pose(p) => Some(*p),
            _ => None,
        })
    });
    let off = match (target, &b.placed) {
        (Some(t), Some(truth)) => {
            let [x, y] = extent(truth, &d2, &format!("{tool}_handle")).centre();
            (x - t.x).hypot(y - t.y)
        }
        _ => f64::INFINITY,
    };
    (trace, out, off)
}

#[test]
fn an_in_hand_shift_seen_is_corrected_and_unseen_fails_the_placement() {
    // The tool slipped 2 cm sideways in the hand (seed 7 pinned).
    let d = domain();
    let slip = [-0.02, 0.0, 0.0];
    let (_, out, off) = slipped_trial(&d, "right_back", "hook_n1", slip, false);
    assert!(
        off > 0.015 && !out,
        "uncorrected: placed {:.1} mm off, cube out {out}",
        off * 1e3
    );
    let (trace, out, off) = slipped_trial(&d, "right_back", "hook_n1", slip, true);
    assert!(
        off < 0.004 && trace.stop.is_none() && out,
        "corrected: placed {:.1} mm off, {:?}, cube out {out}",
        off * 1e3,
        trace.stop
    );
    // Nothing slipped, the placement does without the view.
    let (trace, out, off) = slipped_trial(&d, "right_back", "hook_n1", [0.0; 3], false);
    assert!(
        off < 0.004 && trace.stop.is_none() && out,
        "{:?}, {off}",
        trace.stop
    );
}

#[test]
fn the_grasp_closes_where_the_camera_sees_the_handle() {
    // A camera off its calibration by 1 cm along x: the robot reaches for
    // the handle where it sees it, so its hand closes 1 cm off the true
    // handle (it still holds the 2 cm handle); with perception off it
    // closes on the true one.
    let d = domain();
    let scene = scene_at(&d, "right_back");
    let hand_x = |perceive: bool| {
        let mut sim = Sim::new(
            d.clone(),
            Some(urdf()),
            Options {
                perceive,
                noise: faber_sim::sim::Noise {
                    position: 0.0,
                    yaw: 0.0,
                },
                real: faber_sim::Realism {
                    camera_offset: [0.01, 0.0, 0.0],
                    ..faber_sim::Realism::default()
                },
                ..Options::default()
            },
        );
        sim.reset(&scene, 3).expect("reset");
        let call = Call {
            behaviour: sym(&d, "grasp"),
            args: vec![faber_world::Arg::Object(sym(&d, "hook_n1"))],
        };
        let out = sim.perform(&call).expect("grasp");
        assert_eq!(out, CallOutcome::Completed, "perceive {perceive}");
        let w = sim.world().expect("world");
        w.true_tool_point().expect("tcp").translation.x
    };
    let (seen, true_x) = (hand_x(true), hand_x(false));
    assert!(
        ((seen - true_x) + 0.01).abs() < 0.003,
        "the hand closed {:.1} mm from where perception off puts it",
        (seen - true_x) * 1e3
    );
}

#[test]
fn an_unseen_held_tool_fails_as_not_seen() {
    let f = Failure::NotSeen {
        what: "the held tool `hook_n1`".into(),
    };
    assert_eq!(
        f.to_string(),
        "not seen: the camera did not find the held tool `hook_n1`"
    );
}

/// The functions of `sim.rs` allowed to read a body's pose in the physics:
/// the camera's rendering, the digest, the true state for tests and
/// tables, perception off (perfect sight), the weld of a grasp, and the
/// tests' slip.
const MAY_READ_TRUTH: [&str; 7] = [
    "view",
    "mix",
    "true_extents",
    "locate",
    "weld",
    "slip",
    "fixed_obstacles",
];

#[test]
fn no_behaviour_reads_a_true_pose() {
    let src = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../sim/src/sim.rs"))
        .expect("sim.rs");
    let mut current = String::new();
    let mut readers = vec![];
    for line in src.lines() {
        let t = line.trim_start();
        if let Some(rest) = t
            .strip_prefix("fn ")
            .or_else(|| t.strip_prefix("pub fn "))
            .or_else(|| t.strip_prefix("pub(crate) fn "))
        {
            current = rest.split(['(', '<']).next().unwrap_or("").to_string();
        }
        if line.contains("physics.bodies[") && line.contains(".position()") {
            readers.push(current.clone());
        }
    }
    assert!(
        readers.iter().any(|r| r == "view"),
        "the scan finds the renderer: {readers:?}"
    );
    let wrong: Vec<&String> = readers
        .iter()
        .filter(|r| !MAY_READ_TRUTH.contains(&r.as_str()))
        .collect();
    assert!(wrong.is_empty(), "read the true pose: {wrong:?}");
    // `locate` reads it only with perception off.
    let locate = &src[src.find("fn locate(").expect("locate")..];
    let locate = &locate[..locate.find("\n    }\n").expect("its end")];
    let truth = locate
        .find("physics.bodies[")
        .expect("the perfect-sight branch");
    let guard = locate.find("if !self.options.perceive").expect("the guard");
    assert!(guard < truth, "the true pose is read only behind the guard");
}
