//! `faber validate DOMAIN PROBLEM PLAN`: replay a plan step by step.
//!
//! DOMAIN and PROBLEM are taken as by `faber plan` (faber or PDDL). PLAN is
//! in PDDL plan format as any planner writes it (`(pick-up a)` per line,
//! `;` comments, `0: (step)` numbering tolerated), or `faber plan`'s own
//! output (`plan for `P`:`, numbered steps `  1. (step)`, and its `length:`,
//! `search:` and `time:` lines; or its `--json` object), so that `faber
//! plan D P > plan.txt && faber validate D P plan.txt` works; its `length:`
//! must match its steps, and `no plan for …` (a `status` other than
//! `solved`) is reported as a plan file without a plan. Its steps are resolved
//! against the domain first: an unknown action or object, or a wrong number
//! of objects, is reported at its step (`E0808`). The plan is then replayed
//! and reported at its first failing step: an object of the wrong sort
//! (`E0808`), the precondition that does not hold (`E0809`), or the goal
//! literal left false (`E0810`). Exit codes: 0 valid, 1 invalid (or errors
//! in the inputs, a plan file that is not UTF-8: `E0006`), 2 a usage
//! problem or an unreadable file.
//!
//! A PDDL domain beyond STRIPS (ADL conditions in preconditions, goals or
//! derived predicates' bodies, or conditional and universal effects) is
//! replayed as the files write it ([`faber_plan::validate::adl`]), not on
//! the normalised IR the planner runs on, so that the check does not share
//! the compilation it checks; its failures show the precondition as
//! written, with the step's objects, and point at the literal that
//! decides it in the domain file, with the binding of its quantified
//! variables.

use super::Exit;
use super::emit;
use crate::render::to_json;
use faber_compiler::pddl::model;
use faber_compiler::pddl::plan::read_plan;
use faber_compiler::pddl::read::{read_domain, read_problem};
use faber_compiler::span::Span;
use faber_compiler::{Diagnostic, SourceMap};
use faber_driver::{FsLoader, is_pddl, load_problem};
use faber_plan::validate::adl::validate_written;
use faber_plan::{resolve, step_text, validate};
use std::path::{Path, PathBuf};

/// Arguments of `faber validate`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
    faber plan bench/data/pddl/blocks/domain.pddl bench/data/pddl/blocks/probBLOCKS-4-0.pddl --plan-file p01.plan && faber validate bench/data/pddl/blocks/domain.pddl bench/data/pddl/blocks/probBLOCKS-4-0.pddl p01.plan\n  \
    faber plan domains/blocks/blocks.fab sussman --json > sussman.json && faber validate domains/blocks/blocks.fab sussman sussman.json --json\n  \
    faber plan domains/tube_pull/tube_pull.fab > plan.txt && faber validate domains/tube_pull/tube_pull.fab cube_out plan.txt")]
pub struct Args {
    /// The domain: a `.fab` file or a PDDL domain.
    pub domain: PathBuf,
    /// The problem: a problem name in the `.fab` file, a `.fab` file, or a PDDL problem file.
    pub problem: String,
    /// The plan: a PDDL plan file, or `faber plan`'s report (text or `--json`) saved as printed.
    pub plan: PathBuf,
    /// Print the result (or the diagnostics) as JSON.
    #[arg(long)]
    pub json: bool,
}

