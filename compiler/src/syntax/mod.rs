//! The parser: faber source text to [`crate::ast`].
//!
//! pest lives here and nowhere else: the grammar is `faber.pest`, the pest
//! tree is lowered to the AST at once (`lower.rs`), and pest's errors become
//! [`Diagnostic`]s that say what was expected in words, or the cause where
//! it is known: a mistyped keyword (with the keyword meant), a comment or
//! quote never closed (where it opens), a nested comment, a directive
//! (`E0307`). Items are parsed one
//! at a time; after a syntax error the parser skips to the next line that
//! starts an item (a lowercase letter or `:-` in the first column) and goes
//! on, so one run reports several errors.

mod comments;
mod lower;

pub use lower::MAX_NESTING;

use crate::ast::{Module, Term};
use crate::diag::Diagnostic;
use crate::span::{FileId, Span};
use pest::Parser;
use pest::error::InputLocation;

mod grammar {
    //! The pest parser generated from `faber.pest`.
    #![allow(missing_docs)]
    #[derive(pest_derive::Parser)]
    #[grammar = "syntax/faber.pest"]
    pub(super) struct FaberParser;
}
use grammar::{FaberParser, Rule};

/// Parses a whole file. Always returns a module (with the items that parsed)
/// and the syntax errors found.
pub fn parse(file: FileId, text: &str) -> (Module, Vec<Diagnostic>) {
    parse_in(file, text, true)
}

/// Parses a Prolog file as [`parse`] does, but its syntax errors are never
/// said to be a faber item or a directive (which Prolog files may hold).
pub fn parse_prolog(file: FileId, text: &str) -> (Module, Vec<Diagnostic>) {
    parse_in(file, text, false)
}

fn parse_in(file: FileId, text: &str, faber: bool) -> (Module, Vec<Diagnostic>) {
    parse_windowed(file, text, faber, true)
}

/// [`parse_in`]; without `windowed`, each item is parsed from all the rest
/// of the text (the tests compare the two).
fn parse_windowed(
    file: FileId,
    text: &str,
    faber: bool,
    windowed: bool,
) -> (Module, Vec<Diagnostic>) {
    // Brackets nested too deep for the parser: reported, their items left out.
    if let Some((masked, mut deep)) = lower::mask_deep(file, text) {
        let (module, diags) = parse_windowed(file, &masked, faber, windowed);
        deep.extend(diags);
        deep.sort_by_key(|d| d.primary.start);
        return (module, deep);
    }
    let mut items = Vec::new();
    let mut diags = Vec::new();
    // Fast path: one pest run over the whole file; only a file with a syntax
    // error is parsed again item by item, to recover and report every error.
    if let Ok(mut pairs) = FaberParser::parse(Rule::file, text)
        && let Some(all) = pairs.next()
    {
        let mut cx = lower::Cx {
            file,
            offset: 0,
            diags: &mut diags,
        };
        for p in all.into_inner() {
            if p.as_rule() != Rule::EOI
                && let Some(item) = cx.item(p)
            {
                items.push(item);
            }
        }
        let comments = comments::scan(file, text);
        return (
            Module {
                file,
                items,
                comments,
            },
            diags,
        );
    }
    // A byte-order mark is not part of the text.
    let mut pos = if text.starts_with('\u{feff}') { 3 } else { 0 };
    while pos < text.len() {
        match next_item(text, pos, windowed) {
            Ok(mut pairs) => {
                let Some(next) = pairs.next() else { break };
                let Some(child) = next.into_inner().next() else {
                    break;
                };
                if child.as_rule() == Rule::EOI {
                    break;
                }
                let end = child.as_span().end();
                let mut cx = lower::Cx {
                    file,
                    offset: pos,
                    diags: &mut diags,
                };
                if let Some(item) = cx.item(child) {
                    items.push(item);
                }
                pos += end.max(1);
            }
            Err(e) => {
                let (d, expected) = syntax_error(&e, file, text, pos);
                let at = d.primary.start as usize;
                diags.push(refine(d, &expected, file, text, pos, faber));
                match recover(text, at, pos) {
                    Some(next) if next > pos => pos = next,
                    _ => break,
                }
            }
        }
    }
    let comments = comments::scan(file, text);
    (
        Module {
            file,
            items,
            comments,
        },
        diags,
    )
}

