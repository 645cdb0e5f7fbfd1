//! The registry of diagnostic codes and their long explanations (`faber explain`).
//!
//! Ranges: `E00xx` syntax, `E01xx` modules and names, `E02xx` sorts,
//! `E03xx` predicates and clauses, `E04xx` spatial definitions, `E05xx`
//! tools and scenes, `E06xx` actions and problems, `E07xx` learning and
//! hypotheses, `E08xx` PDDL import, `E09xx` runtime errors; `W…` warnings.

/// One code with its explanation.
#[derive(Debug, Clone, Copy)]
pub struct CodeInfo {
    /// `E0001`.
    pub code: &'static str,
    /// A one-line title.
    pub title: &'static str,
    /// A few paragraphs with an example and the fix.
    pub explanation: &'static str,
}

/// All codes of the language.
pub const LANGUAGE: &[CodeInfo] = &[];

/// Looks a code up (case-insensitive).
pub fn lookup(code: &str) -> Option<&'static CodeInfo> {
    all().find(|c| c.code.eq_ignore_ascii_case(code))
}

/// Every registered code.
pub fn all() -> impl Iterator<Item = &'static CodeInfo> {
    LANGUAGE.iter().chain(crate::pddl::CODES.iter())
}
