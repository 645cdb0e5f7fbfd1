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
    /// The smallest extent around `points` of the table plane (an empty,
    /// inverted one for no points).
    pub fn around(points: impl IntoIterator<Item = [f64; 2]>) -> Extent {
        let mut e = Extent {
            xmin: f64::INFINITY,
            ymin: f64::INFINITY,
            xmax: f64::NEG_INFINITY,
            ymax: f64::NEG_INFINITY,
        };
        for [x, y] in points {
            e.xmin = e.xmin.min(x);
            e.ymin = e.ymin.min(y);
            e.xmax = e.xmax.max(x);
            e.ymax = e.ymax.max(y);
        }
        e
    }

    /// Its centre in the table plane.
    pub fn centre(&self) -> [f64; 2] {
        [self.attr(Attr::Xmid), self.attr(Attr::Ymid)]
    }

    /// The largest of the four coordinates' differences from `other`
    /// (metres): how far a perceived extent is off a true one.
    pub fn largest_difference(&self, other: &Extent) -> f64 {
        [
            self.xmin - other.xmin,
            self.ymin - other.ymin,
            self.xmax - other.xmax,
            self.ymax - other.ymax,
        ]
        .iter()
        .fold(0.0f64, |a, v| a.max(v.abs()))
    }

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

/// Why a ground atom cannot be judged on a primitive state.
#[derive(Debug, Clone, PartialEq)]
pub enum Unjudged {
    /// The atom is not a ground atom of a declared predicate.
    NotAtom,
    /// Its predicate has no numeric meaning (it is a fluent, derived or
    /// structural predicate, or a spatial one without a definition).
    NoMeaning {
        /// The predicate's name.
        pred: Symbol,
        /// Its kind.
        kind: PredKind,
    },
    /// The state has no extent for this argument.
    NotSeen(Symbol),
}

impl Domain {
    /// Whether the ground atom `atom` (`in_front(cube, tube)`) holds in
    /// `state` by its predicate's numeric meaning (its `spatial`
    /// definition, the case of a `match` chosen by the enumerated
    /// argument). An error when the predicate has no such meaning or the
    /// state does not show an object argument.
    pub fn spatial_truth(&self, atom: &Term, state: &State) -> Result<bool, Unjudged> {
        let (def, args) = self.spatial_meaning(atom)?;
        let mut extents: Vec<Option<&Extent>> = Vec::with_capacity(args.len());
        for (a, sort) in args.iter().zip(&def.params) {
            let Term::Atom(o) = a else {
                return Err(Unjudged::NotAtom);
            };
            if self.sort(*sort).values.is_some() {
                extents.push(None);
                continue;
            }
            let e = state
                .extents
                .iter()
                .find(|(s, _)| s == o)
                .map(|(_, e)| e)
                .ok_or(Unjudged::NotSeen(*o))?;
            extents.push(Some(e));
        }
        let constraints = match &def.body {
            SpatialBody::All(cs) => cs,
            SpatialBody::Cases { param, cases } => {
                let Some(Term::Atom(v)) = args.get(*param as usize) else {
                    return Err(Unjudged::NotAtom);
                };
                match cases.iter().find(|(c, _)| c == v) {
                    Some((_, cs)) => cs,
                    None => return Ok(false),
                }
            }
        };
        Ok(holds(constraints, &extents))
    }

    /// The `spatial` definition of ground atom `atom`'s predicate, with the
    /// atom's arguments: an error when it is not an atom of a declared
    /// predicate, or its predicate has no numeric meaning.
    pub fn spatial_meaning<'t>(
        &self,
        atom: &'t Term,
    ) -> Result<(&SpatialDef, &'t [Term]), Unjudged> {
        let (name, args): (Symbol, &[Term]) = match atom {
            Term::Atom(a) => (*a, &[]),
            Term::Compound(f, args) => (*f, args),
            _ => return Err(Unjudged::NotAtom),
        };
        let id = self
            .predicate(self.name(name), args.len())
            .ok_or(Unjudged::NotAtom)?;
        let p = self.pred(id);
        let def = self
            .spatial
            .iter()
            .find(|d| d.pred == id)
            .filter(|_| p.kind == PredKind::Spatial)
            .ok_or(Unjudged::NoMeaning {
                pred: p.name,
                kind: p.kind,
            })?;
        Ok((def, args))
    }
}
