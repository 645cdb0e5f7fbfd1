//! Tools: parts with sizes and attachments, and the one definition of where
//! each part lies in its tool's frame (used by the checker's scene checks
//! and by the simulator, so the two cannot disagree).
//!
//! The tool frame (see `docs/language.md`): the origin is the centre of the
//! handle's box; +y runs along the handle toward its `back` end, +x toward
//! its `right` side, +z up. Every part lies flat: its bottom face is level
//! with the handle's.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// How far from 90° an angle may be and still be a right angle (degrees):
/// a perceived 89.9° is a right angle, 85° is acute.
pub const RIGHT_ANGLE_TOLERANCE: f64 = 2.0;

/// How close to an end an attached part's near face must lie (metres) for
/// `attached_end` to hold of that end.
pub const ATTACHED_END_TOLERANCE: f64 = 0.01;

/// The class of an angle in degrees: `right_angle` within
/// [`RIGHT_ANGLE_TOLERANCE`] of 90, else `acute` or `obtuse`.
pub fn angle_class(degrees: f64) -> &'static str {
    if (degrees - 90.0).abs() <= RIGHT_ANGLE_TOLERANCE {
        "right_angle"
    } else if degrees < 90.0 {
        "acute"
    } else {
        "obtuse"
    }
}

/// A box part of a tool: length along its own axis, width, height (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bar {
    /// Along the part's axis.
    pub length: f64,
    /// Across it, in the table plane.
    pub width: f64,
    /// Vertical.
    pub height: f64,
}

/// How a part hangs on another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attachment {
    /// Index of the part it is attached to (its base).
    pub to: u32,
    /// The end of the base the position is measured from (`front` or `back`).
    pub end: Symbol,
    /// How far the attached part's near face lies from that end (metres;
    /// 0 is flush with the end).
    pub offset: f64,
    /// Which side of the base it reaches to (`left` or `right`); `None` when
    /// it is centred across the base (a T's crossbar), reaching both ways.
    pub side: Option<Symbol>,
    /// The angle's class (`right_angle`, `acute`, `obtuse`).
    pub angle: Symbol,
    /// The angle in degrees between the attached part's axis and the base's
    /// axis pointing away from [`Attachment::end`] (toward the other end).
    pub degrees: f64,
    /// The end of the base the attached part's free end leans toward
    /// (`front` or `back`); `None` for a right angle.
    pub lean: Option<Symbol>,
}

/// One part of a tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// Its name inside the tool (`handle`, `hook`).
    pub name: Symbol,
    /// The object atom that names it in facts and states (`hook_a_handle`).
    pub object: Symbol,
    /// Its geometry.
    pub bar: Bar,
    /// None for the root part (the handle).
    pub attachment: Option<Attachment>,
}

/// A concrete tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToolDef {
    /// The tool's object atom.
    pub name: Symbol,
    /// The family it was instantiated from, with its arguments.
    pub family: Option<(Symbol, Vec<f64>)>,
    /// Its parts; the first is the root.
    pub parts: Vec<Part>,
    /// The structural facts derived from it (also present in [`Domain::clauses`]).
    pub facts: Vec<Term>,
    /// Definition site.
    pub span: Option<Span>,
}

/// Where a part lies in its tool's frame.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PartPose {
    /// The centre of the part's box in the table plane (metres).
    pub centre: [f64; 2],
    /// The unit vector of the part's axis (from its front end to its back end).
    pub axis: [f64; 2],
    /// The height of the box's centre above the handle's centre (metres).
    pub z: f64,
}

impl PartPose {
    /// The right of the axis: the axis turned clockwise seen from above.
    pub fn right(&self) -> [f64; 2] {
        [self.axis[1], -self.axis[0]]
    }
}

/// What [`ToolDef::poses`] needs to know of an attachment's symbols.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct AttachFrame {
    /// The position is measured from the base's back end.
    pub from_back: bool,
    /// +1 right, -1 left, 0 across.
    pub side: i8,
}

impl ToolDef {
    /// Each part's pose in the tool frame, in part order. `frame` reads an
    /// attachment's end and side (symbols need the domain's interner).
    ///
    /// An attached part's axis starts at its joint: on the base's side face
    /// (on the base's axis for a part across it), at the part's centre line,
    /// which lies `offset + width / 2` from the named end. The axis makes
    /// `degrees` with the base's axis pointing away from that end, turned
    /// toward the side. A part across its base is centred on the joint.
    pub fn poses(&self, frame: impl Fn(&Attachment) -> AttachFrame) -> Vec<PartPose> {
        let mut poses: Vec<PartPose> = Vec::with_capacity(self.parts.len());
        let base_h = self.parts.first().map_or(0.0, |p| p.bar.height);
        for p in &self.parts {
            let z = (p.bar.height - base_h) / 2.0;
            let pose = match &p.attachment {
                None => PartPose {
                    centre: [0.0, 0.0],
                    axis: [0.0, 1.0],
                    z,
                },
                Some(a) => {
                    let Some(base) = poses.get(a.to as usize).copied() else {
                        break;
                    };
                    let b = self.parts[a.to as usize].bar;
                    attached_pose(&base, b, p.bar, a, frame(a), z)
                }
            };
            poses.push(pose);
        }
        poses
    }
}

