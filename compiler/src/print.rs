//! The canonical printer: an AST back to faber source, with comments kept.
//!
//! One layout for everything (`faber fmt`, learned hypotheses, tests): items
//! in source order, four-space indents, one block entry per line, clauses on
//! one line when they fit in [`WIDTH`] columns and one body literal per line
//! otherwise. Blank lines between items are kept where the source had them
//! (several collapse to one) and always surround items that span several
//! lines.
//!
//! Comments are placed by position. Every output line remembers the source
//! range it prints; a comment on the same source line as (or inside) the
//! range of a line becomes a trailing comment of that line, any other comment
//! goes on its own line before the next line. No comment is ever dropped.
//!
//! Terms are printed with the one operator table ([`crate::ops`], which the
//! parser's Pratt table is built from), parenthesised only where the parser
//! would otherwise read something else, and atoms quoted only when they
//! must be (escaped by [`crate::escape`], as SWI-Prolog's `writeq` does), so
//! that `parse(print(ast))` gives `ast` back (modulo spans).

use crate::ast::*;
use crate::escape::{self, Quote};
use crate::ops;

/// The column limit for clauses and field lists.
pub const WIDTH: usize = 100;
const INDENT: usize = 4;

/// Prints a whole module. `text` is the source the module was parsed from;
/// it is used to place comments and keep blank lines, and may be empty for a
/// module built in memory (then comments are placed by their spans as far as
/// they make sense, and none is lost). The result ends with a newline unless
/// it is empty.
pub fn module(m: &Module, text: &str) -> String {
    let mut p = Printer::new(text, &m.comments);
    let mut groups = Vec::with_capacity(m.items.len());
    for it in &m.items {
        let first = p.lines.len();
        p.item(it);
        // Block items stand apart; clauses of one predicate may stay together.
        let block = p.lines.len() - first > 1 && !matches!(it, Item::Clause(_));
        groups.push((first, block));
    }
    p.finish(&groups)
}

/// Prints one item without comments, in the canonical layout (several lines
/// for block items), without a final newline.
pub fn item(i: &Item) -> String {
    let mut p = Printer::new("", &[]);
    p.item(i);
    p.plain()
}

/// Prints a clause (`head.` or `head :- body.`), broken over several lines if
/// it does not fit, without a final newline.
pub fn clause(c: &Clause) -> String {
    let mut p = Printer::new("", &[]);
    p.clause(c, "", 0);
    p.plain()
}

/// Prints an IR clause (a learned hypothesis, say) as source, through
/// [`crate::unlower`] and the same layout as [`clause`]: variables named
/// from `names`, lists in list syntax, broken over several lines if it does
/// not fit, without a final newline.
pub fn ir_clause(
    c: &crate::ir::Clause,
    symbols: &crate::ir::Interner,
    names: crate::unlower::VarNames,
) -> String {
    clause(&crate::unlower::clause(c, symbols, names))
}

/// Prints a term on one line, as it would be read back by
/// [`crate::syntax::parse_term`].
pub fn term(t: &Term) -> String {
    term_at(t, Ctx::Top)
}

/// Prints a numeric expression (spatial constraints, tool dimensions).
pub fn expr(e: &Expr) -> String {
    expr_text(e).0
}

// ---------------------------------------------------------------- lines

#[derive(Clone, Copy, PartialEq, Eq)]
enum Kind {
    /// An ordinary line.
    Normal,
    /// A line that opens a block or a broken list: no blank line after it.
    Open,
    /// A closing `}`: no blank line before it; comments before it are
    /// indented one level deeper.
    Close,
}

struct Line {
    indent: usize,
    text: String,
    /// The source range the line prints.
    start: usize,
    end: usize,
    kind: Kind,
}

struct Printer<'a> {
    text: &'a str,
    comments: &'a [Comment],
    lines: Vec<Line>,
}

