//! Read PDDL ([`model`](super::model)) → compiled [`ir::Domain`], directly.
//!
//! This is the path the planner takes for `.pddl` inputs: it needs no faber
//! checker. The IR has the shape the planner reads from a checked faber
//! module (PDDL types as subsorts of `object`, static predicates as
//! [`PredKind::Structural`], fluents as [`PredKind::Fluent`], derived
//! predicates as [`PredKind::Derived`] with one clause per normalised rule
//! (`head :- l1, l2, …` with `\+` for `not`, `=`/`\=` for equality, body
//! variables numbered after the head's), action
//! parameters as `Var(i)`, `=`/2 for equality, conditional effects in
//! [`ir::Domain::cond_effects`]), but its sort table starts
//! at `object` (`SortId(0)`), without the checker's other built-in sorts.
//!
//! [`pddl_names`] keeps what the mangling of names lost: the PDDL spelling
//! of every action and object whose faber name differs, by IR symbol.

use super::model::{self, Arg, Atom, Lit, Rule};
use crate::ir::{
    self, ActionSchema, Interner, ObjectDef, ObjectId, Param, PredKind, PredicateDef, SortDef,
    SortId, Symbol, Term,
};
use std::collections::HashMap;

/// The PDDL spelling (lowercased, as the reader keeps it) of the actions
/// and objects whose faber names differ (`pick_up` ← `pick-up`), keyed by
/// their symbols in the lowered IR: what a plan is written back in, so that
/// other PDDL tools read it. Actions and objects are kept apart because one
/// faber atom may name both.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct PddlNames {
    /// Action schema names.
    pub actions: HashMap<Symbol, String>,
    /// Object and constant names.
    pub objects: HashMap<Symbol, String>,
}

impl PddlNames {
    /// How the action named `s` in `d` is spelt in PDDL.
    pub fn action<'a>(&'a self, d: &'a ir::Domain, s: Symbol) -> &'a str {
        self.actions
            .get(&s)
            .map_or_else(|| d.name(s), String::as_str)
    }

    /// How the object named `s` in `d` is spelt in PDDL.
    pub fn object<'a>(&'a self, d: &'a ir::Domain, s: Symbol) -> &'a str {
        self.objects
            .get(&s)
            .map_or_else(|| d.name(s), String::as_str)
    }
}

/// The renamed actions and objects of a domain and problem, keyed by their
/// symbols in `ir` (the result of [`lower`] on the same model).
pub fn pddl_names(
    domain: &model::Domain,
    problem: Option<&model::Problem>,
    ir: &ir::Domain,
) -> PddlNames {
    let renamed = |names: &mut dyn Iterator<Item = &model::Name>| -> HashMap<Symbol, String> {
        names
            .filter(|n| n.original != n.name)
            .filter_map(|n| Some((ir.symbols.get(&n.name)?, n.original.clone())))
            .collect()
    };
    let objects = domain
        .constants
        .iter()
        .chain(problem.map_or(&[][..], |p| &p.objects[..]))
        .map(|t| &t.name);
    PddlNames {
        actions: renamed(&mut domain.actions.iter().map(|a| &a.name)),
        objects: renamed(&mut objects.into_iter()),
    }
}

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
    let problem_preds = problem.map_or(&[][..], |p| &p.predicates[..]);
    for p in domain.predicates.iter().chain(problem_preds) {
        let name = l.symbols.intern(&p.name.name);
        out.predicates.push(PredicateDef {
            name,
            kind: if p.derived {
                PredKind::Derived
            } else if p.is_static {
                PredKind::Structural
            } else {
                PredKind::Fluent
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
        for e in &a.cond_effects {
            let ce = ir::CondEffect {
                action: out.actions.len() - 1,
                vars: e
                    .vars
                    .iter()
                    .map(|p| Param {
                        name: l.symbols.intern(&p.name.name),
                        sort: l.sort(&p.ty.name),
                    })
                    .collect(),
                cond: e.cond.iter().map(|x| l.lit(x)).collect(),
                add: e.add.iter().map(|x| l.atom(x)).collect(),
                del: e.del.iter().map(|x| l.atom(x)).collect(),
                span: Some(e.span),
            };
            out.cond_effects.push(ce);
        }
    }
    let problem_rules = problem.map_or(&[][..], |p| &p.rules[..]);
    for r in domain.rules.iter().chain(problem_rules) {
        let c = l.rule(r);
        out.clauses.push(c);
    }
    if let Some(p) = problem {
        let prob = ir::Problem {
            name: l.symbols.intern(&p.name.name),
            objects,
            init: p.init.iter().map(|x| l.atom(x)).collect(),
            goal: p.goal.iter().map(|x| l.lit(x)).collect(),
            scene: None,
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

    /// A rule as a clause: `head(V0, …) :- l1, l2, …` (`true` when empty).
    fn rule(&mut self, r: &Rule) -> ir::Clause {
        let head_atom = Atom {
            pred: r.head.clone(),
            args: (0..r.arity).map(|i| Arg::Param(i, r.span)).collect(),
            span: r.span,
        };
        let head = self.atom(&head_atom);
        let body: Vec<Term> = r.body.iter().map(|x| self.goal(x)).collect();
        let var_names = super::to_ast::var_names(r)
            .iter()
            .map(|n| self.symbols.intern(n))
            .collect();
        ir::Clause {
            head,
            body,
            var_names,
            span: Some(r.span),
        }
    }

    /// A body literal as a goal term: `\+ a`, `X \= Y`, or the atom.
    fn goal(&mut self, l: &Lit) -> Term {
        let a = self.atom(&l.atom);
        match (l.positive, a) {
            (true, a) => a,
            (false, Term::Compound(f, args)) if self.symbols.name(f) == "=" => {
                Term::Compound(self.symbols.intern("\\="), args)
            }
            (false, a) => Term::Compound(self.symbols.intern("\\+"), vec![a]),
        }
    }

    fn lit(&mut self, l: &Lit) -> ir::Literal {
        ir::Literal {
            positive: l.positive,
            atom: self.atom(&l.atom),
        }
    }
}

#[cfg(test)]
mod tests {
    use crate::span::FileId;

    #[test]
    fn renamed_actions_and_objects_keep_their_pddl_spelling_and_others_are_left_out() {
        let dt = "(define (domain d) (:constants Home-Base)
          (:predicates (at ?x) (free-hand))
          (:action pick-up :parameters (?x) :precondition (at ?x) :effect (free-hand))
          (:action drop :parameters (?x) :precondition (free-hand) :effect (at ?x)))";
        let pt = "(define (problem p) (:domain d) (:objects box-1 b2) (:init (at box-1)) (:goal (at b2)))";
        // `read_ir` reads, lowers and collects the names.
        let ((ir, names), _) = crate::pddl::read_ir(FileId(0), dt, FileId(1), pt)
            .into_result()
            .expect("reads");
        let sym = |n: &str| ir.symbols.get(n).expect("interned");
        assert_eq!(names.action(&ir, sym("pick_up")), "pick-up");
        assert_eq!(names.action(&ir, sym("drop")), "drop");
        assert_eq!(names.object(&ir, sym("box_1")), "box-1");
        assert_eq!(names.object(&ir, sym("home_base")), "home-base");
        assert_eq!(names.object(&ir, sym("b2")), "b2");
        // Predicates are not plan names: `free_hand` is not listed.
        assert_eq!((names.actions.len(), names.objects.len()), (1, 2));
    }
}
