//! `faber check FILES…`: parse, resolve and type-check, report every finding;
//! and each behaviour that the simulator cannot run (W1101, at its
//! declaration, listing the primitives it has).

use super::Exit;
use faber_compiler::SourceMap;
use faber_driver::fab_files;
use std::path::PathBuf;

/// Arguments of `faber check`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber check domains/tube_pull\n  faber check --json stdlib/geometry.fab"
)]
pub struct Args {
    /// Files or directories (searched recursively for `.fab` files).
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Print one JSON document (the diagnostics) on standard output.
    #[arg(long)]
    pub json: bool,
    /// Treat warnings as errors.
    #[arg(long)]
    pub deny_warnings: bool,
}

/// W1101 at each behaviour the simulator cannot run, listing what it has.
fn unbound_behaviours(d: &faber_compiler::ir::Domain) -> Vec<faber_compiler::Diagnostic> {
    let has: Vec<String> = faber_sim::PRIMITIVES
        .iter()
        .map(|p| p.signature())
        .collect();
    faber_world::unbound(d, &faber_sim::PRIMITIVES)
        .into_iter()
        .filter_map(|u| {
            let span = u.span?;
            Some(
                faber_compiler::Diagnostic::warning(
                    "W1101",
                    span,
                    format!(
                        "the simulator cannot run behaviour `{}`: {}",
                        u.behaviour, u.why
                    ),
                )
                .with_note(format!("the simulator's primitives: {}", has.join(", ")))
                .with_help("a behaviour binds to the primitive of its name; see docs/backends.md"),
            )
        })
        .collect()
}

/// Runs `faber check`.
pub fn run(args: &Args) -> Exit {
    if args.json {
        crate::document::begin("check");
    }
    let files = match fab_files(&args.paths) {
        Ok(f) if f.is_empty() => return super::usage("no `.fab` files found"),
        Ok(f) => f,
        Err(e) => return super::usage(e),
    };
    let mut sources = SourceMap::new();
    let mut all = vec![];
    for f in &files {
        match super::compile_file(&mut sources, f) {
            Ok(faber_compiler::Reported {
                diagnostics: mut diags,
                value,
            }) => {
                if let Some(d) = &value {
                    diags.extend(unbound_behaviours(d));
                }
                for d in diags {
                    // A module used by several roots is checked with each: report once.
                    let name = &sources.get(d.primary.file).name;
                    if !all
                        .iter()
                        .any(|(n, e): &(String, faber_compiler::Diagnostic)| {
                            n == name
                                && e.code == d.code
                                && e.primary.range() == d.primary.range()
                                && e.message == d.message
                        })
                    {
                        all.push((name.clone(), d));
                    }
                }
            }
            Err(e) => return super::usage(e),
        }
    }
    let diags: Vec<_> = all.into_iter().map(|(_, d)| d).collect();
    super::emit(&sources, &diags, args.json);
    let errors = diags.iter().filter(|d| d.is_error()).count();
    if args.json {
        crate::document::finish(serde_json::json!({
            "files": files.iter().map(|f| f.display().to_string()).collect::<Vec<_>>(),
            "errors": errors,
            "warnings": diags.len() - errors,
        }));
    }
    if errors > 0 || (args.deny_warnings && !diags.is_empty()) {
        Exit::Finding
    } else {
        if !args.json && diags.is_empty() {
            eprintln!(
                "checked {} file{}: no problems",
                files.len(),
                if files.len() == 1 { "" } else { "s" }
            );
        }
        Exit::Ok
    }
}