impl<'a> Printer<'a> {
    fn new(text: &'a str, comments: &'a [Comment]) -> Printer<'a> {
        Printer {
            text,
            comments,
            lines: Vec::new(),
        }
    }

    fn push(&mut self, indent: usize, text: String, start: usize, end: usize, kind: Kind) {
        self.lines.push(Line {
            indent,
            text,
            start,
            end,
            kind,
        });
    }

    /// The lines joined, without comments.
    fn plain(&self) -> String {
        let mut out = String::new();
        for (i, l) in self.lines.iter().enumerate() {
            if i > 0 {
                out.push('\n');
            }
            push_indent(&mut out, l.indent);
            out.push_str(&l.text);
        }
        out
    }

    /// Whether a comment starts inside `lo..hi` but not inside any of
    /// `spans`: such a comment stands between entries, which then go one
    /// per line so that it keeps its place.
    fn comment_between(&self, lo: usize, hi: usize, spans: &[crate::span::Span]) -> bool {
        let i = self
            .comments
            .partition_point(|c| (c.span.start as usize) < lo);
        self.comments[i..]
            .iter()
            .map(|c| c.span.start)
            .take_while(|&cs| (cs as usize) < hi)
            .any(|cs| !spans.iter().any(|sp| sp.start <= cs && cs < sp.end))
    }

    /// Whether a comment starts inside `start..end`.
    fn has_comment(&self, start: usize, end: usize) -> bool {
        let i = self
            .comments
            .partition_point(|c| (c.span.start as usize) < start);
        self.comments
            .get(i)
            .is_some_and(|c| (c.span.start as usize) < end)
    }

    /// The offset of the first non-blank, non-comment byte at or after `pos`.
    fn skip_trivia(&self, mut pos: usize) -> usize {
        let b = self.text.as_bytes();
        loop {
            while pos < b.len() && b[pos].is_ascii_whitespace() {
                pos += 1;
            }
            if b.get(pos) == Some(&b'%') {
                while pos < b.len() && b[pos] != b'\n' {
                    pos += 1;
                }
            } else if b.get(pos) == Some(&b'/') && b.get(pos + 1) == Some(&b'*') {
                pos = self
                    .text
                    .get(pos + 2..)
                    .and_then(|r| r.find("*/"))
                    .map_or(b.len(), |n| pos + 2 + n + 2);
            } else {
                return pos.min(b.len());
            }
        }
    }

    /// The offset just after the first `{` at or after `from` that is not
    /// inside a comment, string or quoted atom; `from` if there is none
    /// before `limit`.
    fn open_brace(&self, from: usize, limit: usize) -> usize {
        let b = self.text.as_bytes();
        let limit = limit.min(b.len());
        let mut i = from;
        while i < limit {
            match b[i] {
                b'{' => return i + 1,
                b'%' | b'/' if b[i] == b'%' || b.get(i + 1) == Some(&b'*') => {
                    i = self.skip_trivia(i).max(i + 1);
                }
                q @ (b'"' | b'\'') => {
                    i += 1;
                    while i < limit && b[i] != q {
                        i += if b[i] == b'\\' { 2 } else { 1 };
                    }
                    i += 1;
                }
                _ => i += 1,
            }
        }
        from
    }

    /// The offset of the `}` closing a block whose last content ends at
    /// `after` (or `after` itself if the text has no `}` there).
    fn close_brace(&self, after: usize) -> usize {
        let p = self.skip_trivia(after);
        if self.text.as_bytes().get(p) == Some(&b'}') {
            p
        } else {
            after
        }
    }

    /// The offset of the item-closing `}` of a block item.
    fn item_close(&self, span: crate::span::Span) -> usize {
        let end = span.end as usize;
        if end > 0 && self.text.as_bytes().get(end - 1) == Some(&b'}') {
            end - 1
        } else {
            end
        }
    }

    /// The last occurrence of `word` in `lo..hi`, or `hi`.
    fn find_back(&self, word: &str, lo: usize, hi: usize) -> usize {
        self.text
            .get(lo.min(hi)..hi)
            .and_then(|s| s.rfind(word))
            .map_or(hi, |n| lo + n)
    }

    fn fits(indent: usize, text: &str) -> bool {
        indent + text.chars().count() <= WIDTH
    }

    // ------------------------------------------------------------ items

    fn item(&mut self, it: &Item) {
        let sp = it.span();
        let (s, e) = (sp.start as usize, sp.end as usize);
        match it {
            Item::Module(name) => {
                self.push(0, format!("module {};", name.name), s, e, Kind::Normal)
            }
            Item::Use(u) => {
                let t = match &u.target {
                    UseTarget::Std(path) => path
                        .iter()
                        .map(|i| i.name.as_str())
                        .collect::<Vec<_>>()
                        .join("::"),
                    UseTarget::File(f) => quote_string(f),
                };
                let sel = match (&u.alias, &u.names) {
                    (Some(m), _) => format!(" as {}", m.name),
                    (None, Some(ns)) => format!("::{{{}}}", names(ns, ", ")),
                    (None, None) => String::new(),
                };
                self.push(0, format!("use {t}{sel};"), s, e, Kind::Normal);
            }
            Item::Sort(d) => {
                let mut t = format!("sort {}", d.name.name);
                if !d.parents.is_empty() {
                    t.push_str(" <: ");
                    t.push_str(&names(&d.parents, ", "));
                }
                if let Some(v) = &d.values {
                    t.push_str(" = ");
                    t.push_str(&names(v, " | "));
                }
                t.push(';');
                self.push(0, t, s, e, Kind::Normal);
            }
            Item::Object(o) => self.push(0, object_text(o), s, e, Kind::Normal),
            Item::Pred(p) => self.pred(p),
            Item::Clause(c) => self.clause(c, "", 0),
            Item::Tool(t) => self.tool(t),
            Item::ToolInstance(t) => {
                let args: Vec<String> = t.args.iter().map(expr).collect();
                let text = format!(
                    "tool {} = {}({});",
                    t.name.name,
                    t.family.name,
                    args.join(", ")
                );
                self.push(0, text, s, e, Kind::Normal);
            }
            Item::Behaviour(b) => {
                let text = format!("behaviour {}({});", b.name.name, params(&b.params));
                self.push(0, text, s, e, Kind::Normal);
            }
            Item::Action(a) => self.action(a),
            Item::Scene(sc) => {
                let mut head = format!("scene {}", sc.name.name);
                if let Some(b) = &sc.base {
                    head.push_str(&format!(" = {} with", b.name));
                }
                let empty = sc.entries.is_empty();
                if self.open(head, sp, empty) {
                    for en in &sc.entries {
                        let span = en.span();
                        let text = scene_entry_text(en);
                        self.push(
                            INDENT,
                            text,
                            span.start as usize,
                            span.end as usize,
                            Kind::Normal,
                        );
                    }
                    self.close(0, self.item_close(sp));
                }
            }
            Item::State(st) => {
                let head = format!("state {}", st.name.name);
                if self.open(head, sp, st.entries.is_empty()) {
                    self.extents(&st.entries, INDENT);
                    self.close(0, self.item_close(sp));
                }
            }
            Item::Demo(d) => self.demo(d),
            Item::Learn(l) => self.learn(l),
            Item::Hypothesis(h) => self.hypothesis(h),
            Item::Examples(e) => self.example_set(e),
            Item::Problem(p) => self.problem(p),
        }
    }

    /// Pushes the header line `head {` of a block item. Returns `false` (and
    /// pushes `head {}`) when the block is empty and holds no comment.
    fn open(&mut self, head: String, span: crate::span::Span, empty: bool) -> bool {
        let (s, e) = (span.start as usize, span.end as usize);
        if empty && !self.has_comment(s, e) {
            self.push(0, format!("{head} {{}}"), s, e, Kind::Normal);
            return false;
        }
        let brace = self.open_brace(s, e);
        self.push(0, format!("{head} {{"), s, brace, Kind::Open);
        true
    }

    fn close(&mut self, indent: usize, at: usize) {
        self.push(indent, "}".to_string(), at, at + 1, Kind::Close);
    }

    fn pred(&mut self, p: &PredDecl) {
        let (s, e) = (p.span.start as usize, p.span.end as usize);
        let kind = match p.kind {
            PredKind::Structural => "structural",
            PredKind::Spatial => "spatial",
            PredKind::Fluent => "fluent",
            PredKind::Derived => "derived",
        };
        let mut head = format!("{kind} {}", p.name.name);
        if !p.params.is_empty() {
            head.push_str(&format!("({})", params(&p.params)));
        }
        if let Some(t) = &p.tolerance {
            head.push_str(&format!(" tolerance {}", t.text));
        }
        let Some(body) = &p.body else {
            head.push(';');
            self.push(0, head, s, e, Kind::Normal);
            return;
        };
        let brace = self.open_brace(s, e);
        self.push(0, format!("{head} {{"), s, brace, Kind::Open);
        match body {
            SpatialBody::All(cs) => self.constraints("", cs, INDENT, brace),
            SpatialBody::Match { param, cases } => {
                let m_start = self.skip_trivia(brace).min(param.span.start as usize);
                let m_brace = self.open_brace(param.span.end as usize, e);
                self.push(
                    INDENT,
                    format!("match {} {{", param.name),
                    m_start,
                    m_brace,
                    Kind::Open,
                );
                let mut last = m_brace;
                for c in cases {
                    let prefix = format!("{} => ", c.value.name);
                    self.constraints(&prefix, &c.constraints, 2 * INDENT, c.span.start as usize);
                    last = c.span.end as usize;
                }
                self.close(INDENT, self.close_brace(last));
            }
        }
        self.close(0, self.item_close(p.span));
    }

    /// `prefix c1, c2;` on one line, or broken one constraint per line.
    fn constraints(&mut self, prefix: &str, cs: &[Constraint], indent: usize, start: usize) {
        let texts: Vec<String> = cs.iter().map(constraint_text).collect();
        let (first, last) = match (cs.first(), cs.last()) {
            (Some(f), Some(l)) => (f.span.start as usize, l.span.end as usize),
            _ => (start, start),
        };
        let one = format!("{prefix}{};", texts.join(", "));
        // A line starts at its own first token, never before.
        let start = if prefix.is_empty() {
            first
        } else {
            start.min(first)
        };
        let spans: Vec<_> = cs.iter().map(|c| c.span).collect();
        if Self::fits(indent, &one) && !self.comment_between(first, last, &spans) {
            self.push(indent, one, start, last, Kind::Normal);
            return;
        }
        let mut ind = indent;
        if !prefix.is_empty() {
            self.push(
                indent,
                prefix.trim_end().to_string(),
                start,
                first,
                Kind::Open,
            );
            ind += INDENT;
        }
        self.list_lines(cs.iter().map(|c| c.span).zip(texts), ind, ";");
    }

    /// One entry per line, `,` after each but the last, which gets `end`.
    fn list_lines(
        &mut self,
        entries: impl Iterator<Item = (crate::span::Span, String)>,
        indent: usize,
        end: &str,
    ) {
        let entries: Vec<_> = entries.collect();
        let n = entries.len();
        for (i, (span, mut text)) in entries.into_iter().enumerate() {
            text.push_str(if i + 1 == n { end } else { "," });
            self.push(
                indent,
                text,
                span.start as usize,
                span.end as usize,
                Kind::Normal,
            );
        }
    }

    fn tool(&mut self, t: &ToolDecl) {
        let mut head = format!("tool {}", t.name.name);
        if !t.params.is_empty() {
            head.push_str(&format!("({})", params(&t.params)));
        }
        if self.open(head, t.span, t.parts.is_empty()) {
            for part in &t.parts {
                let dims: Vec<String> = part.dims.iter().map(expr).collect();
                let mut text = format!(
                    "part {}: {}({})",
                    part.name.name,
                    part.shape.name,
                    dims.join(", ")
                );
                if let Some(a) = &part.attach {
                    let angle = match &a.angle {
                        AngleSpec::Class(c) => c.name.clone(),
                        AngleSpec::Degrees(e) => {
                            let s = expr(e);
                            // A leading name would be read as an angle class.
                            if s.starts_with(|c: char| c.is_ascii_lowercase()) {
                                format!("({s})")
                            } else {
                                s
                            }
                        }
                    };
                    text.push_str(&format!(
                        " attached to {} at {}, {}, angle {angle}",
                        a.to.name,
                        attach_pos_text(&a.at),
                        attach_side_text(&a.side)
                    ));
                }
                text.push(';');
                let sp = part.span;
                self.push(
                    INDENT,
                    text,
                    sp.start as usize,
                    sp.end as usize,
                    Kind::Normal,
                );
            }
            self.close(0, self.item_close(t.span));
        }
    }

    /// A field `key: a, b, c;` on one line or broken one entry per line.
    fn field(
        &mut self,
        key: &str,
        entries: Vec<(crate::span::Span, String)>,
        indent: usize,
        lo: usize,
    ) {
        let (Some(first), Some(last)) = (entries.first(), entries.last()) else {
            return;
        };
        let (first, last) = (first.0.start as usize, last.0.end as usize);
        let start = self.find_back(key, lo, first);
        let texts: Vec<&str> = entries.iter().map(|(_, t)| t.as_str()).collect();
        let one = format!("{key}: {};", texts.join(", "));
        let spans: Vec<_> = entries.iter().map(|(sp, _)| *sp).collect();
        if Self::fits(indent, &one) && !self.comment_between(first, last, &spans) {
            self.push(indent, one, start, last, Kind::Normal);
        } else {
            self.push(indent, format!("{key}:"), start, first, Kind::Open);
            self.list_lines(entries.into_iter(), indent + INDENT, ";");
        }
    }

    fn last_end(&self) -> usize {
        self.lines.last().map_or(0, |l| l.end)
    }

    fn action(&mut self, a: &ActionDecl) {
        let head = format!("action {}({})", a.name.name, params(&a.params));
        let empty = a.pre.is_empty() && a.add.is_empty() && a.del.is_empty() && a.does.is_empty();
        if !self.open(head, a.span, empty) {
            return;
        }
        let pre = a.pre.iter().map(|l| (l.span, literal_text(l))).collect();
        let lo = self.last_end();
        self.field("pre", pre, INDENT, lo);
        let add = a
            .add
            .iter()
            .map(|t| (t.span, term_at(t, Ctx::Arg)))
            .collect();
        let lo = self.last_end();
        self.field("add", add, INDENT, lo);
        let del = a
            .del
            .iter()
            .map(|t| (t.span, term_at(t, Ctx::Arg)))
            .collect();
        let lo = self.last_end();
        self.field("del", del, INDENT, lo);
        let does = a.does.iter().map(|c| (c.span, call_text(c))).collect();
        let lo = self.last_end();
        self.field("does", does, INDENT, lo);
        self.close(0, self.item_close(a.span));
    }

    fn extents(&mut self, entries: &[ExtentEntry], indent: usize) {
        for en in entries {
            let text = format!("{}: {};", en.object.name, tuple(&en.values));
            self.push(
                indent,
                text,
                en.span.start as usize,
                en.span.end as usize,
                Kind::Normal,
            );
        }
    }

    /// `lead` followed by a state reference: `lead name;` or `lead {` … `}`.
    fn state_ref(&mut self, lead: String, r: &StateRef, indent: usize, start: usize) {
        self.state_ref_with(lead, r, indent, start, "", 0);
    }

    /// [`Printer::state_ref`] with `tail` after the state (`tail;` after a
    /// named state, `} tail;` after an inline one when `tail` is not
    /// empty), the tail's text ending at `tail_end` in the source.
    fn state_ref_with(
        &mut self,
        lead: String,
        r: &StateRef,
        indent: usize,
        start: usize,
        tail: &str,
        tail_end: usize,
    ) {
        match r {
            StateRef::Named(n) => {
                let end = (n.span.end as usize).max(tail_end);
                self.push(
                    indent,
                    format!("{lead} {}{tail};", n.name),
                    start,
                    end,
                    Kind::Normal,
                );
            }
            StateRef::Inline(entries, span) => {
                let (s, e) = (span.start as usize, span.end as usize);
                let semi = if tail.is_empty() { "" } else { ";" };
                if entries.is_empty() && !self.has_comment(s, e) {
                    let text = format!("{lead} {{}}{tail}{semi}");
                    self.push(indent, text, start, e.max(tail_end), Kind::Normal);
                    return;
                }
                self.push(indent, format!("{lead} {{"), start, s + 1, Kind::Open);
                self.extents(entries, indent + INDENT);
                let at = self.item_close(*span);
                if tail.is_empty() {
                    self.close(indent, at);
                } else {
                    let text = format!("}}{tail}{semi}");
                    self.push(indent, text, at, (at + 1).max(tail_end), Kind::Close);
                }
            }
        }
    }

    fn demo(&mut self, d: &DemoDecl) {
        let head = format!("demo {}", d.name.name);
        let empty = d.scene.is_none() && d.action.is_none() && d.state.is_none();
        if !self.open(head, d.span, empty) {
            return;
        }
        if let Some(s) = &d.scene {
            let start = self.find_back("scene", self.last_end(), s.span.start as usize);
            self.push(
                INDENT,
                format!("scene {};", s.name),
                start,
                s.span.end as usize,
                Kind::Normal,
            );
        }
        if let Some(a) = &d.action {
            let start = self.find_back("action", self.last_end(), a.span.start as usize);
            let text = format!("action {};", term_at(a, Ctx::Arg));
            self.push(INDENT, text, start, a.span.end as usize, Kind::Normal);
        }
        if let Some(r) = &d.state {
            let at = match r {
                StateRef::Named(n) => n.span.start as usize,
                StateRef::Inline(_, s) => s.start as usize,
            };
            let start = self.find_back("state", self.last_end(), at);
            self.state_ref("state".to_string(), r, INDENT, start);
        }
        self.close(0, self.item_close(d.span));
    }

    fn learn(&mut self, l: &LearnDecl) {
        let head = format!("learn {} from {}", l.concept.name, l.demo.name);
        let empty = l.media.is_empty() && l.settings.is_empty() && l.media_settings.is_empty();
        if !self.open(head, l.span, empty) {
            return;
        }
        if let (Some(f), Some(z)) = (l.media.first(), l.media.last()) {
            let start = self.find_back("media", self.last_end(), f.span.start as usize);
            let text = format!("media {};", names(&l.media, " then "));
            self.push(INDENT, text, start, z.span.end as usize, Kind::Normal);
        }
        // Settings and blocks in source order (a block's settings indented).
        let mut entries: Vec<(usize, Option<&Setting>, Option<&MediumBlock>)> = vec![];
        for s in &l.settings {
            let at = s.key_span().or(s.values_span()).map_or(0, |sp| sp.start);
            entries.push((at as usize, Some(s), None));
        }
        for b in &l.media_settings {
            entries.push((b.span.start as usize, None, Some(b)));
        }
        entries.sort_by_key(|e| e.0);
        for (_, s, b) in entries {
            if let Some(s) = s {
                self.setting(s, INDENT);
            }
            if let Some(b) = b {
                let (s, e) = (b.span.start as usize, b.span.end as usize);
                if b.settings.is_empty() && !self.has_comment(s, e) {
                    let text = format!("{} {{}}", b.medium.name);
                    self.push(INDENT, text, s, e, Kind::Normal);
                    continue;
                }
                let brace = self.open_brace(s, e);
                let head = format!("{} {{", b.medium.name);
                self.push(INDENT, head, s, brace, Kind::Open);
                for st in &b.settings {
                    self.setting(st, 2 * INDENT);
                }
                self.close(INDENT, self.item_close(b.span));
            }
        }
        self.close(0, self.item_close(l.span));
    }

    /// One `key value;` line of a learning task; a list that does not fit
    /// (or has comments between its values) one value per line.
    fn setting(&mut self, s: &Setting, indent: usize) {
        let values: Vec<String> = s.values.iter().map(prop_value).collect();
        let key = setting_key(s);
        let text = format!("{key} {};", values.join(", "));
        let (Some(start), Some(end)) = (s.key_span(), s.values_span()) else {
            return;
        };
        let (a, b) = (start.start as usize, end.end as usize);
        let spans: Vec<_> = s.values.iter().map(PropValue::span).collect();
        let first = spans.first().map_or(b, |sp| sp.start as usize);
        if s.values.len() < 2
            || Self::fits(indent, &text) && !self.comment_between(first, b, &spans)
        {
            self.push(indent, text, a, b, Kind::Normal);
            return;
        }
        self.push(indent, key, a, first, Kind::Open);
        let entries = spans.into_iter().zip(values);
        self.list_lines(entries, indent + INDENT, ";");
    }

    fn hypothesis(&mut self, h: &HypothesisDecl) {
        let brace = self.open_brace(h.span.start as usize, h.span.end as usize);
        let head = format!("hypothesis {} {{", h.concept.name);
        self.push(0, head, h.span.start as usize, brace, Kind::Open);
        self.clause(&h.hg, "hg: ", INDENT);
        self.clause(&h.hs, "hs: ", INDENT);
        self.examples(&h.examples);
        self.close(0, self.item_close(h.span));
    }

    fn example_set(&mut self, e: &ExampleSetDecl) {
        let head = format!("examples {}", e.concept.name);
        if self.open(head, e.span, e.examples.is_empty()) {
            self.examples(&e.examples);
            self.close(0, self.item_close(e.span));
        }
    }

    /// The `example …;` entries of a hypothesis or an example set.
    fn examples(&mut self, examples: &[ExampleDecl]) {
        for ex in examples {
            let lead = format!(
                "example {} {} {}: {} in",
                ex.trial.text,
                ex.label.name,
                ex.medium.name,
                term_at(&ex.atom, Ctx::Arg)
            );
            let mut tail = String::new();
            let mut tail_end = 0;
            if let Some(p) = &ex.place {
                tail.push_str(&format!(" place {}", p.name));
                tail_end = p.span.end as usize;
            }
            if let Some(last) = ex.tools.last() {
                tail.push_str(&format!(" tools {}", names(&ex.tools, ", ")));
                tail_end = last.span.end as usize;
            }
            if let Some(n) = &ex.success {
                tail.push_str(&format!(" success {}", n.text));
                tail_end = n.span.end as usize;
            }
            if let Some(why) = &ex.unexplained {
                tail.push_str(&format!(" unexplained {}", quote_string(&why.value)));
                tail_end = why.span.end as usize;
            }
            let start = ex.span.start as usize;
            self.state_ref_with(lead, &ex.state, INDENT, start, &tail, tail_end);
        }
    }

    fn problem(&mut self, p: &ProblemDecl) {
        let mut head = format!("problem {}", p.name.name);
        if let Some(sc) = &p.scene {
            head.push_str(&format!(" in {}", sc.name));
        }
        let empty = p.objects.is_empty() && p.init.is_empty() && p.goal.is_empty();
        if !self.open(head, p.span, empty) {
            return;
        }
        for o in &p.objects {
            let (s, e) = (o.span.start as usize, o.span.end as usize);
            self.push(INDENT, object_text(o), s, e, Kind::Normal);
        }
        let init = p
            .init
            .iter()
            .map(|t| (t.span, term_at(t, Ctx::Arg)))
            .collect();
        let lo = self.last_end();
        self.field("init", init, INDENT, lo);
        let mut goal: Vec<_> = p.goal.iter().map(|l| (l.span, literal_text(l))).collect();
        // `where` joins the last goal literal and the first condition into one entry.
        let mut conds = p.goal_where.iter().map(|l| (l.span, condition_text(l)));
        if let (Some(last), Some((span, text))) = (goal.last_mut(), conds.next()) {
            *last = (last.0.to(span), format!("{} where {text}", last.1));
        }
        goal.extend(conds);
        let lo = self.last_end();
        self.field("goal", goal, INDENT, lo);
        self.close(0, self.item_close(p.span));
    }

    /// A clause `prefix head :- body.`: on one line if it fits and holds no
    /// comment, else the head line and one body literal per line.
    fn clause(&mut self, c: &Clause, prefix: &str, indent: usize) {
        let (s, e) = (c.span.start as usize, c.span.end as usize);
        let directive = c.body.is_some() && matches!(&c.head.kind, TermKind::Atom(a) if a == ":-");
        let head = if directive {
            ":-".to_string()
        } else if c.body.is_some() {
            operand(&c.head, NECK, Assoc::Left, Side::Left)
        } else {
            term_at(&c.head, Ctx::Top)
        };
        let Some(body) = &c.body else {
            self.push(
                indent,
                format!("{prefix}{head}{}", end_dot(&head)),
                s,
                e,
                Kind::Normal,
            );
            return;
        };
        let body_text = if directive {
            term_at(body, Ctx::Top)
        } else {
            operand(body, NECK, Assoc::Left, Side::Right)
        };
        let sep = if directive { " " } else { " :- " };
        let one = format!("{prefix}{head}{sep}{body_text}");
        let one = format!("{one}{}", end_dot(&one));
        let head_end = if directive {
            s + 2
        } else {
            c.head.span.end as usize
        };
        let mut goals = Vec::new();
        conjuncts(body, &mut goals);
        let spans: Vec<_> = goals.iter().map(|g| g.span).collect();
        let body_end = body.span.end as usize;
        if Self::fits(indent, &one) && !self.comment_between(head_end, body_end, &spans) {
            self.push(indent, one, s, e, Kind::Normal);
            return;
        }
        let head_line = if directive {
            ":-".to_string()
        } else {
            format!("{prefix}{head} :-")
        };
        self.push(indent, head_line, s, head_end, Kind::Open);
        let n = goals.len();
        for (i, g) in goals.into_iter().enumerate() {
            let suffix = if i + 1 == n { "." } else { "," };
            self.goal(g, indent + INDENT, suffix);
        }
    }

    /// One goal of a broken body, followed by `suffix`. A disjunction or
    /// if-then-else too long for its line is laid out as
    /// `(   Cond` / `->  Then` / `;   Else` / `)`.
    fn goal(&mut self, g: &Term, indent: usize, suffix: &str) {
        let mut text = term_at(g, Ctx::Arg);
        let (gs, ge) = (g.span.start as usize, g.span.end as usize);
        let branchy = matches!(&g.kind, TermKind::Compound { functor, args }
            if args.len() == 2 && (functor == ";" || functor == "->"));
        if !branchy || Self::fits(indent, &text) {
            text.push_str(if suffix == "." {
                end_dot(&text)
            } else {
                suffix
            });
            self.push(indent, text, gs, ge, Kind::Normal);
            return;
        }
        let mut alts = Vec::new();
        disjuncts(g, &mut alts);
        for (k, alt) in alts.into_iter().enumerate() {
            let lead = if k == 0 { "(   " } else { ";   " };
            match &alt.kind {
                TermKind::Compound { functor, args } if functor == "->" && args.len() == 2 => {
                    self.branch(lead, &args[0], indent);
                    self.branch("->  ", &args[1], indent);
                }
                _ => self.branch(lead, alt, indent),
            }
        }
        let close = format!("){suffix}");
        self.push(indent, close, ge.saturating_sub(1), ge, Kind::Normal);
    }

    /// A branch of a laid-out disjunction: `lead` and its goals, one per line
    /// (after the first) when they do not fit on one.
    fn branch(&mut self, lead: &str, t: &Term, indent: usize) {
        // `,` is the loosest operator that needs no parentheses here.
        let (one, level, _) = term_text(t);
        let one = if level > 1000 {
            format!("({one})")
        } else {
            one
        };
        let (ts, te) = (t.span.start as usize, t.span.end as usize);
        if Self::fits(indent + INDENT, &one) {
            self.push(indent, format!("{lead}{one}"), ts, te, Kind::Normal);
            return;
        }
        let mut goals = Vec::new();
        conjuncts(t, &mut goals);
        let n = goals.len();
        for (i, g) in goals.into_iter().enumerate() {
            let mut text = term_at(g, Ctx::Arg);
            if i + 1 < n {
                text.push(',');
            }
            let (a, b) = (g.span.start as usize, g.span.end as usize);
            if i == 0 {
                self.push(indent, format!("{lead}{text}"), a, b, Kind::Normal);
            } else {
                self.push(indent + INDENT, text, a, b, Kind::Normal);
            }
        }
    }

    // ------------------------------------------------------------ comments

    /// Places the comments and joins the lines. `groups` are the first lines
    /// of the top-level items, and whether each must have blank lines around it.
    fn finish(self, groups: &[(usize, bool)]) -> String {
        let n = self.lines.len();
        let mut leading: Vec<Vec<&Comment>> = (0..n).map(|_| Vec::new()).collect();
        let mut trailing: Vec<Vec<&Comment>> = (0..n).map(|_| Vec::new()).collect();
        let mut tail: Vec<&Comment> = Vec::new();
        let mut order: Vec<(usize, usize)> = self
            .lines
            .iter()
            .enumerate()
            .map(|(i, l)| (l.start, i))
            .collect();
        order.sort_unstable();
        for c in self.comments {
            let cs = c.span.start as usize;
            let k = order.partition_point(|&(s, _)| s <= cs);
            let before = k.checked_sub(1).map(|j| order[j].1);
            let mut next = order.get(k).map(|&(_, i)| i);
            if let Some(b) = before {
                let l = &self.lines[b];
                let same_line =
                    cs < l.end || self.text.get(l.end..cs).is_some_and(|g| !g.contains('\n'));
                if same_line {
                    let after_line_comment =
                        trailing[b].last().is_some_and(|t| t.text.starts_with('%'));
                    if !after_line_comment {
                        trailing[b].push(c);
                        continue;
                    }
                    // Nothing may follow a `%` comment on its line.
                    next = (b + 1 < n).then_some(b + 1);
                }
            }
            match next {
                Some(i) => leading[i].push(c),
                None => tail.push(c),
            }
        }

        let mut starts = vec![None; n];
        for (g, &(a, _)) in groups.iter().enumerate() {
            if a < n {
                starts[a] = Some(g);
            }
        }
        let multi = |g: usize| groups.get(g).is_some_and(|&(_, block)| block);

        let mut out = String::new();
        let mut prev_end: Option<usize> = None;
        let mut prev_kind = Kind::Normal;
        let blank =
            |prev: Option<usize>, at: usize| prev.is_some_and(|p| has_blank(self.text, p, at));
        for (i, l) in self.lines.iter().enumerate() {
            let mut want = match starts[i] {
                Some(g) if g > 0 => multi(g) || multi(g - 1),
                _ => false,
            };
            for c in &leading[i] {
                let cs = c.span.start as usize;
                want |= blank(prev_end, cs);
                if want && !out.is_empty() && prev_kind != Kind::Open {
                    out.push('\n');
                }
                want = false;
                let extra = if l.kind == Kind::Close { INDENT } else { 0 };
                push_indent(&mut out, l.indent + extra);
                out.push_str(&c.text);
                out.push('\n');
                prev_end = Some(c.span.end as usize);
                prev_kind = Kind::Normal;
            }
            want |= blank(prev_end, l.start);
            if want && !out.is_empty() && prev_kind != Kind::Open && l.kind != Kind::Close {
                out.push('\n');
            }
            push_indent(&mut out, l.indent);
            out.push_str(&l.text);
            let mut end = l.end;
            for c in &trailing[i] {
                out.push(' ');
                out.push_str(&c.text);
                end = end.max(c.span.end as usize);
            }
            out.push('\n');
            prev_end = Some(end);
            prev_kind = l.kind;
        }
        for c in tail {
            if blank(prev_end, c.span.start as usize) && !out.is_empty() {
                out.push('\n');
            }
            out.push_str(&c.text);
            out.push('\n');
            prev_end = Some(c.span.end as usize);
        }
        out
    }
}

