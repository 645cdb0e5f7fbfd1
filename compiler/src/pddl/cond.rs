//! ADL conditions (`and`, `or`, `not`, `imply`, `exists`, `forall` over
//! atoms) and their normalisation into rules of derived predicates, as
//! Fast Downward's translator does it.
//!
//! A condition is first put in negation normal form (`imply a b` is
//! `or (not a) b`; `not` pushed down to the atoms, turning `forall` into
//! `exists` and back), then into a disjunction of conjunctions of
//! literals: `exists` variables become variables local to the rule body,
//! `or` gives one rule per disjunct, and `forall x. φ` becomes the negated
//! atom of a fresh helper predicate over φ's free variables, defined by
//! `exists x. not φ` (stratified negation: the helper sits in a lower
//! stratum). Rules are [`Rule`]s over a table of typed variables.
//!
//! A body variable is typed by the first atom position it takes (the
//! planner's and the validator's convention): a positive atom whose
//! position has the variable's declared type is moved to the front, and
//! where no atom types it exactly, a static guard predicate `is_t` (true of
//! each object of type `t`) does; see [`Normaliser::guards`].

use super::model::{Arg, Atom, Domain, Lit, Name, PredSig, Rule, Typed};
use crate::span::Span;
use std::collections::HashSet;

/// A condition as read; variables are indices into the reader's table.
///
/// Conditions nest as deep as the file does (`(not (not …))` 100,000
/// deep): every walk here grows its stack ([`crate::terms::with_stack`]),
/// and a condition is cloned the same way and dropped without recursion.
#[derive(Debug, PartialEq)]
pub enum Cond {
    /// An atom or its negation.
    Lit(Lit),
    /// A conjunction (`(and)` is true).
    And(Vec<Cond>),
    /// A disjunction.
    Or(Vec<Cond>),
    /// A negation of any condition.
    Not(Box<Cond>),
    /// `imply a b`.
    Imply(Box<Cond>, Box<Cond>),
    /// `exists (vars) c`.
    Exists(Vec<usize>, Box<Cond>),
    /// `forall (vars) c`.
    Forall(Vec<usize>, Box<Cond>),
}

/// `(and)`: true, and the placeholder left where a subcondition was taken.
const TRUE: Cond = Cond::And(Vec::new());

impl Clone for Cond {
    fn clone(&self) -> Self {
        crate::terms::with_stack(|| match self {
            Cond::Lit(l) => Cond::Lit(l.clone()),
            Cond::And(cs) => Cond::And(cs.clone()),
            Cond::Or(cs) => Cond::Or(cs.clone()),
            Cond::Not(c) => Cond::Not(c.clone()),
            Cond::Imply(a, b) => Cond::Imply(a.clone(), b.clone()),
            Cond::Exists(vs, c) => Cond::Exists(vs.clone(), c.clone()),
            Cond::Forall(vs, c) => Cond::Forall(vs.clone(), c.clone()),
        })
    }
}

impl Drop for Cond {
    fn drop(&mut self) {
        let mut stack = Vec::new();
        self.take_children(&mut stack);
        while let Some(mut c) = stack.pop() {
            c.take_children(&mut stack);
        }
    }
}

impl Cond {
    /// Moves the subconditions onto `out`, leaving `(and)` in their place.
    fn take_children(&mut self, out: &mut Vec<Cond>) {
        match self {
            Cond::Lit(_) => {}
            Cond::And(cs) | Cond::Or(cs) => out.append(cs),
            Cond::Not(c) | Cond::Exists(_, c) | Cond::Forall(_, c) => {
                if !matches!(**c, Cond::Lit(_)) {
                    out.push(std::mem::replace(&mut **c, TRUE));
                }
            }
            Cond::Imply(a, b) => {
                out.push(std::mem::replace(&mut **a, TRUE));
                out.push(std::mem::replace(&mut **b, TRUE));
            }
        }
    }

    /// True for a literal or a conjunction of literals: what STRIPS says.
    pub fn is_simple(&self) -> bool {
        crate::terms::with_stack(|| match self {
            Cond::Lit(_) => true,
            Cond::And(cs) => cs.iter().all(Cond::is_simple),
            _ => false,
        })
    }

