//! The compiled domain: what the checker produces and the runtime consumes.
//!
//! Names are interned [`Symbol`]s; sorts, predicates and objects are indices
//! into tables of the [`Domain`]. Every table entry keeps the span it came
//! from (for runtime errors that point back at source). The whole value is
//! serialisable; [`FORMAT_VERSION`] changes whenever its shape does.
//!
//! Terms follow Prolog's conventions so that the engine can load them as is:
//! clause bodies are terms built from `','/2`, `';'/2`, `'->'/2`, `'\+'/1`
//! and `!`; lists are `'[|]'(H, T)` ending in the atom `[]` (SWI-Prolog 7's
//! list functor). Variables are numbered per clause (or per action schema,
//! where variable `i` is parameter `i`).

use crate::span::Span;
use serde::{Deserialize, Serialize};
use std::collections::HashMap;

/// Bumped whenever the serialised shape of [`Domain`] changes.
pub const FORMAT_VERSION: u32 = 1;

/// An interned name.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Symbol(pub u32);

/// A fast, non-cryptographic hash for the symbol table (FNV-1a over the
/// name's bytes): names come from source text, not from an adversary that a
/// hash-flooding defence would matter against.
#[derive(Default, Clone, Copy)]
pub struct NameHasher(u64);

impl std::hash::Hasher for NameHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        let mut h = if self.0 == 0 {
            0xcbf2_9ce4_8422_2325
        } else {
            self.0
        };
        for b in bytes {
            h ^= u64::from(*b);
            h = h.wrapping_mul(0x0100_0000_01b3);
        }
        self.0 = h;
    }
}

type NameMap = HashMap<String, Symbol, std::hash::BuildHasherDefault<NameHasher>>;

/// The symbol table: each distinct name once.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Interner {
    names: Vec<String>,
    #[serde(skip)]
    index: NameMap,
}

impl Interner {
    /// Interns a name.
    pub fn intern(&mut self, name: &str) -> Symbol {
        if self.index.is_empty() && !self.names.is_empty() {
            self.rebuild();
        }
        if let Some(&s) = self.index.get(name) {
            return s;
        }
        let s = Symbol(self.names.len() as u32);
        self.names.push(name.to_string());
        self.index.insert(name.to_string(), s);
        s
    }

    /// Looks a name up without interning it.
    pub fn get(&self, name: &str) -> Option<Symbol> {
        if self.index.is_empty() {
            return self
                .names
                .iter()
                .position(|n| n == name)
                .map(|i| Symbol(i as u32));
        }
        self.index.get(name).copied()
    }

    /// The name behind a symbol (`"?"` for a symbol from another table).
    pub fn name(&self, s: Symbol) -> &str {
        self.names.get(s.0 as usize).map_or("?", String::as_str)
    }

    /// Number of symbols.
    pub fn len(&self) -> usize {
        self.names.len()
    }

    /// True when empty.
    pub fn is_empty(&self) -> bool {
        self.names.is_empty()
    }

    /// Rebuilds the name index (it is not serialised).
    pub fn rebuild(&mut self) {
        self.index = self
            .names
            .iter()
            .enumerate()
            .map(|(i, n)| (n.clone(), Symbol(i as u32)))
            .collect();
    }
}

/// Index into [`Domain::sorts`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct SortId(pub u32);
/// Index into [`Domain::predicates`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct PredId(pub u32);
/// Index into [`Domain::objects`].
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ObjectId(pub u32);

/// A compiled domain.
#[derive(Debug, Clone, Default, Serialize, Deserialize)]
pub struct Domain {
    /// Always [`FORMAT_VERSION`] when written by this compiler.
    pub format_version: u32,
    /// The root module's name.
    pub name: String,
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
    /// Defined by Horn clauses.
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

/// An object attribute a spatial constraint may use.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Attr {
    /// Left edge.
    Xmin,
    /// Right edge.
    Xmax,
    /// Front edge (nearest the robot).
    Ymin,
    /// Back edge.
    Ymax,
    /// Centre in x.
    Xmid,
    /// Centre in y.
    Ymid,
    /// Size in x.
    Xsize,
    /// Size in y.
    Ysize,
}

