//! The faber compiler: source text in, checked IR and diagnostics out.
//!
//! Pipeline: [`syntax`] (pest, private) → [`ast`] with spans → [`resolve`]
//! (modules, `use std::…`) → [`check`] (sorts, arity, variables, actions,
//! spatial definitions) → [`ir::Domain`]. [`print`] turns an AST back into
//! canonical source. Nothing in this crate does IO: files come in through a
//! [`resolve::Loader`] supplied by the caller.

pub mod ast;
pub mod codes;
pub mod diag;
pub mod ir;
pub mod pddl;
pub mod prolog;
pub mod span;
pub mod syntax;
pub mod terms;

pub use diag::{Diagnostic, Diagnostics, Severity};
pub use span::{FileId, SourceMap, Span};
