//! Terms, clauses and literals, in Prolog's conventions.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// A Prolog term.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum Term {
    /// A variable, numbered within its clause.
    Var(u32),
    /// An atom (including `[]`).
    Atom(Symbol),
    /// An integer.
    Int(i64),
    /// A float.
    Float(f64),
    /// A string (`"..."`).
    Str(String),
    /// `f(a1, …, an)`, n ≥ 1.
    Compound(Symbol, Vec<Term>),
}

/// A Horn clause `head :- g1, …, gn`; a fact has no goals.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clause {
    /// An atom or compound.
    pub head: Term,
    /// The body's goals in order (control constructs within a goal as
    /// compounds): a flat list, so a body of any length nests no deeper
    /// than its goals. Empty for a fact.
    pub body: Vec<Term>,
    /// Source names of the variables, by number (`_` for anonymous ones).
    pub var_names: Vec<Symbol>,
    /// Where it came from (none for derived structural facts).
    pub span: Option<Span>,
}

impl Term {
    /// The functor and arity of an atom or compound: `p/0` for `p`, `f/n`
    /// for `f(a1, …, an)`; `None` for other terms.
    pub fn key(&self) -> Option<(Symbol, usize)> {
        match self {
            Term::Atom(n) => Some((*n, 0)),
            Term::Compound(n, args) => Some((*n, args.len())),
            _ => None,
        }
    }

    /// The highest variable number in the term, if it has a variable.
    pub fn max_var(&self) -> Option<u32> {
        match self {
            Term::Var(i) => Some(*i),
            Term::Compound(_, a) => a.iter().filter_map(Term::max_var).max(),
            _ => None,
        }
    }
}

impl Clause {
    /// How many variables the clause numbers: its names, or more where a
    /// variable past them occurs (machine-made clauses may name none).
    pub fn var_count(&self) -> usize {
        let m = self
            .head
            .max_var()
            .max(self.body.iter().filter_map(Term::max_var).max());
        self.var_names.len().max(m.map_or(0, |m| m as usize + 1))
    }
}

impl Clause {
    /// Whether the clause is a fact (no goals).
    pub fn is_fact(&self) -> bool {
        self.body.is_empty()
    }

    /// The body as one goal term: `true` for a fact, the goal itself for
    /// one goal, else `,`/2 nested to the right (`comma` and `true_` are
    /// the domain's symbols for `,` and `true`). Its depth grows with the
    /// number of goals: walk [`Clause::body`] where the body may be long.
    pub fn body_term(&self, comma: Symbol, true_: Symbol) -> Term {
        conjunction(&self.body, comma, true_)
    }
}

/// The conjunction of `goals` as one term (see [`Clause::body_term`]).
pub fn conjunction(goals: &[Term], comma: Symbol, true_: Symbol) -> Term {
    let mut it = goals.iter().rev();
    let Some(last) = it.next() else {
        return Term::Atom(true_);
    };
    it.fold(last.clone(), |acc, g| {
        Term::Compound(comma, vec![g.clone(), acc])
    })
}

/// The goals of a conjunction term, in order: the arguments of `,`/2
/// nested to the right (found without recursion); none for `true`.
pub fn goals_of(t: &Term, comma: Symbol, true_: Symbol) -> Vec<Term> {
    let mut goals = Vec::new();
    let mut t = t;
    while let Term::Compound(f, args) = t
        && *f == comma
        && args.len() == 2
    {
        goals.push(args[0].clone());
        t = &args[1];
    }
    if !(goals.is_empty() && *t == Term::Atom(true_)) {
        goals.push(t.clone());
    }
    goals
}

/// A possibly negated atom.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Literal {
    /// False for `not p(…)`.
    pub positive: bool,
    /// The atom (`=`/2 for equality).
    pub atom: Term,
}
