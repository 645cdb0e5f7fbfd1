//! The engine's library: `stdlib/lists.fab`, read with the Prolog reader and
//! loaded into every database (as SWI-Prolog autoloads `library(lists)`).

use crate::db::Database;
use faber_compiler::SourceMap;

/// The source of `std::lists`.
pub const LISTS: &str = faber_stdlib::LISTS;

/// Loads the library into a fresh database. The library is part of the
/// engine, so a clause that does not read or load is a bug: debug builds
/// stop here, and the tests check it too (see `stdlib_loads_cleanly`); a
/// release build skips the clause rather than panicking.
pub(crate) fn load(db: &mut Database) {
    let mut sources = SourceMap::new();
    let file = sources.add("stdlib/lists.fab", LISTS);
    let (clauses, diags) = faber_compiler::prolog::parse_program(&sources, file, db.symbols_mut());
    debug_assert!(diags.is_empty(), "std::lists does not read: {diags:?}");
    let errors = db.consult(&clauses);
    debug_assert!(errors.is_empty(), "std::lists does not load: {errors:?}");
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
