//! faber's shared vocabulary, which every other crate speaks.
//!
//! - [`span`]: files, byte spans and the source map of a run;
//! - [`diag`]: the one [`Diagnostic`] type, the [`Reported`] result shape of
//!   every entry point that reads source, and the [`CodeInfo`] format of the
//!   code registries;
//! - [`ir`]: the checked, serialisable domain (names and symbols, terms and
//!   clauses, spatial definitions with their numeric meaning, tools, scenes,
//!   states, actions, problems, learning tasks and hypotheses).
//!
//! The crate depends on no parser and does no IO: the solver, the simulator
//! and the learner use it without linking the compiler's grammar or a Prolog
//! machine. The compiler re-exports it (`faber_compiler::ir`, `::span`,
//! `::diag`), so either path names the same types.

pub mod diag;
pub mod ir;
pub mod span;

pub use diag::{CodeInfo, Diagnostic, Reported, Severity};
pub use span::{FileId, SourceMap, Span};
