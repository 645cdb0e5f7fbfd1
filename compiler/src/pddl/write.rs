//! Compiled [`ir::Domain`] → PDDL domain and problem text.
//!
//! What PDDL can say is written: sorts as types (enumerated sorts as
//! types whose values are constants), objects named in action schemas as
//! `:constants`, other objects in the problem's `:objects`, structural facts
//! of the domain into each problem's `:init`, and derived predicates an
//! action or goal uses (directly or through other rules) as `(:derived …)`
//! forms, one per clause (`:derived-predicates`): `,` is `and`, `;` is
//! `or`, `\+` is `not`, `\=` is `not =`, variables of the body alone are
//! `exists` (typed by the first atom position they take, as the planner
//! types them), and a head that repeats a variable or names a constant gets
//! fresh variables and equalities. What PDDL cannot say is an error naming
//! the item: spatial predicates in an action, goal or rule (unless an action
//! adds or deletes it: then the planner reads it as a fluent, and so does
//! PDDL), a rule body with
//! a built-in (arithmetic, lists), a sort with two parents. Behaviours, and
//! spatial or rule-defined predicates no action or goal uses, are left out
//! (they have no STRIPS meaning; the plans are the same).

use crate::ir::{self, Domain, PredKind, SortId, Term};
use std::collections::BTreeSet;
use std::fmt::Write as _;

/// Why a domain cannot be written as PDDL.
#[derive(Debug, Clone, PartialEq)]
pub struct ExportError {
    /// One line, lowercase.
    pub message: String,
    /// Where the item was declared, if known.
    pub span: Option<crate::span::Span>,
}

fn err(message: String, span: Option<crate::span::Span>) -> ExportError {
    ExportError { message, span }
}

/// Whether an action adds or deletes `name/arity`: a spatial predicate
/// that is an effect is planned as a fluent (its numeric meaning is the
/// executive's, to judge what the camera sees), so PDDL writes it as a
/// plain predicate.
fn is_effect(d: &Domain, name: &str, arity: usize) -> bool {
    let named = |t: &Term| match t {
        Term::Atom(a) => arity == 0 && d.name(*a) == name,
        Term::Compound(f, args) => args.len() == arity && d.name(*f) == name,
        _ => false,
    };
    d.actions
        .iter()
        .any(|a| a.add.iter().chain(&a.del).any(named))
}

struct Writer<'a> {
    d: &'a Domain,
    typed: bool,
}

impl Writer<'_> {
    fn name(&self, s: ir::Symbol) -> &str {
        self.d.name(s)
    }

    fn sort_name(&self, s: SortId) -> &str {
        self.d.name(self.d.sort(s).name)
    }

    fn term(&self, t: &Term, params: &[String]) -> Result<String, ExportError> {
        Ok(match t {
            Term::Var(i) => params
                .get(*i as usize)
                .cloned()
                .unwrap_or_else(|| format!("?v{i}")),
            Term::Atom(a) => self.name(*a).to_string(),
            Term::Compound(f, args) => {
                let mut s = format!("({}", self.name(*f));
                for a in args {
                    s.push(' ');
                    s.push_str(&self.term(a, params)?);
                }
                s.push(')');
                s
            }
            other => {
                return Err(err(
                    format!("the term {other:?} has no PDDL form (PDDL atoms take objects only)"),
                    None,
                ));
            }
        })
    }

    fn atom(&self, t: &Term, params: &[String]) -> Result<String, ExportError> {
        match t {
            Term::Atom(a) => Ok(format!("({})", self.name(*a))),
            _ => self.term(t, params),
        }
    }

    fn lit(&self, l: &ir::Literal, params: &[String]) -> Result<String, ExportError> {
        let a = self.atom(&l.atom, params)?;
        Ok(if l.positive { a } else { format!("(not {a})") })
    }

    fn check_pred(&self, t: &Term, what: &str) -> Result<(), ExportError> {
        let (f, n) = match t {
            Term::Atom(a) => (*a, 0),
            Term::Compound(f, args) => (*f, args.len()),
            _ => return Ok(()),
        };
        let name = self.name(f);
        if name == "=" && n == 2 {
            return Ok(());
        }
        let Some(p) = self.d.predicate(name, n) else {
            return Err(err(
                format!("{what} uses `{name}/{n}`, which is not a declared predicate"),
                None,
            ));
        };
        let def = self.d.pred(p);
        match def.kind {
            PredKind::Spatial if !is_effect(self.d, name, n) => Err(err(
                format!(
                    "{what} uses the spatial predicate `{name}`, which has no STRIPS PDDL form"
                ),
                def.span,
            )),
            _ => Ok(()),
        }
    }

    fn params(&self, a: &ir::ActionSchema) -> Vec<String> {
        let mut out: Vec<String> = Vec::new();
        for (i, p) in a.params.iter().enumerate() {
            let mut n = format!("?{}", self.name(p.name));
            if out.contains(&n) {
                n = format!("{n}_{i}");
            }
            out.push(n);
        }
        out
    }

    fn typed_params(&self, names: &[String], sorts: &[SortId]) -> String {
        names
            .iter()
            .zip(sorts)
            .map(|(n, s)| {
                if self.typed {
                    format!("{n} - {}", self.sort_name(*s))
                } else {
                    n.clone()
                }
            })
            .collect::<Vec<_>>()
            .join(" ")
    }
}

