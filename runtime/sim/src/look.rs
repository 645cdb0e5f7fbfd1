//! Where to look at a held tool: the places over the table where the
//! overhead camera sees it against bare table.
//!
//! A tool held over other objects is seen over them, and where its
//! silhouette runs into another's (a handle over a handle) perception
//! cannot tell the two apart. Before it places a tool the robot therefore
//! carries it, at the carrying height and the yaw it holds it at, to a
//! place where the camera sees it clear of everything the last view found,
//! and looks there ([`crate::sim::Sim`]'s in-hand view; a look that does
//! not find the tool is made once more from another place; where no place
//! is clear by [`CLEARANCE`], it looks where it is first, then from places
//! clear by half of it, then by nothing). The geometry is
//! the camera's: a point at height `h` is seen where the ray from the
//! camera's centre through it meets the table plane, so a raised tool's
//! shadow on the table is its footprint scaled about the point under the
//! camera by `H / (H - h)`.

use faber_ir::ir::{Domain, Extent, Solid, Symbol};
use nalgebra::{Isometry3, Point3};

/// How far (metres) a held tool's shadow stays from every other object's
/// extent, and inside the table's, at a place it is looked at: the first
/// of these that leaves a place ([`clearances`]).
pub const CLEARANCE: f64 = 0.03;

/// The clearances tried in turn: [`CLEARANCE`], half of it, none (the
/// shadow only not overlapping anything).
pub fn clearances() -> [f64; 3] {
    [CLEARANCE, CLEARANCE / 2.0, 0.0]
}

/// The grid the places are tried on (metres).
pub const GRID: f64 = 0.02;

/// The corners of every part of `tool`'s definition in its frame (the
/// handle's centre, +y toward its back end), each part's four in the table
/// plane.
pub fn footprint(domain: &Domain, tool: Symbol) -> Vec<[f64; 2]> {
    let Some(t) = domain.tools.iter().find(|t| t.name == tool) else {
        return vec![];
    };
    let poses = t.poses(|a| domain.attach_frame(a));
    t.parts
        .iter()
        .zip(poses)
        .flat_map(|(part, pose)| {
            let b = part.bar;
            Solid {
                placement: 0,
                centre: [pose.centre[0], pose.centre[1], pose.z],
                axis: pose.axis,
                half: [b.width / 2.0, b.length / 2.0, b.height / 2.0],
            }
            .corners()
        })
        .collect()
}

/// The box a tool's footprint (`corners`, in its frame) at `pose` is seen
/// in on the table plane by a camera whose centre is `camera` (x, y, its
/// height over the table), the tool's top at height `top`.
pub fn shadow(corners: &[[f64; 2]], pose: &Isometry3<f64>, camera: [f64; 3], top: f64) -> Extent {
    let k = camera[2] / (camera[2] - top).max(1e-6);
    Extent::around(corners.iter().map(|c| {
        let w = pose * Point3::new(c[0], c[1], 0.0);
        [
            camera[0] + (w.x - camera[0]) * k,
            camera[1] + (w.y - camera[1]) * k,
        ]
    }))
}

fn overlaps(a: &Extent, b: &Extent, margin: f64) -> bool {
    a.xmin - margin < b.xmax
        && b.xmin < a.xmax + margin
        && a.ymin - margin < b.ymax
        && b.ymin < a.ymax + margin
}

