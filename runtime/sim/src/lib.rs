//! The simulated world: faber scenes as rapier3d worlds, a URDF arm, the
//! behaviours, a ray-cast camera and perception.

pub mod arm;
pub mod camera;
pub mod kin;
pub mod perceive;
pub mod sim;
pub mod world;
pub mod worlds;
