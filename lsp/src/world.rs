//! The server's view of the files: open documents (whose text wins over
//! the disk), the workspace folders, the stdlib's folder, and the
//! analysis of one document as a root ([`Snapshot`]) with the conversions
//! between compiler spans and protocol ranges.

use crate::stdlib::Stdlib;
use faber_compiler::ide::{self, Analysis, LineCol, LineIndex};
use faber_compiler::resolve::{Loader, normalise_path};
use faber_compiler::{FileId, SourceMap, Span};
use lsp_types::{Location, Position, Range, Url};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// An open document.
#[derive(Debug, Clone)]
pub struct Doc {
    /// Its latest text.
    pub text: String,
    /// The client's version of it.
    pub version: i32,
}

/// Documents, folders and the stdlib.
#[derive(Debug)]
pub struct Workspace {
    /// Open documents by URI.
    pub docs: HashMap<Url, Doc>,
    /// The workspace folders (for references, rename and workspace symbols).
    pub folders: Vec<PathBuf>,
    /// The stdlib's read-only copies.
    pub stdlib: Stdlib,
}

/// One document analysed as a root, with its line indexes.
#[derive(Debug)]
pub struct Snapshot {
    /// The compiler's analysis.
    pub analysis: Analysis,
    /// A line index per file of the analysis.
    pub lines: Vec<LineIndex>,
    /// The URI of each file of the analysis, where it has one.
    pub uris: Vec<Option<Url>>,
}

/// The loader of the server: open documents first, then the disk.
struct Overlay<'a> {
    docs: HashMap<String, &'a str>,
}

impl Loader for Overlay<'_> {
    fn load(&mut self, from: &str, path: &str) -> Result<(String, String), String> {
        let full = faber_driver::use_target(from, path);
        let display = full.display().to_string();
        if let Some(text) = self.docs.get(&display) {
            return Ok((display, text.to_string()));
        }
        faber_driver::FsLoader::new()
            .read(&full)
            .map_err(|e| e.to_string())
    }
}

impl Workspace {
    /// A world with no documents.
    pub fn new(stdlib: Stdlib) -> Workspace {
        Workspace {
            docs: HashMap::new(),
            folders: vec![],
            stdlib,
        }
    }

    /// The name the compiler knows a URI by: `std::NAME` for the stdlib's
    /// copies, the path for other files, the URI itself otherwise.
    pub fn display_of(&self, uri: &Url) -> String {
        match uri.to_file_path() {
            Ok(p) => {
                let p = normalise_path(&p);
                self.stdlib
                    .display_of(&p)
                    .unwrap_or_else(|| p.display().to_string())
            }
            Err(()) => uri.to_string(),
        }
    }

    /// The URI of a compiler display name.
    pub fn uri_of(&self, display: &str) -> Option<Url> {
        if let Some(p) = self.stdlib.path_of(display) {
            return Url::from_file_path(p).ok();
        }
        let p = Path::new(display);
        if p.is_absolute() {
            Url::from_file_path(p).ok()
        } else {
            Url::parse(display).ok()
        }
    }

    /// Is the URI one of the stdlib's read-only copies?
    pub fn is_stdlib(&self, uri: &Url) -> bool {
        self.display_of(uri).starts_with("std::")
    }

    /// The text of a URI: the open document's, else the file's on disk.
    pub fn text_of(&self, uri: &Url) -> Option<String> {
        if let Some(d) = self.docs.get(uri) {
            return Some(d.text.clone());
        }
        let display = self.display_of(uri);
        if let Some(name) = display.strip_prefix("std::") {
            return faber_compiler::stdlib::source(name).map(str::to_string);
        }
        let path = uri.to_file_path().ok()?;
        faber_driver::FsLoader::new()
            .read(&path)
            .ok()
            .map(|(_, t)| t)
    }

    /// Analyses the document (or file) at `uri` as a root, reusing the
    /// parses `cache` kept from the last analysis.
    pub fn analyse(&self, uri: &Url, cache: &mut ide::ParseCache) -> Option<Snapshot> {
        let text = self.text_of(uri)?;
        Some(self.analyse_text(uri, text, cache))
    }

    /// Analyses `text` as the document at `uri`.
    pub fn analyse_text(&self, uri: &Url, text: String, cache: &mut ide::ParseCache) -> Snapshot {
        let display = self.display_of(uri);
        let mut sources = SourceMap::new();
        let root = sources.add(display, text);
        let mut overlay = Overlay {
            docs: self
                .docs
                .iter()
                .filter(|(u, _)| *u != uri)
                .map(|(u, d)| (self.display_of(u), d.text.as_str()))
                .collect(),
        };
        let analysis = ide::analyse_cached(sources, root, &mut overlay, cache);
        let lines = analysis
            .sources
            .iter()
            .map(|(_, f)| LineIndex::new(&f.text))
            .collect();
        let uris = analysis
            .sources
            .iter()
            .map(|(id, f)| {
                if id == root {
                    Some(uri.clone())
                } else {
                    self.uri_of(&f.name)
                }
            })
            .collect();
        Snapshot {
            analysis,
            lines,
            uris,
        }
    }

    /// Every `.fab` file of the workspace folders, and every open document.
    pub fn workspace_files(&self) -> Vec<Url> {
        let mut out: Vec<Url> = vec![];
        if let Ok(files) = faber_driver::fab_files(&self.folders) {
            for f in files {
                let f = std::path::absolute(&f).unwrap_or(f);
                if let Ok(u) = Url::from_file_path(normalise_path(&f)) {
                    out.push(u);
                }
            }
        }
        for u in self.docs.keys() {
            if !self.is_stdlib(u) && !out.contains(u) {
                out.push(u.clone());
            }
        }
        out.sort();
        out
    }
}

impl Snapshot {
    /// The root file.
    pub fn root(&self) -> FileId {
        self.analysis.root
    }

    /// A file's text.
    pub fn text(&self, file: FileId) -> &str {
        &self.analysis.sources.get(file).text
    }

    /// The protocol position of a byte offset.
    pub fn position(&self, file: FileId, offset: usize) -> Position {
        let LineCol { line, col } = self.lines[file.0 as usize].position(self.text(file), offset);
        Position::new(line, col)
    }

    /// The protocol range of a span.
    pub fn range(&self, span: Span) -> Range {
        Range::new(
            self.position(span.file, span.start as usize),
            self.position(span.file, span.end as usize),
        )
    }

    /// The byte offset of a protocol position in a file.
    pub fn offset(&self, file: FileId, pos: Position) -> usize {
        self.lines[file.0 as usize].offset(
            self.text(file),
            LineCol {
                line: pos.line,
                col: pos.character,
            },
        )
    }

    /// The URI and range of a span, when its file has a URI.
    pub fn location(&self, span: Span) -> Option<Location> {
        let uri = self.uris.get(span.file.0 as usize)?.clone()?;
        Some(Location::new(uri, self.range(span)))
    }

    /// The file of a URI in this analysis.
    pub fn file_of(&self, uri: &Url) -> Option<FileId> {
        self.uris
            .iter()
            .position(|u| u.as_ref() == Some(uri))
            .map(|i| FileId(i as u32))
    }
}
