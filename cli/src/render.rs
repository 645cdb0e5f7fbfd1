//! Rendering diagnostics at the edge: ariadne for people, JSON for scripts.
//!
//! The compiler's [`Diagnostic`] values are neutral; only here do they
//! become text. Colour is used only when standard error is a terminal (and
//! `NO_COLOR` is unset).

use ariadne::{Color, Config, IndexType, Label, Report, ReportKind};
use faber_compiler::diag::{Diagnostic, Severity};
use faber_compiler::span::SourceMap;
use std::io::{IsTerminal, Write};

/// Whether standard error gets colour.
pub fn colour() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// Writes diagnostics to standard error (text) or standard output (`--json`).
pub fn emit(sources: &SourceMap, diags: &[Diagnostic], json: bool) {
    if json {
        let out = serde_json::to_string_pretty(&to_json(sources, diags)).unwrap_or_default();
        println!("{out}");
    } else {
        let text = render(sources, diags, colour());
        let _ = std::io::stderr().write_all(text.as_bytes());
    }
}

/// [`emit`] when there is something to show (unlike `check`, which
/// always reports, even `[]` with `--json`).
pub fn emit_some(sources: &SourceMap, diags: &[Diagnostic], json: bool) {
    if !diags.is_empty() {
        emit(sources, diags, json);
    }
}

/// Renders diagnostics as text, optionally in colour.
pub fn render(sources: &SourceMap, diags: &[Diagnostic], colour: bool) -> String {
    let mut out = Vec::new();
    for d in diags {
        render_one(sources, d, colour, &mut out);
    }
    let errors = diags.iter().filter(|d| d.is_error()).count();
    let warnings = diags.len() - errors;
    if errors + warnings > 0 {
        let mut parts = vec![];
        if errors > 0 {
            parts.push(format!(
                "{errors} error{}",
                if errors == 1 { "" } else { "s" }
            ));
        }
        if warnings > 0 {
            parts.push(format!(
                "{warnings} warning{}",
                if warnings == 1 { "" } else { "s" }
            ));
        }
        let _ = writeln!(out, "{}", parts.join(", "));
    }
    String::from_utf8_lossy(&out).into_owned()
}

fn render_one(sources: &SourceMap, d: &Diagnostic, colour: bool, out: &mut Vec<u8>) {
    let file = sources.get(d.primary.file);
    let name = file.name.clone();
    let (kind, col) = match d.severity {
        Severity::Error => (ReportKind::Error, Color::Red),
        Severity::Warning => (ReportKind::Warning, Color::Yellow),
    };
    let clamp = |r: std::ops::Range<usize>, len: usize| {
        let s = r.start.min(len);
        s..r.end.clamp(s, len)
    };
    let primary = clamp(d.primary.range(), file.text.len());
    let mut report = Report::build(kind, (name.clone(), primary.clone()))
        .with_config(
            Config::default()
                .with_color(colour)
                .with_index_type(IndexType::Byte),
        )
        .with_code(d.code)
        .with_message(&d.message);
    let mut label = Label::new((name.clone(), primary)).with_color(col);
    label = label.with_message(if d.primary_label.is_empty() {
        "here"
    } else {
        &d.primary_label
    });
    report = report.with_label(label);
    let mut extra_files = vec![];
    for l in &d.labels {
        let f = sources.get(l.span.file);
        let r = clamp(l.span.range(), f.text.len());
        report = report.with_label(
            Label::new((f.name.clone(), r))
                .with_message(&l.message)
                .with_color(Color::Blue),
        );
        if l.span.file != d.primary.file {
            extra_files.push(l.span.file);
        }
    }
    for n in &d.notes {
        report = report.with_note(n);
    }
    if let Some(h) = &d.help {
        report = report.with_help(h);
    }
    let mut cache: Vec<(String, String)> = vec![(name, file.text.clone())];
    for f in extra_files {
        let sf = sources.get(f);
        if !cache.iter().any(|(n, _)| *n == sf.name) {
            cache.push((sf.name.clone(), sf.text.clone()));
        }
    }
    let _ = report.finish().write(ariadne::sources(cache), &mut *out);
}

/// The JSON shape of diagnostics: one object each, positions 1-based.
pub fn to_json(sources: &SourceMap, diags: &[Diagnostic]) -> serde_json::Value {
    let pos = |span: faber_compiler::Span| {
        let f = sources.get(span.file);
        let (line, column) = f.line_col(span.start as usize);
        let (end_line, end_column) = f.line_col(span.end as usize);
        serde_json::json!({
            "file": f.name, "line": line, "column": column,
            "end_line": end_line, "end_column": end_column,
            "start": span.start, "end": span.end,
        })
    };
    serde_json::Value::Array(
        diags
            .iter()
            .map(|d| {
                serde_json::json!({
                    "code": d.code,
                    "severity": d.severity,
                    "message": d.message,
                    "span": pos(d.primary),
                    "label": d.primary_label,
                    "labels": d.labels.iter().map(|l| serde_json::json!({"span": pos(l.span), "message": l.message})).collect::<Vec<_>>(),
                    "notes": d.notes,
                    "help": d.help,
                })
            })
            .collect(),
    )
}