/// Parses the item at `pos` (with the layout before it) as pest would
/// parse all of `text[pos..]`, but from a window of the text: the text a
/// failed parse is given is what its error costs (pest finds the error's
/// line by scanning from the end of its input), so a parse of all the rest
/// for each of 20,000 errors made a file of garbage quadratic. The window
/// ends at a line that may start an item ([`window_end`]). A parse that
/// tried a token at the window's end may have needed the text beyond it
/// (as one that found only layout there), so it runs again on a window
/// twice as long, up to the whole rest; one that failed earlier never
/// looked past its furthest attempt, and its error is the one the whole
/// rest gives.
fn next_item(
    text: &str,
    pos: usize,
    windowed: bool,
) -> Result<pest::iterators::Pairs<'_, Rule>, Box<pest::error::Error<Rule>>> {
    let mut end = if windowed {
        window_end(text, pos, 1)
    } else {
        text.len()
    };
    loop {
        let rest = &text[pos..end];
        let parsed = parse_detailed(Rule::next_item, rest);
        let again = end < text.len()
            && match &parsed {
                // An error at the window's last token may have been read
                // differently with what follows (pest's lookahead after a
                // clause's `.`): widen then too.
                Err(e) => reached(e, rest.trim_end().len().saturating_sub(1)),
                Ok(pairs) => pairs
                    .clone()
                    .next()
                    .and_then(|p| p.into_inner().next())
                    .is_none_or(|c| c.as_rule() == Rule::EOI),
            };
        if !again {
            return parsed;
        }
        end = window_end(text, pos, 2 * (end - pos));
    }
}

/// Whether a failed parse of a text `len` long tried to read at its end
/// (or cannot tell).
fn reached(e: &pest::error::Error<Rule>, len: usize) -> bool {
    match e.parse_attempts() {
        Some(a) => a.max_position >= len,
        None => true,
    }
}

/// The end of a window of at least `min` bytes from `pos`: the start of the
/// first line from there on whose first column may start an item (a
/// lowercase letter or `:-`, as [`recover`] finds them), or the end of the
/// text.
fn window_end(text: &str, pos: usize, min: usize) -> usize {
    let from = pos.saturating_add(min.max(1)).min(text.len());
    match recover(text, from, pos) {
        Some(next) if next > pos => next,
        _ => text.len(),
    }
}

/// Parses one term, e.g. a query goal (`member(X, [1,2])`); a final `.` is
/// allowed. The term comes back only when it reads without errors.
pub fn parse_term(file: FileId, text: &str) -> crate::Reported<Term> {
    match parse_term_inner(file, text) {
        Ok(t) => crate::Reported::new(Some(t), vec![]),
        Err(diags) => crate::Reported::failed(diags),
    }
}

fn parse_term_inner(file: FileId, text: &str) -> Result<Term, Vec<Diagnostic>> {
    if let Some((_, deep)) = lower::mask_deep(file, text) {
        return Err(deep);
    }
    match parse_detailed(Rule::goal_text, text) {
        Ok(mut pairs) => {
            let mut diags = Vec::new();
            let term = pairs.next().and_then(|p| p.into_inner().next()).map(|p| {
                let mut cx = lower::Cx {
                    file,
                    offset: 0,
                    diags: &mut diags,
                };
                cx.term(p)
            });
            match term {
                Some(t) if diags.is_empty() => Ok(t),
                _ => Err(diags),
            }
        }
        Err(e) => Err(vec![syntax_error(&e, file, text, 0).0]),
    }
}

