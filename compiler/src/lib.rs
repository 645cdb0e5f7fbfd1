//! The faber compiler: source text in, checked IR and diagnostics out.
//!
//! Pipeline: [`syntax`] (pest, private) → [`ast`] with spans → [`resolve`]
//! (modules, `use std::…`) → [`check`] (sorts, arity, variables, actions,
//! spatial definitions) → [`ir::Domain`]. [`print`] turns an AST (or, through
//! [`unlower`], an IR clause) back into canonical source. [`ops`] is the one
//! Prolog operator table and [`escape`] the one quoting of atoms and strings,
//! shared by the parser, the printer and the engine's writer. Nothing in
//! this crate does IO: files come in through a [`resolve::Loader`] supplied
//! by the caller.

pub mod ast;
pub mod ast_eq;
pub mod builtins;
pub mod check;
pub mod codes;
pub mod diff;
pub mod escape;
pub mod ide;
pub mod ops;
pub mod pddl;
pub mod print;
pub mod prolog;
pub mod resolve;
pub mod stdlib;
pub mod syntax;
pub mod terms;
#[doc(hidden)]
pub mod testing;
pub mod unlower;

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
) -> Reported<ir::Domain> {
    let mut diags = Vec::new();
    let program = resolve::resolve(sources, root, loader, &mut diags);
    let Reported {
        value: domain,
        diagnostics: mut more,
    } = check::check(&program);
    diags.append(&mut more);
    let mut domain = domain;
    if let Some(d) = &mut domain {
        d.files = sources.iter().map(|(_, f)| f.name.clone()).collect();
        debug_assert_eq!(
            d.check_invariants(),
            Vec::<String>::new(),
            "the checker built a broken IR"
        );
    }
    diag::sort(&mut diags);
    Reported::new(domain, diags)
}
