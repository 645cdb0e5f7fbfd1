//! The experiment for a situation (the paper's `generate experiment(hs,
//! hg)`): the hypothesis carried over to where the cube is now.
//!
//! hs was learned where the cube was; when the cube has moved, the literals
//! of hs about the cube and its container alone (`in_tube_side(Box, Tube,
//! right)`) are false in the new state, and a tool chosen and placed by hs
//! as it stands would repeat the old experiment in the wrong place. The
//! experiment therefore maps each constant of such a literal to the value
//! that makes the literal true now (`right` → `left`), and carries the
//! mapping over to other literals, which is a guess to be tested: one of
//! three, tried in turn while the cube stays at a place where the previous
//! guess failed (the loop moves it only after a success):
//!
//! 0. only the same argument of the same predicate (`in_tube_side(Hook,
//!    Tube, right)` follows `in_tube_side(Box, Tube, right)`);
//! 1. every argument of the same declared sort (`attached_side(Handle,
//!    Hook, right)`, a `side`, follows too: another tool);
//! 2. every argument whose sort has the new value (`touching(Handle, Box,
//!    right)`, a `face`, follows too: another pose).
//!
//! A success makes a positive example whose LGG with hs turns the mapped
//! constants into shared variables (the paper's `Side`), after which the
//! literals hold in every place and no mapping is needed. Nothing here is
//! specific to tubes: the literals, sorts and values are the domain's.

use crate::{Background, LearnError, clause};
use faber_ir::ir::{Clause, Hypothesis, PredKind, SortId, State, Symbol, Term};

/// One constant to change: in literals of `pred` at `position` (of sort
/// `sort`), `from` becomes `to`.
#[derive(Debug, Clone, PartialEq)]
pub struct Mapping {
    /// The predicate whose literal was false.
    pub pred: (Symbol, usize),
    /// The argument position.
    pub position: usize,
    /// Its declared sort.
    pub sort: SortId,
    /// The constant in hs.
    pub from: Symbol,
    /// The value that makes the literal true now.
    pub to: Symbol,
}

/// hs's body literals, the head's object variable (its last argument)
/// and the tool's variables (those in structural literals).
fn parts(bg: &Background, hs: &Clause) -> Option<(Vec<Term>, u32, Vec<u32>)> {
    let Term::Compound(_, head) = &hs.head else {
        return None;
    };
    let Some(Term::Var(obj)) = head.last().cloned() else {
        return None;
    };
    let lits = clause::literals(bg, &hs.body);
    let tool_vars = lits
        .iter()
        .filter(|l| bg.kind(l) == Some(PredKind::Structural))
        .flat_map(clause::vars_of)
        .collect();
    Some((lits, obj, tool_vars))
}

/// How many guesses [`carry`] has.
pub const GUESSES: usize = 3;

/// The mappings that make hs's literals about `object` (the head's object
/// argument) and its context true in `state`.
pub fn mappings(
    bg: &mut Background,
    hs: &Clause,
    object: Symbol,
    state: &State,
) -> Result<Vec<Mapping>, LearnError> {
    let Some((lits, obj, tool_vars)) = parts(bg, hs) else {
        return Ok(vec![]);
    };
    let mut out = vec![];
    for l in lits {
        if bg.kind(&l) != Some(PredKind::Spatial) {
            continue;
        }
        let vs = clause::vars_of(&l);
        if !vs.contains(&obj) || vs.iter().any(|v| tool_vars.contains(v)) {
            continue;
        }
        let ground = clause::map_vars(&l, &mut |v| {
            if v == obj {
                Term::Atom(object)
            } else {
                Term::Var(v)
            }
        });
        if bg.holds(&ground, Some(state))? {
            continue;
        }
        let (Some(key), Term::Compound(f, args)) = (ground.key(), &ground) else {
            continue;
        };
        let sorts: Vec<SortId> = bg
            .arg_sorts(&ground)
            .map(<[SortId]>::to_vec)
            .unwrap_or_default();
        'pos: for (i, a) in args.iter().enumerate() {
            let (Term::Atom(c), Some(&sort)) = (a, sorts.get(i)) else {
                continue;
            };
            let values = bg.domain().sort(sort).values.clone().unwrap_or_default();
            for v in values.iter().filter(|v| *v != c) {
                let mut b = args.clone();
                b[i] = Term::Atom(*v);
                if bg.holds(&Term::Compound(*f, b), Some(state))? {
                    out.push(Mapping {
                        pred: key,
                        position: i,
                        sort,
                        from: *c,
                        to: *v,
                    });
                    break 'pos;
                }
            }
        }
    }
    Ok(out)
}

