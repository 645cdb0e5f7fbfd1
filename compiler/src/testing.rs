//! The invariants every input must keep, whatever it is: checked by the
//! seeded `compiler/tests/no_panic.rs` on every `cargo test` and by the
//! fuzz target (`fuzz/fuzz_targets/parse.rs`), which both call
//! [`check_invariants`], so the fuzzer asserts exactly what the test does.
//!
//! Not part of the compiler's API (hidden from its docs): it lives here
//! because the fuzz crate is its own workspace and reaches the compiler
//! only through its library. It is pure and does not panic: a broken
//! invariant comes back as an `Err` naming it, with the input.

use crate::resolve::Loader;
use crate::syntax::parse;
use crate::{Diagnostic, FileId, SourceMap, Span, print};

/// What one input gave, for the caller's statistics.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Outcome {
    /// The parser reported no diagnostic.
    pub parsed_clean: bool,
    /// The parser reported at least one error.
    pub parse_errors: bool,
    /// The whole check (`compile`) reported at least one error.
    pub check_errors: bool,
}

/// Parses, prints and checks `input` (loading its `use`s through
/// `loader`) and checks that
///
/// - every diagnostic's spans lie inside their file, on char boundaries;
/// - the printer keeps every comment;
/// - an input that parses cleanly prints to text that parses cleanly back
///   to the same tree (modulo spans), and that text is a fixed point of
///   the printer.
///
/// A panic inside the compiler is not caught: the callers' harnesses
/// report it (libtest, libFuzzer).
pub fn check_invariants(input: &str, loader: &mut dyn Loader) -> Result<Outcome, String> {
    let fail = |what: String| format!("{what}\n--- input ---\n{input}");
    let mut sources = SourceMap::new();
    let id = sources.add("input.fab", input);
    let (m, ds) = parse(id, input);
    spans_in_range(&sources, &ds).map_err(fail)?;
    let printed = print::module(&m, input);
    if let Some(c) = m.comments.iter().find(|c| !printed.contains(&c.text)) {
        return Err(fail(format!(
            "comment {:?} lost\n--- printed ---\n{printed}",
            c.text
        )));
    }
    if ds.is_empty() {
        let (back, again) = parse(FileId(0), &printed);
        let reprinted = print::module(&back, &printed);
        let why = if !again.is_empty() {
            Some(format!("printed text does not parse: {again:#?}"))
        } else if back.without_spans().items != m.without_spans().items {
            Some("printing changed the tree".to_string())
        } else if reprinted != printed {
            Some("print is not a fixed point".to_string())
        } else {
            None
        };
        if let Some(why) = why {
            return Err(fail(format!("{why}\n--- printed ---\n{printed}")));
        }
    }
    let crate::Reported {
        value: _,
        diagnostics: checked,
    } = crate::compile(&mut sources, id, loader);
    spans_in_range(&sources, &checked).map_err(fail)?;
    Ok(Outcome {
        parsed_clean: ds.is_empty(),
        parse_errors: ds.iter().any(Diagnostic::is_error),
        check_errors: checked.iter().any(Diagnostic::is_error),
    })
}

/// Every span of every diagnostic inside its file and on char boundaries.
fn spans_in_range(sources: &SourceMap, ds: &[Diagnostic]) -> Result<(), String> {
    for d in ds {
        let spans = std::iter::once(d.primary).chain(d.labels.iter().map(|l| l.span));
        for sp in spans {
            span_ok(sources, sp).map_err(|e| format!("{e}: {d:#?}"))?;
        }
    }
    Ok(())
}

fn span_ok(sources: &SourceMap, sp: Span) -> Result<(), String> {
    let text = &sources.get(sp.file).text;
    let (a, b) = (sp.start as usize, sp.end as usize);
    if a > b || b > text.len() {
        return Err(format!(
            "span {a}..{b} outside a text of {} bytes",
            text.len()
        ));
    }
    if !text.is_char_boundary(a) || !text.is_char_boundary(b) {
        return Err(format!("span {a}..{b} not on char boundaries"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::resolve::NoFiles;

    #[test]
    fn a_clean_input_and_a_broken_one_keep_the_invariants() {
        let clean = check_invariants("% a note\nsort side = left | right;\n", &mut NoFiles);
        assert_eq!(
            clean.map(|o| o.parsed_clean && !o.parse_errors && !o.check_errors),
            Ok(true)
        );
        let broken = check_invariants("sort side = left |", &mut NoFiles);
        assert_eq!(
            broken.map(|o| (o.parsed_clean, o.parse_errors)),
            Ok((false, true))
        );
    }
}
