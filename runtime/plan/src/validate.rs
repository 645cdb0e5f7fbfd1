//! Plan validation, step by step, on the lifted domain.
//!
//! Independent of grounding and search on purpose: the plan is replayed on
//! sets of ground atoms built straight from the IR (the problem's `init`
//! plus ground facts among the domain's clauses), each step's action schema
//! instantiated with the step's objects. The first step whose schema,
//! objects or sorts do not fit, or whose precondition does not hold, stops
//! the replay and is reported with the ground precondition that failed;
//! after the last step every goal literal must hold.
//!
//! A conditional effect ([`faber_compiler::ir::CondEffect`]) is replayed
//! by its meaning: for every binding of its variables to objects of their
//! sorts whose condition holds in the state before the step, its deletes
//! and adds join the step's (all deletes first, then all adds).
//!
//! Predicates declared derived and defined by clauses hold by their rules
//! alone: after the initial state and after every step, the validator
//! drops them and evaluates the rules anew, bottom-up and naively (every
//! rule on every fact until nothing new is derived), stratum by stratum so
//! that `not` reads a finished lower stratum. It reads the clauses as the
//! IR has them and grounds nothing ahead of time, so that it checks the
//! planner's grounding of them.
//!
//! Plans are typed [`Step`]s. A plan file's steps name their action and
//! objects; [`resolve`] turns them into steps at the edge, naming the first
//! unknown action or object (or wrong number of objects) it meets.
//! Messages show steps as the caller writes them (a plan file's own text,
//! or [`crate::texts`] of a plan), one text per step.

pub mod adl;

use crate::step::Step;
use faber_compiler::diag::Diagnostic;
use faber_compiler::ir::{Domain, Literal, Problem, SortId, Symbol, Term};
use faber_compiler::pddl::plan::Step as Written;
use faber_compiler::span::Span;
use std::collections::{HashMap, HashSet};

/// Why a plan is not valid.
#[derive(Debug, Clone, PartialEq)]
pub enum Failure {
    /// No action schema has this name.
    UnknownAction {
        /// 0-based step index.
        step: usize,
    },
    /// Wrong number of objects.
    Arity {
        /// 0-based step index.
        step: usize,
        /// The schema's parameter count.
        expected: usize,
    },
    /// An object that does not exist in the problem.
    UnknownObject {
        /// 0-based step index.
        step: usize,
        /// The object.
        object: String,
    },
    /// An object of the wrong sort for its parameter.
    WrongSort {
        /// 0-based step index.
        step: usize,
        /// The object.
        object: String,
        /// The parameter's name.
        param: String,
        /// The parameter's sort.
        sort: String,
    },
    /// A precondition is false when the step is taken.
    NotApplicable {
        /// 0-based step index.
        step: usize,
        /// The ground precondition, as `clear(b)` or `not on(a, b)`.
        precondition: String,
        /// Why it is false, where more than its text says it: the literal
        /// that decides it and its quantified variables' binding.
        why: Option<Why>,
    },
    /// The plan ends in a state where a goal literal is false.
    GoalNotReached {
        /// The ground goal literal.
        goal: String,
        /// Why it is false, as for [`Failure::NotApplicable`].
        why: Option<Why>,
    },
}

/// What makes a precondition or goal as the domain writes it false: the
/// literal whose value decides it (for a quantified or disjunctive
/// condition, one inside it), where it is written, and the binding of the
/// quantified variables under which it decides (given by the validator
/// that reads conditions as written, [`adl::validate_written`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Why {
    /// Where the deciding literal is written in the domain or problem.
    pub at: Span,
    /// One line, as "`(served p2)` is false, with `?p` = `p2`".
    pub text: String,
}