/// Whether the source between `a` and `b` holds an empty line.
fn has_blank(text: &str, a: usize, b: usize) -> bool {
    let Some(gap) = text.get(a..b) else {
        return false;
    };
    let parts: Vec<&str> = gap.split('\n').collect();
    parts.len() > 2
        && parts[1..parts.len() - 1]
            .iter()
            .any(|p| p.trim().is_empty())
}

fn push_indent(out: &mut String, n: usize) {
    out.extend(std::iter::repeat_n(' ', n));
}

/// The `.` ending a clause: a space first if the text ends in a symbol
/// character that would run into it.
fn end_dot(text: &str) -> &'static str {
    if text.ends_with(is_sym_char) {
        " ."
    } else {
        "."
    }
}

// ---------------------------------------------------------------- small pieces

fn names(ids: &[Ident], sep: &str) -> String {
    ids.iter()
        .map(|i| i.name.as_str())
        .collect::<Vec<_>>()
        .join(sep)
}

fn params(ps: &[Param]) -> String {
    ps.iter()
        .map(|p| match &p.name {
            Some(n) => format!("{}: {}", n.name, p.sort.name),
            None => p.sort.name.clone(),
        })
        .collect::<Vec<_>>()
        .join(", ")
}

fn object_text(o: &ObjectDecl) -> String {
    format!("object {}: {};", names(&o.names, ", "), o.sort.name)
}

