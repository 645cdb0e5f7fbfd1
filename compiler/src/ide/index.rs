//! Every name of a resolved program, where it is defined and where it is
//! used: the table behind go to definition, find references, rename,
//! hover and semantic colouring.
//!
//! The walk reads the syntax trees the resolver produced (so world items
//! carry the names the namespace pass gave them) and resolves names with
//! the same rules as the checker: a compound or an atom in goal position
//! names a predicate `name/arity`; an atom in argument position names an
//! object, a tool or an enumerated value; an atom that spells a parameter
//! of the enclosing action, spatial definition or tool family names that
//! parameter; a variable is local to its clause (or action, problem,
//! example). The IR supplies what only the checker makes (the part objects
//! of tools, `hook_handle`), through its spans.

use crate::ast::{self, Expr, Ident, Item, Term, TermKind};
use crate::ir;
use crate::resolve::Program;
use crate::span::{FileId, SourceMap, Span};
use std::collections::{BTreeMap, HashMap, HashSet};
use std::hash::{BuildHasherDefault, Hasher};

/// A fast, non-cryptographic hasher for the index's tables (names are
/// not adversarial here; SipHash's cost showed in the latency bench).
#[derive(Default, Clone, Copy, Debug)]
pub struct FastHasher(u64);

impl Hasher for FastHasher {
    fn finish(&self) -> u64 {
        self.0
    }
    fn write(&mut self, bytes: &[u8]) {
        let mut h = self.0;
        let mut chunks = bytes.chunks_exact(8);
        for c in &mut chunks {
            let mut w = [0u8; 8];
            w.copy_from_slice(c);
            h = (h.rotate_left(5) ^ u64::from_le_bytes(w)).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
        }
        for b in chunks.remainder() {
            h = (h.rotate_left(5) ^ u64::from(*b)).wrapping_mul(0x51_7c_c1_b7_27_22_0a_95);
        }
        self.0 = h;
    }
}

/// The tables' hasher.
pub type FastHash = BuildHasherDefault<FastHasher>;

/// What a name names.
#[derive(Debug, Clone, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Key {
    /// A sort.
    Sort(String),
    /// A declared object (or a part object a tool makes).
    Object(String),
    /// A value of an enumerated sort.
    Value(String),
    /// A predicate `name/arity`.
    Pred(String, usize),
    /// A tool, a tool family or a tool instance.
    Tool(String),
    /// A part of a tool (or family): the tool's name and the part's.
    Part(String, String),
    /// A behaviour.
    Behaviour(String),
    /// An action schema.
    Action(String),
    /// A scene.
    Scene(String),
    /// A named state.
    State(String),
    /// A demonstration.
    Demo(String),
    /// A planning problem.
    Problem(String),
    /// A variable or parameter, local to the item (or clause) whose span
    /// starts at `scope` in `file`.
    Var {
        /// The file of the scope.
        file: FileId,
        /// The byte where the scope starts.
        scope: u32,
        /// The name as written.
        name: String,
    },
}

impl Key {
    /// The name as written in source (for a predicate, without its arity).
    pub fn name(&self) -> &str {
        match self {
            Key::Sort(n)
            | Key::Object(n)
            | Key::Value(n)
            | Key::Pred(n, _)
            | Key::Tool(n)
            | Key::Part(_, n)
            | Key::Behaviour(n)
            | Key::Action(n)
            | Key::Scene(n)
            | Key::State(n)
            | Key::Demo(n)
            | Key::Problem(n)
            | Key::Var { name: n, .. } => n,
        }
    }

    /// A word for the kind of thing named, for messages and outlines.
    pub fn kind(&self) -> &'static str {
        match self {
            Key::Sort(_) => "sort",
            Key::Object(_) => "object",
            Key::Value(_) => "value",
            Key::Pred(..) => "predicate",
            Key::Tool(_) => "tool",
            Key::Part(..) => "part",
            Key::Behaviour(_) => "behaviour",
            Key::Action(_) => "action",
            Key::Scene(_) => "scene",
            Key::State(_) => "state",
            Key::Demo(_) => "demo",
            Key::Problem(_) => "problem",
            Key::Var { .. } => "variable",
        }
    }
}

/// One mention of a name.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Occurrence {
    /// What it names.
    pub key: Key,
    /// The name's own span (for a compound, its functor only).
    pub span: Span,
    /// True where the name is defined (declared, or first seen for a
    /// variable or a predicate defined by clauses alone).
    pub is_def: bool,
}