/// `faber plan`'s text output as a PDDL plan of the same length, byte for
/// byte, so that spans point into the file as written: the summary lines
/// blanked, `  1. (step)` numbered as `1: (step)`. `None` when the text is
/// not `faber plan`'s (no `plan for `…`:` or `no plan for` line); an error
/// for a report without a plan or a `length:` that is not its steps'.
fn faber_plan_output(
    file: faber_compiler::FileId,
    text: &str,
) -> Result<Option<String>, Box<Diagnostic>> {
    let is_header = |l: &str| {
        (l.starts_with("plan for `") && l.trim_end().ends_with("`:"))
            || l.starts_with("no plan for `")
    };
    if text.trim_start().starts_with('{') {
        return faber_plan_json(file, text);
    }
    if !text.lines().any(is_header) {
        return Ok(None);
    }
    let mut out = String::with_capacity(text.len());
    let mut steps = 0usize;
    let mut length: Option<(usize, Span)> = None;
    let mut offset = 0;
    for raw in text.split_inclusive('\n') {
        let start = offset;
        offset += raw.len();
        let line = raw.trim_end_matches(['\n', '\r']);
        let trimmed = line.trim_start();
        let lead = line.len() - trimmed.len();
        let span = Span::new(file, start + lead, start + line.len());
        if line.starts_with("no plan for `") {
            return Err(Box::new(
                Diagnostic::error("E0807", span, "this `faber plan` report has no plan")
                    .with_primary_label("the planner found none")
                    .with_help("validate a report that says `plan for …:`, or a PDDL plan file"),
            ));
        }
        let numbered = trimmed
            .split_once(". (")
            .filter(|(n, _)| !n.is_empty() && n.bytes().all(|b| b.is_ascii_digit()));
        if let Some((n, _)) = numbered {
            steps += 1;
            let dot = start + lead + n.len();
            out.push_str(&raw[..dot - start]);
            out.push(':');
            out.push_str(&raw[dot - start + 1..]);
            continue;
        }
        if let Some(k) = trimmed.strip_prefix("length: ") {
            length = k.trim().parse().ok().map(|k| (k, span));
        }
        let summary = is_header(line)
            || ["length: ", "search: ", "time: ", "cost: "]
                .iter()
                .any(|p| trimmed.starts_with(p));
        if summary {
            out.extend(raw.chars().flat_map(|c| {
                let n = if c == '\n' || c == '\r' {
                    0
                } else {
                    c.len_utf8()
                };
                std::iter::repeat_n(' ', n).chain((n == 0).then_some(c))
            }));
        } else {
            out.push_str(raw);
        }
    }
    if let Some((k, span)) = length
        && k != steps
    {
        return Err(Box::new(
            Diagnostic::error(
                "E0807",
                span,
                format!("the report says `length: {k}` but lists {steps} step(s)"),
            )
            .with_primary_label(format!("{steps} step(s) above"))
            .with_help("a step line may be missing or edited: plan again, or correct the steps"),
        ));
    }
    Ok(Some(out))
}

/// `faber plan --json`'s object as a PDDL plan of the same length: each
/// step of its `plan` kept where it is written (one a line, as `--json`
/// prints them), everything else blanked. `None` when the text is not such
/// an object; an error when its `status` is not `solved`.
fn faber_plan_json(
    file: faber_compiler::FileId,
    text: &str,
) -> Result<Option<String>, Box<Diagnostic>> {
    let Ok(v) = serde_json::from_str::<serde_json::Value>(text) else {
        return Ok(None);
    };
    let (Some(plan), Some(status)) = (
        v.get("plan").and_then(|p| p.as_array()),
        v.get("status").and_then(|s| s.as_str()),
    ) else {
        return Ok(None);
    };
    if status != "solved" {
        let at = text.find("\"status\"").unwrap_or(0);
        let span = Span::new(file, at, at + "\"status\"".len());
        return Err(Box::new(
            Diagnostic::error("E0807", span, "this `faber plan` report has no plan")
                .with_primary_label(format!("status `{status}`"))
                .with_help("validate a report that says `plan for …:`, or a PDDL plan file"),
        ));
    }
    let mut out: Vec<u8> = text
        .bytes()
        .map(|b| if b == b'\n' || b == b'\r' { b } else { b' ' })
        .collect();
    let mut from = text.find("\"plan\"").unwrap_or(0);
    for step in plan {
        let Some(step) = step.as_str() else {
            return Ok(None);
        };
        let quoted = format!("\"{step}\"");
        let Some(at) = text[from..].find(&quoted).map(|i| i + from) else {
            return Ok(None);
        };
        out[at + 1..at + 1 + step.len()].copy_from_slice(step.as_bytes());
        from = at + quoted.len();
    }
    // only ASCII spaces replaced bytes outside the steps, which are whole
    Ok(String::from_utf8(out).ok())
}