fn tuple(ns: &[Number]) -> String {
    let v: Vec<&str> = ns.iter().map(|n| n.text.as_str()).collect();
    format!("({})", v.join(", "))
}

fn prop_value(v: &PropValue) -> String {
    match v {
        PropValue::Num(n) => n.text.clone(),
        PropValue::Tuple(ns, _) => tuple(ns),
        PropValue::Name(i) => i.name.clone(),
        PropValue::Call(f, ns, _) => format!("{}{}", f.name, tuple(ns)),
        PropValue::Str(s, _) => quote_string(s),
    }
}

fn props(ps: &[Prop]) -> String {
    ps.iter()
        .map(|p| format!(" {} {}", p.key.name, prop_value(&p.value)))
        .collect()
}

/// A setting's key as written: its words apart, except before a tuple,
/// where a second word would be read as a call (`camera noise (1, 2)` is
/// `camera` with the value `noise(1, 2)`); there the words are joined by
/// `_`, which the checker reads as the same setting.
fn setting_key(s: &Setting) -> String {
    let words: Vec<&str> = s.key.iter().map(|w| w.name.as_str()).collect();
    let sep = if matches!(s.values.first(), Some(PropValue::Tuple(..))) {
        "_"
    } else {
        " "
    };
    words.join(sep)
}

