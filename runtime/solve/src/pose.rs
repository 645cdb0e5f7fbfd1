//! A tool's parts as affine functions of its position: at a fixed yaw, each
//! part's extent (the axis-aligned box around its rotated bar) is its
//! centre ± half-extents, and the centre is the tool's (x, y) plus a fixed
//! offset, so every attribute is `a·(x, y) + b`.
//!
//! The extent is what spatial literals read (an object's extent in the
//! language is its axis-aligned box, as the camera measures it); the bar
//! itself, an oriented box, is what the obstacle checks read
//! ([`PlacedPart::axis`], [`PlacedPart::radius`]): a hook at 45° near a
//! wall is as near as its bar, not as its bounds.
//!
//! The tool frame and yaw are those of `docs/language.md` and
//! [`ir::ToolDef::poses`]: (x, y) is the handle's centre, at yaw 0 the handle
//! runs along +y, and yaw turns counter-clockwise seen from above.

use faber_ir::ir::{Attr, Domain, Extent, Symbol, ToolDef, turn};

/// `a·(x, y) + b`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Affine {
    /// The coefficients of x and y.
    pub a: [f64; 2],
    /// The constant.
    pub b: f64,
}

/// One part at one yaw: its extent is `offset + half-extents` around (x, y).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PlacedPart {
    /// The part's object atom (`hook_n3_hook`).
    pub object: Symbol,
    /// The part's centre minus the tool's (x, y).
    pub offset: [f64; 2],
    /// Half the part's extent along x and y.
    pub half: [f64; 2],
    /// The bar's length axis at the yaw (a unit vector).
    pub axis: [f64; 2],
    /// Half the bar's length and half its width.
    pub bar: [f64; 2],
}

impl PlacedPart {
    /// An attribute of the part's extent as a function of the tool's (x, y).
    pub fn attr(&self, attr: Attr) -> Affine {
        let (ex, ey) = ([1.0, 0.0], [0.0, 1.0]);
        let [cx, cy] = self.offset;
        let [hx, hy] = self.half;
        match attr {
            Attr::Xmin => Affine { a: ex, b: cx - hx },
            Attr::Xmax => Affine { a: ex, b: cx + hx },
            Attr::Xmid => Affine { a: ex, b: cx },
            Attr::Ymin => Affine { a: ey, b: cy - hy },
            Attr::Ymax => Affine { a: ey, b: cy + hy },
            Attr::Ymid => Affine { a: ey, b: cy },
            Attr::Xsize => Affine {
                a: [0.0; 2],
                b: 2.0 * hx,
            },
            Attr::Ysize => Affine {
                a: [0.0; 2],
                b: 2.0 * hy,
            },
        }
    }

    /// Whether the bar lies along x or y (its extent is the bar itself).
    pub fn is_axis_aligned(&self) -> bool {
        self.axis[0].abs().min(self.axis[1].abs()) < AXIS_EPS
    }

    /// The bar's projection radius on the unit vector `n`: half its size
    /// along `n`.
    pub fn radius(&self, n: [f64; 2]) -> f64 {
        let u = self.axis;
        let r = [u[1], -u[0]];
        let dot = |a: [f64; 2]| a[0] * n[0] + a[1] * n[1];
        self.bar[0] * dot(u).abs() + self.bar[1] * dot(r).abs()
    }

    /// The part's extent with the tool at (x, y).
    pub fn extent(&self, x: f64, y: f64) -> Extent {
        let [cx, cy] = [x + self.offset[0], y + self.offset[1]];
        Extent {
            xmin: cx - self.half[0],
            ymin: cy - self.half[1],
            xmax: cx + self.half[0],
            ymax: cy + self.half[1],
        }
    }
}

/// How far from 0 the lesser component of a bar's axis may be for the bar
/// to count as lying along x or y (a yaw of 90 has a cosine of 6e-17).
pub const AXIS_EPS: f64 = 1e-9;

/// Every part of `tool` at `yaw` degrees, in part order.
pub fn placed_parts(domain: &Domain, tool: &ToolDef, yaw: f64) -> Vec<PlacedPart> {
    let poses = tool.poses(|a| domain.attach_frame(a));
    tool.parts
        .iter()
        .zip(poses)
        .map(|(part, pose)| {
            let u = turn(pose.axis, yaw);
            let r = [u[1], -u[0]];
            let (w, l) = (part.bar.width / 2.0, part.bar.length / 2.0);
            PlacedPart {
                object: part.object,
                offset: turn(pose.centre, yaw),
                half: [
                    r[0].abs() * w + u[0].abs() * l,
                    r[1].abs() * w + u[1].abs() * l,
                ],
                axis: u,
                bar: [l, w],
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use faber_ir::ir::{Bar, Part};

    fn handle_only() -> (Domain, ToolDef) {
        let mut d = Domain::default();
        let name = d.symbols.intern("stick");
        let object = d.symbols.intern("stick_handle");
        let tool = ToolDef {
            name,
            family: None,
            parts: vec![Part {
                name,
                object,
                bar: Bar {
                    length: 0.4,
                    width: 0.02,
                    height: 0.02,
                },
                attachment: None,
            }],
            facts: vec![],
            span: None,
        };
        (d, tool)
    }

    #[test]
    fn a_handle_at_yaw_zero_runs_along_y() {
        let (d, t) = handle_only();
        let p = placed_parts(&d, &t, 0.0)[0];
        let e = p.extent(1.0, 2.0);
        assert!((e.xmin - 0.99).abs() < 1e-12 && (e.ymax - 2.2).abs() < 1e-12);
    }

    #[test]
    fn a_handle_at_yaw_ninety_runs_along_x() {
        let (d, t) = handle_only();
        let p = placed_parts(&d, &t, 90.0)[0];
        assert!((p.half[0] - 0.2).abs() < 1e-12 && (p.half[1] - 0.01).abs() < 1e-12);
        assert_eq!(p.attr(Attr::Xmax).a, [1.0, 0.0]);
    }

    #[test]
    fn a_turned_handle_is_narrower_along_its_own_axes_than_its_bounds() {
        let (d, t) = handle_only();
        let p = placed_parts(&d, &t, 45.0)[0];
        assert!(!p.is_axis_aligned());
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // Its bounds are (0.2 + 0.01)·cos 45° each way; its bar 0.2 long and
        // 0.01 wide along its own axes.
        assert!((p.half[0] - 0.21 * h).abs() < 1e-12, "{p:?}");
        assert!((p.radius([1.0, 0.0]) - p.half[0]).abs() < 1e-12);
        assert!((p.radius(p.axis) - 0.2).abs() < 1e-12);
        assert!((p.radius([p.axis[1], -p.axis[0]]) - 0.01).abs() < 1e-12);
        assert!(placed_parts(&d, &t, 90.0)[0].is_axis_aligned());
    }
}
