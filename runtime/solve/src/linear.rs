//! One ground spatial literal as half-planes in the tool's (x, y) at a
//! fixed yaw: each of its definition's constraints `Σ coef·param.attr + c
//! REL 0` becomes `a·(x, y) + b REL 0`, with the tool's parts affine in
//! (x, y) and every other object a constant from the observed state. `<`
//! is taken as `≤` (the margin keeps the point off the boundary, and the
//! result is checked with `holds`); `=` within tolerance τ becomes the two
//! half-planes `e - τ ≤ 0` and `-e - τ ≤ 0`.

use crate::lp::Half;
use crate::pose::PlacedPart;
use faber_ir::ir::{Constraint, Domain, Extent, Rel, SpatialBody, State, Symbol, Term};

/// How far inside its boundary a strict `<` must be met (metres).
pub const STRICT_EPS: f64 = 1e-9;

/// Why a literal was left out of the constraint set.
#[derive(Debug, Clone, PartialEq)]
pub enum Reason {
    /// It is not a ground atom of a predicate with a spatial definition.
    NotSpatial,
    /// It names an object that is neither a part of the tool nor in the state.
    NoExtent(Symbol),
    /// Its enumerated argument has no case in the definition.
    NoCase(Symbol),
    /// It mentions no part of the tool, so the pose cannot change it, and it
    /// is false in the observed state.
    FalseInState,
    /// Together with these earlier kept literals (a minimal such set) it
    /// leaves no pose at this yaw.
    Infeasible {
        /// Indices of the literals it conflicts with.
        with: Vec<usize>,
    },
}

/// A literal made linear.
#[derive(Debug, Clone, PartialEq)]
pub enum Linear {
    /// It mentions no part of the tool; its truth in the observed state.
    Fixed(bool),
    /// Half-planes `a·(x, y) + b ≤ 0` in the tool's position.
    Halves(Vec<Half>),
}

/// The predicate and object arguments of a ground atom.
fn ground(atom: &Term) -> Option<(Symbol, Vec<Symbol>)> {
    match atom {
        Term::Atom(f) => Some((*f, vec![])),
        Term::Compound(f, args) => {
            let args = args
                .iter()
                .map(|a| match a {
                    Term::Atom(s) => Some(*s),
                    _ => None,
                })
                .collect::<Option<Vec<_>>>()?;
            Some((*f, args))
        }
        _ => None,
    }
}

/// The constraints that define `atom` (the case its enumerated argument
/// selects, for a `match` definition), with its arguments.
fn constraints<'d>(
    domain: &'d Domain,
    atom: &Term,
) -> Result<(&'d [Constraint], Vec<Symbol>), Reason> {
    let (f, args) = ground(atom).ok_or(Reason::NotSpatial)?;
    let pred = domain
        .predicate(domain.name(f), args.len())
        .ok_or(Reason::NotSpatial)?;
    let def = domain
        .spatial
        .iter()
        .find(|s| s.pred == pred)
        .ok_or(Reason::NotSpatial)?;
    let cs = match &def.body {
        SpatialBody::All(cs) => cs.as_slice(),
        SpatialBody::Cases { param, cases } => {
            let value = *args.get(*param as usize).ok_or(Reason::NotSpatial)?;
            let (_, cs) = cases
                .iter()
                .find(|(v, _)| *v == value)
                .ok_or(Reason::NoCase(value))?;
            cs.as_slice()
        }
    };
    Ok((cs, args))
}

/// Where an argument's extent comes from.
enum Source<'a> {
    Part(&'a PlacedPart),
    Observed(Extent),
}