/// `back`, `0.1 from back` or `25 percent from back`.
fn attach_pos_text(p: &AttachPos) -> String {
    match p {
        AttachPos::End(e) => e.name.clone(),
        AttachPos::Offset {
            amount,
            percent,
            from,
        } => {
            let s = expr(amount);
            let pct = if *percent { " percent" } else { "" };
            format!("{s}{pct} from {}", from.name)
        }
    }
}

/// `side right` or `across`.
fn attach_side_text(s: &AttachSide) -> String {
    match s {
        AttachSide::Side(i) => format!("side {}", i.name),
        AttachSide::Across(_) => "across".into(),
    }
}

/// A condition of a goal's `where`: a sort as a declaration writes one
/// (`C: cube`), anything else as a literal.
fn condition_text(l: &Literal) -> String {
    let text = literal_text(l);
    if let TermKind::Compound { functor, args } = &l.term.kind
        && functor == ":"
        && let [v, s] = args.as_slice()
        && let (TermKind::Var(v), TermKind::Atom(s)) = (&v.kind, &s.kind)
        && text == format!("{v} : {s}")
    {
        return format!("{v}: {s}");
    }
    text
}

fn scene_entry_text(e: &SceneEntry) -> String {
    match e {
        SceneEntry::Robot {
            path, props: ps, ..
        } => format!("robot {}{};", quote_string(path), props(ps)),
        SceneEntry::Camera {
            name, props: ps, ..
        } => format!("camera {}{};", name.name, props(ps)),
        SceneEntry::Default { props: ps, .. } => format!("default{};", props(ps)),
        SceneEntry::Place {
            object, props: ps, ..
        } => format!("{}{};", object.name, props(ps)),
    }
}

