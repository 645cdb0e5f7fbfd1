//! The engine's registry (`faber_logic::codes::ENGINE`) keeps the one
//! format of the code registries, and every example in it runs: the
//! erroneous example ends with its code, the corrected one loads cleanly
//! and every query of it has an answer. How a block is read is stated in
//! the registry's module doc.

use faber_compiler::codes::{examples, format_problems};
use faber_compiler::resolve::NoFiles;
use faber_compiler::{CodeInfo, SourceMap};
use faber_logic::codes::ENGINE;
use faber_logic::{Database, Options, StateIndex};
use std::sync::Arc;
use std::sync::atomic::AtomicBool;
use std::time::Duration;

/// What running one example block gave.
#[derive(Debug, Default)]
struct Run {
    /// Codes reported while loading, and by queries that raised.
    codes: Vec<String>,
    /// Queries with no answer.
    unanswered: Vec<String>,
}

/// A faber domain (it declares a spatial predicate) or a Prolog program.
fn is_faber(program: &str) -> bool {
    program.lines().any(|l| l.starts_with("spatial "))
}

/// Loads the program: its database, the first state of a faber domain,
/// and the codes loading reported.
fn load(program: &str, run: &mut Run) -> (Database, Option<StateIndex>) {
    if !is_faber(program) {
        let mut db = Database::new();
        let report = db.consult_text("example.pl", program);
        run.codes
            .extend(report.diagnostics.iter().map(|d| d.code.to_string()));
        return (db, None);
    }
    let mut sources = SourceMap::new();
    let root = sources.add("example.fab", program);
    let faber_compiler::Reported {
        value: domain,
        diagnostics: diags,
    } = faber_compiler::compile(&mut sources, root, &mut NoFiles);
    run.codes.extend(diags.iter().map(|d| d.code.to_string()));
    let Some(domain) = domain else {
        return (Database::new(), None);
    };
    match Database::from_domain(&domain) {
        Ok(mut db) => {
            let state = domain.states.first().map(|s| {
                StateIndex::from_state(&mut db, s, &domain.symbols).expect("the domain's symbols")
            });
            (db, state)
        }
        Err(errors) => {
            run.codes
                .extend(errors.iter().map(|e| e.code().to_string()));
            (Database::new(), None)
        }
    }
}

/// The limits of one query line: the test's defaults, `--timeout-ms N`,
/// or `--interrupt` (the interrupt flag set).
fn options(line: &str) -> Options {
    let mut opts = Options {
        max_steps: Some(1_000_000),
        max_cells: 1 << 20,
        ..Options::default()
    };
    if let Some((_, ms)) = line.split_once("--timeout-ms ") {
        let ms: u64 = ms.trim().parse().expect("a number of milliseconds");
        opts.timeout = Some(Duration::from_millis(ms));
    }
    if line.ends_with("--interrupt") {
        // as after Ctrl-C: the flag is set before the query looks at it
        opts.interrupt = Some(Arc::new(AtomicBool::new(true)));
    }
    opts
}

/// Runs a block: the program, then each `?- goal.` line in turn.
fn run(block: &str) -> Run {
    let mut out = Run::default();
    let (program, queries): (Vec<&str>, Vec<&str>) =
        block.lines().partition(|l| !l.starts_with("?- "));
    let (mut db, state) = load(&program.join("\n"), &mut out);
    for line in queries {
        let goal = line.trim_start_matches("?- ");
        let goal = goal.split('%').next().unwrap_or(goal).trim();
        let goal = goal.strip_suffix('.').unwrap_or(goal);
        let q = db.query_text(goal);
        out.codes
            .extend(q.diagnostics.iter().map(|d| d.code.to_string()));
        let Some(q) = q.value else {
            continue;
        };
        match db.solve(&q, options(line), state.clone()).next() {
            Some(Ok(_)) => {}
            Some(Err(e)) => out.codes.push(e.code().to_string()),
            None => out.unanswered.push(goal.to_string()),
        }
    }
    out
}

/// What is wrong with one entry's examples (empty when nothing).
fn example_problems(c: &CodeInfo) -> Vec<String> {
    let blocks = examples(c.explanation);
    let [bad, good, ..] = blocks.as_slice() else {
        return vec![format!(
            "{}: needs an erroneous and a corrected example",
            c.code
        )];
    };
    let mut wrong = vec![];
    let got = run(bad);
    if got.codes.last().map(String::as_str) != Some(c.code) {
        wrong.push(format!(
            "{}: the erroneous example reports {:?}",
            c.code, got.codes
        ));
    }
    let got = run(good);
    if !got.codes.is_empty() || !got.unanswered.is_empty() {
        wrong.push(format!(
            "{}: the corrected example reports {:?}, no answer to {:?}",
            c.code, got.codes, got.unanswered
        ));
    }
    wrong
}

#[test]
fn the_engine_registry_keeps_the_format() {
    let wrong = format_problems(ENGINE, |c| c.starts_with("E09") && c.len() == 5);
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn engine_examples_report_their_code_and_fixes_are_clean() {
    let wrong: Vec<String> = ENGINE.iter().flat_map(example_problems).collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}
