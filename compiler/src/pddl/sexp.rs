//! S-expressions of PDDL text, with byte spans.
//!
//! PDDL is case-insensitive: atoms are lowercased here, once, so that every
//! later stage compares names directly. `;` starts a comment to the end of
//! the line. An unbalanced parenthesis is reported as `E0801` at the place
//! it was found (or where the unclosed list opened). Reading is a loop and
//! dropping takes lists apart without recursion, so nesting of any depth
//! reads; the walks over conditions grow their stack
//! ([`crate::terms::with_stack`]).

use crate::diag::Diagnostic;
use crate::span::{FileId, Span};

/// One s-expression.
#[derive(Debug, Clone, PartialEq)]
pub struct Sexp {
    /// An atom or a list.
    pub kind: SexpKind,
    /// Where, parentheses included.
    pub span: Span,
}

/// The two kinds of s-expressions.
#[derive(Debug, Clone, PartialEq)]
pub enum SexpKind {
    /// A name, variable (`?x`), keyword (`:action`) or number, lowercased.
    Atom(String),
    /// `( … )`
    List(Vec<Sexp>),
}

/// Takes a list apart without recursion: the drop glue of a list nested
/// 100,000 deep would recurse once per level.
impl Drop for Sexp {
    fn drop(&mut self) {
        let SexpKind::List(items) = &mut self.kind else {
            return;
        };
        if items.iter().all(|s| matches!(s.kind, SexpKind::Atom(_))) {
            return;
        }
        let mut stack = std::mem::take(items);
        while let Some(mut s) = stack.pop() {
            if let SexpKind::List(items) = &mut s.kind {
                stack.append(items);
            }
        }
    }
}

impl Sexp {
    /// The atom's text, if this is an atom.
    pub fn atom(&self) -> Option<&str> {
        match &self.kind {
            SexpKind::Atom(a) => Some(a),
            SexpKind::List(_) => None,
        }
    }

    /// The list's items, if this is a list.
    pub fn list(&self) -> Option<&[Sexp]> {
        match &self.kind {
            SexpKind::List(l) => Some(l),
            SexpKind::Atom(_) => None,
        }
    }

    /// True when this is a list whose first item is the atom `head`.
    pub fn is_form(&self, head: &str) -> bool {
        self.list()
            .and_then(|l| l.first())
            .and_then(Sexp::atom)
            .is_some_and(|a| a == head)
    }
}

/// Reads every top-level s-expression of a text.
pub(crate) fn parse(file: FileId, text: &str) -> Result<Vec<Sexp>, Box<Diagnostic>> {
    let bytes = text.as_bytes();
    let mut stack: Vec<(usize, Vec<Sexp>)> = Vec::new();
    let mut top = Vec::new();
    let mut i = 0;
    while i < bytes.len() {
        let c = bytes[i];
        if c == b';' {
            while i < bytes.len() && bytes[i] != b'\n' {
                i += 1;
            }
        } else if c.is_ascii_whitespace() {
            i += 1;
        } else if c == b'(' {
            stack.push((i, Vec::new()));
            i += 1;
        } else if c == b')' {
            let Some((start, items)) = stack.pop() else {
                return Err(Box::new(
                    Diagnostic::error(
                        "E0801",
                        Span::new(file, i, i + 1),
                        "unmatched closing parenthesis",
                    )
                    .with_primary_label("no list is open here")
                    .with_help("remove this `)` or add the `(` it was meant to close"),
                ));
            };
            i += 1;
            let s = Sexp {
                kind: SexpKind::List(items),
                span: Span::new(file, start, i),
            };
            match stack.last_mut() {
                Some((_, parent)) => parent.push(s),
                None => top.push(s),
            }
        } else {
            let start = i;
            while i < bytes.len() {
                let b = bytes[i];
                // `?` starts a variable even without a space before it:
                // `(aircraft?a)` is `(aircraft ?a)`, as other PDDL readers take it.
                let var_start = b == b'?' && i > start;
                if b.is_ascii_whitespace() || b == b'(' || b == b')' || b == b';' || var_start {
                    break;
                }
                i += 1;
            }
            let s = Sexp {
                kind: SexpKind::Atom(text[start..i].to_lowercase()),
                span: Span::new(file, start, i),
            };
            match stack.last_mut() {
                Some((_, parent)) => parent.push(s),
                None => top.push(s),
            }
        }
    }
    if let Some((start, _)) = stack.last() {
        return Err(Box::new(
            Diagnostic::error(
                "E0801",
                Span::new(file, *start, *start + 1),
                "unclosed parenthesis",
            )
            .with_primary_label("this list is never closed")
            .with_help("add the missing `)` before the end of the file"),
        ));
    }
    Ok(top)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reads_nested_lists_lowercased_without_comments() {
        let f = FileId(0);
        let s = parse(f, "(Define ; c\n (x ?Y))").expect("parses");
        assert_eq!(s.len(), 1);
        let l = s[0].list().expect("list");
        assert_eq!(l[0].atom(), Some("define"));
        assert_eq!(l[1].list().map(<[Sexp]>::len), Some(2));
        assert_eq!(l[1].list().and_then(|x| x[1].atom()), Some("?y"));
        assert_eq!(s[0].span, Span::new(f, 0, 20));
        let s = parse(f, "(p?x)").expect("parses");
        assert_eq!(s[0].list().map(<[Sexp]>::len), Some(2));
    }

    #[test]
    fn unbalanced_parentheses_are_errors_at_their_place() {
        let e = parse(FileId(0), "(a (b)").expect_err("unclosed");
        assert_eq!((e.code, e.primary.start), ("E0801", 0));
        let e = parse(FileId(0), "(a))").expect_err("unmatched");
        assert_eq!((e.code, e.primary.start), ("E0801", 3));
    }
}