/// The names of a program.
#[derive(Debug, Clone, Default)]
pub struct Index {
    /// Every mention, in walk order (item by item, file by file).
    pub occurrences: Vec<Occurrence>,
    /// Where each name is defined (its first definition).
    pub defs: HashMap<Key, Span, FastHash>,
    /// Predicates known by name: arities and the predicate's kind
    /// (`None` for one defined by clauses alone).
    pub preds: BTreeMap<String, Vec<(usize, Option<ast::PredKind>)>>,
}

impl Index {
    /// The occurrence whose span contains `offset` in `file` (its end
    /// included, so a cursor just after a name finds it); the innermost
    /// (shortest) if several do.
    pub fn at(&self, file: FileId, offset: usize) -> Option<&Occurrence> {
        let offset = offset as u32;
        self.occurrences
            .iter()
            .filter(|o| o.span.file == file && o.span.start <= offset && offset <= o.span.end)
            .min_by_key(|o| (o.span.end - o.span.start, o.span.start))
    }

    /// Every mention of `key`, its definition included.
    pub fn references<'a>(&'a self, key: &'a Key) -> impl Iterator<Item = &'a Occurrence> + 'a {
        self.occurrences.iter().filter(move |o| &o.key == key)
    }

    /// The span of `key`'s definition.
    pub fn definition(&self, key: &Key) -> Option<Span> {
        self.defs.get(key).copied()
    }
}

/// Indexes every module of `program`; `domain` (the checker's IR, best
/// effort) supplies the objects only the checker makes.
pub fn index(program: &Program, sources: &SourceMap, domain: &ir::Domain) -> Index {
    let mut w = Walker {
        sources,
        out: Index::default(),
        objects: HashSet::default(),
        tools: HashSet::default(),
        values: HashSet::default(),
        sorts: HashSet::default(),
        actions: HashSet::default(),
        params: vec![],
        seen: HashSet::default(),
    };
    w.collect(program, domain);
    for m in &program.modules {
        for item in &m.ast.items {
            w.item(item);
        }
    }
    let Walker { mut out, .. } = w;
    for o in &out.occurrences {
        if o.is_def {
            out.defs.entry(o.key.clone()).or_insert(o.span);
        }
    }
    // The part objects of tools are defined where the checker made them.
    for obj in &domain.objects {
        let (Some(name), Some(span)) = (domain.symbols.try_name(obj.name), obj.span) else {
            continue;
        };
        if (span.file.0 as usize) < sources.iter().count() {
            let key = if out.defs.contains_key(&Key::Tool(name.to_string())) {
                continue;
            } else {
                Key::Object(name.to_string())
            };
            out.defs.entry(key).or_insert(span);
        }
    }
    out
}

struct Walker<'a> {
    sources: &'a SourceMap,
    out: Index,
    objects: HashSet<String, FastHash>,
    tools: HashSet<String, FastHash>,
    values: HashSet<String, FastHash>,
    sorts: HashSet<String, FastHash>,
    actions: HashSet<String, FastHash>,
    /// The parameters in scope: (name, scope key start, file).
    params: Vec<(String, FileId, u32)>,
    /// Variables seen and predicates defined by a clause so far.
    seen: HashSet<Key, FastHash>,
}

/// Control constructs whose arguments are goals.
const CONTROL: &[(&str, usize)] = &[
    (",", 2),
    (";", 2),
    ("->", 2),
    ("*->", 2),
    ("\\+", 1),
    ("not", 1),
    ("call", 1),
    ("findall", 3),
    ("forall", 2),
    ("bagof", 3),
    ("setof", 3),
    ("once", 1),
    ("ignore", 1),
];

