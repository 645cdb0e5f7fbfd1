//! PDDL round trips over every benchmark domain.
//!
//! * PDDL → faber → PDDL keeps meaning: the imported module is printed as
//!   faber source, checked by faber's own checker, exported back to PDDL and
//!   read again; a plan found on any of the three IRs is valid on the others.
//! * faber → PDDL → faber is the identity after formatting (comments and
//!   blank lines aside): the source of an import, exported and imported
//!   again, prints the same; so does a STRIPS faber file.
//!
//! A plan goes from one IR to another as a plan file would carry it: as
//! text, read and resolved against the other IR's names.

use faber_compiler::pddl::{self, plan::read_plan, read, to_ast, write};
use faber_compiler::resolve::NoFiles;
use faber_compiler::span::{FileId, SourceMap};
use faber_compiler::{ir, print};
use faber_plan::{Failure, Options, Outcome, Step, plan, resolve, texts, validate};

fn faber_source(dt: &str, pt: &str) -> String {
    let (d, _) = read::read_domain(FileId(0), dt)
        .into_result()
        .expect("domain");
    let (p, _) = read::read_problem(FileId(1), pt, &d)
        .into_result()
        .expect("problem");
    let imported = to_ast::to_ast(FileId(0), &d, &[p]);
    print::module(&imported.module, "")
}

fn without_comments(s: &str) -> String {
    s.lines()
        .filter(|l| !l.trim_start().starts_with('%') && !l.trim().is_empty())
        .collect::<Vec<_>>()
        .join("\n")
        .trim()
        .to_string()
}

fn compile(text: &str) -> ir::Domain {
    let mut map = SourceMap::new();
    let root = map.add("imported.fab", text.to_string());
    let faber_compiler::Reported {
        value: ir,
        diagnostics: diags,
    } = faber_compiler::compile(&mut map, root, &mut NoFiles);
    let errors: Vec<_> = diags.iter().filter(|d| d.is_error()).collect();
    assert!(
        errors.is_empty(),
        "imported module does not check:\n{text}\n{errors:#?}"
    );
    ir.expect("IR")
}

fn export(d: &ir::Domain) -> (String, String) {
    let dt = write::write_domain(d).expect("exports domain");
    let pt = write::write_problem(d, &d.problems[0]).expect("exports problem");
    (dt, pt)
}

fn solve(d: &ir::Domain) -> Vec<Step> {
    let r = plan(d, &d.problems[0], &Options::default()).expect("grounds");
    match r.outcome {
        Outcome::Solved(steps) => steps,
        other => panic!("no plan: {other:?}"),
    }
}

/// A plan of `from` replayed on `on`'s problem `p`, carried as plan text.
fn valid_on(
    from: &ir::Domain,
    steps: &[Step],
    on: &ir::Domain,
    p: &ir::Problem,
) -> Result<(), String> {
    let texts = texts(from, steps, None);
    let text: String = texts.iter().map(|t| format!("{t}\n")).collect();
    let written = read_plan(FileId(2), &text)
        .value
        .expect("reads its own plan");
    resolve(on, p, &written)
        .and_then(|s| validate(on, p, &s))
        .map(|_| ())
        .map_err(|f: Failure| f.message(&texts))
}

/// Reads exported PDDL back into IR; panics with the text when it does not read.
fn reread(dt: &str, pt: &str) -> ir::Domain {
    let ((d, _), _) = pddl::read_ir(FileId(0), dt, FileId(1), pt)
        .into_result()
        .unwrap_or_else(|e| panic!("exported PDDL does not read:\n{dt}\n{pt}\n{e:#?}"));
    d
}

/// A plan found on each IR is valid on every one of them.
fn plans_valid_across(irs: &[&ir::Domain], label: &str) {
    for (i, from) in irs.iter().enumerate() {
        let steps = solve(from);
        for (j, on) in irs.iter().enumerate() {
            if let Err(m) = valid_on(from, &steps, on, &on.problems[0]) {
                panic!("{label}: plan from IR {i} invalid on IR {j}: {m}");
            }
        }
    }
}

#[test]
fn pddl_to_faber_to_pddl_keeps_plans_valid_on_every_benchmark_domain() {
    let mut seen_domains = Vec::new();
    for c in crate::common::cases() {
        // Two problems per domain keep the debug run short; all domains are covered.
        if seen_domains.iter().filter(|d| **d == c.domain).count() >= 2 {
            continue;
        }
        seen_domains.push(c.domain.clone());
        let dt = std::fs::read_to_string(&c.domain_path).expect("domain");
        let pt = std::fs::read_to_string(&c.problem_path).expect("problem");
        let ir_a = crate::common::load(&c);
        let fab = faber_source(&dt, &pt);
        let ir_b = compile(&fab);
        let (dt2, pt2) = export(&ir_b);
        let ir_c = reread(&dt2, &pt2);
        plans_valid_across(
            &[&ir_a, &ir_b, &ir_c],
            &format!("{}/{}", c.domain, c.problem),
        );
        // Exporting the re-read PDDL gives the same text: a fixpoint.
        assert_eq!(export(&ir_c), (dt2.clone(), pt2.clone()), "{}", c.domain);
        // faber → PDDL → faber: the same source after formatting. (The first
        // export drops predicates no action or goal uses, so compare from the
        // faber source of the exported PDDL.)
        let fab2 = faber_source(&dt2, &pt2);
        let (dt3, pt3) = export(&compile(&fab2));
        let fab3 = faber_source(&dt3, &pt3);
        assert_eq!(
            without_comments(&fab3),
            without_comments(&fab2),
            "{}/{}",
            c.domain,
            c.problem
        );
    }
    assert_eq!(seen_domains.len(), 18, "9 domains × 2 problems");
}

