//! Pass 1: the sort lattice, the predicate table and the object table.

use super::{BUILTIN_SORTS, Checker, NUMBER, OBJECT};
use crate::ast::{Item, PredKind};
use crate::diag::Diagnostic;
use crate::ir::{self, ObjectId, PredId, SortId};

impl Checker<'_> {
    pub(super) fn collect_sorts(&mut self) {
        for name in BUILTIN_SORTS {
            let s = self.sym(name);
            let parents = match *name {
                "any" => vec![],
                "integer" => vec![NUMBER],
                _ => vec![super::ANY],
            };
            self.sort_ids
                .insert(name.to_string(), SortId(self.domain.sorts.len() as u32));
            self.domain.sorts.push(ir::SortDef {
                name: s,
                parents,
                values: None,
                builtin: true,
                span: None,
            });
        }
        let decls = items_of!(self, Item::Sort);
        // Names first, so that parents may be declared later.
        let mut declared = Vec::new();
        for d in &decls {
            if let Some(&prev) = self.sort_ids.get(&d.name.name) {
                let builtin = self.domain.sort(prev).builtin;
                let mut diag = Diagnostic::error(
                    "E0103",
                    d.name.span,
                    format!("the sort `{}` is defined twice", d.name.name),
                )
                .with_primary_label("defined again here");
                if let Some(span) = self.domain.sort(prev).span {
                    diag = diag.with_label(span, "first defined here");
                }
                if builtin {
                    diag = diag.with_note(format!("`{}` is a built-in sort", d.name.name));
                }
                self.push(diag);
                continue;
            }
            let id = SortId(self.domain.sorts.len() as u32);
            let s = self.sym(&d.name.name);
            self.sort_ids.insert(d.name.name.clone(), id);
            self.domain.sorts.push(ir::SortDef {
                name: s,
                parents: vec![],
                values: None,
                builtin: false,
                span: Some(d.span),
            });
            declared.push((id, *d));
        }
        for (id, d) in declared {
            let mut parents = vec![];
            for p in &d.parents {
                if let Some(ps) = self.sort(p) {
                    parents.push(ps);
                }
            }
            if parents.is_empty() {
                parents.push(OBJECT);
            }
            self.domain.sorts[id.0 as usize].parents = parents;
            if let Some(values) = &d.values {
                let mut seen: Vec<&str> = vec![];
                let mut syms = vec![];
                for v in values {
                    if seen.contains(&v.name.as_str()) {
                        self.err(
                            "E0203",
                            v.span,
                            format!("`{}` is listed twice in the sort `{}`", v.name, d.name.name),
                        );
                        continue;
                    }
                    seen.push(&v.name);
                    syms.push(self.sym(&v.name));
                    self.enum_values.entry(v.name.clone()).or_default().push(id);
                }
                self.domain.sorts[id.0 as usize].values = Some(syms);
            }
        }
        // An enumerated parent must hold every value of an enumerated child;
        // the lattice must have no cycles.
        for d in &decls {
            let Some(&id) = self.sort_ids.get(&d.name.name) else {
                continue;
            };
            if self.domain.sort(id).span != Some(d.span) {
                continue;
            }
            let parents = self.domain.sort(id).parents.clone();
            if parents
                .iter()
                .any(|p| *p != id && self.domain.is_subsort(*p, id))
                || parents.contains(&id)
            {
                self.err(
                    "E0202",
                    d.name.span,
                    format!("the sort `{}` is its own supersort", d.name.name),
                )
                .notes
                .push("subsorts must form a lattice without cycles".into());
                self.domain.sorts[id.0 as usize].parents = vec![OBJECT];
                continue;
            }
            if let Some(values) = &d.values {
                for p in parents {
                    let Some(pvals) = self.domain.sort(p).values.clone() else {
                        continue;
                    };
                    for v in values {
                        let s = self.sym(&v.name);
                        if !pvals.contains(&s) {
                            let pname = self.sort_name(p);
                            self.err(
                                "E0203",
                                v.span,
                                format!("`{}` is not a value of the supersort `{pname}`", v.name),
                            )
                            .help =
                                Some(format!("add `{}` to `{pname}` or remove it here", v.name));
                        }
                    }
                }
            }
        }
    }

    pub(super) fn collect_predicates(&mut self) {
        let decls = items_of!(self, Item::Pred);
        for p in decls {
            let key = (self.domain.symbols.intern(&p.name.name), p.params.len());
            if let Some(prev) = self.preds.get(&key) {
                let prev_span = self.domain.pred(*prev).span;
                let mut d = Diagnostic::error(
                    "E0103",
                    p.name.span,
                    format!(
                        "the predicate `{}/{}` is declared twice",
                        p.name.name, key.1
                    ),
                )
                .with_primary_label("declared again here");
                if let Some(s) = prev_span {
                    d = d.with_label(s, "first declared here");
                }
                self.push(d);
                continue;
            }
            if crate::builtins::is_builtin(&p.name.name, key.1) {
                self.err(
                    "E0306",
                    p.name.span,
                    format!(
                        "`{}/{}` is a built-in predicate and cannot be declared",
                        p.name.name, key.1
                    ),
                );
                continue;
            }
            let mut args = vec![];
            let mut names = vec![];
            for param in &p.params {
                args.push(self.sort(&param.sort).unwrap_or(super::ANY));
                names.push(param.name.as_ref().map(|n| n.name.clone()));
            }
            let arg_names = names
                .iter()
                .map(|n| n.as_deref().map(|n| self.sym(n)))
                .collect();
            let kind = match p.kind {
                PredKind::Structural => ir::PredKind::Structural,
                PredKind::Spatial => ir::PredKind::Spatial,
                PredKind::Fluent => ir::PredKind::Fluent,
                PredKind::Derived => ir::PredKind::Derived,
            };
            let name = self.sym(&p.name.name);
            let id = PredId(self.domain.predicates.len() as u32);
            self.domain.predicates.push(ir::PredicateDef {
                name,
                kind,
                args,
                arg_names,
                span: Some(p.name.span),
            });
            self.preds.insert(key, id);
        }
    }

    pub(super) fn collect_objects(&mut self) {
        let decls = items_of!(self, Item::Object);
        for o in decls {
            let Some(sort) = self.sort(&o.sort) else {
                continue;
            };
            for n in &o.names {
                self.add_object(n, sort);
            }
        }
    }

    /// Adds an object, reporting a duplicate name.
    pub(super) fn add_object(&mut self, n: &crate::ast::Ident, sort: SortId) -> Option<ObjectId> {
        if !self.define("object", n) {
            return None;
        }
        if self.enum_values.contains_key(&n.name) {
            self.err(
                "E0103",
                n.span,
                format!("`{}` is already a value of an enumerated sort", n.name),
            );
            return None;
        }
        let id = ObjectId(self.domain.objects.len() as u32);
        let name = self.sym(&n.name);
        self.domain.objects.push(ir::ObjectDef {
            name,
            sort,
            span: Some(n.span),
        });
        self.objects.insert(n.name.clone(), id);
        Some(id)
    }
}