impl<'a> Walker<'a> {
    /// The names every reference may resolve to, before any is resolved.
    fn collect(&mut self, program: &Program, domain: &ir::Domain) {
        for m in &program.modules {
            for item in &m.ast.items {
                match item {
                    Item::Sort(s) => {
                        self.sorts.insert(s.name.name.clone());
                        for v in s.values.iter().flatten() {
                            self.values.insert(v.name.clone());
                        }
                    }
                    Item::Object(o) => {
                        self.objects.extend(o.names.iter().map(|n| n.name.clone()));
                    }
                    Item::Problem(p) => {
                        for o in &p.objects {
                            self.objects.extend(o.names.iter().map(|n| n.name.clone()));
                        }
                    }
                    Item::Pred(p) => self.add_pred(&p.name.name, p.params.len(), Some(p.kind)),
                    Item::Clause(c) => {
                        if let Some((n, a)) = functor(&c.head) {
                            self.add_pred(n, a, None);
                        }
                    }
                    Item::Tool(t) => {
                        self.tools.insert(t.name.name.clone());
                    }
                    Item::ToolInstance(t) => {
                        self.tools.insert(t.name.name.clone());
                    }
                    Item::Action(a) => {
                        self.actions.insert(a.name.name.clone());
                    }
                    _ => {}
                }
            }
        }
        for p in &domain.predicates {
            if let Some(n) = domain.symbols.try_name(p.name) {
                let kind = match p.kind {
                    ir::PredKind::Structural => ast::PredKind::Structural,
                    ir::PredKind::Spatial => ast::PredKind::Spatial,
                    ir::PredKind::Fluent => ast::PredKind::Fluent,
                    ir::PredKind::Derived => ast::PredKind::Derived,
                };
                self.add_pred(n, p.args.len(), Some(kind));
            }
        }
        for o in &domain.objects {
            if let Some(n) = domain.symbols.try_name(o.name)
                && !self.tools.contains(n)
            {
                self.objects.insert(n.to_string());
            }
        }
    }

    fn add_pred(&mut self, name: &str, arity: usize, kind: Option<ast::PredKind>) {
        let e = self.out.preds.entry(name.to_string()).or_default();
        match e.iter_mut().find(|(a, _)| *a == arity) {
            Some(slot) => {
                if slot.1.is_none() {
                    slot.1 = kind;
                }
            }
            None => e.push((arity, kind)),
        }
    }

    fn is_pred(&self, name: &str, arity: usize) -> bool {
        self.out
            .preds
            .get(name)
            .is_some_and(|v| v.iter().any(|(a, _)| *a == arity))
    }

    fn push(&mut self, key: Key, span: Span, is_def: bool) {
        self.out.occurrences.push(Occurrence { key, span, is_def });
    }

    fn def(&mut self, key: Key, id: &Ident) {
        self.push(key, id.span, true);
    }

    fn refer(&mut self, key: Key, id: &Ident) {
        self.push(key, id.span, false);
    }

    fn sort_ref(&mut self, id: &Ident) {
        self.refer(Key::Sort(id.name.clone()), id);
    }

    /// The span of a name written at the start of `span`, if the text
    /// there spells it (not quoted, not an operator written infix).
    fn name_span(&self, name: &str, span: Span) -> Option<Span> {
        let text = &self.sources.get(span.file).text;
        let rest = text.get(span.start as usize..)?;
        if name.is_empty() || !rest.starts_with(name) {
            return None;
        }
        let first = name.chars().next()?;
        if !(first.is_alphabetic() || first == '_') {
            return None;
        }
        Some(Span::new(
            span.file,
            span.start as usize,
            span.start as usize + name.len(),
        ))
    }

    /// Enters the scope of an item's parameters.
    fn with_params<T>(
        &mut self,
        file: FileId,
        scope: u32,
        params: &[ast::Param],
        body: impl FnOnce(&mut Self) -> T,
    ) -> T {
        let before = self.params.len();
        for p in params {
            if let Some(n) = &p.name {
                self.params.push((n.name.clone(), file, scope));
                let key = Key::Var {
                    file,
                    scope,
                    name: n.name.clone(),
                };
                self.def(key, n);
            }
            self.sort_ref(&p.sort);
        }
        let r = body(self);
        self.params.truncate(before);
        r
    }

    fn param(&self, name: &str) -> Option<Key> {
        self.params
            .iter()
            .rev()
            .find(|(n, _, _)| n == name)
            .map(|(n, file, scope)| Key::Var {
                file: *file,
                scope: *scope,
                name: n.clone(),
            })
    }

    /// A name that is an object, a tool, a value or a sort (in that order).
    fn constant(&self, name: &str) -> Option<Key> {
        if let Some(k) = self.param(name) {
            Some(k)
        } else if self.tools.contains(name) {
            Some(Key::Tool(name.to_string()))
        } else if self.objects.contains(name) {
            Some(Key::Object(name.to_string()))
        } else if self.values.contains(name) {
            Some(Key::Value(name.to_string()))
        } else if self.sorts.contains(name) {
            Some(Key::Sort(name.to_string()))
        } else {
            None
        }
    }

