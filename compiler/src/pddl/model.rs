//! The PDDL fragment faber reads, as plain values with spans.
//!
//! Names are already lowercased and mangled into legal faber atoms
//! (see [`super::mangle`]); each [`Name`] keeps the text as written in the
//! PDDL file too, so that export and messages can show it.

use crate::span::Span;

/// A name with its original PDDL spelling and its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Name {
    /// The faber atom (`drive_truck`).
    pub name: String,
    /// As written, lowercased (`drive-truck`; variables keep their `?`).
    pub original: String,
    /// Where.
    pub span: Span,
}

/// `name - type` (the type is `object` where none is given).
#[derive(Debug, Clone, PartialEq)]
pub struct Typed {
    /// The name.
    pub name: Name,
    /// Its type.
    pub ty: Name,
}

/// An argument of an atom: a parameter or a constant.
#[derive(Debug, Clone, PartialEq)]
pub enum Arg {
    /// `?x`: the index of the action parameter.
    Param(usize, Span),
    /// A constant or problem object.
    Const(Name),
}

impl Arg {
    /// The argument's span.
    pub fn span(&self) -> Span {
        match self {
            Arg::Param(_, s) => *s,
            Arg::Const(n) => n.span,
        }
    }
}

/// `(p a1 … an)`; `=` for equality.
#[derive(Debug, Clone, PartialEq)]
pub struct Atom {
    /// The predicate (`=` for equality).
    pub pred: Name,
    /// Its arguments.
    pub args: Vec<Arg>,
    /// The whole atom.
    pub span: Span,
}

/// An atom or its negation.
#[derive(Debug, Clone, PartialEq)]
pub struct Lit {
    /// False for `(not …)`.
    pub positive: bool,
    /// The atom.
    pub atom: Atom,
    /// The whole literal.
    pub span: Span,
}

/// A predicate declaration.
#[derive(Debug, Clone, PartialEq)]
pub struct PredSig {
    /// Its name.
    pub name: Name,
    /// Its typed arguments.
    pub params: Vec<Typed>,
    /// True when no action adds or deletes it (a static predicate).
    pub is_static: bool,
    /// True when `(:derived …)` rules define it, or it is a helper the
    /// reader made for a quantified or disjunctive condition (an axiom).
    pub derived: bool,
}

/// One rule of a derived predicate, normalised as Fast Downward's
/// translator does: a conjunction of literals (no `or`, `exists` or
/// `forall` left). In its atoms `Arg::Param(i)` is `vars[i]`; the first
/// `arity` variables are the head's arguments, the others are local to the
/// body (what `exists` bound).
#[derive(Debug, Clone, PartialEq)]
pub struct Rule {
    /// The derived predicate it defines.
    pub head: Name,
    /// The head's arguments, then the body's own variables, typed.
    pub vars: Vec<Typed>,
    /// How many of `vars` are the head's arguments.
    pub arity: usize,
    /// The conjunction.
    pub body: Vec<Lit>,
    /// The `(:derived …)` form (or the condition a helper stands for).
    pub span: Span,
}

/// `(:action …)`
#[derive(Debug, Clone, PartialEq)]
pub struct Action {
    /// Its name.
    pub name: Name,
    /// Parameters (names mangled, without `?`).
    pub params: Vec<Typed>,
    /// Precondition literals.
    pub pre: Vec<Lit>,
    /// Add effects.
    pub add: Vec<Atom>,
    /// Delete effects.
    pub del: Vec<Atom>,
    /// The whole action.
    pub span: Span,
}

/// A PDDL domain.
#[derive(Debug, Clone, PartialEq)]
pub struct Domain {
    /// `(domain name)`
    pub name: Name,
    /// Requirement keywords as written (`:strips`).
    pub requirements: Vec<Name>,
    /// Types with their parent (`object` for top-level types), in order.
    pub types: Vec<Typed>,
    /// Constants.
    pub constants: Vec<Typed>,
    /// Predicates.
    pub predicates: Vec<PredSig>,
    /// Actions.
    pub actions: Vec<Action>,
    /// The rules of derived predicates, helpers' included, in order.
    pub rules: Vec<Rule>,
    /// Static predicates the reader added to type a body variable no atom
    /// types (`(type_t ?x)` holds of each object of type `t`), with the
    /// type; each problem's `:init` gets their atoms.
    pub type_guards: Vec<(Name, Name)>,
    /// The whole `(define …)`.
    pub span: Span,
}

/// A PDDL problem.
#[derive(Debug, Clone, PartialEq)]
pub struct Problem {
    /// `(problem name)`
    pub name: Name,
    /// `(:domain name)`
    pub domain: Name,
    /// Objects.
    pub objects: Vec<Typed>,
    /// Initial atoms (ground).
    pub init: Vec<Atom>,
    /// Goal literals (ground); a quantified or disjunctive goal is a
    /// helper derived predicate among `predicates`.
    pub goal: Vec<Lit>,
    /// Helper derived predicates the goal needed (0-ary for the goal
    /// itself, others for nested `forall`s).
    pub predicates: Vec<PredSig>,
    /// Their rules.
    pub rules: Vec<Rule>,
    /// The whole `(define …)`.
    pub span: Span,
}

impl Domain {
    /// The predicate with this (mangled) name.
    pub fn predicate(&self, name: &str) -> Option<&PredSig> {
        self.predicates.iter().find(|p| p.name.name == name)
    }

    /// True when `sub` is `sup` or a descendant of it.
    pub fn is_subtype(&self, sub: &str, sup: &str) -> bool {
        let mut cur = sub.to_string();
        for _ in 0..=self.types.len() {
            if cur == sup || sup == "object" {
                return true;
            }
            match self.types.iter().find(|t| t.name.name == cur) {
                Some(t) => cur = t.ty.name.clone(),
                None => return false,
            }
        }
        false
    }
}
