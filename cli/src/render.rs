//! Rendering diagnostics at the edge: ariadne for people, JSON for scripts.
//!
//! The compiler's [`Diagnostic`] values are neutral; only here do they
//! become text. Colour is used only when standard error is a terminal (and
//! `NO_COLOR` is unset).

use ariadne::{Color, Config, IndexType, Label, Report, ReportKind};
use faber_compiler::diag::{Diagnostic, Severity};
use faber_compiler::span::SourceMap;
use std::io::{IsTerminal, Write};

/// Whether standard error gets colour.
pub fn colour() -> bool {
    std::io::stderr().is_terminal() && std::env::var_os("NO_COLOR").is_none()
}

/// Writes diagnostics to standard error (text) or standard output (`--json`).
pub fn emit(sources: &SourceMap, diags: &[Diagnostic], json: bool) {
    if json {
        let out = serde_json::to_string_pretty(&to_json(sources, diags)).unwrap_or_default();
        println!("{out}");
    } else {
        let text = render(sources, diags, colour());
        let _ = std::io::stderr().write_all(text.as_bytes());
    }
}

/// [`emit`] when there is something to show (unlike `check`, which
/// always reports, even `[]` with `--json`).
pub fn emit_some(sources: &SourceMap, diags: &[Diagnostic], json: bool) {
    if !diags.is_empty() {
        emit(sources, diags, json);
    }
}

/// Renders diagnostics as text, optionally in colour.
pub fn render(sources: &SourceMap, diags: &[Diagnostic], colour: bool) -> String {
    let mut out = Vec::new();
    for d in diags {
        render_one(sources, d, colour, &mut out);
    }
    let errors = diags.iter().filter(|d| d.is_error()).count();
    let warnings = diags.len() - errors;
    if errors + warnings > 0 {
        let mut parts = vec![];
        if errors > 0 {
            parts.push(format!(
                "{errors} error{}",
                if errors == 1 { "" } else { "s" }
            ));
        }
        if warnings > 0 {
            parts.push(format!(
                "{warnings} warning{}",
                if warnings == 1 { "" } else { "s" }
            ));
        }
        let _ = writeln!(out, "{}", parts.join(", "));
        if let Some(line) = explain_hint(diags) {
            let _ = writeln!(out, "{line}");
        }
    }
    String::from_utf8_lossy(&out).into_owned()
}

/// The last line of a report: which of its codes `faber explain` explains
/// (as rustc's "For more information about this error, try `rustc
/// --explain E0308`"), each code once in the order met; `None` when none.
fn explain_hint(diags: &[Diagnostic]) -> Option<String> {
    let mut codes: Vec<&str> = vec![];
    for d in diags {
        let c = d.code;
        if !codes.contains(&c) && crate::cmd::explain::has_explanation(c) {
            codes.push(c);
        }
    }
    match codes.as_slice() {
        [] => None,
        [one] => Some(format!("For more about {one}, run `faber explain {one}`.")),
        [first, ..] => Some(format!(
            "Explained by `faber explain CODE`: {} (for example `faber explain {first}`).",
            codes.join(", ")
        )),
    }
}

/// A source as ariadne sees it: a file's display name, and which group of
/// labels (consecutive labels in one file, in line order) it shows.
///
/// ariadne heads every group in the primary's file with the primary's
/// line:col; giving each later group its own id makes it show its first
/// label's position instead, as for a label in another file.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
struct SrcId {
    /// The file's display name.
    name: String,
    /// The group's index (0: the primary's group).
    group: usize,
}

impl std::fmt::Display for SrcId {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.name)
    }
}

/// Lines longer than this (in bytes) are shown cut around their labels.
const LONG_LINE: usize = 200;
/// How much of a cut line is shown, and how much of it before the first label.
const WINDOW: usize = 120;
const BEFORE: usize = 40;
/// Words of messages longer than this (in characters) are cut to [`WORD_KEPT`].
const LONG_WORD: usize = 60;
const WORD_KEPT: usize = 40;

