//! Formatting with the canonical printer (`faber fmt`): the edits that
//! turn a document into the printer's text, line by line, and for a range
//! only those that touch it.

use faber_compiler::ide::{LineCol, LineIndex};
use faber_compiler::{FileId, print, syntax};
use lsp_types as lsp;
use similar::{DiffOp, TextDiff};

/// What `faber fmt` writes for `text`, or `None` when it has syntax errors.
pub fn canonical(text: &str) -> Option<String> {
    let (module, diags) = syntax::parse(FileId(0), text);
    if diags.iter().any(|d| d.is_error()) {
        return None;
    }
    Some(print::module(&module, text))
}

/// The edits from `text` to its canonical form, each replacing whole lines
/// (`lines` is the range of lines to keep edits for; all when `None`).
pub fn edits(text: &str, lines: Option<(u32, u32)>) -> Vec<lsp::TextEdit> {
    let Some(new) = canonical(text) else {
        return vec![];
    };
    if new == text {
        return vec![];
    }
    let index = LineIndex::new(text);
    let old_lines: Vec<&str> = text.split_inclusive('\n').collect();
    let new_lines: Vec<&str> = new.split_inclusive('\n').collect();
    let diff = TextDiff::from_slices(&old_lines, &new_lines);
    // Byte offset of each old line's start.
    let mut starts = Vec::with_capacity(old_lines.len() + 1);
    let mut at = 0;
    for l in &old_lines {
        starts.push(at);
        at += l.len();
    }
    starts.push(at);
    let mut out = vec![];
    for op in diff.ops() {
        let (old, new_range) = match *op {
            DiffOp::Equal { .. } => continue,
            DiffOp::Delete {
                old_index,
                old_len,
                new_index,
            } => (old_index..old_index + old_len, new_index..new_index),
            DiffOp::Insert {
                old_index,
                new_index,
                new_len,
            } => (old_index..old_index, new_index..new_index + new_len),
            DiffOp::Replace {
                old_index,
                old_len,
                new_index,
                new_len,
            } => (
                old_index..old_index + old_len,
                new_index..new_index + new_len,
            ),
        };
        if let Some((from, to)) = lines {
            let (a, b) = (old.start as u32, old.end.max(old.start + 1) as u32 - 1);
            if b < from || a > to {
                continue;
            }
        }
        let start = index.position(text, starts[old.start]);
        let end = index.position(text, starts[old.end]);
        let pos = |p: LineCol| lsp::Position::new(p.line, p.col);
        out.push(lsp::TextEdit::new(
            lsp::Range::new(pos(start), pos(end)),
            new_lines[new_range].concat(),
        ));
    }
    out
}

/// Applies edits to a text (for tests and the fuzz check): edits must not
/// overlap; they are applied from the last to the first.
pub fn apply(text: &str, edits: &[lsp::TextEdit]) -> String {
    let index = LineIndex::new(text);
    let mut spans: Vec<(usize, usize, &str)> = edits
        .iter()
        .map(|e| {
            let off = |p: lsp::Position| {
                index.offset(
                    text,
                    LineCol {
                        line: p.line,
                        col: p.character,
                    },
                )
            };
            (off(e.range.start), off(e.range.end), e.new_text.as_str())
        })
        .collect();
    spans.sort_by_key(|s| std::cmp::Reverse((s.0, s.1)));
    let mut out = text.to_string();
    for (a, b, t) in spans {
        out.replace_range(a..b, t);
    }
    out
}

#[cfg(test)]
mod tests {
    //! The edits reproduce the printer's text exactly.
    use super::*;

    #[test]
    fn applying_the_edits_gives_the_canonical_text() {
        let text = "sort  a;\n\n\n\nobject x ,y:a;\n% c\nsort b<:a;";
        let e = edits(text, None);
        assert!(!e.is_empty());
        assert_eq!(apply(text, &e), canonical(text).expect("parses"));
        assert!(edits(&canonical(text).expect("parses"), None).is_empty());
        assert!(edits("sort a", None).is_empty(), "syntax errors: no edits");
    }
}