impl Failure {
    /// A one-line message naming the step; `texts[i]` is how step `i` is
    /// shown.
    pub fn message(&self, texts: &[String]) -> String {
        let at = |i: usize| {
            format!(
                "step {} `{}`",
                i + 1,
                texts.get(i).map_or("", String::as_str)
            )
        };
        match self {
            Failure::UnknownAction { step } => format!("{}: no action of this name", at(*step)),
            Failure::Arity { step, expected } => {
                format!("{}: the action takes {expected} object(s)", at(*step))
            }
            Failure::UnknownObject { step, object } => {
                format!("{}: `{object}` is not an object of the problem", at(*step))
            }
            Failure::WrongSort {
                step,
                object,
                param,
                sort,
            } => format!(
                "{}: `{object}` is not of sort `{sort}` (parameter `{param}`)",
                at(*step)
            ),
            Failure::NotApplicable {
                step, precondition, ..
            } => {
                format!("{}: precondition `{precondition}` does not hold", at(*step))
            }
            Failure::GoalNotReached { goal, .. } => {
                format!("the plan ends without reaching the goal: `{goal}` does not hold")
            }
        }
    }

    /// The failure as a diagnostic (`E0808`, `E0809`, `E0810`) at the step's
    /// span (`spans[i]` is where step `i` was written), or at `whole` (the
    /// plan file) when the step has none; `texts` as for [`Failure::message`].
    pub fn diagnostic(&self, texts: &[String], spans: &[Span], whole: Span) -> Diagnostic {
        let (code, step) = match self {
            Failure::UnknownAction { step }
            | Failure::Arity { step, .. }
            | Failure::UnknownObject { step, .. }
            | Failure::WrongSort { step, .. } => ("E0808", Some(*step)),
            Failure::NotApplicable { step, .. } => ("E0809", Some(*step)),
            Failure::GoalNotReached { .. } => ("E0810", None),
        };
        let span = step.and_then(|i| spans.get(i)).copied().unwrap_or(whole);
        let d = Diagnostic::error(code, span, self.message(texts));
        let (d, why) = match self {
            Failure::NotApplicable { why, .. } => (
                d.with_primary_label("not applicable in the state reached by the steps before it"),
                why,
            ),
            Failure::GoalNotReached { why, .. } => {
                (d.with_help("the plan is incomplete for this goal"), why)
            }
            _ => return d,
        };
        match why {
            Some(w) => d.with_label(w.at, w.text.clone()),
            None => d,
        }
    }

    /// The 0-based step the failure is at (none for a goal failure).
    pub fn step(&self) -> Option<usize> {
        match self {
            Failure::UnknownAction { step }
            | Failure::Arity { step, .. }
            | Failure::UnknownObject { step, .. }
            | Failure::WrongSort { step, .. }
            | Failure::NotApplicable { step, .. } => Some(*step),
            Failure::GoalNotReached { .. } => None,
        }
    }
}

/// Writes a ground term as faber source (`on(a, b)`).
pub fn show(d: &Domain, t: &Term) -> String {
    match t {
        Term::Var(i) => format!("_{i}"),
        Term::Atom(a) => d.name(*a).to_string(),
        Term::Int(i) => i.to_string(),
        Term::Float(f) => f.to_string(),
        Term::Str(s) => format!("{s:?}"),
        Term::Compound(f, args) => {
            let a: Vec<String> = args.iter().map(|x| show(d, x)).collect();
            format!("{}({})", d.name(*f), a.join(", "))
        }
    }
}

fn show_lit(d: &Domain, l: &Literal) -> String {
    if l.positive {
        show(d, &l.atom)
    } else {
        format!("not {}", show(d, &l.atom))
    }
}

fn subst(t: &Term, args: &[Symbol]) -> Term {
    match t {
        Term::Var(i) => args
            .get(*i as usize)
            .map_or(Term::Var(*i), |s| Term::Atom(*s)),
        Term::Compound(f, a) => Term::Compound(*f, a.iter().map(|x| subst(x, args)).collect()),
        other => other.clone(),
    }
}

