//! The PDDL fragment faber reads, as plain values with spans.
//!
//! Names are already lowercased and mangled into legal faber atoms
//! (see [`super::mangle`]); each [`Name`] keeps the text as written in the
//! PDDL file too, so that export and messages can show it.

pub use super::cond::Cond;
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
    /// Conditional and universal effects (`when`, `forall`), in order.
    pub cond_effects: Vec<CondEffect>,
    /// The action as written, before normalisation (for a validator that
    /// gives ADL its meaning directly).
    pub written: WrittenAction,
    /// The whole action.
    pub span: Span,
}

/// An action's conditions and effects as written: ADL conditions whole.
/// `Arg::Param(i)` is `vars[i]` everywhere (the parameters first).
#[derive(Debug, Clone, PartialEq, Default)]
pub struct WrittenAction {
    /// Every variable: parameters, then quantified ones, in reading order.
    pub vars: Vec<Typed>,
    /// The precondition.
    pub pre: Option<Cond>,
    /// The conditional and universal effects (the unconditional ones are
    /// [`Action::add`] and [`Action::del`]).
    pub effects: Vec<WrittenEffect>,
}

/// A conditional or universal effect as written.
#[derive(Debug, Clone, PartialEq)]
pub struct WrittenEffect {
    /// The variables the enclosing `forall`s bind (indices into `vars`).
    pub vars: Vec<usize>,
    /// The `when` condition, if any.
    pub cond: Option<Cond>,
    /// Atoms made true.
    pub add: Vec<Atom>,
    /// Atoms made false.
    pub del: Vec<Atom>,
}

/// A `(:derived …)` form as written.
#[derive(Debug, Clone, PartialEq)]
pub struct WrittenRule {
    /// The derived predicate.
    pub head: Name,
    /// Its head variables, then the body's quantified ones.
    pub vars: Vec<Typed>,
    /// How many of `vars` are the head's.
    pub arity: usize,
    /// The body.
    pub body: Cond,
}

/// One conditional effect, `(forall (?y …) (when CONDITION EFFECTS))`; a
/// universal effect without `when` has no condition, and a `when` outside
/// any `forall` no variables. In its atoms `Arg::Param(i)` is the action's
/// parameter `i` below the parameter count, and `vars[i - count]` above.
/// The condition is evaluated in the state before the action, as
/// Fast Downward's translator keeps it: a conjunction of literals (a
/// condition beyond that is the atom of a helper derived predicate).
#[derive(Debug, Clone, PartialEq)]
pub struct CondEffect {
    /// The variables the enclosing `forall`s bind, typed.
    pub vars: Vec<Typed>,
    /// The condition's literals (`(and)` when empty).
    pub cond: Vec<Lit>,
    /// Atoms made true when the condition holds.
    pub add: Vec<Atom>,
    /// Atoms made false when the condition holds.
    pub del: Vec<Atom>,
    /// The `when` (or `forall`) form.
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
    /// The `(:derived …)` forms as written (no helpers).
    pub written_rules: Vec<WrittenRule>,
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
    /// The goal as written, with the variables its quantifiers bind.
    pub written_goal: Option<(Cond, Vec<Typed>)>,
    /// The whole `(define …)`.
    pub span: Span,
}

impl Action {
    /// Every atom an effect of the action adds or deletes, conditional
    /// effects' included.
    pub fn effect_atoms(&self) -> impl Iterator<Item = &Atom> {
        self.add.iter().chain(&self.del).chain(
            self.cond_effects
                .iter()
                .flat_map(|e| e.add.iter().chain(&e.del)),
        )
    }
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
