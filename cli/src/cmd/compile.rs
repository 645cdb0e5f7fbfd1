//! `faber compile FILE [-o OUT.json]`: check and write the IR (standard
//! output without `-o`). Exit 1 when the file has errors (nothing is
//! written), 2 when it cannot be read or the output cannot be written.
//! With `--json` the diagnostics and, without `-o`, the IR (under `ir`)
//! are one JSON document.

use super::Exit;
use super::write_output;
use std::path::{Path, PathBuf};

/// Arguments of `faber compile`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber compile domains/tube_pull/tube_pull.fab -o tube_pull.json\n  faber compile domains/blocks/blocks.fab --pretty --json > blocks.json"
)]
pub struct Args {
    /// The root file.
    pub file: PathBuf,
    /// Where to write the IR (JSON); standard output when absent or `-`.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print one JSON document: the diagnostics, and the IR under `ir`
    /// when it goes to standard output.
    #[arg(long)]
    pub json: bool,
    /// Indent the IR for reading by eye (compact, one line, by default).
    #[arg(long)]
    pub pretty: bool,
}

/// Runs `faber compile`.
pub fn run(args: &Args) -> Exit {
    if args.json {
        crate::document::begin("compile");
    }
    let domain = match super::compile_domain(&args.file, args.json) {
        Ok((d, _)) => d,
        Err(e) => return e,
    };
    let to_stdout = args.output.as_deref().is_none_or(|p| p == Path::new("-"));
    if args.json && to_stdout {
        // The IR inside the document: standard output holds one value.
        return match serde_json::to_value(&domain) {
            Ok(ir) => {
                crate::document::finish(serde_json::json!({ "output": null, "ir": ir }));
                Exit::Ok
            }
            Err(e) => super::usage(format!("cannot serialise the IR: {e}")),
        };
    }
    let json = if args.pretty {
        domain.to_json_pretty()
    } else {
        domain.to_json()
    };
    let json = match json {
        Ok(j) => j,
        Err(e) => return super::usage(format!("cannot serialise the IR: {e}")),
    };
    match write_output(args.output.as_deref(), &json) {
        Ok(()) => {
            if args.json {
                let output = args.output.as_ref().map(|p| p.display().to_string());
                crate::document::finish(serde_json::json!({ "output": output }));
            }
            Exit::Ok
        }
        Err(e) => super::usage(e),
    }
}
