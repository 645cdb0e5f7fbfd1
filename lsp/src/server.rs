//! The main loop: the handshake, documents in, diagnostics out (coalesced
//! and debounced), requests answered from analyses of the latest text,
//! every handler run under `catch_unwind` so that a panic becomes an
//! error response and a log line, never the end of the server.

use crate::transport::BAD_MESSAGE;
use crate::world::{Doc, Snapshot, Workspace};
use crate::{Options, complete, diagnostics, format, hover, nav, semantic};
use crossbeam_channel::RecvTimeoutError;
use lsp_server::{Connection, ErrorCode, Message, Notification, Request, Response};
use lsp_types as lsp;
use serde_json::Value;
use std::collections::{HashMap, HashSet};
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::rc::Rc;
use std::time::{Duration, Instant};

/// The longest the server holds diagnostics back while messages keep
/// coming.
const MAX_HOLD: Duration = Duration::from_millis(300);

/// The server's state.
pub struct Server<'a> {
    conn: Connection,
    log: &'a mut dyn FnMut(&str),
    world: Workspace,
    snapshots: HashMap<lsp::Url, Rc<Snapshot>>,
    /// Each open document's parses, for reparsing only what changed.
    parses: HashMap<lsp::Url, faber_compiler::ide::ParseCache>,
    /// Old snapshots go to this thread to be dropped off the latency path.
    dropper: Option<std::sync::mpsc::Sender<Snapshot>>,
    /// Documents whose snapshot is out of date.
    stale: HashSet<lsp::Url>,
    /// Documents whose diagnostics are to be published, since when.
    pending: HashMap<lsp::Url, Instant>,
    debounce: Duration,
    shutdown: bool,
    test_hooks: bool,
}

/// What the loop does after a message.
enum Next {
    Go,
    Exit,
}

/// The capabilities the server announces.
pub fn capabilities() -> lsp::ServerCapabilities {
    lsp::ServerCapabilities {
        position_encoding: Some(lsp::PositionEncodingKind::UTF16),
        text_document_sync: Some(lsp::TextDocumentSyncCapability::Options(
            lsp::TextDocumentSyncOptions {
                open_close: Some(true),
                change: Some(lsp::TextDocumentSyncKind::FULL),
                save: Some(lsp::TextDocumentSyncSaveOptions::Supported(true)),
                ..Default::default()
            },
        )),
        hover_provider: Some(lsp::HoverProviderCapability::Simple(true)),
        definition_provider: Some(lsp::OneOf::Left(true)),
        references_provider: Some(lsp::OneOf::Left(true)),
        completion_provider: Some(lsp::CompletionOptions {
            trigger_characters: Some(vec!["(".into(), ",".into(), ":".into(), " ".into()]),
            ..Default::default()
        }),
        document_formatting_provider: Some(lsp::OneOf::Left(true)),
        document_range_formatting_provider: Some(lsp::OneOf::Left(true)),
        document_symbol_provider: Some(lsp::OneOf::Left(true)),
        workspace_symbol_provider: Some(lsp::OneOf::Left(true)),
        rename_provider: Some(lsp::OneOf::Right(lsp::RenameOptions {
            prepare_provider: Some(true),
            work_done_progress_options: Default::default(),
        })),
        semantic_tokens_provider: Some(
            lsp::SemanticTokensServerCapabilities::SemanticTokensOptions(
                lsp::SemanticTokensOptions {
                    legend: semantic::legend(),
                    full: Some(lsp::SemanticTokensFullOptions::Bool(true)),
                    range: None,
                    work_done_progress_options: Default::default(),
                },
            ),
        ),
        ..Default::default()
    }
}

fn panic_text(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<String>()
        .cloned()
        .or_else(|| payload.downcast_ref::<&str>().map(|s| s.to_string()))
        .unwrap_or_else(|| "a panic".to_string())
}

