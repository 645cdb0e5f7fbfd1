//! Read PDDL ([`model`](super::model)) → faber's untyped [`ast::Module`].
//!
//! The module is what `faber pddl import` prints (through [`crate::print`])
//! and what the checker turns into the same IR as [`super::lower`] gives.
//! Spans point into the PDDL files, so a checker error on an imported module
//! still lands at the PDDL text. PDDL types become `sort t <: parent;`
//! (`object` is faber's root sort), constants and objects `object a, b: t;`,
//! static predicates `structural`, fluents `fluent`, `(= a b)` and
//! `(not (= a b))` become `a = b` and `a \= b`. Derived predicates become
//! `derived` declarations, each followed by its clauses (one per normalised
//! rule, `not` as `\+`, variables named after the PDDL ones, capitalised,
//! `_`-prefixed where used once); the helpers the reader made for
//! quantified or disjunctive conditions are named after the action or
//! predicate they serve (`perform_trans_some_not_1`: some queue is not
//! settled), and a goal's helpers (`PROBLEM_some_not_1`) stand before its problem. Every rename (mangled names,
//! parameters renamed because a constant has the same name) is listed in
//! [`Imported::renames`] and in [`Imported::header`], comment lines to
//! print above the module.

use super::model::{self, Arg, Atom, Lit, Name, PredSig, Rule, Typed};
use crate::ast::{
    ActionDecl, Clause, Ident, Item, Literal, Module, ObjectDecl, Param, PredDecl, PredKind,
    ProblemDecl, SortDecl, Term, TermKind,
};
use crate::span::{FileId, Span};

/// An imported module with the renames it needed.
#[derive(Debug, Clone, PartialEq)]
pub struct Imported {
    /// The module.
    pub module: Module,
    /// `(PDDL name, faber name)` for every name that changed, in order.
    pub renames: Vec<(String, String)>,
    /// Comment lines saying where the module came from and listing the
    /// renames, to print above the module (`%` lines, each ending in `\n`).
    pub header: String,
}

fn ident(n: &Name) -> Ident {
    Ident {
        name: n.name.clone(),
        span: n.span,
    }
}

struct Conv<'a> {
    renames: Vec<(String, String)>,
    params: Vec<String>,
    domain: &'a model::Domain,
}

impl Conv<'_> {
    fn note(&mut self, n: &Name) {
        let orig = n.original.trim_start_matches('?');
        if orig != n.name && !self.renames.iter().any(|(o, _)| o == orig) {
            self.renames.push((orig.to_string(), n.name.clone()));
        }
    }

    fn arg(&mut self, a: &Arg) -> Term {
        match a {
            Arg::Param(i, span) => Term {
                kind: TermKind::Atom(self.params.get(*i).cloned().unwrap_or_default()),
                span: *span,
            },
            Arg::Const(n) => {
                self.note(n);
                Term {
                    kind: TermKind::Atom(n.name.clone()),
                    span: n.span,
                }
            }
        }
    }

    fn atom(&mut self, a: &Atom, negated_eq: bool) -> Term {
        if a.pred.name != "=" {
            self.note(&a.pred);
        }
        let args: Vec<Term> = a.args.iter().map(|x| self.arg(x)).collect();
        let kind = if args.is_empty() {
            TermKind::Atom(a.pred.name.clone())
        } else {
            let functor = if a.pred.name == "=" && negated_eq {
                "\\=".to_string()
            } else {
                a.pred.name.clone()
            };
            TermKind::Compound { functor, args }
        };
        Term { kind, span: a.span }
    }

    fn lit(&mut self, l: &Lit) -> Literal {
        let is_eq = l.atom.pred.name == "=";
        Literal {
            negated: !l.positive && !is_eq,
            term: self.atom(&l.atom, is_eq && !l.positive),
            span: l.span,
        }
    }

    fn objects(&mut self, list: &[Typed], span: Span) -> Vec<ObjectDecl> {
        let mut out: Vec<ObjectDecl> = Vec::new();
        for t in list {
            self.note(&t.name);
            match out.last_mut() {
                Some(d) if d.sort.name == t.ty.name => {
                    d.names.push(ident(&t.name));
                    d.span = d.span.to(t.name.span);
                }
                _ => out.push(ObjectDecl {
                    names: vec![ident(&t.name)],
                    sort: ident(&t.ty),
                    span: if t.name.span.file == span.file {
                        t.name.span.to(t.ty.span)
                    } else {
                        span
                    },
                }),
            }
        }
        out
    }

    /// Parameter names that are legal and distinct from every constant.
    fn param_names(&mut self, params: &[Typed]) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for p in params {
            let mut n = p.name.name.clone();
            while self.domain.constants.iter().any(|c| c.name.name == n) || out.contains(&n) {
                n.push('_');
            }
            let orig = p.name.original.trim_start_matches('?').to_string();
            let var = format!("?{orig}");
            if n != orig && !self.renames.iter().any(|(o, f)| *o == var && *f == n) {
                self.renames.push((var, n.clone()));
            }
            out.push(n);
        }
        out
    }
}

