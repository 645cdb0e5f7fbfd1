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
    cap_errors(&mut diags);
    Reported::new(domain, diags)
}

/// The errors reported per file at most; the rest are counted in one more
/// error, `E0010`.
pub const MAX_ERRORS_PER_FILE: usize = 100;

/// Keeps the first [`MAX_ERRORS_PER_FILE`] errors of each file of `diags`
/// (sorted by position, as [`diag::sort`] leaves them) and replaces the
/// others by one `E0010` where the first of them was, saying how many they
/// are. Warnings are kept. A file of garbage has an error on every line;
/// its first hundred say what is wrong, and writing each of 20,000 costs
/// every later stage (rendering, an editor) time for nothing.
pub fn cap_errors(diags: &mut Vec<Diagnostic>) {
    use std::collections::HashMap;
    let mut count: HashMap<FileId, usize> = HashMap::new();
    let mut hidden: HashMap<FileId, (Span, usize)> = HashMap::new();
    diags.retain(|d| {
        if !d.is_error() {
            return true;
        }
        let n = count.entry(d.primary.file).or_default();
        *n += 1;
        if *n <= MAX_ERRORS_PER_FILE {
            return true;
        }
        hidden.entry(d.primary.file).or_insert((d.primary, 0)).1 += 1;
        false
    });
    if hidden.is_empty() {
        return;
    }
    let mut hidden: Vec<(FileId, (Span, usize))> = hidden.into_iter().collect();
    hidden.sort_by_key(|(f, _)| *f);
    for (_, (span, n)) in hidden {
        diags.push(
            Diagnostic::error(
                "E0010",
                span,
                format!(
                    "and {n} more error{} in this file",
                    if n == 1 { "" } else { "s" }
                ),
            )
            .with_primary_label("the next error is here")
            .with_note(format!(
                "at most {MAX_ERRORS_PER_FILE} errors are shown for each file"
            ))
            .with_help("fix the errors shown and check again"),
        );
    }
    diag::sort(diags);
}
