//! `faber explain CODE`: the long explanation of a diagnostic code.

use faber_compiler::codes;
use std::process::ExitCode;

/// Arguments of `faber explain`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  faber explain E0204\n  faber explain --list")]
pub struct Args {
    /// A code such as `E0204` or `W0001`.
    #[arg(required_unless_present = "list")]
    pub code: Option<String>,
    /// List every code with its title.
    #[arg(long)]
    pub list: bool,
}

/// Runs `faber explain`.
pub fn run(args: &Args) -> ExitCode {
    if args.list {
        for c in codes::all() {
            println!("{}  {}", c.code, c.title);
        }
        return ExitCode::SUCCESS;
    }
    let code = args.code.as_deref().unwrap_or_default();
    match codes::lookup(code) {
        Some(c) => {
            println!("{}: {}\n\n{}", c.code, c.title, c.explanation.trim_end());
            ExitCode::SUCCESS
        }
        None => super::fail(format!(
            "unknown code `{code}`; `faber explain --list` lists them"
        )),
    }
}
