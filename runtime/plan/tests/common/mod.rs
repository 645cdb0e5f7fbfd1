//! Shared helpers of the planner's integration tests: the benchmark folder
//! `bench/data/pddl` (in the repository, with its source in `SOURCE.txt`) and its problems.

#![allow(dead_code)]

use faber_compiler::ir;
use faber_compiler::pddl;
use faber_compiler::span::SourceMap;
use std::path::PathBuf;

/// The benchmark folder; panics with a clear message when it is missing.
pub fn bench_dir() -> PathBuf {
    let dir = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../bench/data/pddl");
    assert!(
        dir.join("OPTIMAL_PLAN_LENGTHS.tsv").exists(),
        "the planning benchmark is missing: expected {} (`bench/data/pddl`, \
         46 IPC STRIPS problems with OPTIMAL_PLAN_LENGTHS.tsv)",
        dir.display()
    );
    dir
}

/// One benchmark problem.
pub struct Case {
    pub domain: String,
    pub problem: String,
    pub optimal: Option<usize>,
    pub domain_path: PathBuf,
    pub problem_path: PathBuf,
}

/// Every problem of the benchmark, in the order of the TSV.
pub fn cases() -> Vec<Case> {
    let dir = bench_dir();
    let tsv = std::fs::read_to_string(dir.join("OPTIMAL_PLAN_LENGTHS.tsv")).expect("reads the TSV");
    let mut out = Vec::new();
    for line in tsv.lines().filter(|l| !l.starts_with('#')).skip(1) {
        let c: Vec<&str> = line.split('\t').collect();
        if c.len() < 3 {
            continue;
        }
        out.push(Case {
            domain: c[0].to_string(),
            problem: c[1].to_string(),
            optimal: c[2].parse().ok(),
            domain_path: dir.join(c[0]).join("domain.pddl"),
            problem_path: dir.join(c[0]).join(format!("{}.pddl", c[1])),
        });
    }
    assert_eq!(out.len(), 46, "expected 46 benchmark problems");
    out
}

/// Reads a case's PDDL into IR.
pub fn load(c: &Case) -> ir::Domain {
    let dt = std::fs::read_to_string(&c.domain_path).expect("reads domain");
    let pt = std::fs::read_to_string(&c.problem_path).expect("reads problem");
    let mut map = SourceMap::new();
    let df = map.add(c.domain_path.display().to_string(), dt.clone());
    let pf = map.add(c.problem_path.display().to_string(), pt.clone());
    match pddl::read_ir(df, &dt, pf, &pt).into_result() {
        Ok(((ir, _), _)) => ir,
        Err(e) => panic!("{}/{}: {e:#?}", c.domain, c.problem),
    }
}
