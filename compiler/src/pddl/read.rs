//! PDDL text → [`model`](super::model) values, with diagnostics at file:line:col.
//!
//! The fragment read is STRIPS with `:typing`, `:negative-preconditions` and
//! `:equality`, plus domain constants, with ADL conditions (`or`, `imply`,
//! `exists`, `forall`, `not` of any condition) in preconditions, goals and
//! `(:derived …)` rules (`:derived-predicates`). Conditions are normalised
//! into rules of derived predicates as Fast Downward does ([`super::cond`]):
//! a precondition or goal beyond a conjunction of literals becomes the atom
//! of a helper derived predicate. Anything else (`either`, conditional and
//! universal effects, numeric fluents, durative actions) is reported as
//! `E0802` at its span rather than silently dropped; a derived predicate in
//! an effect or in `:init` is `E0811`. The reader goes on after an error
//! where it can, so one run reports many.
//!
//! Every [`Name`] keeps its PDDL spelling beside the faber atom it becomes;
//! [`super::lower::PddlNames`] is built from them, so that plans can be
//! written back in the input's own names.

use super::cond::{Cond, Normaliser, nnf};
use super::mangle;
use super::model::{
    Action, Arg, Atom, CondEffect, Domain, Lit, Name, PredSig, Problem, Rule, Typed, WrittenAction,
    WrittenEffect, WrittenRule,
};
use super::sexp::{self, Sexp, SexpKind};
use crate::diag::Diagnostic;
use crate::span::{FileId, Span};
use std::collections::{HashMap, HashSet};

/// Requirements faber implements.
pub const SUPPORTED_REQUIREMENTS: &[&str] = &[
    ":strips",
    ":typing",
    ":negative-preconditions",
    ":equality",
    ":disjunctive-preconditions",
    ":existential-preconditions",
    ":universal-preconditions",
    ":quantified-preconditions",
    ":derived-predicates",
    ":conditional-effects",
    ":adl",
];

/// Reads a domain file: the domain when it has no errors, and every
/// diagnostic (warnings too).
pub fn read_domain(file: FileId, text: &str) -> crate::Reported<Domain> {
    reported(domain_inner(file, text))
}

/// Reads a problem file against its (already read) domain.
pub fn read_problem(file: FileId, text: &str, domain: &Domain) -> crate::Reported<Problem> {
    reported(problem_inner(file, text, domain))
}

fn reported<T>(r: Result<(T, Vec<Diagnostic>), Vec<Diagnostic>>) -> crate::Reported<T> {
    match r {
        Ok((v, warnings)) => crate::Reported::new(Some(v), warnings),
        Err(errors) => crate::Reported::failed(errors),
    }
}

fn domain_inner(file: FileId, text: &str) -> Result<(Domain, Vec<Diagnostic>), Vec<Diagnostic>> {
    let top = sexp::parse(file, text).map_err(|d| vec![*d])?;
    let define = single_define(file, text, &top, "domain")?;
    let mut r = Reader::default();
    let d = r.domain(define);
    r.finish(d)
}

fn problem_inner(
    file: FileId,
    text: &str,
    domain: &Domain,
) -> Result<(Problem, Vec<Diagnostic>), Vec<Diagnostic>> {
    let top = sexp::parse(file, text).map_err(|d| vec![*d])?;
    let define = single_define(file, text, &top, "problem")?;
    let mut r = Reader::default();
    let p = r.problem(define, domain);
    r.finish(p)
}

fn single_define<'a>(
    file: FileId,
    text: &str,
    top: &'a [Sexp],
    what: &str,
) -> Result<&'a [Sexp], Vec<Diagnostic>> {
    for s in top {
        if s.is_form("define") {
            let l = s.list().unwrap_or(&[]);
            if l.get(1).is_some_and(|h| h.is_form(what)) {
                return Ok(l);
            }
            let found = if l.get(1).is_some_and(|h| h.is_form("domain")) {
                "a domain"
            } else if l.get(1).is_some_and(|h| h.is_form("problem")) {
                "a problem"
            } else {
                "something else"
            };
            return Err(vec![
                Diagnostic::error(
                    "E0806",
                    s.span,
                    format!("expected a PDDL {what} definition, found {found}"),
                )
                .with_primary_label(format!("this should be `(define ({what} NAME) …)`")),
            ]);
        }
    }
    let span = top
        .first()
        .map_or(Span::new(file, 0, text.len().min(1)), |s| s.span);
    Err(vec![
        Diagnostic::error(
            "E0806",
            span,
            format!("no `(define ({what} …))` in this file"),
        )
        .with_help(format!(
            "a PDDL {what} file is one `(define ({what} NAME) …)` form"
        )),
    ])
}

#[derive(Default)]
struct Reader {
    diags: Vec<Diagnostic>,
}

fn name_of(s: &Sexp) -> Option<Name> {
    let a = s.atom()?;
    Some(Name {
        name: mangle(a.trim_start_matches('?')),
        original: a.to_string(),
        span: s.span,
    })
}

impl Reader {
    fn finish<T>(self, value: T) -> Result<(T, Vec<Diagnostic>), Vec<Diagnostic>> {
        if self.diags.iter().any(Diagnostic::is_error) {
            Err(self.diags)
        } else {
            Ok((value, self.diags))
        }
    }

    fn err(&mut self, code: &'static str, span: Span, msg: impl Into<String>) -> &mut Diagnostic {
        self.diags.push(Diagnostic::error(code, span, msg));
        let n = self.diags.len() - 1;
        &mut self.diags[n]
    }

    fn unsupported(&mut self, s: &Sexp, what: &str) {
        let d = Diagnostic::error(
            "E0802",
            s.span,
            format!("{what} is outside the PDDL fragment faber reads"),
        )
        .with_note("faber reads STRIPS with :typing, :negative-preconditions, :equality, ADL conditions and :derived-predicates")
        .with_help("rewrite the domain without it (compile it away, e.g. with a PDDL normaliser)");
        self.diags.push(d);
    }