/// `atom` as half-planes in the tool's (x, y), with the tool's parts at
/// `parts` and the other objects at their extents in `state`.
pub fn linearise(
    domain: &Domain,
    parts: &[PlacedPart],
    state: &State,
    atom: &Term,
) -> Result<Linear, Reason> {
    let (cs, args) = constraints(domain, atom)?;
    let sources: Vec<Option<Source>> = args
        .iter()
        .map(|o| {
            if let Some(p) = parts.iter().find(|p| p.object == *o) {
                return Some(Source::Part(p));
            }
            state
                .extents
                .iter()
                .find(|(s, _)| s == o)
                .map(|(_, e)| Source::Observed(*e))
        })
        .collect();
    // Only the arguments the constraints measure need an extent: an
    // enumerated argument (a side, an end) has none.
    for c in cs {
        for &(_, p, _) in &c.expr.terms {
            let i = p as usize;
            if sources.get(i).is_none_or(Option::is_none) {
                return Err(args
                    .get(i)
                    .map_or(Reason::NotSpatial, |o| Reason::NoExtent(*o)));
            }
        }
    }
    let mentions_part = cs.iter().any(|c| {
        c.expr
            .terms
            .iter()
            .any(|&(_, p, _)| matches!(sources.get(p as usize), Some(Some(Source::Part(_)))))
    });
    if !mentions_part {
        let extents: Vec<Option<&Extent>> = sources
            .iter()
            .map(|s| match s {
                Some(Source::Observed(e)) => Some(e),
                _ => None,
            })
            .collect();
        return Ok(Linear::Fixed(faber_ir::ir::holds(cs, &extents)));
    }
    let mut halves = vec![];
    for c in cs {
        let mut h = Half {
            a: [0.0; 2],
            b: c.expr.constant,
        };
        for &(coef, p, attr) in &c.expr.terms {
            match sources.get(p as usize) {
                Some(Some(Source::Part(part))) => {
                    let f = part.attr(attr);
                    h.a[0] += coef * f.a[0];
                    h.a[1] += coef * f.a[1];
                    h.b += coef * f.b;
                }
                Some(Some(Source::Observed(e))) => h.b += coef * e.attr(attr),
                _ => return Err(Reason::NotSpatial),
            }
        }
        match c.rel {
            Rel::Le => halves.push(h),
            Rel::Lt => halves.push(Half {
                b: h.b + STRICT_EPS,
                ..h
            }),
            Rel::Eq => {
                halves.push(Half {
                    a: h.a,
                    b: h.b - c.tolerance,
                });
                halves.push(Half {
                    a: [-h.a[0], -h.a[1]],
                    b: -h.b - c.tolerance,
                });
            }
        }
    }
    Ok(Linear::Halves(halves))
}

/// A literal as text, for reports: `touching(hook_n3_hook, cube, back)`.
pub fn literal_text(domain: &Domain, atom: &Term) -> String {
    match atom {
        Term::Atom(s) => domain.name(*s).to_string(),
        Term::Compound(f, args) => {
            let args: Vec<String> = args.iter().map(|a| literal_text(domain, a)).collect();
            format!("{}({})", domain.name(*f), args.join(", "))
        }
        Term::Var(v) => format!("_{v}"),
        Term::Int(i) => i.to_string(),
        Term::Float(x) => x.to_string(),
        Term::Str(s) => format!("{s:?}"),
    }
}

/// Whether `atom` holds with the tool's parts at `parts` and the other
/// objects at their extents in `state`, by ir's own [`faber_ir::ir::holds`]:
/// the check of a solution against the semantics it was solved from.
/// `None` when it is not a spatial literal or an object has no extent.
pub fn holds_at(
    domain: &Domain,
    state: &State,
    parts: &[(Symbol, Extent)],
    atom: &Term,
) -> Option<bool> {
    let (cs, args) = constraints(domain, atom).ok()?;
    let params: Vec<Option<&Extent>> = args
        .iter()
        .map(|o| {
            parts
                .iter()
                .chain(state.extents.iter())
                .find(|(s, _)| s == o)
                .map(|(_, e)| e)
        })
        .collect();
    let measured = cs.iter().flat_map(|c| &c.expr.terms);
    if measured
        .clone()
        .any(|&(_, p, _)| params.get(p as usize).is_none_or(Option::is_none))
    {
        return None;
    }
    Some(faber_ir::ir::holds(cs, &params))
}
