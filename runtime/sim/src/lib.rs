//! The simulated world: faber scenes as rapier3d worlds, a URDF arm, the
//! behaviours, a ray-cast camera and perception.
//!
//! The door, re-exported here: [`Sim`] (the [`faber_world::Backend`] on one
//! scene, with its [`Options`]), [`SimWorlds`] (the worlds of a learning
//! run's media), and [`perceive`] (the paper's algorithm 4 on a camera
//! image). The modules stay public for the tests and the benches that
//! measure their parts (the camera model and renderer, the arm's
//! kinematics, a bare [`world::SimScene`] to time rapier's steps); the
//! world's bodies and the arm's motions are the crate's own (`arm` is
//! private, and the world's fields are `pub(crate)`); `transit` plans the
//! arm's moves through free space around the scene's objects; `look` finds
//! where the camera sees a held tool clear of the rest.
//!
//! Dependencies: `faber-ir`, `faber-world` (the `Backend` it implements),
//! rapier3d with rapier3d-urdf and urdf-rs, nalgebra (the arm's
//! kinematics), image and imageproc (perception). No parser, no planner,
//! no learner (a tidy test walks the tree).

mod arm;
pub mod camera;
mod grip;
pub mod kin;
pub mod look;
pub mod perceive;
pub mod sim;
pub mod transit;
pub mod world;
pub mod worlds;

pub use grip::GripState;
pub use perceive::{Perceived, PerceptionError, perceive};
pub use sim::{GripModel, Options, PRIMITIVES, Realism, Sim};
pub use world::{DT, SOLVER_ITERATIONS};
pub use worlds::SimWorlds;