    fn expect_name(&mut self, s: Option<&Sexp>, at: Span, what: &str) -> Option<Name> {
        match s.and_then(name_of) {
            Some(n) if !n.original.starts_with('?') && !n.original.starts_with(':') => Some(n),
            _ => {
                let span = s.map_or(at, |s| s.span);
                self.err("E0806", span, format!("expected {what}"))
                    .primary_label = format!("{what} goes here");
                None
            }
        }
    }

    /// Parses `a b - t c - u d` (variables allowed when `vars`).
    fn typed_list(&mut self, items: &[Sexp], vars: bool) -> Vec<Typed> {
        let mut out = Vec::new();
        let mut pending: Vec<Name> = Vec::new();
        let mut i = 0;
        while i < items.len() {
            let s = &items[i];
            match &s.kind {
                SexpKind::Atom(a) if a == "-" => {
                    let ty = items.get(i + 1);
                    match ty {
                        Some(t) if t.is_form("either") => {
                            self.unsupported(t, "`either` (a union type)");
                        }
                        Some(t) => {
                            if let Some(tn) = self.expect_name(Some(t), s.span, "a type name") {
                                for n in pending.drain(..) {
                                    out.push(Typed {
                                        name: n,
                                        ty: tn.clone(),
                                    });
                                }
                            }
                        }
                        None => {
                            self.err("E0806", s.span, "expected a type name after `-`");
                        }
                    }
                    pending.clear();
                    i += 2;
                    continue;
                }
                SexpKind::Atom(a) => {
                    let is_var = a.starts_with('?');
                    if is_var != vars || a.starts_with(':') {
                        let what = if vars { "a variable `?x`" } else { "a name" };
                        self.err("E0806", s.span, format!("expected {what}, found `{a}`"));
                    } else if let Some(n) = name_of(s) {
                        pending.push(n);
                    }
                }
                SexpKind::List(_) => {
                    self.err("E0806", s.span, "expected a name, found a list");
                }
            }
            i += 1;
        }
        for n in pending {
            let ty = Name {
                name: "object".into(),
                original: "object".into(),
                span: n.span,
            };
            out.push(Typed { name: n, ty });
        }
        out
    }

    fn check_unique(&mut self, what: &str, names: &[&Name]) {
        let mut seen: HashMap<&str, &Name> = HashMap::new();
        for n in names {
            if let Some(prev) = seen.get(n.name.as_str()) {
                let d = if prev.original == n.original {
                    Diagnostic::error(
                        "E0805",
                        n.span,
                        format!("{what} `{}` is declared twice", n.original),
                    )
                    .with_label(prev.span, "first declared here")
                } else {
                    Diagnostic::error(
                        "E0805",
                        n.span,
                        format!(
                            "{what} `{}` and `{}` both become the faber name `{}`",
                            prev.original, n.original, n.name
                        ),
                    )
                    .with_label(prev.span, "the other one")
                    .with_help("rename one of them in the PDDL file")
                };
                self.diags.push(d);
            } else {
                seen.insert(&n.name, n);
            }
        }
    }

    /// The name of a `(define (WHAT NAME) …)` form (`WHAT` itself, after an
    /// error, when NAME is missing) and the span of the whole form. `define`
    /// is a list [`single_define`] accepted, so it has its head.
    fn define_name(&mut self, define: &[Sexp], what: &str) -> (Name, Span) {
        let whole = define[0].span.to(define[define.len() - 1].span);
        let head = &define[1];
        let name = self
            .expect_name(
                head.list().and_then(|l| l.get(1)),
                head.span,
                &format!("the {what}'s name"),
            )
            .unwrap_or(Name {
                name: what.into(),
                original: what.into(),
                span: head.span,
            });
        (name, whole)
    }

