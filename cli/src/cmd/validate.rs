//! `faber validate DOMAIN PROBLEM PLAN`: replay a plan step by step.
//!
//! DOMAIN and PROBLEM are taken as by `faber plan` (faber or PDDL). PLAN is
//! in PDDL plan format as any planner writes it (`(pick-up a)` per line,
//! `;` comments, `0: (step)` numbering tolerated). Its steps are resolved
//! against the domain first: an unknown action or object, or a wrong number
//! of objects, is reported at its step (`E0808`). The plan is then replayed
//! and reported at its first failing step: an object of the wrong sort
//! (`E0808`), the precondition that does not hold (`E0809`), or the goal
//! literal left false (`E0810`). Exit codes: 0 valid, 1 invalid (or errors
//! in the inputs), 2 a usage problem or an unreadable file.

use super::Exit;
use crate::render::{emit_some, to_json};
use faber_compiler::SourceMap;
use faber_compiler::pddl::plan::read_plan;
use faber_compiler::span::Span;
use faber_driver::{FsLoader, load_problem};
use faber_plan::{resolve, step_text, validate};
use std::path::PathBuf;

/// Arguments of `faber validate`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
    faber validate domain.pddl p01.pddl p01.plan\n  \
    faber validate domains/blocks/blocks.fab sussman sussman.plan")]
pub struct Args {
    /// The domain: a `.fab` file or a PDDL domain.
    pub domain: PathBuf,
    /// The problem: a problem name in the `.fab` file, a `.fab` file, or a PDDL problem file.
    pub problem: String,
    /// The plan, in PDDL plan format.
    pub plan: PathBuf,
    /// Print the result (or the diagnostics) as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber validate`.
pub fn run(args: &Args) -> Exit {
    let mut sources = SourceMap::new();
    let mut loader = FsLoader::new();
    let loaded = match load_problem(&mut sources, &mut loader, &args.domain, Some(&args.problem)) {
        Ok(l) => l,
        Err(e) => return super::report(&sources, e, args.json),
    };
    emit_some(&sources, &loaded.warnings, args.json);
    let (name, text) = match loader.read(&args.plan) {
        Ok(r) => r,
        Err(e) => return super::usage(e),
    };
    let file = sources.add(name, text.clone());
    let written = match read_plan(file, &text).into_result() {
        Ok((s, _)) => s,
        Err(diags) => {
            emit_some(&sources, &diags, args.json);
            return Exit::Finding;
        }
    };
    // Steps are shown as the plan file names them (in faber's spelling).
    let texts: Vec<String> = written
        .iter()
        .map(|s| step_text(&s.action, s.args.iter().map(String::as_str)))
        .collect();
    let spans: Vec<Span> = written.iter().map(|s| s.span).collect();
    let d = &loaded.domain;
    let p = &d.problems[loaded.problem];
    let pname = d.name(p.name).to_string();
    match resolve(d, p, &written).and_then(|steps| validate(d, p, &steps)) {
        Ok(_) => {
            if args.json {
                let v = serde_json::json!({
                    "valid": true, "problem": pname, "length": written.len(),
                });
                println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
            } else {
                println!(
                    "valid: {} step(s) reach the goal of `{pname}`",
                    written.len()
                );
            }
            Exit::Ok
        }
        Err(f) => {
            let whole = Span::new(file, 0, text.len());
            let diag = f.diagnostic(&texts, &spans, whole);
            if args.json {
                let v = serde_json::json!({
                    "valid": false, "problem": pname, "length": written.len(),
                    "failed_step": f.step().map(|i| i + 1),
                    "message": f.message(&texts),
                    "diagnostics": to_json(&sources, &[diag]),
                });
                println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
            } else {
                emit_some(&sources, &[diag], false);
            }
            Exit::Finding
        }
    }
}