    fn constant_ref(&mut self, id: &Ident) {
        if let Some(k) = self.constant(&id.name) {
            self.refer(k, id);
        }
    }

    fn item(&mut self, item: &Item) {
        match item {
            Item::Module(_) | Item::Use(_) => {}
            Item::Sort(s) => {
                self.def(Key::Sort(s.name.name.clone()), &s.name);
                for p in &s.parents {
                    self.sort_ref(p);
                }
                for v in s.values.iter().flatten() {
                    self.def(Key::Value(v.name.clone()), v);
                }
            }
            Item::Object(o) => self.object_decl(o),
            Item::Pred(p) => {
                let key = Key::Pred(p.name.name.clone(), p.params.len());
                self.def(key, &p.name);
                let (file, scope) = (p.span.file, p.span.start);
                self.with_params(file, scope, &p.params, |w| match &p.body {
                    Some(ast::SpatialBody::All(cs)) => w.constraints(cs),
                    Some(ast::SpatialBody::Match { param, cases }) => {
                        if let Some(k) = w.param(&param.name) {
                            w.refer(k, param);
                        }
                        for c in cases {
                            w.refer(Key::Value(c.value.name.clone()), &c.value);
                            w.constraints(&c.constraints);
                        }
                    }
                    None => {}
                });
            }
            Item::Clause(c) => self.clause(c),
            Item::Tool(t) => {
                self.def(Key::Tool(t.name.name.clone()), &t.name);
                let (file, scope) = (t.span.file, t.span.start);
                let tool = t.name.name.clone();
                self.with_params(file, scope, &t.params, |w| {
                    for part in &t.parts {
                        w.def(Key::Part(tool.clone(), part.name.name.clone()), &part.name);
                        for d in &part.dims {
                            w.expr(d);
                        }
                        if let Some(a) = &part.attach {
                            w.refer(Key::Part(tool.clone(), a.to.name.clone()), &a.to);
                            match &a.at {
                                ast::AttachPos::End(e) => w.constant_ref(e),
                                ast::AttachPos::Offset { amount, from, .. } => {
                                    w.expr(amount);
                                    w.constant_ref(from);
                                }
                            }
                            if let ast::AttachSide::Side(s) = &a.side {
                                w.constant_ref(s);
                            }
                            match &a.angle {
                                ast::AngleSpec::Class(c) => w.constant_ref(c),
                                ast::AngleSpec::Degrees(e) => w.expr(e),
                            }
                        }
                    }
                });
            }
            Item::ToolInstance(t) => {
                self.def(Key::Tool(t.name.name.clone()), &t.name);
                self.refer(Key::Tool(t.family.name.clone()), &t.family);
                for a in &t.args {
                    self.expr(a);
                }
            }
            Item::Behaviour(b) => {
                self.def(Key::Behaviour(b.name.name.clone()), &b.name);
                self.with_params(b.span.file, b.span.start, &b.params, |_| {});
            }
            Item::Action(a) => {
                self.def(Key::Action(a.name.name.clone()), &a.name);
                let (file, scope) = (a.span.file, a.span.start);
                self.with_params(file, scope, &a.params, |w| {
                    for l in &a.pre {
                        w.goal(&l.term, file, scope);
                    }
                    for t in a.add.iter().chain(&a.del) {
                        w.goal(t, file, scope);
                    }
                    for c in &a.does {
                        w.refer(Key::Behaviour(c.name.name.clone()), &c.name);
                        for arg in &c.args {
                            match arg {
                                ast::CallArg::Term(t) => w.data(t, file, scope),
                                ast::CallArg::Solve(t, _) => w.goal(t, file, scope),
                            }
                        }
                    }
                });
            }
            Item::Scene(s) => {
                self.def(Key::Scene(s.name.name.clone()), &s.name);
                if let Some(b) = &s.base {
                    self.refer(Key::Scene(b.name.clone()), b);
                }
                for e in &s.entries {
                    let props = match e {
                        ast::SceneEntry::Place { object, props, .. } => {
                            self.constant_ref(object);
                            props
                        }
                        ast::SceneEntry::Robot { props, .. }
                        | ast::SceneEntry::Camera { props, .. }
                        | ast::SceneEntry::Default { props, .. } => props,
                    };
                    for p in props {
                        if let ast::PropValue::Name(n) = &p.value {
                            self.constant_ref(n);
                        }
                    }
                }
            }
            Item::State(s) => {
                self.def(Key::State(s.name.name.clone()), &s.name);
                self.extents(&s.entries);
            }
            Item::Demo(d) => {
                self.def(Key::Demo(d.name.name.clone()), &d.name);
                if let Some(s) = &d.scene {
                    self.refer(Key::Scene(s.name.clone()), s);
                }
                if let Some(a) = &d.action {
                    let (file, scope) = (d.span.file, d.span.start);
                    if let Some((name, _)) = functor(a)
                        && self.actions.contains(name)
                        && let Some(span) = self.name_span(name, a.span)
                    {
                        self.push(Key::Action(name.to_string()), span, false);
                    }
                    if let TermKind::Compound { args, .. } = &a.kind {
                        for t in args {
                            self.data(t, file, scope);
                        }
                    }
                }
                self.state_ref(d.state.as_ref());
            }
            Item::Learn(l) => {
                self.concept(&l.concept);
                self.refer(Key::Demo(l.demo.name.clone()), &l.demo);
                let settings = l
                    .settings
                    .iter()
                    .chain(l.media_settings.iter().flat_map(|m| &m.settings));
                for s in settings {
                    for v in &s.values {
                        if let ast::PropValue::Name(n) = v {
                            self.constant_ref(n);
                        }
                    }
                }
            }
            Item::Hypothesis(h) => {
                self.concept(&h.concept);
                self.clause(&h.hg);
                self.clause(&h.hs);
                self.examples(&h.examples);
            }
            Item::Examples(e) => {
                self.concept(&e.concept);
                self.examples(&e.examples);
            }
            Item::Problem(p) => {
                self.def(Key::Problem(p.name.name.clone()), &p.name);
                if let Some(s) = &p.scene {
                    self.refer(Key::Scene(s.name.clone()), s);
                }
                for o in &p.objects {
                    self.object_decl(o);
                }
                let (file, scope) = (p.span.file, p.span.start);
                for t in &p.init {
                    self.goal(t, file, scope);
                }
                for l in p.goal.iter().chain(&p.goal_where) {
                    self.goal(&l.term, file, scope);
                }
            }
        }
    }