fn apply(bg: &Background, c: &Clause, maps: &[Mapping], guess: usize) -> Clause {
    let d = bg.domain();
    let lits: Vec<Term> = clause::literals(bg, &c.body)
        .into_iter()
        .map(|l| {
            let (Some(key), Term::Compound(f, args)) = (l.key(), &l) else {
                return l;
            };
            let sorts: Vec<SortId> = bg.arg_sorts(&l).map(<[SortId]>::to_vec).unwrap_or_default();
            let args = args
                .iter()
                .enumerate()
                .map(|(j, a)| {
                    let Term::Atom(x) = a else { return a.clone() };
                    let m = maps.iter().find(|m| {
                        m.from == *x
                            && match guess {
                                0 => m.pred == key && m.position == j,
                                1 => sorts.get(j) == Some(&m.sort),
                                _ => sorts.get(j).is_some_and(|s| {
                                    d.sort(*s)
                                        .values
                                        .as_ref()
                                        .is_some_and(|vs| vs.contains(&m.to))
                                }),
                            }
                    });
                    m.map_or_else(|| a.clone(), |m| Term::Atom(m.to))
                })
                .collect();
            Term::Compound(*f, args)
        })
        .collect();
    Clause {
        head: c.head.clone(),
        body: clause::body(bg, &lits),
        var_names: c.var_names.clone(),
        span: c.span,
    }
}

/// The variables of hs's literals about `object` alone (its context
/// included) bound to the values that make them true in `state`, in order
/// (`in_tube_side(Box, Tube, Side)` binds `Side` to `left` when the cube is
/// in the left half): the experiment for this place of a hypothesis that
/// has already generalised over places.
pub fn bindings(
    bg: &mut Background,
    hs: &Clause,
    object: Symbol,
    state: &State,
) -> Result<Vec<(u32, Symbol)>, LearnError> {
    let Some((lits, obj, tool_vars)) = parts(bg, hs) else {
        return Ok(vec![]);
    };
    let mut out: Vec<(u32, Symbol)> = vec![];
    for l in lits {
        if bg.kind(&l) != Some(PredKind::Spatial) {
            continue;
        }
        let Term::Compound(f, args) = &l else {
            continue;
        };
        if !clause::vars_of(&l).contains(&obj) {
            continue;
        }
        let sorts: Vec<SortId> = bg.arg_sorts(&l).map(<[SortId]>::to_vec).unwrap_or_default();
        for (i, a) in args.iter().enumerate() {
            let (Term::Var(v), Some(&sort)) = (a, sorts.get(i)) else {
                continue;
            };
            if *v == obj || out.iter().any(|(x, _)| x == v) || !tool_vars.contains(v) {
                continue;
            }
            let Some(values) = bg.domain().sort(sort).values.clone() else {
                continue;
            };
            let bound = |t: &Term, value: Symbol| {
                clause::map_vars(t, &mut |x| {
                    if x == obj {
                        Term::Atom(object)
                    } else if x == *v {
                        Term::Atom(value)
                    } else {
                        Term::Var(x)
                    }
                })
            };
            for value in values {
                let g = bound(&Term::Compound(*f, args.clone()), value);
                if bg.holds(&g, Some(state))? {
                    out.push((*v, value));
                    break;
                }
            }
        }
    }
    Ok(out)
}

fn bind(bg: &Background, c: &Clause, b: &[(u32, Symbol)]) -> Clause {
    let lits: Vec<Term> = clause::literals(bg, &c.body)
        .iter()
        .map(|l| {
            clause::map_vars(l, &mut |x| {
                b.iter()
                    .find(|(v, _)| *v == x)
                    .map_or(Term::Var(x), |(_, s)| Term::Atom(*s))
            })
        })
        .collect();
    Clause {
        head: c.head.clone(),
        body: clause::body(bg, &lits),
        var_names: c.var_names.clone(),
        span: c.span,
    }
}

/// The hypothesis carried over to `state` with guess `guess` (0, 1 or 2;
/// see the module docs): hs and hg with the mapped constants replaced, or
/// the hypothesis as it is when hs's literals about the object hold; then
/// the variables those literals determine bound to their values here
/// ([`bindings`]), so that the tool is chosen for this place (a hook on the
/// cube's side) and not only for some place.
pub fn carry(
    bg: &mut Background,
    hyp: &Hypothesis,
    object: Symbol,
    state: &State,
    guess: usize,
) -> Result<(Hypothesis, Vec<Mapping>), LearnError> {
    let maps = mappings(bg, &hyp.hs, object, state)?;
    let mut h = hyp.clone();
    if !maps.is_empty() {
        h.hs = apply(bg, &hyp.hs, &maps, guess % GUESSES);
        h.hg = apply(bg, &hyp.hg, &maps, guess % GUESSES);
    }
    // Variables shared between hs and hg have the same numbers after the
    // learner's alignment only within hs: bind hs, and hg by the same names.
    let b = bindings(bg, &h.hs, object, state)?;
    h.hs = bind(bg, &h.hs, &b);
    let by_name: Vec<(u32, Symbol)> = b
        .iter()
        .filter_map(|(v, s)| {
            let name = h.hs.var_names.get(*v as usize)?;
            let w = h.hg.var_names.iter().position(|n| n == name)?;
            Some((w as u32, *s))
        })
        .collect();
    h.hg = bind(bg, &h.hg, &by_name);
    Ok((h, maps))
}
