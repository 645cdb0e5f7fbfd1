//! Navigation: go to definition, references (across every file of the
//! workspace and into the stdlib), rename (refusing clashes and the
//! read-only stdlib), the outline and workspace symbols.

use crate::world::{Snapshot, Workspace};
use faber_compiler::ast::{self, Item};
use faber_compiler::ide::Key;
use lsp_types as lsp;
use std::collections::{BTreeSet, HashMap};

/// The key of the name at `offset` of the root.
pub fn key_at(snap: &Snapshot, offset: usize) -> Option<(Key, faber_compiler::Span)> {
    let o = snap.analysis.index.at(snap.root(), offset)?;
    Some((o.key.clone(), o.span))
}

/// Where the name at `offset` is defined.
pub fn definition(snap: &Snapshot, offset: usize) -> Option<lsp::Location> {
    let (key, _) = key_at(snap, offset)?;
    snap.location(snap.analysis.index.definition(&key)?)
}

/// Every location of `key` in the snapshots (variables only in the first,
/// where they are local), deduplicated, sorted.
pub fn references(snaps: &[&Snapshot], key: &Key, include_def: bool) -> Vec<lsp::Location> {
    let mut seen: BTreeSet<(String, u32, u32, u32, u32)> = BTreeSet::new();
    let mut out = vec![];
    let local = matches!(key, Key::Var { .. });
    for (i, s) in snaps.iter().enumerate() {
        if local && i > 0 {
            break;
        }
        for o in s.analysis.index.references(key) {
            if o.is_def && !include_def {
                continue;
            }
            let Some(loc) = s.location(o.span) else {
                continue;
            };
            let k = (
                loc.uri.to_string(),
                loc.range.start.line,
                loc.range.start.character,
                loc.range.end.line,
                loc.range.end.character,
            );
            if seen.insert(k) {
                out.push(loc);
            }
        }
    }
    out.sort_by(|a, b| {
        (a.uri.as_str(), a.range.start.line, a.range.start.character).cmp(&(
            b.uri.as_str(),
            b.range.start.line,
            b.range.start.character,
        ))
    });
    out
}

/// Is `name` a valid new name for what `key` names?
fn valid_name(key: &Key, name: &str) -> bool {
    let mut cs = name.chars();
    let Some(first) = cs.next() else {
        return false;
    };
    let rest_ok = name.chars().all(|c| c.is_alphanumeric() || c == '_');
    let old_first = key.name().chars().next().unwrap_or('a');
    rest_ok
        && match key {
            Key::Var { .. } if old_first.is_uppercase() || old_first == '_' => {
                first.is_uppercase() || first == '_'
            }
            _ => first.is_lowercase(),
        }
}

/// The same key with another name.
fn renamed(key: &Key, name: &str) -> Key {
    let n = name.to_string();
    match key {
        Key::Sort(_) => Key::Sort(n),
        Key::Object(_) => Key::Object(n),
        Key::Value(_) => Key::Value(n),
        Key::Pred(_, a) => Key::Pred(n, *a),
        Key::Tool(_) => Key::Tool(n),
        Key::Part(t, _) => Key::Part(t.clone(), n),
        Key::Behaviour(_) => Key::Behaviour(n),
        Key::Action(_) => Key::Action(n),
        Key::Scene(_) => Key::Scene(n),
        Key::State(_) => Key::State(n),
        Key::Demo(_) => Key::Demo(n),
        Key::Problem(_) => Key::Problem(n),
        Key::Var { file, scope, .. } => Key::Var {
            file: *file,
            scope: *scope,
            name: n,
        },
    }
}