    /// The literals of a simple condition, in order.
    pub fn literals(&self, out: &mut Vec<Lit>) {
        crate::terms::with_stack(|| match self {
            Cond::Lit(l) => out.push(l.clone()),
            Cond::And(cs) => cs.iter().for_each(|c| c.literals(out)),
            _ => {}
        })
    }

    /// The conjuncts of a top-level `and` (the condition itself otherwise).
    pub fn conjuncts(mut self) -> Vec<Cond> {
        let mut out = Vec::new();
        let mut stack = vec![];
        match &mut self {
            Cond::And(cs) => stack.extend(std::mem::take(cs).into_iter().rev()),
            _ => return vec![self],
        }
        while let Some(mut c) = stack.pop() {
            match &mut c {
                Cond::And(cs) => stack.extend(std::mem::take(cs).into_iter().rev()),
                _ => out.push(c),
            }
        }
        out
    }
}

/// Negation normal form: no `Not` or `Imply` left, literals carry the
/// sign (`(and)` is true, `(or)` false, and negation swaps them).
pub fn nnf(c: &Cond, positive: bool) -> Cond {
    // A chain of `not` is one step: only its parity counts.
    let (mut c, mut positive) = (c, positive);
    while let Cond::Not(inner) = c {
        c = inner;
        positive = !positive;
    }
    crate::terms::with_stack(|| match c {
        Cond::Lit(l) => {
            let mut l = l.clone();
            l.positive = l.positive == positive;
            Cond::Lit(l)
        }
        // Not reached: the loop above skipped every `not`.
        Cond::Not(c) => nnf(c, !positive),
        Cond::Imply(a, b) => {
            let cs = vec![nnf(a, !positive), nnf(b, positive)];
            if positive {
                Cond::Or(cs)
            } else {
                Cond::And(cs)
            }
        }
        Cond::And(cs) => {
            let cs = cs.iter().map(|c| nnf(c, positive)).collect();
            if positive {
                Cond::And(cs)
            } else {
                Cond::Or(cs)
            }
        }
        Cond::Or(cs) => {
            let cs = cs.iter().map(|c| nnf(c, positive)).collect();
            if positive {
                Cond::Or(cs)
            } else {
                Cond::And(cs)
            }
        }
        Cond::Exists(vs, c) => {
            let c = Box::new(nnf(c, positive));
            if positive {
                Cond::Exists(vs.clone(), c)
            } else {
                Cond::Forall(vs.clone(), c)
            }
        }
        Cond::Forall(vs, c) => {
            let c = Box::new(nnf(c, positive));
            if positive {
                Cond::Forall(vs.clone(), c)
            } else {
                Cond::Exists(vs.clone(), c)
            }
        }
    })
}

/// The variables a condition uses and does not bind itself, ascending.
pub fn free_vars(c: &Cond) -> Vec<usize> {
    fn walk(c: &Cond, bound: &mut Vec<usize>, out: &mut Vec<usize>) {
        crate::terms::with_stack(|| walk_here(c, bound, out));
    }
    fn walk_here(c: &Cond, bound: &mut Vec<usize>, out: &mut Vec<usize>) {
        match c {
            Cond::Lit(l) => {
                for a in &l.atom.args {
                    if let Arg::Param(i, _) = a
                        && !bound.contains(i)
                        && !out.contains(i)
                    {
                        out.push(*i);
                    }
                }
            }
            Cond::And(cs) | Cond::Or(cs) => cs.iter().for_each(|c| walk(c, bound, out)),
            Cond::Not(c) => walk(c, bound, out),
            Cond::Imply(a, b) => {
                walk(a, bound, out);
                walk(b, bound, out);
            }
            Cond::Exists(vs, c) | Cond::Forall(vs, c) => {
                let n = bound.len();
                bound.extend(vs);
                walk(c, bound, out);
                bound.truncate(n);
            }
        }
    }
    let mut out = Vec::new();
    walk(c, &mut Vec::new(), &mut out);
    out.sort_unstable();
    out
}

