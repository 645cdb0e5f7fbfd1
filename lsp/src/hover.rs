//! Hover: what a name is (a predicate's kind, argument sorts and doc
//! comment, a spatial predicate's constraints; a sort's members and
//! supersorts; a tool's parts and derived facts), and the explanation of
//! any diagnostic at the cursor.

use crate::world::Snapshot;
use faber_compiler::ast::{self, Item};
use faber_compiler::ide::{self, Key};
use faber_compiler::ir::{self, SortId};
use faber_compiler::{print, unlower};

/// The markdown shown for the cursor at `offset` of the root, if any.
pub fn hover(snap: &Snapshot, offset: usize) -> Option<(String, Option<faber_compiler::Span>)> {
    let root = snap.root();
    let mut parts = vec![];
    let occ = snap.analysis.index.at(root, offset);
    if let Some(o) = occ
        && let Some(text) = describe(snap, &o.key)
    {
        parts.push(text);
    }
    for d in &snap.analysis.diagnostics {
        let r = d.primary.range();
        if d.primary.file == root
            && r.start <= offset
            && offset <= r.end
            && let Some(c) = crate::stdlib::explain(d.code)
        {
            parts.push(format!(
                "**{}**: {}\n\n{}",
                c.code,
                c.title,
                c.explanation.trim_end()
            ));
        }
    }
    if parts.is_empty() {
        return None;
    }
    Some((parts.join("\n\n---\n\n"), occ.map(|o| o.span)))
}

fn code(text: &str) -> String {
    format!("```faber\n{text}\n```")
}

fn sort_name(d: &ir::Domain, s: SortId) -> String {
    d.sorts
        .get(s.0 as usize)
        .and_then(|s| d.symbols.try_name(s.name))
        .unwrap_or("?")
        .to_string()
}

/// The doc comment of the item defining `key`.
fn doc(snap: &Snapshot, key: &Key) -> Option<String> {
    let item = snap.analysis.defining_item(key)?;
    let m = snap.analysis.module(item.span().file)?;
    ide::doc_comment(&m.ast, snap.text(m.file), item.span())
}

fn with_doc(snap: &Snapshot, key: &Key, mut text: String) -> String {
    if let Some(d) = doc(snap, key) {
        text.push_str("\n\n");
        text.push_str(&d);
    }
    if let Some(span) = snap.analysis.index.definition(key) {
        let name = &snap.analysis.sources.get(span.file).name;
        if name.starts_with("std::") {
            text.push_str(&format!("\n\n*defined in `{name}`*"));
        }
    }
    text
}

