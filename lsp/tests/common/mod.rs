//! A JSON-RPC client for the protocol tests: it spawns the server binary
//! Cargo built for the tests, speaks to it over its real stdio, and keeps
//! the notifications it sends until a test asks for them.

#![allow(dead_code)]

use serde_json::{Value, json};
use std::collections::VecDeque;
use std::io::{BufRead, BufReader, Read, Write};
use std::path::{Path, PathBuf};
use std::process::{Child, ChildStdin, Command, Stdio};
use std::sync::mpsc::{Receiver, RecvTimeoutError, channel};
use std::time::{Duration, Instant};

/// How long a test waits for any one message.
pub const TIMEOUT: Duration = Duration::from_secs(30);

/// A fresh folder under the temporary folder.
pub fn temp_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("faber-lsp-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp folder");
    d
}

/// The repository's root.
pub fn repo() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join("..")
}

/// A copy of `domains/tube_pull` (with the robots folder its scene names)
/// in a fresh folder; returns the folder and the domain file.
pub fn tube_pull_copy(name: &str) -> (PathBuf, PathBuf) {
    let dir = temp_dir(name);
    let dom = dir.join("domains/tube_pull");
    std::fs::create_dir_all(dom.join("variants")).expect("folder");
    for f in ["tube_pull.fab", "variants/near.fab"] {
        std::fs::copy(repo().join("domains/tube_pull").join(f), dom.join(f)).expect("copy");
    }
    let robots = repo().join("domains/robots");
    if robots.is_dir() {
        std::fs::create_dir_all(dir.join("domains/robots")).expect("folder");
        for e in std::fs::read_dir(&robots).expect("robots").flatten() {
            let _ = std::fs::copy(e.path(), dir.join("domains/robots").join(e.file_name()));
        }
    }
    let file = std::fs::canonicalize(dom.join("tube_pull.fab")).expect("exists");
    (std::fs::canonicalize(&dir).expect("exists"), file)
}

/// The `file://` URI of a path.
pub fn uri(p: &Path) -> String {
    lsp_types::Url::from_file_path(p)
        .expect("absolute")
        .to_string()
}

/// A running server.
pub struct Client {
    child: Child,
    stdin: Option<ChildStdin>,
    messages: Receiver<Value>,
    queue: VecDeque<Value>,
    next_id: i64,
    /// The stdlib folder the server was told to use.
    pub stdlib: PathBuf,
}

fn read_frames(out: impl Read, tx: std::sync::mpsc::Sender<Value>) {
    let mut r = BufReader::new(out);
    loop {
        let mut len = None;
        loop {
            let mut line = String::new();
            if r.read_line(&mut line).unwrap_or(0) == 0 {
                return;
            }
            let line = line.trim_end();
            if line.is_empty() {
                break;
            }
            if let Some(v) = line.strip_prefix("Content-Length: ") {
                len = v.parse::<usize>().ok();
            }
        }
        let Some(n) = len else { return };
        let mut body = vec![0; n];
        if r.read_exact(&mut body).is_err() {
            return;
        }
        let v: Value = serde_json::from_slice(&body).expect("the server sends JSON");
        if tx.send(v).is_err() {
            return;
        }
    }
}

impl Client {
    /// Starts the server with `root` as the workspace folder.
    pub fn start(root: &Path) -> Client {
        Client::start_with(root, &[])
    }

