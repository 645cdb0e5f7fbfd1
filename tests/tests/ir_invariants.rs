//! Every domain the project ships or benchmarks keeps the IR's invariants
//! (`ir::Domain::check_invariants`): the shipped `.fab` files compiled by
//! the checker, and every IPC benchmark problem lowered from PDDL (STRIPS,
//! derived predicates and ADL). The two builders of an IR are held to one
//! contract.
//!
//! `check_invariants` does not cover [`Domain::cond_effects`] yet;
//! [`cond_effect_invariants`] checks them here, worded as it words its
//! own: each names an action of the domain; its variables have symbols of
//! the domain's table and sorts of its sort table; in its condition and
//! effects `Var(i)` is one of the action's parameters or the effect's own
//! variables (`i` below their count), every symbol is the table's, and an
//! atom is of a declared predicate with as many arguments (or `=`/2 in a
//! condition), an effect's of a fluent; an object argument is an object
//! of the domain; it has an effect; its span is a form `( … )` inside a
//! file of the run.

use faber_compiler::ir::{Domain, PredKind, Term};
use faber_compiler::{SourceMap, pddl};
use faber_tests::FsLoader;
use faber_tests::walk::{shipped_fab_files, workspace_root};
use std::path::Path;

/// The broken invariants of `d.cond_effects` (see the module doc), with
/// spans into `sources`; empty when they all hold.
fn cond_effect_invariants(d: &Domain, sources: &SourceMap) -> Vec<String> {
    let mut out = Vec::new();
    for (i, e) in d.cond_effects.iter().enumerate() {
        let what = format!("conditional effect {i}");
        let Some(a) = d.actions.get(e.action) else {
            out.push(format!("{what}: action {} out of range", e.action));
            continue;
        };
        for v in &e.vars {
            if d.symbols.try_name(v.name).is_none() {
                out.push(format!(
                    "{what}: symbol {} is not from the domain's table",
                    v.name.0
                ));
            }
            if v.sort.0 as usize >= d.sorts.len() {
                out.push(format!("{what}: sort id {} out of range", v.sort.0));
            }
        }
        let n = a.params.len() + e.vars.len();
        let atoms = e
            .cond
            .iter()
            .map(|l| (&l.atom, true))
            .chain(e.add.iter().chain(&e.del).map(|t| (t, false)));
        for (atom, in_condition) in atoms {
            term(d, atom, n, &what, &mut out);
            let (f, args): (_, &[Term]) = match atom {
                Term::Atom(f) => (*f, &[]),
                Term::Compound(f, args) => (*f, args),
                other => {
                    out.push(format!("{what}: {other:?} is not an atom"));
                    continue;
                }
            };
            let Some(name) = d.symbols.try_name(f) else {
                continue;
            };
            if in_condition && name == "=" && args.len() == 2 {
                continue;
            }
            match d.predicate(name, args.len()) {
                None => out.push(format!("{what}: no predicate {name}/{}", args.len())),
                Some(p) if !in_condition && d.pred(p).kind != PredKind::Fluent => {
                    out.push(format!(
                        "{what}: changes {name}/{}, which is not a fluent",
                        args.len()
                    ))
                }
                Some(_) => {}
            }
            for x in args {
                if let Term::Atom(o) = x
                    && !d.objects.iter().any(|ob| ob.name == *o)
                {
                    out.push(format!("{what}: argument symbol {} is not an object", o.0));
                }
            }
        }
        if e.add.is_empty() && e.del.is_empty() {
            out.push(format!("{what}: no effect"));
        }
        match e.span {
            None => out.push(format!("{what}: no span")),
            Some(sp) => {
                let file = sources
                    .iter()
                    .find(|(id, _)| *id == sp.file)
                    .map(|(_, f)| f);
                match file.and_then(|f| f.text.get(sp.range())) {
                    Some(t) if t.starts_with('(') && t.ends_with(')') => {}
                    Some(t) => out.push(format!("{what}: its span covers {t:?}, not a form")),
                    None => out.push(format!("{what}: its span {sp:?} is outside the files")),
                }
            }
        }
    }
    out
}

/// A term's symbols are the domain's, and its variables below `n`.
fn term(d: &Domain, t: &Term, n: usize, what: &str, out: &mut Vec<String>) {
    match t {
        Term::Var(i) if *i as usize >= n => {
            out.push(format!("{what}: variable {i} with only {n} numbered"));
        }
        Term::Atom(s) if d.symbols.try_name(*s).is_none() => {
            out.push(format!(
                "{what}: symbol {} is not from the domain's table",
                s.0
            ));
        }
        Term::Compound(f, args) => {
            if d.symbols.try_name(*f).is_none() {
                out.push(format!(
                    "{what}: symbol {} is not from the domain's table",
                    f.0
                ));
            }
            for a in args {
                term(d, a, n, what, out);
            }
        }
        _ => {}
    }
}

/// A benchmark problem lowered from PDDL, with its sources.
fn lowered(domain: &Path, problem: &Path) -> (Domain, SourceMap) {
    let domain_text = std::fs::read_to_string(domain).unwrap_or_default();
    let problem_text = std::fs::read_to_string(problem).unwrap_or_default();
    let mut sources = SourceMap::new();
    let df = sources.add(domain.display().to_string(), domain_text.clone());
    let pf = sources.add(problem.display().to_string(), problem_text.clone());
    let ((ir, _), _) = pddl::read_ir(df, &domain_text, pf, &problem_text)
        .into_result()
        .unwrap_or_else(|e| panic!("{}: {e:#?}", problem.display()));
    (ir, sources)
}

