//! Read PDDL ([`model`](super::model)) → compiled [`ir::Domain`], directly.
//!
//! This is the path the planner takes for `.pddl` inputs: it needs no faber
//! checker, and it gives exactly the IR a checked faber module would give
//! (sort `object` at the root, PDDL types as subsorts, static predicates as
//! [`PredKind::Structural`], fluents as [`PredKind::Derived`], action
//! parameters as `Var(i)`, `=`/2 for equality).

use super::model::{self, Arg, Atom, Lit};
use crate::ir::{
    self, ActionSchema, Interner, ObjectDef, ObjectId, Param, PredKind, PredicateDef, SortDef,
    SortId, Term,
};
use std::collections::HashMap;

/// Lowers a domain and (optionally) one of its problems.
pub fn lower(domain: &model::Domain, problem: Option<&model::Problem>) -> ir::Domain {
    let mut l = Lower {
        symbols: Interner::default(),
        sorts: HashMap::new(),
    };
    let mut out = ir::Domain {
        format_version: ir::FORMAT_VERSION,
        name: domain.name.name.clone(),
        ..ir::Domain::default()
    };
    let object = l.symbols.intern("object");
    out.sorts.push(SortDef {
        name: object,
        parents: vec![],
        values: None,
        builtin: true,
        span: None,
    });
    l.sorts.insert("object".into(), SortId(0));
    for t in &domain.types {
        let id = SortId(out.sorts.len() as u32);
        l.sorts.insert(t.name.name.clone(), id);
        let name = l.symbols.intern(&t.name.name);
        out.sorts.push(SortDef {
            name,
            parents: vec![],
            values: None,
            builtin: false,
            span: Some(t.name.span),
        });
    }
    for (i, t) in domain.types.iter().enumerate() {
        out.sorts[i + 1].parents = vec![l.sort(&t.ty.name)];
    }
    for p in &domain.predicates {
        let name = l.symbols.intern(&p.name.name);
        out.predicates.push(PredicateDef {
            name,
            kind: if p.is_static {
                PredKind::Structural
            } else {
                PredKind::Derived
            },
            args: p.params.iter().map(|a| l.sort(&a.ty.name)).collect(),
            arg_names: p
                .params
                .iter()
                .map(|a| Some(l.symbols.intern(&a.name.name)))
                .collect(),
            span: Some(p.name.span),
        });
    }
    let mut objects = Vec::new();
    for o in domain
        .constants
        .iter()
        .chain(problem.map_or(&[][..], |p| &p.objects[..]))
    {
        let name = l.symbols.intern(&o.name.name);
        if out.objects.iter().any(|d: &ObjectDef| d.name == name) {
            continue;
        }
        objects.push(ObjectId(out.objects.len() as u32));
        out.objects.push(ObjectDef {
            name,
            sort: l.sort(&o.ty.name),
            span: Some(o.name.span),
        });
    }
    for a in &domain.actions {
        let schema = ActionSchema {
            name: l.symbols.intern(&a.name.name),
            params: a
                .params
                .iter()
                .map(|p| Param {
                    name: l.symbols.intern(&p.name.name),
                    sort: l.sort(&p.ty.name),
                })
                .collect(),
            pre: a.pre.iter().map(|x| l.lit(x)).collect(),
            add: a.add.iter().map(|x| l.atom(x)).collect(),
            del: a.del.iter().map(|x| l.atom(x)).collect(),
            does: vec![],
            span: Some(a.span),
        };
        out.actions.push(schema);
    }
    if let Some(p) = problem {
        let prob = ir::Problem {
            name: l.symbols.intern(&p.name.name),
            objects,
            init: p.init.iter().map(|x| l.atom(x)).collect(),
            goal: p.goal.iter().map(|x| l.lit(x)).collect(),
            span: Some(p.span),
        };
        out.problems.push(prob);
    }
    out.symbols = l.symbols;
    out
}

struct Lower {
    symbols: Interner,
    sorts: HashMap<String, SortId>,
}

impl Lower {
    fn sort(&self, name: &str) -> SortId {
        self.sorts.get(name).copied().unwrap_or(SortId(0))
    }

    fn atom(&mut self, a: &Atom) -> Term {
        let f = self.symbols.intern(&a.pred.name);
        if a.args.is_empty() {
            return Term::Atom(f);
        }
        let args = a
            .args
            .iter()
            .map(|x| match x {
                Arg::Param(i, _) => Term::Var(*i as u32),
                Arg::Const(n) => Term::Atom(self.symbols.intern(&n.name)),
            })
            .collect();
        Term::Compound(f, args)
    }

    fn lit(&mut self, l: &Lit) -> ir::Literal {
        ir::Literal {
            positive: l.positive,
            atom: self.atom(&l.atom),
        }
    }
}