fn has_rules(d: &Domain, f: ir::Symbol, n: usize) -> bool {
    d.clauses.iter().any(|c| {
        let head_matches = match &c.head {
            Term::Atom(a) => *a == f && n == 0,
            Term::Compound(g, args) => *g == f && args.len() == n,
            _ => false,
        };
        head_matches && !c.is_fact()
    })
}

fn atoms_of(t: &Term, out: &mut BTreeSet<ir::Symbol>) {
    match t {
        Term::Atom(a) => {
            out.insert(*a);
        }
        Term::Compound(_, args) => {
            for a in args {
                atoms_of(a, out);
            }
        }
        _ => {}
    }
}

fn key(t: &Term) -> Option<(ir::Symbol, usize)> {
    match t {
        Term::Atom(a) => Some((*a, 0)),
        Term::Compound(f, args) => Some((*f, args.len())),
        _ => None,
    }
}

/// Predicates some action or some problem's goal uses, and those the
/// rules of a derived one it uses read: the ones PDDL needs. Others
/// (background knowledge, numeric facts) are left out.
fn used_preds(d: &Domain) -> BTreeSet<(ir::Symbol, usize)> {
    let mut out = BTreeSet::new();
    for a in &d.actions {
        for t in a.pre.iter().map(|l| &l.atom).chain(&a.add).chain(&a.del) {
            out.extend(key(t));
        }
    }
    for e in &d.cond_effects {
        for t in e.cond.iter().map(|l| &l.atom).chain(&e.add).chain(&e.del) {
            out.extend(key(t));
        }
    }
    for p in &d.problems {
        for l in &p.goal {
            out.extend(key(&l.atom));
        }
    }
    let mut todo: Vec<(ir::Symbol, usize)> = out.iter().copied().collect();
    while let Some((f, n)) = todo.pop() {
        if !is_derived(d, f, n) {
            continue;
        }
        for c in d.clauses.iter().filter(|c| key(&c.head) == Some((f, n))) {
            let mut atoms = Vec::new();
            c.body.iter().for_each(|g| body_atoms(d, g, &mut atoms));
            for k in atoms.iter().filter_map(|t| key(t)) {
                if out.insert(k) {
                    todo.push(k);
                }
            }
        }
    }
    out
}

/// True for a predicate declared derived (its clauses are its rules).
fn is_derived(d: &Domain, f: ir::Symbol, n: usize) -> bool {
    d.predicate(d.name(f), n)
        .is_some_and(|p| d.pred(p).kind == PredKind::Derived)
}

/// The atoms of a rule body, under `,`, `;`, `\+`/`not` (`=`, `\=` and
/// `true` left out).
fn body_atoms<'t>(d: &Domain, t: &'t Term, out: &mut Vec<&'t Term>) {
    let Some((f, n)) = key(t) else { return };
    let args: &[Term] = match t {
        Term::Compound(_, a) => a,
        _ => &[],
    };
    match (d.name(f), n) {
        ("," | ";", 2) | ("\\+" | "not", 1) => args.iter().for_each(|a| body_atoms(d, a, out)),
        ("=" | "\\=", 2) | ("true", 0) => {}
        _ => out.push(t),
    }
}