/// The faber variable name of each of a rule's variables: the PDDL name
/// capitalised (`?pt` is `Pt`), made distinct, with a `_` prefix where the
/// rule uses it once (a head argument counts as one use).
pub fn var_names(r: &Rule) -> Vec<String> {
    let mut out: Vec<String> = Vec::new();
    for (i, v) in r.vars.iter().enumerate() {
        let mut n = v.name.name.clone();
        if let Some(c) = n.get(..1) {
            n = c.to_ascii_uppercase() + &n[1..];
        }
        let uses = r
            .body
            .iter()
            .flat_map(|l| &l.atom.args)
            .filter(|a| matches!(a, Arg::Param(k, _) if *k == i))
            .count()
            + usize::from(i < r.arity);
        if uses < 2 {
            n.insert(0, '_');
        }
        let base = n.clone();
        let mut k = 1;
        while out.contains(&n) {
            k += 1;
            n = format!("{base}{k}");
        }
        out.push(n);
    }
    out
}

impl Conv<'_> {
    fn pred_decl(&mut self, p: &PredSig) -> PredDecl {
        self.note(&p.name);
        let names = self.param_names(&p.params);
        PredDecl {
            kind: if p.derived {
                PredKind::Derived
            } else if p.is_static {
                PredKind::Structural
            } else {
                PredKind::Fluent
            },
            name: ident(&p.name),
            params: p
                .params
                .iter()
                .zip(names)
                .map(|(t, n)| Param {
                    name: Some(Ident {
                        name: n,
                        span: t.name.span,
                    }),
                    sort: ident(&t.ty),
                })
                .collect(),
            tolerance: None,
            body: None,
            span: p.name.span,
        }
    }

    /// A rule as a clause `head(X, …) :- l1, l2, ….` (a fact when empty).
    fn clause(&mut self, r: &Rule) -> Clause {
        let names = var_names(r);
        let var = |i: usize, span: Span| Term {
            kind: TermKind::Var(names.get(i).cloned().unwrap_or_else(|| "_".into())),
            span,
        };
        let head = if r.arity == 0 {
            Term {
                kind: TermKind::Atom(r.head.name.clone()),
                span: r.span,
            }
        } else {
            Term {
                kind: TermKind::Compound {
                    functor: r.head.name.clone(),
                    args: (0..r.arity).map(|i| var(i, r.span)).collect(),
                },
                span: r.span,
            }
        };
        let mut goals: Vec<Term> = Vec::new();
        for l in &r.body {
            let args: Vec<Term> = l
                .atom
                .args
                .iter()
                .map(|a| match a {
                    Arg::Param(i, span) => var(*i, *span),
                    Arg::Const(_) => self.arg(a),
                })
                .collect();
            let is_eq = l.atom.pred.name == "=";
            if !is_eq {
                self.note(&l.atom.pred);
            }
            let functor = if is_eq && !l.positive {
                "\\=".to_string()
            } else {
                l.atom.pred.name.clone()
            };
            let atom = Term {
                kind: if args.is_empty() {
                    TermKind::Atom(functor)
                } else {
                    TermKind::Compound { functor, args }
                },
                span: l.span,
            };
            goals.push(if l.positive || is_eq {
                atom
            } else {
                Term {
                    kind: TermKind::Compound {
                        functor: "\\+".into(),
                        args: vec![atom],
                    },
                    span: l.span,
                }
            });
        }
        let mut body = goals.pop();
        while let Some(x) = goals.pop() {
            let Some(b) = body.take() else { break };
            let span = x.span.to(b.span);
            body = Some(Term {
                kind: TermKind::Compound {
                    functor: ",".into(),
                    args: vec![x, b],
                },
                span,
            });
        }
        Clause {
            head,
            body,
            span: r.span,
        }
    }

    /// A predicate's declaration, followed by its rules' clauses.
    fn pred_items(&mut self, p: &PredSig, rules: &[Rule], items: &mut Vec<Item>) {
        items.push(Item::Pred(self.pred_decl(p)));
        for r in rules.iter().filter(|r| r.head.name == p.name.name) {
            let c = self.clause(r);
            items.push(Item::Clause(c));
        }
    }
}

