//! The untyped syntax tree of a faber file, with spans.
//!
//! This is what [`crate::syntax::parse`] returns and what [`crate::print`]
//! prints. It says nothing about whether names resolve or sorts agree: that
//! is [`crate::check`]'s job, which turns a resolved set of modules into an
//! [`crate::ir::Domain`]. Equality of trees ignores nothing; use
//! [`Module::without_spans`] to compare trees modulo positions.

use crate::span::{FileId, Span};

/// A name as written, with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Ident {
    /// The text.
    pub name: String,
    /// Where.
    pub span: Span,
}

/// A comment (`% …` or `/* … */`), kept for the printer.
#[derive(Debug, Clone, PartialEq)]
pub struct Comment {
    /// The text including its markers.
    pub text: String,
    /// Where.
    pub span: Span,
}

/// One parsed file.
#[derive(Debug, Clone, PartialEq)]
pub struct Module {
    /// The file it came from.
    pub file: FileId,
    /// Its items in order.
    pub items: Vec<Item>,
    /// Its comments in order.
    pub comments: Vec<Comment>,
}

/// A top-level item.
#[derive(Debug, Clone, PartialEq)]
pub enum Item {
    /// `module name;`
    Module(Ident),
    /// `use std::geometry;` or `use "file.fab";`
    Use(Use),
    /// `sort …;`
    Sort(SortDecl),
    /// `object a, b: block;`
    Object(ObjectDecl),
    /// `structural|spatial|derived p(…) …`
    Pred(PredDecl),
    /// A Horn clause or fact.
    Clause(Clause),
    /// `tool name { … }` or `tool name(params) { … }`
    Tool(ToolDecl),
    /// `tool name = family(args);`
    ToolInstance(ToolInstance),
    /// `behaviour name(params);`
    Behaviour(BehaviourDecl),
    /// `action name(params) { … }`
    Action(ActionDecl),
    /// `scene name { … }`
    Scene(SceneDecl),
    /// `state name { … }`
    State(StateDecl),
    /// `demo name { … }`
    Demo(DemoDecl),
    /// `learn concept from demo { … }`
    Learn(LearnDecl),
    /// `hypothesis concept { … }`
    Hypothesis(HypothesisDecl),
    /// `examples concept { … }`
    Examples(ExampleSetDecl),
    /// `problem name { … }`
    Problem(ProblemDecl),
}

impl Item {
    /// The span of the whole item.
    pub fn span(&self) -> Span {
        match self {
            Item::Module(i) => i.span,
            Item::Use(u) => u.span,
            Item::Sort(s) => s.span,
            Item::Object(o) => o.span,
            Item::Pred(p) => p.span,
            Item::Clause(c) => c.span,
            Item::Tool(t) => t.span,
            Item::ToolInstance(t) => t.span,
            Item::Behaviour(b) => b.span,
            Item::Action(a) => a.span,
            Item::Scene(s) => s.span,
            Item::State(s) => s.span,
            Item::Demo(d) => d.span,
            Item::Learn(l) => l.span,
            Item::Hypothesis(h) => h.span,
            Item::Examples(e) => e.span,
            Item::Problem(p) => p.span,
        }
    }
}

/// What a `use` names.
#[derive(Debug, Clone, PartialEq)]
pub enum UseTarget {
    /// `std::a::b`: the path segments after `std`.
    Std(Vec<Ident>),
    /// `"relative/path.fab"`.
    File(String),
}

/// `use …;`
#[derive(Debug, Clone, PartialEq)]
pub struct Use {
    /// What is loaded.
    pub target: UseTarget,
    /// `as m`: the module's world items are reached as `m::name` only.
    pub alias: Option<Ident>,
    /// `::{a, b}`: the world items imported by name (and no others).
    pub names: Option<Vec<Ident>>,
    /// The whole item.
    pub span: Span,
}

/// `sort a;`, `sort a <: b, c;`, `sort side = left | right;` or
/// `sort side <: face = left | right;`
#[derive(Debug, Clone, PartialEq)]
pub struct SortDecl {
    /// The sort's name.
    pub name: Ident,
    /// Supersorts.
    pub parents: Vec<Ident>,
    /// For an enumerated sort, its values.
    pub values: Option<Vec<Ident>>,
    /// The whole item.
    pub span: Span,
}

