//! `faber fmt [--check] FILES…`: rewrite files in the canonical layout.
//!
//! Files are rewritten atomically (temporary file, then rename); a file with
//! syntax errors is reported and left as it is. `--check` changes nothing,
//! shows a diff of what would change and exits 1 if anything would. A
//! file (or standard input) that is not UTF-8 is `E0006` at its first bad
//! byte, exit 1, and the other files are still formatted. `--json` prints
//! one document instead of the diff and the lines on standard error:
//! `files`, each with `file` and `status` (`unchanged`, `formatted`,
//! `unformatted` under `--check`, `failed` with its diagnostics), and the
//! counts.

use super::Exit;
use faber_compiler::{FileId, SourceMap, print, syntax};
use faber_driver::{FsLoader, add_source, fab_files, write_atomic};
use similar::{ChangeTag, TextDiff};
use std::io::Read;
use std::path::PathBuf;

/// Arguments of `faber fmt`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber fmt domains stdlib\n  faber fmt --check domains/tube_pull/tube_pull.fab\n  faber fmt --check --json domains\n  faber fmt - < domains/blocks/blocks.fab > blocks.fab"
)]
pub struct Args {
    /// Files or directories (searched recursively for `.fab` files); `-` reads standard input and writes standard output.
    #[arg(required = true)]
    pub paths: Vec<PathBuf>,
    /// Change nothing: show what would change and exit 1 if anything would.
    #[arg(long)]
    pub check: bool,
    /// Print one JSON document: each file's status and the counts (not
    /// with `-`).
    #[arg(long)]
    pub json: bool,
}

/// Formats one file read into `sources` (`not_utf8` its `E0006`, if it is
/// not UTF-8); `None` (with diagnostics shown) when it cannot be read as
/// text or does not parse.
fn format(
    sources: &SourceMap,
    (id, not_utf8): (FileId, Option<faber_compiler::Diagnostic>),
    json: bool,
) -> Option<String> {
    if let Some(d) = not_utf8 {
        super::emit(sources, &[d], json);
        return None;
    }
    let (module, diags) = syntax::parse(id, &sources.get(id).text);
    if diags.iter().any(|d| d.is_error()) {
        super::emit(sources, &diags, json);
        return None;
    }
    Some(print::module(&module, &sources.get(id).text))
}

/// Runs `faber fmt`.
pub fn run(args: &Args) -> Exit {
    let mut sources = SourceMap::new();
    let json = args.json;
    if json {
        crate::document::begin("fmt");
    }
    if args.paths.len() == 1 && args.paths[0].as_os_str() == "-" {
        if json {
            return super::usage(
                "`--json` and `-` would share standard output: format files, or leave out --json",
            );
        }
        let mut bytes = Vec::new();
        if let Err(e) = std::io::stdin().read_to_end(&mut bytes) {
            return super::usage(format!("standard input: {e}"));
        }
        let read = add_source(&mut sources, "<stdin>".into(), bytes);
        let text = sources.get(read.0).text.clone();
        return match format(&sources, read, false) {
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
    let mut statuses = vec![];
    for f in &files {
        let read = match loader.read_source(&mut sources, f) {
            Ok(r) => r,
            Err(e) => return super::usage(e),
        };
        let file = sources.get(read.0);
        let (name, text) = (file.name.clone(), file.text.clone());
        let Some(out) = format(&sources, read, json) else {
            failed += 1;
            statuses.push((name, "failed"));
            continue;
        };
        if out == text {
            statuses.push((name, "unchanged"));
            continue;
        }
        changed += 1;
        if args.check {
            if !json {
                print_diff(&name, &text, &out);
            }
            statuses.push((name, "unformatted"));
        } else if let Err(e) = write_atomic(f, &out) {
            return super::usage(e);
        } else {
            eprintln!("formatted {name}");
            statuses.push((name, "formatted"));
        }
    }
    if json {
        let files: Vec<serde_json::Value> = statuses
            .iter()
            .map(|(f, s)| serde_json::json!({ "file": f, "status": s }))
            .collect();
        crate::document::finish(serde_json::json!({
            "check": args.check,
            "files": files,
            "changed": changed,
            "failed": failed,
        }));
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
    // Myers' diff is quadratic in the worst case (one 200,000-goal line
    // against its formatted 200,000 lines): past the deadline `similar`
    // gives a coarser but correct diff.
    let diff = TextDiff::configure()
        .timeout(std::time::Duration::from_secs(2))
        .diff_lines(old, new);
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
