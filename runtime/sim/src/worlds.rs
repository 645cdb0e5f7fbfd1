//! The simulator as the worlds of a learning task's media: `sim` with the
//! task's camera and actuator noise, and `sim-gap`, the second simulated
//! world that stands in for `real` without a robot (the task's `real { … }`
//! settings over the same). One place for `faber learn`, `faber eval` and
//! the learning study.

use crate::sim::{Options, Sim};
use faber_ir::ir::{Domain, LearnTask, Medium};
use faber_world::{Backend, Worlds};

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