/// `object a, b: block;`
#[derive(Debug, Clone, PartialEq)]
pub struct ObjectDecl {
    /// The names declared.
    pub names: Vec<Ident>,
    /// Their sort.
    pub sort: Ident,
    /// The whole item.
    pub span: Span,
}

/// A typed parameter `name: sort` (the name is optional in predicate declarations).
#[derive(Debug, Clone, PartialEq)]
pub struct Param {
    /// Name, if given.
    pub name: Option<Ident>,
    /// Sort.
    pub sort: Ident,
}

/// Which kind of predicate a declaration introduces.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum PredKind {
    /// `structural`
    Structural,
    /// `spatial`
    Spatial,
    /// `fluent`: changed by actions
    Fluent,
    /// `derived`: defined by rules
    Derived,
}

/// `structural p(a: s, …);`, `fluent p(…);`, `derived p(…);` or `spatial p(…) [tolerance n] { … }`.
#[derive(Debug, Clone, PartialEq)]
pub struct PredDecl {
    /// Kind.
    pub kind: PredKind,
    /// Name.
    pub name: Ident,
    /// Arguments.
    pub params: Vec<Param>,
    /// `tolerance n` (spatial only).
    pub tolerance: Option<Number>,
    /// The constraints (spatial only; a spatial declaration without a body is an error).
    pub body: Option<SpatialBody>,
    /// The whole item.
    pub span: Span,
}

/// A number literal with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct Number {
    /// Its value.
    pub value: f64,
    /// Its text as written (for printing).
    pub text: String,
    /// Where.
    pub span: Span,
}

/// The body of a spatial definition.
#[derive(Debug, Clone, PartialEq)]
pub enum SpatialBody {
    /// `c1, c2, …;`
    All(Vec<Constraint>),
    /// `match s { left => …; right => …; }`
    Match {
        /// The parameter matched on.
        param: Ident,
        /// The cases in order.
        cases: Vec<Case>,
    },
}

/// `value => c1, c2;`
#[derive(Debug, Clone, PartialEq)]
pub struct Case {
    /// The enum value.
    pub value: Ident,
    /// Its constraints.
    pub constraints: Vec<Constraint>,
    /// The whole case.
    pub span: Span,
}

/// A comparison operator of a constraint.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CmpOp {
    /// `<=`
    Le,
    /// `<`
    Lt,
    /// `>=`
    Ge,
    /// `>`
    Gt,
    /// `=`
    Eq,
    /// `~=` (equal within the tolerance)
    Approx,
}

impl CmpOp {
    /// The operator's text.
    pub fn as_str(self) -> &'static str {
        match self {
            CmpOp::Le => "<=",
            CmpOp::Lt => "<",
            CmpOp::Ge => ">=",
            CmpOp::Gt => ">",
            CmpOp::Eq => "=",
            CmpOp::Approx => "~=",
        }
    }
}

/// `lhs op rhs`
#[derive(Debug, Clone, PartialEq)]
pub struct Constraint {
    /// Left side.
    pub lhs: Expr,
    /// Operator.
    pub op: CmpOp,
    /// Right side.
    pub rhs: Expr,
    /// The whole constraint.
    pub span: Span,
}

/// A binary arithmetic operator of an [`Expr`].
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BinOp {
    /// `+`
    Add,
    /// `-`
    Sub,
    /// `*`
    Mul,
    /// `/`
    Div,
}

impl BinOp {
    /// The operator's text.
    pub fn as_str(self) -> &'static str {
        match self {
            BinOp::Add => "+",
            BinOp::Sub => "-",
            BinOp::Mul => "*",
            BinOp::Div => "/",
        }
    }
}

/// Numeric expressions of spatial constraints and tool dimensions.
#[derive(Debug)]
pub enum Expr {
    /// A literal.
    Num(Number),
    /// A parameter name (tool families).
    Name(Ident),
    /// `o.xmin`
    Attr {
        /// The object parameter.
        object: Ident,
        /// The attribute.
        attr: Ident,
    },
    /// `-e`
    Neg(Box<Expr>, Span),
    /// `a op b`
    Bin(BinOp, Box<Expr>, Box<Expr>),
}

