//! Behaviours and STRIPS action schemas: typed parameters, preconditions,
//! add and delete effects (never structural, never derived, never
//! built-in), and the behaviour calls of `does:` with their `solve`
//! targets. Then the rules of derived predicates as the planner sees them:
//! a fluent has no rules, and negation among derived predicates is
//! stratified (PDDL's axioms).

use super::clauses::{Lookup, Mode, VarUses, args_of, callable};
use super::{Checker, POSE};
use crate::ast::{ActionDecl, CallArg, Item, Term, TermKind};
use crate::diag::Diagnostic;
use crate::ir::{self, SortId};
use crate::terms::TermLowerer;

impl Checker<'_> {
    pub(super) fn collect_behaviours(&mut self) {
        let decls = items_of!(self, Item::Behaviour);
        for b in decls {
            if !self.define("behaviour", &b.name) {
                continue;
            }
            let params = b
                .params
                .iter()
                .map(|p| self.sort(&p.sort).unwrap_or(super::ANY))
                .collect();
            let name = self.sym(&b.name.name);
            self.behaviours
                .insert(b.name.name.clone(), self.domain.behaviours.len());
            self.domain.behaviours.push(ir::BehaviourDef {
                name,
                params,
                span: Some(b.name.span),
            });
        }
    }

    pub(super) fn check_actions(&mut self) {
        let decls = items_of!(self, Item::Action);
        for a in decls {
            if !self.define("action", &a.name) {
                continue;
            }
            if let Some(schema) = self.action(a) {
                self.actions
                    .insert(a.name.name.clone(), self.domain.actions.len());
                self.domain.actions.push(schema);
            }
        }
        self.check_rules();
    }

    /// The rules as the planner evaluates them: a fluent (changed by
    /// actions) is not defined by rules (`E0612`), and no derived predicate
    /// depends on itself through a negation (`E0613`), so that the rules
    /// have one meaning in every state, computed stratum by stratum.
    fn check_rules(&mut self) {
        let d = &self.domain;
        let kind = |f: ir::Symbol, n: usize| {
            d.predicates
                .iter()
                .find(|p| p.name == f && p.args.len() == n)
                .map(|p| p.kind)
        };
        let mut found = vec![];
        let mut edges: Vec<(Key, Key, bool)> = vec![];
        for c in &d.clauses {
            let Some(head) = ir_functor(&c.head) else {
                continue;
            };
            let is_fact = c.is_fact();
            match kind(head.0, head.1) {
                Some(ir::PredKind::Fluent) if !is_fact => {
                    let Some(span) = c.span else { continue };
                    found.push(Diagnostic::error(
                        "E0612",
                        span,
                        format!("`{}` is a fluent: it cannot be defined by a rule", d.name(head.0)),
                    )
                    .with_note("actions change fluents; rules define derived predicates, evaluated in every state")
                    .with_help(format!("declare `{}` as `derived`, or give the rule's head another derived predicate", d.name(head.0))));
                }
                Some(ir::PredKind::Derived) => {
                    let mut body = vec![];
                    for g in &c.body {
                        body_atoms(d, g, false, &mut body);
                    }
                    for (b, negated) in body {
                        if kind(b.0, b.1) == Some(ir::PredKind::Derived) {
                            edges.push((head, b, negated));
                        }
                    }
                }
                _ => {}
            }
        }
        for (head, b, _) in negative_cycles(&edges) {
            let Some(span) = d
                .predicates
                .iter()
                .find(|p| (p.name, p.args.len()) == head)
                .and_then(|p| p.span)
            else {
                continue;
            };
            found.push(
                Diagnostic::error(
                    "E0613",
                    span,
                    format!(
                        "the rules of `{}` depend on `{}` through a negation, and it on them: they are not stratified",
                        d.name(head.0),
                        d.name(b.0)
                    ),
                )
                .with_note("a derived predicate may use `not` only on predicates that do not depend on it, so that every state gives it one meaning")
                .with_help("rewrite the rules so that no predicate depends negatively on itself"),
            );
        }
        for f in found {
            self.push(f);
        }
    }

    fn action(&mut self, a: &ActionDecl) -> Option<ir::ActionSchema> {
        let before = self.error_count();
        let mut params: Vec<(String, SortId)> = vec![];
        for p in &a.params {
            let Some(n) = &p.name else {
                self.err("E0601", p.sort.span, "parameters of an action need names")
                    .help = Some(format!("write `x: {}`", p.sort.name));
                continue;
            };
            if params.iter().any(|(m, _)| *m == n.name) {
                self.err(
                    "E0103",
                    n.span,
                    format!("the parameter `{}` is declared twice", n.name),
                );
                continue;
            }
            let s = self.sort(&p.sort).unwrap_or(super::ANY);
            params.push((n.name.clone(), s));
        }
        let mut uses = VarUses::default();
        for l in &a.pre {
            self.schema_atom(&l.term, &params, &mut uses, false);
        }
        for (list, what) in [(&a.add, "add"), (&a.del, "delete")] {
            for t in list {
                self.schema_atom(t, &params, &mut uses, true);
                if let Some((name, arity)) = callable(t) {
                    if let Some(p) = self.pred_id(name, arity) {
                        if self.domain.pred(p).kind == ir::PredKind::Structural {
                            self.push(
                                Diagnostic::error(
                                    "E0603",
                                    t.span,
                                    format!("`{name}` is structural: actions cannot {what} it"),
                                )
                                .with_note("structural facts describe what objects are; no action changes them")
                                .with_help(format!("declare `{name}` as `fluent` if actions change it")),
                            );
                        } else if self.domain.pred(p).kind == ir::PredKind::Derived {
                            self.push(
                                Diagnostic::error(
                                    "E0611",
                                    t.span,
                                    format!("`{name}` is derived: actions cannot {what} it"),
                                )
                                .with_note("a derived predicate is defined by its rules and evaluated in every state; it holds exactly when a rule derives it")
                                .with_help(format!("declare `{name}` as `fluent` if actions change it, or change what its rules read")),
                            );
                        }
                    } else if crate::builtins::is_builtin(name, arity) {
                        self.err(
                            "E0604",
                            t.span,
                            format!("the built-in `{name}/{arity}` cannot be an effect"),
                        );
                    }
                }
            }
        }
        let mut does = vec![];
        for c in &a.does {
            let Some(&bi) = self.behaviours.get(&c.name.name) else {
                let mut d = Diagnostic::error(
                    "E0605",
                    c.name.span,
                    format!("unknown behaviour `{}`", c.name.name),
                );
                if let Some(n) =
                    super::closest(&c.name.name, self.behaviours.keys().map(String::as_str))
                {
                    d = d.with_help(format!("a behaviour with a similar name exists: `{n}`"));
                } else {
                    d = d.with_help(format!("declare it: `behaviour {}(…);`", c.name.name));
                }
                self.push(d);
                continue;
            };
            let bsorts = self.domain.behaviours[bi].params.clone();
            if bsorts.len() != c.args.len() {
                let mut d = Diagnostic::error(
                    "E0606",
                    c.span,
                    format!(
                        "the behaviour `{}` takes {} argument{}, found {}",
                        c.name.name,
                        bsorts.len(),
                        if bsorts.len() == 1 { "" } else { "s" },
                        c.args.len()
                    ),
                );
                if let Some(s) = self.domain.behaviours[bi].span {
                    d = d.with_label(s, "declared here");
                }
                self.push(d);
                continue;
            }
            let mut args = vec![];
            for (arg, s) in c.args.iter().zip(bsorts) {
                match arg {
                    CallArg::Solve(t, span) => {
                        if s != POSE {
                            let sn_a = super::a(&self.sort_name(s));
                            self.err(
                                "E0607",
                                *span,
                                format!("`solve` gives a `pose`, but this argument is {sn_a}"),
                            );
                        }
                        self.schema_atom(t, &params, &mut uses, false);
                        args.push(ir::BehaviourArg::Solve(self.lower_schema(t, &params)));
                    }
                    CallArg::Term(t) => {
                        if s == POSE {
                            self.err(
                                "E0607",
                                t.span,
                                "this argument is a `pose`: give it as `solve literal`",
                            );
                        } else {
                            let bname = c.name.name.clone();
                            self.arg(t, s, Mode::Action(&params), &mut uses, &bname, 0);
                        }
                        args.push(ir::BehaviourArg::Term(self.lower_schema(t, &params)));
                    }
                }
            }
            does.push(ir::BehaviourCall {
                behaviour: self.sym(&c.name.name),
                args,
            });
        }
        if self.error_count() > before {
            return None;
        }
        let pre = a
            .pre
            .iter()
            .map(|l| {
                let (positive, atom) = self.schema_literal(&l.term, l.negated, &params);
                ir::Literal { positive, atom }
            })
            .collect();
        let add = a
            .add
            .iter()
            .map(|t| self.lower_schema(t, &params))
            .collect();
        let del = a
            .del
            .iter()
            .map(|t| self.lower_schema(t, &params))
            .collect();
        Some(ir::ActionSchema {
            name: self.sym(&a.name.name),
            params: params
                .iter()
                .map(|(n, s)| ir::Param {
                    name: self.domain.symbols.intern(n),
                    sort: *s,
                })
                .collect(),
            pre,
            add,
            del,
            does,
            span: Some(a.span),
        })
    }

    /// Checks an atom of an action (precondition, effect or `solve` target).
    fn schema_atom(
        &mut self,
        t: &Term,
        params: &[(String, SortId)],
        uses: &mut VarUses,
        effect: bool,
    ) {
        let Some((name, arity)) = callable(t) else {
            self.err("E0305", t.span, "expected an atom such as `p(x)`");
            return;
        };
        if !effect && arity == 2 && (name == "=" || name == "\\=") {
            for a in args_of(t) {
                self.arg(a, super::ANY, Mode::Action(params), uses, name, 0);
            }
            return;
        }
        match self.lookup(name, arity, t.span, false) {
            Lookup::Declared(p) => self.atom_args(p, args_of(t), Mode::Action(params), uses),
            // An effect on a built-in is reported once, as E0604, by the caller.
            Lookup::Builtin if effect => {}
            Lookup::Builtin => {
                self.err(
                    "E0608",
                    t.span,
                    format!("the built-in `{name}/{arity}` cannot appear in an action"),
                )
                .help = Some(
                    "preconditions are atoms of declared predicates, `x = y` or `x \\= y`".into(),
                );
            }
            Lookup::Implicit | Lookup::Missing => {}
        }
    }

    /// Lowers a literal of an action; `x \= y` becomes a negated `=`.
    fn schema_literal(
        &mut self,
        t: &Term,
        negated: bool,
        params: &[(String, SortId)],
    ) -> (bool, ir::Term) {
        if let TermKind::Compound { functor, args } = &t.kind
            && functor == "\\="
            && args.len() == 2
        {
            let eq = Term {
                kind: TermKind::Compound {
                    functor: "=".into(),
                    args: args.clone(),
                },
                span: t.span,
            };
            return (negated, self.lower_schema(&eq, params));
        }
        (!negated, self.lower_schema(t, params))
    }

    /// Lowers a term of an action: parameter `i` becomes `Var(i)`.
    pub(super) fn lower_schema(&mut self, t: &Term, params: &[(String, SortId)]) -> ir::Term {
        let renamed = rename_params(t, params);
        let mut lw = TermLowerer::new(&mut self.domain.symbols);
        for (n, _) in params {
            lw.bind(&format!("%{n}"));
        }
        let lowered = lw.lower(&renamed);
        crate::terms::drop_term(renamed);
        lowered
    }
}

