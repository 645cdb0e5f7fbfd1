//! What an editor's language server needs of the compiler, on top of
//! [`crate::compile`]: positions in the protocol's units ([`line_index`]),
//! every name with its definition and uses ([`index`]), and a best-effort
//! [`Analysis`] of a file with errors (the syntax trees as far as they
//! parsed, the IR as far as the checker built it, the checker's definition
//! table), with exactly the diagnostics [`crate::compile`] reports.

pub mod incremental;
pub mod index;
pub mod line_index;

pub use incremental::ParseCache;
pub use index::{Index, Key, Occurrence};
pub use line_index::{LineCol, LineIndex};

use crate::ast::{self, Item};
use crate::check;
use crate::diag::{self, Diagnostic};
use crate::ir;
use crate::resolve::{self, Loader, Program};
use crate::span::{FileId, SourceMap, Span};
use std::collections::HashMap;

/// One root file analysed: everything the server answers requests from.
#[derive(Debug, Clone)]
pub struct Analysis {
    /// The root and every file it loaded.
    pub sources: SourceMap,
    /// The root file.
    pub root: FileId,
    /// The resolved modules (dependencies first, the root last).
    pub program: Program,
    /// Every diagnostic, sorted and capped per file, as [`crate::compile`]
    /// reports them.
    pub diagnostics: Vec<Diagnostic>,
    /// The IR, best effort (complete only without errors).
    pub domain: ir::Domain,
    /// The checker's item-level definitions (see [`check::Checked`]).
    pub definitions: HashMap<(&'static str, String), Span>,
    /// Every name's definition and uses.
    pub index: Index,
}

/// Parses, resolves and checks `root` as [`crate::compile`] does, keeping
/// what a language server needs.
pub fn analyse(sources: SourceMap, root: FileId, loader: &mut dyn Loader) -> Analysis {
    analyse_cached(sources, root, loader, &mut ParseCache::new())
}

/// [`analyse`], parsing again only the items that changed since the last
/// analysis with the same `cache` (the result is the same).
pub fn analyse_cached(
    mut sources: SourceMap,
    root: FileId,
    loader: &mut dyn Loader,
    cache: &mut ParseCache,
) -> Analysis {
    let mut diags = Vec::new();
    let program = resolve::resolve_with(&mut sources, root, loader, &mut diags, &mut |f, t| {
        cache.parse(f, t)
    });
    cache.sweep();
    let checked = check::check_keeping(&program);
    diags.extend(checked.diagnostics);
    diag::sort(&mut diags);
    crate::cap_errors(&mut diags);
    let index = index::index(&program, &sources, &checked.domain);
    Analysis {
        sources,
        root,
        program,
        diagnostics: diags,
        domain: checked.domain,
        definitions: checked.definitions,
        index,
    }
}

impl Analysis {
    /// The module of a file, if it was loaded.
    pub fn module(&self, file: FileId) -> Option<&resolve::LoadedModule> {
        self.program.modules.iter().find(|m| m.file == file)
    }

    /// The top-level item of `file` whose span contains `offset`.
    pub fn item_at(&self, file: FileId, offset: usize) -> Option<&Item> {
        let m = self.module(file)?;
        m.ast
            .items
            .iter()
            .find(|i| i.span().range().contains(&offset) || i.span().end as usize == offset)
    }

    /// The item that defines `key`, found by its name's span.
    pub fn defining_item(&self, key: &Key) -> Option<&Item> {
        let span = self.index.definition(key)?;
        let m = self.module(span.file)?;
        m.ast.items.iter().find(|i| {
            let s = i.span();
            s.start <= span.start && span.end <= s.end
        })
    }
}

/// The comment lines right above an item (`% …` lines, with nothing but
/// white space between them and the item), markers stripped: an item's
/// documentation.
pub fn doc_comment(module: &ast::Module, text: &str, item: Span) -> Option<String> {
    let mut lines: Vec<String> = vec![];
    let mut end = item.start as usize;
    for c in module.comments.iter().rev() {
        if c.span.end as usize > end {
            continue;
        }
        let between = text.get(c.span.end as usize..end)?;
        // At most one line break between a comment and what follows it.
        if !between.trim().is_empty() || between.matches('\n').count() > 1 {
            break;
        }
        let body = c.text.trim_end();
        let body = if let Some(b) = body.strip_prefix('%') {
            b.strip_prefix(' ').unwrap_or(b).to_string()
        } else {
            let b = body.trim_start_matches("/*").trim_end_matches("*/");
            b.trim().to_string()
        };
        lines.push(body);
        end = c.span.start as usize;
    }
    if lines.is_empty() {
        return None;
    }
    lines.reverse();
    Some(lines.join("\n"))
}
