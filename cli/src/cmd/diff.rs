//! `faber diff A.fab B.fab [--json]`: how the clauses of two files differ,
//! hypothesis by hypothesis (hg, hs, examples) and predicate by predicate
//! (rules and facts), modulo the names of variables and the order of
//! literals. The comparison is `faber_compiler::diff`; this module prints
//! it.
//!
//! ```text
//! $ faber diff domains/tube_pull/expected/initial.fab domains/tube_pull/expected/final.fab
//! hypothesis tool_pose
//!   hg:
//!     + attached_side(Handle, Hook, Side)
//!   hs:
//!     - attached_side(Handle, Hook, right)
//!     ~ right -> Side (generalised)
//!         in_tube_side(Box, Tube, right) -> in_tube_side(Box, Tube, Side)
//! …
//! ```
//!
//! Exit codes: 0 the same, 1 different, 2 a usage problem or a file that
//! cannot be read or has errors (two files that cannot be compared).

use super::Exit;
use faber_compiler::diff::{Change, ClauseDiff, Diff, ExampleKey, Presence, diff_domains};
use faber_compiler::{SourceMap, ir};
use std::fmt::Write as _;
use std::path::{Path, PathBuf};

/// Arguments of `faber diff`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber diff domains/tube_pull/expected/initial.fab domains/tube_pull/expected/final.fab   # exit 1: they differ\n  faber diff domains/tube_pull/expected/final.fab domains/tube_pull/expected/final.fab --json"
)]
pub struct Args {
    /// The first file (the old side).
    pub a: PathBuf,
    /// The second file (the new side).
    pub b: PathBuf,
    /// Print the differences as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
}

/// Compiles one side: its errors shown (warnings are not the diff's
/// business); exit 2 when it cannot be read or has errors.
fn load(path: &Path, json: bool) -> Result<ir::Domain, Exit> {
    let mut sources = SourceMap::new();
    let reported = super::compile_file(&mut sources, path).map_err(super::usage)?;
    let errors: Vec<_> = reported
        .diagnostics
        .iter()
        .filter(|d| d.is_error())
        .cloned()
        .collect();
    if !errors.is_empty() {
        super::emit(&sources, &errors, json);
        return Err(super::usage(format!(
            "{}: has errors, so it cannot be compared",
            path.display()
        )));
    }
    reported
        .value
        .ok_or_else(|| super::usage(format!("{}: cannot be compiled", path.display())))
}

/// Runs `faber diff`.
pub fn run(args: &Args) -> Exit {
    if args.json {
        crate::document::begin("diff");
    }
    let a = match load(&args.a, args.json) {
        Ok(d) => d,
        Err(e) => return e,
    };
    let b = match load(&args.b, args.json) {
        Ok(d) => d,
        Err(e) => return e,
    };
    let diff = diff_domains(&a, &b);
    if args.json {
        let mut v = serde_json::to_value(&diff).unwrap_or_default();
        if let Some(o) = v.as_object_mut() {
            o.insert("same".into(), diff.is_empty().into());
            o.insert("a".into(), args.a.display().to_string().into());
            o.insert("b".into(), args.b.display().to_string().into());
        }
        crate::document::finish(v);
    } else if diff.is_empty() {
        eprintln!(
            "{} and {}: the same clauses (up to variable names and literal order)",
            args.a.display(),
            args.b.display()
        );
    } else {
        print!("{}", text(&diff));
    }
    if diff.is_empty() {
        Exit::Ok
    } else {
        Exit::Finding
    }
}