/// Every (domain, problem) pair of a benchmark folder (`bench/data/NAME`):
/// each subfolder's `domain.pddl` with each other `.pddl` file beside it.
fn benchmark_problems(name: &str) -> Vec<(std::path::PathBuf, std::path::PathBuf)> {
    let dir = workspace_root().join("bench").join("data").join(name);
    let mut domains: Vec<_> = std::fs::read_dir(&dir)
        .unwrap_or_else(|e| panic!("bench/data/{name}: {e}"))
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir() && p.join("domain.pddl").is_file())
        .collect();
    domains.sort();
    let mut out = Vec::new();
    for d in domains {
        let domain = d.join("domain.pddl");
        let mut problems: Vec<_> = std::fs::read_dir(&d)
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "pddl") && *p != domain)
            .collect();
        problems.sort();
        out.extend(problems.into_iter().map(|p| (domain.clone(), p)));
    }
    out
}

/// `ir` keeps the IR's own invariants and the conditional effects' ones;
/// `what` names it in a failure.
fn assert_keeps_invariants(ir: &Domain, sources: &SourceMap, what: &dyn std::fmt::Display) {
    assert_eq!(ir.check_invariants(), Vec::<String>::new(), "{what}");
    assert_eq!(
        cond_effect_invariants(ir, sources),
        Vec::<String>::new(),
        "{what}"
    );
}

#[test]
fn every_shipped_domain_compiles_to_an_ir_that_keeps_its_invariants() {
    let root = workspace_root();
    let mut checked = 0;
    for path in shipped_fab_files() {
        let rel = path.strip_prefix(&root).unwrap_or(&path);
        let text = std::fs::read_to_string(&path).unwrap_or_default();
        let mut sources = SourceMap::new();
        let file = sources.add(rel.to_string_lossy().replace('\\', "/"), text);
        let mut loader = FsLoader::relative_to(&root);
        let faber_compiler::Reported {
            value: domain,
            diagnostics: diags,
        } = faber_compiler::compile(&mut sources, file, &mut loader);
        let Some(domain) = domain else {
            panic!("{} does not compile: {diags:#?}", rel.display());
        };
        assert_keeps_invariants(&domain, &sources, &rel.display());
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} shipped files found");
}

#[test]
fn every_benchmark_problem_lowers_from_pddl_to_an_ir_that_keeps_its_invariants() {
    let mut checked = 0;
    for (domain, problem) in benchmark_problems("pddl") {
        let (ir, sources) = lowered(&domain, &problem);
        assert_keeps_invariants(&ir, &sources, &problem.display());
        checked += 1;
    }
    assert!(checked >= 40, "only {checked} benchmark problems found");
}

#[test]
fn every_derived_and_adl_benchmark_problem_keeps_the_invariants_conditional_effects_included() {
    let mut checked = 0;
    let mut with_cond_effects = 0;
    for set in ["pddl-derived", "pddl-adl"] {
        for (domain, problem) in benchmark_problems(set) {
            let (ir, sources) = lowered(&domain, &problem);
            assert_keeps_invariants(&ir, &sources, &problem.display());
            checked += 1;
            with_cond_effects += usize::from(!ir.cond_effects.is_empty());
        }
    }
    assert!(checked >= 14, "only {checked} problems found");
    // Every ADL domain has conditional effects: the check is exercised.
    assert!(
        with_cond_effects >= 9,
        "{with_cond_effects} with conditional effects"
    );
}

#[test]
fn each_conditional_effect_invariant_can_fail() {
    let root = workspace_root().join("bench/data/pddl-adl/miconic-simpleadl");
    let (good, sources) = lowered(&root.join("domain.pddl"), &root.join("p01.pddl"));
    assert!(!good.cond_effects.is_empty());
    assert_eq!(
        cond_effect_invariants(&good, &sources),
        Vec::<String>::new()
    );
    let broken = |f: &dyn Fn(&mut Domain)| {
        let mut d = good.clone();
        f(&mut d);
        cond_effect_invariants(&d, &sources)
    };
    let found = |msgs: Vec<String>, what: &str| {
        assert!(msgs.iter().any(|m| m.contains(what)), "{what}: {msgs:?}");
    };
    found(
        broken(&|d| d.cond_effects[0].action = 99),
        "action 99 out of range",
    );
    found(
        broken(&|d| d.cond_effects[0].add = vec![Term::Var(40)]),
        "variable 40 with only",
    );
    found(
        broken(&|d| {
            let e = &mut d.cond_effects[0];
            let t = e.add.first().or(e.del.first()).cloned().expect("an effect");
            if let Term::Compound(f, mut args) = t {
                args.push(Term::Var(0));
                e.add = vec![Term::Compound(f, args)];
            }
        }),
        "no predicate",
    );
    found(
        broken(&|d| {
            let e = &mut d.cond_effects[0];
            e.add.clear();
            e.del.clear();
        }),
        "no effect",
    );
    found(
        broken(&|d| {
            if let Some(v) = d.cond_effects[0].vars.first_mut() {
                v.sort = faber_compiler::ir::SortId(999);
            }
        }),
        "sort id 999",
    );
    found(
        broken(&|d| {
            let sp = d.cond_effects[0].span.expect("a span");
            d.cond_effects[0].span = Some(faber_compiler::span::Span::new(
                sp.file,
                sp.start as usize + 1,
                sp.end as usize,
            ));
        }),
        "not a form",
    );
    found(
        broken(&|d| {
            let sp = d.cond_effects[0].span.expect("a span");
            d.cond_effects[0].span = Some(faber_compiler::span::Span::new(
                faber_compiler::span::FileId(7),
                sp.start as usize,
                sp.end as usize,
            ));
        }),
        "outside the files",
    );
}