/// Parameters are lowercase atoms in source; they become variables named
/// `%name` (a name no source variable can have) before lowering.
fn rename_params(t: &Term, params: &[(String, SortId)]) -> Term {
    crate::terms::with_stack(|| {
        let kind = match &t.kind {
            TermKind::Atom(a) if params.iter().any(|(n, _)| n == a) => {
                TermKind::Var(format!("%{a}"))
            }
            TermKind::Compound { functor, args } => TermKind::Compound {
                functor: functor.clone(),
                args: args.iter().map(|a| rename_params(a, params)).collect(),
            },
            TermKind::List { items, tail } => TermKind::List {
                items: items.iter().map(|a| rename_params(a, params)).collect(),
                tail: tail.as_ref().map(|t| Box::new(rename_params(t, params))),
            },
            k => k.clone(),
        };
        Term { kind, span: t.span }
    })
}

/// A predicate as name and arity.
type Key = (ir::Symbol, usize);

fn ir_functor(t: &ir::Term) -> Option<Key> {
    match t {
        ir::Term::Atom(a) => Some((*a, 0)),
        ir::Term::Compound(f, args) => Some((*f, args.len())),
        _ => None,
    }
}

/// The atoms a rule body calls, each with whether it is under a negation
/// (`not`, `\+`, or the condition of `->`).
fn body_atoms(d: &ir::Domain, t: &ir::Term, negated: bool, out: &mut Vec<(Key, bool)>) {
    crate::terms::with_stack(|| {
        let Some((f, n)) = ir_functor(t) else {
            return;
        };
        let args: &[ir::Term] = match t {
            ir::Term::Compound(_, a) => a,
            _ => &[],
        };
        match (d.name(f), n) {
            ("," | ";", 2) => {
                body_atoms(d, &args[0], negated, out);
                body_atoms(d, &args[1], negated, out);
            }
            ("->", 2) => {
                body_atoms(d, &args[0], true, out);
                body_atoms(d, &args[1], negated, out);
            }
            ("\\+" | "not", 1) => body_atoms(d, &args[0], true, out),
            _ => out.push(((f, n), negated)),
        }
    })
}