fn read_repo(rel: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../..")
        .join(rel);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn faber_to_pddl_to_faber_is_the_identity_after_formatting() {
    let text = read_repo("tests/pddl/faber/blocks_strips.fab");
    let ir = compile(&text);
    let (dt, pt) = export(&ir);
    let back = faber_source(&dt, &pt);
    let mut map = SourceMap::new();
    let f = map.add("blocks_strips.fab", text.clone());
    let (m, diags) = faber_compiler::syntax::parse(f, &text);
    assert!(diags.is_empty(), "{diags:#?}");
    assert_eq!(
        without_comments(&back),
        without_comments(&print::module(&m, &text))
    );
}

#[test]
fn faber_domains_exported_to_pddl_give_plans_valid_in_faber() {
    for (file, problem) in [
        ("domains/blocks/blocks.fab", "sussman"),
        ("domains/tube_pull/tube_pull.fab", "cube_out"),
        // `above/2` is derived: exported as `(:derived …)` with `exists`.
        ("domains/blocks/tower.fab", "mark_top"),
        ("domains/blocks/tower.fab", "c_over_a"),
    ] {
        let mut map = SourceMap::new();
        let root = map.add(file, read_repo(file));
        let faber_compiler::Reported {
            value: ir,
            diagnostics: diags,
        } = faber_compiler::compile(&mut map, root, &mut NoFiles);
        let ir = ir.unwrap_or_else(|| panic!("{file}: {diags:#?}"));
        let p = ir
            .problems
            .iter()
            .find(|p| ir.name(p.name) == problem)
            .expect("problem");
        let dt = write::write_domain(&ir).unwrap_or_else(|e| panic!("{file}: {e:?}"));
        let pt = write::write_problem(&ir, p).unwrap_or_else(|e| panic!("{file}: {e:?}"));
        let ((pddl_ir, _), _) = pddl::read_ir(FileId(0), &dt, FileId(1), &pt)
            .into_result()
            .unwrap_or_else(|e| panic!("{file} exported:\n{dt}\n{pt}\n{e:#?}"));
        let steps = solve(&pddl_ir);
        valid_on(&pddl_ir, &steps, &ir, p).unwrap_or_else(|m| panic!("{file}: {m}"));
        let native = plan(&ir, p, &Options::default()).expect("grounds");
        assert_eq!(
            native.outcome.plan().map(Vec::len),
            Some(steps.len()),
            "{file}: same plan length both ways"
        );
    }
}

#[test]
fn derived_predicates_survive_pddl_to_faber_to_pddl_and_plans_stay_valid() {
    let dt = read_repo("bench/data/pddl-derived/philosophers/domain.pddl");
    for problem in ["p01-phil2", "p02-phil3"] {
        let pt = read_repo(&format!(
            "bench/data/pddl-derived/philosophers/{problem}.pddl"
        ));
        let ((ir_a, _), _) = pddl::read_ir(FileId(0), &dt, FileId(1), &pt)
            .into_result()
            .expect("reads");
        let fab = faber_source(&dt, &pt);
        assert!(
            fab.contains("derived blocked(p: process);")
                && fab.contains("derived perform_trans_some_not_1;")
                && fab.contains("perform_trans_some_not_1 :- is_queue(Q), \\+ settled(Q)."),
            "{fab}"
        );
        let ir_b = compile(&fab);
        let (dt2, pt2) = export(&ir_b);
        assert!(
            dt2.contains(":derived-predicates") && dt2.contains("(:derived (blocked ?p - process)"),
            "{dt2}"
        );
        let ir_c = reread(&dt2, &pt2);
        plans_valid_across(&[&ir_a, &ir_b, &ir_c], problem);
        assert_eq!(
            export(&ir_c),
            (dt2.clone(), pt2.clone()),
            "{problem}: a fixpoint"
        );
        let fab2 = faber_source(&dt2, &pt2);
        let fab3 = faber_source(&export(&compile(&fab2)).0, &pt2);
        assert_eq!(
            without_comments(&fab3),
            without_comments(&fab2),
            "{problem}"
        );
    }
}