/// A message with each very long word (a name of a megabyte, say) cut to
/// its first characters and an ellipsis, keeping its closing punctuation.
fn shorten(message: &str) -> std::borrow::Cow<'_, str> {
    if !message
        .split_whitespace()
        .any(|w| w.chars().nth(LONG_WORD).is_some())
    {
        return message.into();
    }
    let mut out = String::new();
    let mut rest = message;
    while !rest.is_empty() {
        let ws = rest.len() - rest.trim_start().len();
        out.push_str(&rest[..ws]);
        rest = &rest[ws..];
        let len = rest.find(char::is_whitespace).unwrap_or(rest.len());
        let word = &rest[..len];
        if word.chars().nth(LONG_WORD).is_some() {
            let head: String = word.chars().take(WORD_KEPT).collect();
            let tail_len = word
                .chars()
                .rev()
                .take_while(|c| !c.is_alphanumeric() && *c != '_')
                .take(4)
                .map(char::len_utf8)
                .sum::<usize>();
            out.push_str(&head);
            out.push('…');
            out.push_str(&word[len - tail_len..]);
        } else {
            out.push_str(word);
        }
        rest = &rest[len..];
    }
    out.into()
}

/// A file's text with its long lines cut to a window around the labels on
/// them (`…` marking what is left out), and the map of offsets from the
/// text to the cut one.
struct Cut {
    /// The text shown.
    text: String,
    /// Each cut line: its range in the original, the range kept, where the
    /// kept text starts in `text`, and where the line ends in `text`.
    lines: Vec<(std::ops::Range<usize>, std::ops::Range<usize>, usize, usize)>,
}

impl Cut {
    /// `text` unchanged when no line is long; `points` are the offsets of
    /// the labels in it.
    fn new(text: &str, points: &[usize]) -> Cut {
        let floor = |i: usize| {
            (0..=i)
                .rev()
                .find(|&k| text.is_char_boundary(k))
                .unwrap_or(0)
        };
        let mut out = String::new();
        let mut lines = vec![];
        let mut start = 0;
        for line in text.split_inclusive('\n') {
            let body = line.strip_suffix('\n').unwrap_or(line);
            let end = start + body.len();
            if body.len() <= LONG_LINE {
                out.push_str(line);
            } else {
                let first = points
                    .iter()
                    .copied()
                    .filter(|p| (start..=end).contains(p))
                    .min()
                    .unwrap_or(start);
                let ks = floor(first.saturating_sub(BEFORE).max(start));
                let ke = floor((ks + WINDOW).min(end));
                if ks > start {
                    out.push('…');
                }
                let new_ks = out.len();
                out.push_str(&text[ks..ke]);
                if ke < end {
                    out.push('…');
                }
                lines.push((start..end, ks..ke, new_ks, out.len()));
                out.push_str(&line[body.len()..]);
            }
            start += line.len();
        }
        if lines.is_empty() {
            out = text.to_string();
        }
        Cut { text: out, lines }
    }

    /// Where an offset of the original text lies in the cut one (offsets
    /// in a line's cut-out parts go to the kept part's edge).
    fn map(&self, o: usize) -> usize {
        let i = self.lines.partition_point(|(line, ..)| line.start <= o);
        let Some((line, kept, new_ks, new_end)) = i.checked_sub(1).map(|i| &self.lines[i]) else {
            return o;
        };
        if o > line.end {
            o - line.end + new_end
        } else {
            new_ks + o.clamp(kept.start, kept.end) - kept.start
        }
    }
}

