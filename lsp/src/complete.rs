//! Completion, from the text before the cursor and the best-effort IR:
//! `std::` modules after `use`, sorts after `:` or `<:`, a tool's parts
//! after `attached to`, objects and values of the right sort in an
//! argument position, and otherwise predicates (as snippets with their
//! argument sorts), sorts, objects and keywords.

use crate::world::Snapshot;
use faber_compiler::ast::Item;
use faber_compiler::ir::{self, SortId};
use lsp_types as lsp;

/// The language's keywords.
pub const KEYWORDS: &[&str] = &[
    "module",
    "use",
    "sort",
    "object",
    "structural",
    "spatial",
    "derived",
    "fluent",
    "tool",
    "part",
    "attached",
    "to",
    "at",
    "side",
    "angle",
    "across",
    "from",
    "percent",
    "behaviour",
    "action",
    "pre",
    "add",
    "del",
    "does",
    "not",
    "solve",
    "scene",
    "state",
    "demo",
    "learn",
    "hypothesis",
    "examples",
    "example",
    "problem",
    "init",
    "goal",
    "where",
    "match",
    "tolerance",
    "with",
    "as",
    "in",
];

fn item(label: &str, kind: lsp::CompletionItemKind, detail: Option<String>) -> lsp::CompletionItem {
    lsp::CompletionItem {
        label: label.to_string(),
        kind: Some(kind),
        detail,
        ..Default::default()
    }
}

fn sort_name(d: &ir::Domain, s: SortId) -> String {
    d.sorts
        .get(s.0 as usize)
        .and_then(|s| d.symbols.try_name(s.name))
        .unwrap_or("?")
        .to_string()
}

/// The functor and argument index of the innermost open `(` before the
/// end of `before`, if the cursor is inside one on the same item.
fn argument_position(before: &str) -> Option<(String, usize)> {
    let bytes = before.as_bytes();
    let mut depth = 0i32;
    let mut commas = 0usize;
    let mut i = bytes.len();
    while i > 0 {
        i -= 1;
        match bytes[i] {
            b')' | b']' => depth += 1,
            b'(' | b'[' if depth > 0 => depth -= 1,
            b'[' => return None,
            b'(' => {
                let name: String = before[..i]
                    .chars()
                    .rev()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect::<Vec<_>>()
                    .into_iter()
                    .rev()
                    .collect();
                return (!name.is_empty()).then_some((name, commas));
            }
            b',' if depth == 0 => commas += 1,
            b'.' | b';' | b'{' | b'}' if depth == 0 => return None,
            _ => {}
        }
    }
    None
}

/// The objects and values that fit sort `s`.
fn members(d: &ir::Domain, s: SortId) -> Vec<lsp::CompletionItem> {
    let mut out = vec![];
    for o in &d.objects {
        if d.is_subsort(o.sort, s)
            && let Some(n) = d.symbols.try_name(o.name)
        {
            out.push(item(
                n,
                lsp::CompletionItemKind::CONSTANT,
                Some(sort_name(d, o.sort)),
            ));
        }
    }
    for (i, sort) in d.sorts.iter().enumerate() {
        if d.is_subsort(SortId(i as u32), s) {
            for v in sort.values.iter().flatten() {
                if let Some(n) = d.symbols.try_name(*v) {
                    out.push(item(
                        n,
                        lsp::CompletionItemKind::ENUM_MEMBER,
                        Some(sort_name(d, SortId(i as u32))),
                    ));
                }
            }
        }
    }
    out
}

