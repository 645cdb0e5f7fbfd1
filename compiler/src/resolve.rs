//! Module resolution: from a root file, load every module it `use`s.
//!
//! `use std::NAME;` loads an embedded stdlib module; `use "path.fab";`
//! asks the caller's [`Loader`] for a file relative to the file that names
//! it. Each module is loaded once, however often it is used (so cycles are
//! harmless), and modules come back in dependency order: a module after
//! everything it uses.
//!
//! Names: the vocabulary of every module (sorts, objects, predicates, tools,
//! behaviours, actions, clauses) is one namespace, since a term's atoms
//! cannot be qualified; the checker reports names defined twice. World items
//! (scenes, states, demos, problems, learning tasks, hypotheses) belong to
//! their module: see [`namespace`] for how a `use` imports them.

mod namespace;

use crate::ast::{Item, Module, UseTarget};
use crate::diag::Diagnostic;
use crate::span::{FileId, SourceMap};
use crate::{stdlib, syntax};
use std::path::{Component, Path, PathBuf};

/// Reads files for the resolver. The CLI implements it on the file system;
/// tests implement it on maps of strings.
pub trait Loader {
    /// Loads `path` as named in a `use` of the file displayed as `from`.
    /// Returns the file's display name (a normalised path, so that the same
    /// file named two ways is loaded once) and its text, or an error message.
    fn load(&mut self, from: &str, path: &str) -> Result<(String, String), String>;
}

/// A loader that finds nothing: for sources with no file `use`s.
pub struct NoFiles;

impl Loader for NoFiles {
    fn load(&mut self, _from: &str, path: &str) -> Result<(String, String), String> {
        Err(format!("cannot load `{path}`: no file system here"))
    }
}

/// One loaded module.
#[derive(Debug, Clone)]
pub struct LoadedModule {
    /// Its file.
    pub file: FileId,
    /// Its syntax tree.
    pub ast: Module,
    /// True for `std::…` modules.
    pub is_std: bool,
    /// The modules its `use` items load: the item's index and the module's file.
    pub uses: Vec<(usize, FileId)>,
}

/// The root module and everything it uses, dependencies first (the root last).
#[derive(Debug, Clone, Default)]
pub struct Program {
    /// The modules.
    pub modules: Vec<LoadedModule>,
}

impl Program {
    /// The root module (the last one).
    pub fn root(&self) -> Option<&LoadedModule> {
        self.modules.last()
    }
}

/// Parses `root` and loads the modules it uses, collecting syntax and
/// loading errors in `diags`.
pub fn resolve(
    sources: &mut SourceMap,
    root: FileId,
    loader: &mut dyn Loader,
    diags: &mut Vec<Diagnostic>,
) -> Program {
    resolve_with(sources, root, loader, diags, &mut syntax::parse)
}

/// A parser of one file's text, as [`syntax::parse`] is.
pub type Parser<'a> = dyn FnMut(FileId, &str) -> (Module, Vec<Diagnostic>) + 'a;

/// [`resolve`] with the files parsed by `parse` (which must return what
/// [`syntax::parse`] returns): for a language server that reuses the
/// items of unchanged parts of a file (`crate::ide`).
pub fn resolve_with(
    sources: &mut SourceMap,
    root: FileId,
    loader: &mut dyn Loader,
    diags: &mut Vec<Diagnostic>,
    parse: &mut Parser<'_>,
) -> Program {
    let mut program = Program::default();
    let mut seen: Vec<FileId> = Vec::new();
    let mut cx = (loader, parse);
    visit(
        sources,
        root,
        false,
        &mut cx,
        diags,
        &mut program,
        &mut seen,
    );
    namespace::scope(&mut program, sources, diags);
    program
}

fn visit(
    sources: &mut SourceMap,
    file: FileId,
    is_std: bool,
    cx: &mut (&mut dyn Loader, &mut Parser<'_>),
    diags: &mut Vec<Diagnostic>,
    program: &mut Program,
    seen: &mut Vec<FileId>,
) {
    if seen.contains(&file) {
        return;
    }
    seen.push(file);
    let (ast, mut ds) = (cx.1)(file, &sources.get(file).text);
    diags.append(&mut ds);
    let from = sources.get(file).name.clone();
    let mut uses = vec![];
    for (index, item) in ast.items.iter().enumerate() {
        let Item::Use(u) = item else { continue };
        let dep = match &u.target {
            UseTarget::Std(path) => {
                let names: Vec<&str> = path.iter().map(|i| i.name.as_str()).collect();
                if names.first() != Some(&"std") || names.len() != 2 {
                    diags.push(
                        Diagnostic::error(
                            "E0101",
                            u.span,
                            format!("unknown module `{}`", names.join("::")),
                        )
                        .with_help(std_help()),
                    );
                    continue;
                }
                let name = names[1];
                let display = stdlib::display_name(name);
                match (sources.find(&display), stdlib::source(name)) {
                    (Some(id), _) => Some((id, true)),
                    (None, Some(text)) => Some((sources.add(display, text), true)),
                    (None, None) => {
                        diags.push(
                            Diagnostic::error(
                                "E0101",
                                path[1].span,
                                format!("there is no stdlib module `std::{name}`"),
                            )
                            .with_help(std_help()),
                        );
                        None
                    }
                }
            }
            UseTarget::File(path) => match cx.0.load(&from, path) {
                Ok((display, text)) => match sources.find(&display) {
                    Some(id) => Some((id, false)),
                    None => Some((sources.add(display, text), false)),
                },
                Err(msg) => {
                    diags.push(
                        Diagnostic::error("E0102", u.span, format!("cannot load `{path}`"))
                            .with_primary_label(msg)
                            .with_help("paths in `use` are relative to the file that names them"),
                    );
                    None
                }
            },
        };
        if let Some((id, std)) = dep {
            uses.push((index, id));
            visit(sources, id, std, cx, diags, program, seen);
        }
    }
    program.modules.push(LoadedModule {
        file,
        ast,
        is_std,
        uses,
    });
}

fn std_help() -> String {
    let names: Vec<String> = stdlib::MODULES
        .iter()
        .map(|(n, _)| format!("`std::{n}`"))
        .collect();
    format!("the stdlib has {}", names.join(", "))
}

/// Removes `.` and resolvable `..` components of a path, lexically: pure,
/// for loaders that name the same file the same way however it was reached.
pub fn normalise_path(p: &Path) -> PathBuf {
    let mut out: Vec<Component> = vec![];
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir if matches!(out.last(), Some(Component::Normal(_))) => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out.iter().collect()
}
