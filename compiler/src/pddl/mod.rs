//! PDDL interop: reading PDDL domains and problems into faber's AST, and
//! writing faber action models and problems as PDDL.
//!
//! ```text
//! PDDL text ──sexp──▶ Sexp ──read──▶ model::{Domain, Problem} ──to_ast──▶ ast::Module (faber source via print)
//!                                                     └──────lower─────▶ ir::Domain (planner input)
//! ir::Domain ──write──▶ PDDL domain + problem text
//! PDDL plan text ──plan──▶ steps (for `faber validate`)
//! ```
//!
//! Names: PDDL is case-insensitive and allows `-` in names; faber atoms are
//! `[a-z][a-zA-Z0-9_]*`. [`mangle`] lowercases and turns every other
//! character into `_` (a name that does not start with a letter gets a `p_`
//! prefix). Two PDDL names that mangle to one faber name are an error
//! (`E0805`). Export writes faber names as they are (legal PDDL), so PDDL →
//! faber → PDDL keeps meaning and plan validity, with `-` read as `_`.
//!
//! The codes reported here (`E08xx`, `W08xx`) are explained, with examples
//! the tests run, in [`crate::codes::PDDL`].

use crate::ir;
use crate::span::FileId;

pub mod cond;
pub mod lower;
pub mod model;
pub mod plan;
pub mod read;
pub mod sexp;
pub mod to_ast;
pub mod write;

pub use lower::PddlNames;

/// A PDDL name as a legal faber atom.
pub fn mangle(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            let c = c.to_ascii_lowercase();
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_lowercase()) {
        out.insert_str(0, "p_");
    }
    out
}

/// Reads a PDDL domain and problem and lowers them to IR (one problem),
/// with the PDDL spelling of every action and object the import renamed.
///
/// Warnings come back with the value; any error fails the whole read.
pub fn read_ir(
    domain_file: FileId,
    domain_text: &str,
    problem_file: FileId,
    problem_text: &str,
) -> crate::Reported<(ir::Domain, lower::PddlNames)> {
    let (d, mut warns) = match read::read_domain(domain_file, domain_text).into_result() {
        Ok(r) => r,
        Err(errors) => return crate::Reported::failed(errors),
    };
    let (p, w2) = match read::read_problem(problem_file, problem_text, &d).into_result() {
        Ok(r) => r,
        Err(errors) => return crate::Reported::failed(errors),
    };
    warns.extend(w2);
    let ir = lower::lower(&d, Some(&p));
    let names = lower::pddl_names(&d, Some(&p), &ir);
    crate::Reported::new(Some((ir, names)), warns)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mangle_gives_legal_faber_atoms() {
        assert_eq!(mangle("drive-truck"), "drive_truck");
        assert_eq!(mangle("Truck1"), "truck1");
        assert_eq!(mangle("1st"), "p_1st");
        assert_eq!(mangle("a.b"), "a_b");
    }
}
