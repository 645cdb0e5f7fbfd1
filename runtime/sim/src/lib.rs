//! The simulated world: faber scenes as rapier3d worlds, a URDF arm, the
//! behaviours, a ray-cast camera and perception.

pub mod camera;
pub mod arm;
pub mod kin;
pub mod world;
pub mod perceive;
pub mod sim;
