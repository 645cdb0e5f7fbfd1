//! Fuzz target: any UTF-8 text through the parser and the printer.
//!
//! Asserts what `compiler/tests/no_panic.rs` asserts for its seeded inputs:
//! no panic, every diagnostic span inside the text and on char boundaries,
//! every comment kept by the printer, and for text that parses cleanly, a
//! printed form that parses back to the same tree.
#![no_main]

use faber_compiler::syntax::parse;
use faber_compiler::{FileId, print};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    let Ok(text) = std::str::from_utf8(data) else {
        return;
    };
    let (m, diags) = parse(FileId(0), text);
    for d in &diags {
        for sp in std::iter::once(d.primary).chain(d.labels.iter().map(|l| l.span)) {
            let (a, b) = (sp.start as usize, sp.end as usize);
            assert!(
                a <= b && b <= text.len(),
                "span {a}..{b} outside the text: {d:?}"
            );
            assert!(
                text.is_char_boundary(a) && text.is_char_boundary(b),
                "span {a}..{b} splits a char: {d:?}"
            );
        }
    }
    let printed = print::module(&m, text);
    for c in &m.comments {
        assert!(printed.contains(&c.text), "comment {:?} lost", c.text);
    }
    if diags.is_empty() {
        let (back, again) = parse(FileId(0), &printed);
        assert!(
            again.is_empty(),
            "printed text does not parse: {again:?}\n{printed}"
        );
        assert_eq!(
            back.without_spans().items,
            m.without_spans().items,
            "printing changed the tree"
        );
    }
});
