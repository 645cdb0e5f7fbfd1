//! The faber compiler: source text in, checked IR and diagnostics out.
//!
//! Pipeline: [`syntax`] (pest, private) → [`ast`] with spans → [`resolve`]
//! (modules, `use std::…`) → [`check`] (sorts, arity, variables, actions,
//! spatial definitions) → [`ir::Domain`]. [`print`] turns an AST back into
//! canonical source. Nothing in this crate does IO: files come in through a
//! [`resolve::Loader`] supplied by the caller.

pub mod ast;
pub mod ast_eq;
pub mod builtins;
pub mod check;
pub mod codes;
pub mod diag;
pub mod ir;
pub mod pddl;
pub mod print;
pub mod prolog;
pub mod resolve;
pub mod span;
pub mod stdlib;
pub mod syntax;
pub mod terms;

pub use diag::{Diagnostic, Diagnostics, Severity};
pub use span::{FileId, SourceMap, Span};

/// Parses, resolves and checks `root` (already in `sources`), loading the
/// files it `use`s through `loader`. Returns the IR when there are no errors,
/// and every diagnostic (errors and warnings) sorted by position.
pub fn compile(
    sources: &mut SourceMap,
    root: FileId,
    loader: &mut dyn resolve::Loader,
) -> (Option<ir::Domain>, Vec<Diagnostic>) {
    let mut diags = Vec::new();
    let program = resolve::resolve(sources, root, loader, &mut diags);
    let (domain, mut more) = check::check(&program);
    diags.append(&mut more);
    let has_errors = diags.iter().any(Diagnostic::is_error);
    let mut sink = Diagnostics::new();
    sink.extend(diags);
    (if has_errors { None } else { domain }, sink.into_sorted())
}