fn constraint_text(c: &Constraint) -> String {
    format!("{} {} {}", expr(&c.lhs), c.op.as_str(), expr(&c.rhs))
}

/// Wraps `s` in parentheses if it begins with the keyword `kw`, which the
/// grammar would take as the keyword rather than the start of a term
/// (`not` is no keyword before `(`, `solve` is).
fn guard_keyword(s: String, kw: &str) -> String {
    let paren_ok = kw == "not";
    match s.strip_prefix(kw) {
        Some(rest)
            if !rest.starts_with(|c: char| {
                c.is_ascii_alphanumeric() || c == '_' || (paren_ok && c == '(')
            }) =>
        {
            format!("({s})")
        }
        _ => s,
    }
}

fn literal_text(l: &Literal) -> String {
    let t = guard_keyword(term_at(&l.term, Ctx::Arg), "not");
    if l.negated { format!("not {t}") } else { t }
}

fn call_text(c: &Call) -> String {
    let args: Vec<String> = c
        .args
        .iter()
        .map(|a| match a {
            CallArg::Term(t) => guard_keyword(term_at(t, Ctx::Arg), "solve"),
            CallArg::Solve(t, _) => format!("solve {}", term_at(t, Ctx::Arg)),
        })
        .collect();
    format!("{}({})", c.name.name, args.join(", "))
}

// ---------------------------------------------------------------- expressions

/// The text of an expression and its binding level: 1 `+ -`, 2 `* /`,
/// 3 prefix `-`, 4 primary.
fn expr_text(e: &Expr) -> (String, u8) {
    crate::terms::with_stack(|| expr_text_at(e))
}

/// The level of a binary operator of an expression.
fn bin_level(op: BinOp) -> u8 {
    match op {
        BinOp::Add | BinOp::Sub => 1,
        BinOp::Mul | BinOp::Div => 2,
    }
}

fn expr_text_at(e: &Expr) -> (String, u8) {
    // A chain down the left operands that prints without brackets (`a + b
    // - c`) is written in one pass, so a sum of any length takes linear
    // time (and no recursion along it).
    if let Expr::Bin(op, ..) = e {
        let mut chain = vec![e];
        while let Some(Expr::Bin(o, a, _)) = chain.last().copied()
            && let Expr::Bin(ao, ..) = &**a
            && bin_level(*ao) >= bin_level(*o)
        {
            chain.push(a);
        }
        if chain.len() > 1 {
            let mut out = String::new();
            for (i, n) in chain.iter().rev().enumerate() {
                let Expr::Bin(o, a, b) = n else { continue };
                let level = bin_level(*o);
                if i == 0 {
                    let (at, al) = expr_text(a);
                    out = if al < level { format!("({at})") } else { at };
                }
                let (bt, bl) = expr_text(b);
                out.push(' ');
                out.push_str(o.as_str());
                out.push(' ');
                if bl <= level {
                    out.push('(');
                    out.push_str(&bt);
                    out.push(')');
                } else {
                    out.push_str(&bt);
                }
            }
            return (out, bin_level(*op));
        }
    }
    match e {
        Expr::Num(n) => (n.text.clone(), 4),
        Expr::Name(i) => (i.name.clone(), 4),
        Expr::Attr { object, attr } => (format!("{}.{}", object.name, attr.name), 4),
        Expr::Neg(inner, _) => {
            let (t, l) = expr_text(inner);
            let t = if l < 4 { format!("({t})") } else { t };
            (format!("-{t}"), 3)
        }
        Expr::Bin(op, a, b) => {
            let level = match op {
                BinOp::Add | BinOp::Sub => 1,
                BinOp::Mul | BinOp::Div => 2,
            };
            let (at, al) = expr_text(a);
            let (bt, bl) = expr_text(b);
            let at = if al < level { format!("({at})") } else { at };
            let bt = if bl <= level { format!("({bt})") } else { bt };
            (format!("{at} {} {bt}", op.as_str()), level)
        }
    }
}

// ---------------------------------------------------------------- terms

/// Where a term stands: at the top (any operator) or as an argument (no
/// operator of priority 1000 or more).
#[derive(Clone, Copy)]
enum Ctx {
    Top,
    Arg,
}

#[derive(Clone, Copy, PartialEq, Eq)]
enum Side {
    Left,
    Right,
}

/// How a term's principal operator groups, as the parser reads it.
#[derive(Clone, Copy, PartialEq, Eq)]
enum Assoc {
    Left,
    Right,
    Prefix,
    None,
}

/// The priority of a primary (an atom, number, compound in canonical form…).
const PRIMARY: u16 = 0;
/// The priority of `:-`, around a clause's head and body.
const NECK: u16 = 1200;
/// The highest priority an argument may have unparenthesised.
const ARG: u16 = 999;

/// An infix operator the reader knows, with its priority and grouping.
fn infix(op: &str) -> Option<(u16, Assoc)> {
    let o = ops::infix(op).filter(|o| o.faber)?;
    Some((
        o.priority,
        if o.groups_right() {
            Assoc::Right
        } else {
            Assoc::Left
        },
    ))
}

/// A prefix operator the reader knows: its priority and the highest
/// priority its argument may have.
fn prefix(op: &str) -> Option<(u16, u16)> {
    let o = ops::prefix(op).filter(|o| o.faber)?;
    Some((o.priority, o.arg_priorities().0))
}

fn term_at(t: &Term, cx: Ctx) -> String {
    let (s, level, _) = term_text(t);
    match cx {
        Ctx::Arg if level > ARG => format!("({s})"),
        _ => s,
    }
}

/// An operand of an infix operator of priority `level` and associativity
/// `assoc`, on side `side`: bare when the parser would group it so.
fn operand(t: &Term, level: u16, assoc: Assoc, side: Side) -> String {
    let (s, l, a) = term_text(t);
    let same = match side {
        Side::Left => assoc == Assoc::Left && a == Assoc::Left,
        Side::Right => assoc == Assoc::Right && a == Assoc::Right,
    };
    if l < level || (l == level && same) {
        s
    } else {
        format!("({s})")
    }
}

/// A term's text, its priority and the associativity of its principal
/// operator.
fn term_text(t: &Term) -> (String, u16, Assoc) {
    crate::terms::with_stack(|| term_text_at(t))
}

/// An infix compound other than `,`: its operator, operands, priority and
/// grouping.
fn infix_of(t: &Term) -> Option<(&str, &Term, &Term, u16, Assoc)> {
    match &t.kind {
        TermKind::Compound { functor, args } if functor != "," && args.len() == 2 => {
            let (level, assoc) = infix(functor)?;
            Some((functor, &args[0], &args[1], level, assoc))
        }
        _ => None,
    }
}

/// Whether `child`, an infix compound, is bare as the operand on `side` of
/// an operator of priority `level` and grouping `assoc` (as [`operand`]).
fn bare_infix(child: &Term, level: u16, assoc: Assoc, side: Side) -> bool {
    let Some((_, _, _, l, a)) = infix_of(child) else {
        return false;
    };
    let same = match side {
        Side::Left => assoc == Assoc::Left && a == Assoc::Left,
        Side::Right => assoc == Assoc::Right && a == Assoc::Right,
    };
    l < level || (l == level && same)
}