    fn domain(&mut self, define: &[Sexp]) -> Domain {
        let (name, whole) = self.define_name(define, "domain");
        let mut d = Domain {
            name,
            requirements: Vec::new(),
            types: Vec::new(),
            constants: Vec::new(),
            predicates: Vec::new(),
            actions: Vec::new(),
            rules: Vec::new(),
            written_rules: Vec::new(),
            type_guards: Vec::new(),
            span: whole,
        };
        let mut action_forms = Vec::new();
        let mut derived_forms = Vec::new();
        for sec in &define[2..] {
            let Some(items) = sec.list() else {
                self.err("E0806", sec.span, "expected a `(:section …)` form");
                continue;
            };
            let key = items.first().and_then(Sexp::atom).unwrap_or("");
            match key {
                ":requirements" => {
                    for r in &items[1..] {
                        if let Some(n) = name_of(r) {
                            if !SUPPORTED_REQUIREMENTS.contains(&n.original.as_str()) {
                                self.diags.push(
                                    Diagnostic::warning(
                                        "W0801",
                                        r.span,
                                        format!("requirement `{}` is not implemented by faber", n.original),
                                    )
                                    .with_note("the domain is still read; constructs outside what faber reads (STRIPS with typing, negative preconditions, equality, ADL conditions and derived predicates) are errors where they occur"),
                                );
                            }
                            d.requirements.push(n);
                        }
                    }
                }
                ":types" => {
                    for t in self.typed_list(&items[1..], false) {
                        if t.name.name != "object" {
                            d.types.push(t);
                        }
                    }
                }
                ":constants" => d.constants = self.typed_list(&items[1..], false),
                ":predicates" => {
                    for p in &items[1..] {
                        let Some(pl) = p.list() else {
                            self.err("E0806", p.span, "expected a predicate `(name ?x …)`");
                            continue;
                        };
                        let Some(name) = self.expect_name(pl.first(), p.span, "a predicate name")
                        else {
                            continue;
                        };
                        let params = self.typed_list(&pl[1..], true);
                        d.predicates.push(PredSig {
                            name,
                            params,
                            is_static: true,
                            derived: false,
                        });
                    }
                }
                ":action" => action_forms.push(sec),
                ":functions" => self.unsupported(sec, "`:functions` (numeric fluents)"),
                ":derived" => derived_forms.push(sec),
                ":durative-action" => self.unsupported(sec, "`:durative-action`"),
                ":constraints" => self.unsupported(sec, "`:constraints`"),
                _ => {
                    self.err("E0806", sec.span, format!("unknown domain section `{key}`"))
                        .help = Some(
                        "expected :requirements, :types, :constants, :predicates, :derived or :action".into(),
                    );
                }
            }
        }
        // Types must exist; `object` is the root.
        let known: Vec<String> = d.types.iter().map(|t| t.name.name.clone()).collect();
        let check_ty = |r: &mut Reader, t: &Name| {
            if t.name != "object" && !known.contains(&t.name) {
                r.err("E0803", t.span, format!("unknown type `{}`", t.original))
                    .help = Some("declare it in `(:types …)`".into());
            }
        };
        for t in &d.types {
            check_ty(self, &t.ty);
        }
        for c in &d.constants {
            check_ty(self, &c.ty);
        }
        for p in &d.predicates {
            for a in &p.params {
                check_ty(self, &a.ty);
            }
        }
        // Cycles in the type hierarchy.
        for t in &d.types {
            let mut cur = t.ty.name.clone();
            for _ in 0..=d.types.len() {
                if cur == t.name.name {
                    self.err(
                        "E0806",
                        t.name.span,
                        format!("type `{}` is its own ancestor", t.name.original),
                    );
                    break;
                }
                match d.types.iter().find(|u| u.name.name == cur) {
                    Some(u) => cur = u.ty.name.clone(),
                    None => break,
                }
            }
        }
        let names: Vec<&Name> = d.types.iter().map(|t| &t.name).collect();
        self.check_unique("type", &names);
        let names: Vec<&Name> = d.constants.iter().map(|t| &t.name).collect();
        self.check_unique("constant", &names);
        let names: Vec<&Name> = d.predicates.iter().map(|t| &t.name).collect();
        self.check_unique("predicate", &names);
        let mut taken: HashSet<String> = d.predicates.iter().map(|p| p.name.name.clone()).collect();
        let mut guards = Vec::new();
        let mut helpers = Vec::new();
        let mut rules = Vec::new();
        let mut written_rules = Vec::new();
        for sec in &derived_forms {
            if let Some(head) = self.derived_head(sec, &d) {
                for t in &head.1 {
                    check_ty(self, &t.ty);
                }
                let mut n =
                    self.derived(sec, head, &d, &mut taken, &mut guards, &mut written_rules);
                rules.append(&mut n.rules);
                helpers.append(&mut n.preds);
            }
        }
        for r in &rules {
            if let Some(p) = d.predicates.iter_mut().find(|p| p.name.name == r.head.name) {
                p.derived = true;
            }
        }
        for sec in action_forms {
            if let Some((a, mut n)) = self.action(sec, &d, &mut taken, &mut guards) {
                for t in &a.params {
                    check_ty(self, &t.ty);
                }
                helpers.append(&mut n.preds);
                rules.append(&mut n.rules);
                d.actions.push(a);
            }
        }
        d.predicates.extend(helpers);
        d.rules = rules;
        d.written_rules = written_rules;
        for (g, ty) in &guards {
            d.predicates.push(guard_sig(g, ty));
        }
        d.type_guards = guards;
        for a in &d.actions {
            for e in a.effect_atoms() {
                if d.predicate(&e.pred.name).is_some_and(|p| p.derived) {
                    self.derived_changed(e, "an action's effect");
                }
            }
        }
        let names: Vec<&Name> = d.actions.iter().map(|t| &t.name).collect();
        self.check_unique("action", &names);
        let changed: Vec<String> = d
            .actions
            .iter()
            .flat_map(Action::effect_atoms)
            .map(|a| a.pred.name.clone())
            .collect();
        for p in &mut d.predicates {
            p.is_static = !changed.contains(&p.name.name);
        }
        d
    }

    /// `E0811`: a derived predicate where only fluents may be.
    fn derived_changed(&mut self, a: &Atom, place: &str) {
        self.err(
            "E0811",
            a.span,
            format!(
                "`{}` is a derived predicate and cannot be in {place}",
                a.pred.original
            ),
        )
        .help = Some("its `(:derived …)` rules alone decide where it holds".into());
    }

    /// The head of `(:derived (p ?x - t …) CONDITION)`: the predicate, and
    /// the variables typed as the predicate's declaration types them.
    fn derived_head(&mut self, sec: &Sexp, d: &Domain) -> Option<(Name, Vec<Typed>)> {
        let items = sec.list().unwrap_or(&[]);
        let (Some(head), Some(_), 3) = (items.get(1), items.get(2), items.len()) else {
            self.err(
                "E0806",
                sec.span,
                "expected `(:derived (p ?x …) CONDITION)`",
            );
            return None;
        };
        let Some(hl) = head.list() else {
            self.err("E0806", head.span, "expected the derived atom `(p ?x …)`");
            return None;
        };
        let name = self.expect_name(hl.first(), head.span, "a predicate name")?;
        let vars = self.typed_list(&hl[1..], true);
        let names: Vec<&Name> = vars.iter().map(|t| &t.name).collect();
        self.check_unique("parameter", &names);
        let Some(sig) = d.predicate(&name.name) else {
            self.err(
                "E0803",
                name.span,
                format!("unknown predicate `{}`", name.original),
            )
            .help = Some("declare it in `(:predicates …)`".into());
            return None;
        };
        if sig.params.len() != vars.len() {
            self.err(
                "E0804",
                head.span,
                format!(
                    "`{}` takes {} argument(s), {} given",
                    name.original,
                    sig.params.len(),
                    vars.len()
                ),
            );
            return None;
        }
        let vars = vars
            .into_iter()
            .zip(&sig.params)
            .map(|(v, p)| Typed {
                name: v.name,
                ty: p.ty.clone(),
            })
            .collect();
        Some((name, vars))
    }

