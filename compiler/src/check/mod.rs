//! The checker: a resolved [`Program`] in, an [`ir::Domain`] and
//! diagnostics out.
//!
//! It runs in passes over all modules, so that order of declaration never
//! matters: sorts (`sorts.rs`), then predicates, objects and tools
//! (`tools.rs`, which also derives the structural facts of each tool), then
//! behaviours, clauses (`clauses.rs`: arity, sorts, variable sort inference,
//! singletons), spatial definitions (`spatial.rs`: linearity and case
//! coverage), actions (`actions.rs`) and the world items: scenes, states,
//! demonstrations, learning tasks, hypotheses and problems (`world.rs`).
//! Every pass reports what it finds and goes on; IR is returned only when no
//! error was found.

/// The items of one kind across all modules, e.g. `items_of!(self, Item::Pred)`.
macro_rules! items_of {
    ($cx:expr, $variant:path) => {
        $cx.items()
            .filter_map(|i| match i {
                $variant(x) => Some(x),
                _ => None,
            })
            .collect::<Vec<_>>()
    };
}

mod actions;
mod clash;
mod clauses;
mod flow;
mod goals;
mod sorts;
mod spatial;
mod tools;
mod variants;
mod world;

use crate::ast::{self, Ident, Item};
use crate::diag::Diagnostic;
use crate::ir::{self, ObjectId, PredId, SortId};
use crate::resolve::Program;
use crate::span::Span;
use std::collections::{HashMap, HashSet};

/// Checks a program and builds its IR. The IR is `None` when there are errors.
pub fn check(program: &Program) -> crate::Reported<ir::Domain> {
    let mut cx = Checker::new(program);
    cx.run();
    let Checker { domain, diags, .. } = cx;
    crate::Reported::new(Some(domain), diags)
}