impl Clone for Expr {
    fn clone(&self) -> Expr {
        crate::terms::with_stack(|| match self {
            Expr::Num(n) => Expr::Num(n.clone()),
            Expr::Name(i) => Expr::Name(i.clone()),
            Expr::Attr { object, attr } => Expr::Attr {
                object: object.clone(),
                attr: attr.clone(),
            },
            Expr::Neg(e, s) => Expr::Neg(e.clone(), *s),
            Expr::Bin(op, a, b) => Expr::Bin(*op, a.clone(), b.clone()),
        })
    }
}

impl PartialEq for Expr {
    fn eq(&self, other: &Expr) -> bool {
        crate::terms::with_stack(|| match (self, other) {
            (Expr::Num(a), Expr::Num(b)) => a == b,
            (Expr::Name(a), Expr::Name(b)) => a == b,
            (
                Expr::Attr { object, attr },
                Expr::Attr {
                    object: o2,
                    attr: a2,
                },
            ) => object == o2 && attr == a2,
            (Expr::Neg(a, s), Expr::Neg(b, t)) => s == t && a == b,
            (Expr::Bin(o, a, b), Expr::Bin(p, c, d)) => o == p && a == c && b == d,
            _ => false,
        })
    }
}

impl Expr {
    /// The span of the expression (found without recursion: a sum may be
    /// of any length).
    pub fn span(&self) -> Span {
        self.end(true).to(self.end(false))
    }

    /// The span of the leftmost (`left`) or rightmost operand.
    fn end(&self, left: bool) -> Span {
        let mut e = self;
        loop {
            match e {
                Expr::Bin(_, a, b) => e = if left { a } else { b },
                Expr::Num(n) => return n.span,
                Expr::Name(i) => return i.span,
                Expr::Attr { object, attr } => return object.span.to(attr.span),
                Expr::Neg(_, s) => return *s,
            }
        }
    }
}

/// A Prolog term. Its `Clone` and `PartialEq` (and those of [`Expr`]) grow
/// the stack on the heap where they run low (`terms::with_stack`): a chain
/// of infix operators of any length is a term as deep.
#[derive(Debug)]
pub struct Term {
    /// What it is.
    pub kind: TermKind,
    /// Where.
    pub span: Span,
}

impl Clone for Term {
    fn clone(&self) -> Term {
        crate::terms::with_stack(|| Term {
            kind: self.kind.clone(),
            span: self.span,
        })
    }
}

impl PartialEq for Term {
    fn eq(&self, other: &Term) -> bool {
        crate::terms::with_stack(|| self.span == other.span && self.kind == other.kind)
    }
}

/// The kinds of terms.
#[derive(Debug, Clone, PartialEq)]
pub enum TermKind {
    /// `X`, `_Foo` (named variables).
    Var(String),
    /// `_`
    Anon,
    /// `a`, `'hello world'`, `[]`
    Atom(String),
    /// `42`, `-3`
    Int(i64),
    /// `1.5`, `-2.0e3`
    Float(f64),
    /// `"text"`
    Str(String),
    /// `f(a, b)` and operator terms (`a + b` is `+`/2).
    Compound {
        /// The functor's name.
        functor: String,
        /// Its arguments (at least one).
        args: Vec<Term>,
    },
    /// `[a, b | T]`
    List {
        /// The elements.
        items: Vec<Term>,
        /// The tail after `|`, if any.
        tail: Option<Box<Term>>,
    },
}

/// `head.` or `head :- body.`
#[derive(Debug, Clone, PartialEq)]
pub struct Clause {
    /// The head.
    pub head: Term,
    /// The body (`None` for a fact).
    pub body: Option<Term>,
    /// The whole clause.
    pub span: Span,
}

/// `part name: bar(l, w, h) [attached to p at end, side s, angle a];`
#[derive(Debug, Clone, PartialEq)]
pub struct PartDecl {
    /// The part's name.
    pub name: Ident,
    /// Its shape's name (`bar`).
    pub shape: Ident,
    /// Length, width, height.
    pub dims: Vec<Expr>,
    /// How it hangs on another part.
    pub attach: Option<AttachDecl>,
    /// The whole part.
    pub span: Span,
}