/// Parses with pest; on an error, parses again with pest's error detail on
/// (five times slower, so off until needed) for a message that says what
/// was expected. Detail is only ever switched on, never off, so concurrent
/// parses never lose it halfway.
fn parse_detailed(
    rule: Rule,
    text: &str,
) -> Result<pest::iterators::Pairs<'_, Rule>, Box<pest::error::Error<Rule>>> {
    match FaberParser::parse(rule, text) {
        Ok(p) => Ok(p),
        Err(e) if e.parse_attempts().is_some() => Err(Box::new(e)),
        Err(_) => {
            pest::set_error_detail(true);
            FaberParser::parse(rule, text).map_err(Box::new)
        }
    }
}

/// The next place from `at` on (but after `item_start`, where the failed
/// item began) where an item may start: the start of a line
/// whose first column holds a lowercase letter or `:-`.
fn recover(text: &str, at: usize, item_start: usize) -> Option<usize> {
    let bytes = text.as_bytes();
    let line_start = |j: usize| j == 0 || bytes.get(j - 1) == Some(&b'\n');
    if at > item_start
        && at < bytes.len()
        && line_start(at)
        && (bytes[at].is_ascii_lowercase() || text[at..].starts_with(":-"))
    {
        return Some(at);
    }
    let mut i = at;
    while i < bytes.len() {
        if bytes[i] == b'\n' {
            let j = i + 1;
            if j < bytes.len() && (bytes[j].is_ascii_lowercase() || text[j..].starts_with(":-")) {
                return Some(j);
            }
        }
        i += 1;
    }
    None
}

/// The diagnostic of a failed parse, and the words for what the parser
/// would have accepted there (for [`refine`]).
fn syntax_error(
    e: &pest::error::Error<Rule>,
    file: FileId,
    text: &str,
    offset: usize,
) -> (Diagnostic, Vec<String>) {
    let (mut at, mut expected) = match e.location {
        InputLocation::Pos(p) => (p, Vec::new()),
        InputLocation::Span((s, _)) => (s, Vec::new()),
    };
    if let Some(attempts) = e.parse_attempts() {
        at = attempts.max_position;
        for t in attempts.expected_tokens() {
            let w = match t.to_string().as_str() {
                // Layout is allowed everywhere: never worth naming.
                "BUILTIN_RULE" | " " | "\t" | "\n" | "\r" | "\t..\r" | "%" | "/*" => continue,
                "0..9" => "a digit".to_string(),
                "a..z" => "a name".to_string(),
                "A..Z" => "a variable".to_string(),
                tok => format!("`{tok}`"),
            };
            push_unique(&mut expected, w);
        }
        for stack in attempts.call_stacks() {
            let rule = stack.deepest.get_rule().copied().or(stack.parent);
            if let Some(w) = rule.and_then(describe) {
                push_unique(&mut expected, w.to_string());
            }
        }
    }
    let mut abs = (offset + at).min(text.len());
    // Symbol characters run together into one token (`..` is an atom), so
    // a parse that stops inside a run stops at its first character.
    if text[abs..].starts_with(|c: char| SYM_CHARS.contains(c)) {
        while abs > offset && text[..abs].ends_with(|c: char| SYM_CHARS.contains(c)) {
            abs -= 1;
        }
    }
    let found = found_at(text, abs);
    let end = (abs + found.1).min(text.len());
    let mut expected_words = drop_described(expected);
    // Keep messages short: names of things first, then punctuation.
    expected_words.sort_by_key(|w| (w.starts_with('`'), w.clone()));
    let list = join_or(&expected_words);
    // A word where keywords were expected: the keyword it was meant to be.
    let word = &text[abs..end];
    let keywords = expected_words.iter().filter_map(|w| {
        w.strip_prefix('`')
            .and_then(|w| w.strip_suffix('`'))
            .filter(|k| k.chars().all(|c| c.is_ascii_lowercase()))
            // Operators are no keywords: `bar` is no misspelt `xor`.
            .filter(|k| !matches!(*k, "is" | "mod" | "rem" | "div" | "rdiv" | "xor"))
    });
    let guess = (word.len() <= 24 && word.starts_with(|c: char| c.is_ascii_lowercase()))
        .then(|| crate::check::closest(word, keywords))
        .flatten();
    let message = match guess {
        _ if list.is_empty() => format!("unexpected {}", found.0),
        Some(k) => format!("expected {list}, found {}; did you mean `{k}`?", found.0),
        None => format!("expected {list}, found {}", found.0),
    };
    let d = Diagnostic::error("E0001", Span::new(file, abs, end), message).with_primary_label(
        if list.is_empty() {
            "not valid here".to_string()
        } else {
            format!("expected {list}")
        },
    );
    (d, expected_words)
}

