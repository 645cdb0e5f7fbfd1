//! Escaping the text of quoted atoms and strings: the one function behind
//! the printer's quotes (`print.rs`) and the engine's `writeq`
//! (`faber-logic`'s `write.rs`).
//!
//! The escapes are SWI-Prolog 9's `writeq`: `\\`, the quote itself, the
//! named control characters `\a \b \t \n \v \f \r`, and `\xHEX\` for any
//! other character that is not printable (the other C0 and C1 controls,
//! DEL, and Unicode spaces and format characters other than the space). The
//! reader (`syntax/lower.rs`) reads every one of them back.

/// Which quotes the text goes between.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Quote {
    /// `'…'`: a quoted atom (`"` stands bare).
    Atom,
    /// `"…"`: a string (`'` stands bare).
    Str,
}

impl Quote {
    /// The quote character.
    pub fn char(self) -> char {
        match self {
            Quote::Atom => '\'',
            Quote::Str => '"',
        }
    }
}

/// `s` between quotes, escaped.
pub fn quoted(s: &str, q: Quote) -> String {
    let mut out = String::with_capacity(s.len() + 2);
    out.push(q.char());
    escape_into(s, q, &mut out);
    out.push(q.char());
    out
}

/// Appends `s` escaped for the inside of quotes `q` to `out`.
pub fn escape_into(s: &str, q: Quote, out: &mut String) {
    let qc = q.char();
    for c in s.chars() {
        match c {
            '\\' => out.push_str("\\\\"),
            '\n' => out.push_str("\\n"),
            '\t' => out.push_str("\\t"),
            '\r' => out.push_str("\\r"),
            '\u{7}' => out.push_str("\\a"),
            '\u{8}' => out.push_str("\\b"),
            '\u{b}' => out.push_str("\\v"),
            '\u{c}' => out.push_str("\\f"),
            c if c == qc => {
                out.push('\\');
                out.push(c);
            }
            c if unprintable(c) => out.push_str(&format!("\\x{:X}\\", c as u32)),
            c => out.push(c),
        }
    }
}

/// Characters SWI-Prolog writes as `\xHEX\`: those that would not show as
/// themselves. SWI asks the C library (`iswgraph`); without Unicode tables
/// this covers the controls, the spaces other than ` `, the format
/// characters, private use and the noncharacters, but not unassigned code
/// points.
fn unprintable(c: char) -> bool {
    c.is_control() || (c.is_whitespace() && c != ' ') || format_char(c) || private_or_non(c)
}

/// Unicode's format characters (category Cf).
fn format_char(c: char) -> bool {
    matches!(
        c,
        '\u{ad}'
            | '\u{600}'..='\u{605}'
            | '\u{61c}'
            | '\u{6dd}'
            | '\u{70f}'
            | '\u{180e}'
            | '\u{200b}'..='\u{200f}'
            | '\u{202a}'..='\u{202e}'
            | '\u{2060}'..='\u{2064}'
            | '\u{2066}'..='\u{206f}'
            | '\u{feff}'
            | '\u{fff9}'..='\u{fffb}'
            | '\u{110bd}'
            | '\u{1d173}'..='\u{1d17a}'
            | '\u{e0001}'
            | '\u{e0020}'..='\u{e007f}'
    )
}

/// Private use code points and noncharacters.
fn private_or_non(c: char) -> bool {
    let u = c as u32;
    matches!(u, 0xe000..=0xf8ff | 0xf0000..=0x10ffff | 0xfdd0..=0xfdef) || u & 0xfffe == 0xfffe
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn escapes_are_those_of_swi_writeq() {
        // Each expectation was taken from SWI-Prolog 9.0.4's `writeq/1`.
        for (s, q, want) in [
            ("a\0", Quote::Atom, "'a\\x0\\'"),
            ("a\u{1}", Quote::Atom, "'a\\x1\\'"),
            ("a\u{1b}", Quote::Atom, "'a\\x1B\\'"),
            ("a\u{7f}", Quote::Atom, "'a\\x7F\\'"),
            ("a\u{a0}", Quote::Atom, "'a\\xA0\\'"),
            ("a\u{200b}", Quote::Atom, "'a\\x200B\\'"),
            (
                "a\u{85}\u{3000}\u{e000}",
                Quote::Atom,
                "'a\\x85\\\\x3000\\\\xE000\\'",
            ),
            ("a\t\n\u{7}", Quote::Atom, "'a\\t\\n\\a'"),
            ("it's", Quote::Atom, "'it\\'s'"),
            ("it's", Quote::Str, "\"it's\""),
            ("a\"b", Quote::Atom, "'a\"b'"),
            ("a\"b", Quote::Str, "\"a\\\"b\""),
            ("back\\slash", Quote::Str, "\"back\\\\slash\""),
            ("é λ 😀", Quote::Atom, "'é λ 😀'"),
        ] {
            assert_eq!(quoted(s, q), want, "{s:?}");
        }
    }
}