/// The atoms named in the exported rules (heads and bodies of the derived
/// predicates PDDL needs): constants of the domain, as in action schemas.
fn rule_constants(d: &Domain) -> BTreeSet<ir::Symbol> {
    let used = used_preds(d);
    let mut out = BTreeSet::new();
    for c in &d.clauses {
        if let Some((f, n)) = key(&c.head)
            && is_derived(d, f, n)
            && used.contains(&(f, n))
        {
            atoms_of(&c.head, &mut out);
            c.body.iter().for_each(|g| atoms_of(g, &mut out));
        }
    }
    out
}

/// What a rule body needs of the requirements.
#[derive(Default)]
struct Needs {
    neg: bool,
    eq: bool,
    or: bool,
    exists: bool,
}

impl Writer<'_> {
    /// A rule body as a PDDL condition, with its variables' names.
    fn cond(
        &self,
        t: &Term,
        vars: &[String],
        what: &str,
        needs: &mut Needs,
    ) -> Result<String, ExportError> {
        let d = self.d;
        let Some((f, n)) = key(t) else {
            return Err(err(format!("{what}: `{t:?}` is not a condition"), None));
        };
        let args: &[Term] = match t {
            Term::Compound(_, a) => a,
            _ => &[],
        };
        Ok(match (d.name(f), n) {
            ("true", 0) => "(and)".to_string(),
            (",", 2) => {
                let mut parts = Vec::new();
                let mut cur = t;
                while let Term::Compound(g, a) = cur
                    && d.name(*g) == ","
                    && a.len() == 2
                {
                    parts.push(self.cond(&a[0], vars, what, needs)?);
                    cur = &a[1];
                }
                parts.push(self.cond(cur, vars, what, needs)?);
                format!("(and {})", parts.join(" "))
            }
            (";", 2) => {
                needs.or = true;
                format!(
                    "(or {} {})",
                    self.cond(&args[0], vars, what, needs)?,
                    self.cond(&args[1], vars, what, needs)?
                )
            }
            ("\\+" | "not", 1) => {
                needs.neg = true;
                format!("(not {})", self.cond(&args[0], vars, what, needs)?)
            }
            ("=", 2) => {
                needs.eq = true;
                self.term(t, vars)?
            }
            ("\\=", 2) => {
                needs.eq = true;
                let eq = format!(
                    "(= {} {})",
                    self.term(&args[0], vars)?,
                    self.term(&args[1], vars)?
                );
                format!("(not {eq})")
            }
            (name, n) => {
                if d.predicate(name, n).is_none() {
                    return Err(err(
                        format!("{what} uses `{name}/{n}`, which has no PDDL form"),
                        None,
                    ));
                }
                self.check_pred(t, what)?;
                self.atom(t, vars)?
            }
        })
    }

    /// One `(:derived …)` form for a clause of a derived predicate.
    fn derived(&self, c: &ir::Clause, needs: &mut Needs) -> Result<String, ExportError> {
        let d = self.d;
        let Some((f, n)) = key(&c.head) else {
            return Err(err("a rule head is not an atom".into(), c.span));
        };
        let what = format!("a rule for `{}`", d.name(f));
        let nvars = c.var_count();
        let mut vars: Vec<String> = Vec::new();
        for i in 0..nvars {
            let base = c
                .var_names
                .get(i)
                .map(|s| d.name(*s).trim_start_matches('_').to_ascii_lowercase())
                .filter(|s| !s.is_empty())
                .unwrap_or_else(|| format!("v{i}"));
            let mut v = format!("?{base}");
            if vars.contains(&v) {
                v = format!("?{base}_{i}");
            }
            vars.push(v);
        }
        let head_args: &[Term] = match &c.head {
            Term::Compound(_, a) => a,
            _ => &[],
        };
        let sig = d.predicate(d.name(f), n).map(|p| d.pred(p));
        let mut head = Vec::new();
        let mut eqs = Vec::new();
        let mut in_head = vec![false; nvars];
        for (i, a) in head_args.iter().enumerate() {
            let sort = sig
                .and_then(|p| p.args.get(i))
                .copied()
                .unwrap_or(SortId(0));
            match a {
                Term::Var(v) if !in_head[*v as usize] => {
                    in_head[*v as usize] = true;
                    head.push((vars[*v as usize].clone(), sort));
                }
                other => {
                    let h = format!("?h{i}");
                    needs.eq = true;
                    eqs.push(format!("(= {h} {})", self.term(other, &vars)?));
                    head.push((h, sort));
                }
            }
        }
        let mut body = match c.body.as_slice() {
            [] => "(and)".to_string(),
            [g] => self.cond(g, &vars, &what, needs)?,
            goals => {
                let parts: Result<Vec<String>, ExportError> = goals
                    .iter()
                    .map(|g| self.cond(g, &vars, &what, needs))
                    .collect();
                format!("(and {})", parts?.join(" "))
            }
        };
        if !eqs.is_empty() {
            body = format!("(and {} {body})", eqs.join(" "));
        }
        let local: Vec<usize> = (0..nvars)
            .filter(|&v| !in_head[v] && c.body.iter().any(|g| occurs(g, v as u32)))
            .collect();
        if !local.is_empty() {
            needs.exists = true;
            let names: Vec<String> = local.iter().map(|&v| vars[v].clone()).collect();
            let sorts: Vec<SortId> = local
                .iter()
                .map(|&v| var_sort(d, c, v as u32).unwrap_or(SortId(0)))
                .collect();
            body = format!("(exists ({}) {body})", self.typed_params(&names, &sorts));
        }
        let (hn, hs): (Vec<String>, Vec<SortId>) = head.into_iter().unzip();
        let h = if hn.is_empty() {
            format!("({})", d.name(f))
        } else {
            format!("({} {})", d.name(f), self.typed_params(&hn, &hs))
        };
        Ok(format!(
            "  (:derived {h}
    {body})
"
        ))
    }
}