/// The words that start an item (besides clauses and directives).
const ITEM_KEYWORDS: &[&str] = &[
    "action",
    "behaviour",
    "demo",
    "derived",
    "examples",
    "fluent",
    "hypothesis",
    "learn",
    "module",
    "object",
    "problem",
    "scene",
    "sort",
    "spatial",
    "state",
    "structural",
    "tool",
    "use",
];

/// A syntax error of the item starting at `pos` (with its layout) said
/// more exactly where its cause is known: a comment, string or quoted atom
/// that is never closed (at its opening), a `*/` left over by a nested
/// comment, a directive (`E0307`, as for directives that parse), or a
/// mistyped item keyword (`sotr box;`, at the word); the last two only in
/// `faber` files; a missing `.` or `;` (at the end of the item that lacks
/// it: [`missing_end`]). Otherwise `d`. `expected` is what the parser would
/// have accepted where it stopped, in words.
fn refine(
    d: Diagnostic,
    expected: &[String],
    file: FileId,
    text: &str,
    pos: usize,
    faber: bool,
) -> Diagnostic {
    let at = d.primary.start as usize;
    let start = comments::skip_layout(text, pos);
    let span = |s: usize, e: usize| Span::new(file, s, e.min(text.len()));
    let error_line_end = text[at.min(text.len())..]
        .find('\n')
        .map_or(text.len(), |n| at + n);
    // Where the parse ran off the end of the text, an unclosed comment or
    // quote is the cause.
    let scanned = if comments::skip_layout(text, at) >= text.len() {
        comments::lex(text, pos, text.len())
    } else {
        comments::lex(text, pos, error_line_end)
    };
    for l in &scanned {
        match *l {
            comments::Lexed::Block {
                start: open,
                closed: false,
                ..
            } => {
                return Diagnostic::error("E0001", span(open, open + 2), "unclosed comment")
                    .with_primary_label("this `/*` has no `*/`")
                    .with_help("close the comment with `*/` (comments do not nest)");
            }
            comments::Lexed::Unclosed { start: open, quote } => {
                let (what, q) = if quote == b'"' {
                    ("string", "\"")
                } else {
                    ("quoted atom", "'")
                };
                return Diagnostic::error(
                    "E0001",
                    span(open, open + 1),
                    format!("unclosed {what}"),
                )
                .with_primary_label(format!("this {what} opens here and is never closed"))
                .with_help(format!(
                    "close it with `{q}` (a `{q}` inside it is written `\\{q}`)"
                ));
            }
            _ => {}
        }
    }
    // A `*/` that closes nothing, after a comment holding a `/*`: the
    // writer took comments to nest.
    let stray = scanned.iter().find_map(|l| match l {
        comments::Lexed::StrayClose(c) => Some(*c),
        _ => None,
    });
    if let Some(close) = stray {
        let nested = scanned.iter().rev().find_map(|l| match *l {
            comments::Lexed::Block {
                end,
                inner: Some(inner),
                ..
            } if end <= close => Some((inner, end)),
            _ => None,
        });
        if let Some((inner, end)) = nested {
            return Diagnostic::error(
                "E0001",
                span(close, close + 2),
                "comments do not nest: this `*/` closes no comment",
            )
            .with_primary_label("no comment is open here")
            .with_label(span(inner, inner + 2), "this `/*` is inside a comment and opens nothing")
            .with_label(span(end - 2, end), "the comment ends at its first `*/`")
            .with_help("a `/*` inside a comment is plain text: close each comment before opening another, or use `%` line comments");
        }
    }
    if let Some(m) = missing_end(&d, expected, file, text, pos, faber) {
        return m;
    }
    if !faber {
        return d;
    }
    if text[start..].starts_with(":-") {
        let end = scanned
            .iter()
            .find_map(|l| match l {
                comments::Lexed::EndDot(e) if *e >= start => Some(e + 1),
                _ => None,
            })
            .unwrap_or(error_line_end);
        return Diagnostic::error(
            "E0307",
            span(start, end),
            "directives (`:- goal.`) are not part of faber",
        )
        .with_help("state facts and rules as clauses; run goals with `faber query`");
    }
    if let Some(d) = unknown_item(file, text, start, at) {
        return d;
    }
    if let Some(d) = instance_without_arguments(file, text, start, at) {
        return d;
    }
    d
}