fn holds(d: &Domain, state: &HashSet<String>, l: &Literal) -> bool {
    let v = match &l.atom {
        Term::Compound(f, a) if a.len() == 2 && d.name(*f) == "=" => a[0] == a[1],
        atom => state.contains(&show(d, atom)),
    };
    v == l.positive
}

/// The initial state of a problem as a set of ground atoms (written as by
/// [`show`]): the problem's `init` and ground facts among the clauses, then
/// what the rules of derived predicates derive from them.
pub fn initial_state(d: &Domain, p: &Problem) -> HashSet<String> {
    let rules = Rules::new(d);
    let mut s: HashSet<String> = p.init.iter().map(|t| show(d, t)).collect();
    for c in &d.clauses {
        if c.is_fact() {
            s.insert(show(d, &c.head));
        }
    }
    rules.derive(d, &objects(d, p), &mut s);
    s
}

/// Objects of the problem with their sorts (enum values included).
fn objects(d: &Domain, p: &Problem) -> Vec<(Symbol, SortId)> {
    let mut out: Vec<(Symbol, SortId)> = if p.objects.is_empty() {
        d.objects.iter().map(|o| (o.name, o.sort)).collect()
    } else {
        p.objects
            .iter()
            .filter_map(|id| d.objects.get(id.0 as usize))
            .map(|o| (o.name, o.sort))
            .collect()
    };
    for (i, s) in d.sorts.iter().enumerate() {
        for v in s.values.iter().flatten() {
            out.push((*v, SortId(i as u32)));
        }
    }
    out
}

/// A plan file's steps as typed steps: each action found by name and
/// number of objects, each object by name among the problem's. The first
/// step naming an unknown action or object, or giving an action the wrong
/// number of objects, is the failure (sorts are the validator's to check).
pub fn resolve(d: &Domain, p: &Problem, written: &[Written]) -> Result<Vec<Step>, Failure> {
    let objs = objects(d, p);
    let mut out = Vec::with_capacity(written.len());
    for (i, st) in written.iter().enumerate() {
        let named = |a: &&faber_compiler::ir::ActionSchema| d.name(a.name) == st.action;
        let Some(schema) = d
            .actions
            .iter()
            .position(|a| named(&a) && a.params.len() == st.args.len())
        else {
            return Err(match d.actions.iter().find(named) {
                Some(a) => Failure::Arity {
                    step: i,
                    expected: a.params.len(),
                },
                None => Failure::UnknownAction { step: i },
            });
        };
        let mut args = Vec::with_capacity(st.args.len());
        for arg in &st.args {
            let Some(&(sym, _)) = objs.iter().find(|(s, _)| d.name(*s) == arg) else {
                return Err(Failure::UnknownObject {
                    step: i,
                    object: arg.clone(),
                });
            };
            args.push(sym);
        }
        out.push(Step { schema, args });
    }
    Ok(out)
}

/// Replays a plan; `Ok` with the final state when it is valid.
pub fn validate(d: &Domain, p: &Problem, steps: &[Step]) -> Result<HashSet<String>, Failure> {
    let objs = objects(d, p);
    let rules = Rules::new(d);
    let mut state = initial_state(d, p);
    for (i, st) in steps.iter().enumerate() {
        let Some(a) = d.actions.get(st.schema) else {
            return Err(Failure::UnknownAction { step: i });
        };
        if a.params.len() != st.args.len() {
            return Err(Failure::Arity {
                step: i,
                expected: a.params.len(),
            });
        }
        for (&sym, param) in st.args.iter().zip(&a.params) {
            let Some(&(_, sort)) = objs.iter().find(|(s, _)| *s == sym) else {
                return Err(Failure::UnknownObject {
                    step: i,
                    object: d.name(sym).to_string(),
                });
            };
            if !d.is_subsort(sort, param.sort) {
                return Err(Failure::WrongSort {
                    step: i,
                    object: d.name(sym).to_string(),
                    param: d.name(param.name).to_string(),
                    sort: d.name(d.sort(param.sort).name).to_string(),
                });
            }
        }
        let args = &st.args;
        for l in &a.pre {
            let g = Literal {
                positive: l.positive,
                atom: subst(&l.atom, args),
            };
            if !holds(d, &state, &g) {
                return Err(Failure::NotApplicable {
                    step: i,
                    precondition: show_lit(d, &g),
                    why: None,
                });
            }
        }
        let mut adds: Vec<String> = a.add.iter().map(|t| show(d, &subst(t, args))).collect();
        let mut dels: Vec<String> = a.del.iter().map(|t| show(d, &subst(t, args))).collect();
        for e in d.cond_effects.iter().filter(|e| e.action == st.schema) {
            fired(d, &objs, &state, e, args, &mut adds, &mut dels);
        }
        for f in &dels {
            state.remove(f);
        }
        state.extend(adds);
        rules.derive(d, &objs, &mut state);
    }
    for l in &p.goal {
        if !holds(d, &state, l) {
            return Err(Failure::GoalNotReached {
                goal: show_lit(d, l),
                why: None,
            });
        }
    }
    Ok(state)
}

