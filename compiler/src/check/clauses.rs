//! Horn clauses: predicates exist with the right arity, arguments have the
//! right sorts, each variable's uses agree on a sort, singletons are
//! reported; and the shared machinery for checking atoms in actions,
//! problems and hypotheses.

use super::{ANY, ATOM, Checker, Const, INTEGER, NUMBER, STRING};
use crate::ast::{Clause, Item, Term, TermKind};
use crate::builtins;
use crate::diag::{Diagnostic, Severity};
use crate::ir::{self, PredId, SortId};
use crate::span::Span;
use crate::terms::TermLowerer;
use std::collections::HashMap;

/// How names inside an atom are read.
#[derive(Clone, Copy)]
pub(super) enum Mode<'a> {
    /// A clause: variables are variables.
    Clause,
    /// An action schema: lowercase names of parameters are parameters.
    Action(&'a [(String, SortId)]),
    /// A ground atom (problems, demonstrations, examples).
    Ground,
}

/// What a predicate name resolves to.
pub(super) enum Lookup {
    Declared(PredId),
    Builtin,
    Implicit,
    Missing,
}

/// Sorts each variable was used at, in order.
#[derive(Default)]
pub(super) struct VarUses {
    pub uses: Vec<(String, SortId, Span)>,
    /// Variables made one by `X = Y` (their sorts must agree: `flow.rs`).
    pub same: Vec<(String, String)>,
}

