//! Reparsing only what changed: a file is cut at its top-level item
//! boundaries and each piece's parse is kept, keyed by its text, so that a
//! one-line change in a long file parses one item again.
//!
//! The cut is a scan of the text that follows comments, quotes and
//! brackets and cuts after a `;`, `}` or end `.` at bracket depth zero.
//! It is only trusted when every piece parses without an error; otherwise
//! (and for a text with a byte-order mark) the whole file is parsed by
//! [`syntax::parse`] as usual, so the result is always what
//! [`syntax::parse`] returns: the same items, spans, comments and
//! diagnostics.

use crate::ast::*;
use crate::diag::Diagnostic;
use crate::span::{FileId, Span};
use crate::syntax;
use std::collections::HashMap;

/// Parses of pieces of text, kept from one analysis to the next: each
/// piece with the number of the last analysis that used it.
#[derive(Debug, Default)]
pub struct ParseCache {
    pieces: HashMap<String, (u64, Module, Vec<Diagnostic>)>,
    generation: u64,
}

/// Where the pieces of `text` end (each end is the start of the next).
fn cuts(text: &str) -> Vec<usize> {
    let b = text.as_bytes();
    let mut out = vec![];
    let mut depth = 0i64;
    let mut i = 0;
    while i < b.len() {
        match b[i] {
            b'%' => {
                while i < b.len() && b[i] != b'\n' {
                    i += 1;
                }
                continue;
            }
            b'/' if b.get(i + 1) == Some(&b'*') => {
                i += 2;
                while i < b.len() && !(b[i] == b'*' && b.get(i + 1) == Some(&b'/')) {
                    i += 1;
                }
                i += 2;
                continue;
            }
            b'0' if b.get(i + 1) == Some(&b'\'') => {
                // A character code `0'c`: skip the quote and its character.
                i += 3;
                continue;
            }
            q @ (b'\'' | b'"' | b'`') => {
                i += 1;
                while i < b.len() && b[i] != q {
                    if b[i] == b'\\' {
                        i += 1;
                    }
                    i += 1;
                }
                i += 1;
                continue;
            }
            b'(' | b'[' | b'{' => depth += 1,
            b')' | b']' => depth -= 1,
            b'}' => {
                depth -= 1;
                if depth == 0 {
                    out.push(i + 1);
                }
            }
            b';' if depth == 0 => out.push(i + 1),
            b'.' if depth == 0
                && b.get(i + 1)
                    .is_none_or(|c| c.is_ascii_whitespace() || *c == b'%') =>
            {
                out.push(i + 1)
            }
            _ => {}
        }
        i += 1;
    }
    out
}

impl ParseCache {
    /// An empty cache.
    pub fn new() -> ParseCache {
        ParseCache::default()
    }

    /// Parses `text` as [`syntax::parse`] does, reusing the pieces that
    /// did not change since the last call.
    pub fn parse(&mut self, file: FileId, text: &str) -> (Module, Vec<Diagnostic>) {
        if text.starts_with('\u{feff}') {
            return syntax::parse(file, text);
        }
        let mut ends = cuts(text);
        if ends.last() != Some(&text.len()) {
            ends.push(text.len());
        }
        let mut module = Module {
            file,
            items: vec![],
            comments: vec![],
        };
        let mut diags = vec![];
        let mut start = 0;
        for end in ends {
            let Some(piece) = text.get(start..end) else {
                return syntax::parse(file, text);
            };
            let generation = self.generation;
            let (m, ds) = match self.pieces.get_mut(piece) {
                Some((g, m, ds)) => {
                    *g = generation;
                    (m.clone(), ds.clone())
                }
                None => {
                    let (m, ds) = syntax::parse(FileId(0), piece);
                    self.pieces
                        .insert(piece.to_string(), (generation, m.clone(), ds.clone()));
                    (m, ds)
                }
            };
            if ds.iter().any(Diagnostic::is_error) {
                return syntax::parse(file, text);
            }
            let delta = start as u32;
            for mut item in m.items {
                shift_item(&mut item, file, delta);
                module.items.push(item);
            }
            for mut c in m.comments {
                shift(&mut c.span, file, delta);
                module.comments.push(c);
            }
            for mut d in ds {
                shift(&mut d.primary, file, delta);
                for l in &mut d.labels {
                    shift(&mut l.span, file, delta);
                }
                diags.push(d);
            }
            start = end;
        }
        (module, diags)
    }