/// Converts a domain (and any of its problems) into one faber module.
pub fn to_ast(file: FileId, d: &model::Domain, problems: &[model::Problem]) -> Imported {
    let mut c = Conv {
        renames: Vec::new(),
        params: Vec::new(),
        domain: d,
    };
    let mut items = vec![Item::Module(ident(&d.name))];
    c.note(&d.name);
    for t in &d.types {
        c.note(&t.name);
        items.push(Item::Sort(SortDecl {
            name: ident(&t.name),
            parents: vec![ident(&t.ty)],
            values: None,
            span: t.name.span.to(t.ty.span),
        }));
    }
    for o in c.objects(&d.constants, d.span) {
        items.push(Item::Object(o));
    }
    for p in &d.predicates {
        c.pred_items(p, &d.rules, &mut items);
    }
    for a in &d.actions {
        c.note(&a.name);
        c.params = c.param_names(&a.params);
        let params = a
            .params
            .iter()
            .zip(c.params.clone())
            .map(|(t, n)| Param {
                name: Some(Ident {
                    name: n,
                    span: t.name.span,
                }),
                sort: ident(&t.ty),
            })
            .collect();
        let pre = a.pre.iter().map(|l| c.lit(l)).collect();
        let add = a.add.iter().map(|x| c.atom(x, false)).collect();
        let del = a.del.iter().map(|x| c.atom(x, false)).collect();
        items.push(Item::Action(ActionDecl {
            name: ident(&a.name),
            params,
            pre,
            add,
            del,
            does: vec![],
            span: a.span,
        }));
    }
    c.params.clear();
    let mut declared: Vec<&str> = d.predicates.iter().map(|p| p.name.name.as_str()).collect();
    for p in problems {
        for h in &p.predicates {
            // Type guards are the same in every problem: declared once.
            if !declared.contains(&h.name.name.as_str()) {
                declared.push(&h.name.name);
                c.pred_items(h, &p.rules, &mut items);
            }
        }
        c.note(&p.name);
        let objects = c.objects(&p.objects, p.span);
        let init = p.init.iter().map(|x| c.atom(x, false)).collect();
        let goal = p.goal.iter().map(|l| c.lit(l)).collect();
        items.push(Item::Problem(ProblemDecl {
            name: ident(&p.name),
            scene: None,
            objects,
            init,
            goal,
            goal_where: vec![],
            span: p.span,
        }));
    }
    let mut header = format!("% Imported from PDDL domain `{}`.\n", d.name.original);
    for a in d.actions.iter().filter(|a| !a.cond_effects.is_empty()) {
        header.push_str(&format!(
            "% Left out: the conditional effects of `{}` (faber's actions have none).\n",
            a.name.original
        ));
    }
    if !c.renames.is_empty() {
        let mut line = String::from("% Renamed (PDDL -> faber):");
        let n = c.renames.len();
        for (i, (o, f)) in c.renames.iter().enumerate() {
            let r = format!("{o} -> {f}{}", if i + 1 < n { "," } else { "" });
            if line.len() + r.len() > 95 {
                header.push_str(&line);
                header.push('\n');
                line = String::from("%  ");
            }
            line.push(' ');
            line.push_str(&r);
        }
        header.push_str(&line);
        header.push('\n');
    }
    Imported {
        module: Module {
            file,
            items,
            comments: Vec::new(),
        },
        renames: c.renames,
        header,
    }
}