/// The differences as text: `+` added, `-` removed, `~` a constant
/// generalised to a variable (or a variable specialised to a constant).
fn text(d: &Diff) -> String {
    let mut out = String::new();
    for h in &d.hypotheses {
        let _ = match h.presence {
            Presence::Both => writeln!(out, "hypothesis {}", h.concept),
            Presence::A => writeln!(out, "hypothesis {}: only in the first file", h.concept),
            Presence::B => writeln!(out, "hypothesis {}: only in the second file", h.concept),
        };
        clause(&mut out, "hg", &h.hg);
        clause(&mut out, "hs", &h.hs);
        if !h.examples_removed.is_empty() || !h.examples_added.is_empty() {
            out.push_str("  examples:\n");
            for e in &h.examples_removed {
                example(&mut out, '-', e);
            }
            for e in &h.examples_added {
                example(&mut out, '+', e);
            }
        }
    }
    for p in &d.predicates {
        let _ = writeln!(out, "clauses of {}/{}", p.name, p.arity);
        for c in &p.removed {
            lines(&mut out, "  - ", c);
        }
        for c in &p.added {
            lines(&mut out, "  + ", c);
        }
        for c in &p.changed {
            lines(&mut out, "  ~ ", &c.a);
            changes(&mut out, c, "    ");
        }
    }
    let (h, p) = (d.hypotheses.len(), d.predicates.len());
    let _ = writeln!(
        out,
        "{h} hypothes{} and {p} predicate{} differ",
        if h == 1 { "is" } else { "es" },
        if p == 1 { "" } else { "s" }
    );
    out
}

fn clause(out: &mut String, which: &str, c: &ClauseDiff) {
    if c.is_empty() {
        return;
    }
    let _ = writeln!(out, "  {which}:");
    changes(out, c, "    ");
}

fn changes(out: &mut String, c: &ClauseDiff, indent: &str) {
    for l in &c.removed {
        let _ = writeln!(out, "{indent}- {l}");
    }
    for l in &c.added {
        let _ = writeln!(out, "{indent}+ {l}");
    }
    for g in &c.generalised {
        change(out, g, "generalised", indent);
    }
    for s in &c.specialised {
        change(out, s, "specialised", indent);
    }
}

fn change(out: &mut String, c: &Change, what: &str, indent: &str) {
    let _ = writeln!(out, "{indent}{}", change_head(c, what));
    for l in &c.literals {
        let _ = writeln!(out, "{indent}    {} -> {}", l.a, l.b);
    }
}

/// `~ right -> Side (generalised)`: a changed term, as this command and
/// the summaries ([`summary`]) word it.
fn change_head(c: &Change, what: &str) -> String {
    format!("~ {} -> {} ({what})", c.from, c.to)
}

/// How many removed (or added) literals a [`summary`] names before it
/// counts the rest.
const NAMED: usize = 3;

/// A clause's changes in short phrases, worded as this command words them,
/// each after `which` (`hs`, `hg`): `hs ~ right -> Side (generalised, in 3
/// literals)`, `hs - touching(Handle, Cube, right)`, `hs + …`; past
/// [`NAMED`] removed (or added) literals the rest are counted (`hs - 4
/// more`). For the table and the timeline of `faber learn`.
pub fn summary(which: &str, c: &ClauseDiff) -> Vec<String> {
    let mut out = vec![];
    let mut changed = |list: &[Change], what: &str| {
        for g in list {
            let head = change_head(g, what);
            out.push(match g.literals.len() {
                0 | 1 => format!("{which} {head}"),
                n => format!("{which} {}, in {n} literals)", head.trim_end_matches(')')),
            });
        }
    };
    changed(&c.generalised, "generalised");
    changed(&c.specialised, "specialised");
    for (sign, list) in [('-', &c.removed), ('+', &c.added)] {
        for l in list.iter().take(NAMED) {
            out.push(format!("{which} {sign} {l}"));
        }
        if list.len() > NAMED {
            out.push(format!("{which} {sign} {} more", list.len() - NAMED));
        }
    }
    out
}

fn example(out: &mut String, sign: char, e: &ExampleKey) {
    let _ = writeln!(
        out,
        "    {sign} example {} {} {}: {}",
        e.trial, e.label, e.medium, e.atom
    );
}

/// A clause (possibly over several lines) with `lead` before its first line.
fn lines(out: &mut String, lead: &str, text: &str) {
    for (i, l) in text.lines().enumerate() {
        if i == 0 {
            let _ = writeln!(out, "{lead}{l}");
        } else {
            let _ = writeln!(out, "{}{l}", " ".repeat(lead.len()));
        }
    }
}
