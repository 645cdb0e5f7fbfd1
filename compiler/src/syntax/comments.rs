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

/// What the layout scanner [`lex`] finds outside code: comments, quoted
/// text, a `*/` that closes no comment, and the `.` that ends a clause.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) enum Lexed {
    /// A `/* … */` comment from `start`; `end` is after its `*/`, or the
    /// end of the text when it is never closed. `inner` is the first `/*`
    /// inside it, which does not open a nested comment.
    Block {
        /// The offset of its `/*`.
        start: usize,
        /// The offset after its `*/` (the text's length when unclosed).
        end: usize,
        /// Whether a `*/` closes it.
        closed: bool,
        /// A `/*` inside it.
        inner: Option<usize>,
    },
    /// A string (`"`) or quoted atom (`'`) that is never closed, opening at
    /// `start`.
    Unclosed {
        /// The offset of the opening quote.
        start: usize,
        /// `b'"'` or `b'\''`.
        quote: u8,
    },
    /// A `*/` outside any comment, at this offset.
    StrayClose(usize),
    /// A `.` followed by layout or the end of the text (the end of a
    /// clause), at this offset.
    EndDot(usize),
}

/// Scans `text` from `from` (a place outside comments and quotes) up to
/// `until` (or the end of the text when the scan does not stop earlier),
/// reporting block comments, unclosed quotes, stray `*/` and clause ends in
/// order. The scan stops after an unclosed comment or quote, which runs to
/// the end of the text.
pub(super) fn lex(text: &str, from: usize, until: usize) -> Vec<Lexed> {
    let b = text.as_bytes();
    let until = until.min(b.len());
    let mut out = Vec::new();
    let mut i = from;
    while i < until {
        match b[i] {
            b'%' => i = text[i..].find('\n').map_or(b.len(), |n| i + n),
            b'/' if b.get(i + 1) == Some(&b'*') => {
                let close = text[i + 2..].find("*/").map(|n| i + 2 + n);
                let body_end = close.unwrap_or(b.len());
                let inner = text[i + 2..body_end].find("/*").map(|n| i + 2 + n);
                let end = close.map_or(b.len(), |c| c + 2);
                out.push(Lexed::Block {
                    start: i,
                    end,
                    closed: close.is_some(),
                    inner,
                });
                if close.is_none() {
                    break;
                }
                i = end;
            }
            b'*' if b.get(i + 1) == Some(&b'/') => {
                out.push(Lexed::StrayClose(i));
                i += 2;
            }
            b'.' if b
                .get(i + 1)
                .is_none_or(|c| c.is_ascii_whitespace() || *c == b'%') =>
            {
                out.push(Lexed::EndDot(i));
                i += 1;
            }
            q @ (b'\'' | b'"') => {
                if q == b'\'' && i > 0 && b[i - 1] == b'0' && !prev_is_ident(b, i - 1) {
                    i += if b.get(i + 1) == Some(&b'\\') { 3 } else { 2 };
                    continue;
                }
                let start = i;
                i += 1;
                while i < b.len() && b[i] != q {
                    if b[i] == b'\\' {
                        i += 1;
                    }
                    i += 1;
                }
                if i >= b.len() {
                    out.push(Lexed::Unclosed { start, quote: q });
                    break;
                }
                i += 1;
            }
            _ => i += 1,
        }
    }
    out
}

/// The offset after the last character of code (not whitespace, not a
/// comment) in `text[from..until]`, where `from` is outside comments and
/// quotes; `None` when there is none. A quoted text counts as code to its
/// closing quote.
pub(super) fn last_code_end(text: &str, from: usize, until: usize) -> Option<usize> {
    let b = text.as_bytes();
    let until = until.min(b.len());
    let mut last = None;
    let mut i = from;
    while i < until {
        match b[i] {
            c if c.is_ascii_whitespace() => i += 1,
            b'%' => i = text[i..].find('\n').map_or(b.len(), |n| i + n),
            b'/' if b.get(i + 1) == Some(&b'*') => {
                i = text[i + 2..].find("*/").map_or(b.len(), |n| i + 2 + n + 2);
            }
            q @ (b'\'' | b'"') if !(q == b'\'' && i > 0 && b[i - 1] == b'0') => {
                i += 1;
                while i < b.len() && b[i] != q {
                    if b[i] == b'\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i = (i + 1).min(b.len());
                last = Some(i.min(until));
            }
            _ => {
                i += text[i..].chars().next().map_or(1, char::len_utf8);
                last = Some(i);
            }
        }
    }
    last
}

/// The first offset from `from` on that is not layout (whitespace or a
/// comment); an unclosed comment is layout to the end.
pub(super) fn skip_layout(text: &str, mut from: usize) -> usize {
    let b = text.as_bytes();
    while from < b.len() {
        if b[from].is_ascii_whitespace() {
            from += 1;
        } else if b[from] == b'%' {
            from = text[from..].find('\n').map_or(b.len(), |n| from + n);
        } else if text[from..].starts_with("/*") {
            from = text[from + 2..]
                .find("*/")
                .map_or(b.len(), |n| from + 2 + n + 2);
        } else {
            break;
        }
    }
    from
}
