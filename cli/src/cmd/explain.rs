//! `faber explain CODE`: the long explanation of a diagnostic code.
//!
//! The compiler's codes come from `faber_compiler::codes`; the engine's
//! runtime codes (`E09xx`) are written once, in `runtime/logic/CODES.md`, as
//! `## CODE title` sections, and read from there.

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

/// The engine's runtime codes.
const RUNTIME_CODES: &str = include_str!("../../../runtime/logic/CODES.md");

/// `(code, title, explanation)` of every code: the compiler's, then the runtime's.
fn all_codes() -> Vec<(String, String, String)> {
    let mut out: Vec<(String, String, String)> = codes::all()
        .map(|c| {
            (
                c.code.to_string(),
                c.title.to_string(),
                c.explanation.trim_end().to_string(),
            )
        })
        .collect();
    for section in RUNTIME_CODES.split("\n## ").skip(1) {
        let (head, body) = section.split_once('\n').unwrap_or((section, ""));
        if let Some((code, title)) = head.trim().split_once(' ') {
            out.push((code.to_string(), title.to_string(), body.trim().to_string()));
        }
    }
    out
}

/// Runs `faber explain`.
pub fn run(args: &Args) -> ExitCode {
    let all = all_codes();
    if args.list {
        for (code, title, _) in &all {
            println!("{code}  {title}");
        }
        return ExitCode::SUCCESS;
    }
    let code = args.code.as_deref().unwrap_or_default();
    match all.iter().find(|(c, _, _)| c.eq_ignore_ascii_case(code)) {
        Some((c, title, text)) => {
            println!("{c}: {title}\n\n{text}");
            ExitCode::SUCCESS
        }
        None => super::fail(format!(
            "unknown code `{code}`; `faber explain --list` lists them"
        )),
    }
}