fn occurs(t: &Term, v: u32) -> bool {
    match t {
        Term::Var(i) => *i == v,
        Term::Compound(_, a) => a.iter().any(|x| occurs(x, v)),
        _ => false,
    }
}

/// The sort of the first atom position variable `v` takes, head first,
/// then the body's atoms in order: how the planner types it.
fn var_sort(d: &Domain, c: &ir::Clause, v: u32) -> Option<SortId> {
    let mut atoms = vec![&c.head];
    c.body.iter().for_each(|g| body_atoms(d, g, &mut atoms));
    atoms.into_iter().find_map(|t| {
        let (f, n) = key(t)?;
        let Term::Compound(_, args) = t else {
            return None;
        };
        let k = args
            .iter()
            .position(|a| matches!(a, Term::Var(i) if *i == v))?;
        let p = d.predicate(d.name(f), n)?;
        d.pred(p).args.get(k).copied()
    })
}

/// Sorts that need a PDDL type (not built in, or object-like built-ins left out).
fn exported_sorts(d: &Domain) -> Vec<SortId> {
    (0..d.sorts.len() as u32)
        .map(SortId)
        .filter(|s| !d.sort(*s).builtin)
        .collect()
}

/// Writes the domain part: types, constants, predicates and actions.
pub fn write_domain(d: &Domain) -> Result<String, ExportError> {
    let sorts = exported_sorts(d);
    let w = Writer {
        d,
        typed: !sorts.is_empty(),
    };
    let mut neg = false;
    let mut eq = false;
    let mut constants = BTreeSet::new();
    for a in &d.actions {
        let what = format!("action `{}`", d.name(a.name));
        for l in &a.pre {
            w.check_pred(&l.atom, &what)?;
            let is_eq =
                matches!(&l.atom, Term::Compound(f, args) if d.name(*f) == "=" && args.len() == 2);
            eq |= is_eq;
            neg |= !l.positive && !is_eq;
            atoms_of(&l.atom, &mut constants);
        }
        for t in a.add.iter().chain(&a.del) {
            w.check_pred(t, &what)?;
            atoms_of(t, &mut constants);
        }
    }
    for e in &d.cond_effects {
        for l in &e.cond {
            let is_eq =
                matches!(&l.atom, Term::Compound(f, args) if d.name(*f) == "=" && args.len() == 2);
            eq |= is_eq;
            neg |= !l.positive && !is_eq;
            atoms_of(&l.atom, &mut constants);
        }
        for t in e.add.iter().chain(&e.del) {
            atoms_of(t, &mut constants);
        }
    }
    let used = used_preds(d);
    let mut needs = Needs::default();
    let mut rules = String::new();
    for c in &d.clauses {
        if let Some((f, n)) = key(&c.head)
            && is_derived(d, f, n)
            && used.contains(&(f, n))
        {
            rules.push_str(&w.derived(c, &mut needs)?);
        }
    }
    neg |= needs.neg;
    eq |= needs.eq;
    constants.extend(rule_constants(d));
    let mut s = String::new();
    let _ = writeln!(s, "(define (domain {})", pddl_name(&d.name));
    let mut req = vec![":strips"];
    if w.typed {
        req.push(":typing");
    }
    if neg {
        req.push(":negative-preconditions");
    }
    if eq {
        req.push(":equality");
    }
    if needs.or {
        req.push(":disjunctive-preconditions");
    }
    if needs.exists {
        req.push(":existential-preconditions");
    }
    if !rules.is_empty() {
        req.push(":derived-predicates");
    }
    if !d.cond_effects.is_empty() {
        req.push(":conditional-effects");
    }
    let _ = writeln!(s, "  (:requirements {})", req.join(" "));
    if w.typed {
        let _ = writeln!(s, "  (:types");
        for id in &sorts {
            let def = d.sort(*id);
            let parent = match def.parents.as_slice() {
                [] => "object".to_string(),
                [p] => w.sort_name(*p).to_string(),
                _ => {
                    return Err(err(
                        format!(
                            "sort `{}` has more than one parent; PDDL types have one",
                            d.name(def.name)
                        ),
                        def.span,
                    ));
                }
            };
            let _ = writeln!(s, "    {} - {parent}", d.name(def.name));
        }
        let _ = writeln!(s, "  )");
    }
    // Constants: objects and enum values named in action schemas.
    let mut consts = Vec::new();
    for o in &d.objects {
        if constants.contains(&o.name) {
            consts.push((d.name(o.name).to_string(), o.sort));
        }
    }
    // Each enum value once, with the most specific enumerated sort listing it
    // (`left` of `side <: face` is a `side`).
    for id in &sorts {
        if let Some(vals) = &d.sort(*id).values {
            for v in vals {
                let name = d.name(*v).to_string();
                match consts.iter_mut().find(|(n, _)| *n == name) {
                    Some(c) => {
                        if d.is_subsort(*id, c.1) {
                            c.1 = *id;
                        }
                    }
                    None => consts.push((name, *id)),
                }
            }
        }
    }
    if !consts.is_empty() {
        let _ = writeln!(s, "  (:constants");
        for (n, sort) in &consts {
            if w.typed {
                let _ = writeln!(s, "    {n} - {}", w.sort_name(*sort));
            } else {
                let _ = writeln!(s, "    {n}");
            }
        }
        let _ = writeln!(s, "  )");
    }
    let _ = writeln!(s, "  (:predicates");
    for p in &d.predicates {
        // Spatial predicates and rule-defined ones have no STRIPS form; they
        // are background knowledge here (an action or goal using one was
        // reported above).
        if (p.kind == PredKind::Spatial && !is_effect(d, d.name(p.name), p.args.len()))
            || (p.kind != PredKind::Derived && has_rules(d, p.name, p.args.len()))
            || !used.contains(&(p.name, p.args.len()))
        {
            continue;
        }
        let names: Vec<String> = (0..p.args.len())
            .map(|i| match p.arg_names.get(i).copied().flatten() {
                Some(n) if !d.name(n).is_empty() => format!("?{}", d.name(n)),
                _ => format!("?a{i}"),
            })
            .collect();
        let names = dedupe_vars(names);
        let args = w.typed_params(&names, &p.args);
        if args.is_empty() {
            let _ = writeln!(s, "    ({})", d.name(p.name));
        } else {
            let _ = writeln!(s, "    ({} {args})", d.name(p.name));
        }
    }
    let _ = writeln!(s, "  )");
    s.push_str(&rules);
    for a in &d.actions {
        let names = w.params(a);
        let sorts: Vec<SortId> = a.params.iter().map(|p| p.sort).collect();
        let _ = writeln!(s, "  (:action {}", d.name(a.name));
        let _ = writeln!(s, "    :parameters ({})", w.typed_params(&names, &sorts));
        let pre: Vec<String> = a
            .pre
            .iter()
            .map(|l| w.lit(l, &names))
            .collect::<Result<_, _>>()?;
        let _ = writeln!(s, "    :precondition (and {})", pre.join(" "));
        let mut eff: Vec<String> = Vec::new();
        for t in &a.add {
            eff.push(w.atom(t, &names)?);
        }
        for t in &a.del {
            eff.push(format!("(not {})", w.atom(t, &names)?));
        }
        let ai = d.actions.iter().position(|x| std::ptr::eq(x, a));
        for e in d.cond_effects.iter().filter(|e| Some(e.action) == ai) {
            let mut all = names.clone();
            let mut vars = Vec::new();
            for (j, p) in e.vars.iter().enumerate() {
                let mut n = format!("?{}", d.name(p.name));
                if all.contains(&n) {
                    n = format!("{n}_v{j}");
                }
                all.push(n.clone());
                vars.push(n);
            }
            let sorts: Vec<SortId> = e.vars.iter().map(|p| p.sort).collect();
            let cond: Vec<String> = e
                .cond
                .iter()
                .map(|l| w.lit(l, &all))
                .collect::<Result<_, _>>()?;
            let mut inner: Vec<String> = Vec::new();
            for t in &e.add {
                inner.push(w.atom(t, &all)?);
            }
            for t in &e.del {
                inner.push(format!("(not {})", w.atom(t, &all)?));
            }
            let mut one = format!("(and {})", inner.join(" "));
            if !cond.is_empty() {
                one = format!("(when (and {}) {one})", cond.join(" "));
            }
            if !vars.is_empty() {
                one = format!("(forall ({}) {one})", w.typed_params(&vars, &sorts));
            }
            eff.push(one);
        }
        let _ = writeln!(s, "    :effect (and {}))", eff.join(" "));
    }
    s.push_str(")\n");
    Ok(s)
}

