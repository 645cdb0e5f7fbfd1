//! `faber explain [CODE]`: the long explanation of a diagnostic code, or
//! the list of every code when none is given.
//!
//! Each crate that reports codes keeps its registry as a table of
//! [`CodeInfo`] (one format, examples executed by each crate's tests):
//! the compiler's language and PDDL codes (`faber_compiler::codes`) and the
//! engine's runtime codes (`faber_logic::codes`) and the driver's codes of
//! the files a domain names (`faber_driver::codes`) and the simulator's
//! codes of behaviours a backend cannot run (`faber_world::codes`). [`REGISTRIES`] chains
//! them, here and nowhere else: this is the one crate that sees them all.

use faber_compiler::CodeInfo;
use faber_compiler::codes;

/// Arguments of `faber explain`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber explain E0204\n  faber explain\n  faber explain E0204 --json"
)]
pub struct Args {
    /// A code such as `E0204` or `W0001`; without one, every code is listed.
    pub code: Option<String>,
    /// List every code with its title (as when no code is given).
    #[arg(long, conflicts_with = "code")]
    pub list: bool,
    /// Print one JSON document: the code's `code`, `title` and
    /// `explanation`, or (no code) `codes`, each with its `code` and `title`.
    #[arg(long)]
    pub json: bool,
}

/// Every registry, in the order `--list` shows them (by range: the
/// language, PDDL, the engine, the driver's robot files, the simulator).
pub const REGISTRIES: [&[CodeInfo]; 5] = [
    codes::LANGUAGE,
    codes::PDDL,
    faber_logic::codes::ENGINE,
    faber_driver::codes::ROBOT,
    faber_world::codes::BACKEND,
];

/// Every registered code.
fn all() -> impl Iterator<Item = &'static CodeInfo> {
    REGISTRIES.into_iter().flatten()
}

/// Looks a code up (case-insensitive).
fn lookup(code: &str) -> Option<&'static CodeInfo> {
    all().find(|c| c.code.eq_ignore_ascii_case(code))
}

/// Whether `faber explain CODE` has an explanation for this code.
pub fn has_explanation(code: &str) -> bool {
    lookup(code).is_some()
}

/// Runs `faber explain`.
pub fn run(args: &Args) -> super::Exit {
    if args.json {
        crate::document::begin("explain");
    }
    let Some(code) = args.code.as_deref().filter(|_| !args.list) else {
        if args.json {
            let codes: Vec<serde_json::Value> = all()
                .map(|c| serde_json::json!({ "code": c.code, "title": c.title }))
                .collect();
            crate::document::finish(serde_json::json!({ "codes": codes }));
        } else {
            for c in all() {
                println!("{}  {}", c.code, c.title);
            }
        }
        return super::Exit::Ok;
    };
    match lookup(code) {
        Some(c) if args.json => {
            crate::document::finish(serde_json::json!({
                "code": c.code,
                "title": c.title,
                "explanation": c.explanation.trim_end(),
            }));
            super::Exit::Ok
        }
        Some(c) => {
            println!("{}: {}\n\n{}", c.code, c.title, c.explanation.trim_end());
            super::Exit::Ok
        }
        None => super::usage(format!(
            "unknown code `{code}`; `faber explain --list` lists them"
        )),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn lookup_ignores_case() {
        assert_eq!(lookup("e0204").map(|c| c.code), Some("E0204"));
        assert_eq!(lookup("e0911").map(|c| c.code), Some("E0911"));
        assert!(lookup("E0000").is_none());
    }

    #[test]
    fn no_code_is_registered_twice_and_each_registry_keeps_its_range() {
        let codes: std::collections::BTreeSet<&str> = all().map(|c| c.code).collect();
        assert_eq!(codes.len(), all().count(), "a code is registered twice");
        let ranges: [fn(&str) -> bool; 4] =
            [|h| h < "08", |h| h == "08", |h| h == "09", |h| h == "10"];
        for (table, in_range) in REGISTRIES.iter().zip(ranges) {
            for c in *table {
                assert!(
                    in_range(&c.code[1..3]),
                    "{} is in the wrong registry",
                    c.code
                );
            }
        }
    }
}
