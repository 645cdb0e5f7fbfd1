//! Helpers the CLI's end-to-end tests share: running the built `faber`
//! from the workspace root, reading its output as text or JSON, and a
//! fresh temporary folder. Each test binary uses a part of them.
#![allow(dead_code)]

use faber_tests::workspace_root;
use serde_json::Value;
use std::path::PathBuf;
use std::process::{Command, Output};

/// Runs `faber args…` in the workspace root and waits for it.
pub fn faber(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_faber"))
        .args(args)
        .current_dir(workspace_root())
        .output()
        .expect("faber runs")
}

/// Output bytes as text.
pub fn text(b: &[u8]) -> String {
    String::from_utf8_lossy(b).into_owned()
}

/// Standard output as one JSON value (the failure shows both streams).
pub fn json(o: &Output) -> Value {
    serde_json::from_slice(&o.stdout)
        .unwrap_or_else(|e| panic!("{e}: {}\n{}", text(&o.stdout), text(&o.stderr)))
}

/// A fresh temporary folder for one test.
pub fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("faber-cli-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp folder");
    dir
}