/// `tool NAME = OTHER;`: an instance names a family with its arguments,
/// and a tool without parameters is no family (the parse fails at the
/// `;` where `(` was expected).
fn instance_without_arguments(
    file: FileId,
    text: &str,
    start: usize,
    at: usize,
) -> Option<Diagnostic> {
    let head = text.get(start..at)?;
    let rest = head.strip_prefix("tool")?;
    let (name, family) = rest.split_once('=')?;
    let is_word = |w: &str| {
        let w = w.trim();
        !w.is_empty() && w.chars().all(|c| c.is_ascii_alphanumeric() || c == '_')
    };
    if !rest.starts_with(char::is_whitespace) || !is_word(name) || !is_word(family) {
        return None;
    }
    if !text[at..].starts_with(';') {
        return None;
    }
    let family = family.trim();
    let fam_start = start + head.rfind(family)?;
    Some(
        Diagnostic::error(
            "E0001",
            Span::new(file, fam_start, fam_start + family.len()),
            format!("`{family}` has no arguments: an instance names a family and its arguments"),
        )
        .with_primary_label("expected `(` and the family's arguments after this")
        .with_help(format!(
            "write `tool {} = {family}(…);` for a family with parameters, or define the tool with its own parts: `tool {} {{ part handle: bar(…); }}`",
            name.trim(),
            name.trim()
        )),
    )
}

/// A parse that stopped at the first token of a line, where a `.` or `;`
/// would have been accepted: the item above lacks its end, and the error is
/// said there ("missing `.` after this clause?"), with the token the parser
/// stopped at as a second label. `;` ends the items that start with a
/// keyword, `.` clauses (and, in a Prolog file, everything).
fn missing_end(
    d: &Diagnostic,
    expected: &[String],
    file: FileId,
    text: &str,
    pos: usize,
    faber: bool,
) -> Option<Diagnostic> {
    let at = (d.primary.start as usize).min(text.len());
    let last = comments::last_code_end(text, pos, at)?;
    if !text[last..at].contains('\n') {
        return None;
    }
    let accepts = |tok: &str| {
        expected
            .iter()
            .any(|w| w == tok || w.strip_prefix(tok).is_some_and(|r| r.starts_with(' ')))
    };
    let start = comments::skip_layout(text, pos);
    let word_len = text[start..]
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(text.len() - start);
    let keyword = faber && ITEM_KEYWORDS.contains(&&text[start..start + word_len]);
    let (end, what) = match (accepts("`;`"), accepts("`.`")) {
        (true, _) if keyword => (";", "item"),
        (_, true) if !keyword => (".", "clause"),
        (true, false) => (";", "item"),
        _ => return None,
    };
    let prev = text[..last].chars().next_back().map_or(1, char::len_utf8);
    let found = found_at(text, at).0;
    Some(
        Diagnostic::error(
            "E0001",
            Span::new(file, last - prev, last),
            format!("missing `{end}` after this {what}?"),
        )
        .with_primary_label(format!("expected `{end}` after this"))
        .with_label(
            Span::new(file, d.primary.start as usize, d.primary.end as usize),
            format!("the parser went on to {found} here"),
        )
        .with_help(format!("end the {what} with `{end}`")),
    )
}

