//! `faber compile FILE -o OUT.json`: check and write the IR.

use crate::loader::write_atomic;
use crate::render;
use faber_compiler::SourceMap;
use std::path::PathBuf;
use std::process::ExitCode;

/// Arguments of `faber compile`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  faber compile domains/tube_pull/tube_pull.fab -o tube_pull.json"
)]
pub struct Args {
    /// The root file.
    pub file: PathBuf,
    /// Where to write the IR (JSON); standard output when absent.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print diagnostics as JSON.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber compile`.
pub fn run(args: &Args) -> ExitCode {
    let mut sources = SourceMap::new();
    let (domain, diags) = match super::compile_file(&mut sources, &args.file) {
        Ok(r) => r,
        Err(e) => return super::fail(e),
    };
    if !diags.is_empty() {
        render::emit(&sources, &diags, args.json);
    }
    let Some(domain) = domain else {
        return ExitCode::from(1);
    };
    let json = match domain.to_json() {
        Ok(j) => j,
        Err(e) => return super::fail(format!("cannot serialise the IR: {e}")),
    };
    match &args.output {
        Some(out) => {
            if let Err(e) = write_atomic(out, &json) {
                return super::fail(format!("{}: {e}", out.display()));
            }
            eprintln!("wrote {}", out.display());
        }
        None => println!("{json}"),
    }
    ExitCode::SUCCESS
}
