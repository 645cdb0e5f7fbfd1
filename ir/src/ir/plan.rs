//! Action schemas, behaviours and planning problems.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// A declared behaviour of the sequencing layer.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct BehaviourDef {
    /// Name.
    pub name: Symbol,
    /// Parameter sorts (`pose` for a solved target).
    pub params: Vec<SortId>,
    /// Declaration site.
    pub span: Option<Span>,
}

/// An argument of a behaviour call.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum BehaviourArg {
    /// A parameter or constant.
    Term(Term),
    /// `solve p(…)`: the numeric target that makes the literal true.
    Solve(Term),
}

/// `does: b(args)`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct BehaviourCall {
    /// The behaviour.
    pub behaviour: Symbol,
    /// Its arguments.
    pub args: Vec<BehaviourArg>,
}

/// A typed parameter.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Param {
    /// Name as written (without `?` for PDDL imports).
    pub name: Symbol,
    /// Sort.
    pub sort: SortId,
}

/// A STRIPS action schema; in its terms, `Var(i)` is parameter `i`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ActionSchema {
    /// Name.
    pub name: Symbol,
    /// Parameters.
    pub params: Vec<Param>,
    /// Preconditions.
    pub pre: Vec<Literal>,
    /// Add effects.
    pub add: Vec<Term>,
    /// Delete effects.
    pub del: Vec<Term>,
    /// Behaviours run when executed.
    pub does: Vec<BehaviourCall>,
    /// Definition site.
    pub span: Option<Span>,
}

/// A conditional effect of an action (PDDL's `when`, under `forall`s):
/// when every literal of `cond` holds in the state the action is taken in,
/// `add` becomes true and `del` false with the action's own effects. In
/// its terms `Var(i)` is the action's parameter `i` below the parameter
/// count `n`, and `vars[i - n]` above (a `forall` variable).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CondEffect {
    /// Index of the action in [`Domain::actions`].
    pub action: usize,
    /// The variables the effect quantifies over, each over its sort.
    pub vars: Vec<Param>,
    /// The condition (a conjunction; empty for a universal effect).
    pub cond: Vec<Literal>,
    /// Atoms it makes true.
    pub add: Vec<Term>,
    /// Atoms it makes false.
    pub del: Vec<Term>,
    /// Definition site.
    pub span: Option<Span>,
}

/// A planning problem.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Problem {
    /// Name.
    pub name: Symbol,
    /// The objects it is about: problem-local ones and the domain's.
    pub objects: Vec<ObjectId>,
    /// Ground atoms true initially.
    pub init: Vec<Term>,
    /// A conjunction of ground literals. A goal written with variables
    /// (`goal: out(C) where C: cube, in_tube(C, tube);`) is resolved by the
    /// compiler against the initial state, so the planner never sees one.
    pub goal: Vec<Literal>,
    /// The scene it runs in (`problem p in s`), if it names one.
    #[serde(default)]
    pub scene: Option<Symbol>,
    /// Definition site.
    pub span: Option<Span>,
}

/// One step of a plan: an action schema (its index in the domain) with the
/// objects bound to its parameters. What the planner returns, what the
/// validator replays and what the executive runs; it lives here, beside
/// the actions, so that the world and the simulator speak of plans without
/// linking the planner (`faber_plan` re-exports it).
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Step {
    /// Index of the action schema in [`Domain::actions`](crate::ir::Domain::actions).
    pub schema: usize,
    /// The objects bound to the schema's parameters.
    pub args: Vec<Symbol>,
}

impl Step {
    /// The step in PDDL plan format with the domain's names, `(pick_up
    /// hook_n3)`; a schema index the domain does not have shows as `?`.
    /// (`faber_plan::step::pddl_text` writes it in a PDDL input's spelling.)
    pub fn text(&self, d: &crate::ir::Domain) -> String {
        let action = d.actions.get(self.schema).map_or("?", |a| d.name(a.name));
        step_text(action, self.args.iter().map(|&s| d.name(s)))
    }
}

/// A step in PDDL plan format: `(action obj …)`.
pub fn step_text<'a>(action: &str, args: impl IntoIterator<Item = &'a str>) -> String {
    let mut s = format!("({action}");
    for a in args {
        s.push(' ');
        s.push_str(a);
    }
    s.push(')');
    s
}
