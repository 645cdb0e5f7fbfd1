//! The compiler's diagnostics as the protocol's: the code, its
//! explanation's file as `codeDescription`, secondary labels as related
//! information, the primary label, notes and help in the message.

use crate::stdlib::Stdlib;
use crate::world::Snapshot;
use faber_compiler::{Diagnostic, Severity};
use lsp_types as lsp;

/// The diagnostics of a snapshot's root file, converted.
pub fn of_root(snap: &Snapshot, stdlib: &Stdlib) -> Vec<lsp::Diagnostic> {
    snap.analysis
        .diagnostics
        .iter()
        .filter(|d| d.primary.file == snap.root())
        .map(|d| convert(snap, stdlib, d))
        .collect()
}

/// The message shown: the message, its primary label, notes and help.
pub fn message(d: &Diagnostic) -> String {
    let mut m = d.message.clone();
    if !d.primary_label.is_empty() {
        m.push_str(&format!(" ({})", d.primary_label));
    }
    for n in &d.notes {
        m.push_str(&format!("\n\nnote: {n}"));
    }
    if let Some(h) = &d.help {
        m.push_str(&format!("\n\nhelp: {h}"));
    }
    m
}

/// One diagnostic, converted.
pub fn convert(snap: &Snapshot, stdlib: &Stdlib, d: &Diagnostic) -> lsp::Diagnostic {
    let related: Vec<lsp::DiagnosticRelatedInformation> = d
        .labels
        .iter()
        .filter_map(|l| {
            Some(lsp::DiagnosticRelatedInformation {
                location: snap.location(l.span)?,
                message: l.message.clone(),
            })
        })
        .collect();
    let href = stdlib
        .explanation_path(d.code)
        .and_then(|p| lsp::Url::from_file_path(p).ok());
    lsp::Diagnostic {
        range: snap.range(d.primary),
        severity: Some(match d.severity {
            Severity::Error => lsp::DiagnosticSeverity::ERROR,
            Severity::Warning => lsp::DiagnosticSeverity::WARNING,
        }),
        code: Some(lsp::NumberOrString::String(d.code.to_string())),
        code_description: href.map(|href| lsp::CodeDescription { href }),
        source: Some("faber".to_string()),
        message: message(d),
        related_information: (!related.is_empty()).then_some(related),
        tags: None,
        data: Some(serde_json::json!({ "explain": format!("faber explain {}", d.code) })),
    }
}