fn render_one(sources: &SourceMap, d: &Diagnostic, colour: bool, out: &mut Vec<u8>) {
    let (kind, col) = match d.severity {
        Severity::Error => (ReportKind::Error, Color::Red),
        Severity::Warning => (ReportKind::Warning, Color::Yellow),
    };
    let clamp = |r: std::ops::Range<usize>, len: usize| {
        let s = r.start.min(len);
        s..r.end.clamp(s, len)
    };
    let primary_label = if d.primary_label.is_empty() {
        "here"
    } else {
        &d.primary_label
    };
    // The primary label first, then the others, as ariadne orders them.
    let mut labels = vec![(d.primary, primary_label, col)];
    for l in &d.labels {
        labels.push((l.span, l.message.as_str(), Color::Blue));
    }
    // Each file's text, cut where its lines are long.
    let mut cuts: Vec<(faber_compiler::FileId, Cut)> = vec![];
    for (span, ..) in &labels {
        if !cuts.iter().any(|(f, _)| *f == span.file) {
            let text = &sources.get(span.file).text;
            let points: Vec<usize> = labels
                .iter()
                .filter(|(s, ..)| s.file == span.file)
                .flat_map(|(s, ..)| [s.start as usize, s.end as usize])
                .collect();
            cuts.push((span.file, Cut::new(text, &points)));
        }
    }
    let cut_of = |f| {
        &cuts
            .iter()
            .find(|(g, _)| *g == f)
            .expect("every label's file was cut above")
            .1
    };
    // Group labels as ariadne does (same file, lines not going back), each
    // group with its own source id.
    let mut group = 0;
    let mut last: Option<(faber_compiler::FileId, usize)> = None;
    let mut spans = vec![];
    for (span, ..) in &labels {
        let f = sources.get(span.file);
        let r = clamp(span.range(), f.text.len());
        let line = f
            .line_col(if r.end > r.start { r.end - 1 } else { r.start })
            .0;
        if let Some((lf, ll)) = last
            && !(lf == span.file && ll <= line)
        {
            group += 1;
        }
        last = Some((span.file, line));
        let cut = cut_of(span.file);
        let id = SrcId {
            name: f.name.clone(),
            group,
        };
        // In characters: ariadne heads a group with its first label's
        // offset read as a character offset.
        let chars = |o: usize| {
            let o = (0..=o.min(cut.text.len()))
                .rev()
                .find(|&k| cut.text.is_char_boundary(k))
                .unwrap_or(0);
            cut.text[..o].chars().count()
        };
        spans.push((id, chars(cut.map(r.start))..chars(cut.map(r.end))));
    }
    let mut report = Report::build(kind, spans[0].clone())
        .with_config(
            Config::default()
                .with_color(colour)
                .with_index_type(IndexType::Char),
        )
        .with_code(d.code)
        .with_message(shorten(&d.message));
    for ((_, message, colour), span) in labels.iter().zip(&spans) {
        report = report.with_label(
            Label::new(span.clone())
                .with_message(shorten(message))
                .with_color(*colour),
        );
    }
    for n in &d.notes {
        report = report.with_note(shorten(n));
    }
    // Say where a cut line's shown part lies, as the header counts columns
    // in what is shown.
    for (file, cut) in &cuts {
        let f = sources.get(*file);
        for (line, kept, ..) in &cut.lines {
            let shows_a_label = labels.iter().any(|(s, ..)| {
                s.file == *file && (line.start..=line.end).contains(&(s.start as usize))
            });
            if shows_a_label {
                let (l, c) = f.line_col(kept.start);
                let (_, end) = f.line_col(line.end);
                report = report.with_note(format!(
                    "line {l} of {} is {} characters long: shown from column {c}",
                    f.name,
                    end - 1
                ));
            }
        }
    }
    if let Some(h) = &d.help {
        report = report.with_help(shorten(h));
    }
    let mut cache: Vec<(SrcId, String)> = vec![];
    for ((span, ..), (id, _)) in labels.iter().zip(&spans) {
        if !cache.iter().any(|(i, _)| i == id) {
            cache.push((id.clone(), cut_of(span.file).text.clone()));
        }
    }
    let mut shown = Vec::new();
    let _ = report.finish().write(ariadne::sources(cache), &mut shown);
    // ariadne heads the report with the primary's line:col in the text it
    // was given, which on a cut line counts from the cut: write the real
    // column.
    let mut shown = String::from_utf8_lossy(&shown).into_owned();
    let f = sources.get(d.primary.file);
    let (line, col) = f.line_col((d.primary.start as usize).min(f.text.len()));
    let head = format!("{}:{line}:", f.name);
    if let Some(at) = shown.find(&head)
        && let Some(len) = shown[at + head.len()..].find(|c: char| !c.is_ascii_digit())
    {
        shown.replace_range(at + head.len()..at + head.len() + len, &col.to_string());
    }
    out.extend_from_slice(shown.as_bytes());
}