/// The effects of conditional effect `e` of a step with objects `args`,
/// for every binding of its own variables to objects of their sorts whose
/// condition holds in `state` (the state before the step).
fn fired(
    d: &Domain,
    objs: &[(Symbol, SortId)],
    state: &HashSet<String>,
    e: &faber_compiler::ir::CondEffect,
    args: &[Symbol],
    adds: &mut Vec<String>,
    dels: &mut Vec<String>,
) {
    let mut binding = args.to_vec();
    let mut k = vec![0usize; e.vars.len()];
    let choices: Vec<Vec<Symbol>> = e
        .vars
        .iter()
        .map(|v| {
            objs.iter()
                .filter(|(_, s)| d.is_subsort(*s, v.sort))
                .map(|(o, _)| *o)
                .collect()
        })
        .collect();
    if choices.iter().any(Vec::is_empty) {
        return;
    }
    loop {
        binding.truncate(args.len());
        binding.extend(k.iter().zip(&choices).map(|(&i, c)| c[i]));
        let on = e.cond.iter().all(|l| {
            let g = Literal {
                positive: l.positive,
                atom: subst(&l.atom, &binding),
            };
            holds(d, state, &g)
        });
        if on {
            adds.extend(e.add.iter().map(|t| show(d, &subst(t, &binding))));
            dels.extend(e.del.iter().map(|t| show(d, &subst(t, &binding))));
        }
        // The next binding, the last variable fastest.
        let mut j = k.len();
        loop {
            if j == 0 {
                return;
            }
            j -= 1;
            k[j] += 1;
            if k[j] < choices[j].len() {
                break;
            }
            k[j] = 0;
        }
    }
}

/// The rules of the derived predicates (declared derived, with clauses),
/// each clause's body as alternatives of conjunctions, with the stratum of
/// its head.
struct Rules<'d> {
    /// The derived predicates, as `name/arity`.
    heads: HashSet<(String, usize)>,
    /// (stratum, head, one conjunction of the body).
    rules: Vec<(u32, &'d Term, Vec<Literal>)>,
}

/// The name and arity of an atom.
fn pred_of(d: &Domain, t: &Term) -> Option<(String, usize)> {
    match t {
        Term::Atom(a) => Some((d.name(*a).to_string(), 0)),
        Term::Compound(f, a) => Some((d.name(*f).to_string(), a.len())),
        _ => None,
    }
}

/// A body as alternatives of conjunctions of literals (`,`, `;`, `not`,
/// `\+`, `\=` as a negated `=`); `None` for what has no such form.
/// The alternatives of a clause body: the product of its goals'.
fn alternatives_body(d: &Domain, goals: &[Term]) -> Option<Vec<Vec<Literal>>> {
    let mut out = vec![vec![]];
    for g in goals {
        let b = alternatives(d, g)?;
        out = out
            .iter()
            .flat_map(|x: &Vec<Literal>| {
                b.iter().map(move |y| x.iter().chain(y).cloned().collect())
            })
            .collect();
    }
    Some(out)
}