    fn object_decl(&mut self, o: &ast::ObjectDecl) {
        for n in &o.names {
            self.def(Key::Object(n.name.clone()), n);
        }
        self.sort_ref(&o.sort);
    }

    /// A concept names a predicate of any arity: the first declared.
    fn concept(&mut self, id: &Ident) {
        let arity = self
            .out
            .preds
            .get(&id.name)
            .and_then(|v| v.first())
            .map(|(a, _)| *a);
        if let Some(a) = arity {
            self.refer(Key::Pred(id.name.clone(), a), id);
        }
    }

    fn examples(&mut self, examples: &[ast::ExampleDecl]) {
        for e in examples {
            let (file, scope) = (e.span.file, e.span.start);
            self.goal(&e.atom, file, scope);
            self.state_ref(Some(&e.state));
            if let Some(p) = &e.place {
                self.constant_ref(p);
            }
            for t in &e.tools {
                self.constant_ref(t);
            }
        }
    }

    fn state_ref(&mut self, s: Option<&ast::StateRef>) {
        match s {
            Some(ast::StateRef::Named(n)) => self.refer(Key::State(n.name.clone()), n),
            Some(ast::StateRef::Inline(entries, _)) => self.extents(entries),
            None => {}
        }
    }

    fn extents(&mut self, entries: &[ast::ExtentEntry]) {
        for e in entries {
            self.constant_ref(&e.object);
        }
    }

