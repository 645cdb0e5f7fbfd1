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

/// A possibly negated atom.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Literal {
    /// False for `not p(…)`.
    pub positive: bool,
    /// The atom (`=`/2 for equality).
    pub atom: Term,
}