/// For a PDDL DOMAIN beyond STRIPS, the domain and problem as written
/// (read again from the texts `load_problem` added to `sources`, which
/// read without errors); `None` for faber input and for STRIPS PDDL,
/// which the IR validator replays.
fn written_adl(
    sources: &SourceMap,
    loader: &FsLoader,
    args: &Args,
) -> Option<(model::Domain, model::Problem)> {
    if !is_pddl(&args.domain) {
        return None;
    }
    let df = sources.find(&loader.display(&args.domain))?;
    let pf = sources.find(&loader.display(Path::new(&args.problem)))?;
    let (d, _) = read_domain(df, &sources.get(df).text).into_result().ok()?;
    let (p, _) = read_problem(pf, &sources.get(pf).text, &d)
        .into_result()
        .ok()?;
    let adl = |c: &Option<model::Cond>| c.as_ref().is_some_and(|c| !strips(c));
    let beyond_strips = d
        .actions
        .iter()
        .any(|a| !a.written.effects.is_empty() || adl(&a.written.pre))
        || d.written_rules.iter().any(|r| !strips(&r.body))
        || p.written_goal.as_ref().is_some_and(|(g, _)| !strips(g));
    beyond_strips.then_some((d, p))
}

/// A conjunction of literals, negated ones included: what STRIPS (with
/// negative preconditions) writes.
fn strips(c: &model::Cond) -> bool {
    match c {
        model::Cond::Lit(_) => true,
        model::Cond::Not(x) => matches!(x.as_ref(), model::Cond::Lit(_)),
        model::Cond::And(cs) => cs.iter().all(strips),
        _ => false,
    }
}

/// A plan file's step in the spelling of the PDDL files (`(assemble
/// hack-34 connector-26)`); a name the files do not have is shown as read.
fn pddl_step_text(
    d: &model::Domain,
    p: &model::Problem,
    s: &faber_compiler::pddl::plan::Step,
) -> String {
    let action = d
        .actions
        .iter()
        .find(|a| a.name.name == s.action)
        .map_or(s.action.as_str(), |a| a.name.original.as_str());
    let args = s.args.iter().map(|o| {
        d.constants
            .iter()
            .chain(&p.objects)
            .find(|t| t.name.name == *o)
            .map_or(o.as_str(), |t| t.name.original.as_str())
    });
    step_text(action, args)
}

/// Runs `faber validate`.
pub fn run(args: &Args) -> Exit {
    if args.json {
        crate::document::begin("validate");
    }
    let mut sources = SourceMap::new();
    let mut loader = FsLoader::new();
    let loaded = match load_problem(&mut sources, &mut loader, &args.domain, Some(&args.problem)) {
        Ok(l) => l,
        Err(e) => return super::report(&sources, e, args.json),
    };
    emit(&sources, &loaded.warnings, args.json);
    let file = match loader.read_source(&mut sources, &args.plan) {
        Ok((file, None)) => file,
        Ok((_, Some(not_utf8))) => {
            emit(&sources, &[not_utf8], args.json);
            return Exit::Finding;
        }
        Err(e) => return super::usage(e),
    };
    let text = sources.get(file).text.clone();
    let plan_text = match faber_plan_output(file, &text) {
        Ok(Some(t)) => t,
        Ok(None) => text.clone(),
        Err(diag) => {
            emit(&sources, &[*diag], args.json);
            return Exit::Finding;
        }
    };
    let written = match read_plan(file, &plan_text).into_result() {
        Ok((s, _)) => s,
        Err(diags) => {
            emit(&sources, &diags, args.json);
            return Exit::Finding;
        }
    };
    let adl = written_adl(&sources, &loader, args);
    // Steps are shown as the plan file names them: in faber's spelling, or
    // for a domain replayed as written, in the PDDL files'.
    let texts: Vec<String> = written
        .iter()
        .map(|s| match &adl {
            Some((md, mp)) => pddl_step_text(md, mp, s),
            None => step_text(&s.action, s.args.iter().map(String::as_str)),
        })
        .collect();
    let spans: Vec<Span> = written.iter().map(|s| s.span).collect();
    let d = &loaded.domain;
    let p = &d.problems[loaded.problem];
    let pname = d.name(p.name).to_string();
    let outcome = match &adl {
        Some((md, mp)) => validate_written(md, mp, &written).map(drop),
        None => resolve(d, p, &written).and_then(|steps| validate(d, p, &steps).map(drop)),
    };
    match outcome {
        Ok(_) => {
            if args.json {
                let v = serde_json::json!({
                    "valid": true, "problem": pname, "length": written.len(),
                });
                crate::document::finish(v);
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
                crate::document::finish(v);
            } else {
                emit(&sources, &[diag], false);
            }
            Exit::Finding
        }
    }
}
