//! Behaviours and STRIPS action schemas: typed parameters, preconditions,
//! add and delete effects (never structural, never built-in), and the
//! behaviour calls of `does:` with their `solve` targets.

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
                                .with_help(format!("declare `{name}` as `derived` if actions change it")),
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
        lw.lower(&renamed)
    }
}

/// Parameters are lowercase atoms in source; they become variables named
/// `%name` (a name no source variable can have) before lowering.
fn rename_params(t: &Term, params: &[(String, SortId)]) -> Term {
    let kind = match &t.kind {
        TermKind::Atom(a) if params.iter().any(|(n, _)| n == a) => TermKind::Var(format!("%{a}")),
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
}
