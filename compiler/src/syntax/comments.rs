//! Finds the comments of a source text for the printer, skipping quoted
//! atoms, strings and `0'c` character codes the way the grammar reads them.

use crate::ast::Comment;
use crate::span::{FileId, Span};

/// All comments of `text` in order.
pub(super) fn scan(file: FileId, text: &str) -> Vec<Comment> {
    let b = text.as_bytes();
    let mut out = Vec::new();
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'%' => {
                let end = text[i..].find('\n').map_or(b.len(), |n| i + n);
                let end = trim_end(text, i, end);
                out.push(comment(file, text, i, end));
                i = end;
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let end = text[i + 2..].find("*/").map_or(b.len(), |n| i + 2 + n + 2);
                out.push(comment(file, text, i, end));
                i = end;
            }
            q @ (b'\'' | b'"') => {
                // `0'c` is a character code, not a quote.
                if q == b'\'' && i > 0 && b[i - 1] == b'0' && !prev_is_ident(b, i - 1) {
                    i += if b.get(i + 1) == Some(&b'\\') { 3 } else { 2 };
                    continue;
                }
                i += 1;
                while i < b.len() && b[i] != q {
                    if b[i] == b'\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i += 1;
            }
            _ => i += 1,
        }
    }
    out
}

fn prev_is_ident(b: &[u8], i: usize) -> bool {
    i > 0 && (b[i - 1].is_ascii_alphanumeric() || b[i - 1] == b'_')
}

fn trim_end(text: &str, start: usize, mut end: usize) -> usize {
    while end > start && text.as_bytes()[end - 1].is_ascii_whitespace() {
        end -= 1;
    }
    end
}

fn comment(file: FileId, text: &str, start: usize, end: usize) -> Comment {
    Comment {
        text: text[start..end].to_string(),
        span: Span::new(file, start, end),
    }
}