/// `Σ coef·param.attr + constant`.
#[derive(Debug, Clone, PartialEq, Default, Serialize, Deserialize)]
pub struct LinExpr {
    /// `(coefficient, parameter index, attribute)` terms.
    pub terms: Vec<(f64, u32, Attr)>,
    /// The constant part.
    pub constant: f64,
}

/// The relation of a normalised constraint `expr REL 0`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Rel {
    /// `expr <= 0`.
    Le,
    /// `expr < 0`.
    Lt,
    /// `|expr| <= tolerance`.
    Eq,
}

/// One linear constraint, normalised to `expr REL 0`.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Constraint {
    /// Left side minus right side.
    pub expr: LinExpr,
    /// The relation to zero.
    pub rel: Rel,
    /// For [`Rel::Eq`]: the allowed deviation.
    pub tolerance: f64,
    /// The source constraint.
    pub span: Option<Span>,
}

/// The body of a spatial definition.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub enum SpatialBody {
    /// One conjunction of constraints.
    All(Vec<Constraint>),
    /// A conjunction per value of an enumerated parameter.
    Cases {
        /// The parameter matched on.
        param: u32,
        /// `(value, constraints)` for each value of its sort, in sort order.
        cases: Vec<(Symbol, Vec<Constraint>)>,
    },
}

/// The numeric meaning of a spatial predicate.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SpatialDef {
    /// The predicate it defines.
    pub pred: PredId,
    /// Parameter sorts (as in the declaration).
    pub params: Vec<SortId>,
    /// Default tolerance of `~=` in this definition.
    pub tolerance: f64,
    /// The constraints.
    pub body: SpatialBody,
}

/// A box part of a tool: length along its own axis, width, height (metres).
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Bar {
    /// Along the part's axis.
    pub length: f64,
    /// Across it, in the table plane.
    pub width: f64,
    /// Vertical.
    pub height: f64,
}

/// How a part hangs on another.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Attachment {
    /// Index of the part it is attached to.
    pub to: u32,
    /// Which end of that part (`front` or `back`).
    pub end: Symbol,
    /// Which side it points to (`left` or `right`).
    pub side: Symbol,
    /// The angle's class (`right_angle`, `acute`, `obtuse`).
    pub angle: Symbol,
    /// The angle in degrees, between the two parts' axes.
    pub degrees: f64,
}

/// One part of a tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Part {
    /// Its name inside the tool (`handle`, `hook`).
    pub name: Symbol,
    /// The object atom that names it in facts and states (`hook_a_handle`).
    pub object: Symbol,
    /// Its geometry.
    pub bar: Bar,
    /// None for the root part (the handle).
    pub attachment: Option<Attachment>,
}

/// A concrete tool.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ToolDef {
    /// The tool's object atom.
    pub name: Symbol,
    /// The family it was instantiated from, with its arguments.
    pub family: Option<(Symbol, Vec<f64>)>,
    /// Its parts; the first is the root.
    pub parts: Vec<Part>,
    /// The structural facts derived from it (also present in [`Domain::clauses`]).
    pub facts: Vec<Term>,
    /// Definition site.
    pub span: Option<Span>,
}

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

/// A possibly negated atom.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Literal {
    /// False for `not p(…)`.
    pub positive: bool,
    /// The atom (`=`/2 for equality).
    pub atom: Term,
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

/// Gaussian noise.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Noise {
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub std_dev: f64,
}

/// A camera looking down on a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Camera {
    /// Name.
    pub name: Symbol,
    /// Position (metres).
    pub position: [f64; 3],
    /// Image size in pixels.
    pub resolution: [u32; 2],
    /// Pixel noise.
    pub noise: Option<Noise>,
}

/// A shape for the simulator.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub enum Shape {
    /// A solid box of the object's size.
    Box,
    /// A tube along y, open at front and back, with this wall thickness.
    Tube {
        /// Wall thickness (metres).
        wall: f64,
    },
    /// The object's tool geometry.
    Tool,
}

/// An object placed in a scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Placement {
    /// The object.
    pub object: Symbol,
    /// Centre position (metres).
    pub position: [f64; 3],
    /// Size (none for tools, whose geometry is their definition).
    pub size: Option<[f64; 3]>,
    /// Rotation about the vertical axis (degrees).
    pub yaw: f64,
    /// Shape.
    pub shape: Shape,
    /// Mass (kg), where given.
    pub mass: Option<f64>,
}

