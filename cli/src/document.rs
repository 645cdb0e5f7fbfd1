//! One JSON document per `--json` run: whatever happens (success,
//! findings, a usage problem, a panic), standard output holds exactly one
//! JSON object, which `json.load` reads.
//!
//! A command that was given `--json` calls [`begin`] first. From then on
//! the diagnostics it shows ([`crate::cmd::emit`]) and the one-line
//! problems it reports ([`crate::cmd::usage`], [`crate::cmd::finding`]) are
//! kept here instead of printed as JSON of their own; the command prints
//! its result with [`finish`], which adds the fields every document has.
//! When a command ends without printing one (it stopped early), `main`
//! calls [`end`], which prints the error document. Every document has:
//!
//! * `faber_json`: the version of the command's schema ([`version`]);
//! * `command`: the command (`check`, `pddl import`, …);
//! * `diagnostics`: the diagnostics shown on the way, as `faber check
//!   --json` has always written them (code, severity, message, span, …).
//!
//! The error document has `exit` (the exit code) and `error` (`null`, or
//! `code`: the first error diagnostic's code, `null` for a usage problem,
//! and `message`) too. The schemas are in `docs/json.md`.

use serde_json::{Map, Value, json};
use std::sync::{Mutex, MutexGuard};

/// The name of the version field of every document.
pub const VERSION_FIELD: &str = "faber_json";

/// Each command's schema version: raised when a field of the command's
/// document changes meaning or goes away (adding a field keeps it).
const VERSIONS: &[(&str, u64)] = &[
    ("check", 1),
    ("compile", 1),
    ("demo", 1),
    ("diff", 1),
    ("draw", 1),
    ("explain", 1),
    ("eval", 1),
    ("fmt", 1),
    ("learn", 1),
    ("perceive", 1),
    ("plan", 1),
    ("pddl import", 1),
    ("pddl export", 1),
    ("query", 1),
    ("sim", 1),
    ("study", 1),
    ("test", 1),
    ("validate", 1),
];

/// The schema version of `command`'s document (1 for a command not in
/// the table, which a test keeps from happening).
pub fn version(command: &str) -> u64 {
    VERSIONS
        .iter()
        .find(|(c, _)| *c == command)
        .map_or(1, |(_, v)| *v)
}

/// The document under way.
struct Doc {
    command: &'static str,
    /// Diagnostics shown so far, as JSON objects.
    diagnostics: Vec<Value>,
    /// The first one-line problem reported (`faber: …`).
    error: Option<String>,
    /// Whether the document was printed.
    printed: bool,
}

static DOC: Mutex<Option<Doc>> = Mutex::new(None);

/// The document, even after a panic elsewhere (its data stays sound: each
/// change is one push or assignment).
fn doc() -> MutexGuard<'static, Option<Doc>> {
    DOC.lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner)
}

/// Starts the document of `command`: its output is JSON from here on.
pub fn begin(command: &'static str) {
    *doc() = Some(Doc {
        command,
        diagnostics: vec![],
        error: None,
        printed: false,
    });
}

/// Whether a document was begun (the command was given `--json`).
pub fn active() -> bool {
    doc().is_some()
}

/// Keeps diagnostics (an array of `render::to_json` objects) for the
/// document.
pub fn diagnostics(v: Value) {
    if let (Some(d), Value::Array(items)) = (doc().as_mut(), v) {
        d.diagnostics.extend(items);
    }
}

/// Keeps a one-line problem for the error document (the first is kept).
pub fn error(message: &str) {
    if let Some(d) = doc().as_mut()
        && d.error.is_none()
    {
        d.error = Some(message.to_string());
    }
}

/// The fields every document has, then `fields`' (an object; any other
/// value goes under `result`). Diagnostics kept are put before the ones
/// `fields` brings.
fn document(d: &Doc, fields: Value) -> Value {
    let mut out = Map::new();
    out.insert(VERSION_FIELD.into(), version(d.command).into());
    out.insert("command".into(), d.command.into());
    let mut diagnostics = d.diagnostics.clone();
    let fields = match fields {
        Value::Object(o) => o,
        other => Map::from_iter([("result".to_string(), other)]),
    };
    for (k, v) in fields {
        match (k.as_str(), v) {
            ("diagnostics", Value::Array(more)) => diagnostics.extend(more),
            (_, v) => {
                out.insert(k, v);
            }
        }
    }
    out.insert("diagnostics".into(), Value::Array(diagnostics));
    Value::Object(out)
}