/// `attached to handle at back, side right, angle 90`, or
/// `attached to handle at 0.1 from back, across, angle right_angle`.
#[derive(Debug, Clone, PartialEq)]
pub struct AttachDecl {
    /// The part it is attached to.
    pub to: Ident,
    /// Where along that part.
    pub at: AttachPos,
    /// Which side it reaches to, or across both.
    pub side: AttachSide,
    /// The angle: a class (`right_angle`) or degrees.
    pub angle: AngleSpec,
}

/// Where along its base part an attachment sits.
#[derive(Debug, Clone, PartialEq)]
pub enum AttachPos {
    /// `at back`: flush with that end.
    End(Ident),
    /// `at 0.1 from back` (metres) or `at 25 percent from back`: the
    /// attached part's near face lies this far from the end.
    Offset {
        /// The distance, or the percentage of the free travel.
        amount: Expr,
        /// `percent` was written.
        percent: bool,
        /// The end it is measured from.
        from: Ident,
    },
}

impl AttachPos {
    /// The end named (`at back` or `… from back`).
    pub fn end(&self) -> &Ident {
        match self {
            AttachPos::End(e) | AttachPos::Offset { from: e, .. } => e,
        }
    }
}

/// Which way an attached part reaches from its base.
#[derive(Debug, Clone, PartialEq)]
pub enum AttachSide {
    /// `side right`: out of the base's side face.
    Side(Ident),
    /// `across`: centred across the base, reaching to both sides (a T).
    Across(Span),
}

/// An attachment angle.
#[derive(Debug, Clone, PartialEq)]
pub enum AngleSpec {
    /// `right_angle`, `acute`, `obtuse`.
    Class(Ident),
    /// Degrees.
    Degrees(Expr),
}

/// `tool name[(params)] { parts }`
#[derive(Debug, Clone, PartialEq)]
pub struct ToolDecl {
    /// Name of the tool (or of the family, when it has parameters).
    pub name: Ident,
    /// Family parameters (all numbers).
    pub params: Vec<Param>,
    /// Parts; the first is the root.
    pub parts: Vec<PartDecl>,
    /// The whole item.
    pub span: Span,
}

/// `tool name = family(args);`
#[derive(Debug, Clone, PartialEq)]
pub struct ToolInstance {
    /// The new tool.
    pub name: Ident,
    /// The family.
    pub family: Ident,
    /// Its arguments.
    pub args: Vec<Expr>,
    /// The whole item.
    pub span: Span,
}

/// `behaviour name(params);`
#[derive(Debug, Clone, PartialEq)]
pub struct BehaviourDecl {
    /// Name.
    pub name: Ident,
    /// Parameters.
    pub params: Vec<Param>,
    /// The whole item.
    pub span: Span,
}

/// A possibly negated literal of a precondition or goal.
#[derive(Debug, Clone, PartialEq)]
pub struct Literal {
    /// `not …`
    pub negated: bool,
    /// The atom (or `a = b`, `a \= b`).
    pub term: Term,
    /// The whole literal.
    pub span: Span,
}

/// An argument of a behaviour call.
#[derive(Debug, Clone, PartialEq)]
pub enum CallArg {
    /// A parameter, constant or number.
    Term(Term),
    /// `solve p(…)`
    Solve(Term, Span),
}

/// A behaviour call in `does:`.
#[derive(Debug, Clone, PartialEq)]
pub struct Call {
    /// The behaviour.
    pub name: Ident,
    /// Its arguments.
    pub args: Vec<CallArg>,
    /// The whole call.
    pub span: Span,
}

/// `action name(params) { pre: …; add: …; del: …; does: …; }`
#[derive(Debug, Clone, PartialEq)]
pub struct ActionDecl {
    /// Name.
    pub name: Ident,
    /// Parameters.
    pub params: Vec<Param>,
    /// Preconditions.
    pub pre: Vec<Literal>,
    /// Add effects.
    pub add: Vec<Term>,
    /// Delete effects.
    pub del: Vec<Term>,
    /// Behaviour calls.
    pub does: Vec<Call>,
    /// The whole item.
    pub span: Span,
}