    /// The rules of one `(:derived …)` form, with the helpers its
    /// `forall`s need.
    fn derived<'d>(
        &mut self,
        sec: &Sexp,
        (head, vars): (Name, Vec<Typed>),
        d: &'d Domain,
        taken: &'d mut HashSet<String>,
        guards: &'d mut Vec<(Name, Name)>,
        written: &mut Vec<WrittenRule>,
    ) -> Normaliser<'d> {
        let arity = vars.len();
        let mut scope = Scope {
            visible: (0..arity).collect(),
            vars,
            domain: d,
            objects: None,
        };
        let body = sec.list().and_then(|l| l.get(2));
        let cond = body.and_then(|b| self.cond(b, &mut scope));
        if let Some(c) = &cond {
            written.push(WrittenRule {
                head: head.clone(),
                vars: scope.vars.clone(),
                arity,
                body: c.clone(),
            });
        }
        let mut n = Normaliser {
            domain: d,
            vars: scope.vars,
            prefix: head.name.clone(),
            taken,
            guards,
            preds: Vec::new(),
            rules: Vec::new(),
            span: sec.span,
        };
        if let Some(c) = cond {
            let head_vars: Vec<usize> = (0..arity).collect();
            for conj in n.dnf(&nnf(&c, true)) {
                let mut r: Rule = n.rule(&head, &head_vars, &conj);
                r.span = sec.span;
                n.rules.push(r);
            }
        }
        n
    }

    fn action<'d>(
        &mut self,
        sec: &Sexp,
        d: &'d Domain,
        taken: &'d mut HashSet<String>,
        guards: &'d mut Vec<(Name, Name)>,
    ) -> Option<(Action, Normaliser<'d>)> {
        let items = sec.list().unwrap_or(&[]);
        let name = self.expect_name(items.get(1), sec.span, "the action's name")?;
        let mut params = Vec::new();
        let mut pre_form = None;
        let mut eff_form = None;
        let mut i = 2;
        while i < items.len() {
            let key = items[i].atom().unwrap_or("");
            let val = items.get(i + 1);
            match (key, val) {
                (":parameters", Some(v)) => match v.list() {
                    Some(l) => params = self.typed_list(l, true),
                    None => {
                        self.err("E0806", v.span, "expected a parameter list `(?x - type …)`");
                    }
                },
                (":precondition", Some(v)) => pre_form = Some(v),
                (":effect", Some(v)) => eff_form = Some(v),
                (_, None) if key.starts_with(':') => {
                    self.err("E0806", items[i].span, format!("`{key}` has no value"));
                }
                _ => {
                    self.err(
                        "E0806",
                        items[i].span,
                        format!("unexpected `{key}` in an action"),
                    )
                    .help = Some("expected :parameters, :precondition or :effect".into());
                }
            }
            i += 2;
        }
        let names: Vec<&Name> = params.iter().map(|t| &t.name).collect();
        self.check_unique("parameter", &names);
        let mut scope = Scope {
            visible: (0..params.len()).collect(),
            vars: params.clone(),
            domain: d,
            objects: None,
        };
        let cond = pre_form.and_then(|f| self.cond(f, &mut scope));
        let cond_written = cond.clone();
        let mut top = RawEffect::new(sec.span);
        let mut raw = Vec::new();
        if let Some(f) = eff_form {
            self.effect(f, &mut scope, &mut top, &mut raw);
        }
        let mut n = Normaliser {
            domain: d,
            vars: scope.vars,
            prefix: name.name.clone(),
            taken,
            guards,
            preds: Vec::new(),
            rules: Vec::new(),
            span: pre_form.map_or(sec.span, |f| f.span),
        };
        let pre = match cond {
            Some(c) if c.is_simple() => {
                let mut out = Vec::new();
                c.literals(&mut out);
                out
            }
            Some(c) => n.literals(c, params.len()),
            None => Vec::new(),
        };
        let written = WrittenAction {
            vars: n.vars.clone(),
            pre: cond_written,
            effects: raw
                .iter()
                .map(|r| WrittenEffect {
                    vars: r.vars.clone(),
                    cond: r.cond.as_ref().map(|(c, _)| c.clone()),
                    add: r.add.clone(),
                    del: r.del.clone(),
                })
                .collect(),
        };
        let prefix = std::mem::replace(&mut n.prefix, format!("{}_when", name.name));
        let cond_effects = raw
            .into_iter()
            .map(|r| r.finish(params.len(), &mut n))
            .collect();
        n.prefix = prefix;
        let a = Action {
            name,
            params,
            pre,
            add: top.add,
            del: top.del,
            cond_effects,
            written,
            span: sec.span,
        };
        Some((a, n))
    }

    /// A condition: literals under `and`, `or`, `not`, `imply`, `exists`
    /// and `forall` (quantified variables join the scope's table).
    fn cond(&mut self, f: &Sexp, scope: &mut Scope) -> Option<Cond> {
        // Conditions nest as deep as the file does: each level runs where
        // the stack can grow.
        crate::terms::with_stack(|| self.cond_here(f, scope))
    }

    fn cond_here(&mut self, f: &Sexp, scope: &mut Scope) -> Option<Cond> {
        let Some(items) = f.list() else {
            self.err("E0806", f.span, "expected a condition `(…)`");
            return None;
        };
        let head = items.first().and_then(Sexp::atom).unwrap_or("");
        let all = |r: &mut Reader, scope: &mut Scope, cs: &[Sexp]| -> Option<Vec<Cond>> {
            let v: Vec<Option<Cond>> = cs.iter().map(|c| r.cond(c, scope)).collect();
            v.into_iter().collect()
        };
        match head {
            "" if items.is_empty() => Some(Cond::And(vec![])),
            "and" => all(self, scope, &items[1..]).map(Cond::And),
            "or" => all(self, scope, &items[1..]).map(Cond::Or),
            "not" | "imply" => {
                let k = if head == "not" { 2 } else { 3 };
                if items.len() != k {
                    let what = if k == 2 {
                        "one condition"
                    } else {
                        "two conditions"
                    };
                    self.err("E0806", f.span, format!("`{head}` takes {what}"));
                    return None;
                }
                let mut cs = all(self, scope, &items[1..])?;
                let last = Box::new(cs.pop()?);
                Some(match cs.pop() {
                    Some(a) => Cond::Imply(Box::new(a), last),
                    None => Cond::Not(last),
                })
            }
            "exists" | "forall" => {
                let (Some(vl), Some(body), 3) = (items[1].list(), items.get(2), items.len()) else {
                    self.err(
                        "E0806",
                        f.span,
                        format!("expected `({head} (?x - type …) CONDITION)`"),
                    );
                    return None;
                };
                let typed = self.typed_list(vl, true);
                let names: Vec<&Name> = typed.iter().map(|t| &t.name).collect();
                self.check_unique("variable", &names);
                for t in &typed {
                    let known = t.ty.name == "object"
                        || scope.domain.types.iter().any(|u| u.name.name == t.ty.name);
                    if !known {
                        self.err(
                            "E0803",
                            t.ty.span,
                            format!("unknown type `{}`", t.ty.original),
                        )
                        .help = Some("declare it in `(:types …)`".into());
                    }
                }
                let first = scope.vars.len();
                let ids: Vec<usize> = (first..first + typed.len()).collect();
                scope.vars.extend(typed);
                let depth = scope.visible.len();
                scope.visible.extend(&ids);
                let c = self.cond(body, scope);
                scope.visible.truncate(depth);
                let c = Box::new(c?);
                Some(if head == "exists" {
                    Cond::Exists(ids, c)
                } else {
                    Cond::Forall(ids, c)
                })
            }
            "when" => {
                self.unsupported(f, "a conditional effect (`when`)");
                None
            }
            _ => {
                let atom = self.atom(f, scope)?;
                Some(Cond::Lit(Lit {
                    positive: true,
                    atom,
                    span: f.span,
                }))
            }
        }
    }

    /// Effects into `eff` (what holds in the current context: the whole
    /// action, or a `forall` or `when` around), with each `forall` and
    /// `when` a new [`RawEffect`] in `out` (its variables join the scope's
    /// table).
    fn effect(
        &mut self,
        f: &Sexp,
        scope: &mut Scope,
        eff: &mut RawEffect,
        out: &mut Vec<RawEffect>,
    ) {
        crate::terms::with_stack(|| self.effect_here(f, scope, eff, out));
    }

    fn effect_here(
        &mut self,
        f: &Sexp,
        scope: &mut Scope,
        eff: &mut RawEffect,
        out: &mut Vec<RawEffect>,
    ) {
        let Some(items) = f.list() else {
            self.err("E0806", f.span, "expected an effect `(…)`");
            return;
        };
        let head = items.first().and_then(Sexp::atom).unwrap_or("");
        match head {
            "" if items.is_empty() => {}
            "and" => {
                for c in &items[1..] {
                    self.effect(c, scope, eff, out);
                }
            }
            "not" => match items.get(1) {
                Some(a) if items.len() == 2 && a.list().is_some() => {
                    if let Some(atom) = self.atom(a, scope) {
                        eff.del.push(atom);
                    }
                }
                _ => {
                    self.err("E0806", f.span, "`not` takes one atom");
                }
            },
            "exists" | "or" | "imply" => self.unsupported(f, &format!("`{head}` in an effect")),
            "forall" | "when" if eff.cond.is_some() => {
                self.unsupported(f, &format!("`{head}` inside a conditional effect (`when`)"))
            }
            "forall" => {
                let (Some(vl), Some(body), 3) = (items[1].list(), items.get(2), items.len()) else {
                    self.err("E0806", f.span, "expected `(forall (?x - type …) EFFECT)`");
                    return;
                };
                let typed = self.typed_list(vl, true);
                let names: Vec<&Name> = typed.iter().map(|t| &t.name).collect();
                self.check_unique("variable", &names);
                self.check_types(&typed, scope);
                let first = scope.vars.len();
                let ids: Vec<usize> = (first..first + typed.len()).collect();
                scope.vars.extend(typed);
                let depth = scope.visible.len();
                scope.visible.extend(&ids);
                let mut inner = RawEffect::new(f.span);
                inner.vars = eff.vars.iter().chain(&ids).copied().collect();
                let at = out.len();
                self.effect(body, scope, &mut inner, out);
                scope.visible.truncate(depth);
                if !inner.add.is_empty() || !inner.del.is_empty() {
                    out.insert(at, inner);
                }
            }
            "when" => {
                let (Some(c), Some(body), 3) = (items.get(1), items.get(2), items.len()) else {
                    self.err("E0806", f.span, "expected `(when CONDITION EFFECT)`");
                    return;
                };
                let scope_len = scope.vars.len();
                let depth = scope.visible.len();
                let cond = self.cond(c, scope);
                scope.visible.truncate(depth);
                let mut inner = RawEffect::new(f.span);
                inner.vars = eff.vars.clone();
                inner.cond = Some((cond.unwrap_or(Cond::And(vec![])), scope_len));
                self.effect(body, scope, &mut inner, out);
                if !inner.add.is_empty() || !inner.del.is_empty() {
                    out.push(inner);
                }
            }
            "increase" | "decrease" | "assign" | "scale-up" | "scale-down" => {
                self.unsupported(f, &format!("a numeric effect (`{head}`)"))
            }
            _ => {
                if let Some(atom) = self.atom(f, scope) {
                    if atom.pred.name == "=" {
                        self.err("E0806", f.span, "equality cannot be an effect");
                    } else {
                        eff.add.push(atom);
                    }
                }
            }
        }
    }

    /// `E0803` for each quantified variable's unknown type.
    fn check_types(&mut self, typed: &[Typed], scope: &Scope) {
        for t in typed {
            let known = t.ty.name == "object"
                || scope.domain.types.iter().any(|u| u.name.name == t.ty.name);
            if !known {
                self.err(
                    "E0803",
                    t.ty.span,
                    format!("unknown type `{}`", t.ty.original),
                )
                .help = Some("declare it in `(:types …)`".into());
            }
        }
    }

    fn atom(&mut self, f: &Sexp, scope: &Scope) -> Option<Atom> {
        let items = f.list()?;
        let Some(pred) = items.first().and_then(name_of) else {
            self.err(
                "E0806",
                f.span,
                "expected a predicate name at the head of this atom",
            );
            return None;
        };
        if matches!(
            pred.original.as_str(),
            "and" | "or" | "not" | "imply" | "exists" | "forall" | "when"
        ) {
            self.unsupported(f, &format!("`{}` where an atom must be", pred.original));
            return None;
        }
        let mut ok = true;
        let arity = if pred.original == "=" {
            if !scope
                .domain
                .requirements
                .iter()
                .any(|r| r.original == ":equality")
            {
                // Tolerated (many domains forget it), like other planners do.
            }
            Some(2)
        } else {
            match scope.domain.predicate(&pred.name) {
                Some(p) => Some(p.params.len()),
                None => {
                    self.err(
                        "E0803",
                        pred.span,
                        format!("unknown predicate `{}`", pred.original),
                    )
                    .help = Some("declare it in `(:predicates …)`".into());
                    ok = false;
                    None
                }
            }
        };
        let pred = if pred.original == "=" {
            Name {
                name: "=".into(),
                ..pred
            }
        } else {
            pred
        };
        let mut args = Vec::new();
        for a in &items[1..] {
            let Some(n) = name_of(a) else {
                self.unsupported(a, "a nested term (function application)");
                ok = false;
                continue;
            };
            if n.original.starts_with('?') {
                match scope
                    .visible
                    .iter()
                    .rev()
                    .find(|&&i| scope.vars[i].name.original == n.original)
                {
                    Some(&i) => args.push(Arg::Param(i, a.span)),
                    None => {
                        let what = if scope.objects.is_some() {
                            "a ground atom cannot have variables, and no quantifier binds it"
                        } else {
                            "it is not a parameter here, and no quantifier binds it"
                        };
                        self.err(
                            "E0803",
                            a.span,
                            format!("unknown variable `{}`", n.original),
                        )
                        .notes
                        .push(what.into());
                        ok = false;
                    }
                }
            } else {
                let known = scope.domain.constants.iter().any(|c| c.name.name == n.name)
                    || scope
                        .objects
                        .is_some_and(|o| o.iter().any(|c| c.name.name == n.name));
                if !known {
                    let where_ = if scope.objects.is_some() {
                        "`(:objects …)` of the problem or `(:constants …)` of the domain"
                    } else {
                        "`(:constants …)` of the domain"
                    };
                    self.err("E0803", a.span, format!("unknown object `{}`", n.original))
                        .help = Some(format!("declare it in {where_}"));
                    ok = false;
                }
                args.push(Arg::Const(n));
            }
        }
        if let (Some(k), true) = (arity, ok)
            && k != args.len()
        {
            {
                self.err(
                    "E0804",
                    f.span,
                    format!(
                        "`{}` takes {k} argument(s), {} given",
                        pred.original,
                        args.len()
                    ),
                );
                ok = false;
            }
        }
        ok.then_some(Atom {
            pred,
            args,
            span: f.span,
        })
    }

    fn problem(&mut self, define: &[Sexp], domain: &Domain) -> Problem {
        let (name, whole) = self.define_name(define, "problem");
        let mut p = Problem {
            name,
            domain: domain.name.clone(),
            objects: Vec::new(),
            init: Vec::new(),
            goal: Vec::new(),
            predicates: Vec::new(),
            rules: Vec::new(),
            written_goal: None,
            span: whole,
        };
        let mut init_form = None;
        let mut goal_form = None;
        for sec in &define[2..] {
            let Some(items) = sec.list() else {
                self.err("E0806", sec.span, "expected a `(:section …)` form");
                continue;
            };
            let key = items.first().and_then(Sexp::atom).unwrap_or("");
            match key {
                ":domain" => {
                    if let Some(n) = self.expect_name(items.get(1), sec.span, "the domain's name") {
                        if n.name != domain.name.name {
                            self.diags.push(
                                Diagnostic::warning(
                                    "W0802",
                                    n.span,
                                    format!(
                                        "problem is for domain `{}`, read with domain `{}`",
                                        n.original, domain.name.original
                                    ),
                                )
                                .with_label(domain.name.span, "the domain given"),
                            );
                        }
                        p.domain = n;
                    }
                }
                ":requirements" => {}
                ":objects" => p.objects = self.typed_list(&items[1..], false),
                ":init" => init_form = Some(sec),
                ":goal" => goal_form = items.get(1).or(Some(sec)),
                ":metric" => {
                    self.diags.push(Diagnostic::warning(
                        "W0803",
                        sec.span,
                        "`:metric` is ignored: faber plans with unit action costs",
                    ));
                }
                _ => {
                    self.err(
                        "E0806",
                        sec.span,
                        format!("unknown problem section `{key}`"),
                    )
                    .help = Some("expected :domain, :objects, :init or :goal".into());
                }
            }
        }
        for o in &p.objects {
            if o.ty.name != "object" && !domain.types.iter().any(|t| t.name.name == o.ty.name) {
                self.err(
                    "E0803",
                    o.ty.span,
                    format!("unknown type `{}`", o.ty.original),
                )
                .help = Some("declare it in the domain's `(:types …)`".into());
            }
        }
        let mut names: Vec<&Name> = domain.constants.iter().map(|t| &t.name).collect();
        names.extend(p.objects.iter().map(|t| &t.name));
        self.check_unique("object", &names);
        let objects = p.objects.clone();
        let mut scope = Scope {
            vars: Vec::new(),
            visible: Vec::new(),
            domain,
            objects: Some(&objects),
        };
        let mut init = Vec::new();
        if let Some(sec) = init_form {
            for a in &sec.list().unwrap_or(&[])[1..] {
                if a.is_form("=") {
                    self.unsupported(a, "a numeric fluent in `:init`");
                } else if a.is_form("not") {
                    // Closed world: negative init atoms are redundant.
                } else if a.list().is_some() {
                    if let Some(atom) = self.atom(a, &scope) {
                        if domain.predicate(&atom.pred.name).is_some_and(|p| p.derived) {
                            self.derived_changed(&atom, "`:init`");
                        }
                        init.push(atom);
                    }
                } else {
                    self.err("E0806", a.span, "expected an atom `(p a b)`");
                }
            }
        }
        let mut goal = Vec::new();
        match goal_form {
            Some(g) if g.list().is_some() => {
                if let Some(c) = self.cond(g, &mut scope) {
                    p.written_goal = Some((c.clone(), scope.vars.clone()));
                    goal = self.goal(c, g.span, domain, &scope.vars, &mut p);
                }
            }
            Some(g) => {
                self.err("E0806", g.span, "expected a goal condition `(and …)`");
            }
            None => {
                self.err("E0806", whole, "the problem has no `(:goal …)`");
            }
        }
        for (g, ty) in &domain.type_guards {
            init.extend(guard_atoms(g, ty, domain, &p.objects));
        }
        for sig in p.predicates.iter().filter(|s| !s.derived) {
            init.extend(guard_atoms(
                &sig.name,
                &sig.params[0].ty,
                domain,
                &p.objects,
            ));
        }
        p.init = init;
        p.goal = goal;
        p
    }

    /// A goal as ground literals; what is more than a conjunction of them
    /// becomes helper derived predicates of the problem (`PROBLEM_pre_K`).
    fn goal(
        &mut self,
        c: Cond,
        span: Span,
        domain: &Domain,
        vars: &[Typed],
        p: &mut Problem,
    ) -> Vec<Lit> {
        if c.is_simple() {
            let mut out = Vec::new();
            c.literals(&mut out);
            return out;
        }
        let mut taken: HashSet<String> = domain
            .predicates
            .iter()
            .map(|p| p.name.name.clone())
            .collect();
        let mut guards = domain.type_guards.clone();
        let known = guards.len();
        let mut n = Normaliser {
            domain,
            vars: vars.to_vec(),
            prefix: p.name.name.clone(),
            taken: &mut taken,
            guards: &mut guards,
            preds: Vec::new(),
            rules: Vec::new(),
            span,
        };
        let lits = n.literals(c, 0);
        p.predicates = n.preds;
        p.rules = n.rules;
        for (g, ty) in &guards[known..] {
            p.predicates.push(guard_sig(g, ty));
        }
        lits
    }
}

