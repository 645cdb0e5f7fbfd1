//! Scenes, primitive states and demonstrations.
//!
//! The world frame (see `docs/language.md`): x grows to the robot's right,
//! y away from the robot, z up; z = 0 is the table's top. Lengths are
//! metres, angles degrees, masses kilograms.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// The friction coefficient of an object when neither it nor its scene sets one.
pub const DEFAULT_FRICTION: f64 = 0.5;

/// The restitution of an object when neither it nor its scene sets one.
pub const DEFAULT_RESTITUTION: f64 = 0.0;

/// Gaussian noise. For a camera it is added to every pixel's intensity, on
/// a scale where 0 is black and 1 is white (the paper's σ = 0.21).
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
    /// The horizontal field of view (degrees). The camera is a pinhole
    /// looking straight down (−z), image columns along +x, rows along −y.
    pub fov: f64,
}

/// The horizontal field of view of a camera that sets none (degrees).
pub const DEFAULT_FOV: f64 = 50.0;

/// The robot of a scene: its URDF file and where its root link stands.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Robot {
    /// The URDF file, as written (relative to the file it is written in).
    pub path: String,
    /// Where the URDF's root link's origin stands (metres).
    pub position: [f64; 3],
    /// The root's rotation about the vertical (degrees, counter-clockwise
    /// seen from above). At yaw 0 the URDF's +x is the world's +x.
    pub yaw: f64,
    /// The `robot` entry.
    pub span: Option<Span>,
}

/// A shape for the simulator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A solid box of the object's size.
    Box,
    /// An open channel along the object's own y axis: two walls of this
    /// thickness on its left and right, each the box's full length and
    /// height; no floor (it stands on what is below it), no top (a hook is
    /// lowered into it from above) and open at its front and back ends.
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
    /// The centre of the object's box (metres); for a tool, the centre of
    /// its handle's box.
    pub position: [f64; 3],
    /// Size along x, y, z at yaw 0 (none for tools, whose geometry is their
    /// definition).
    pub size: Option<[f64; 3]>,
    /// Rotation about the vertical axis through `position` (degrees),
    /// counter-clockwise seen from above. At yaw 0 a tool's handle runs
    /// along +y with its back end away from the robot.
    pub yaw: f64,
    /// Shape.
    pub shape: Shape,
    /// Mass (kg), where given.
    pub mass: Option<f64>,
    /// Friction coefficient: the object's own, else the scene's default,
    /// else [`DEFAULT_FRICTION`].
    pub friction: f64,
    /// Restitution (0 no bounce, 1 elastic): the object's own, else the
    /// scene's default, else [`DEFAULT_RESTITUTION`].
    pub restitution: f64,
}

/// A scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Name.
    pub name: Symbol,
    /// The robot.
    pub robot: Option<Robot>,
    /// The camera.
    pub camera: Option<Camera>,
    /// Objects.
    pub placements: Vec<Placement>,
    /// The friction of objects that set none (`default friction …;`).
    pub friction: f64,
    /// The restitution of objects that set none.
    pub restitution: f64,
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

/// How deep two solids may overlap, or how far an object may sit off its
/// support, before the scene checks call it so (metres): perception and
/// contact are not exact to less.
pub const CONTACT_TOLERANCE: f64 = 0.001;

/// A box in the world: what the simulator builds and the scene checks test.
/// Its local y axis is `axis`; its sizes along local x, y and z are twice
/// `half`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Solid {
    /// Index of the placement it belongs to.
    pub placement: usize,
    /// Its centre (metres).
    pub centre: [f64; 3],
    /// The unit vector of its local y axis in the table plane.
    pub axis: [f64; 2],
    /// Half its sizes along local x, y, z.
    pub half: [f64; 3],
}

impl Solid {
    /// The height of its bottom face.
    pub fn bottom(&self) -> f64 {
        self.centre[2] - self.half[2]
    }

    /// The height of its top face.
    pub fn top(&self) -> f64 {
        self.centre[2] + self.half[2]
    }

    /// Its four corners in the table plane.
    pub fn corners(&self) -> [[f64; 2]; 4] {
        let (u, r) = (self.axis, [self.axis[1], -self.axis[0]]);
        let (c, [hx, hy, _]) = ([self.centre[0], self.centre[1]], self.half);
        let at = |sx: f64, sy: f64| {
            [
                c[0] + sx * hx * r[0] + sy * hy * u[0],
                c[1] + sx * hx * r[1] + sy * hy * u[1],
            ]
        };
        [at(-1.0, -1.0), at(1.0, -1.0), at(1.0, 1.0), at(-1.0, 1.0)]
    }

    /// Whether a point of the table plane lies within its outline, allowing
    /// [`CONTACT_TOLERANCE`].
    pub fn covers(&self, p: [f64; 2]) -> bool {
        let (u, r) = (self.axis, [self.axis[1], -self.axis[0]]);
        let d = [p[0] - self.centre[0], p[1] - self.centre[1]];
        let along = d[0] * u[0] + d[1] * u[1];
        let across = d[0] * r[0] + d[1] * r[1];
        across.abs() <= self.half[0] + CONTACT_TOLERANCE
            && along.abs() <= self.half[1] + CONTACT_TOLERANCE
    }

