//! Plain Prolog: reading `.pl` files and query goals in Edinburgh syntax
//! straight to IR clauses, without faber's declarations or checks.
//!
//! This is what the engine uses for `faber query FILE.pl` and for the
//! differential tests against SWI-Prolog. A `.pl` file may hold only
//! clauses and directives; directives come back as clauses whose head is the
//! atom `':-'` and whose body is the directive's goal.

use crate::Reported;
use crate::ast::{Item, TermKind};
use crate::diag::Diagnostic;
use crate::ir::{Clause, Interner, Symbol, Term};
use crate::span::{FileId, SourceMap, Span};
use crate::syntax;
use crate::terms::TermLowerer;

/// Reads the clauses of a Prolog file.
pub fn parse_program(
    sources: &SourceMap,
    file: FileId,
    symbols: &mut Interner,
) -> (Vec<Clause>, Vec<Diagnostic>) {
    let text = &sources.get(file).text;
    let (module, mut diags) = syntax::parse_prolog(file, text);
    let mut clauses = Vec::new();
    for item in &module.items {
        match item {
            Item::Clause(c) => {
                if let Some(d) = head_error(&c.head) {
                    diags.push(d);
                    continue;
                }
                let mut lw = TermLowerer::new(symbols);
                let head = lw.lower(&c.head);
                let body = match &c.body {
                    Some(b) => lw.lower_body(b),
                    None => Vec::new(),
                };
                clauses.push(Clause {
                    head,
                    body,
                    var_names: lw.finish(),
                    span: Some(c.span),
                });
            }
            other => diags.push(
                Diagnostic::error(
                    "E0005",
                    other.span(),
                    "faber declarations are not allowed in a Prolog file",
                )
                .with_help("use a `.fab` file for faber items, or write this as Prolog clauses"),
            ),
        }
    }
    // At most 100 errors a file, as `compile` reports them.
    crate::cap_errors(&mut diags);
    (clauses, diags)
}

/// The error for a clause head that is not callable, if it is not.
pub fn head_error(head: &crate::ast::Term) -> Option<Diagnostic> {
    let what = match &head.kind {
        TermKind::Atom(_) | TermKind::Compound { .. } => return None,
        TermKind::Var(_) | TermKind::Anon => "a variable",
        TermKind::Int(_) | TermKind::Float(_) => "a number",
        TermKind::Str(_) => "a string",
        TermKind::List { .. } => "a list",
    };
    Some(
        Diagnostic::error(
            "E0301",
            head.span,
            format!("a clause head must be an atom or a compound term, not {what}"),
        )
        .with_primary_label("not callable"),
    )
}

/// Reads one goal (a final `.` is optional); spans point into `text` as file
/// `file`. The value is the goal with the names of its variables, by number.
pub fn parse_query_at(
    file: FileId,
    text: &str,
    symbols: &mut Interner,
) -> Reported<(Term, Vec<Symbol>)> {
    let read = syntax::parse_term(file, text);
    match read.value {
        Some(t) => {
            let mut lw = TermLowerer::new(symbols);
            let term = lw.lower(&t);
            Reported::new(Some((term, lw.finish())), read.diagnostics)
        }
        None if read.diagnostics.is_empty() => Reported::failed(vec![Diagnostic::error(
            "E0001",
            Span::new(file, 0, text.len()),
            "invalid goal",
        )]),
        None => Reported::failed(read.diagnostics),
    }
}

/// Reads one goal with spans in file id 0 (add the text to a [`SourceMap`]
/// first and use [`parse_query_at`] to render errors against it).
pub fn parse_query(text: &str, symbols: &mut Interner) -> Reported<(Term, Vec<Symbol>)> {
    parse_query_at(FileId(0), text, symbols)
}