/// Predicate argument names with an `_i` suffix where two are the same.
fn dedupe_vars(base: Vec<String>) -> Vec<String> {
    base.iter()
        .enumerate()
        .map(|(i, n)| {
            if base.iter().filter(|m| *m == n).count() > 1 {
                format!("{n}_{i}")
            } else {
                n.clone()
            }
        })
        .collect()
}

fn pddl_name(s: &str) -> String {
    if s.is_empty() {
        "faber".to_string()
    } else {
        s.replace(
            |c: char| !(c.is_ascii_alphanumeric() || c == '_' || c == '-'),
            "_",
        )
    }
}

/// Writes one problem of the domain.
pub fn write_problem(d: &Domain, p: &ir::Problem) -> Result<String, ExportError> {
    let sorts = exported_sorts(d);
    let w = Writer {
        d,
        typed: !sorts.is_empty(),
    };
    let mut constants = BTreeSet::new();
    for a in &d.actions {
        for l in &a.pre {
            atoms_of(&l.atom, &mut constants);
        }
        for t in a.add.iter().chain(&a.del) {
            atoms_of(t, &mut constants);
        }
    }
    let what = format!("problem `{}`", d.name(p.name));
    constants.extend(rule_constants(d));
    let mut s = String::new();
    let _ = writeln!(s, "(define (problem {})", d.name(p.name));
    let _ = writeln!(s, "  (:domain {})", pddl_name(&d.name));
    let _ = writeln!(s, "  (:objects");
    for id in &p.objects {
        let Some(o) = d.objects.get(id.0 as usize) else {
            continue;
        };
        if constants.contains(&o.name) {
            continue;
        }
        if w.typed {
            let _ = writeln!(s, "    {} - {}", d.name(o.name), w.sort_name(o.sort));
        } else {
            let _ = writeln!(s, "    {}", d.name(o.name));
        }
    }
    let _ = writeln!(s, "  )");
    let _ = writeln!(s, "  (:init");
    let used = used_preds(d);
    let mut seen = Vec::new();
    for t in &p.init {
        if !key(t).is_some_and(|k| used.contains(&k) && !is_derived(d, k.0, k.1)) {
            continue;
        }
        w.check_pred(t, &what)?;
        if !seen.contains(&t) {
            seen.push(t);
            let _ = writeln!(s, "    {}", w.atom(t, &[])?);
        }
    }
    // Structural facts written as clauses of the domain.
    for c in &d.clauses {
        if !c.is_fact() {
            continue;
        }
        let (f, n) = match &c.head {
            Term::Atom(a) => (*a, 0),
            Term::Compound(f, args) => (*f, args.len()),
            _ => continue,
        };
        let Some(pid) = d.predicate(d.name(f), n) else {
            continue;
        };
        if !used.contains(&(f, n)) || is_derived(d, f, n) {
            continue;
        }
        if (d.pred(pid).kind == PredKind::Spatial && !is_effect(d, d.name(f), n))
            || !is_ground(&c.head)
            || seen.contains(&&c.head)
        {
            continue;
        }
        seen.push(&c.head);
        let _ = writeln!(s, "    {}", w.atom(&c.head, &[])?);
    }
    let _ = writeln!(s, "  )");
    let mut goal = Vec::new();
    for l in &p.goal {
        w.check_pred(&l.atom, &what)?;
        goal.push(w.lit(l, &[])?);
    }
    let _ = writeln!(s, "  (:goal (and {}))", goal.join(" "));
    s.push_str(")\n");
    Ok(s)
}

