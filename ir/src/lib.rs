//! faber's shared vocabulary, which every other crate speaks.
//!
//! - [`span`]: files, byte spans and the source map of a run;
//! - [`diag`]: the one [`Diagnostic`] type, the [`Reported`] result shape of
//!   every entry point that reads source, and the [`CodeInfo`] format of the
//!   code registries;
//! - [`ir`]: the checked, serialisable domain (names and symbols, terms and
//!   clauses, spatial definitions with their numeric meaning, tools, scenes,
//!   states, actions, problems, learning tasks and hypotheses);
//! - [`roles`]: what each placement of a scene is (the table, a tube, a
//!   cube, a tool), the one classification every crate uses.
//!
//! The crate depends on serde, serde_json and serde_stacker only (the IR's
//! JSON form), on no parser, and does no IO: the solver, the world and the
//! simulator use it without linking the compiler's grammar or a Prolog
//! machine. The compiler re-exports it (`faber_compiler::ir`, `::span`,
//! `::diag`), so either path names the same types.

pub mod diag;
pub mod ir;
pub mod roles;
pub mod span;

pub use diag::{CodeInfo, Diagnostic, Reported, Severity};
pub use span::{FileId, SourceMap, Span};
