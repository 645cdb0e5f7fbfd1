//! `faber fmt [--check] FILES…`: rewrite files in the canonical layout.
//!
//! Files are rewritten atomically (temporary file, then rename); a file with
//! syntax errors is reported and left as it is. `--check` changes nothing,
//! shows a diff of what would change and exits 1 if anything would.

use crate::loader::{fab_files, write_atomic};
use crate::render;
use faber_compiler::{SourceMap, print, syntax};
use similar::{ChangeTag, TextDiff};
use std::io::Read;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `faber fmt`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber fmt domains stdlib\n  faber fmt --check domains/tube_pull/tube_pull.fab\n  faber fmt - < in.fab > out.fab"
)]
pub struct Args {
    /// Files or directories (searched recursively for `.fab` files); `-` reads standard input and writes standard output.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Change nothing: show what would change and exit 1 if anything would.
    #[arg(long)]
    pub check: bool,
}

/// Formats one text; `None` (with diagnostics shown) when it does not parse.
fn format(sources: &mut SourceMap, name: &str, text: String) -> Option<String> {
    let id = sources.add(name, text);
    let (module, diags) = syntax::parse(id, &sources.get(id).text);
    if diags.iter().any(|d| d.is_error()) {
        render::emit(sources, &diags, false);
        return None;
    }
    Some(print::module(&module, &sources.get(id).text))
}

/// Runs `faber fmt`.
pub fn run(args: &Args) -> ExitCode {
    let mut sources = SourceMap::new();
    if args.paths.len() == 1 && args.paths[0].as_os_str() == "-" {
        let mut text = String::new();
        if let Err(e) = std::io::stdin().read_to_string(&mut text) {
            return super::fail(format!("standard input: {e}"));
        }
        return match format(&mut sources, "<stdin>", text.clone()) {
            Some(out) => {
                print!("{out}");
                if args.check && out != text {
                    ExitCode::from(1)
                } else {
                    ExitCode::SUCCESS
                }
            }
            None => ExitCode::from(1),
        };
    }
    let files = match fab_files(&args.paths) {
        Ok(f) if f.is_empty() => return super::fail("no `.fab` files found"),
        Ok(f) => f,
        Err(e) => return super::fail(e),
    };
    let (mut changed, mut failed) = (0, 0);
    for f in &files {
        let name = f.display().to_string();
        let text = match std::fs::read_to_string(f) {
            Ok(t) => t,
            Err(e) => return super::fail(format!("{name}: {e}")),
        };
        let Some(out) = format(&mut sources, &name, text.clone()) else {
            failed += 1;
            continue;
        };
        if out == text {
            continue;
        }
        changed += 1;
        if args.check {
            print_diff(&name, &text, &out);
        } else if let Err(e) = write_atomic(f, &out) {
            return super::fail(format!("{name}: {e}"));
        } else {
            eprintln!("formatted {name}");
        }
    }
    if args.check && changed > 0 {
        eprintln!(
            "{changed} file{} would be reformatted",
            if changed == 1 { "" } else { "s" }
        );
    }
    if failed > 0 || (args.check && changed > 0) {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}

fn print_diff(name: &str, old: &str, new: &str) {
    let diff = TextDiff::from_lines(old, new);
    println!("--- {name}\n+++ {name} (formatted)");
    for group in diff.grouped_ops(2) {
        for op in group {
            for change in diff.iter_changes(&op) {
                let sign = match change.tag() {
                    ChangeTag::Delete => "-",
                    ChangeTag::Insert => "+",
                    ChangeTag::Equal => " ",
                };
                print!("{sign}{change}");
                if change.missing_newline() {
                    println!();
                }
            }
        }
    }
}
