//! The linear program: the point of a set of half-planes `a·p + b ≤ 0` that
//! is furthest from their boundaries, up to a cap (a Chebyshev centre):
//! maximise t subject to `a·p + b + t·‖a‖ ≤ 0` and `t ≤ cap`, solved with
//! good_lp on the pure-Rust microlp. The same program decides feasibility:
//! t is free below, so the set is feasible exactly when the best t is not
//! negative.

use good_lp::{Expression, ProblemVariables, Solution, SolverModel, microlp, variable};

/// A half-plane `a·(x, y) + b ≤ 0`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Half {
    /// The coefficients of x and y.
    pub a: [f64; 2],
    /// The constant.
    pub b: f64,
}

/// How far the position may go from the table's origin (metres): keeps the
/// program bounded when the half-planes leave a direction open.
const BOUND: f64 = 100.0;

/// How negative the best slack may be and still count as feasible: the
/// simplex's rounding, not geometry.
pub const FEASIBILITY_EPS: f64 = 1e-9;

/// The centre found: the point and its slack (distance to the nearest
/// boundary, at most the cap).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Centre {
    /// x.
    pub x: f64,
    /// y.
    pub y: f64,
    /// The least distance to a boundary (negative when infeasible).
    pub slack: f64,
}

/// The point of `halves` furthest from their boundaries, with its slack
/// capped at `cap`; `None` when the set is empty.
pub fn centre(halves: &[Half], cap: f64) -> Option<Centre> {
    let mut vars = ProblemVariables::new();
    let x = vars.add(variable().min(-BOUND).max(BOUND));
    let y = vars.add(variable().min(-BOUND).max(BOUND));
    let t = vars.add(variable().min(-BOUND).max(cap));
    let mut model = vars.maximise(t).using(microlp);
    for h in halves {
        let norm = h.a[0].hypot(h.a[1]);
        let lhs: Expression = h.a[0] * x + h.a[1] * y + norm * t + h.b;
        model = model.with(lhs.leq(0.0));
    }
    let sol = model.solve().ok()?;
    let c = Centre {
        x: sol.value(x),
        y: sol.value(y),
        slack: sol.value(t),
    };
    (c.slack >= -FEASIBILITY_EPS).then_some(c)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// `lo ≤ x ≤ hi` as two half-planes.
    fn x_between(lo: f64, hi: f64) -> [Half; 2] {
        [
            Half {
                a: [1.0, 0.0],
                b: -hi,
            },
            Half {
                a: [-1.0, 0.0],
                b: lo,
            },
        ]
    }

    #[test]
    fn a_narrow_strip_is_solved_at_its_middle() {
        let c = centre(&x_between(0.0, 0.01), 0.05).expect("feasible");
        assert!((c.x - 0.005).abs() < 1e-9 && (c.slack - 0.005).abs() < 1e-9);
    }

    #[test]
    fn a_wide_strip_keeps_the_capped_margin() {
        let c = centre(&x_between(0.0, 1.0), 0.05).expect("feasible");
        assert!(c.x >= 0.05 - 1e-9 && c.x <= 0.95 + 1e-9, "{c:?}");
        assert!((c.slack - 0.05).abs() < 1e-9);
    }

    #[test]
    fn disjoint_strips_are_infeasible() {
        let mut h = x_between(0.0, 0.1).to_vec();
        h.extend(x_between(0.2, 0.3));
        assert_eq!(centre(&h, 0.05), None);
    }
}