fn is_ground(t: &Term) -> bool {
    match t {
        Term::Var(_) => false,
        Term::Compound(_, args) => args.iter().all(is_ground),
        _ => true,
    }
}

#[cfg(test)]
mod tests {
    use super::super::{lower, read};
    use super::*;
    use crate::span::FileId;

    const DOMAIN: &str = "(define (domain bw) (:requirements :strips :typing :equality)
  (:types block)
  (:predicates (on ?x - block ?y - block) (clear ?x - block) (handempty) (holding ?x - block))
  (:action stack :parameters (?x - block ?y - block)
    :precondition (and (holding ?x) (clear ?y) (not (= ?x ?y)))
    :effect (and (on ?x ?y) (not (holding ?x)))))";
    const PROBLEM: &str = "(define (problem p) (:domain bw) (:objects a b - block)
  (:init (holding a) (clear b)) (:goal (on a b)))";

    #[test]
    fn written_pddl_reads_back_to_the_same_ir_shape() {
        let (md, _) = read::read_domain(FileId(0), DOMAIN)
            .into_result()
            .expect("domain");
        let (mp, _) = read::read_problem(FileId(1), PROBLEM, &md)
            .into_result()
            .expect("problem");
        let ir1 = lower::lower(&md, Some(&mp));
        let dt = write_domain(&ir1).expect("writes");
        let pt = write_problem(&ir1, &ir1.problems[0]).expect("writes");
        assert!(
            dt.contains(":equality") && dt.contains("(not (= ?x ?y))"),
            "{dt}"
        );
        let (md2, _) = read::read_domain(FileId(0), &dt)
            .into_result()
            .expect("re-reads domain");
        let (mp2, _) = read::read_problem(FileId(1), &pt, &md2)
            .into_result()
            .expect("re-reads problem");
        let ir2 = lower::lower(&md2, Some(&mp2));
        assert_eq!(ir1.actions.len(), ir2.actions.len());
        assert_eq!(ir1.actions[0].pre.len(), ir2.actions[0].pre.len());
        assert_eq!(write_domain(&ir2).expect("writes"), dt);
        assert_eq!(write_problem(&ir2, &ir2.problems[0]).expect("writes"), pt);
    }

    const RULES: &str = r"module t;
