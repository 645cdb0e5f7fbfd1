//! `faber validate DOMAIN PROBLEM PLAN`: replay a plan step by step.
//!
//! DOMAIN and PROBLEM are taken as by `faber plan` (faber or PDDL). PLAN is
//! in PDDL plan format as any planner writes it (`(pick-up a)` per line,
//! `;` comments, `0: (step)` numbering tolerated). A bad plan is reported at
//! its first failing step, naming the precondition that does not hold
//! (`E0809`), or the goal literal left false (`E0810`). Exit codes: 0 valid,
//! 1 invalid, 2 unreadable input.

use super::plan::{emit, load};
use faber_compiler::pddl::plan::read_plan;
use faber_compiler::span::Span;
use faber_plan::{Step, validate};
use std::path::PathBuf;
use std::process::ExitCode;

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
pub fn run(args: &Args) -> ExitCode {
    let mut loaded = match load(&args.domain, Some(&args.problem), args.json) {
        Ok(l) => l,
        Err(code) => return code,
    };
    let text = match std::fs::read_to_string(&args.plan) {
        Ok(t) => t,
        Err(e) => return super::fail(format!("{}: {e}", args.plan.display())),
    };
    let file = loaded
        .sources
        .add(args.plan.display().to_string(), text.clone());
    let parsed = match read_plan(file, &text) {
        Ok(s) => s,
        Err(diags) => {
            emit(&loaded.sources, &diags, args.json);
            return ExitCode::from(2);
        }
    };
    let steps: Vec<Step> = parsed
        .into_iter()
        .map(|s| Step {
            action: s.action,
            args: s.args,
            span: Some(s.span),
        })
        .collect();
    let d = &loaded.domain;
    let p = &d.problems[loaded.problem];
    let pname = d.name(p.name).to_string();
    match validate(d, p, &steps) {
        Ok(_) => {
            if args.json {
                let v = serde_json::json!({
                    "valid": true, "problem": pname, "length": steps.len(),
                });
                println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
            } else {
                println!("valid: {} step(s) reach the goal of `{pname}`", steps.len());
            }
            ExitCode::SUCCESS
        }
        Err(f) => {
            let whole = Span::new(file, 0, text.len());
            let diag = f.diagnostic(&steps, whole);
            if args.json {
                let v = serde_json::json!({
                    "valid": false, "problem": pname, "length": steps.len(),
                    "failed_step": f.step().map(|i| i + 1),
                    "message": f.message(&steps),
                    "diagnostics": crate::render::to_json(&loaded.sources, &[diag]),
                });
                println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
            } else {
                emit(&loaded.sources, &[diag], false);
            }
            ExitCode::from(1)
        }
    }
}