impl Checker<'_> {
    pub(super) fn check_clauses(&mut self) {
        let clauses = items_of!(self, Item::Clause);
        // Heads first: predicates defined by clauses alone are implicitly derived.
        for c in &clauses {
            if is_directive(c) {
                continue;
            }
            if let Some((name, arity)) = callable(&c.head) {
                let key = (self.domain.symbols.intern(name), arity);
                if builtins::is_builtin(name, arity) {
                    self.err(
                        "E0306",
                        c.head.span,
                        format!("`{name}/{arity}` is a built-in predicate and cannot be redefined"),
                    );
                } else if !self.preds.contains_key(&key) {
                    self.implicit.entry(key).or_insert(c.head.span);
                }
            }
        }
        for c in clauses {
            if is_directive(c) {
                self.push(
                    Diagnostic::error(
                        "E0307",
                        c.span,
                        "directives (`:- goal.`) are not part of faber",
                    )
                    .with_help("state facts and rules as clauses; run goals with `faber query`"),
                );
                continue;
            }
            if let Some(clause) = self.clause(c, true, None) {
                self.domain.clauses.push(clause);
            }
        }
        let facts: Vec<ir::Term> = self
            .domain
            .tools
            .iter()
            .flat_map(|t| t.facts.clone())
            .collect();
        for f in facts {
            self.domain.clauses.push(ir::Clause {
                head: f,
                body: Vec::new(),
                var_names: vec![],
                span: None,
            });
        }
    }

    /// Checks one clause and lowers it. `head_pred`, when given, is the
    /// predicate the head must be (hypotheses).
    pub(super) fn clause(
        &mut self,
        c: &Clause,
        singletons: bool,
        head_pred: Option<&str>,
    ) -> Option<ir::Clause> {
        let before = self.error_count();
        let mut uses = VarUses::default();
        match callable(&c.head) {
            None => {
                if let Some(d) = crate::prolog::head_error(&c.head) {
                    self.push(d);
                }
                return None;
            }
            Some((name, arity)) => {
                if let Some(want) = head_pred
                    && name != want
                {
                    self.err(
                        "E0721",
                        c.head.span,
                        format!(
                            "this clause defines `{name}`, but the hypothesis is about `{want}`"
                        ),
                    );
                }
                match self.lookup(name, arity, c.head.span, true) {
                    Lookup::Declared(p) => {
                        if self.domain.pred(p).kind == ir::PredKind::Spatial {
                            self.push(
                                Diagnostic::error(
                                    "E0303",
                                    c.head.span,
                                    format!("`{name}/{arity}` is spatial: it is defined by constraints, not clauses"),
                                )
                                .with_help("give its meaning in the `spatial` declaration's `{ … }` block"),
                            );
                        } else {
                            self.atom_args(p, args_of(&c.head), Mode::Clause, &mut uses);
                        }
                    }
                    Lookup::Builtin | Lookup::Implicit | Lookup::Missing => {}
                }
            }
        }
        if let Some(b) = &c.body {
            self.goal(b, &mut uses);
        }
        self.infer(&uses);
        if singletons {
            self.singletons(c);
        }
        if self.error_count() > before {
            return None;
        }
        let mut lw = TermLowerer::new(&mut self.domain.symbols);
        let head = lw.lower(&c.head);
        let body = match &c.body {
            Some(b) => lw.lower_body(b),
            None => Vec::new(),
        };
        Some(ir::Clause {
            head,
            body,
            var_names: lw.finish(),
            span: Some(c.span),
        })
    }

    /// Checks a query goal as a clause body (see [`super::check_goal`]):
    /// no head, and no singleton warnings, since a query's variables are
    /// there to be answered.
    pub(super) fn query_goal(&mut self, goal: &Term) {
        let mut uses = VarUses::default();
        self.goal(goal, &mut uses);
        self.infer(&uses);
    }

    /// The errors so far, follow-on errors (not reported) included.
    pub(super) fn error_count(&self) -> usize {
        self.diags
            .iter()
            .filter(|d| d.severity == Severity::Error)
            .count()
            + self.hidden
    }

    /// Checks a goal of a clause body.
    pub(super) fn goal(&mut self, t: &Term, uses: &mut VarUses) {
        crate::terms::with_stack(|| {
            match &t.kind {
                TermKind::Var(_) | TermKind::Anon => {}
                // The reader's conjunction of any length: one `,`, a goal per
                // argument (checked in a loop, not by recursion down a chain).
                TermKind::Compound { functor, args } if functor == "," && args.len() > 2 => {
                    for a in args {
                        self.goal(a, uses);
                    }
                }
                TermKind::Atom(_) | TermKind::Compound { .. } => {
                    let Some((name, arity)) = callable(t) else {
                        return;
                    };
                    match self.lookup(name, arity, t.span, false) {
                        Lookup::Declared(p) => self.atom_args(p, args_of(t), Mode::Clause, uses),
                        Lookup::Builtin => {
                            self.builtin_flow(name, args_of(t), uses);
                            let goals = builtins::goal_args(name, arity);
                            for (i, a) in args_of(t).iter().enumerate() {
                                if goals.contains(&i) {
                                    self.goal(a, uses);
                                }
                            }
                        }
                        Lookup::Implicit | Lookup::Missing => {}
                    }
                }
                _ => {
                    self.err(
                        "E0305",
                        t.span,
                        "this is not a goal: numbers, strings and lists cannot be called",
                    )
                    .primary_label = "not callable".into();
                }
            }
        })
    }

    /// Resolves `name/arity`, reporting an unknown predicate.
    pub(super) fn lookup(&mut self, name: &str, arity: usize, span: Span, is_head: bool) -> Lookup {
        if let Some(p) = self.pred_id(name, arity) {
            return Lookup::Declared(p);
        }
        if builtins::is_builtin(name, arity) {
            return Lookup::Builtin;
        }
        if self.is_implicit(name, arity) {
            return Lookup::Implicit;
        }
        if builtins::is_library(name, arity) {
            return Lookup::Builtin;
        }
        if is_head {
            return Lookup::Implicit;
        }
        let sym = self.domain.symbols.get(name);
        let mut arities: Vec<usize> = self
            .preds
            .keys()
            .chain(self.implicit.keys())
            .filter(|(n, _)| Some(*n) == sym)
            .map(|(_, a)| *a)
            .collect();
        arities.sort_unstable();
        arities.dedup();
        if !arities.is_empty() {
            let list: Vec<String> = arities.iter().map(|a| format!("`{name}/{a}`")).collect();
            self.push(
                Diagnostic::error(
                    "E0304",
                    span,
                    format!(
                        "`{name}` takes {}, found {arity} argument{}",
                        plural_args(&arities),
                        if arity == 1 { "" } else { "s" }
                    ),
                )
                .with_primary_label(format!(
                    "{arity} argument{}",
                    if arity == 1 { "" } else { "s" }
                ))
                .with_note(format!("defined: {}", list.join(", "))),
            );
            return Lookup::Missing;
        }
        let mut d = Diagnostic::error("E0302", span, format!("unknown predicate `{name}/{arity}`"))
            .with_primary_label("not declared or defined");
        let names: Vec<String> = self
            .preds
            .keys()
            .chain(self.implicit.keys())
            .map(|(n, _)| self.domain.name(*n).to_string())
            .collect();
        if let Some(n) = super::closest(name, names.iter().map(String::as_str)) {
            d = d.with_help(format!("a predicate with a similar name exists: `{n}`"));
        } else {
            d = d.with_help(format!(
                "declare it (`derived {name}(…);`) or define it with clauses"
            ));
        }
        self.push(d);
        Lookup::Missing
    }

    /// Checks the arguments of an atom of a declared predicate against its sorts.
    pub(super) fn atom_args(&mut self, p: PredId, args: &[Term], mode: Mode, uses: &mut VarUses) {
        for (i, a) in args.iter().enumerate() {
            let Some(&s) = self.domain.pred(p).args.get(i) else {
                break;
            };
            // Variables of clauses, the common case, need no names for messages.
            if let (TermKind::Var(v), Mode::Clause) = (&a.kind, mode) {
                uses.uses.push((v.clone(), s, a.span));
                continue;
            }
            if matches!((&a.kind, mode), (TermKind::Anon, Mode::Clause)) {
                continue;
            }
            let pname = self.domain.name(self.domain.pred(p).name).to_string();
            self.arg(a, s, mode, uses, &pname, i);
        }
    }

    /// Checks one argument against its expected sort.
    pub(super) fn arg(
        &mut self,
        a: &Term,
        s: SortId,
        mode: Mode,
        uses: &mut VarUses,
        pred: &str,
        index: usize,
    ) {
        // The common cases first, before any message is built.
        match (&a.kind, mode) {
            (TermKind::Var(v), Mode::Clause) => return uses.uses.push((v.clone(), s, a.span)),
            (TermKind::Anon, Mode::Clause) => return,
            (TermKind::Atom(name), Mode::Clause | Mode::Ground) if self.atom_fits(name, s) => {
                return;
            }
            _ => {}
        }
        let want = self.sort_name(s);
        let want_a = super::a(&want);
        let at = || format!("argument {} of `{pred}` is {want_a}", index + 1);
        match (&a.kind, mode) {
            (TermKind::Var(v), Mode::Clause) => uses.uses.push((v.clone(), s, a.span)),
            (TermKind::Anon, Mode::Clause) => {}
            (TermKind::Var(v), Mode::Action(_)) => {
                self.err(
                    "E0602",
                    a.span,
                    format!("`{v}` is a variable; actions name their parameters"),
                )
                .help = Some(format!(
                    "declare it as a parameter (`{}: {want}`) and write it in lowercase",
                    v.to_lowercase()
                ));
            }
            (TermKind::Var(_) | TermKind::Anon, _) => {
                self.err(
                    "E0610",
                    a.span,
                    "this atom must be ground, but holds a variable",
                );
            }
            (TermKind::Atom(name), Mode::Action(params))
                if params.iter().any(|(n, _)| n == name) =>
            {
                let Some((_, ps)) = params.iter().find(|(n, _)| n == name) else {
                    return;
                };
                let ps = *ps;
                if !self.subsort(ps, s) && !self.subsort(s, ps) {
                    let have_a = super::a(&self.sort_name(ps));
                    self.err(
                        "E0206",
                        a.span,
                        format!("the parameter `{name}` is {have_a}, but {}", at()),
                    );
                }
            }
            (TermKind::Atom(name), _) => {
                if self.atom_fits(name, s) {
                    return;
                }
                if self.constant(name) == Const::Unknown && self.broken.contains(name) {
                    self.follow_on();
                    return;
                }
                if self.constant(name) == Const::Unknown {
                    // where an enumerated sort is expected, the name is a value
                    let what = match self.domain.sort(s).values {
                        Some(_) => "value",
                        None => "object",
                    };
                    let mut d =
                        Diagnostic::error("E0205", a.span, format!("unknown {what} `{name}`"))
                            .with_primary_label(format!("expected {want_a}"));
                    let names: Vec<String> = self
                        .objects
                        .keys()
                        .chain(self.enum_values.keys())
                        .cloned()
                        .collect();
                    if let Some(n) = super::closest(name, names.iter().map(String::as_str)) {
                        d = d.with_help(format!(
                            "an object or value with a similar name exists: `{n}`"
                        ));
                    } else if let Some(values) = &self.domain.sort(s).values {
                        let values: Vec<String> = values
                            .iter()
                            .map(|v| format!("`{}`", self.domain.name(*v)))
                            .collect();
                        d = d.with_help(format!("`{want}` is one of {}", values.join(", ")));
                    } else if let Mode::Action(_) = mode {
                        d = d.with_help(
                            "parameters must be declared in the action's parameter list",
                        );
                    }
                    self.push(d);
                } else {
                    let desc = self.describe_atom(name);
                    self.err("E0206", a.span, format!("{desc}, but {}", at()));
                }
            }
            (TermKind::Int(_), _) if s == ANY || self.subsort(INTEGER, s) => {}
            (TermKind::Float(_), _) if s == ANY || self.subsort(NUMBER, s) => {}
            (TermKind::Str(_), _) if s == ANY || s == STRING => {}
            (TermKind::Compound { .. } | TermKind::List { .. }, _) if s == ANY => {}
            (TermKind::Compound { .. } | TermKind::List { .. }, _) if s == ATOM => {
                self.err(
                    "E0206",
                    a.span,
                    format!("a compound term is not an atom, but {}", at()),
                );
            }
            (kind, _) => {
                let what = match kind {
                    TermKind::Int(_) => "an integer",
                    TermKind::Float(_) => "a float",
                    TermKind::Str(_) => "a string",
                    TermKind::List { .. } => "a list",
                    _ => "a compound term",
                };
                self.err(
                    "E0206",
                    a.span,
                    format!("{what} cannot be {want_a}, but {}", at()),
                );
            }
        }
    }

    /// Each variable's uses must agree on one sort.
    pub(super) fn infer(&mut self, uses: &VarUses) {
        let mut cur: HashMap<&str, (SortId, Span)> = HashMap::new();
        let mut reported: Vec<&str> = vec![];
        let rep = super::flow::representatives(&uses.same);
        for (v, s, span) in &uses.uses {
            if *s == ANY {
                continue;
            }
            // One key for the variables `X = Y` made one; the message names the one used here.
            let (name, v) = (v, rep.get(v).unwrap_or(v));
            match cur.get(v.as_str()).copied() {
                None => {
                    cur.insert(v, (*s, *span));
                }
                Some((c, cspan)) => {
                    if self.subsort(*s, c) {
                        cur.insert(v, (*s, *span));
                    } else if self.subsort(c, *s) {
                    } else if let Some(m) = self.common_subsort(c, *s) {
                        cur.insert(v, (m, *span));
                    } else if !reported.contains(&v.as_str()) {
                        reported.push(v);
                        let (cn, sn) = (self.sort_name(c), self.sort_name(*s));
                        let (cn_a, sn_a) = (super::a(&cn), super::a(&sn));
                        self.push(
                            Diagnostic::error(
                                "E0204",
                                *span,
                                format!("the variable `{name}` cannot be both {cn_a} and {sn_a}"),
                            )
                            .with_primary_label(format!("used as {sn_a} here"))
                            .with_label(cspan, format!("used as {cn_a} here"))
                            .with_note(format!("no sort lies below both `{cn}` and `{sn}`")),
                        );
                    }
                }
            }
        }
    }

    fn common_subsort(&self, a: SortId, b: SortId) -> Option<SortId> {
        (0..self.domain.sorts.len() as u32)
            .map(SortId)
            .find(|x| self.subsort(*x, a) && self.subsort(*x, b))
    }

    fn singletons(&mut self, c: &Clause) {
        let mut seen: Vec<(String, usize, Span)> = vec![];
        walk_vars(&c.head, &mut seen);
        if let Some(b) = &c.body {
            walk_vars(b, &mut seen);
        }
        for (v, n, span) in seen {
            if n == 1 && !v.starts_with('_') {
                self.push(
                    Diagnostic::warning(
                        "W0001",
                        span,
                        format!("the variable `{v}` appears only once"),
                    )
                    .with_help(format!(
                        "write `_` or `_{v}` if it is meant to be anonymous"
                    )),
                );
            }
        }
    }
}

