//! `faber compile FILE [-o OUT.json]`: check and write the IR (standard
//! output without `-o`). Exit 1 when the file has errors (nothing is
//! written), 2 when it cannot be read or the output cannot be written.

use super::Exit;
use super::write_output;
use std::path::PathBuf;

/// Arguments of `faber compile`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Example:\n  faber compile domains/tube_pull/tube_pull.fab -o tube_pull.json"
)]
pub struct Args {
    /// The root file.
    pub file: PathBuf,
    /// Where to write the IR (JSON); standard output when absent or `-`.
    #[arg(short, long)]
    pub output: Option<PathBuf>,
    /// Print diagnostics as JSON.
    #[arg(long)]
    pub json: bool,
    /// Indent the IR for reading by eye (compact, one line, by default).
    #[arg(long)]
    pub pretty: bool,
}

/// Runs `faber compile`.
pub fn run(args: &Args) -> Exit {
    let domain = match super::compile_domain(&args.file, args.json) {
        Ok((d, _)) => d,
        Err(e) => return e,
    };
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
        Ok(()) => Exit::Ok,
        Err(e) => super::usage(e),
    }
}