    /// How deep the two outlines overlap in the table plane: the least
    /// overlap of their projections on the four edge directions (separating
    /// axes); zero or less when they are apart or only touch.
    pub fn plan_overlap(&self, other: &Solid) -> f64 {
        let (a, b) = (self.corners(), other.corners());
        let axes = [
            self.axis,
            [self.axis[1], -self.axis[0]],
            other.axis,
            [other.axis[1], -other.axis[0]],
        ];
        axes.iter()
            .map(|n| {
                let proj = |cs: &[[f64; 2]; 4]| {
                    cs.iter()
                        .map(|c| c[0] * n[0] + c[1] * n[1])
                        .fold((f64::INFINITY, f64::NEG_INFINITY), |(lo, hi), v| {
                            (lo.min(v), hi.max(v))
                        })
                };
                let ((alo, ahi), (blo, bhi)) = (proj(&a), proj(&b));
                ahi.min(bhi) - alo.max(blo)
            })
            .fold(f64::INFINITY, f64::min)
    }

    /// Whether the two solids interpenetrate by more than [`CONTACT_TOLERANCE`].
    pub fn interpenetrates(&self, other: &Solid) -> bool {
        let dz = self.top().min(other.top()) - self.bottom().max(other.bottom());
        dz > CONTACT_TOLERANCE && self.plan_overlap(other) > CONTACT_TOLERANCE
    }
}

/// Turns a vector of the table plane counter-clockwise by `yaw` degrees.
pub fn turn(v: [f64; 2], yaw: f64) -> [f64; 2] {
    let (s, c) = yaw.to_radians().sin_cos();
    [c * v[0] - s * v[1], s * v[0] + c * v[1]]
}

impl Domain {
    /// An attachment's end and side as [`ToolDef::poses`] reads them.
    pub fn attach_frame(&self, a: &Attachment) -> AttachFrame {
        AttachFrame {
            from_back: self.name(a.end) == "back",
            side: match a.side.map(|s| self.name(s)) {
                Some("right") => 1,
                Some(_) => -1,
                None => 0,
            },
        }
    }

    /// The solids of a scene's placements, in order: a box is one, a tube
    /// its two walls, a tool one per part (see [`ToolDef::poses`]).
    pub fn solids(&self, scene: &Scene) -> Vec<Solid> {
        let mut out = vec![];
        for (i, p) in scene.placements.iter().enumerate() {
            let pos = p.position;
            let place = |local: [f64; 2], z: f64, axis: [f64; 2], half: [f64; 3]| {
                let d = turn(local, p.yaw);
                Solid {
                    placement: i,
                    centre: [pos[0] + d[0], pos[1] + d[1], pos[2] + z],
                    axis: turn(axis, p.yaw),
                    half,
                }
            };
            match (p.shape, p.size) {
                (Shape::Box, Some(s)) => {
                    out.push(place(
                        [0.0; 2],
                        0.0,
                        [0.0, 1.0],
                        [s[0] / 2.0, s[1] / 2.0, s[2] / 2.0],
                    ));
                }
                (Shape::Tube { wall }, Some(s)) => {
                    let x = s[0] / 2.0 - wall / 2.0;
                    for sx in [-x, x] {
                        let half = [wall / 2.0, s[1] / 2.0, s[2] / 2.0];
                        out.push(place([sx, 0.0], 0.0, [0.0, 1.0], half));
                    }
                }
                _ => {
                    let Some(tool) = self.tools.iter().find(|t| t.name == p.object) else {
                        continue;
                    };
                    let poses = tool.poses(|a| self.attach_frame(a));
                    for (part, pose) in tool.parts.iter().zip(poses) {
                        let b = part.bar;
                        let half = [b.width / 2.0, b.length / 2.0, b.height / 2.0];
                        out.push(place(pose.centre, pose.z, pose.axis, half));
                    }
                }
            }
        }
        out
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn cube(x: f64, y: f64) -> Solid {
        Solid {
            placement: 0,
            centre: [x, y, 0.025],
            axis: [0.0, 1.0],
            half: [0.025; 3],
        }
    }

    #[test]
    fn boxes_that_only_touch_do_not_interpenetrate() {
        assert!(!cube(0.0, 0.0).interpenetrates(&cube(0.05, 0.0)));
        assert!(cube(0.0, 0.0).interpenetrates(&cube(0.04, 0.0)));
    }

    #[test]
    fn a_turned_box_overlaps_by_its_corner() {
        let mut turned = cube(0.06, 0.0);
        turned.axis = turn([0.0, 1.0], 45.0);
        // The turned cube's corner reaches 0.06 - 0.025 * sqrt 2 = 0.0246 < 0.025.
        assert!(cube(0.0, 0.0).plan_overlap(&turned) < CONTACT_TOLERANCE);
        turned.centre[0] = 0.055;
        assert!(cube(0.0, 0.0).interpenetrates(&turned));
    }

    #[test]
    fn yaw_turns_counter_clockwise_seen_from_above() {
        let v = turn([0.0, 1.0], 90.0);
        assert!((v[0] + 1.0).abs() < 1e-12 && v[1].abs() < 1e-12);
    }
}