/// What a check leaves for tools that work on programs with errors (the
/// language server, through [`crate::ide`]): the IR as far as it was
/// built, every diagnostic, and the name → definition table of the
/// item-level names (`("behaviour", name)`, `("tool", …)`, `("object", …)`,
/// `("scene", …)`, `("state", …)`, `("demo", …)`, `("problem", …)`,
/// `("action", …)`) that [`check`] throws away.
#[derive(Debug, Clone)]
pub struct Checked {
    /// The IR, best effort: complete only when there are no errors.
    pub domain: ir::Domain,
    /// Every diagnostic, in the order the passes found them.
    pub diagnostics: Vec<Diagnostic>,
    /// Namespace and name → the span of the first definition.
    pub definitions: HashMap<(&'static str, String), Span>,
}

/// Checks a program as [`check`] does but keeps the partial IR and the
/// definition table.
pub fn check_keeping(program: &Program) -> Checked {
    let mut cx = Checker::new(program);
    cx.run();
    let Checker {
        domain,
        diags,
        defined,
        ..
    } = cx;
    Checked {
        domain,
        diagnostics: diags,
        definitions: defined,
    }
}

/// Checks a query goal against a checked domain as the checker checks a
/// clause body: every predicate exists with that arity (with a did-you-mean
/// when not), every argument has its parameter's sort (objects and
/// enumerated values known, E0205/E0206) and each variable's uses agree on
/// one sort (E0204). The diagnostics point into the goal's own spans; a
/// goal with errors should not be run. Goals of `.pl` programs are not
/// checked: they are Prolog, with no sorts.
pub fn check_goal(domain: &ir::Domain, goal: &ast::Term) -> Vec<Diagnostic> {
    let program = Program::default();
    let mut cx = Checker::of_domain(&program, domain);
    cx.query_goal(goal);
    cx.diags
}

/// Names of the built-in sorts, in the order they get their ids.
pub const BUILTIN_SORTS: &[&str] = &[
    "any", "object", "number", "integer", "atom", "string", "pose",
];

/// The id of a built-in sort (they come first, in [`BUILTIN_SORTS`] order).
pub fn builtin_sort(name: &str) -> Option<SortId> {
    BUILTIN_SORTS
        .iter()
        .position(|n| *n == name)
        .map(|i| SortId(i as u32))
}

const ANY: SortId = SortId(0);
const OBJECT: SortId = SortId(1);
const NUMBER: SortId = SortId(2);
const INTEGER: SortId = SortId(3);
const ATOM: SortId = SortId(4);
const STRING: SortId = SortId(5);
const POSE: SortId = SortId(6);

/// What a constant atom names.
#[derive(Clone, Copy, Debug, PartialEq)]
enum Const {
    Object(ObjectId),
    Enum,
    Unknown,
}

pub(crate) struct Checker<'p> {
    program: &'p Program,
    domain: ir::Domain,
    diags: Vec<Diagnostic>,
    sort_ids: HashMap<String, SortId>,
    /// Enum value → the enum sorts that list it.
    enum_values: HashMap<String, Vec<SortId>>,
    preds: HashMap<(ir::Symbol, usize), PredId>,
    /// Predicates with clauses but no declaration: (name, arity) → first clause head.
    implicit: HashMap<(ir::Symbol, usize), Span>,
    /// `lattice[a][b]`: sort `a` lies below (or is) sort `b`.
    lattice: Vec<Vec<bool>>,
    objects: HashMap<String, ObjectId>,
    /// Every item-level name, for duplicate detection per namespace.
    defined: HashMap<(&'static str, String), Span>,
    families: HashMap<String, &'p ast::ToolDecl>,
    behaviours: HashMap<String, usize>,
    actions: HashMap<String, usize>,
    scenes: HashMap<String, usize>,
    states: HashMap<String, usize>,
    demos: HashMap<String, usize>,
    /// Objects declared inside a problem: (index the problem gets, object).
    problem_locals: Vec<(usize, ObjectId)>,
    /// Tools whose definition had errors, and the objects of their parts:
    /// a use of one is a follow-on error, counted but not shown.
    broken: HashSet<String>,
    /// Follow-on errors: counted by [`Checker::error_count`], so that what
    /// depends on a broken item is not built either, but not reported (the
    /// cause is, once).
    hidden: usize,
}

impl<'p> Checker<'p> {
    fn new(program: &'p Program) -> Checker<'p> {
        let mut domain = ir::Domain {
            format_version: ir::FORMAT_VERSION,
            ..ir::Domain::default()
        };
        if let Some(root) = program.root() {
            domain.name = root
                .ast
                .items
                .iter()
                .find_map(|i| match i {
                    Item::Module(m) => Some(m.name.clone()),
                    _ => None,
                })
                .unwrap_or_else(|| "main".to_string());
        }
        Checker {
            program,
            domain,
            diags: Vec::new(),
            sort_ids: HashMap::new(),
            enum_values: HashMap::new(),
            preds: HashMap::new(),
            implicit: HashMap::new(),
            lattice: Vec::new(),
            objects: HashMap::new(),
            defined: HashMap::new(),
            families: HashMap::new(),
            behaviours: HashMap::new(),
            actions: HashMap::new(),
            scenes: HashMap::new(),
            states: HashMap::new(),
            demos: HashMap::new(),
            problem_locals: Vec::new(),
            broken: HashSet::new(),
            hidden: 0,
        }
    }

    /// A checker that knows a checked domain's tables (sorts, enumerated
    /// values, predicates, objects, the predicates defined by clauses alone)
    /// but checks no program: for goals checked after the fact.
    fn of_domain(program: &'p Program, domain: &ir::Domain) -> Checker<'p> {
        let mut cx = Checker::new(program);
        cx.domain = domain.clone();
        let d = &cx.domain;
        for (i, s) in d.sorts.iter().enumerate() {
            let id = SortId(i as u32);
            cx.sort_ids.insert(d.name(s.name).to_string(), id);
            for v in s.values.iter().flatten() {
                cx.enum_values
                    .entry(d.name(*v).to_string())
                    .or_default()
                    .push(id);
            }
        }
        for (i, p) in d.predicates.iter().enumerate() {
            cx.preds.insert((p.name, p.args.len()), PredId(i as u32));
        }
        for c in &d.clauses {
            let Some(key) = c.head.key() else {
                continue;
            };
            if !cx.preds.contains_key(&key) {
                let span = c.span.unwrap_or(crate::ast_eq::DUMMY);
                cx.implicit.entry(key).or_insert(span);
            }
        }
        for (i, o) in d.objects.iter().enumerate() {
            cx.objects
                .insert(d.name(o.name).to_string(), ObjectId(i as u32));
        }
        cx.lattice = d.subsort_matrix();
        cx
    }

    fn items(&self) -> impl Iterator<Item = &'p Item> + use<'p> {
        let program: &'p Program = self.program;
        program.modules.iter().flat_map(|m| m.ast.items.iter())
    }

    fn run(&mut self) {
        self.collect_sorts();
        self.build_lattice();
        self.collect_predicates();
        self.collect_objects();
        self.collect_tools();
        self.collect_behaviours();
        self.check_clauses();
        self.check_spatial();
        self.check_actions();
        self.check_world();
        self.check_one_per_concept();
    }

    fn err(&mut self, code: &'static str, span: Span, msg: impl Into<String>) -> &mut Diagnostic {
        self.diags.push(Diagnostic::error(code, span, msg));
        let n = self.diags.len() - 1;
        &mut self.diags[n]
    }

    fn push(&mut self, d: Diagnostic) {
        self.diags.push(d);
    }

    /// Counts an error that follows from one already reported (a use of a
    /// broken tool, scene, state or demo) without reporting it.
    fn follow_on(&mut self) {
        self.hidden += 1;
    }

    /// Whether a use of `name` in namespace `ns` that found nothing is a
    /// follow-on error: the item is defined (its name is taken) but was
    /// not built, because its own errors were reported.
    fn defined_but_broken(&self, ns: &'static str, name: &str) -> bool {
        self.defined.contains_key(&(ns, name.to_string()))
    }

    /// Records a name in a namespace; reports a duplicate.
    fn define(&mut self, ns: &'static str, id: &Ident) -> bool {
        match self.defined.get(&(ns, id.name.clone())) {
            Some(&prev) => {
                self.push(
                    Diagnostic::error(
                        "E0103",
                        id.span,
                        format!("the {ns} `{}` is defined twice", id.name),
                    )
                    .with_primary_label("defined again here")
                    .with_label(prev, "first defined here"),
                );
                false
            }
            None => {
                self.defined.insert((ns, id.name.clone()), id.span);
                true
            }
        }
    }

    fn sym(&mut self, name: &str) -> ir::Symbol {
        self.domain.symbols.intern(name)
    }

    /// Resolves a sort name, reporting an unknown one.
    fn sort(&mut self, id: &Ident) -> Option<SortId> {
        if let Some(s) = self.sort_ids.get(&id.name) {
            return Some(*s);
        }
        let mut d = Diagnostic::error("E0201", id.span, format!("unknown sort `{}`", id.name))
            .with_primary_label("not a sort");
        if let Some(near) = closest(&id.name, self.sort_ids.keys().map(String::as_str)) {
            d = d.with_help(format!("a sort with a similar name exists: `{near}`"));
        } else if matches!(
            id.name.as_str(),
            "tool" | "part" | "side" | "end" | "face" | "tube"
        ) {
            d = d.with_help("this sort is declared in the stdlib: add `use std::tools;` or `use std::geometry;`");
        }
        self.push(d);
        None
    }

    fn sort_name(&self, s: SortId) -> String {
        self.domain.name(self.domain.sort(s).name).to_string()
    }

    /// `sub` lies below `sup` (or `sup` is `any`).
    fn subsort(&self, sub: SortId, sup: SortId) -> bool {
        sup == ANY
            || match self.lattice.get(sub.0 as usize) {
                Some(row) => row.get(sup.0 as usize).copied().unwrap_or(false),
                None => self.domain.is_subsort(sub, sup),
            }
    }

    /// Fixes the subsort relation once the sorts are known.
    fn build_lattice(&mut self) {
        self.lattice = self.domain.subsort_matrix();
    }

    /// The declared predicate `name/arity`, if any.
    fn pred_id(&self, name: &str, arity: usize) -> Option<PredId> {
        let s = self.domain.symbols.get(name)?;
        self.preds.get(&(s, arity)).copied()
    }

    /// May the problem that gets index `this` use object `o`? The domain's
    /// objects and the problem's own, not other problems'.
    fn problem_may_use(&self, o: ObjectId, this: usize) -> bool {
        self.problem_locals
            .iter()
            .all(|(p, l)| *l != o || *p == this)
    }

    /// Is `name/arity` defined by clauses without a declaration?
    fn is_implicit(&self, name: &str, arity: usize) -> bool {
        self.domain
            .symbols
            .get(name)
            .is_some_and(|s| self.implicit.contains_key(&(s, arity)))
    }

    fn constant(&self, name: &str) -> Const {
        if let Some(o) = self.objects.get(name) {
            Const::Object(*o)
        } else if self.enum_values.contains_key(name) {
            Const::Enum
        } else {
            Const::Unknown
        }
    }

    /// Does the atom `name` fit sort `s`?
    fn atom_fits(&self, name: &str, s: SortId) -> bool {
        if s == ANY || s == ATOM {
            return true;
        }
        match self.constant(name) {
            Const::Object(o) => self.subsort(self.domain.objects[o.0 as usize].sort, s),
            Const::Enum => self.enum_values[name].iter().any(|e| self.subsort(*e, s)),
            Const::Unknown => false,
        }
    }

    /// The sort a constant atom is known by, for messages.
    fn describe_atom(&self, name: &str) -> String {
        match self.constant(name) {
            Const::Object(o) => format!(
                "`{name}` is {}",
                a(&self.sort_name(self.domain.objects[o.0 as usize].sort))
            ),
            Const::Enum => {
                let sorts: Vec<String> = self.enum_values[name]
                    .iter()
                    .map(|s| format!("`{}`", self.sort_name(*s)))
                    .collect();
                format!("`{name}` is a value of {}", sorts.join(" and "))
            }
            Const::Unknown => format!("`{name}` is not a declared object or value"),
        }
    }
}

/// "a `name`" or "an `name`".
pub(crate) fn a(name: &str) -> String {
    let article = if name.starts_with(['a', 'e', 'i', 'o', 'u']) {
        "an"
    } else {
        "a"
    };
    format!("{article} `{name}`")
}

/// The name in `names` closest to `name` (edit distance ≤ 2), if any.
pub(crate) fn closest<'a>(name: &str, names: impl Iterator<Item = &'a str>) -> Option<&'a str> {
    let mut best: Option<(usize, &str)> = None;
    for n in names {
        if n == name {
            continue;
        }
        let d = edit_distance(name, n);
        if d <= 2 && d < name.len() && best.is_none_or(|(bd, bn)| (d, n) < (bd, bn)) {
            best = Some((d, n));
        }
    }
    best.map(|(_, n)| n)
}

/// The Levenshtein distance between two names, in characters (what
/// "did you mean" suggestions rank by, here and in the query top level).
pub fn edit_distance(a: &str, b: &str) -> usize {
    let a: Vec<char> = a.chars().collect();
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for i in 1..=a.len() {
        let mut cur = vec![i; b.len() + 1];
        for j in 1..=b.len() {
            let cost = usize::from(a[i - 1] != b[j - 1]);
            cur[j] = (prev[j] + 1).min(cur[j - 1] + 1).min(prev[j - 1] + cost);
        }
        prev = cur;
    }
    prev[b.len()]
}
