//! What a target must not put a part inside: the other objects' boxes and
//! the tube's walls, as axis-aligned extents from the observed state.
//!
//! A part is its bar, an oriented box ([`PlacedPart`]), not its bounds: how
//! near it is to an obstacle is the separating-axis distance along the
//! obstacle's two axes and the bar's two ([`part_gap`]); for a bar along x
//! or y that is the distance between the extents.
//!
//! The tube is a channel (see [`ir::Shape::Tube`] and [`ir::Domain::solids`]):
//! a part may lie inside its outer box but not inside its two walls, each
//! `wall` thick along the tube's own y axis. Tables (boxes whose top is at
//! the table's surface, z = 0) are what parts rest on, not obstacles, and the
//! other tools are left out: they lie where the scene put them, which the
//! state's extents do not say apart from their parts.

use crate::pose::PlacedPart;
use faber_ir::ir::{self, CONTACT_TOLERANCE, Domain, Extent, Scene, Shape, State};

/// One box a part must stay out of.
#[derive(Debug, Clone, PartialEq)]
pub struct Obstacle {
    /// What it is, for reports (`cube`, `tube left wall`).
    pub name: String,
    /// Its extent.
    pub extent: Extent,
    /// Whether it is fixed (a tube's wall): a part keeps the solver's
    /// clearance from it ([`crate::Options::clearance`]); a movable box
    /// (the object a tool pushes or pulls) may be touched.
    pub fixed: bool,
}

/// The obstacles of `scene` at their extents in `state`: every box that is
/// not a table, and each tube's two walls. Objects the state has no extent
/// for are left out.
pub fn from_scene(domain: &Domain, scene: &Scene, state: &State) -> Vec<Obstacle> {
    let mut out = vec![];
    for p in &scene.placements {
        let Some((_, e)) = state.extents.iter().find(|(o, _)| *o == p.object) else {
            continue;
        };
        let name = domain.name(p.object);
        match (p.shape, p.size) {
            (Shape::Box, Some(s)) if p.position[2] + s[2] / 2.0 > CONTACT_TOLERANCE => {
                out.push(Obstacle {
                    name: name.to_string(),
                    extent: *e,
                    fixed: p.mass.is_none(),
                });
            }
            (Shape::Tube { wall }, _) => out.extend(walls(name, *e, wall, p.yaw)),
            _ => {}
        }
    }
    out
}

/// A tube's two walls: along y at yaws near 0° or 180°, along x near 90°
/// or 270° (other yaws: the walls of the nearer of the two).
fn walls(name: &str, e: Extent, wall: f64, yaw: f64) -> [Obstacle; 2] {
    let (s, c) = yaw.to_radians().sin_cos();
    let wall_at = |side: &str, extent: Extent| Obstacle {
        name: format!("{name} {side} wall"),
        extent,
        fixed: true,
    };
    if c.abs() >= s.abs() {
        [
            wall_at(
                "left",
                Extent {
                    xmax: e.xmin + wall,
                    ..e
                },
            ),
            wall_at(
                "right",
                Extent {
                    xmin: e.xmax - wall,
                    ..e
                },
            ),
        ]
    } else {
        [
            wall_at(
                "front",
                Extent {
                    ymax: e.ymin + wall,
                    ..e
                },
            ),
            wall_at(
                "back",
                Extent {
                    ymin: e.ymax - wall,
                    ..e
                },
            ),
        ]
    }
}

/// How deep two extents overlap: the lesser overlap along x and y (zero or
/// less when they are apart or touch).
pub fn overlap(a: &Extent, b: &Extent) -> f64 {
    let ox = a.xmax.min(b.xmax) - a.xmin.max(b.xmin);
    let oy = a.ymax.min(b.ymax) - a.ymin.max(b.ymin);
    ox.min(oy)
}

/// True when the extents overlap by more than [`ir::CONTACT_TOLERANCE`].
pub fn collide(a: &Extent, b: &Extent) -> bool {
    overlap(a, b) > ir::CONTACT_TOLERANCE
}

/// True when a part at `a` comes nearer than `clearance` to obstacle `o`
/// (for a movable obstacle: overlaps it by more than the contact
/// tolerance, as [`collide`]).
pub fn too_near(a: &Extent, o: &Obstacle, clearance: f64) -> bool {
    if o.fixed && clearance > 0.0 {
        overlap(a, &o.extent) > -clearance
    } else {
        collide(a, &o.extent)
    }
}

/// How far apart a part at tool position (x, y) and the box `o` are: the
/// largest gap along a separating axis (x, y and, for a turned bar, its
/// length and width axes). Positive when apart, zero when touching,
/// negative when they overlap (its magnitude the least penetration).
pub fn part_gap(part: &PlacedPart, (x, y): (f64, f64), o: &Extent) -> f64 {
    let e = part.extent(x, y);
    let along_xy = -overlap(&e, o);
    if part.is_axis_aligned() {
        return along_xy;
    }
    let c = [x + part.offset[0], y + part.offset[1]];
    let oc = [(o.xmin + o.xmax) / 2.0, (o.ymin + o.ymax) / 2.0];
    let oh = [(o.xmax - o.xmin) / 2.0, (o.ymax - o.ymin) / 2.0];
    own_axes(part)
        .iter()
        .map(|n| {
            let d = (c[0] - oc[0]) * n[0] + (c[1] - oc[1]) * n[1];
            d.abs() - part.radius(*n) - (oh[0] * n[0].abs() + oh[1] * n[1].abs())
        })
        .fold(along_xy, f64::max)
}

/// A turned bar's length and width axes (unit vectors).
pub fn own_axes(part: &PlacedPart) -> [[f64; 2]; 2] {
    let u = part.axis;
    [u, [u[1], -u[0]]]
}

/// True when a part at tool position (x, y) comes nearer than `clearance`
/// to obstacle `o` (for a movable obstacle: overlaps it by more than the
/// contact tolerance): [`too_near`] for the bar, not its bounds.
pub fn part_too_near(part: &PlacedPart, at: (f64, f64), o: &Obstacle, clearance: f64) -> bool {
    let gap = part_gap(part, at, &o.extent);
    if o.fixed && clearance > 0.0 {
        gap < clearance
    } else {
        gap < -CONTACT_TOLERANCE
    }
}