/// An infix compound's text, written in one pass along the chain of bare
/// infix operands below it (down the left operands, as `1 + 2 - 3`, or else
/// down the right ones, as `a ; b ; c`), so that a chain of any length
/// takes linear time and no recursion along it.
fn infix_text(t: &Term) -> Option<(String, u16, Assoc)> {
    let (_, _, _, level, assoc) = infix_of(t)?;
    let mut left = vec![t];
    while let Some((_, a, _, l, asc)) = left.last().and_then(|n| infix_of(n))
        && bare_infix(a, l, asc, Side::Left)
    {
        left.push(a);
    }
    let mut s = String::new();
    if left.len() > 1 {
        for (i, n) in left.iter().rev().enumerate() {
            let Some((f, a, b, l, asc)) = infix_of(n) else {
                continue;
            };
            if i == 0 {
                s = operand(a, l, asc, Side::Left);
            }
            s.push(' ');
            s.push_str(f);
            s.push(' ');
            s.push_str(&operand(b, l, asc, Side::Right));
        }
        return Some((s, level, assoc));
    }
    let mut right = vec![t];
    while let Some((_, _, b, l, asc)) = right.last().and_then(|n| infix_of(n))
        && bare_infix(b, l, asc, Side::Right)
    {
        right.push(b);
    }
    for n in &right {
        let Some((f, a, _, l, asc)) = infix_of(n) else {
            continue;
        };
        s.push_str(&operand(a, l, asc, Side::Left));
        s.push(' ');
        s.push_str(f);
        s.push(' ');
    }
    if let Some((_, _, b, l, asc)) = right.last().and_then(|n| infix_of(n)) {
        s.push_str(&operand(b, l, asc, Side::Right));
    }
    Some((s, level, assoc))
}

fn term_text_at(t: &Term) -> (String, u16, Assoc) {
    if let Some(r) = infix_text(t) {
        return r;
    }
    match &t.kind {
        TermKind::Var(v) => (v.clone(), PRIMARY, Assoc::None),
        TermKind::Anon => ("_".to_string(), PRIMARY, Assoc::None),
        TermKind::Atom(a) => (atom(a), PRIMARY, Assoc::None),
        TermKind::Int(i) => (i.to_string(), PRIMARY, Assoc::None),
        TermKind::Float(f) => (float(*f), PRIMARY, Assoc::None),
        TermKind::Str(s) => (quote_string(s), PRIMARY, Assoc::None),
        TermKind::List { items, tail } => {
            let mut s = String::from("[");
            let v: Vec<String> = items.iter().map(|i| term_at(i, Ctx::Arg)).collect();
            s.push_str(&v.join(", "));
            if let Some(t) = tail {
                s.push('|');
                s.push_str(&term_at(t, Ctx::Arg));
            }
            s.push(']');
            (s, PRIMARY, Assoc::None)
        }
        TermKind::Compound { functor, args } => compound(functor, args),
    }
}

fn compound(functor: &str, args: &[Term]) -> (String, u16, Assoc) {
    if functor == "{}" && args.len() == 1 {
        return (
            format!("{{{}}}", term_at(&args[0], Ctx::Top)),
            PRIMARY,
            Assoc::None,
        );
    }
    if functor == "," && args.len() >= 2 {
        // A goal is bare below `,`'s priority; a conjunction on the left
        // of another is bracketed.
        let mut goals = Vec::new();
        let (last, init) = args.split_last().expect("two or more arguments");
        goals.extend(init);
        conjuncts(last, &mut goals);
        let parts: Vec<String> = goals
            .iter()
            .map(|g| operand(g, 1000, Assoc::Right, Side::Left))
            .collect();
        return (parts.join(", "), 1000, Assoc::Right);
    }
    if let ([a, b], Some((level, assoc))) = (args, infix(functor)) {
        let l = operand(a, level, assoc, Side::Left);
        let r = operand(b, level, assoc, Side::Right);
        let s = if functor == "," {
            format!("{l}, {r}")
        } else {
            format!("{l} {functor} {r}")
        };
        return (s, level, assoc);
    }
    if let ([a], Some((level, max))) = (args, prefix(functor)) {
        let (s, l, _) = term_text(a);
        let s = if l > max || s.starts_with(|c: char| c.is_ascii_digit() || c == '(') {
            format!("({s})")
        } else {
            s
        };
        let sep = if functor == "\\+" || s.starts_with(is_sym_char) {
            " "
        } else {
            ""
        };
        return (format!("{functor}{sep}{s}"), level, Assoc::Prefix);
    }
    let f = if is_plain_atom(functor) {
        functor.to_string()
    } else {
        quote_atom(functor)
    };
    let v: Vec<String> = args.iter().map(|a| term_at(a, Ctx::Arg)).collect();
    (format!("{f}({})", v.join(", ")), PRIMARY, Assoc::None)
}

fn is_sym_char(c: char) -> bool {
    "+-*/\\^<>=~:.?@#&$".contains(c)
}

/// A name the grammar reads as an atom without quotes.
fn is_plain_atom(a: &str) -> bool {
    let mut cs = a.chars();
    cs.next().is_some_and(|c| c.is_ascii_lowercase())
        && cs.all(|c| c.is_ascii_alphanumeric() || c == '_')
}

/// An atom as written: bare when possible, otherwise quoted.
pub fn atom(a: &str) -> String {
    if is_plain_atom(a) || matches!(a, "[]" | "{}" | "!") {
        a.to_string()
    } else {
        quote_atom(a)
    }
}

fn quote_atom(a: &str) -> String {
    escape::quoted(a, Quote::Atom)
}

fn quote_string(s: &str) -> String {
    escape::quoted(s, Quote::Str)
}

/// A float that reads back as the same float: always with a `.`.
fn float(f: f64) -> String {
    if f.is_nan() {
        return "nan".to_string();
    }
    if f.is_infinite() {
        return if f > 0.0 { "1.0e999" } else { "-1.0e999" }.to_string();
    }
    let s = format!("{f:?}");
    if s.contains('.') {
        s
    } else if let Some(i) = s.find('e') {
        format!("{}.0{}", &s[..i], &s[i..])
    } else {
        format!("{s}.0")
    }
}

/// The alternatives of a disjunction, in order.
fn disjuncts<'t>(mut t: &'t Term, out: &mut Vec<&'t Term>) {
    while let TermKind::Compound { functor, args } = &t.kind
        && functor == ";"
        && args.len() == 2
    {
        out.push(&args[0]);
        t = &args[1];
    }
    out.push(t);
}

/// The goals of a conjunction, in order: the arguments of a `,` of any
/// arity (the reader makes one `,` of a chain), and of nested `,`/2 on its
/// right, as other producers of trees write chains.
fn conjuncts<'t>(mut t: &'t Term, out: &mut Vec<&'t Term>) {
    while let TermKind::Compound { functor, args } = &t.kind
        && functor == ","
        && args.len() >= 2
    {
        let (last, init) = args.split_last().expect("two or more arguments");
        out.extend(init);
        t = last;
    }
    out.push(t);
}

#[cfg(test)]
mod tests {
    //! Unit tests of the printer's term and layout rules; the round trips
    //! over generated trees and shipped files are in `tests/roundtrip.rs`.

    use super::*;
    use crate::span::FileId;
    use crate::syntax::{parse, parse_term};

    fn rt(src: &str) -> String {
        let t = parse_term(FileId(0), src)
            .value
            .unwrap_or_else(|| panic!("{src} does not read"));
        term(&t)
    }