impl<'a> Server<'a> {
    /// A server on a connection that has not been initialised yet.
    pub fn new(
        conn: Connection,
        world: Workspace,
        options: &Options,
        log: &'a mut dyn FnMut(&str),
    ) -> Server<'a> {
        Server {
            conn,
            log,
            world,
            snapshots: HashMap::new(),
            parses: HashMap::new(),
            dropper: {
                let (tx, rx) = std::sync::mpsc::channel::<Snapshot>();
                std::thread::spawn(move || rx.into_iter().for_each(drop));
                Some(tx)
            },
            stale: HashSet::new(),
            pending: HashMap::new(),
            debounce: options.debounce,
            shutdown: false,
            test_hooks: options.test_hooks,
        }
    }

    fn send(&self, m: impl Into<Message>) {
        // The writer ends only when the client has gone; then so do we.
        let _ = self.conn.sender.send(m.into());
    }

    /// The handshake, then the loop until `exit` or the end of the input.
    pub fn run(mut self) -> Result<(), String> {
        let (id, params) = self
            .conn
            .initialize_start()
            .map_err(|e| format!("initialisation failed: {e}"))?;
        if let Ok(p) = serde_json::from_value::<lsp::InitializeParams>(params) {
            let mut folders = vec![];
            for f in p.workspace_folders.iter().flatten() {
                if let Ok(path) = f.uri.to_file_path() {
                    folders.push(path);
                }
            }
            #[allow(deprecated)]
            if folders.is_empty()
                && let Some(path) = p.root_uri.and_then(|u| u.to_file_path().ok())
            {
                folders.push(path);
            }
            self.world.folders = folders;
        }
        let result = lsp::InitializeResult {
            capabilities: capabilities(),
            server_info: Some(lsp::ServerInfo {
                name: "faber".to_string(),
                version: Some(env!("CARGO_PKG_VERSION").to_string()),
            }),
        };
        self.send(Response::new_ok(id, result));
        (self.log)(&format!(
            "faber lsp: stdlib at {}",
            self.world.stdlib.dir.display()
        ));
        self.main_loop();
        Ok(())
    }

    fn main_loop(&mut self) {
        loop {
            let msg = if self.pending.is_empty() {
                match self.conn.receiver.recv() {
                    Ok(m) => m,
                    Err(_) => return,
                }
            } else {
                let oldest = self
                    .pending
                    .values()
                    .min()
                    .copied()
                    .unwrap_or_else(Instant::now);
                let wait = if oldest.elapsed() >= MAX_HOLD {
                    Duration::ZERO
                } else {
                    self.debounce
                };
                match self.conn.receiver.recv_timeout(wait) {
                    Ok(m) => m,
                    Err(RecvTimeoutError::Timeout) => {
                        self.publish_pending();
                        continue;
                    }
                    Err(RecvTimeoutError::Disconnected) => return,
                }
            };
            if let Next::Exit = self.handle(msg) {
                return;
            }
            if self
                .pending
                .values()
                .min()
                .is_some_and(|t| t.elapsed() >= MAX_HOLD)
            {
                self.publish_pending();
            }
        }
    }

    fn handle(&mut self, msg: Message) -> Next {
        match msg {
            Message::Request(req) => {
                let id = req.id.clone();
                let method = req.method.clone();
                let outcome = catch_unwind(AssertUnwindSafe(|| self.request(req)));
                let resp = match outcome {
                    Ok(Ok(v)) => Response::new_ok(id, v),
                    Ok(Err((code, msg))) => Response::new_err(id, code as i32, msg),
                    Err(p) => {
                        let text = panic_text(&*p);
                        (self.log)(&format!("faber lsp: panic in `{method}`: {text}"));
                        // Whatever it was working on may be half-made.
                        self.snapshots.clear();
                        Response::new_err(
                            id,
                            ErrorCode::InternalError as i32,
                            format!("internal error in `{method}`: {text}"),
                        )
                    }
                };
                self.send(resp);
                Next::Go
            }
            Message::Notification(n) => {
                if n.method == "exit" {
                    return Next::Exit;
                }
                let method = n.method.clone();
                if let Err(p) = catch_unwind(AssertUnwindSafe(|| self.notification(n))) {
                    (self.log)(&format!(
                        "faber lsp: panic in `{method}`: {}",
                        panic_text(&*p)
                    ));
                    self.snapshots.clear();
                }
                Next::Go
            }
            Message::Response(_) => Next::Go,
        }
    }

    fn changed(&mut self, uri: &lsp::Url) {
        let now = Instant::now();
        self.stale.insert(uri.clone());
        self.pending.entry(uri.clone()).or_insert(now);
        // Open documents that load this one are out of date too.
        let users: Vec<lsp::Url> = self
            .snapshots
            .iter()
            .filter(|(u, s)| *u != uri && s.uris.iter().any(|x| x.as_ref() == Some(uri)))
            .map(|(u, _)| u.clone())
            .collect();
        for u in users {
            self.stale.insert(u.clone());
            self.pending.entry(u).or_insert(now);
        }
    }

    fn everything_changed(&mut self) {
        let now = Instant::now();
        for u in self.world.docs.keys() {
            self.stale.insert(u.clone());
            self.pending.entry(u.clone()).or_insert(now);
        }
        self.snapshots.clear();
    }

    fn notification(&mut self, n: Notification) {
        match n.method.as_str() {
            "textDocument/didOpen" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidOpenTextDocumentParams>(n.params) {
                    let uri = p.text_document.uri;
                    self.world.docs.insert(
                        uri.clone(),
                        Doc {
                            text: p.text_document.text,
                            version: p.text_document.version,
                        },
                    );
                    self.changed(&uri);
                }
            }
            "textDocument/didChange" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidChangeTextDocumentParams>(n.params)
                {
                    let uri = p.text_document.uri;
                    // Full sync: the last change holds the whole text.
                    if let Some(c) = p.content_changes.into_iter().last() {
                        let doc = self.world.docs.entry(uri.clone()).or_insert(Doc {
                            text: String::new(),
                            version: 0,
                        });
                        match c.range {
                            None => doc.text = c.text,
                            Some(r) => {
                                let edit = lsp::TextEdit::new(r, c.text);
                                doc.text = format::apply(&doc.text, &[edit]);
                            }
                        }
                        doc.version = p.text_document.version;
                        self.changed(&uri);
                    }
                }
            }
            "textDocument/didClose" => {
                if let Ok(p) = serde_json::from_value::<lsp::DidCloseTextDocumentParams>(n.params) {
                    let uri = p.text_document.uri;
                    self.world.docs.remove(&uri);
                    self.snapshots.remove(&uri);
                    self.parses.remove(&uri);
                    self.stale.remove(&uri);
                    self.pending.remove(&uri);
                    self.publish(&uri, vec![], None);
                    // Documents that use it now read it from disk.
                    self.everything_changed();
                }
            }
            "textDocument/didSave" | "workspace/didChangeWatchedFiles" => self.everything_changed(),
            BAD_MESSAGE => {
                let why = n.params.as_str().unwrap_or("unreadable").to_string();
                (self.log)(&format!("faber lsp: skipped a message: {why}"));
            }
            _ => {}
        }
    }

    /// The up-to-date snapshot of a document (or of a file not open).
    fn snapshot(&mut self, uri: &lsp::Url) -> Option<Rc<Snapshot>> {
        if !self.stale.contains(uri)
            && let Some(s) = self.snapshots.get(uri)
        {
            return Some(s.clone());
        }
        let open = self.world.docs.contains_key(uri);
        let snap = if open {
            let cache = self.parses.entry(uri.clone()).or_default();
            self.world.analyse(uri, cache)?
        } else {
            self.world
                .analyse(uri, &mut faber_compiler::ide::ParseCache::new())?
        };
        let snap = Rc::new(snap);
        self.stale.remove(uri);
        if open && let Some(old) = self.snapshots.insert(uri.clone(), snap.clone()) {
            self.retire(old);
        }
        Some(snap)
    }

    /// Drops an old snapshot on the dropper thread (if nothing else holds it).
    fn retire(&self, old: Rc<Snapshot>) {
        if let (Ok(s), Some(tx)) = (Rc::try_unwrap(old), &self.dropper) {
            let _ = tx.send(s);
        }
    }

    fn publish(&self, uri: &lsp::Url, diags: Vec<lsp::Diagnostic>, version: Option<i32>) {
        let params = lsp::PublishDiagnosticsParams {
            uri: uri.clone(),
            diagnostics: diags,
            version,
        };
        self.send(Notification::new(
            "textDocument/publishDiagnostics".to_string(),
            params,
        ));
    }

    fn publish_pending(&mut self) {
        let mut uris: Vec<lsp::Url> = self.pending.drain().map(|(u, _)| u).collect();
        uris.sort();
        for uri in uris {
            if self.world.is_stdlib(&uri) || !self.world.docs.contains_key(&uri) {
                continue;
            }
            let outcome = catch_unwind(AssertUnwindSafe(|| self.snapshot(&uri)));
            match outcome {
                Ok(Some(snap)) => {
                    let diags = diagnostics::of_root(&snap, &self.world.stdlib);
                    let version = self.world.docs.get(&uri).map(|d| d.version);
                    self.publish(&uri, diags, version);
                }
                Ok(None) => {}
                Err(p) => {
                    (self.log)(&format!(
                        "faber lsp: panic while checking {uri}: {}",
                        panic_text(&*p)
                    ));
                    self.snapshots.clear();
                }
            }
        }
    }

    /// Snapshots of every file of the workspace, the first being `uri`'s.
    fn workspace(&mut self, uri: &lsp::Url) -> Vec<Rc<Snapshot>> {
        let mut out = vec![];
        if let Some(s) = self.snapshot(uri) {
            out.push(s);
        }
        for f in self.world.workspace_files() {
            if &f == uri {
                continue;
            }
            if let Some(s) = self.snapshot(&f) {
                out.push(s);
            }
        }
        out
    }

    fn request(&mut self, req: Request) -> Result<Value, (ErrorCode, String)> {
        let bad = |e: serde_json::Error| (ErrorCode::InvalidParams, e.to_string());
        let to_json = |v: &dyn erased::Ser| v.json();
        match req.method.as_str() {
            "shutdown" => {
                self.shutdown = true;
                Ok(Value::Null)
            }
            "faber/panic" if self.test_hooks => panic!("a panic asked for by the test hook"),
            "textDocument/hover" => {
                let p: lsp::HoverParams = serde_json::from_value(req.params).map_err(bad)?;
                let pos = p.text_document_position_params;
                let Some(snap) = self.snapshot(&pos.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let offset = snap.offset(snap.root(), pos.position);
                Ok(match hover::hover(&snap, offset) {
                    Some((text, span)) => to_json(&lsp::Hover {
                        contents: lsp::HoverContents::Markup(lsp::MarkupContent {
                            kind: lsp::MarkupKind::Markdown,
                            value: text,
                        }),
                        range: span.map(|s| snap.range(s)),
                    }),
                    None => Value::Null,
                })
            }
            "textDocument/definition" => {
                let p: lsp::GotoDefinitionParams =
                    serde_json::from_value(req.params).map_err(bad)?;
                let pos = p.text_document_position_params;
                let Some(snap) = self.snapshot(&pos.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let offset = snap.offset(snap.root(), pos.position);
                Ok(match nav::definition(&snap, offset) {
                    Some(l) => to_json(&lsp::GotoDefinitionResponse::Scalar(l)),
                    None => Value::Null,
                })
            }
            "textDocument/references" => {
                let p: lsp::ReferenceParams = serde_json::from_value(req.params).map_err(bad)?;
                let pos = p.text_document_position;
                let Some(snap) = self.snapshot(&pos.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let offset = snap.offset(snap.root(), pos.position);
                let Some((key, _)) = nav::key_at(&snap, offset) else {
                    return Ok(Value::Null);
                };
                let snaps = self.workspace(&pos.text_document.uri);
                let refs: Vec<&Snapshot> = snaps.iter().map(|s| &**s).collect();
                Ok(to_json(&nav::references(
                    &refs,
                    &key,
                    p.context.include_declaration,
                )))
            }
            "textDocument/prepareRename" => {
                let p: lsp::TextDocumentPositionParams =
                    serde_json::from_value(req.params).map_err(bad)?;
                let Some(snap) = self.snapshot(&p.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let offset = snap.offset(snap.root(), p.position);
                match nav::key_at(&snap, offset) {
                    Some((
                        faber_compiler::ide::Key::Pred(..)
                        | faber_compiler::ide::Key::Sort(_)
                        | faber_compiler::ide::Key::Var { .. },
                        span,
                    )) => Ok(to_json(&lsp::PrepareRenameResponse::Range(
                        snap.range(span),
                    ))),
                    Some((key, _)) => Err((
                        ErrorCode::InvalidRequest,
                        format!("a {} cannot be renamed", key.kind()),
                    )),
                    None => Ok(Value::Null),
                }
            }
            "textDocument/rename" => {
                let p: lsp::RenameParams = serde_json::from_value(req.params).map_err(bad)?;
                let pos = p.text_document_position;
                let Some(snap) = self.snapshot(&pos.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let offset = snap.offset(snap.root(), pos.position);
                let Some((key, _)) = nav::key_at(&snap, offset) else {
                    return Err((
                        ErrorCode::InvalidRequest,
                        "no name to rename here".to_string(),
                    ));
                };
                let snaps = self.workspace(&pos.text_document.uri);
                let refs: Vec<&Snapshot> = snaps.iter().map(|s| &**s).collect();
                nav::rename(&self.world, &refs, &key, &p.new_name)
                    .map(|e| to_json(&e))
                    .map_err(|m| (ErrorCode::InvalidRequest, m))
            }
            "textDocument/completion" => {
                let p: lsp::CompletionParams = serde_json::from_value(req.params).map_err(bad)?;
                let pos = p.text_document_position;
                let Some(snap) = self.snapshot(&pos.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let offset = snap.offset(snap.root(), pos.position);
                Ok(to_json(&lsp::CompletionResponse::Array(
                    complete::complete(&snap, offset),
                )))
            }
            "textDocument/formatting" => {
                let p: lsp::DocumentFormattingParams =
                    serde_json::from_value(req.params).map_err(bad)?;
                if self.world.is_stdlib(&p.text_document.uri) {
                    return Ok(to_json(&Vec::<lsp::TextEdit>::new()));
                }
                let Some(text) = self.world.text_of(&p.text_document.uri) else {
                    return Ok(Value::Null);
                };
                Ok(to_json(&format::edits(&text, None)))
            }
            "textDocument/rangeFormatting" => {
                let p: lsp::DocumentRangeFormattingParams =
                    serde_json::from_value(req.params).map_err(bad)?;
                if self.world.is_stdlib(&p.text_document.uri) {
                    return Ok(to_json(&Vec::<lsp::TextEdit>::new()));
                }
                let Some(text) = self.world.text_of(&p.text_document.uri) else {
                    return Ok(Value::Null);
                };
                let lines = (p.range.start.line, p.range.end.line);
                Ok(to_json(&format::edits(&text, Some(lines))))
            }
            "textDocument/documentSymbol" => {
                let p: lsp::DocumentSymbolParams =
                    serde_json::from_value(req.params).map_err(bad)?;
                let Some(snap) = self.snapshot(&p.text_document.uri) else {
                    return Ok(Value::Null);
                };
                Ok(to_json(&lsp::DocumentSymbolResponse::Nested(
                    nav::document_symbols(&snap),
                )))
            }
            "workspace/symbol" => {
                let p: lsp::WorkspaceSymbolParams =
                    serde_json::from_value(req.params).map_err(bad)?;
                let files = self.world.workspace_files();
                let mut snaps = vec![];
                for f in files {
                    if let Some(s) = self.snapshot(&f) {
                        snaps.push(s);
                    }
                }
                let refs: Vec<&Snapshot> = snaps.iter().map(|s| &**s).collect();
                Ok(to_json(&nav::workspace_symbols(&refs, &p.query)))
            }
            "textDocument/semanticTokens/full" => {
                let p: lsp::SemanticTokensParams =
                    serde_json::from_value(req.params).map_err(bad)?;
                let Some(snap) = self.snapshot(&p.text_document.uri) else {
                    return Ok(Value::Null);
                };
                Ok(to_json(&lsp::SemanticTokens {
                    result_id: None,
                    data: semantic::tokens(&snap),
                }))
            }
            _ if self.shutdown => Err((
                ErrorCode::InvalidRequest,
                "the server is shutting down".to_string(),
            )),
            m => Err((ErrorCode::MethodNotFound, format!("`{m}` is not supported"))),
        }
    }
}

mod erased {
    //! Serialising any result without naming its type at each call: a
    //! small object-safe wrapper over `serde::Serialize`.
    use serde_json::Value;

    /// Something that serialises to JSON.
    pub trait Ser {
        /// The value as JSON (`null` if it cannot be serialised).
        fn json(&self) -> Value;
    }

    impl<T: serde::Serialize> Ser for T {
        fn json(&self) -> Value {
            serde_json::to_value(self).unwrap_or(Value::Null)
        }
    }
}
