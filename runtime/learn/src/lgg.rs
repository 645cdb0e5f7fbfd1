//! The most specific clause generalised with a positive example: a
//! constrained least general generalisation (Plotkin 1971; the paper's
//! §4.3, after Brown 2009).
//!
//! Plotkin's LGG of two clauses pairs every literal of one with every
//! literal of the other of the same predicate and generalises each pair
//! argument by argument: equal terms stay, and each *pair* of different
//! terms becomes a variable — the same variable wherever the same pair
//! occurs, which is what ties literals together (`right`/`left` in the
//! cube's `in_tube_side` and in the hook's becomes one `Side`).
//!
//! The learner constrains it so that it generalises values, not roles:
//!
//! * **Objects keep their variables.** Both clauses name objects by role
//!   (`Handle`, `Hook`, `Box`, `Tube`): the head's variables are matched by
//!   position, the others by name. A role variable pairs only with its
//!   counterpart, so `in_tube(Box, Tube)` never pairs with `in_tube(Hook,
//!   Tube)`, and a role variable never pairs with a constant.
//! * **A variable only where values differ.** Equal constants stay; two
//!   different constants of one sort become a variable (`right`, `left` of
//!   sort `side`); constants of different sorts never pair (`back` is an
//!   `end`, `left` a `side`: the literal is left out). A variable of the
//!   first clause (a value already generalised, `Side`) pairs with a
//!   constant of its sort.
//! * **Reduced.** Duplicate literals are dropped, and so is each literal
//!   the rest of the clause makes redundant (θ-subsumption reduction with
//!   the head's variables fixed).
//!
//! Every literal of the result maps onto a literal of each input (the pair
//! variables to their components), so the result covers whatever either
//! input covers.

use crate::{Background, clause};
use faber_ir::ir::{Clause, Domain, SortId, Symbol, Term};
use std::collections::HashMap;

/// How many attempts the θ-subsumption test of one literal may take.
const REDUCTION_BUDGET: u64 = 200_000;

/// The constrained LGG of `hs` and `example` (both clauses of the same
/// concept, in the background's symbols; see the module docs), reduced and
/// canonically numbered. Variables of `hs` keep their names; new ones are
/// named after their sort (`Side`, `End`). When the heads do not
/// generalise (different concepts), `hs` is returned unchanged.
pub fn generalise(bg: &Background, hs: &Clause, example: &Clause) -> Clause {
    let d = bg.domain();
    let sa = var_sorts(bg, hs);
    let sb = var_sorts(bg, example);
    let na = hs.var_count() as u32;
    // Align example variables with hs variables: head positions, then names.
    let mut align: HashMap<u32, u32> = HashMap::new();
    if let (Term::Compound(f, xs), Term::Compound(g, ys)) = (&hs.head, &example.head)
        && f == g
        && xs.len() == ys.len()
    {
        for (x, y) in xs.iter().zip(ys) {
            if let (Term::Var(x), Term::Var(y)) = (x, y) {
                align.entry(*y).or_insert(*x);
            }
        }
    }
    let anon = d.symbols.get("_");
    for y in 0..example.var_count() as u32 {
        if align.contains_key(&y) {
            continue;
        }
        let Some(n) = example
            .var_names
            .get(y as usize)
            .filter(|n| Some(**n) != anon)
        else {
            continue;
        };
        let taken: Vec<u32> = align.values().copied().collect();
        if let Some(x) =
            (0..na).find(|x| hs.var_names.get(*x as usize) == Some(n) && !taken.contains(x))
        {
            align.insert(y, x);
        }
    }
    let mut g = Gen {
        d,
        sa,
        sb,
        align,
        pairs: HashMap::new(),
        pair_sorts: Vec::new(),
        next: na,
    };
    let Some(head) = g.term(&hs.head, &example.head) else {
        return hs.clone();
    };
    let la = clause::literals(bg, &hs.body);
    let lb = clause::literals(bg, &example.body);
    let mut out: Vec<Term> = Vec::new();
    for a in &la {
        for b in &lb {
            if a.key() != b.key() {
                continue;
            }
            if let Some(t) = g.term(a, b) {
                out.push(t);
            }
        }
    }
    clause::dedup(&mut out);
    let out = reduce(&head, out);
    // Names: hs's for its variables, sort names for the new ones.
    let mut names: Vec<Symbol> = (0..na)
        .map(|v| {
            hs.var_names
                .get(v as usize)
                .copied()
                .unwrap_or_else(|| bg.var_name("X", &[]))
        })
        .collect();
    let mut used = clause::vars_of(&head);
    for l in &out {
        clause::vars(l, &mut used);
    }
    let mut taken: Vec<Symbol> = used
        .iter()
        .filter(|v| **v < na)
        .filter_map(|v| names.get(*v as usize).copied())
        .collect();
    for (i, s) in g.pair_sorts.iter().enumerate() {
        let v = na + i as u32;
        let base = s.map_or("X", |s| d.symbols.name(d.sort(s).name));
        let name = if used.contains(&v) {
            let n = bg.var_name(base, &taken);
            taken.push(n);
            n
        } else {
            bg.var_name("X", &[])
        };
        names.push(name);
    }
    clause::build(bg, head, &out, &names)
}