    /// Starts the server with extra environment variables.
    pub fn start_with(root: &Path, env: &[(&str, &str)]) -> Client {
        let stdlib = root.join(".stdlib");
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_faber-lsp"));
        cmd.env("FABER_STDLIB_DIR", &stdlib)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::null());
        for (k, v) in env {
            cmd.env(k, v);
        }
        let mut child = cmd.spawn().expect("the server starts");
        let stdout = child.stdout.take().expect("piped");
        let (tx, rx) = channel();
        std::thread::spawn(move || read_frames(stdout, tx));
        let stdin = child.stdin.take();
        let mut c = Client {
            child,
            stdin,
            messages: rx,
            queue: VecDeque::new(),
            next_id: 1,
            stdlib,
        };
        let init = c.request(
            "initialize",
            json!({
                "processId": null,
                "rootUri": uri(root),
                "workspaceFolders": [{"uri": uri(root), "name": "root"}],
                "capabilities": {}
            }),
        );
        assert!(
            init["capabilities"]["hoverProvider"] == json!(true),
            "{init}"
        );
        c.notify("initialized", json!({}));
        c
    }

    /// Sends raw bytes (for the tests of bad input).
    pub fn send_raw(&mut self, bytes: &[u8]) {
        let w = self.stdin.as_mut().expect("open");
        w.write_all(bytes).expect("the server reads");
        w.flush().expect("flush");
    }

    fn send(&mut self, v: &Value) {
        let body = serde_json::to_vec(v).expect("JSON");
        let mut frame = format!("Content-Length: {}\r\n\r\n", body.len()).into_bytes();
        frame.extend(body);
        self.send_raw(&frame);
    }

    /// Sends a notification.
    pub fn notify(&mut self, method: &str, params: Value) {
        self.send(&json!({"jsonrpc": "2.0", "method": method, "params": params}));
    }

    fn recv(&mut self, deadline: Instant) -> Option<Value> {
        let left = deadline.saturating_duration_since(Instant::now());
        match self.messages.recv_timeout(left) {
            Ok(v) => Some(v),
            Err(RecvTimeoutError::Timeout) => None,
            Err(RecvTimeoutError::Disconnected) => panic!("the server closed its output"),
        }
    }

    /// Sends a request and waits for its response: the whole response
    /// object (`result` or `error`).
    pub fn request_raw(&mut self, method: &str, params: Value) -> Value {
        let id = self.next_id;
        self.next_id += 1;
        self.send(&json!({"jsonrpc": "2.0", "id": id, "method": method, "params": params}));
        let deadline = Instant::now() + TIMEOUT;
        loop {
            let v = self
                .recv(deadline)
                .unwrap_or_else(|| panic!("no response to {method}"));
            if v.get("id") == Some(&json!(id)) && v.get("method").is_none() {
                return v;
            }
            self.queue.push_back(v);
        }
    }

    /// Sends a request; its result (panics on an error response).
    pub fn request(&mut self, method: &str, params: Value) -> Value {
        let r = self.request_raw(method, params);
        assert!(r.get("error").is_none(), "{method} failed: {r}");
        r["result"].clone()
    }

    /// Opens a document.
    pub fn open(&mut self, uri: &str, text: &str) {
        self.notify(
            "textDocument/didOpen",
            json!({"textDocument": {"uri": uri, "languageId": "faber", "version": 0, "text": text}}),
        );
    }

    /// Replaces a document's text.
    pub fn change(&mut self, uri: &str, version: i32, text: &str) {
        self.notify(
            "textDocument/didChange",
            json!({"textDocument": {"uri": uri, "version": version}, "contentChanges": [{"text": text}]}),
        );
    }

    /// Waits for the diagnostics of `uri` at `version` (any version when
    /// `None`); returns them.
    pub fn diagnostics(&mut self, uri: &str, version: Option<i32>) -> Vec<Value> {
        let deadline = Instant::now() + TIMEOUT;
        let matches = |v: &Value| {
            v["method"] == "textDocument/publishDiagnostics"
                && v["params"]["uri"] == uri
                && version.is_none_or(|n| v["params"]["version"] == json!(n))
        };
        if let Some(i) = self.queue.iter().position(matches) {
            let v = self.queue.remove(i).expect("there");
            return v["params"]["diagnostics"]
                .as_array()
                .cloned()
                .unwrap_or_default();
        }
        loop {
            let v = self
                .recv(deadline)
                .unwrap_or_else(|| panic!("no diagnostics for {uri} version {version:?}"));
            if matches(&v) {
                return v["params"]["diagnostics"]
                    .as_array()
                    .cloned()
                    .unwrap_or_default();
            }
            self.queue.push_back(v);
        }
    }

    /// Waits for the diagnostics a close publishes (no version), then
    /// forgets every earlier publication for `uri` still queued.
    pub fn closed(&mut self, uri: &str) -> Vec<Value> {
        let deadline = Instant::now() + TIMEOUT;
        let matches = |v: &Value| {
            v["method"] == "textDocument/publishDiagnostics"
                && v["params"]["uri"] == uri
                && v["params"]["version"].is_null()
        };
        let found = match self.queue.iter().position(matches) {
            Some(i) => self.queue.remove(i).expect("there"),
            None => loop {
                let v = self
                    .recv(deadline)
                    .unwrap_or_else(|| panic!("no close diagnostics for {uri}"));
                if matches(&v) {
                    break v;
                }
                self.queue.push_back(v);
            },
        };
        self.queue.retain(|v| {
            !(v["method"] == "textDocument/publishDiagnostics" && v["params"]["uri"] == uri)
        });
        found["params"]["diagnostics"]
            .as_array()
            .cloned()
            .unwrap_or_default()
    }

    /// Shuts the server down and checks that it exits with status 0.
    pub fn shutdown(mut self) {
        let r = self.request("shutdown", Value::Null);
        assert_eq!(r, Value::Null);
        self.notify("exit", Value::Null);
        drop(self.stdin.take());
        let status = self.child.wait().expect("it exits");
        assert!(status.success(), "the server exited with {status}");
    }
}

impl Drop for Client {
    fn drop(&mut self) {
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

/// The 0-based line and UTF-16 column of the first occurrence of `needle`
/// in `text` (after `skip` earlier occurrences), plus `delta` characters.
pub fn pos_of(text: &str, needle: &str, skip: usize, delta: usize) -> Value {
    let mut at = 0;
    let mut found = None;
    for _ in 0..=skip {
        let i = text[at..]
            .find(needle)
            .unwrap_or_else(|| panic!("`{needle}` in the text"))
            + at;
        found = Some(i);
        at = i + 1;
    }
    let i = found.expect("found") + delta;
    let before = &text[..i];
    let line = before.matches('\n').count();
    let col: usize = before
        .rsplit('\n')
        .next()
        .unwrap_or("")
        .encode_utf16()
        .count();
    json!({"line": line, "character": col})
}