/// The declaration of a type guard `is_t(?x - t)`.
fn guard_sig(g: &Name, ty: &Name) -> PredSig {
    let x = Name {
        name: "x".into(),
        original: "?x".into(),
        span: g.span,
    };
    PredSig {
        name: g.clone(),
        params: vec![Typed {
            name: x,
            ty: ty.clone(),
        }],
        is_static: true,
        derived: false,
    }
}

/// The atoms of a type guard: one per constant or object of its type.
fn guard_atoms(g: &Name, ty: &Name, d: &Domain, objects: &[Typed]) -> Vec<Atom> {
    d.constants
        .iter()
        .chain(objects)
        .filter(|o| d.is_subtype(&o.ty.name, &ty.name))
        .map(|o| Atom {
            pred: g.clone(),
            args: vec![Arg::Const(o.name.clone())],
            span: o.name.span,
        })
        .collect()
}

/// A conditional effect as read: the enclosing `forall`s' variables and
/// the `when`'s condition (with the size of the variable table before it:
/// variables from there on are the condition's own) as indices into the
/// action's table.
struct RawEffect {
    vars: Vec<usize>,
    cond: Option<(Cond, usize)>,
    add: Vec<Atom>,
    del: Vec<Atom>,
    span: Span,
}

impl RawEffect {
    fn new(span: Span) -> RawEffect {
        RawEffect {
            vars: Vec::new(),
            cond: None,
            add: Vec::new(),
            del: Vec::new(),
            span,
        }
    }