/// Turns conditions over one table of typed variables into helper derived
/// predicates and their rules, named `PREFIX_KIND_K`.
pub struct Normaliser<'a> {
    /// The domain: predicate argument types and the type hierarchy.
    pub domain: &'a Domain,
    /// The variables the conditions' `Arg::Param`s index.
    pub vars: Vec<Typed>,
    /// What helper names start with (an action's or predicate's name).
    pub prefix: String,
    /// Every predicate name in use; fresh names are added.
    pub taken: &'a mut HashSet<String>,
    /// Type guards of the domain (shared, and added to): `(is_t, t)`.
    pub guards: &'a mut Vec<(Name, Name)>,
    /// Helper predicates made so far.
    pub preds: Vec<PredSig>,
    /// Their rules, and those of [`Normaliser::define`].
    pub rules: Vec<Rule>,
    /// Where the condition is (helpers' spans).
    pub span: Span,
}

impl Normaliser<'_> {
    fn fresh(&mut self, kind: &str) -> Name {
        let mut k = 1;
        let name = loop {
            let n = format!("{}_{kind}_{k}", self.prefix);
            if !self.taken.contains(&n) {
                break n;
            }
            k += 1;
        };
        self.taken.insert(name.clone());
        Name {
            original: name.clone(),
            name,
            span: self.span,
        }
    }

    /// A condition in disjunctive normal form: each inner list a
    /// conjunction; `exists` variables stay as they are (local to the
    /// rule that gets the conjunction), `forall` becomes a helper.
    pub fn dnf(&mut self, c: &Cond) -> Vec<Vec<Lit>> {
        crate::terms::with_stack(|| self.dnf_here(c))
    }

    fn dnf_here(&mut self, c: &Cond) -> Vec<Vec<Lit>> {
        match c {
            Cond::Lit(l) => vec![vec![l.clone()]],
            Cond::And(cs) => {
                let mut acc: Vec<Vec<Lit>> = vec![vec![]];
                for c in cs {
                    let d = self.dnf(c);
                    acc = acc
                        .iter()
                        .flat_map(|x| d.iter().map(move |y| x.iter().chain(y).cloned().collect()))
                        .collect();
                }
                acc
            }
            Cond::Or(cs) => cs.iter().flat_map(|c| self.dnf(c)).collect(),
            Cond::Exists(_, c) => self.dnf(c),
            Cond::Forall(vs, body) => {
                let free: Vec<usize> = free_vars(body)
                    .into_iter()
                    .filter(|v| !vs.contains(v))
                    .collect();
                let name = self.fresh("some_not");
                let counter = self.dnf(&nnf(body, false));
                let atom = self.define(&name, &free, counter);
                vec![vec![Lit {
                    positive: false,
                    span: atom.span,
                    atom,
                }]]
            }
            Cond::Not(_) | Cond::Imply(..) => self.dnf(&nnf(c, true)),
        }
    }

    /// A condition as literals for a precondition or goal over `scope`
    /// (the action's parameters): a conjunction of literals over them
    /// stays as it is, anything else is the atom of a helper predicate
    /// over the variables it uses (`PREFIX_pre_K`).
    pub fn literals(&mut self, c: Cond, scope: usize) -> Vec<Lit> {
        let mut out = Vec::new();
        for c in nnf(&c, true).conjuncts() {
            let d = self.dnf(&c);
            let local = |l: &Lit| {
                l.atom
                    .args
                    .iter()
                    .any(|a| matches!(a, Arg::Param(i, _) if *i >= scope))
            };
            if let [one] = d.as_slice()
                && !one.iter().any(local)
            {
                out.extend(one.iter().cloned());
                continue;
            }
            let free: Vec<usize> = free_vars(&c);
            let name = self.fresh("pre");
            let atom = self.define(&name, &free, d);
            out.push(Lit {
                positive: true,
                span: atom.span,
                atom,
            });
        }
        out
    }

    /// Declares helper `name` over the variables `head` (indices into the
    /// table) with one rule per conjunction; its atom over those variables.
    pub fn define(&mut self, name: &Name, head: &[usize], conjunctions: Vec<Vec<Lit>>) -> Atom {
        let params: Vec<Typed> = head.iter().map(|&v| self.vars[v].clone()).collect();
        self.preds.push(PredSig {
            name: name.clone(),
            params,
            is_static: true,
            derived: true,
        });
        for body in conjunctions {
            let r = self.rule(name, head, &body);
            self.rules.push(r);
        }
        Atom {
            pred: name.clone(),
            args: head.iter().map(|&v| Arg::Param(v, self.span)).collect(),
            span: self.span,
        }
    }

    /// One rule: the head's variables first, then the body's own in the
    /// order met; the body ordered (and guarded) so that the first literal
    /// with each variable types it as declared.
    pub fn rule(&mut self, head: &Name, head_vars: &[usize], body: &[Lit]) -> Rule {
        let mut order: Vec<usize> = head_vars.to_vec();
        for l in body {
            for a in &l.atom.args {
                if let Arg::Param(i, _) = a
                    && !order.contains(i)
                {
                    order.push(*i);
                }
            }
        }
        let vars: Vec<Typed> = order.iter().map(|&v| self.vars[v].clone()).collect();
        let mut body: Vec<Lit> = body
            .iter()
            .map(|l| {
                let mut l = l.clone();
                for a in &mut l.atom.args {
                    if let Arg::Param(i, s) = a {
                        let k = order.iter().position(|v| v == i).unwrap_or(0);
                        *a = Arg::Param(k, *s);
                    }
                }
                l
            })
            .collect();
        self.type_body(&vars, head_vars.len(), &mut body);
        Rule {
            head: head.clone(),
            vars,
            arity: head_vars.len(),
            body,
            span: self.span,
        }
    }

    /// The declared type of argument `k` of predicate `p`.
    fn arg_type(&self, p: &str, k: usize) -> Option<&str> {
        if let Some((_, t)) = self.guards.iter().find(|(g, _)| g.name == p) {
            return (k == 0).then_some(t.name.as_str());
        }
        let sig = self
            .domain
            .predicate(p)
            .or_else(|| self.preds.iter().find(|s| s.name.name == p))?;
        if let Some(t) = sig.params.get(k) {
            return Some(&t.ty.name);
        }
        None
    }

    /// Where variable `v` is first met in `l`, with that position's type.
    fn position(&self, l: &Lit, v: usize) -> Option<Option<&str>> {
        let k = l
            .atom
            .args
            .iter()
            .position(|a| matches!(a, Arg::Param(i, _) if *i == v))?;
        if l.atom.pred.name == "=" {
            return Some(None);
        }
        Some(self.arg_type(&l.atom.pred.name, k))
    }

    /// True when the first literal with `v` types it as `ty`: a positive
    /// atom at a position of `ty` or below (it holds of such objects only),
    /// or, for a head variable (`local` false), a negative one at a
    /// position of exactly `ty`. A body variable must be bound before a
    /// negation reads it, so that the clause means the same read as Prolog
    /// (`\+ p(X)` with `X` unbound would deny that any `X` has `p`).
    /// Checked in body order (the planner's) and positives first (the
    /// validator's).
    fn typed_by_body(&self, body: &[Lit], v: usize, ty: &str, local: bool) -> bool {
        let good = |l: &Lit| match self.position(l, v) {
            Some(Some(t)) if l.positive => self.domain.is_subtype(t, ty),
            Some(Some(t)) => t == ty && !local,
            _ => false,
        };
        let has = |l: &&Lit| self.position(l, v).is_some();
        let first = body.iter().find(has);
        let first_validated = body
            .iter()
            .filter(|l| l.positive && l.atom.pred.name != "=")
            .chain(
                body.iter()
                    .filter(|l| !l.positive || l.atom.pred.name == "="),
            )
            .find(has);
        first.is_none_or(good) && first_validated.is_none_or(good)
    }

    fn type_body(&mut self, vars: &[Typed], arity: usize, body: &mut Vec<Lit>) {
        for (v, t) in vars.iter().enumerate() {
            let ty = t.ty.name.as_str();
            if self.typed_by_body(body, v, ty, v >= arity) {
                continue;
            }
            let good = body.iter().position(|l| {
                l.positive
                    && matches!(self.position(l, v), Some(Some(t)) if self.domain.is_subtype(t, ty))
            });
            if let Some(j) = good {
                let l = body.remove(j);
                body.insert(0, l);
            }
        }
        for (v, t) in vars.iter().enumerate() {
            let ty = t.ty.name.as_str();
            let used = body.iter().any(|l| self.position(l, v).is_some());
            if !used || self.typed_by_body(body, v, ty, v >= arity) {
                continue;
            }
            let guard = self.guard(&t.ty);
            body.insert(
                0,
                Lit {
                    positive: true,
                    atom: Atom {
                        pred: guard,
                        args: vec![Arg::Param(v, t.name.span)],
                        span: t.name.span,
                    },
                    span: t.name.span,
                },
            );
        }
    }

    /// The static predicate true of each object of type `ty` (made once).
    fn guard(&mut self, ty: &Name) -> Name {
        if let Some((g, _)) = self.guards.iter().find(|(_, t)| t.name == ty.name) {
            return g.clone();
        }
        let mut name = format!("is_{}", ty.name);
        while self.taken.contains(&name) {
            name.push('_');
        }
        self.taken.insert(name.clone());
        let g = Name {
            original: name.clone(),
            name,
            span: ty.span,
        };
        self.guards.push((g.clone(), ty.clone()));
        g
    }
}