    fn clause(&mut self, c: &ast::Clause) {
        let (file, scope) = (c.span.file, c.span.start);
        // A predicate with no declaration is defined by its first clause.
        if let Some((name, arity)) = functor(&c.head) {
            let key = Key::Pred(name.to_string(), arity);
            let declared = self
                .out
                .preds
                .get(name)
                .is_some_and(|v| v.iter().any(|(a, k)| *a == arity && k.is_some()));
            if !declared && !self.seen.contains(&key) {
                if let Some(span) = self.name_span(name, c.head.span) {
                    self.seen.insert(key.clone());
                    self.push(key, span, true);
                    if let TermKind::Compound { args, .. } = &c.head.kind {
                        for a in args {
                            self.data(a, file, scope);
                        }
                    }
                } else {
                    self.goal(&c.head, file, scope);
                }
            } else {
                self.goal(&c.head, file, scope);
            }
        }
        if let Some(b) = &c.body {
            self.goal(b, file, scope);
        }
    }

    fn var(&mut self, name: &str, span: Span, file: FileId, scope: u32) {
        let key = Key::Var {
            file,
            scope,
            name: name.to_string(),
        };
        let first = self.seen.insert(key.clone());
        self.push(key, span, first);
    }

    /// A term in goal position. Control constructs nest as deep as their
    /// chains are long (`a -> b -> …` is one level per link), so each level
    /// runs where the stack can grow ([`crate::terms::with_stack`]).
    fn goal(&mut self, t: &Term, file: FileId, scope: u32) {
        crate::terms::with_stack(|| self.goal_here(t, file, scope));
    }

    fn goal_here(&mut self, t: &Term, file: FileId, scope: u32) {
        match &t.kind {
            TermKind::Atom(a) => {
                if self.is_pred(a, 0) {
                    if let Some(span) = self.name_span(a, t.span) {
                        self.push(Key::Pred(a.clone(), 0), span, false);
                    }
                } else {
                    self.data(t, file, scope);
                }
            }
            TermKind::Compound { functor, args } => {
                if CONTROL.contains(&(functor.as_str(), args.len())) {
                    for a in args {
                        self.goal(a, file, scope);
                    }
                } else {
                    self.data(t, file, scope);
                }
            }
            _ => self.data(t, file, scope),
        }
    }

    /// A term in argument position (or any term: a compound that names a
    /// predicate is still a reference to it, e.g. under `findall`).
    fn data(&mut self, t: &Term, file: FileId, scope: u32) {
        crate::terms::with_stack(|| self.data_here(t, file, scope));
    }

    fn data_here(&mut self, t: &Term, file: FileId, scope: u32) {
        match &t.kind {
            TermKind::Var(v) => self.var(v, t.span, file, scope),
            TermKind::Atom(a) => {
                if let Some(span) = self.name_span(a, t.span)
                    && let Some(k) = self.constant(a)
                {
                    self.push(k, span, false);
                }
            }
            TermKind::Compound { functor, args } => {
                if self.is_pred(functor, args.len())
                    && let Some(span) = self.name_span(functor, t.span)
                {
                    self.push(Key::Pred(functor.clone(), args.len()), span, false);
                }
                let goals = CONTROL.contains(&(functor.as_str(), args.len()));
                for a in args {
                    if goals {
                        self.goal(a, file, scope);
                    } else {
                        self.data(a, file, scope);
                    }
                }
            }
            TermKind::List { items, tail } => {
                for i in items {
                    self.data(i, file, scope);
                }
                if let Some(t) = tail {
                    self.data(t, file, scope);
                }
            }
            TermKind::Anon | TermKind::Int(_) | TermKind::Float(_) | TermKind::Str(_) => {}
        }
    }

    fn constraints(&mut self, cs: &[ast::Constraint]) {
        for c in cs {
            self.expr(&c.lhs);
            self.expr(&c.rhs);
        }
    }

    fn expr(&mut self, e: &Expr) {
        let mut stack = vec![e];
        while let Some(e) = stack.pop() {
            match e {
                Expr::Num(_) => {}
                Expr::Name(n) => {
                    if let Some(k) = self.param(&n.name) {
                        self.refer(k, n);
                    }
                }
                Expr::Attr { object, .. } => {
                    if let Some(k) = self.param(&object.name) {
                        self.refer(k, object);
                    }
                }
                Expr::Neg(e, _) => stack.push(e),
                Expr::Bin(_, a, b) => {
                    stack.push(b);
                    stack.push(a);
                }
            }
        }
    }
}

/// The name and arity of an atom or compound term.
pub fn functor(t: &Term) -> Option<(&str, usize)> {
    match &t.kind {
        TermKind::Atom(a) => Some((a, 0)),
        TermKind::Compound { functor, args } => Some((functor, args.len())),
        _ => None,
    }
}