    /// Forgets the pieces no parse used since the last sweep.
    pub fn sweep(&mut self) {
        let g = self.generation;
        self.pieces.retain(|_, (used, _, _)| *used == g);
        self.generation += 1;
    }
}

fn shift(s: &mut Span, file: FileId, delta: u32) {
    s.file = file;
    s.start += delta;
    s.end += delta;
}

fn id(i: &mut Ident, f: FileId, d: u32) {
    shift(&mut i.span, f, d);
}

fn num(n: &mut Number, f: FileId, d: u32) {
    shift(&mut n.span, f, d);
}

fn term(t: &mut Term, f: FileId, d: u32) {
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        shift(&mut t.span, f, d);
        match &mut t.kind {
            TermKind::Compound { args, .. } => stack.extend(args.iter_mut()),
            TermKind::List { items, tail } => {
                stack.extend(items.iter_mut());
                if let Some(t) = tail {
                    stack.push(t);
                }
            }
            _ => {}
        }
    }
}

fn expr(e: &mut Expr, f: FileId, d: u32) {
    let mut stack = vec![e];
    while let Some(e) = stack.pop() {
        match e {
            Expr::Num(n) => num(n, f, d),
            Expr::Name(i) => id(i, f, d),
            Expr::Attr { object, attr } => {
                id(object, f, d);
                id(attr, f, d);
            }
            Expr::Neg(e, s) => {
                shift(s, f, d);
                stack.push(e);
            }
            Expr::Bin(_, a, b) => {
                stack.push(a);
                stack.push(b);
            }
        }
    }
}

fn params(ps: &mut [Param], f: FileId, d: u32) {
    for p in ps {
        if let Some(n) = &mut p.name {
            id(n, f, d);
        }
        id(&mut p.sort, f, d);
    }
}

fn constraints(cs: &mut [Constraint], f: FileId, d: u32) {
    for c in cs {
        expr(&mut c.lhs, f, d);
        expr(&mut c.rhs, f, d);
        shift(&mut c.span, f, d);
    }
}

fn literal(l: &mut Literal, f: FileId, d: u32) {
    term(&mut l.term, f, d);
    shift(&mut l.span, f, d);
}

fn clause(c: &mut Clause, f: FileId, d: u32) {
    term(&mut c.head, f, d);
    if let Some(b) = &mut c.body {
        term(b, f, d);
    }
    shift(&mut c.span, f, d);
}

fn prop_value(v: &mut PropValue, f: FileId, d: u32) {
    match v {
        PropValue::Num(n) => num(n, f, d),
        PropValue::Tuple(ns, s) | PropValue::Call(_, ns, s) => {
            for n in ns.iter_mut() {
                num(n, f, d);
            }
            shift(s, f, d);
        }
        PropValue::Name(i) => id(i, f, d),
        PropValue::Str(_, s) => shift(s, f, d),
    }
    if let PropValue::Call(i, _, _) = v {
        id(i, f, d);
    }
}

fn props(ps: &mut [Prop], f: FileId, d: u32) {
    for p in ps {
        id(&mut p.key, f, d);
        prop_value(&mut p.value, f, d);
    }
}

fn settings(ss: &mut [Setting], f: FileId, d: u32) {
    for s in ss {
        for k in &mut s.key {
            id(k, f, d);
        }
        for v in &mut s.values {
            prop_value(v, f, d);
        }
    }
}

fn extents(es: &mut [ExtentEntry], f: FileId, d: u32) {
    for e in es {
        id(&mut e.object, f, d);
        for n in &mut e.values {
            num(n, f, d);
        }
        shift(&mut e.span, f, d);
    }
}

fn state_ref(s: &mut StateRef, f: FileId, d: u32) {
    match s {
        StateRef::Inline(es, sp) => {
            extents(es, f, d);
            shift(sp, f, d);
        }
        StateRef::Named(i) => id(i, f, d),
    }
}

