//! Scenes, primitive states and demonstrations.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// Gaussian noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Noise {
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub std_dev: f64,
}

/// A camera looking down on a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// Name.
    pub name: Symbol,
    /// Position (metres).
    pub position: [f64; 3],
    /// Image size in pixels.
    pub resolution: [u32; 2],
    /// Pixel noise.
    pub noise: Option<Noise>,
}

/// A shape for the simulator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A solid box of the object's size.
    Box,
    /// A tube along y, open at front and back, with this wall thickness.
    Tube {
        /// Wall thickness (metres).
        wall: f64,
    },
    /// The object's tool geometry.
    Tool,
}

/// An object placed in a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// The object.
    pub object: Symbol,
    /// Centre position (metres).
    pub position: [f64; 3],
    /// Size (none for tools, whose geometry is their definition).
    pub size: Option<[f64; 3]>,
    /// Rotation about the vertical axis (degrees).
    pub yaw: f64,
    /// Shape.
    pub shape: Shape,
    /// Mass (kg), where given.
    pub mass: Option<f64>,
}

/// A scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Name.
    pub name: Symbol,
    /// URDF path of the robot, as written (relative to the file it is written in).
    pub robot: Option<String>,
    /// The camera.
    pub camera: Option<Camera>,
    /// Objects.
    pub placements: Vec<Placement>,
    /// Definition site.
    pub span: Option<Span>,
}

/// A primitive state: object extents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Name (a fresh one for inline states).
    pub name: Symbol,
    /// `(object, extent)` in source order.
    pub extents: Vec<(Symbol, Extent)>,
}

/// A teacher's demonstration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Demo {
    /// Name.
    pub name: Symbol,
    /// The scene it happened in.
    pub scene: Option<Symbol>,
    /// The ground action that was shown, e.g. `position_tool(hook_a, cube)`.
    pub action: Term,
    /// The primitive state observed when the action's effect held.
    pub state: State,
    /// Definition site.
    pub span: Option<Span>,
}