#[cfg(test)]
mod tests {
    use super::super::read::read_domain;
    use crate::span::FileId;

    const DOMAIN: &str = "(define (domain d) (:requirements :typing :derived-predicates)
  (:types item box - object)
  (:predicates (in ?x - item ?b - box) (full ?b - box) (ok) (any ?x - object))
  (:derived (full ?b - box) (forall (?x - item) (in ?x ?b)))
  (:derived (ok) (or (exists (?b - box) (full ?b)) (not (exists (?x - item) (any ?x)))))
  (:action a :parameters (?b - box) :precondition (imply (full ?b) (ok)) :effect (any ?b)))";

    fn rules_of(d: &super::Domain, head: &str) -> Vec<String> {
        d.rules
            .iter()
            .filter(|r| r.head.name == head)
            .map(|r| {
                let lits: Vec<String> = r
                    .body
                    .iter()
                    .map(|l| {
                        let args: Vec<String> = l
                            .atom
                            .args
                            .iter()
                            .map(|a| match a {
                                super::Arg::Param(i, _) => r.vars[*i].name.name.clone(),
                                super::Arg::Const(n) => n.name.clone(),
                            })
                            .collect();
                        let sign = if l.positive { "" } else { "not " };
                        if args.is_empty() {
                            format!("{sign}{}", l.atom.pred.name)
                        } else {
                            format!("{sign}{}({})", l.atom.pred.name, args.join(","))
                        }
                    })
                    .collect();
                lits.join(" & ")
            })
            .collect()
    }

    #[test]
    fn forall_becomes_the_negation_of_a_helper_defined_by_a_counterexample() {
        let (d, _) = read_domain(FileId(0), DOMAIN).into_result().expect("reads");
        assert_eq!(rules_of(&d, "full"), ["not full_some_not_1(b)"]);
        // `x` is typed `item` by `in`'s first position; bound before the negation.
        assert_eq!(
            rules_of(&d, "full_some_not_1"),
            ["is_item(x) & not in(x,b)"]
        );
        assert!(d.predicate("full_some_not_1").is_some_and(|p| p.derived));
        assert!(d.predicate("full").is_some_and(|p| p.derived));
    }

    #[test]
    fn or_gives_one_rule_per_disjunct_and_exists_variables_are_local() {
        let (d, _) = read_domain(FileId(0), DOMAIN).into_result().expect("reads");
        // `any` takes an `object`: the `item` variable needs the guard.
        assert_eq!(rules_of(&d, "ok"), ["full(b)", "not ok_some_not_1"]);
        assert_eq!(rules_of(&d, "ok_some_not_1"), ["is_item(x) & any(x)"]);
        assert_eq!(d.type_guards.len(), 1);
    }

    #[test]
    fn a_precondition_beyond_literals_is_a_helper_over_the_action_parameters() {
        let (d, _) = read_domain(FileId(0), DOMAIN).into_result().expect("reads");
        let a = &d.actions[0];
        assert_eq!(a.pre.len(), 1);
        assert_eq!(a.pre[0].atom.pred.name, "a_pre_1");
        assert_eq!(rules_of(&d, "a_pre_1"), ["not full(b)", "ok"]);
    }
}