/// An item that starts with a name and another word (`sotr box <: object;`,
/// the parse failing at the second word): the first word is a mistyped
/// keyword, or no item at all.
fn unknown_item(file: FileId, text: &str, start: usize, at: usize) -> Option<Diagnostic> {
    let rest = &text[start..];
    if !rest.starts_with(|c: char| c.is_ascii_lowercase()) {
        return None;
    }
    let len = rest
        .find(|c: char| !(c.is_ascii_alphanumeric() || c == '_'))
        .unwrap_or(rest.len());
    let word = &rest[..len];
    let next = comments::skip_layout(text, start + len);
    let next_is_word = text[next..].starts_with(|c: char| c.is_alphanumeric() || c == '_');
    if ITEM_KEYWORDS.contains(&word) || next != at || next == start + len || !next_is_word {
        return None;
    }
    let guess = if word.len() <= 24 {
        crate::check::closest(word, ITEM_KEYWORDS.iter().copied())
    } else {
        None
    };
    let span = Span::new(file, start, start + len);
    Some(match guess {
        Some(k) => Diagnostic::error("E0001", span, format!("unknown item `{word}`; did you mean `{k}`?"))
            .with_primary_label(format!("did you mean `{k}`?")),
        None => Diagnostic::error("E0001", span, format!("unknown item `{word}`"))
            .with_primary_label("not an item")
            .with_help(
                "an item starts with a keyword (`sort`, `object`, `derived`, `tool`, `action`, `scene`, …) or is a clause ending in `.`",
            ),
    })
}

/// The expected words without a token that the description of a rule
/// repeats: "`.`" beside "`.` ending the clause" is said once, by the
/// description (never "`.` or `.` ending the clause").
fn drop_described(expected: Vec<String>) -> Vec<String> {
    let described = |w: &String| {
        w.starts_with('`')
            && expected.iter().any(|o| {
                o.len() > w.len() && o.starts_with(w.as_str()) && o[w.len()..].starts_with(' ')
            })
    };
    let keep: Vec<bool> = expected.iter().map(|w| !described(w)).collect();
    expected
        .into_iter()
        .zip(keep)
        .filter_map(|(w, k)| k.then_some(w))
        .collect()
}

fn push_unique(v: &mut Vec<String>, w: String) {
    if !v.contains(&w) {
        v.push(w);
    }
}

fn join_or(words: &[String]) -> String {
    match words.len() {
        0 => String::new(),
        1 => words[0].clone(),
        n => {
            let shown: Vec<&str> = words.iter().take(8).map(String::as_str).collect();
            let more = if n > 8 { ", …" } else { "" };
            let (last, init) = shown.split_last().map_or(("", &[][..]), |(l, i)| (*l, i));
            format!("{} or {last}{more}", init.join(", "))
        }
    }
}

/// What stands at a byte offset, in words, and its length in bytes.
fn found_at(text: &str, at: usize) -> (String, usize) {
    let rest = &text[at.min(text.len())..];
    match rest.chars().next() {
        None => ("end of file".to_string(), 0),
        Some(c) if c.is_whitespace() => {
            if c == '\n' {
                ("end of line".to_string(), 1)
            } else {
                ("whitespace".to_string(), c.len_utf8())
            }
        }
        Some(c) if c.is_alphanumeric() || c == '_' => {
            let len = rest
                .find(|ch: char| !(ch.is_alphanumeric() || ch == '_'))
                .unwrap_or(rest.len());
            (format!("`{}`", &rest[..len]), len)
        }
        // A run of symbol characters reads as one token (`..`, `=>`), so
        // that "expected `.`, found `..`" says what is wrong.
        Some(c) if SYM_CHARS.contains(c) => {
            let len = rest
                .find(|ch: char| !SYM_CHARS.contains(ch))
                .unwrap_or(rest.len())
                .min(24);
            let len = (1..=len)
                .rev()
                .find(|&n| rest.is_char_boundary(n))
                .unwrap_or(1);
            (format!("`{}`", &rest[..len]), len)
        }
        Some(c) => (format!("`{c}`"), c.len_utf8()),
    }
}