    /// The model's effect: the condition as literals (helpers of `n` for
    /// more), variables renumbered after the action's `params` ones.
    fn finish(self, params: usize, n: &mut Normaliser) -> CondEffect {
        let RawEffect {
            vars,
            cond,
            add,
            del,
            span,
        } = self;
        n.span = span;
        let cond = match cond {
            None => Vec::new(),
            Some((c, _)) if c.is_simple() => {
                let mut out = Vec::new();
                c.literals(&mut out);
                out
            }
            Some((c, scope)) => n.literals(c, scope),
        };
        let local = |i: usize| {
            if i < params {
                i
            } else {
                params + vars.iter().position(|&v| v == i).unwrap_or(0)
            }
        };
        let renumber = |mut a: Atom| {
            for x in &mut a.args {
                if let Arg::Param(i, s) = x {
                    *x = Arg::Param(local(*i), *s);
                }
            }
            a
        };
        let cond = cond
            .into_iter()
            .map(|l| Lit {
                atom: renumber(l.atom),
                ..l
            })
            .collect();
        CondEffect {
            vars: vars.iter().map(|&v| n.vars[v].clone()).collect(),
            cond,
            add: add.into_iter().map(renumber).collect(),
            del: del.into_iter().map(renumber).collect(),
            span,
        }
    }
}

