//! Semantic tokens: every resolved name of the root file, so that sorts,
//! values, objects, variables and the kinds of predicate (structural,
//! spatial, derived, fluent) are coloured apart. Each predicate kind gets
//! its own standard token type (so any theme tells them apart) and a
//! modifier of its own name (for themes that style by modifier).

use crate::world::Snapshot;
use faber_compiler::ast::PredKind;
use faber_compiler::ide::Key;
use lsp_types as lsp;

/// The token types, in legend order.
pub const TYPES: &[&str] = &[
    "type",       // 0 sort
    "enumMember", // 1 value
    "variable",   // 2 object
    "parameter",  // 3 variable or parameter
    "function",   // 4 structural predicate
    "method",     // 5 spatial predicate
    "macro",      // 6 derived predicate
    "property",   // 7 fluent predicate
    "class",      // 8 tool
    "struct",     // 9 part
    "event",      // 10 behaviour, action
    "namespace",  // 11 scene, state, demo, problem
];

/// The token modifiers, in legend order.
pub const MODIFIERS: &[&str] = &[
    "declaration",
    "structural",
    "spatial",
    "derived",
    "fluent",
    "defaultLibrary",
];

/// The legend the server announces.
pub fn legend() -> lsp::SemanticTokensLegend {
    lsp::SemanticTokensLegend {
        token_types: TYPES
            .iter()
            .map(|t| lsp::SemanticTokenType::new(t))
            .collect(),
        token_modifiers: MODIFIERS
            .iter()
            .map(|m| lsp::SemanticTokenModifier::new(m))
            .collect(),
    }
}

fn token_type(snap: &Snapshot, key: &Key) -> Option<(u32, u32)> {
    Some(match key {
        Key::Sort(_) => (0, 0),
        Key::Value(_) => (1, 0),
        Key::Object(_) => (2, 0),
        Key::Var { .. } => (3, 0),
        Key::Pred(name, arity) => {
            let kind = snap
                .analysis
                .index
                .preds
                .get(name)
                .and_then(|v| v.iter().find(|(a, _)| a == arity))
                .map(|(_, k)| k.unwrap_or(PredKind::Derived))?;
            match kind {
                PredKind::Structural => (4, 1 << 1),
                PredKind::Spatial => (5, 1 << 2),
                PredKind::Derived => (6, 1 << 3),
                PredKind::Fluent => (7, 1 << 4),
            }
        }
        Key::Tool(_) => (8, 0),
        Key::Part(..) => (9, 0),
        Key::Behaviour(_) | Key::Action(_) => (10, 0),
        Key::Scene(_) | Key::State(_) | Key::Demo(_) | Key::Problem(_) => (11, 0),
    })
}

/// The tokens of the root file, encoded as the protocol wants.
pub fn tokens(snap: &Snapshot) -> Vec<lsp::SemanticToken> {
    let root = snap.root();
    let mut occ: Vec<_> = snap
        .analysis
        .index
        .occurrences
        .iter()
        .filter(|o| o.span.file == root && o.span.end > o.span.start)
        .collect();
    occ.sort_by_key(|o| (o.span.start, o.span.end));
    occ.dedup_by_key(|o| o.span.start);
    let mut out = vec![];
    let (mut line, mut col) = (0u32, 0u32);
    for o in occ {
        let Some((ty, mut mods)) = token_type(snap, &o.key) else {
            continue;
        };
        if o.is_def {
            mods |= 1;
        }
        if let Some(def) = snap.analysis.index.definition(&o.key)
            && snap
                .analysis
                .sources
                .get(def.file)
                .name
                .starts_with("std::")
        {
            mods |= 1 << 5;
        }
        let start = snap.position(root, o.span.start as usize);
        let end = snap.position(root, o.span.end as usize);
        if end.line != start.line {
            continue;
        }
        let delta_line = start.line - line;
        let delta_start = if delta_line == 0 {
            start.character - col
        } else {
            start.character
        };
        out.push(lsp::SemanticToken {
            delta_line,
            delta_start,
            length: end.character - start.character,
            token_type: ty,
            token_modifiers_bitset: mods,
        });
        line = start.line;
        col = start.character;
    }
    out
}
