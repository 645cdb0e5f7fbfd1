//! The one diagnostic type of faber.
//!
//! Every stage that reads source (parser, resolver, checker, PDDL import,
//! the Prolog reader) reports [`Diagnostic`] values and goes on where it
//! can; entry points return them in a [`Reported`]. The engine's errors
//! become diagnostics through `faber_logic::EngineError::to_diagnostic`.
//! Nothing here renders: the CLI turns diagnostics into terminal text
//! (ariadne) or JSON at the edge. Messages are lowercase and have no final
//! period. Codes are listed, with their explanations, in [`CodeInfo`]
//! tables: one per crate, chained by `faber explain` (`cli/src/cmd/explain.rs`).

use crate::span::Span;
use serde::{Deserialize, Serialize};

/// How bad a diagnostic is.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, Hash, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Severity {
    /// Compilation cannot produce IR.
    Error,
    /// Suspicious but accepted.
    Warning,
}

/// A secondary span with a short message.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Label {
    /// Where.
    pub span: Span,
    /// What about it.
    pub message: String,
}

/// One finding at a source span.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
pub struct Diagnostic {
    /// A stable code such as `E0201`; see [`CodeInfo`] and `faber explain`.
    pub code: &'static str,
    /// Error or warning.
    pub severity: Severity,
    /// One line, lowercase, no final period.
    pub message: String,
    /// The place the message is about.
    pub primary: Span,
    /// A short message shown at the primary span (may be empty).
    pub primary_label: String,
    /// Other places that explain the finding.
    pub labels: Vec<Label>,
    /// Extra facts.
    pub notes: Vec<String>,
    /// What to do about it.
    pub help: Option<String>,
}

impl Diagnostic {
    /// An error with a code, at a span.
    pub fn error(code: &'static str, primary: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            code,
            severity: Severity::Error,
            message: message.into(),
            primary,
            primary_label: String::new(),
            labels: Vec::new(),
            notes: Vec::new(),
            help: None,
        }
    }

    /// A warning with a code, at a span.
    pub fn warning(code: &'static str, primary: Span, message: impl Into<String>) -> Diagnostic {
        Diagnostic {
            severity: Severity::Warning,
            ..Diagnostic::error(code, primary, message)
        }
    }

    /// Sets the message at the primary span.
    pub fn with_primary_label(mut self, message: impl Into<String>) -> Diagnostic {
        self.primary_label = message.into();
        self
    }

    /// Adds a secondary label.
    pub fn with_label(mut self, span: Span, message: impl Into<String>) -> Diagnostic {
        self.labels.push(Label {
            span,
            message: message.into(),
        });
        self
    }

    /// Adds a note.
    pub fn with_note(mut self, note: impl Into<String>) -> Diagnostic {
        self.notes.push(note.into());
        self
    }

    /// Sets the help text.
    pub fn with_help(mut self, help: impl Into<String>) -> Diagnostic {
        self.help = Some(help.into());
        self
    }

    /// True for errors.
    pub fn is_error(&self) -> bool {
        self.severity == Severity::Error
    }
}

/// Sorts diagnostics by file and position (a stable sort: diagnostics at
/// one place keep the order they were found in).
pub fn sort(diags: &mut [Diagnostic]) {
    diags.sort_by_key(|d| (d.primary.file, d.primary.start, d.primary.end));
}

/// What every entry point that reads source returns: the value when one
/// could be made (for the compiler, when there are no errors) and every
/// diagnostic found on the way, warnings included.
#[derive(Debug, Clone, PartialEq)]
pub struct Reported<T> {
    /// The value; `None` when errors prevented it.
    pub value: Option<T>,
    /// Every diagnostic, errors and warnings.
    pub diagnostics: Vec<Diagnostic>,
}

impl<T> Reported<T> {
    /// A value with these diagnostics; the value is dropped when one of
    /// them is an error.
    pub fn new(value: Option<T>, diagnostics: Vec<Diagnostic>) -> Reported<T> {
        let value = if diagnostics.iter().any(Diagnostic::is_error) {
            None
        } else {
            value
        };
        Reported { value, diagnostics }
    }

    /// Only errors: no value.
    pub fn failed(diagnostics: Vec<Diagnostic>) -> Reported<T> {
        Reported {
            value: None,
            diagnostics,
        }
    }

    /// True when some diagnostic is an error.
    pub fn has_errors(&self) -> bool {
        self.diagnostics.iter().any(Diagnostic::is_error)
    }

    /// The value, or the diagnostics when there is none.
    pub fn into_result(self) -> Result<(T, Vec<Diagnostic>), Vec<Diagnostic>> {
        match self.value {
            Some(v) => Ok((v, self.diagnostics)),
            None => Err(self.diagnostics),
        }
    }

    /// Maps the value.
    pub fn map<U>(self, f: impl FnOnce(T) -> U) -> Reported<U> {
        Reported {
            value: self.value.map(f),
            diagnostics: self.diagnostics,
        }
    }
}

/// One code of a registry: its title and a long explanation (`faber
/// explain`). Every crate that reports codes keeps one table of these, in
/// this format; the explanations' examples are executed by tests.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct CodeInfo {
    /// `E0001`.
    pub code: &'static str,
    /// A one-line title.
    pub title: &'static str,
    /// A few paragraphs with an example and the fix.
    pub explanation: &'static str,
}