fn alternatives(d: &Domain, t: &Term) -> Option<Vec<Vec<Literal>>> {
    let lit = |positive: bool, atom: &Term| Literal {
        positive,
        atom: atom.clone(),
    };
    let (name, n) = pred_of(d, t)?;
    let args: &[Term] = match t {
        Term::Compound(_, a) => a,
        _ => &[],
    };
    Some(match (name.as_str(), n) {
        ("true", 0) => vec![vec![]],
        (",", 2) => {
            let (a, b) = (alternatives(d, &args[0])?, alternatives(d, &args[1])?);
            a.iter()
                .flat_map(|x| b.iter().map(move |y| x.iter().chain(y).cloned().collect()))
                .collect()
        }
        (";", 2) => {
            let mut a = alternatives(d, &args[0])?;
            a.extend(alternatives(d, &args[1])?);
            a
        }
        ("\\+" | "not", 1) => vec![vec![lit(false, &args[0])]],
        ("\\=", 2) => {
            let Term::Compound(_, a) = t else { return None };
            let eq = d.symbols.get("=")?;
            vec![vec![lit(false, &Term::Compound(eq, a.clone()))]]
        }
        _ => vec![vec![lit(true, t)]],
    })
}

impl<'d> Rules<'d> {
    fn new(d: &'d Domain) -> Rules<'d> {
        let derived: HashSet<(String, usize)> = d
            .predicates
            .iter()
            .filter(|p| p.kind == faber_compiler::ir::PredKind::Derived)
            .map(|p| (d.name(p.name).to_string(), p.args.len()))
            .collect();
        let mut heads = HashSet::new();
        let mut rules = Vec::new();
        for c in &d.clauses {
            let Some(h) = pred_of(d, &c.head).filter(|h| derived.contains(h)) else {
                continue;
            };
            heads.insert(h);
            for mut body in alternatives_body(d, &c.body).unwrap_or_default() {
                body.sort_by_key(|l| !l.positive || matches!(&l.atom, Term::Compound(f, a) if a.len() == 2 && d.name(*f) == "="));
                rules.push((0, &c.head, body));
            }
        }
        let mut r = Rules { heads, rules };
        r.stratify(d);
        r
    }

    /// Strata by iteration to a fixpoint: a head's stratum is at least
    /// each positive derived condition's, above each negative one's
    /// (bounded, so that rules with no stratification still end).
    fn stratify(&mut self, d: &Domain) {
        let mut level: HashMap<(String, usize), u32> = HashMap::new();
        let bound = self.rules.len() as u32 + 1;
        let mut changed = true;
        while changed {
            changed = false;
            for (_, head, body) in &self.rules {
                let Some(h) = pred_of(d, head) else { continue };
                let need = body
                    .iter()
                    .filter_map(|l| {
                        let p = pred_of(d, &l.atom).filter(|p| self.heads.contains(p))?;
                        Some(level.get(&p).copied().unwrap_or(0) + u32::from(!l.positive))
                    })
                    .max()
                    .unwrap_or(0)
                    .min(bound);
                if need > level.get(&h).copied().unwrap_or(0) {
                    level.insert(h, need);
                    changed = true;
                }
            }
        }
        for (stratum, head, _) in &mut self.rules {
            *stratum = pred_of(d, head)
                .and_then(|h| level.get(&h).copied())
                .unwrap_or(0);
        }
    }

    /// Replaces the derived atoms of a state by what the rules derive from
    /// the rest, stratum by stratum; a variable ranges over the objects of
    /// the sort of the position where it is first met.
    fn derive(&self, d: &Domain, objects: &[(Symbol, SortId)], state: &mut HashSet<String>) {
        if self.rules.is_empty() {
            return;
        }
        state.retain(|a| !self.heads.contains(&shown_pred(a)));
        let top = self.rules.iter().map(|r| r.0).max().unwrap_or(0);
        for stratum in 0..=top {
            loop {
                let mut new = Vec::new();
                for (_, head, body) in self.rules.iter().filter(|r| r.0 == stratum) {
                    let mut binding = HashMap::new();
                    solve(d, state, objects, body, head, &mut binding, &mut |b| {
                        new.push(show(d, &bind(head, b)));
                    });
                }
                let before = state.len();
                state.extend(new);
                if state.len() == before {
                    break;
                }
            }
        }
    }
}

/// A term with the variables of `b` replaced by their objects.
fn bind(t: &Term, b: &HashMap<u32, Term>) -> Term {
    match t {
        Term::Var(i) => b.get(i).cloned().unwrap_or(Term::Var(*i)),
        Term::Compound(f, a) => Term::Compound(*f, a.iter().map(|x| bind(x, b)).collect()),
        other => other.clone(),
    }
}

/// The first variable of a term that `b` leaves unbound.
fn unbound(t: &Term, b: &HashMap<u32, Term>) -> Option<u32> {
    match t {
        Term::Var(i) if !b.contains_key(i) => Some(*i),
        Term::Compound(_, a) => a.iter().find_map(|x| unbound(x, b)),
        _ => None,
    }
}

/// The predicate of an atom as [`show`] writes it: `on(a, b)` is `on/2`.
fn shown_pred(a: &str) -> (String, usize) {
    match a.split_once('(') {
        None => (a.to_string(), 0),
        Some((name, args)) => (name.to_string(), args.matches(", ").count() + 1),
    }
}

/// The declared sort of the position of variable `v` in atom `t`.
fn position_sort(d: &Domain, t: &Term, v: u32) -> Option<SortId> {
    let Term::Compound(f, args) = t else {
        return None;
    };
    let k = args
        .iter()
        .position(|a| matches!(a, Term::Var(i) if *i == v))?;
    let p = d.predicate(d.name(*f), args.len())?;
    d.pred(p).args.get(k).copied()
}

/// Binds variable `v` of atom `t` to each object of its position's sort
/// in turn (each object when the position has no declared sort).
fn each_object(
    d: &Domain,
    objects: &[(Symbol, SortId)],
    t: &Term,
    v: u32,
    b: &mut HashMap<u32, Term>,
    mut then: impl FnMut(&mut HashMap<u32, Term>),
) {
    let sort = position_sort(d, t, v);
    for &(o, s) in objects {
        if sort.is_none_or(|want| d.is_subsort(s, want)) {
            b.insert(v, Term::Atom(o));
            then(b);
        }
    }
    b.remove(&v);
}

/// Calls `found` with every binding that makes all of `body` hold in
/// `state` and grounds `head`: a literal with an unbound variable binds it
/// to each object in turn (naive, and enough for the states of a plan), a
/// ground one is looked up as [`holds`] does.
fn solve(
    d: &Domain,
    state: &HashSet<String>,
    objects: &[(Symbol, SortId)],
    body: &[Literal],
    head: &Term,
    b: &mut HashMap<u32, Term>,
    found: &mut dyn FnMut(&HashMap<u32, Term>),
) {
    let Some((first, rest)) = body.split_first() else {
        match unbound(head, b) {
            Some(v) => each_object(d, objects, head, v, b, |b| {
                solve(d, state, objects, body, head, b, found)
            }),
            None => found(b),
        }
        return;
    };
    if let Some(v) = unbound(&first.atom, b) {
        each_object(d, objects, &first.atom, v, b, |b| {
            solve(d, state, objects, body, head, b, found)
        });
        return;
    }
    let g = Literal {
        positive: first.positive,
        atom: bind(&first.atom, b),
    };
    if holds(d, state, &g) {
        solve(d, state, objects, rest, head, b, found);
    }
}
