//! The scene and state checks of geometry: placed objects that
//! interpenetrate, float or hang off the table, and perceived tool parts
//! that their definition cannot explain (see `docs/language.md`).

use super::super::Checker;
use crate::diag::Diagnostic;
use crate::ir::{self, CONTACT_TOLERANCE, Solid};
use crate::span::Span;

/// How far a perceived extent may be from what a part's definition shows
/// (metres): a camera's corners are not exact.
const EXTENT_TOLERANCE: f64 = 0.01;

/// A length for a message: at most four decimals.
fn m(x: f64) -> String {
    format!("{}", (x * 1e4).round() / 1e4)
}

impl Checker<'_> {
    /// Checks a well-formed scene's geometry; `spans` are its placements' entries.
    /// A camera must look down on the scene from above its table and see
    /// some of its objects: its view of the table plane (the pinhole's
    /// footprint at z = 0) must overlap an object's outline.
    pub(super) fn camera_view(&mut self, scene: &ir::Scene, span: Span) {
        let Some(cam) = &scene.camera else { return };
        let [x, y, z] = cam.position;
        if z <= 0.0 {
            self.err(
                "E0524",
                span,
                "the camera is not above the table (its z must be positive)",
            )
            .help = Some("the camera looks straight down from `at (x, y, z)`".into());
            return;
        }
        let half_w = z * (cam.fov.to_radians() / 2.0).tan();
        let half_h = half_w * f64::from(cam.resolution[1]) / f64::from(cam.resolution[0]);
        let seen = self.domain.solids(scene).iter().any(|s| {
            let c = s.corners();
            let (lo_x, hi_x) = c
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p[0]), b.max(p[0]))
                });
            let (lo_y, hi_y) = c
                .iter()
                .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), p| {
                    (a.min(p[1]), b.max(p[1]))
                });
            lo_x < x + half_w && hi_x > x - half_w && lo_y < y + half_h && hi_y > y - half_h
        });
        if !seen && !scene.placements.is_empty() {
            self.err("E0524", span, "the camera sees none of the scene's objects")
                .help = Some(format!(
                "from {z} m up its view covers x {:.2}..{:.2}, y {:.2}..{:.2} of the table plane",
                x - half_w,
                x + half_w,
                y - half_h,
                y + half_h
            ));
        }
    }

    pub(super) fn scene_geometry(&mut self, scene: &ir::Scene, spans: &[Span]) {
        let solids = self.domain.solids(scene);
        let n = scene.placements.len();
        let of = |i: usize| -> Vec<Solid> {
            solids
                .iter()
                .filter(|s| s.placement == i)
                .copied()
                .collect()
        };
        let bodies: Vec<Vec<Solid>> = (0..n).map(of).collect();
        let is_table: Vec<bool> = bodies
            .iter()
            .map(|b| {
                !b.is_empty()
                    && b.iter()
                        .all(|s| s.top().abs() <= CONTACT_TOLERANCE && s.bottom() < 0.0)
            })
            .collect();
        let mut clashing = vec![false; n];
        for j in 0..n {
            for i in 0..j {
                let hit = bodies[i]
                    .iter()
                    .any(|a| bodies[j].iter().any(|b| a.interpenetrates(b)));
                if hit && !clashing[j] {
                    clashing[i] = true;
                    clashing[j] = true;
                    self.interpenetrate(scene, i, j, spans);
                }
            }
        }
        let tables: Vec<Solid> = (0..n)
            .filter(|i| is_table[*i])
            .flat_map(|i| bodies[i].clone())
            .collect();
        for i in (0..n).filter(|i| !is_table[*i] && !clashing[*i]) {
            self.support(scene, i, &bodies, &tables, spans[i]);
        }
    }

    fn object_name(&self, scene: &ir::Scene, i: usize) -> String {
        self.domain.name(scene.placements[i].object).to_string()
    }

    fn interpenetrate(&mut self, scene: &ir::Scene, i: usize, j: usize, spans: &[Span]) {
        let (a, b) = (self.object_name(scene, i), self.object_name(scene, j));
        self.push(
            Diagnostic::error("E0518", spans[j], format!("`{b}` and `{a}` interpenetrate"))
                .with_label(spans[i], format!("`{a}` is placed here"))
                .with_help("move one of them: solids may touch but not overlap"),
        );
    }

    /// Whether placement `i` rests on the table top (z = 0) within the
    /// table's outline, or on top of another object.
    fn support(
        &mut self,
        scene: &ir::Scene,
        i: usize,
        bodies: &[Vec<Solid>],
        tables: &[Solid],
        span: Span,
    ) {
        let mine = &bodies[i];
        let Some(bottom) = mine.iter().map(Solid::bottom).reduce(f64::min) else {
            return;
        };
        let name = self.object_name(scene, i);
        if bottom.abs() <= CONTACT_TOLERANCE {
            if tables.is_empty() {
                return;
            }
            let corners: Vec<[f64; 2]> = mine.iter().flat_map(|s| s.corners()).collect();
            let on = corners
                .iter()
                .filter(|c| tables.iter().any(|t| t.covers(**c)))
                .count();
            if on == 0 {
                self.push(Diagnostic::warning(
                    "W0511",
                    span,
                    format!("`{name}` lies off the table, with nothing beneath it"),
                ));
            } else if on < corners.len() {
                self.push(
                    Diagnostic::warning("W0512", span, format!("`{name}` is partly off the table"))
                        .with_help("move it so that its whole outline lies on the table"),
                );
            }
            return;
        }
        let rests_on_other = bodies.iter().enumerate().any(|(j, other)| {
            j != i
                && other.iter().any(|o| {
                    (o.top() - bottom).abs() <= CONTACT_TOLERANCE
                        && mine.iter().any(|s| {
                            (s.bottom() - bottom).abs() <= CONTACT_TOLERANCE
                                && s.plan_overlap(o) > CONTACT_TOLERANCE
                        })
                })
        });
        if !rests_on_other {
            let why = if bottom < 0.0 {
                "below the table's top (z = 0)".to_string()
            } else {
                "with nothing beneath it".to_string()
            };
            self.push(
                Diagnostic::warning(
                    "W0511",
                    span,
                    format!(
                        "`{name}` does not rest on anything: its bottom is at z = {}, {why}",
                        m(bottom)
                    ),
                )
                .with_note("a box's `at` is its centre; a tool's `at` is its handle's centre")
                .with_help("put its bottom on the table (z = 0) or on top of another object"),
            );
        }
    }

    /// Checks a state's extents of tool parts against their definitions.
    pub(super) fn state_geometry(&mut self, st: &ir::State, spans: &[Span]) {
        for (k, (obj, e)) in st.extents.iter().enumerate() {
            let Some((t, p)) = self.part_of_object(*obj) else {
                continue;
            };
            let part = &self.domain.tools[t].parts[p];
            let bar = part.bar;
            let (dx, dy) = (e.xmax - e.xmin, e.ymax - e.ymin);
            if !fits_at_some_yaw(bar, dx, dy) {
                let name = self.domain.name(*obj).to_string();
                self.push(
                    Diagnostic::warning(
                        "W0521",
                        spans[k],
                        format!(
                            "`{name}` is seen {} by {}, which a bar {} long and {} wide shows at no yaw",
                            m(dx),
                            m(dy),
                            m(bar.length),
                            m(bar.width)
                        ),
                    )
                    .with_note(format!(
                        "perceived sizes may differ from the definition's by {EXTENT_TOLERANCE} m"
                    )),
                );
                continue;
            }
            self.hook_side(st, k, t, p, spans[k]);
        }
    }

    /// The tool and part index of a part's object atom.
    fn part_of_object(&self, obj: ir::Symbol) -> Option<(usize, usize)> {
        self.domain.tools.iter().enumerate().find_map(|(t, tool)| {
            tool.parts
                .iter()
                .position(|p| p.object == obj)
                .map(|p| (t, p))
        })
    }

    /// Warns when an attached part near an end of its base is seen on the
    /// side of the base opposite to its definition.
    fn hook_side(&mut self, st: &ir::State, k: usize, t: usize, p: usize, span: Span) {
        let tool = &self.domain.tools[t];
        let part = &tool.parts[p];
        let Some(a) = &part.attachment else { return };
        let Some(side) = a.side else { return };
        let base = &tool.parts[a.to as usize];
        if a.offset + part.bar.width > base.bar.length / 4.0 {
            return; // near the middle, the picture does not tell the ends apart
        }
        let Some((_, be)) = st.extents.iter().find(|(o, _)| *o == base.object) else {
            return;
        };
        let he = &st.extents[k].1;
        let (bdx, bdy) = (be.xmax - be.xmin, be.ymax - be.ymin);
        let long = if bdy >= 2.0 * bdx {
            [0.0, 1.0]
        } else if bdx >= 2.0 * bdy {
            [1.0, 0.0]
        } else {
            return;
        };
        let d = [
            (he.xmin + he.xmax - be.xmin - be.xmax) / 2.0,
            (he.ymin + he.ymax - be.ymin - be.ymax) / 2.0,
        ];
        let toward_end = (d[0] * long[0] + d[1] * long[1]).signum();
        let from_back = self.domain.name(a.end) == "back";
        let s = if from_back { toward_end } else { -toward_end };
        let u = [s * long[0], s * long[1]];
        let across = d[0] * u[1] - d[1] * u[0];
        if across.abs() <= CONTACT_TOLERANCE {
            return;
        }
        let seen = if across > 0.0 { "right" } else { "left" };
        let defined = self.domain.name(side).to_string();
        if seen != defined {
            let (h, b) = (
                self.domain.name(part.object).to_string(),
                self.domain.name(base.object).to_string(),
            );
            let tool_name = self.domain.name(tool.name).to_string();
            self.push(
                Diagnostic::warning(
                    "W0522",
                    span,
                    format!("`{h}` is seen on the {seen} of `{b}`, but `{tool_name}` has it on the {defined}"),
                )
                .with_note("left and right are as seen looking along the base toward the end the part is attached at"),
            );
        }
    }
}

