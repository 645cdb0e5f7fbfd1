//! Shared clause helpers: a body as a list of literals and back, the
//! variables of terms, canonical variable numbering, and comparison of
//! clauses modulo variable renaming and literal order.
//!
//! The learner treats a clause body as a set of literals (a conjunction
//! `a, b, c` or `true`); these helpers convert between that view and the
//! IR's `,`-compound, and keep every clause it makes in one canonical shape:
//! variables numbered in order of first occurrence (head first), each named.

use crate::Background;
use faber_ir::ir::{Clause, Symbol, Term};
use std::collections::HashMap;

/// The literals of a body: `,`/2 flattened, in order; `true` is the empty
/// conjunction.
pub fn literals(bg: &Background, body: &[Term]) -> Vec<Term> {
    let mut out = Vec::new();
    let mut stack: Vec<&Term> = body.iter().rev().collect();
    while let Some(t) = stack.pop() {
        match t {
            Term::Compound(f, a) if *f == bg.comma() && a.len() == 2 => {
                stack.push(&a[1]);
                stack.push(&a[0]);
            }
            Term::Atom(a) if *a == bg.truth() => {}
            t => out.push(t.clone()),
        }
    }
    out
}

/// A body from literals: the IR keeps a clause body as its list of goals
/// (none for a fact); `true` literals are left out.
pub fn body(bg: &Background, lits: &[Term]) -> Vec<Term> {
    lits.iter()
        .filter(|l| **l != Term::Atom(bg.truth()))
        .cloned()
        .collect()
}

/// The conjunction of literals as one goal term: `true` for none, else
/// their right-nested `,`/2.
pub fn conjunction(bg: &Background, lits: &[Term]) -> Term {
    faber_ir::ir::conjunction(lits, bg.comma(), bg.truth())
}

/// A clause from a head and literals, its variables renumbered canonically
/// ([`canonical`]); `names[i]` names variable `i` of the input.
pub fn build(bg: &Background, head: Term, lits: &[Term], names: &[Symbol]) -> Clause {
    canonical(
        bg,
        &Clause {
            head,
            body: body(bg, lits),
            var_names: names.to_vec(),
            span: None,
        },
    )
}

/// The variables of a term, in order of first occurrence, added to `out`
/// where not already there.
pub fn vars(t: &Term, out: &mut Vec<u32>) {
    match t {
        Term::Var(v) if !out.contains(v) => out.push(*v),
        Term::Compound(_, a) => a.iter().for_each(|a| vars(a, out)),
        _ => {}
    }
}

/// The variables of a term, in order of first occurrence.
pub fn vars_of(t: &Term) -> Vec<u32> {
    let mut out = Vec::new();
    vars(t, &mut out);
    out
}

/// A term with its variables replaced through `f`.
pub fn map_vars(t: &Term, f: &mut impl FnMut(u32) -> Term) -> Term {
    match t {
        Term::Var(v) => f(*v),
        Term::Compound(n, a) => Term::Compound(*n, a.iter().map(|a| map_vars(a, f)).collect()),
        t => t.clone(),
    }
}

/// The clause with duplicate literals dropped and its variables numbered
/// 0, 1, … in order of first occurrence (head, then body); each keeps its
/// name, and a variable without one is given a fallback name.
pub fn canonical(bg: &Background, c: &Clause) -> Clause {
    let mut lits = literals(bg, &c.body);
    dedup(&mut lits);
    let mut order = vars_of(&c.head);
    for l in &lits {
        vars(l, &mut order);
    }
    let map: HashMap<u32, u32> = order
        .iter()
        .enumerate()
        .map(|(i, v)| (*v, i as u32))
        .collect();
    let mut renum = |v: u32| Term::Var(map.get(&v).copied().unwrap_or(v));
    let head = map_vars(&c.head, &mut renum);
    let lits: Vec<Term> = lits.iter().map(|l| map_vars(l, &mut renum)).collect();
    let mut names: Vec<Symbol> = Vec::with_capacity(order.len());
    for v in &order {
        let given = c.var_names.get(*v as usize).copied();
        let name = match given {
            Some(s) if !names.contains(&s) && bg.domain().symbols.try_name(s) != Some("_") => s,
            Some(s) => {
                let base = bg.domain().symbols.try_name(s).unwrap_or("X");
                let base = base.trim_end_matches(|ch: char| ch.is_ascii_digit());
                bg.var_name(base, &names)
            }
            None => bg.var_name("X", &names),
        };
        names.push(name);
    }
    Clause {
        head,
        body: body(bg, &lits),
        var_names: names,
        span: c.span,
    }
}

