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
pub mod pddl;
pub mod print;
pub mod prolog;
pub mod resolve;
pub mod stdlib;
pub mod syntax;
pub mod terms;

pub use faber_ir::{CodeInfo, Diagnostic, Reported, Severity};
pub use faber_ir::{FileId, SourceMap, Span};
pub use faber_ir::{diag, ir, span};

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
    diag::sort(&mut diags);
    (if has_errors { None } else { domain }, diags)
}