/// The pose of a part attached to `base` (a bar `b`); see [`ToolDef::poses`].
fn attached_pose(
    base: &PartPose,
    b: Bar,
    part: Bar,
    a: &Attachment,
    f: AttachFrame,
    z: f64,
) -> PartPose {
    let s_end = if f.from_back { 1.0 } else { -1.0 };
    let t = s_end * (b.length / 2.0 - a.offset - part.width / 2.0);
    let (u, r) = (base.axis, base.right());
    let side = f64::from(f.side);
    let across = f.side == 0;
    let out = if across {
        r
    } else {
        [side * r[0], side * r[1]]
    };
    let reference = [-s_end * u[0], -s_end * u[1]];
    let (c, s) = (a.degrees.to_radians().cos(), a.degrees.to_radians().sin());
    let axis = [c * reference[0] + s * out[0], c * reference[1] + s * out[1]];
    let face = if across { 0.0 } else { b.width / 2.0 };
    let joint = [
        base.centre[0] + t * u[0] + face * out[0],
        base.centre[1] + t * u[1] + face * out[1],
    ];
    let reach = if across { 0.0 } else { part.length / 2.0 };
    PartPose {
        centre: [joint[0] + reach * axis[0], joint[1] + reach * axis[1]],
        axis,
        z,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn tool(attach: Attachment, hook: Bar) -> ToolDef {
        let bar = Bar {
            length: 0.4,
            width: 0.02,
            height: 0.02,
        };
        ToolDef {
            name: Symbol(0),
            family: None,
            parts: vec![
                Part {
                    name: Symbol(0),
                    object: Symbol(0),
                    bar,
                    attachment: None,
                },
                Part {
                    name: Symbol(0),
                    object: Symbol(0),
                    bar: hook,
                    attachment: Some(attach),
                },
            ],
            facts: vec![],
            span: None,
        }
    }

    fn attach(offset: f64, degrees: f64) -> Attachment {
        Attachment {
            to: 0,
            end: Symbol(0),
            offset,
            side: Some(Symbol(0)),
            angle: Symbol(0),
            degrees,
            lean: None,
        }
    }

    const HOOK: Bar = Bar {
        length: 0.06,
        width: 0.012,
        height: 0.02,
    };

    fn close(a: [f64; 2], b: [f64; 2]) -> bool {
        (a[0] - b[0]).abs() < 1e-12 && (a[1] - b[1]).abs() < 1e-12
    }

    #[test]
    fn a_right_hook_at_the_back_lies_flush_with_the_end_on_the_right() {
        let t = tool(attach(0.0, 90.0), HOOK);
        let frame = AttachFrame {
            from_back: true,
            side: 1,
        };
        let p = t.poses(|_| frame);
        // Handle x in [-0.01, 0.01]; the hook from x 0.01 to 0.07, its far
        // face at the handle's back end y = 0.2.
        assert!(close(p[1].centre, [0.04, 0.2 - 0.006]), "{:?}", p[1]);
        assert!(close(p[1].axis, [1.0, 0.0]));
    }

    #[test]
    fn an_acute_hook_at_the_back_leans_toward_the_front() {
        let t = tool(attach(0.0, 60.0), HOOK);
        let frame = AttachFrame {
            from_back: true,
            side: 1,
        };
        let p = t.poses(|_| frame);
        assert!(p[1].axis[1] < 0.0 && p[1].axis[0] > 0.0, "{:?}", p[1]);
    }

    #[test]
    fn a_crossbar_is_centred_on_the_handle_axis() {
        let t = tool(attach(0.0, 90.0), HOOK);
        let frame = AttachFrame {
            from_back: false,
            side: 0,
        };
        let p = t.poses(|_| frame);
        assert!(close(p[1].centre, [0.0, -0.2 + 0.006]), "{:?}", p[1]);
    }

    #[test]
    fn angles_near_ninety_degrees_are_right_angles() {
        assert_eq!(angle_class(89.9), "right_angle");
        assert_eq!(angle_class(91.5), "right_angle");
        assert_eq!(angle_class(85.0), "acute");
        assert_eq!(angle_class(100.0), "obtuse");
    }
}