/// Drops repeated literals, keeping first occurrences.
pub fn dedup(lits: &mut Vec<Term>) {
    let mut out: Vec<Term> = Vec::with_capacity(lits.len());
    for l in lits.drain(..) {
        if !out.contains(&l) {
            out.push(l);
        }
    }
    *lits = out;
}

/// True when the two clauses are the same up to variable renaming and
/// literal order (and repeated literals): some one-to-one renaming of
/// `a`'s variables makes `a`'s head `b`'s and `a`'s set of body literals
/// `b`'s.
pub fn variant(bg: &Background, a: &Clause, b: &Clause) -> bool {
    let (mut la, mut lb) = (literals(bg, &a.body), literals(bg, &b.body));
    dedup(&mut la);
    dedup(&mut lb);
    if la.len() != lb.len() {
        return false;
    }
    let mut map = Renaming::default();
    if !map.unify(&a.head, &b.head) {
        return false;
    }
    let mut used = vec![false; lb.len()];
    let mut budget = 1_000_000u64;
    match_all(&la, &lb, 0, &mut used, map, &mut budget)
}

/// A one-to-one renaming being built.
#[derive(Clone, Default)]
struct Renaming {
    fwd: HashMap<u32, u32>,
    back: HashMap<u32, u32>,
}

impl Renaming {
    fn unify(&mut self, a: &Term, b: &Term) -> bool {
        match (a, b) {
            (Term::Var(x), Term::Var(y)) => match (self.fwd.get(x), self.back.get(y)) {
                (Some(y2), Some(x2)) => y2 == y && x2 == x,
                (None, None) => {
                    self.fwd.insert(*x, *y);
                    self.back.insert(*y, *x);
                    true
                }
                _ => false,
            },
            (Term::Compound(f, xs), Term::Compound(g, ys)) => {
                f == g && xs.len() == ys.len() && xs.iter().zip(ys).all(|(x, y)| self.unify(x, y))
            }
            (Term::Var(_), _) | (_, Term::Var(_)) => false,
            (x, y) => x == y,
        }
    }
}

fn match_all(
    la: &[Term],
    lb: &[Term],
    i: usize,
    used: &mut [bool],
    map: Renaming,
    budget: &mut u64,
) -> bool {
    let Some(l) = la.get(i) else {
        return true;
    };
    for j in 0..lb.len() {
        if used[j] || *budget == 0 {
            continue;
        }
        *budget -= 1;
        let mut m = map.clone();
        if m.unify(l, &lb[j]) {
            used[j] = true;
            if match_all(la, lb, i + 1, used, m, budget) {
                return true;
            }
            used[j] = false;
        }
    }
    false
}

/// A θ-subsumption test: is there a substitution θ of `general`'s
/// variables, fixing those in `fixed`, with every literal of `general`θ
/// among `specific`? Gives up (answers false) after `budget` attempts.
pub fn subsumes(general: &[Term], specific: &[Term], fixed: &[u32], budget: u64) -> bool {
    let mut theta: HashMap<u32, Term> = fixed.iter().map(|v| (*v, Term::Var(*v))).collect();
    let mut budget = budget;
    subsume_from(general, specific, 0, &mut theta, &mut budget)
}

fn subsume_from(
    general: &[Term],
    specific: &[Term],
    i: usize,
    theta: &mut HashMap<u32, Term>,
    budget: &mut u64,
) -> bool {
    let Some(g) = general.get(i) else {
        return true;
    };
    for s in specific {
        if *budget == 0 {
            return false;
        }
        *budget -= 1;
        let mut bound = Vec::new();
        if match_term(g, s, theta, &mut bound)
            && subsume_from(general, specific, i + 1, theta, budget)
        {
            return true;
        }
        for v in bound {
            theta.remove(&v);
        }
    }
    false
}

