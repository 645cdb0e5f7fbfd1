//! The numeric meaning of spatial predicates: linear constraints over object
//! extents.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// An object attribute a spatial constraint may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Attr {
    /// Left edge.
    Xmin,
    /// Right edge.
    Xmax,
    /// Front edge (nearest the robot).
    Ymin,
    /// Back edge.
    Ymax,
    /// Centre in x.
    Xmid,
    /// Centre in y.
    Ymid,
    /// Size in x.
    Xsize,
    /// Size in y.
    Ysize,
}

/// `Σ coef·param.attr + constant`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LinExpr {
    /// `(coefficient, parameter index, attribute)` terms.
    pub terms: Vec<(f64, u32, Attr)>,
    /// The constant part.
    pub constant: f64,
}

/// The relation of a normalised constraint `expr REL 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Rel {
    /// `expr <= 0`.
    Le,
    /// `expr < 0`.
    Lt,
    /// `|expr| <= tolerance`.
    Eq,
}

/// One linear constraint, normalised to `expr REL 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Constraint {
    /// Left side minus right side.
    pub expr: LinExpr,
    /// The relation to zero.
    pub rel: Rel,
    /// For [`Rel::Eq`]: the allowed deviation.
    pub tolerance: f64,
    /// The source constraint.
    pub span: Option<Span>,
}

/// The body of a spatial definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SpatialBody {
    /// One conjunction of constraints.
    All(Vec<Constraint>),
    /// A conjunction per value of an enumerated parameter.
    Cases {
        /// The parameter matched on.
        param: u32,
        /// `(value, constraints)` for each value of its sort, in sort order.
        cases: Vec<(Symbol, Vec<Constraint>)>,
    },
}

/// The numeric meaning of a spatial predicate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpatialDef {
    /// The predicate it defines.
    pub pred: PredId,
    /// Parameter sorts (as in the declaration).
    pub params: Vec<SortId>,
    /// Default tolerance of `~=` in this definition.
    pub tolerance: f64,
    /// The constraints.
    pub body: SpatialBody,
}

/// The extent of one object in a primitive state: two corners in the table plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extent {
    /// Left.
    pub xmin: f64,
    /// Front.
    pub ymin: f64,
    /// Right.
    pub xmax: f64,
    /// Back.
    pub ymax: f64,
}

impl Extent {
    /// The value of an attribute of this extent.
    pub fn attr(&self, a: Attr) -> f64 {
        match a {
            Attr::Xmin => self.xmin,
            Attr::Xmax => self.xmax,
            Attr::Ymin => self.ymin,
            Attr::Ymax => self.ymax,
            Attr::Xmid => (self.xmin + self.xmax) / 2.0,
            Attr::Ymid => (self.ymin + self.ymax) / 2.0,
            Attr::Xsize => self.xmax - self.xmin,
            Attr::Ysize => self.ymax - self.ymin,
        }
    }
}

impl LinExpr {
    /// The value of the expression for these parameter extents; `None` when
    /// a parameter it uses has no extent.
    pub fn value(&self, params: &[Option<&Extent>]) -> Option<f64> {
        let mut v = self.constant;
        for &(coef, p, a) in &self.terms {
            let e = params.get(p as usize).copied().flatten()?;
            v += coef * e.attr(a);
        }
        Some(v)
    }
}

impl Constraint {
    /// True when the constraint holds for these parameter extents (false
    /// when a parameter it uses has no extent). `=` holds within the
    /// constraint's tolerance.
    pub fn holds(&self, params: &[Option<&Extent>]) -> bool {
        let Some(v) = self.expr.value(params) else {
            return false;
        };
        match self.rel {
            Rel::Le => v <= 0.0,
            Rel::Lt => v < 0.0,
            Rel::Eq => v.abs() <= self.tolerance,
        }
    }
}

/// True when every constraint holds for these parameter extents.
pub fn holds(constraints: &[Constraint], params: &[Option<&Extent>]) -> bool {
    constraints.iter().all(|c| c.holds(params))
}