/// `fields` (an object) with the version and `command` fields first, as
/// a document has them: for a file that holds a command's document
/// (`faber study --report`'s `report.json`).
pub fn stamped(command: &'static str, fields: Value) -> Value {
    let mut v = document(
        &Doc {
            command,
            diagnostics: vec![],
            error: None,
            printed: false,
        },
        fields,
    );
    if let Some(o) = v.as_object_mut() {
        o.remove("diagnostics");
    }
    v
}

/// Prints the command's document: `fields` (an object) with the fields
/// every document has. Only the first call of a run prints.
pub fn finish(fields: Value) {
    let mut guard = doc();
    let Some(d) = guard.as_mut() else {
        return;
    };
    if d.printed {
        eprintln!(
            "faber: internal: a second JSON document of `{}` was left out",
            d.command
        );
        return;
    }
    let v = document(d, fields);
    d.printed = true;
    drop(guard);
    println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
}

/// Ends the run: when a document was begun and not printed, prints the
/// error document with the exit code `exit`.
pub fn end(exit: u8) {
    let Some(d) = doc().take() else {
        return;
    };
    if d.printed {
        return;
    }
    let first_error = d
        .diagnostics
        .iter()
        .find(|x| x["severity"] == "error")
        .map(|x| json!({ "code": x["code"], "message": x["message"] }));
    let error = match (&d.error, first_error) {
        (Some(m), _) => json!({ "code": null, "message": m }),
        (None, Some(e)) => e,
        (None, None) if exit == 0 => Value::Null,
        (None, None) => json!({ "code": null, "message": format!("exit {exit}") }),
    };
    let v = document(&d, json!({ "exit": exit, "error": error }));
    println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
}

/// For an argument error (clap's, before any command ran): the error
/// document of the command the arguments name, when they ask for
/// `--json` (before a `--`).
pub fn argument_error(args: &[String], message: &str) {
    let words: Vec<&str> = args
        .iter()
        .skip(1)
        .map(String::as_str)
        .take_while(|a| *a != "--")
        .collect();
    if !words.contains(&"--json") {
        return;
    }
    let mut names = words.iter().filter(|a| !a.starts_with('-'));
    let command = match names.next() {
        Some(&"pddl") => match names.next() {
            Some(&"import") => "pddl import",
            Some(&"export") => "pddl export",
            _ => return,
        },
        Some(c) => match VERSIONS.iter().find(|(name, _)| name == c) {
            Some((name, _)) => name,
            None => return,
        },
        None => return,
    };
    begin(command);
    error(message.trim().trim_start_matches("error: "));
    end(2);
}

#[cfg(test)]
mod tests {
    use super::*;

    fn doc_of(command: &'static str) -> Doc {
        Doc {
            command,
            diagnostics: vec![json!({ "code": "W0001", "severity": "warning" })],
            error: None,
            printed: false,
        }
    }

    #[test]
    fn a_document_has_the_version_the_command_and_every_diagnostic() {
        let v = document(
            &doc_of("validate"),
            json!({ "valid": false, "diagnostics": [{ "code": "E0809" }] }),
        );
        assert_eq!(v[VERSION_FIELD], 1);
        assert_eq!(v["command"], "validate");
        assert_eq!(v["valid"], false);
        let codes: Vec<&str> = v["diagnostics"]
            .as_array()
            .map(|a| a.iter().filter_map(|d| d["code"].as_str()).collect())
            .unwrap_or_default();
        assert_eq!(codes, ["W0001", "E0809"]);
    }

    #[test]
    fn a_value_that_is_not_an_object_goes_under_result() {
        let v = document(&doc_of("check"), json!([1, 2]));
        assert_eq!(v["result"], json!([1, 2]));
        assert_eq!(v["command"], "check");
    }

    #[test]
    fn every_command_has_a_version() {
        for (c, v) in VERSIONS {
            assert_eq!(version(c), *v, "{c}");
            assert!(*v >= 1, "{c}");
        }
    }
}