/// One-way matching of `g` onto `s`, extending `theta`; records the
/// variables it bound in `bound` (undone by the caller on failure).
fn match_term(g: &Term, s: &Term, theta: &mut HashMap<u32, Term>, bound: &mut Vec<u32>) -> bool {
    match (g, s) {
        (Term::Var(v), t) => match theta.get(v) {
            Some(b) => b == t,
            None => {
                theta.insert(*v, t.clone());
                bound.push(*v);
                true
            }
        },
        (Term::Compound(f, xs), Term::Compound(h, ys)) => {
            f == h
                && xs.len() == ys.len()
                && xs
                    .iter()
                    .zip(ys)
                    .all(|(x, y)| match_term(x, y, theta, bound))
        }
        (x, y) => x == y,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use faber_ir::ir::Domain;

    fn bg() -> Background {
        let mut d = Domain::default();
        for n in ["p", "q", "r", "a", "b"] {
            d.symbols.intern(n);
        }
        Background::new(&d).expect("an empty domain loads")
    }

    fn s(bg: &Background, n: &str) -> Symbol {
        bg.domain().symbols.get(n).expect("interned")
    }

    fn lit(bg: &Background, f: &str, args: Vec<Term>) -> Term {
        Term::Compound(s(bg, f), args)
    }

    #[test]
    fn variants_ignore_names_numbers_and_order() {
        let bg = bg();
        let (v, a) = (Term::Var, |n| Term::Atom(s(&bg, n)));
        let head = |x| lit(&bg, "p", vec![v(x)]);
        // p(X) :- q(X, Y), r(Y, a).
        let c1 = build(
            &bg,
            head(0),
            &[
                lit(&bg, "q", vec![v(0), v(1)]),
                lit(&bg, "r", vec![v(1), a("a")]),
            ],
            &[],
        );
        // p(B) :- r(A, a), q(B, A), q(B, A).
        let c2 = build(
            &bg,
            head(1),
            &[
                lit(&bg, "r", vec![v(0), a("a")]),
                lit(&bg, "q", vec![v(1), v(0)]),
                lit(&bg, "q", vec![v(1), v(0)]),
            ],
            &[],
        );
        assert!(variant(&bg, &c1, &c2));
        // p(X) :- q(X, Y), r(X, a): Y and X differ
        let c3 = build(
            &bg,
            head(0),
            &[
                lit(&bg, "q", vec![v(0), v(1)]),
                lit(&bg, "r", vec![v(0), a("a")]),
            ],
            &[],
        );
        assert!(!variant(&bg, &c1, &c3));
        // two variables are not one
        let c4 = build(&bg, head(0), &[lit(&bg, "q", vec![v(0), v(0)])], &[]);
        let c5 = build(&bg, head(0), &[lit(&bg, "q", vec![v(0), v(1)])], &[]);
        assert!(!variant(&bg, &c4, &c5));
        assert!(!variant(&bg, &c5, &c4));
    }

    #[test]
    fn canonical_numbers_by_first_occurrence_and_names_every_variable() {
        let bg = bg();
        let c = build(
            &bg,
            lit(&bg, "p", vec![Term::Var(3)]),
            &[lit(&bg, "q", vec![Term::Var(3), Term::Var(7)])],
            &[],
        );
        assert_eq!(c.head, lit(&bg, "p", vec![Term::Var(0)]));
        assert_eq!(
            literals(&bg, &c.body),
            [lit(&bg, "q", vec![Term::Var(0), Term::Var(1)])]
        );
        assert_eq!(c.var_names.len(), 2);
        assert_ne!(c.var_names[0], c.var_names[1]);
        assert!(body(&bg, &[]).is_empty());
        assert_eq!(conjunction(&bg, &[]), Term::Atom(bg.truth()));
    }

    #[test]
    fn subsumption_maps_free_variables_and_fixes_the_head() {
        let bg = bg();
        let (v, a) = (Term::Var, |n| Term::Atom(s(&bg, n)));
        // q(X, Y), q(X, Z) subsumes q(X, Y): Z ↦ Y
        let general = [
            lit(&bg, "q", vec![v(0), v(1)]),
            lit(&bg, "q", vec![v(0), v(2)]),
        ];
        let specific = [lit(&bg, "q", vec![v(0), v(1)])];
        assert!(subsumes(&general, &specific, &[0], 1000));
        // q(X, a) does not subsume q(X, b)
        let g2 = [lit(&bg, "q", vec![v(0), a("a")])];
        let s2 = [lit(&bg, "q", vec![v(0), a("b")])];
        assert!(!subsumes(&g2, &s2, &[0], 1000));
        // a fixed variable maps only to itself
        let g3 = [lit(&bg, "q", vec![v(0), v(1)])];
        let s3 = [lit(&bg, "q", vec![v(2), v(1)])];
        assert!(!subsumes(&g3, &s3, &[0], 1000));
        assert!(subsumes(&g3, &s3, &[], 1000));
    }
}