/// Renames `key` to `new` in every snapshot; an error message when the
/// rename is refused.
pub fn rename(
    world: &Workspace,
    snaps: &[&Snapshot],
    key: &Key,
    new: &str,
) -> Result<lsp::WorkspaceEdit, String> {
    if !matches!(key, Key::Pred(..) | Key::Sort(_) | Key::Var { .. }) {
        return Err(format!(
            "only predicates, sorts and variables can be renamed, not a {}",
            key.kind()
        ));
    }
    if !valid_name(key, new) {
        return Err(format!("`{new}` is not a valid name for a {}", key.kind()));
    }
    let first = snaps.first().ok_or("nothing to rename")?;
    if first.analysis.index.definition(key).is_none() {
        return Err(format!(
            "`{}` is built in: it cannot be renamed",
            key.name()
        ));
    }
    let clash = renamed(key, new);
    let scope = if matches!(key, Key::Var { .. }) {
        1
    } else {
        snaps.len()
    };
    for s in snaps.iter().take(scope) {
        if s.analysis.index.definition(&clash).is_some()
            || (matches!(key, Key::Pred(..))
                && s.analysis.index.preds.get(new).is_some_and(|v| {
                    v.iter()
                        .any(|(a, _)| matches!(key, Key::Pred(_, b) if b == a))
                }))
            || (matches!(key, Key::Pred(_, a) if faber_compiler::builtins::PREDICATES.contains(&(new, *a))))
            || (matches!(key, Key::Sort(_)) && faber_compiler::check::BUILTIN_SORTS.contains(&new))
        {
            return Err(format!(
                "cannot rename `{}` to `{new}`: a {} named `{new}` exists already",
                key.name(),
                key.kind()
            ));
        }
    }
    let locations = references(snaps, key, true);
    if let Some(l) = locations.iter().find(|l| world.is_stdlib(&l.uri)) {
        return Err(format!(
            "`{}` is used in the read-only stdlib ({}): it cannot be renamed",
            key.name(),
            world.display_of(&l.uri)
        ));
    }
    let mut changes: HashMap<lsp::Url, Vec<lsp::TextEdit>> = HashMap::new();
    for l in locations {
        changes
            .entry(l.uri)
            .or_default()
            .push(lsp::TextEdit::new(l.range, new.to_string()));
    }
    Ok(lsp::WorkspaceEdit {
        changes: Some(changes),
        ..Default::default()
    })
}

/// The symbol kind of a key's name.
pub fn symbol_kind(key: &Key) -> lsp::SymbolKind {
    match key {
        Key::Sort(_) => lsp::SymbolKind::CLASS,
        Key::Object(_) => lsp::SymbolKind::CONSTANT,
        Key::Value(_) => lsp::SymbolKind::ENUM_MEMBER,
        Key::Pred(..) => lsp::SymbolKind::FUNCTION,
        Key::Tool(_) => lsp::SymbolKind::STRUCT,
        Key::Part(..) => lsp::SymbolKind::FIELD,
        Key::Behaviour(_) => lsp::SymbolKind::METHOD,
        Key::Action(_) => lsp::SymbolKind::EVENT,
        Key::Scene(_) => lsp::SymbolKind::NAMESPACE,
        Key::State(_) => lsp::SymbolKind::OBJECT,
        Key::Demo(_) => lsp::SymbolKind::PACKAGE,
        Key::Problem(_) => lsp::SymbolKind::MODULE,
        Key::Var { .. } => lsp::SymbolKind::VARIABLE,
    }
}

#[allow(deprecated)]
fn symbol(
    snap: &Snapshot,
    name: String,
    detail: Option<String>,
    kind: lsp::SymbolKind,
    whole: faber_compiler::Span,
    sel: faber_compiler::Span,
    children: Vec<lsp::DocumentSymbol>,
) -> lsp::DocumentSymbol {
    lsp::DocumentSymbol {
        name,
        detail,
        kind,
        tags: None,
        deprecated: None,
        range: snap.range(whole),
        selection_range: snap.range(sel),
        children: (!children.is_empty()).then_some(children),
    }
}