/// What names mean while reading atoms: the variables (parameters, then
/// quantified ones, by index) and which of them are in scope.
struct Scope<'a> {
    vars: Vec<Typed>,
    visible: Vec<usize>,
    domain: &'a Domain,
    objects: Option<&'a [Typed]>,
}

#[cfg(test)]
mod tests {
    use super::*;

    const DOMAIN: &str = "(define (domain bw) (:requirements :strips :typing)
  (:types block)
  (:predicates (on ?x - block ?y - block) (clear ?x - block) (handempty) (holding ?x - block))
  (:action pick-up :parameters (?x - block)
    :precondition (and (clear ?x) (handempty))
    :effect (and (holding ?x) (not (clear ?x)) (not (handempty)))))";

    #[test]
    fn reads_a_typed_domain_with_mangled_names() {
        let (d, warns) = read_domain(FileId(0), DOMAIN).into_result().expect("reads");
        assert!(warns.is_empty());
        assert_eq!(d.actions[0].name.name, "pick_up");
        assert_eq!(d.actions[0].name.original, "pick-up");
        assert_eq!(d.actions[0].params[0].ty.name, "block");
        assert_eq!(d.actions[0].pre.len(), 2);
        assert_eq!(d.actions[0].del.len(), 2);
        assert!(!d.predicate("clear").expect("clear").is_static);
        assert!(d.predicate("on").expect("on").is_static);
    }

    #[test]
    fn unknown_predicates_and_either_are_errors_at_their_span() {
        let text = DOMAIN.replace("(handempty))\n    :effect", "(hand))\n    :effect");
        let errs = read_domain(FileId(0), &text)
            .into_result()
            .expect_err("unknown predicate");
        let e = &errs[0];
        assert_eq!(e.code, "E0803");
        assert_eq!(&text[e.primary.range()], "hand");
        let text = DOMAIN.replace("(clear ?x - block)", "(clear ?x - (either block table))");
        let errs = read_domain(FileId(0), &text)
            .into_result()
            .expect_err("either");
        assert_eq!(errs[0].code, "E0802");
        assert!(text[errs[0].primary.range()].starts_with("(either"));
    }

    #[test]
    fn problems_resolve_objects_and_report_unknown_ones() {
        let (d, _) = read_domain(FileId(0), DOMAIN).into_result().expect("reads");
        let p = "(define (problem p) (:domain bw) (:objects a b - block)
          (:init (clear a) (handempty)) (:goal (and (holding a))))";
        let (p, _) = read_problem(FileId(1), p, &d).into_result().expect("reads");
        assert_eq!((p.objects.len(), p.init.len(), p.goal.len()), (2, 2, 1));
        let bad = "(define (problem p) (:domain bw) (:objects a - block)
          (:init (clear c)) (:goal (holding a)))";
        let errs = read_problem(FileId(1), bad, &d)
            .into_result()
            .expect_err("unknown object");
        assert_eq!(errs[0].code, "E0803");
        assert_eq!(&bad[errs[0].primary.range()], "c");
    }

    #[test]
    fn conditional_effects_keep_their_variables_after_the_parameters() {
        let text = "(define (domain d) (:requirements :adl)
  (:types item box)
  (:predicates (in ?x - item ?b - box) (here ?b - box) (lid ?b - box))
  (:action move :parameters (?from ?to - box)
    :precondition (exists (?y - item) (in ?y ?from))
    :effect (and (here ?to) (not (here ?from))
      (forall (?x - item) (when (and (in ?x ?from) (not (lid ?to))) (and (in ?x ?to) (not (in ?x ?from)))))
      (when (exists (?x - item) (in ?x ?to)) (lid ?to)))))";
        let (d, _) = read_domain(FileId(0), text).into_result().expect("reads");
        let a = &d.actions[0];
        assert_eq!((a.add.len(), a.del.len()), (1, 1));
        let [e1, e2] = a.cond_effects.as_slice() else {
            panic!("{:#?}", a.cond_effects)
        };
        // `?x` is variable 2, after the two parameters (the precondition's
        // `?y` is not among the effect's variables).
        assert_eq!(e1.vars.len(), 1);
        assert_eq!(e1.vars[0].name.name, "x");
        assert_eq!(e1.cond.len(), 2);
        assert_eq!(
            e1.cond[0].atom.args[0],
            Arg::Param(2, e1.cond[0].atom.args[0].span())
        );
        assert!(!e1.cond[1].positive);
        assert_eq!((e1.add.len(), e1.del.len()), (1, 1));
        // A quantified condition becomes a helper over the parameters.
        assert!(e2.vars.is_empty());
        assert_eq!(e2.cond.len(), 1);
        assert_eq!(e2.cond[0].atom.pred.name, "move_when_pre_1");
        assert!(d.predicate("move_when_pre_1").is_some_and(|p| p.derived));
        // Predicates changed only by conditional effects are fluents.
        assert!(d.predicate("lid").is_some_and(|p| !p.is_static));
    }

    #[test]
    fn a_quantifier_where_an_atom_must_be_is_e0802_not_an_unknown_predicate() {
        let text = DOMAIN.replace(
            "(not (handempty))",
            "(not (exists (?y - block) (on ?y ?x)))",
        );
        let errs = read_domain(FileId(0), &text)
            .into_result()
            .expect_err("exists in an effect");
        assert_eq!(errs[0].code, "E0802");
        assert!(errs[0].message.contains("`exists`"), "{}", errs[0].message);
        assert!(text[errs[0].primary.range()].starts_with("(exists"));
    }
}