/// The places (the tool frame's x, y) on a [`GRID`] over `table` where the
/// tool, held at `pose`'s height and yaw, is seen clear of `clutter` by
/// `clearance` and inside the table by as much, nearest `pose`'s first.
pub fn clear_places(
    corners: &[[f64; 2]],
    pose: &Isometry3<f64>,
    (camera, top): ([f64; 3], f64),
    (table, clutter): (&Extent, &[Extent]),
    clearance: f64,
) -> Vec<[f64; 2]> {
    let mut out = vec![];
    let steps = |a: f64, b: f64| ((b - a) / GRID).floor().max(0.0) as usize;
    for i in 0..=steps(table.xmin, table.xmax) {
        for j in 0..=steps(table.ymin, table.ymax) {
            let x = table.xmin + GRID * i as f64;
            let y = table.ymin + GRID * j as f64;
            let mut at = *pose;
            at.translation.x = x;
            at.translation.y = y;
            let s = shadow(corners, &at, camera, top);
            let inside = s.xmin >= table.xmin + clearance
                && s.xmax <= table.xmax - clearance
                && s.ymin >= table.ymin + clearance
                && s.ymax <= table.ymax - clearance;
            if inside && !clutter.iter().any(|c| overlaps(&s, c, clearance)) {
                out.push([x, y]);
            }
        }
    }
    let (x0, y0) = (pose.translation.x, pose.translation.y);
    out.sort_by(|a, b| {
        (a[0] - x0)
            .hypot(a[1] - y0)
            .total_cmp(&(b[0] - x0).hypot(b[1] - y0))
    });
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::{Translation3, UnitQuaternion, Vector3};

    fn ext(xmin: f64, ymin: f64, xmax: f64, ymax: f64) -> Extent {
        Extent {
            xmin,
            ymin,
            xmax,
            ymax,
        }
    }

    /// A 0.4 m × 0.02 m handle along y.
    fn handle() -> Vec<[f64; 2]> {
        vec![[-0.01, -0.2], [0.01, -0.2], [0.01, 0.2], [-0.01, 0.2]]
    }

    fn at(x: f64, y: f64, yaw: f64) -> Isometry3<f64> {
        Isometry3::from_parts(
            Translation3::new(x, y, 0.16),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians()),
        )
    }

    #[test]
    fn a_raised_tool_is_seen_larger_and_away_from_the_camera() {
        // Camera 1.5 m over (0, 0.5); the top at 0.5 m: scaled by 1.5.
        let s = shadow(&handle(), &at(0.2, 0.5, 0.0), [0.0, 0.5, 1.5], 0.5);
        assert!((s.xmin - 0.285).abs() < 1e-9 && (s.xmax - 0.315).abs() < 1e-9);
        assert!((s.ymin - 0.2).abs() < 1e-9 && (s.ymax - 0.8).abs() < 1e-9);
        // Turned a quarter: long across x.
        let s = shadow(&handle(), &at(0.0, 0.5, 90.0), [0.0, 0.5, 1.5], 0.0);
        assert!((s.xmax - s.xmin - 0.4).abs() < 1e-9 && (s.ymax - s.ymin - 0.02).abs() < 1e-9);
    }

    #[test]
    fn places_clear_of_clutter_nearest_first() {
        let table = ext(-0.6, 0.0, 0.6, 1.0);
        let clutter = [ext(-0.1, 0.4, 0.1, 0.8)];
        let pose = at(0.0, 0.5, 0.0);
        let camera = [0.0, 0.5, 1.5];
        let places = clear_places(
            &handle(),
            &pose,
            (camera, 0.17),
            (&table, &clutter),
            CLEARANCE,
        );
        assert!(!places.is_empty());
        for p in &places {
            let mut q = pose;
            q.translation.x = p[0];
            q.translation.y = p[1];
            let s = shadow(&handle(), &q, camera, 0.17);
            assert!(
                !overlaps(&s, &clutter[0], CLEARANCE),
                "{p:?} is over the clutter"
            );
            assert!(s.xmin >= -0.6 + CLEARANCE && s.ymax <= 1.0 - CLEARANCE);
        }
        let d = |p: &[f64; 2]| p[0].hypot(p[1] - 0.5);
        assert!(places.windows(2).all(|w| d(&w[0]) <= d(&w[1]) + 1e-12));
        // The nearest clear place is just beside the clutter.
        assert!(d(&places[0]) < 0.2, "{:?}", places[0]);
        // A table barely longer than the raised handle's shadow (0.45 m):
        // no place at the full clearance, some at half of it.
        let narrow = ext(-0.6, 0.3, 0.6, 0.8);
        let at = |c| clear_places(&handle(), &pose, (camera, 0.17), (&narrow, &[]), c);
        assert!(at(CLEARANCE).is_empty());
        assert!(!at(CLEARANCE / 2.0).is_empty());
        assert_eq!(clearances(), [CLEARANCE, CLEARANCE / 2.0, 0.0]);
        // Clutter over the whole table leaves none.
        let none = clear_places(&handle(), &pose, (camera, 0.17), (&table, &[table]), 0.0);
        assert!(none.is_empty());
    }
}