/// The grammar's `sym_char`: the characters of symbolic atoms.
const SYM_CHARS: &str = "+-*/\\^<>=~:.?@#&$";

/// Rules described in words for error messages; `None` hides a rule.
fn describe(rule: Rule) -> Option<&'static str> {
    Some(match rule {
        Rule::ident => "a name",
        Rule::var => "a variable",
        Rule::number | Rule::unsigned | Rule::integer | Rule::float => "a number",
        Rule::string => "a string",
        Rule::term | Rule::arg | Rule::atom | Rule::compound | Rule::list | Rule::paren => "a term",
        Rule::expr | Rule::attr_ref => "an expression",
        Rule::constraint | Rule::constraints => "a constraint",
        Rule::cmp_op => "a comparison (`<=`, `>=`, `<`, `>`, `=`, `~=`)",
        Rule::end_dot => "`.` ending the clause",
        Rule::tuple => "a tuple such as `(0.1, 0.2, 0.3)`",
        Rule::params | Rule::param => "a parameter list",
        Rule::literal | Rule::literals => "a literal",
        Rule::call => "a behaviour call",
        Rule::prop => "a property",
        Rule::state_block | Rule::state_ref => {
            "a state (`{ object: (xmin, ymin, xmax, ymax); … }` or a name)"
        }
        Rule::clause => "a clause",
        Rule::item | Rule::next_item => "an item",
        Rule::case | Rule::match_body => "a case",
        Rule::part => "`part`",
        Rule::attach => "`attached to`",
        Rule::attach_pos | Rule::attach_offset => {
            "a position (`back`, `0.1 from back` or `50 percent from front`)"
        }
        Rule::kw_across => "`across`",
        Rule::kw_percent => "`percent`",
        Rule::kw_default => "`default`",
        Rule::kw_not => "`not`",
        Rule::kw_solve => "`solve`",
        Rule::kw_in => "`in`",
        Rule::kw_hg => "`hg`",
        Rule::kw_hs => "`hs`",
        Rule::kw_example => "`example`",
        Rule::kw_then => "`then`",
        Rule::kw_tolerance => "`tolerance`",
        Rule::kw_match => "`match`",
        Rule::kw_pre => "`pre`",
        Rule::kw_add => "`add`",
        Rule::kw_del => "`del`",
        Rule::kw_does => "`does`",
        Rule::kw_init => "`init`",
        Rule::kw_goal => "`goal`",
        Rule::kw_object => "`object`",
        Rule::kw_robot => "`robot`",
        Rule::kw_camera => "`camera`",
        Rule::kw_scene => "`scene`",
        Rule::kw_action => "`action`",
        Rule::kw_state => "`state`",
        Rule::kw_media => "`media`",
        Rule::kw_attached => "`attached`",
        Rule::kw_to => "`to`",
        Rule::kw_at => "`at`",
        Rule::kw_side => "`side`",
        Rule::kw_angle => "`angle`",
        Rule::op_neck
        | Rule::op_semi
        | Rule::op_arrow
        | Rule::op_comma
        | Rule::op_700
        | Rule::op_colon
        | Rule::op_500
        | Rule::op_400
        | Rule::op_pow
        | Rule::op_caret
        | Rule::expr_add
        | Rule::expr_sub
        | Rule::expr_mul
        | Rule::expr_div => "an operator",
        _ => return None,
    })
}

#[cfg(test)]
mod tests;
