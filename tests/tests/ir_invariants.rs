//! Every domain the project ships or benchmarks keeps the IR's invariants
//! (`ir::Domain::check_invariants`): the shipped `.fab` files compiled by
//! the checker, and every IPC benchmark problem lowered from PDDL. The two
//! builders of an IR are held to one contract.

use faber_compiler::{SourceMap, pddl};
use faber_tests::FsLoader;
use faber_tests::walk::{shipped_fab_files, workspace_root};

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
        assert_eq!(
            domain.check_invariants(),
            Vec::<String>::new(),
            "{}",
            rel.display()
        );
        checked += 1;
    }
    assert!(checked >= 5, "only {checked} shipped files found");
}

#[test]
fn every_benchmark_problem_lowers_from_pddl_to_an_ir_that_keeps_its_invariants() {
    let dir = workspace_root().join("bench").join("data").join("pddl");
    let mut checked = 0;
    let mut domains: Vec<_> = std::fs::read_dir(&dir)
        .expect("bench/data/pddl is in the repository")
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.is_dir())
        .collect();
    domains.sort();
    for d in domains {
        let domain_path = d.join("domain.pddl");
        let Ok(domain_text) = std::fs::read_to_string(&domain_path) else {
            continue;
        };
        let mut problems: Vec<_> = std::fs::read_dir(&d)
            .into_iter()
            .flatten()
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "pddl") && p != &domain_path)
            .collect();
        problems.sort();
        for p in problems {
            let problem_text = std::fs::read_to_string(&p).unwrap_or_default();
            let mut sources = SourceMap::new();
            let df = sources.add(domain_path.display().to_string(), domain_text.clone());
            let pf = sources.add(p.display().to_string(), problem_text.clone());
            let ((ir, _), _) = pddl::read_ir(df, &domain_text, pf, &problem_text)
                .into_result()
                .unwrap_or_else(|e| panic!("{}: {e:#?}", p.display()));
            assert_eq!(
                ir.check_invariants(),
                Vec::<String>::new(),
                "{}",
                p.display()
            );
            checked += 1;
        }
    }
    assert!(checked >= 40, "only {checked} benchmark problems found");
}