/// The description of what `key` names.
pub fn describe(snap: &Snapshot, key: &Key) -> Option<String> {
    let d = &snap.analysis.domain;
    let item = snap.analysis.defining_item(key);
    Some(match key {
        Key::Pred(name, arity) => {
            let p = d.predicate(name, *arity).map(|id| d.pred(id));
            let head = match p {
                Some(p) => {
                    let kind = match p.kind {
                        ir::PredKind::Structural => "structural",
                        ir::PredKind::Spatial => "spatial",
                        ir::PredKind::Fluent => "fluent",
                        ir::PredKind::Derived => "derived",
                    };
                    let args: Vec<String> = p
                        .args
                        .iter()
                        .zip(&p.arg_names)
                        .map(|(s, n)| match n.and_then(|n| d.symbols.try_name(n)) {
                            Some(n) => format!("{n}: {}", sort_name(d, *s)),
                            None => sort_name(d, *s),
                        })
                        .collect();
                    if args.is_empty() {
                        format!("{kind} {name}")
                    } else {
                        format!("{kind} {name}({})", args.join(", "))
                    }
                }
                None if faber_compiler::builtins::PREDICATES.contains(&(name.as_str(), *arity)) => {
                    format!("built-in {name}/{arity}")
                }
                None => format!("derived {name}/{arity} (defined by its clauses)"),
            };
            let mut text = code(&head);
            if let Some(Item::Pred(pd)) = item
                && pd.kind == ast::PredKind::Spatial
            {
                text.push_str("\n\n");
                text.push_str(&code(&print::item(&Item::Pred(pd.clone()))));
            }
            with_doc(snap, key, text)
        }
        Key::Sort(name) => {
            let mut text = code(&match item {
                Some(i @ Item::Sort(_)) => print::item(i),
                _ => format!("sort {name}"),
            });
            if let Some(id) = d.sort_named(name) {
                let ups: Vec<String> = (0..d.sorts.len())
                    .map(|i| SortId(i as u32))
                    .filter(|s| *s != id && d.is_subsort(id, *s))
                    .map(|s| format!("`{}`", sort_name(d, s)))
                    .collect();
                if !ups.is_empty() {
                    text.push_str(&format!("\n\nsupersorts: {}", ups.join(", ")));
                }
                let downs: Vec<String> = (0..d.sorts.len())
                    .map(|i| SortId(i as u32))
                    .filter(|s| *s != id && d.is_subsort(*s, id))
                    .map(|s| format!("`{}`", sort_name(d, s)))
                    .collect();
                if !downs.is_empty() {
                    text.push_str(&format!("\n\nsubsorts: {}", downs.join(", ")));
                }
                let mut members: Vec<String> = d.sorts[id.0 as usize]
                    .values
                    .iter()
                    .flatten()
                    .filter_map(|v| d.symbols.try_name(*v))
                    .map(|v| format!("`{v}`"))
                    .collect();
                members.extend(
                    d.objects
                        .iter()
                        .filter(|o| d.is_subsort(o.sort, id))
                        .filter_map(|o| d.symbols.try_name(o.name))
                        .map(|o| format!("`{o}`")),
                );
                if !members.is_empty() {
                    let n = members.len();
                    members.truncate(30);
                    let more = if n > 30 {
                        format!(" and {} more", n - 30)
                    } else {
                        String::new()
                    };
                    text.push_str(&format!("\n\nmembers: {}{more}", members.join(", ")));
                }
            }
            with_doc(snap, key, text)
        }
        Key::Object(name) => {
            let o = d.object(name);
            let sort = o.map_or("?".to_string(), |o| sort_name(d, o.sort));
            let mut text = code(&format!("object {name}: {sort}"));
            for t in &d.tools {
                for p in &t.parts {
                    if d.symbols.try_name(p.object) == Some(name) {
                        text.push_str(&format!(
                            "\n\npart `{}` of tool `{}`: bar({}, {}, {})",
                            d.name(p.name),
                            d.name(t.name),
                            p.bar.length,
                            p.bar.width,
                            p.bar.height
                        ));
                    }
                }
            }
            with_doc(snap, key, text)
        }
        Key::Value(name) => {
            let sorts: Vec<String> = d
                .sorts
                .iter()
                .filter(|s| {
                    s.values
                        .iter()
                        .flatten()
                        .any(|v| d.symbols.try_name(*v) == Some(name))
                })
                .filter_map(|s| d.symbols.try_name(s.name))
                .map(|s| format!("`{s}`"))
                .collect();
            format!(
                "{}\n\na value of {}",
                code(name),
                if sorts.is_empty() {
                    "an enumerated sort".to_string()
                } else {
                    sorts.join(" and ")
                }
            )
        }
        Key::Tool(name) => {
            let mut text = code(&match item {
                Some(i @ Item::ToolInstance(_)) => print::item(i),
                Some(Item::Tool(t)) => {
                    let params: Vec<String> = t
                        .params
                        .iter()
                        .map(|p| {
                            let n = p.name.as_ref().map_or("_", |n| n.name.as_str());
                            format!("{n}: {}", p.sort.name)
                        })
                        .collect();
                    if params.is_empty() {
                        format!("tool {name}")
                    } else {
                        format!("tool {name}({})", params.join(", "))
                    }
                }
                _ => format!("tool {name}"),
            });
            if let Some(t) = d
                .tools
                .iter()
                .find(|t| d.symbols.try_name(t.name) == Some(name))
            {
                let parts: Vec<String> = t
                    .parts
                    .iter()
                    .map(|p| {
                        format!(
                            "- `{}` (`{}`): bar({}, {}, {})",
                            d.name(p.name),
                            d.name(p.object),
                            p.bar.length,
                            p.bar.width,
                            p.bar.height
                        )
                    })
                    .collect();
                text.push_str(&format!("\n\nparts:\n{}", parts.join("\n")));
                let facts: Vec<String> = t
                    .facts
                    .iter()
                    .map(|f| print::term(&unlower::term(f, &d.symbols, unlower::VarNames::Letters)))
                    .collect();
                if !facts.is_empty() {
                    text.push_str(&format!("\n\nderived facts:\n{}", code(&facts.join("\n"))));
                }
            } else if let Some(Item::Tool(t)) = item {
                let parts: Vec<String> = t
                    .parts
                    .iter()
                    .map(|p| format!("- `{}`", p.name.name))
                    .collect();
                text.push_str(&format!("\n\nparts:\n{}", parts.join("\n")));
            }
            with_doc(snap, key, text)
        }
        Key::Part(tool, part) => {
            let mut text = code(&format!("part {part} of {tool}"));
            if let Some(Item::Tool(t)) = item
                && let Some(p) = t.parts.iter().find(|p| &p.name.name == part)
            {
                let s = p.span.range();
                if let Some(src) = snap.text(p.span.file).get(s) {
                    text = code(src.trim());
                }
                text.push_str(&format!("\n\na part of tool `{tool}`"));
            }
            text
        }
        Key::Var { name, .. } => {
            let mut text = code(name);
            if let Some(span) = snap.analysis.index.definition(key)
                && let Some(after) = snap.text(span.file).get(span.end as usize..)
                && let Some(rest) = after.strip_prefix(':')
            {
                let sort: String = rest
                    .trim_start()
                    .chars()
                    .take_while(|c| c.is_alphanumeric() || *c == '_')
                    .collect();
                if !sort.is_empty() {
                    text = code(&format!("{name}: {sort}"));
                }
            }
            text.push_str("\n\na variable (or parameter)");
            text
        }
        Key::Behaviour(_)
        | Key::Action(_)
        | Key::Scene(_)
        | Key::State(_)
        | Key::Demo(_)
        | Key::Problem(_) => {
            let first = item.map(|i| {
                let printed = print::item(i);
                let head: Vec<&str> = printed.lines().take(12).collect();
                head.join("\n")
            });
            let text = code(&first.unwrap_or_else(|| format!("{} {}", key.kind(), key.name())));
            with_doc(snap, key, text)
        }
    })
}