/// A scene.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Scene {
    /// Name.
    pub name: Symbol,
    /// URDF path of the robot, as written (relative to the file it is written in).
    pub robot: Option<String>,
    /// The camera.
    pub camera: Option<Camera>,
    /// Objects.
    pub placements: Vec<Placement>,
    /// Definition site.
    pub span: Option<Span>,
}

/// The extent of one object in a primitive state: two corners in the table plane.
#[derive(Debug, Clone, Copy, PartialEq, Serialize, Deserialize)]
pub struct Extent {
    /// Left.
    pub xmin: f64,
    /// Front.
    pub ymin: f64,
    /// Right.
    pub xmax: f64,
    /// Back.
    pub ymax: f64,
}

/// A primitive state: object extents.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct State {
    /// Name (a fresh one for inline states).
    pub name: Symbol,
    /// `(object, extent)` in source order.
    pub extents: Vec<(Symbol, Extent)>,
}

/// A teacher's demonstration.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Demo {
    /// Name.
    pub name: Symbol,
    /// The scene it happened in.
    pub scene: Option<Symbol>,
    /// The ground action that was shown, e.g. `position_tool(hook_a, cube)`.
    pub action: Term,
    /// The primitive state observed when the action's effect held.
    pub state: State,
    /// Definition site.
    pub span: Option<Span>,
}

/// A medium to learn in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Medium {
    /// The simulator.
    Sim,
    /// The real robot (or, without one, a second simulated world).
    Real,
}

/// A learning task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnTask {
    /// The concept (a derived predicate).
    pub concept: PredId,
    /// The demonstration it starts from.
    pub demo: Symbol,
    /// Media in order.
    pub media: Vec<Medium>,
    /// Trial budget per medium.
    pub trials: u32,
    /// Consecutive successes that end a medium.
    pub consecutive: u32,
    /// Repeats of each simulated trial.
    pub repeats: u32,
    /// Camera noise.
    pub camera_noise: Option<Noise>,
    /// Actuator noise.
    pub actuator_noise: Option<Noise>,
    /// Random seed, where given.
    pub seed: Option<u64>,
    /// Definition site.
    pub span: Option<Span>,
}

/// The label of an example.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Label {
    /// The action had the predicted effect.
    Positive,
    /// It did not.
    Negative,
}

/// One labelled example behind a hypothesis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Example {
    /// Positive or negative.
    pub label: Label,
    /// Trial number.
    pub trial: u32,
    /// Where it was observed.
    pub medium: Medium,
    /// The ground concept atom, e.g. `tool_pose(hook_a_handle, cube)`.
    pub atom: Term,
    /// The primitive state it was observed in.
    pub state: State,
}

/// A version-space hypothesis for one concept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hypothesis {
    /// The concept.
    pub concept: Symbol,
    /// Most general clause.
    pub hg: Clause,
    /// Most specific clause.
    pub hs: Clause,
    /// The examples behind them.
    pub examples: Vec<Example>,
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
    /// A conjunction of ground literals.
    pub goal: Vec<Literal>,
    /// Definition site.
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

    /// The object with this name.
    pub fn object(&self, name: &str) -> Option<&ObjectDef> {
        let s = self.symbols.get(name)?;
        self.objects.iter().find(|o| o.name == s)
    }

    /// Serialises to JSON.
    pub fn to_json(&self) -> String {
        serde_json::to_string_pretty(self).unwrap_or_else(|e| format!("{{\"error\": \"{e}\"}}"))
    }

    /// Reads JSON written by [`Domain::to_json`], checking the format version.
    pub fn from_json(text: &str) -> Result<Domain, String> {
        let mut d: Domain = serde_json::from_str(text).map_err(|e| format!("invalid IR: {e}"))?;
        d.symbols.rebuild();
        if d.format_version != FORMAT_VERSION {
            return Err(format!(
                "IR format version {} is not {FORMAT_VERSION}, the version this faber reads",
                d.format_version
            ));
        }
        Ok(d)
    }
}