/// The outline of the root file.
pub fn document_symbols(snap: &Snapshot) -> Vec<lsp::DocumentSymbol> {
    let Some(m) = snap.analysis.module(snap.root()) else {
        return vec![];
    };
    let mut out = vec![];
    for item in &m.ast.items {
        let whole = item.span();
        let s = |name: &ast::Ident, detail: &str, kind, children| {
            symbol(
                snap,
                name.name.clone(),
                Some(detail.to_string()),
                kind,
                whole,
                name.span,
                children,
            )
        };
        let sym = match item {
            Item::Module(n) => s(n, "module", lsp::SymbolKind::MODULE, vec![]),
            Item::Sort(d) => {
                let kids = d
                    .values
                    .iter()
                    .flatten()
                    .map(|v| {
                        symbol(
                            snap,
                            v.name.clone(),
                            None,
                            lsp::SymbolKind::ENUM_MEMBER,
                            v.span,
                            v.span,
                            vec![],
                        )
                    })
                    .collect();
                let kind = if d.values.is_some() {
                    lsp::SymbolKind::ENUM
                } else {
                    lsp::SymbolKind::CLASS
                };
                s(&d.name, "sort", kind, kids)
            }
            Item::Object(o) => {
                for n in &o.names {
                    out.push(symbol(
                        snap,
                        n.name.clone(),
                        Some(o.sort.name.clone()),
                        lsp::SymbolKind::CONSTANT,
                        whole,
                        n.span,
                        vec![],
                    ));
                }
                continue;
            }
            Item::Pred(p) => {
                let kind = match p.kind {
                    ast::PredKind::Structural => "structural",
                    ast::PredKind::Spatial => "spatial",
                    ast::PredKind::Fluent => "fluent",
                    ast::PredKind::Derived => "derived",
                };
                let detail = format!("{kind}/{}", p.params.len());
                s(&p.name, &detail, lsp::SymbolKind::FUNCTION, vec![])
            }
            Item::Tool(t) => {
                let kids = t
                    .parts
                    .iter()
                    .map(|p| {
                        symbol(
                            snap,
                            p.name.name.clone(),
                            Some("part".into()),
                            lsp::SymbolKind::FIELD,
                            p.span,
                            p.name.span,
                            vec![],
                        )
                    })
                    .collect();
                s(&t.name, "tool", lsp::SymbolKind::STRUCT, kids)
            }
            Item::ToolInstance(t) => s(
                &t.name,
                &format!("tool = {}", t.family.name),
                lsp::SymbolKind::STRUCT,
                vec![],
            ),
            Item::Behaviour(b) => s(&b.name, "behaviour", lsp::SymbolKind::METHOD, vec![]),
            Item::Action(a) => s(&a.name, "action", lsp::SymbolKind::EVENT, vec![]),
            Item::Scene(sc) => s(&sc.name, "scene", lsp::SymbolKind::NAMESPACE, vec![]),
            Item::State(st) => s(&st.name, "state", lsp::SymbolKind::OBJECT, vec![]),
            Item::Demo(d) => s(&d.name, "demo", lsp::SymbolKind::PACKAGE, vec![]),
            Item::Learn(l) => s(&l.concept, "learn", lsp::SymbolKind::KEY, vec![]),
            Item::Hypothesis(h) => s(&h.concept, "hypothesis", lsp::SymbolKind::INTERFACE, vec![]),
            Item::Examples(e) => s(&e.concept, "examples", lsp::SymbolKind::ARRAY, vec![]),
            Item::Problem(p) => s(&p.name, "problem", lsp::SymbolKind::MODULE, vec![]),
            Item::Use(_) | Item::Clause(_) => continue,
        };
        out.push(sym);
    }
    out
}

/// Every definition in the snapshots whose name contains `query`
/// (case-insensitive), variables left out.
#[allow(deprecated)]
pub fn workspace_symbols(snaps: &[&Snapshot], query: &str) -> Vec<lsp::SymbolInformation> {
    let q = query.to_lowercase();
    let mut seen = BTreeSet::new();
    let mut out = vec![];
    for s in snaps {
        let mut defs: Vec<(&Key, &faber_compiler::Span)> = s.analysis.index.defs.iter().collect();
        defs.sort_by_key(|(k, sp)| (sp.file, sp.start, (*k).clone()));
        for (key, span) in defs {
            if matches!(key, Key::Var { .. }) || !key.name().to_lowercase().contains(&q) {
                continue;
            }
            let Some(loc) = s.location(*span) else {
                continue;
            };
            if !seen.insert((
                loc.uri.to_string(),
                loc.range.start.line,
                loc.range.start.character,
                key.clone(),
            )) {
                continue;
            }
            out.push(lsp::SymbolInformation {
                name: key.name().to_string(),
                kind: symbol_kind(key),
                tags: None,
                deprecated: None,
                location: loc,
                container_name: Some(key.kind().to_string()),
            });
        }
    }
    out
}
