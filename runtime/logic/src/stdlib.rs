//! The engine's library: `stdlib/lists.fab`, read with the Prolog reader and
//! loaded into every database (as SWI-Prolog autoloads `library(lists)`).

use crate::db::Database;
use faber_compiler::SourceMap;

/// The source of `std::lists`.
pub const LISTS: &str = faber_stdlib::LISTS;

/// Loads the library into a fresh database. The library is part of the
/// engine, so a clause that does not load is a bug caught by the tests (see
/// `stdlib_loads_cleanly`); it is skipped rather than panicking here.
pub(crate) fn load(db: &mut Database) {
    let mut sources = SourceMap::new();
    let file = sources.add("stdlib/lists.fab", LISTS);
    let (clauses, _diags) = faber_compiler::prolog::parse_program(&sources, file, db.symbols_mut());
    let _ = db.consult(&clauses);
    db.mark_library();
}

/// The diagnostics and load errors of the library (empty when it is sound).
pub fn check() -> Vec<String> {
    let mut db = Database::with_symbols_bare();
    let mut sources = SourceMap::new();
    let file = sources.add("stdlib/lists.fab", LISTS);
    let (clauses, diags) = faber_compiler::prolog::parse_program(&sources, file, db.symbols_mut());
    let mut out: Vec<String> = diags
        .iter()
        .map(|d| format!("{}: {}", d.code, d.message))
        .collect();
    out.extend(db.consult(&clauses).iter().map(|e| e.to_string()));
    out
}