/// A value of a property (`at (1, 2, 3)`, `yaw 90`, `shape tube(0.01)`, …).
#[derive(Debug, Clone, PartialEq)]
pub enum PropValue {
    /// A number.
    Num(Number),
    /// `(a, b, c)`
    Tuple(Vec<Number>, Span),
    /// A name.
    Name(Ident),
    /// `f(a, b)`
    Call(Ident, Vec<Number>, Span),
    /// A string.
    Str(String, Span),
}

impl PropValue {
    /// The value's span.
    pub fn span(&self) -> Span {
        match self {
            PropValue::Num(n) => n.span,
            PropValue::Tuple(_, s) | PropValue::Call(_, _, s) | PropValue::Str(_, s) => *s,
            PropValue::Name(i) => i.span,
        }
    }
}

/// `key value`
#[derive(Debug, Clone, PartialEq)]
pub struct Prop {
    /// The key.
    pub key: Ident,
    /// The value.
    pub value: PropValue,
}

/// A setting of a learning task: `key value;`, where the key is one word
/// (`trials 30;`) or two (`camera noise gaussian(0, 0.21);`), and the
/// value one or a list (`tools hook_w1, hook_w2;`). The words are kept as
/// written; the checker joins them into the setting's name.
#[derive(Debug, Clone, PartialEq)]
pub struct Setting {
    /// The words of the key, one or two.
    pub key: Vec<Ident>,
    /// The values, one or more (the parser never gives none).
    pub values: Vec<PropValue>,
}

impl Setting {
    /// The span of the key, from its first word to its last.
    pub fn key_span(&self) -> Option<Span> {
        Some(self.key.first()?.span.to(self.key.last()?.span))
    }

    /// The span of the values, from the first to the last.
    pub fn values_span(&self) -> Option<Span> {
        Some(self.values.first()?.span().to(self.values.last()?.span()))
    }
}

/// `real { settings }`: settings of one medium of a learning task (for
/// `real`, the simulated world that stands in for the robot).
#[derive(Debug, Clone, PartialEq)]
pub struct MediumBlock {
    /// The medium.
    pub medium: Ident,
    /// Its settings.
    pub settings: Vec<Setting>,
    /// The whole block.
    pub span: Span,
}

/// One line of a scene.
#[derive(Debug, Clone, PartialEq)]
pub enum SceneEntry {
    /// `robot "baxter.urdf" prop…;`
    Robot {
        /// The URDF file, as written.
        path: String,
        /// Its properties (`at`, `yaw`).
        props: Vec<Prop>,
        /// The whole entry.
        span: Span,
    },
    /// `camera name prop…;`
    Camera {
        /// Its name.
        name: Ident,
        /// Its properties.
        props: Vec<Prop>,
        /// The whole entry.
        span: Span,
    },
    /// `default prop…;`: values for every object that does not set them.
    Default {
        /// Its properties.
        props: Vec<Prop>,
        /// The whole entry.
        span: Span,
    },
    /// `object prop…;`: an object placed in the scene.
    Place {
        /// The object.
        object: Ident,
        /// Its properties.
        props: Vec<Prop>,
        /// The whole entry.
        span: Span,
    },
}

impl SceneEntry {
    /// The entry's span.
    pub fn span(&self) -> Span {
        match self {
            SceneEntry::Robot { span, .. }
            | SceneEntry::Camera { span, .. }
            | SceneEntry::Default { span, .. }
            | SceneEntry::Place { span, .. } => *span,
        }
    }
}

/// `scene name { entries }`
#[derive(Debug, Clone, PartialEq)]
pub struct SceneDecl {
    /// Name.
    pub name: Ident,
    /// `= base with`: the scene whose entries this one changes.
    pub base: Option<Ident>,
    /// Entries.
    pub entries: Vec<SceneEntry>,
    /// The whole item.
    pub span: Span,
}

/// `object: (xmin, ymin, xmax, ymax);`
#[derive(Debug, Clone, PartialEq)]
pub struct ExtentEntry {
    /// The object.
    pub object: Ident,
    /// The four numbers.
    pub values: Vec<Number>,
    /// The whole entry.
    pub span: Span,
}