/// The completions at `offset` of the root.
pub fn complete(snap: &Snapshot, offset: usize) -> Vec<lsp::CompletionItem> {
    let text = snap.text(snap.root());
    let mut offset = offset.min(text.len());
    while !text.is_char_boundary(offset) {
        offset -= 1;
    }
    let before = &text[..offset];
    let line = before.rsplit('\n').next().unwrap_or("");
    let d = &snap.analysis.domain;
    // The word being typed.
    let word: String = line
        .chars()
        .rev()
        .take_while(|c| c.is_alphanumeric() || *c == '_' || *c == ':')
        .collect::<Vec<_>>()
        .into_iter()
        .rev()
        .collect();
    let head = line[..line.len() - word.len()].trim_end();
    if head.trim_start() == "use" {
        return faber_compiler::stdlib::MODULES
            .iter()
            .map(|(n, _)| {
                let mut c = item(
                    &format!("std::{n}"),
                    lsp::CompletionItemKind::MODULE,
                    Some("stdlib module".into()),
                );
                c.insert_text = Some(format!("std::{n};"));
                c
            })
            .collect();
    }
    let sorts = || -> Vec<lsp::CompletionItem> {
        d.sorts
            .iter()
            .filter_map(|s| d.symbols.try_name(s.name))
            .map(|n| item(n, lsp::CompletionItemKind::CLASS, Some("sort".into())))
            .collect()
    };
    if head.ends_with(':') && !head.ends_with("::") || head.ends_with("<:") {
        // `x: sort` in parameters and object declarations; not `pre:` etc.
        let kw = head
            .trim_end_matches(':')
            .trim_end()
            .rsplit(|c: char| !c.is_alphanumeric() && c != '_')
            .next()
            .unwrap_or("");
        if !matches!(
            kw,
            "pre" | "add" | "del" | "does" | "init" | "goal" | "hg" | "hs"
        ) {
            return sorts();
        }
    }
    if head.ends_with("attached to")
        && let Some(Item::Tool(t)) = snap.analysis.item_at(snap.root(), offset)
    {
        return t
            .parts
            .iter()
            .map(|p| {
                item(
                    &p.name.name,
                    lsp::CompletionItemKind::FIELD,
                    Some(format!("part of {}", t.name.name)),
                )
            })
            .collect();
    }
    if let Some((functor, index)) = argument_position(before) {
        let mut sorts_at: Vec<SortId> = vec![];
        for p in &d.predicates {
            if d.symbols.try_name(p.name) == Some(functor.as_str())
                && let Some(s) = p.args.get(index)
            {
                sorts_at.push(*s);
            }
        }
        for a in &d.actions {
            if d.symbols.try_name(a.name) == Some(functor.as_str())
                && let Some(p) = a.params.get(index)
            {
                sorts_at.push(p.sort);
            }
        }
        for b in &d.behaviours {
            if d.symbols.try_name(b.name) == Some(functor.as_str())
                && let Some(s) = b.params.get(index)
            {
                sorts_at.push(*s);
            }
        }
        if let Some(s) = sorts_at.first() {
            let mut out = members(d, *s);
            out.sort_by(|a, b| a.label.cmp(&b.label));
            out.dedup_by(|a, b| a.label == b.label);
            return out;
        }
    }
    let mut out = vec![];
    for p in &d.predicates {
        let Some(name) = d.symbols.try_name(p.name) else {
            continue;
        };
        let kind = match p.kind {
            ir::PredKind::Structural => "structural",
            ir::PredKind::Spatial => "spatial",
            ir::PredKind::Fluent => "fluent",
            ir::PredKind::Derived => "derived",
        };
        let args: Vec<String> = p.args.iter().map(|s| sort_name(d, *s)).collect();
        let mut c = item(
            name,
            lsp::CompletionItemKind::FUNCTION,
            Some(format!("{kind} {name}({})", args.join(", "))),
        );
        if !args.is_empty() {
            let snippet: Vec<String> = args
                .iter()
                .enumerate()
                .map(|(i, s)| format!("${{{}:{s}}}", i + 1))
                .collect();
            c.insert_text = Some(format!("{name}({})", snippet.join(", ")));
            c.insert_text_format = Some(lsp::InsertTextFormat::SNIPPET);
        }
        out.push(c);
    }
    out.extend(sorts());
    for o in &d.objects {
        if let Some(n) = d.symbols.try_name(o.name) {
            out.push(item(
                n,
                lsp::CompletionItemKind::CONSTANT,
                Some(sort_name(d, o.sort)),
            ));
        }
    }
    out.extend(
        KEYWORDS
            .iter()
            .map(|k| item(k, lsp::CompletionItemKind::KEYWORD, None)),
    );
    out
}

#[cfg(test)]
mod tests {
    //! The argument position is found across nested terms.
    use super::argument_position;

    #[test]
    fn argument_positions() {
        assert_eq!(argument_position("p(a, f(b), "), Some(("p".into(), 2)));
        assert_eq!(argument_position("x :- q(X), r("), Some(("r".into(), 0)));
        assert_eq!(argument_position("q(X)."), None);
        assert_eq!(argument_position("q([a, "), None);
    }
}
