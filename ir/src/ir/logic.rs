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

/// A Horn clause `head :- body`; a fact has the body `true`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Clause {
    /// An atom or compound.
    pub head: Term,
    /// A goal term (control constructs as compounds).
    pub body: Term,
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
        let m = self.head.max_var().max(self.body.max_var());
        self.var_names.len().max(m.map_or(0, |m| m as usize + 1))
    }
}

/// A possibly negated atom.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Literal {
    /// False for `not p(…)`.
    pub positive: bool,
    /// The atom (`=`/2 for equality).
    pub atom: Term,
}
