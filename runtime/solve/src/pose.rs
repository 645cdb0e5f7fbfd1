//! A tool's parts as affine functions of its position: at a fixed yaw, each
//! part's extent (the axis-aligned box around its rotated bar) is its
//! centre ± half-extents, and the centre is the tool's (x, y) plus a fixed
//! offset, so every attribute is `a·(x, y) + b`.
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
}