fn examples(es: &mut [ExampleDecl], f: FileId, d: u32) {
    for e in es {
        num(&mut e.trial, f, d);
        id(&mut e.label, f, d);
        id(&mut e.medium, f, d);
        term(&mut e.atom, f, d);
        state_ref(&mut e.state, f, d);
        if let Some(p) = &mut e.place {
            id(p, f, d);
        }
        for t in &mut e.tools {
            id(t, f, d);
        }
        if let Some(s) = &mut e.success {
            num(s, f, d);
        }
        if let Some(s) = &mut e.unexplained {
            shift(&mut s.span, f, d);
        }
        shift(&mut e.span, f, d);
    }
}

fn object_decl(o: &mut ObjectDecl, f: FileId, d: u32) {
    for n in &mut o.names {
        id(n, f, d);
    }
    id(&mut o.sort, f, d);
    shift(&mut o.span, f, d);
}

/// Moves every span of an item by `d` bytes into `f`.
fn shift_item(item: &mut Item, f: FileId, d: u32) {
    match item {
        Item::Module(i) => id(i, f, d),
        Item::Use(u) => {
            if let UseTarget::Std(path) = &mut u.target {
                for i in path {
                    id(i, f, d);
                }
            }
            if let Some(a) = &mut u.alias {
                id(a, f, d);
            }
            for n in u.names.iter_mut().flatten() {
                id(n, f, d);
            }
            shift(&mut u.span, f, d);
        }
        Item::Sort(s) => {
            id(&mut s.name, f, d);
            for p in &mut s.parents {
                id(p, f, d);
            }
            for v in s.values.iter_mut().flatten() {
                id(v, f, d);
            }
            shift(&mut s.span, f, d);
        }
        Item::Object(o) => object_decl(o, f, d),
        Item::Pred(p) => {
            id(&mut p.name, f, d);
            params(&mut p.params, f, d);
            if let Some(t) = &mut p.tolerance {
                num(t, f, d);
            }
            match &mut p.body {
                Some(SpatialBody::All(cs)) => constraints(cs, f, d),
                Some(SpatialBody::Match { param, cases }) => {
                    id(param, f, d);
                    for c in cases {
                        id(&mut c.value, f, d);
                        constraints(&mut c.constraints, f, d);
                        shift(&mut c.span, f, d);
                    }
                }
                None => {}
            }
            shift(&mut p.span, f, d);
        }
        Item::Clause(c) => clause(c, f, d),
        Item::Tool(t) => {
            id(&mut t.name, f, d);
            params(&mut t.params, f, d);
            for p in &mut t.parts {
                id(&mut p.name, f, d);
                id(&mut p.shape, f, d);
                for e in &mut p.dims {
                    expr(e, f, d);
                }
                if let Some(a) = &mut p.attach {
                    id(&mut a.to, f, d);
                    match &mut a.at {
                        AttachPos::End(e) => id(e, f, d),
                        AttachPos::Offset { amount, from, .. } => {
                            expr(amount, f, d);
                            id(from, f, d);
                        }
                    }
                    match &mut a.side {
                        AttachSide::Side(s) => id(s, f, d),
                        AttachSide::Across(s) => shift(s, f, d),
                    }
                    match &mut a.angle {
                        AngleSpec::Class(c) => id(c, f, d),
                        AngleSpec::Degrees(e) => expr(e, f, d),
                    }
                }
                shift(&mut p.span, f, d);
            }
            shift(&mut t.span, f, d);
        }
        Item::ToolInstance(t) => {
            id(&mut t.name, f, d);
            id(&mut t.family, f, d);
            for e in &mut t.args {
                expr(e, f, d);
            }
            shift(&mut t.span, f, d);
        }
        Item::Behaviour(b) => {
            id(&mut b.name, f, d);
            params(&mut b.params, f, d);
            shift(&mut b.span, f, d);
        }
        Item::Action(a) => {
            id(&mut a.name, f, d);
            params(&mut a.params, f, d);
            for l in &mut a.pre {
                literal(l, f, d);
            }
            for t in a.add.iter_mut().chain(a.del.iter_mut()) {
                term(t, f, d);
            }
            for c in &mut a.does {
                id(&mut c.name, f, d);
                for arg in &mut c.args {
                    match arg {
                        CallArg::Term(t) => term(t, f, d),
                        CallArg::Solve(t, s) => {
                            term(t, f, d);
                            shift(s, f, d);
                        }
                    }
                }
                shift(&mut c.span, f, d);
            }
            shift(&mut a.span, f, d);
        }
        Item::Scene(s) => {
            id(&mut s.name, f, d);
            if let Some(b) = &mut s.base {
                id(b, f, d);
            }
            for e in &mut s.entries {
                match e {
                    SceneEntry::Robot {
                        props: ps, span, ..
                    }
                    | SceneEntry::Default { props: ps, span } => {
                        props(ps, f, d);
                        shift(span, f, d);
                    }
                    SceneEntry::Camera {
                        name,
                        props: ps,
                        span,
                    } => {
                        id(name, f, d);
                        props(ps, f, d);
                        shift(span, f, d);
                    }
                    SceneEntry::Place {
                        object,
                        props: ps,
                        span,
                    } => {
                        id(object, f, d);
                        props(ps, f, d);
                        shift(span, f, d);
                    }
                }
            }
            shift(&mut s.span, f, d);
        }
        Item::State(s) => {
            id(&mut s.name, f, d);
            extents(&mut s.entries, f, d);
            shift(&mut s.span, f, d);
        }
        Item::Demo(x) => {
            id(&mut x.name, f, d);
            if let Some(s) = &mut x.scene {
                id(s, f, d);
            }
            if let Some(a) = &mut x.action {
                term(a, f, d);
            }
            if let Some(s) = &mut x.state {
                state_ref(s, f, d);
            }
            shift(&mut x.span, f, d);
        }
        Item::Learn(l) => {
            id(&mut l.concept, f, d);
            id(&mut l.demo, f, d);
            for m in &mut l.media {
                id(m, f, d);
            }
            settings(&mut l.settings, f, d);
            for m in &mut l.media_settings {
                id(&mut m.medium, f, d);
                settings(&mut m.settings, f, d);
                shift(&mut m.span, f, d);
            }
            shift(&mut l.span, f, d);
        }
        Item::Hypothesis(h) => {
            id(&mut h.concept, f, d);
            clause(&mut h.hg, f, d);
            clause(&mut h.hs, f, d);
            examples(&mut h.examples, f, d);
            shift(&mut h.span, f, d);
        }
        Item::Examples(e) => {
            id(&mut e.concept, f, d);
            examples(&mut e.examples, f, d);
            shift(&mut e.span, f, d);
        }
        Item::Problem(p) => {
            id(&mut p.name, f, d);
            if let Some(s) = &mut p.scene {
                id(s, f, d);
            }
            for o in &mut p.objects {
                object_decl(o, f, d);
            }
            for t in &mut p.init {
                term(t, f, d);
            }
            for l in p.goal.iter_mut().chain(p.goal_where.iter_mut()) {
                literal(l, f, d);
            }
            shift(&mut p.span, f, d);
        }
    }
}