sort item <: object;
fluent p(x: item);
fluent q(x: item, y: item);
derived r(x: item, y: item);
r(X, X) :- p(X).
r(X, Y) :- q(X, Y) ; q(Y, X), X \= Y.
r(a, b).
object a, b: item;
action go(x: item) {
    pre: r(x, a), not p(x);
    add: p(x), q(x, x);
}
problem t {
    init: q(a, b);
    goal: p(b);
}
";

    #[test]
    fn derived_predicates_are_written_as_derived_rules_that_read_back() {
        let mut map = crate::span::SourceMap::new();
        let root = map.add("t.fab", RULES.to_string());
        let crate::Reported {
            value: ir,
            diagnostics: diags,
        } = crate::compile(&mut map, root, &mut crate::resolve::NoFiles);
        let ir = ir.unwrap_or_else(|| panic!("{diags:#?}"));
        let dt = write_domain(&ir).expect("writes");
        let pt = write_problem(&ir, &ir.problems[0]).expect("writes");
        for part in [
            ":disjunctive-preconditions :derived-predicates",
            "(:derived (r ?x - item ?h1 - item)\n    (and (= ?h1 ?x) (p ?x)))",
            "(or (q ?x ?y) (and (q ?y ?x) (not (= ?x ?y))))",
            "(and (= ?h0 a) (= ?h1 b) (and))",
            "    b - item\n",
        ] {
            assert!(dt.contains(part), "{part}\n{dt}");
        }
        let (md, _) = read::read_domain(FileId(0), &dt)
            .into_result()
            .expect("re-reads domain");
        let (mp, _) = read::read_problem(FileId(1), &pt, &md)
            .into_result()
            .expect("re-reads problem");
        let back = lower::lower(&md, Some(&mp));
        assert_eq!(back.clauses.len(), 4, "one clause per disjunct");
        assert!(md.predicate("r").is_some_and(|p| p.derived));
    }
}
