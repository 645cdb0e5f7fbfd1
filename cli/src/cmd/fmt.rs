//! `faber fmt [--check] FILES…`: rewrite files in the canonical layout.
//!
//! Files are rewritten atomically (temporary file, then rename); a file with
//! syntax errors is reported and left as it is. `--check` changes nothing,
//! shows a diff of what would change and exits 1 if anything would.

use super::Exit;
use crate::render;
use faber_compiler::{SourceMap, print, syntax};
use faber_driver::{FsLoader, fab_files, write_atomic};
use similar::{ChangeTag, TextDiff};
use std::io::Read;
use std::path::PathBuf;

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
pub fn run(args: &Args) -> Exit {
    let mut sources = SourceMap::new();
    if args.paths.len() == 1 && args.paths[0].as_os_str() == "-" {
        let mut text = String::new();
        if let Err(e) = std::io::stdin().read_to_string(&mut text) {
            return super::usage(format!("standard input: {e}"));
        }
        return match format(&mut sources, "<stdin>", text.clone()) {
            Some(out) => {
                print!("{out}");
                if args.check && out != text {
                    Exit::Finding
                } else {
                    Exit::Ok
                }
            }
            None => Exit::Finding,
        };
    }
    let files = match fab_files(&args.paths) {
        Ok(f) if f.is_empty() => return super::usage("no `.fab` files found"),
        Ok(f) => f,
        Err(e) => return super::usage(e),
    };
    let loader = FsLoader::new();
    let (mut changed, mut failed) = (0, 0);
    for f in &files {
        let (name, text) = match loader.read(f) {
            Ok(r) => r,
            Err(e) => return super::usage(e),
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
            return super::usage(e);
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
        Exit::Finding
    } else {
        Exit::Ok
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