#[cfg(test)]
mod tests {
    //! The pieces' parse equals the whole file's on every shipped file,
    //! also after an edit, and a cache reused across edits stays exact.
    use super::*;

    fn shipped() -> Vec<String> {
        let mut v: Vec<String> = faber_stdlib::files()
            .into_iter()
            .map(|(_, s)| s.to_string())
            .collect();
        v.push("sort a;\nobject x: a; % c.\np(X) :- q(X, 'a. b', \"c; d\"), r([1, 2 | T]), 0'. = C.\nq(_, _, _).\nr(_).\n/* x; y. */ tool t { part h: bar(1, 1, 1); }\n".to_string());
        v
    }

    #[test]
    fn pieces_parse_as_the_whole_file_does() {
        let mut cache = ParseCache::new();
        for text in shipped() {
            let whole = syntax::parse(FileId(3), &text);
            assert_eq!(cache.parse(FileId(3), &text), whole);
            let edited = text.replacen(';', "; ", 1);
            assert_eq!(
                cache.parse(FileId(3), &edited),
                syntax::parse(FileId(3), &edited)
            );
            let broken = text.replacen(';', "", 1);
            assert_eq!(
                cache.parse(FileId(3), &broken),
                syntax::parse(FileId(3), &broken)
            );
        }
    }
}
