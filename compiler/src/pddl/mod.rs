//! PDDL interop: reading PDDL domains and problems into faber's AST, and
//! writing faber action models and problems as PDDL.

use crate::codes::CodeInfo;

/// The diagnostic codes of PDDL import (`E08xx`).
pub const CODES: &[CodeInfo] = &[];