/// Whether a bar shows an axis-aligned extent of `dx` by `dy` at some yaw,
/// within [`EXTENT_TOLERANCE`]. At yaw φ a bar's outline spans
/// `L |sin φ| + W |cos φ|` along x and `L |cos φ| + W |sin φ|` along y.
fn fits_at_some_yaw(bar: ir::Bar, dx: f64, dy: f64) -> bool {
    (0..=900).any(|k| {
        let (s, c) = (f64::from(k) / 10.0).to_radians().sin_cos();
        let (x, y) = (
            bar.length * s + bar.width * c,
            bar.length * c + bar.width * s,
        );
        (x - dx).abs() <= EXTENT_TOLERANCE && (y - dy).abs() <= EXTENT_TOLERANCE
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    const HANDLE: ir::Bar = ir::Bar {
        length: 0.4,
        width: 0.02,
        height: 0.02,
    };

    #[test]
    fn a_bar_fits_its_own_outline_at_any_quarter_turn() {
        assert!(fits_at_some_yaw(HANDLE, 0.02, 0.4));
        assert!(fits_at_some_yaw(HANDLE, 0.4, 0.02));
    }

    #[test]
    fn a_bar_does_not_fit_an_outline_too_big_for_it() {
        assert!(!fits_at_some_yaw(HANDLE, 0.2, 0.4));
        assert!(!fits_at_some_yaw(HANDLE, 0.1, 0.1));
    }
}