/// Drops literals made redundant by the rest (θ-subsumption reduction,
/// the head's variables fixed), last first.
fn reduce(head: &Term, mut lits: Vec<Term>) -> Vec<Term> {
    let fixed = clause::vars_of(head);
    let mut i = lits.len();
    while i > 0 {
        i -= 1;
        if clause::vars_of(&lits[i]).iter().all(|v| fixed.contains(v)) {
            continue;
        }
        let mut rest = lits.clone();
        rest.remove(i);
        if clause::subsumes(&lits, &rest, &fixed, REDUCTION_BUDGET) {
            lits = rest;
        }
    }
    lits
}

/// The sort of each variable of a clause: the most specific of the
/// declared argument sorts where it occurs (the head's from the concept's
/// declaration).
pub fn var_sorts(bg: &Background, c: &Clause) -> HashMap<u32, SortId> {
    let d = bg.domain();
    let mut out: HashMap<u32, SortId> = HashMap::new();
    let mut visit = |atom: &Term| {
        let (Some(sorts), Term::Compound(_, args)) = (bg.arg_sorts(atom), atom) else {
            return;
        };
        for (a, s) in args.iter().zip(sorts) {
            if let Term::Var(v) = a {
                match out.get(v) {
                    Some(cur) if !d.is_subsort(*s, *cur) => {}
                    _ => {
                        out.insert(*v, *s);
                    }
                }
            }
        }
    };
    visit(&c.head);
    for l in clause::literals(bg, &c.body) {
        visit(&l);
    }
    out
}

/// The sort of a constant: the most specific enumerated sort with it among
/// its values, an object's declared sort, `integer` or `number`.
pub fn constant_sort(d: &Domain, t: &Term) -> Option<SortId> {
    match t {
        Term::Int(_) => d.sort_named("integer"),
        Term::Float(_) => d.sort_named("number"),
        Term::Atom(s) => {
            let enums: Vec<SortId> = d
                .sorts
                .iter()
                .enumerate()
                .filter(|(_, x)| x.values.as_ref().is_some_and(|v| v.contains(s)))
                .map(|(i, _)| SortId(i as u32))
                .collect();
            if let Some(best) = enums
                .iter()
                .find(|a| enums.iter().all(|b| d.is_subsort(**a, *b)))
            {
                return Some(*best);
            }
            if let Some(first) = enums.first() {
                return Some(*first);
            }
            d.objects.iter().find(|o| o.name == *s).map(|o| o.sort)
        }
        _ => None,
    }
}

/// The state of one generalisation.
struct Gen<'d> {
    d: &'d Domain,
    sa: HashMap<u32, SortId>,
    sb: HashMap<u32, SortId>,
    /// Example variable → hs variable.
    align: HashMap<u32, u32>,
    /// Pairs of different terms → their variable.
    pairs: HashMap<(String, String), u32>,
    /// The sort of each pair variable, by number from `na`.
    pair_sorts: Vec<Option<SortId>>,
    next: u32,
}

impl Gen<'_> {
    /// True for a variable of an object sort (not an enumerated sort nor a
    /// number sort); a variable of unknown sort is taken for an object.
    fn is_object(&self, s: Option<&SortId>) -> bool {
        let Some(s) = s else { return true };
        let numeric = ["number", "integer"]
            .iter()
            .filter_map(|n| self.d.sort_named(n))
            .any(|n| self.d.is_subsort(*s, n));
        self.d.sort(*s).values.is_none() && !numeric
    }

    fn pair(&mut self, a: &Term, b: &Term, sort: Option<SortId>) -> Term {
        let key = (format!("{a:?}"), format!("{b:?}"));
        if let Some(v) = self.pairs.get(&key) {
            return Term::Var(*v);
        }
        let v = self.next;
        self.next += 1;
        self.pairs.insert(key, v);
        self.pair_sorts.push(sort);
        Term::Var(v)
    }

    fn term(&mut self, a: &Term, b: &Term) -> Option<Term> {
        match (a, b) {
            (Term::Var(x), Term::Var(y)) => {
                if self.align.get(y) == Some(x) {
                    return Some(Term::Var(*x));
                }
                let (sx, sy) = (self.sa.get(x).copied(), self.sb.get(y).copied());
                if self.align.contains_key(y)
                    || self.is_object(sx.as_ref())
                    || self.is_object(sy.as_ref())
                    || sx != sy
                {
                    return None;
                }
                Some(self.pair(a, b, sx))
            }
            (Term::Var(x), c) | (c, Term::Var(x)) if !matches!(c, Term::Compound(..)) => {
                let sv = if matches!(a, Term::Var(_)) {
                    self.sa.get(x).copied()
                } else {
                    self.sb.get(x).copied()
                };
                let sc = constant_sort(self.d, c)?;
                if self.is_object(sv.as_ref()) || !sv.is_some_and(|s| self.d.is_subsort(sc, s)) {
                    return None;
                }
                Some(self.pair(a, b, sv))
            }
            (Term::Compound(f, xs), Term::Compound(g, ys)) => {
                if f != g || xs.len() != ys.len() {
                    return None;
                }
                let args = xs
                    .iter()
                    .zip(ys)
                    .map(|(x, y)| self.term(x, y))
                    .collect::<Option<Vec<_>>>()?;
                Some(Term::Compound(*f, args))
            }
            (x, y) if x == y => Some(x.clone()),
            (Term::Compound(..), _)
            | (_, Term::Compound(..))
            | (Term::Var(_), _)
            | (_, Term::Var(_)) => None,
            (x, y) => {
                let (s1, s2) = (constant_sort(self.d, x)?, constant_sort(self.d, y)?);
                if s1 != s2 {
                    return None;
                }
                Some(self.pair(a, b, Some(s1)))
            }
        }
    }
}
