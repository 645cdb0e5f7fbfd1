//! The compiled [`Domain`]: its tables of sorts, predicates and objects, and
//! the lookups over them.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// Bumped whenever the serialised shape of [`Domain`] changes (4: clause
/// bodies are lists of goals; the table of source files; 5: chains of
/// binary compounds written flat, `Left` and `Right`, see [`Term`]).
pub const FORMAT_VERSION: u32 = 5;

/// A compiled domain.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Domain {
    /// Always [`FORMAT_VERSION`] when written by this compiler.
    pub format_version: u32,
    /// The root module's name.
    pub name: String,
    /// The source files' names (paths as given, `std::…` for the standard
    /// library), indexed by [`crate::span::FileId`]: what the `file` of
    /// every span in the domain refers to. Empty for a domain built without
    /// sources.
    #[serde(default)]
    pub files: Vec<String>,
    /// All names.
    pub symbols: Interner,
    /// The sort lattice (built-in sorts first).
    pub sorts: Vec<SortDef>,
    /// Every declared predicate, built-ins excluded.
    pub predicates: Vec<PredicateDef>,
    /// Every named constant with its sort (enum values excluded).
    pub objects: Vec<ObjectDef>,
    /// Derived clauses and facts, in source order, then the structural facts
    /// derived from tool definitions.
    pub clauses: Vec<Clause>,
    /// The numeric definitions of spatial predicates.
    pub spatial: Vec<SpatialDef>,
    /// Tool geometries with their derived structural facts.
    pub tools: Vec<ToolDef>,
    /// Behaviours of the sequencing layer that actions may call.
    pub behaviours: Vec<BehaviourDef>,
    /// STRIPS action schemas.
    pub actions: Vec<ActionSchema>,
    /// Conditional effects of actions (from PDDL `when` and `forall`
    /// effects; faber source has none), in action order.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub cond_effects: Vec<CondEffect>,
    /// Scenes.
    pub scenes: Vec<Scene>,
    /// Named primitive states.
    pub states: Vec<State>,
    /// Demonstrations.
    pub demos: Vec<Demo>,
    /// Learning tasks.
    pub learning: Vec<LearnTask>,
    /// Hypotheses (learned or written).
    pub hypotheses: Vec<Hypothesis>,
    /// Labelled examples outside hypotheses (`examples concept { … }`).
    pub example_sets: Vec<ExampleSet>,
    /// Planning problems.
    pub problems: Vec<Problem>,
}

/// One sort.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct SortDef {
    /// Its name.
    pub name: Symbol,
    /// Direct supersorts.
    pub parents: Vec<SortId>,
    /// For an enumerated sort, its values in order.
    pub values: Option<Vec<Symbol>>,
    /// True for `number`, `integer`, `atom`, `any`, … (not declared in source).
    pub builtin: bool,
    /// Where it was declared (none for built-ins).
    pub span: Option<Span>,
}

/// What kind of predicate.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum PredKind {
    /// A static fact about objects, derived from tool definitions or written as facts.
    Structural,
    /// True of a primitive state, defined by linear constraints.
    Spatial,
    /// Changed by actions' add and delete effects (a STRIPS fluent).
    Fluent,
    /// Defined by Horn clauses, never changed by an action: in planning, a
    /// derived predicate (PDDL's axioms), evaluated in every state.
    Derived,
}

/// One predicate declaration.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct PredicateDef {
    /// Name.
    pub name: Symbol,
    /// Kind.
    pub kind: PredKind,
    /// Argument sorts.
    pub args: Vec<SortId>,
    /// Argument names where given.
    pub arg_names: Vec<Option<Symbol>>,
    /// Declaration site.
    pub span: Option<Span>,
}

/// A named constant.
#[derive(Debug, Clone, Serialize, Deserialize)]
pub struct ObjectDef {
    /// The atom that names it.
    pub name: Symbol,
    /// Its sort.
    pub sort: SortId,
    /// Declaration site.
    pub span: Option<Span>,
}

impl Domain {
    /// The name of a symbol.
    pub fn name(&self, s: Symbol) -> &str {
        self.symbols.name(s)
    }

    /// The sort with this name.
    pub fn sort_named(&self, name: &str) -> Option<SortId> {
        let s = self.symbols.get(name)?;
        self.sorts
            .iter()
            .position(|d| d.name == s)
            .map(|i| SortId(i as u32))
    }

    /// The predicate with this name and arity.
    pub fn predicate(&self, name: &str, arity: usize) -> Option<PredId> {
        let s = self.symbols.get(name)?;
        self.predicates
            .iter()
            .position(|p| p.name == s && p.args.len() == arity)
            .map(|i| PredId(i as u32))
    }

    /// The definition behind an id.
    pub fn pred(&self, id: PredId) -> &PredicateDef {
        &self.predicates[id.0 as usize]
    }

    /// The sort behind an id.
    pub fn sort(&self, id: SortId) -> &SortDef {
        &self.sorts[id.0 as usize]
    }

    /// True when `sub` is `sup` or lies below it in the lattice.
    pub fn is_subsort(&self, sub: SortId, sup: SortId) -> bool {
        let mut stack = vec![sub];
        let mut seen = vec![false; self.sorts.len()];
        while let Some(s) = stack.pop() {
            if s == sup {
                return true;
            }
            let i = s.0 as usize;
            if i < seen.len() && !seen[i] {
                seen[i] = true;
                stack.extend(self.sorts[i].parents.iter().copied());
            }
        }
        false
    }

    /// The subsort relation as a table: `m[sub][sup]` is
    /// [`is_subsort`](Domain::is_subsort)`(sub, sup)`, computed once for
    /// passes that ask it many times (the checker, grounding).
    pub fn subsort_matrix(&self) -> Vec<Vec<bool>> {
        let n = self.sorts.len();
        (0..n)
            .map(|a| {
                (0..n)
                    .map(|b| self.is_subsort(SortId(a as u32), SortId(b as u32)))
                    .collect()
            })
            .collect()
    }

    /// The object with this name.
    pub fn object(&self, name: &str) -> Option<&ObjectDef> {
        let s = self.symbols.get(name)?;
        self.objects.iter().find(|o| o.name == s)
    }

    /// Serialises to compact JSON (one line; its size grows linearly with
    /// the domain).
    pub fn to_json(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string(self)
    }

    /// Serialises to indented JSON, for reading by eye.
    pub fn to_json_pretty(&self) -> Result<String, serde_json::Error> {
        serde_json::to_string_pretty(self)
    }

    /// Reads JSON written by [`Domain::to_json`], checking the format version.
    /// Terms nested at any depth are read (serde_json's recursion limit is
    /// off; the stack grows on the heap instead of overflowing).
    pub fn from_json(text: &str) -> Result<Domain, String> {
        use serde::Deserialize;
        let bad = |e: serde_json::Error| format!("invalid IR: {e}");
        let mut de = serde_json::Deserializer::from_str(text);
        de.disable_recursion_limit();
        let d = Domain::deserialize(serde_stacker::Deserializer::new(&mut de)).map_err(bad)?;
        de.end().map_err(bad)?;
        if d.format_version != FORMAT_VERSION {
            return Err(format!(
                "IR format version {} is not {FORMAT_VERSION}, the version this faber reads",
                d.format_version
            ));
        }
        Ok(d)
    }
}