/// The negative edges `head → b` that lie on a cycle of the dependency
/// graph: each is a violation of stratification, reported once per head.
fn negative_cycles(edges: &[(Key, Key, bool)]) -> Vec<(Key, Key, bool)> {
    // A body repeats a call as often as it is written (a chain of 200,000
    // `->` is as many edges): the graph keeps each edge once, in order, so
    // the walk is linear in the distinct edges, not quadratic in the text.
    let mut seen_edges = std::collections::HashSet::new();
    let unique: Vec<(Key, Key, bool)> = edges
        .iter()
        .copied()
        .filter(|e| seen_edges.insert(*e))
        .collect();
    let mut next: std::collections::HashMap<Key, Vec<Key>> = std::collections::HashMap::new();
    for &(h, b, _) in &unique {
        let v = next.entry(h).or_default();
        if !v.contains(&b) {
            v.push(b);
        }
    }
    let reaches = |from: Key, to: Key| {
        let mut seen = std::collections::HashSet::from([from]);
        let mut stack = vec![from];
        while let Some(x) = stack.pop() {
            if x == to {
                return true;
            }
            for &b in next.get(&x).into_iter().flatten() {
                if seen.insert(b) {
                    stack.push(b);
                }
            }
        }
        false
    };
    let mut out: Vec<(Key, Key, bool)> = vec![];
    for &(h, b, neg) in &unique {
        if neg && !out.iter().any(|(oh, _, _)| *oh == h) && reaches(b, h) {
            out.push((h, b, neg));
        }
    }
    out
}
