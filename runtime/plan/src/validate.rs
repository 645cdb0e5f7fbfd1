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
//! Plans are typed [`Step`]s. A plan file's steps name their action and
//! objects; [`resolve`] turns them into steps at the edge, naming the first
//! unknown action or object (or wrong number of objects) it meets.
//! Messages show steps as the caller writes them (a plan file's own text,
//! or [`crate::texts`] of a plan), one text per step.

use crate::step::Step;
use faber_compiler::diag::Diagnostic;
use faber_compiler::ir::{Domain, Literal, Problem, SortId, Symbol, Term};
use faber_compiler::pddl::plan::Step as Written;
use faber_compiler::span::Span;
use std::collections::HashSet;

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
    },
    /// The plan ends in a state where a goal literal is false.
    GoalNotReached {
        /// The ground goal literal.
        goal: String,
    },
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
            Failure::NotApplicable { step, precondition } => {
                format!("{}: precondition `{precondition}` does not hold", at(*step))
            }
            Failure::GoalNotReached { goal } => {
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
        match self {
            Failure::NotApplicable { .. } => {
                d.with_primary_label("not applicable in the state reached by the steps before it")
            }
            Failure::GoalNotReached { .. } => d.with_help("the plan is incomplete for this goal"),
            _ => d,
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

/// The initial state of a problem as a set of ground atoms (written as by [`show`]).
pub fn initial_state(d: &Domain, p: &Problem) -> HashSet<String> {
    let mut s: HashSet<String> = p.init.iter().map(|t| show(d, t)).collect();
    for c in &d.clauses {
        if matches!(&c.body, Term::Atom(a) if d.name(*a) == "true") {
            s.insert(show(d, &c.head));
        }
    }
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
                });
            }
        }
        let adds: Vec<String> = a.add.iter().map(|t| show(d, &subst(t, args))).collect();
        for t in &a.del {
            state.remove(&show(d, &subst(t, args)));
        }
        state.extend(adds);
    }
    for l in &p.goal {
        if !holds(d, &state, l) {
            return Err(Failure::GoalNotReached {
                goal: show_lit(d, l),
            });
        }
    }
    Ok(state)
}
