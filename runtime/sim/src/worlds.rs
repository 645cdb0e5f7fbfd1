//! The simulator as the worlds of a learning task's media: `sim` with the
//! task's camera and actuator noise, and `sim-gap`, the second simulated
//! world that stands in for `real` without a robot (the task's `real { … }`
//! settings over the same). One place for `faber learn`, `faber eval` and
//! the learning study.
//!
//! `sim-gap` differs from `sim` as a real robot does, by default
//! ([`REAL_DEFAULTS`]) in what breaks sim-to-real transfer: the camera's
//! calibration, the joints' offsets and backlash, the latency of commands,
//! the objects' masses, the tools' manufacturing tolerance and where the
//! objects are laid out; each is a setting of `real { … }` that replaces
//! the default.

use crate::sim::{Options, Realism, Sim};
use faber_ir::ir::{Domain, LearnTask, Medium};
use faber_world::{Backend, Worlds};

/// How `sim-gap` differs from the scene when `real { … }` does not say:
/// the camera 2 mm and 1 mm off its calibration and turned 0.2° (its
/// focal length as calibrated: `camera focal` sets an error), each
/// joint offset by a draw of 0.05° (about 1 mm at the hand) with 0.05° of
/// backlash, 20 ms between a command and the motion, every mass 10 %
/// above the scene's, each tool part within ±1 mm of its definition, every
/// object within a 2 mm draw of its place.
pub const REAL_DEFAULTS: Realism = Realism {
    camera_offset: [0.002, -0.001, 0.2],
    camera_focal: 1.0,
    joint_offset: 0.05,
    backlash: 0.05,
    latency: 0.02,
    mass: 1.1,
    tool_tolerance: 0.001,
    placement_jitter: 0.002,
};

/// The simulator for `sim` and the gap world for `real`.
pub struct SimWorlds {
    domain: Domain,
    urdf: Option<String>,
    sim: Options,
    gap: Options,
}

impl SimWorlds {
    /// The worlds of `task` in `domain`; `urdf` is the scene's robot file.
    pub fn for_task(domain: Domain, urdf: Option<String>, task: &LearnTask) -> SimWorlds {
        let mut sim = Options {
            camera_noise: task.camera_noise,
            ..Options::default()
        };
        if let Some(n) = task.actuator_noise {
            sim.noise.position = n.std_dev;
        }
        let mut gap = sim;
        gap.friction = task.gap.friction;
        if let Some(n) = task.gap.camera_noise {
            gap.camera_noise = Some(n);
        }
        if let Some(n) = task.gap.actuator_noise {
            gap.noise.position = n.std_dev;
        }
        let g = &task.gap;
        let d = REAL_DEFAULTS;
        gap.real = Realism {
            camera_offset: g.camera_offset.unwrap_or(d.camera_offset),
            camera_focal: g.camera_focal.unwrap_or(d.camera_focal),
            joint_offset: g.joint_offset.unwrap_or(d.joint_offset),
            backlash: g.backlash.unwrap_or(d.backlash),
            latency: g.latency.unwrap_or(d.latency),
            mass: g.mass.unwrap_or(d.mass),
            tool_tolerance: g.tool_tolerance.unwrap_or(d.tool_tolerance),
            placement_jitter: g.placement_jitter.unwrap_or(d.placement_jitter),
        };
        SimWorlds {
            domain,
            urdf,
            sim,
            gap,
        }
    }
}

impl Worlds for SimWorlds {
    fn backend(&self, medium: Medium) -> Box<dyn Backend + Send> {
        let options = match medium {
            Medium::Sim => self.sim,
            Medium::Real => self.gap,
        };
        Box::new(Sim::new(self.domain.clone(), self.urdf.clone(), options))
    }
    fn name(&self, medium: Medium) -> String {
        match medium {
            Medium::Sim => "sim".into(),
            Medium::Real => "sim-gap".into(),
        }
    }
}