/// The JSON shape of diagnostics: one object each, positions 1-based.
pub fn to_json(sources: &SourceMap, diags: &[Diagnostic]) -> serde_json::Value {
    let pos = |span: faber_compiler::Span| {
        let f = sources.get(span.file);
        let (line, column) = f.line_col(span.start as usize);
        let (end_line, end_column) = f.line_col(span.end as usize);
        serde_json::json!({
            "file": f.name, "line": line, "column": column,
            "end_line": end_line, "end_column": end_column,
            "start": span.start, "end": span.end,
        })
    };
    serde_json::Value::Array(
        diags
            .iter()
            .map(|d| {
                serde_json::json!({
                    "code": d.code,
                    "severity": d.severity,
                    "message": d.message,
                    "span": pos(d.primary),
                    "label": d.primary_label,
                    "labels": d.labels.iter().map(|l| serde_json::json!({"span": pos(l.span), "message": l.message})).collect::<Vec<_>>(),
                    "notes": d.notes,
                    "help": d.help,
                })
            })
            .collect(),
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use faber_compiler::Span;

    #[test]
    fn long_words_are_cut_keeping_their_closing_punctuation() {
        let name = "a".repeat(100);
        let message = format!("unknown predicate `{name}`; here");
        assert_eq!(
            shorten(&message),
            format!("unknown predicate `{}…`; here", "a".repeat(39))
        );
        assert_eq!(shorten("short `words` stay"), "short `words` stay");
    }

    #[test]
    fn a_megabyte_atom_gives_a_short_message() {
        let atom = "a".repeat(1 << 20);
        let text = format!("derived p;\np :- {atom}.\n");
        let mut sources = SourceMap::new();
        let root = sources.add("big.fab", text);
        let r = faber_compiler::compile(&mut sources, root, &mut NoFiles);
        assert!(r.diagnostics.iter().any(|d| d.is_error()), "{r:?}");
        assert!(r.diagnostics.iter().any(|d| d.message.len() > 1 << 20));
        let out = render(&sources, &r.diagnostics, false);
        assert!(out.len() < 4096, "{} bytes:\n{}", out.len(), &out[..4096]);
        assert!(
            out.contains("line 2 of big.fab is 1048582 characters long: shown from column 1"),
            "{out}"
        );
    }

    #[test]
    fn a_label_before_the_primary_heads_its_own_place() {
        let mut sources = SourceMap::new();
        let f = sources.add("two.fab", "first line\nsecond line\nthird line\n");
        let d = Diagnostic::error("E0001", Span::new(f, 23, 28), "clash")
            .with_label(Span::new(f, 0, 5), "before");
        let out = render(&sources, &[d], false);
        assert!(out.contains("─[ two.fab:3:1 ]"), "{out}");
        assert!(out.contains("─[ two.fab:1:1 ]"), "{out}");
        // Columns count characters, whatever precedes in the file.
        let g = sources.add("wide.fab", "% é … ≤\nfirst\nsecond ≤ third\n");
        let d = Diagnostic::error("E0001", Span::new(g, 30, 35), "clash")
            .with_label(Span::new(g, 13, 18), "before");
        let out = render(&sources, &[d], false);
        assert!(out.contains("─[ wide.fab:3:10 ]"), "{out}");
        assert!(out.contains("─[ wide.fab:2:1 ]"), "{out}");
        // A label after the primary shares its place.
        let d = Diagnostic::error("E0001", Span::new(f, 0, 5), "clash")
            .with_label(Span::new(f, 23, 28), "after");
        let out = render(&sources, &[d], false);
        assert_eq!(out.matches("─[ two.fab").count(), 1, "{out}");
    }

    /// A loader with no files.
    struct NoFiles;

    impl faber_compiler::resolve::Loader for NoFiles {
        fn load(&mut self, _from: &str, path: &str) -> Result<(String, String), String> {
            Err(format!("{path}: no such file"))
        }
    }
}