/// Counts each variable's occurrences, in order of first occurrence
/// (without recursion: a term may be a chain of any length).
fn walk_vars(t: &Term, seen: &mut Vec<(String, usize, Span)>) {
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        match &t.kind {
            TermKind::Var(v) => match seen.iter_mut().find(|(n, _, _)| n == v) {
                Some(e) => e.1 += 1,
                None => seen.push((v.clone(), 1, t.span)),
            },
            TermKind::Compound { args, .. } => stack.extend(args.iter().rev()),
            TermKind::List { items, tail } => {
                stack.extend(tail.as_deref());
                stack.extend(items.iter().rev());
            }
            _ => {}
        }
    }
}

fn plural_args(arities: &[usize]) -> String {
    let words: Vec<String> = arities.iter().map(|a| a.to_string()).collect();
    let n = words.join(" or ");
    if arities == [1] {
        format!("{n} argument")
    } else {
        format!("{n} arguments")
    }
}

fn is_directive(c: &Clause) -> bool {
    matches!(&c.head.kind, TermKind::Atom(a) if a == ":-")
        && c.body.is_some()
        && c.head.span == c.span
}

/// The name and arity of a callable term.
pub(super) fn callable(t: &Term) -> Option<(&str, usize)> {
    match &t.kind {
        TermKind::Atom(a) => Some((a, 0)),
        TermKind::Compound { functor, args } => Some((functor, args.len())),
        _ => None,
    }
}

/// The arguments of a callable term.
pub(super) fn args_of(t: &Term) -> &[Term] {
    match &t.kind {
        TermKind::Compound { args, .. } => args,
        _ => &[],
    }
}