/// `state name { extents }`
#[derive(Debug, Clone, PartialEq)]
pub struct StateDecl {
    /// Name.
    pub name: Ident,
    /// Extents.
    pub entries: Vec<ExtentEntry>,
    /// The whole item.
    pub span: Span,
}

/// A state given inline (`state { … }`) or by name (`state s;`).
#[derive(Debug, Clone, PartialEq)]
pub enum StateRef {
    /// Inline extents.
    Inline(Vec<ExtentEntry>, Span),
    /// A named state item.
    Named(Ident),
}

/// `demo name { scene s; action a(…); state …; }`
#[derive(Debug, Clone, PartialEq)]
pub struct DemoDecl {
    /// Name.
    pub name: Ident,
    /// The scene.
    pub scene: Option<Ident>,
    /// The ground action shown.
    pub action: Option<Term>,
    /// The observed state.
    pub state: Option<StateRef>,
    /// The whole item.
    pub span: Span,
}

/// `learn concept from demo { settings }`
#[derive(Debug, Clone, PartialEq)]
pub struct LearnDecl {
    /// The concept.
    pub concept: Ident,
    /// The demonstration.
    pub demo: Ident,
    /// `media sim then real;`
    pub media: Vec<Ident>,
    /// Other settings (`trials 30;`, `camera noise gaussian(0, 0.21);`).
    pub settings: Vec<Setting>,
    /// Blocks of settings of one medium (`real { friction 0.8; }`).
    pub media_settings: Vec<MediumBlock>,
    /// The whole item.
    pub span: Span,
}

/// `example 3 negative sim: atom in { … } place p tools t1, t2 success 0.2
/// unexplained "why";`
#[derive(Debug, Clone, PartialEq)]
pub struct ExampleDecl {
    /// Trial number.
    pub trial: Number,
    /// `positive` or `negative`.
    pub label: Ident,
    /// `sim` or `real`.
    pub medium: Ident,
    /// The ground concept atom.
    pub atom: Term,
    /// Its state.
    pub state: StateRef,
    /// `place p`: the cube's place in the trial.
    pub place: Option<Ident>,
    /// `tools t1, t2`: the tools offered in the trial.
    pub tools: Vec<Ident>,
    /// `success 0.8`: the success rate over the trial's repeats.
    pub success: Option<Number>,
    /// `unexplained "why"`: the learner could not explain the example (a
    /// negative no literal separates from the positives), and why.
    pub unexplained: Option<StrLit>,
    /// The whole entry.
    pub span: Span,
}

/// A string as written (`"…"`), unescaped, with its span.
#[derive(Debug, Clone, PartialEq)]
pub struct StrLit {
    /// The text, unescaped.
    pub value: String,
    /// The string, quotes included.
    pub span: Span,
}

/// `hypothesis concept { hg: clause hs: clause examples }`
#[derive(Debug, Clone, PartialEq)]
pub struct HypothesisDecl {
    /// The concept.
    pub concept: Ident,
    /// Most general clause.
    pub hg: Clause,
    /// Most specific clause.
    pub hs: Clause,
    /// Examples.
    pub examples: Vec<ExampleDecl>,
    /// The whole item.
    pub span: Span,
}

/// `examples concept { examples }`: labelled examples outside any
/// hypothesis, a test set for the concept's hypotheses (`faber test`).
#[derive(Debug, Clone, PartialEq)]
pub struct ExampleSetDecl {
    /// The concept.
    pub concept: Ident,
    /// Examples.
    pub examples: Vec<ExampleDecl>,
    /// The whole item.
    pub span: Span,
}

/// `problem name { object …; init: …; goal: …; }`
#[derive(Debug, Clone, PartialEq)]
pub struct ProblemDecl {
    /// Name.
    pub name: Ident,
    /// `in scene`: the scene it runs in.
    pub scene: Option<Ident>,
    /// Problem-local objects.
    pub objects: Vec<ObjectDecl>,
    /// Initial atoms.
    pub init: Vec<Term>,
    /// Goal literals.
    pub goal: Vec<Literal>,
    /// `where V: sort, cond…`: the sorts of the goal's variables and what
    /// they meet in the initial state (resolved to one object each).
    pub goal_where: Vec<Literal>,
    /// The whole item.
    pub span: Span,
}