    #[test]
    fn terms_print_canonically() {
        for (src, want) in [
            ("a:-b,c;d", "a :- b, c ; d"),
            ("X is 1+2*3", "X is 1 + 2 * 3"),
            ("X is (1+2)*3", "X is (1 + 2) * 3"),
            ("X is 1-(2-3)", "X is 1 - (2 - 3)"),
            ("X is 3 - -2", "X is 3 - -2"),
            ("X = -(1)", "X = -(1)"),
            ("X = - 1", "X = -(1)"),
            ("X = -a", "X = -a"),
            ("X = - (-a)", "X = - -a"),
            ("\\+a=b", "\\+ a = b"),
            ("(\\+a)=b", "(\\+ a) = b"),
            ("f((a,b))", "f((a, b))"),
            ("f((a:-b))", "f((a :- b))"),
            ("X = 'hello world'", "X = 'hello world'"),
            ("X = 'Abc'", "X = 'Abc'"),
            ("X = ''", "X = ''"),
            ("X = '[|]'", "X = '[|]'"),
            ("X = 'it''s'", "X = 'it\\'s'"),
            ("X = \"a\\\"b\\n\"", "X = \"a\\\"b\\n\""),
            ("X = [1, 2|T]", "X = [1, 2|T]"),
            ("X = {a, b}", "X = {a, b}"),
            ("X = 1.0e10", "X = 10000000000.0"),
            ("X = 1.5e-7", "X = 1.5e-7"),
            ("X = f('+')", "X = f('+')"),
            ("X = '+'(a, b, c)", "X = '+'(a, b, c)"),
            ("X = a ^ b ^ c", "X = a ^ b ^ c"),
            ("X = (a ^ b) ^ c", "X = (a ^ b) ^ c"),
            ("X = a ** b ** c", "X = a ** b ** c"),
            ("X = a ** (b ** c)", "X = a ** (b ** c)"),
            ("X = -(a ** b)", "X = -a ** b"),
            ("X = (-a) ** b", "X = (-a) ** b"),
            ("X is 7 mod 3", "X is 7 mod 3"),
            ("X = a:b:c", "X = a : b : c"),
            ("X = (a;b)", "X = (a ; b)"),
            ("X = (a|b)", "X = (a ; b)"),
            ("X = '|'(a, b)", "X = '|'(a, b)"),
            ("X is 1 rdiv 3", "X is 1 rdiv 3"),
            ("X = (a =@= b)", "X = (a =@= b)"),
            ("X = a:b+c", "X = a : b + c"),
            ("X = (a:b)+c", "X = (a : b) + c"),
            ("X = 'a\\x1B\\b'", "X = 'a\\x1B\\b'"),
            ("X = '\\e\\0'", "X = '\\x1B\\\\x0\\'"),
        ] {
            assert_eq!(rt(src), want, "{src}");
        }
    }

    #[test]
    fn learn_settings_keep_their_words() {
        let src = "learn c from d {\n    camera noise gaussian(0.0, 0.1);\n    camera_noise x;\n    trials 3;\n}\n";
        let (m, d) = parse(FileId(0), src);
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(module(&m, src), src);
        let Some(Item::Learn(l)) = m.items.first() else {
            panic!("{m:?}")
        };
        let words: Vec<usize> = l.settings.iter().map(|s| s.key.len()).collect();
        assert_eq!(words, [2, 1, 1]);
    }

    #[test]
    fn learn_design_and_example_notes_print_as_written() {
        let src = "learn c from d {\n    places left_back, right_back;\n    tools hook_a, hook_b;\n    offer 1;\n    % the world standing in for the robot\n    real {\n        friction 0.8;\n        camera noise gaussian(0.0, 0.3);\n    }\n    seed 2;\n}\n\nhypothesis c {\n    hg: c(X).\n    hs: c(X).\n    example 1 positive sim: c(a) in s place left_back tools hook_a, hook_b success 0.8;\n    example 2 negative real: c(a) in {\n        a: (0.0, 0.0, 0.1, 0.1);\n    } tools hook_a success 0.0;\n    example 3 negative real: c(a) in {} place right_back;\n    example 4 positive sim: c(a) in s;\n}\n";
        let (m, d) = parse(FileId(0), src);
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(module(&m, src), src);
        let Some(Item::Learn(l)) = m.items.first() else {
            panic!("{m:?}")
        };
        let counts: Vec<usize> = l.settings.iter().map(|s| s.values.len()).collect();
        assert_eq!(counts, [2, 2, 1, 1]);
        assert_eq!(l.media_settings.len(), 1);
        assert_eq!(l.media_settings[0].settings.len(), 2);
        let Some(Item::Hypothesis(h)) = m.items.get(1) else {
            panic!("{m:?}")
        };
        let notes: Vec<(Option<&str>, usize, Option<f64>)> = h
            .examples
            .iter()
            .map(|e| {
                let place = e.place.as_ref().map(|p| p.name.as_str());
                (place, e.tools.len(), e.success.as_ref().map(|n| n.value))
            })
            .collect();
        assert_eq!(
            notes,
            [
                (Some("left_back"), 2, Some(0.8)),
                (None, 1, Some(0.0)),
                (Some("right_back"), 0, None),
                (None, 0, None),
            ]
        );
    }

    #[test]
    fn an_unexplained_mark_prints_as_written() {
        let src = "hypothesis c {\n    hg: c(X).\n    hs: c(X).\n    example 2 negative sim: c(a) in {\n        a: (0.0, 0.0, 0.1, 0.1);\n    } place p success 0.00 unexplained \"no literal separates it (\\\"a\\\")\";\n    example 3 negative sim: c(a) in s unexplained \"why\";\n}\n";
        let (m, d) = parse(FileId(0), src);
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(module(&m, src), src);
        let Some(Item::Hypothesis(h)) = m.items.first() else {
            panic!("{m:?}")
        };
        let why: Vec<Option<&str>> = h
            .examples
            .iter()
            .map(|e| e.unexplained.as_ref().map(|s| s.value.as_str()))
            .collect();
        assert_eq!(why, [Some("no literal separates it (\"a\")"), Some("why")]);
        // The mark comes last: after it, the older notes do not parse.
        let (_, d) = parse(
            FileId(0),
            "examples c { example 1 negative sim: c(a) in s unexplained \"x\" success 0.0; }",
        );
        assert!(d.iter().any(|x| x.is_error()), "{d:?}");
    }

    #[test]
    fn a_long_setting_list_breaks_one_value_per_line() {
        let names: Vec<String> = (0..12).map(|i| format!("hook_number_{i}")).collect();
        let src = format!("learn c from d {{ tools {}; }}", names.join(", "));
        let lines: Vec<String> = names.iter().map(|n| format!("        {n},")).collect();
        let want = format!(
            "learn c from d {{\n    tools\n{}\n}}\n",
            lines.join("\n").trim_end_matches(',').to_string() + ";"
        );
        let fmt = |text: &str| {
            let (m, d) = parse(FileId(0), text);
            assert!(d.is_empty(), "{d:?}");
            module(&m, text)
        };
        assert_eq!(fmt(&src), want);
        assert_eq!(fmt(&want), want);
    }

    #[test]
    fn floats_keep_a_point() {
        assert_eq!(float(1.0), "1.0");
        assert_eq!(float(-2.5), "-2.5");
        assert_eq!(float(1e100), "1.0e100");
        assert_eq!(float(1.5e-7), "1.5e-7");
    }

    #[test]
    fn comments_are_kept_in_place() {
        let src = "% head\nsort a; % trailing\n\n/* block */\nfoo(X) :-\n    % why\n    bar(X),\n    baz(X).\n\nscene s {\n    a at (1, 2, 3); % here\n    % last\n}\n% end\n";
        let (m, d) = parse(FileId(0), src);
        assert!(d.is_empty(), "{d:?}");
        assert_eq!(module(&m, src), src);
    }

    #[test]
    fn long_clauses_break_and_short_ones_do_not() {
        let src = "p(X) :- q(X), r(X).\n";
        let (m, _) = parse(FileId(0), src);
        assert_eq!(module(&m, src), src);
        let long = format!("p(X) :- {}.\n", ["qqqqqqqqqqqqqqqqqqqq(X)"; 5].join(", "));
        let (m, _) = parse(FileId(0), &long);
        let out = module(&m, &long);
        assert_eq!(out.lines().count(), 6, "{out}");
        assert!(out.starts_with("p(X) :-\n    qqqq"), "{out}");
    }
}
