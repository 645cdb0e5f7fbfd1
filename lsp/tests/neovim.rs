//! End-to-end test with a real editor client: a headless Neovim whose
//! built-in LSP client, set up as `editors/neovim` documents
//! (`require('faber').setup`), attaches to `faber lsp` on a copy of
//! `domains/tube_pull`. The scenario (`tests/neovim/init.lua`) waits for the
//! first diagnostics, introduces an unknown predicate and a badly laid out
//! line, waits for the diagnostic, hovers over a stdlib predicate, jumps to
//! its definition and formats the file; it writes what Neovim saw as JSON, which
//! this test asserts against `faber check` and `faber fmt` on the same text.
//!
//! The server is the CLI's binary (`faber lsp`), which is another package's:
//! the test builds it with `cargo build --workspace --bin faber` into the
//! target folder it runs from (a no-op after `cargo build --workspace`), or
//! uses `FABER_BIN` when set. Without `nvim` on `PATH` the test fails when
//! `CI=true` and otherwise prints that it was skipped (install Debian's
//! `neovim`, 0.7 or newer).

use faber_tests::workspace_root;
use serde_json::Value;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

/// How long Neovim may take for the whole scenario.
const NVIM_TIMEOUT: Duration = Duration::from_secs(120);

/// The predicate misspelled on the edited line (`handle_of` → this).
const MISSPELLED: &str = "handle_off";

/// Whether `nvim` runs; when it does not, fails under `CI=true` and
/// otherwise writes a skip notice straight to the terminal (libtest does not
/// capture it).
fn nvim_available(test: &str) -> bool {
    let version = Command::new("nvim")
        .arg("--version")
        .stdin(Stdio::null())
        .output();
    if let Ok(o) = &version
        && o.status.success()
    {
        return true;
    }
    let why = "nvim is not installed: install Debian's neovim \
               (apt-get install --no-install-recommends neovim, 0.7 or newer) to run the \
               end-to-end editor test";
    assert!(std::env::var("CI").as_deref() != Ok("true"), "{why}");
    let _ = writeln!(std::io::stderr().lock(), "SKIPPED {test}: {why}");
    false
}

/// The `faber` binary: `FABER_BIN`, else built by cargo into the target
/// folder (and profile) this test runs from.
fn faber_binary() -> PathBuf {
    if let Some(p) = std::env::var_os("FABER_BIN") {
        return PathBuf::from(p);
    }
    // This executable is <target>/<profile>/deps/neovim-<hash>.
    let exe = std::env::current_exe().expect("the test's executable");
    let profile_dir = exe
        .parent()
        .and_then(Path::parent)
        .expect("the test runs from <target>/<profile>/deps");
    let target_dir = profile_dir.parent().expect("<target>");
    let profile = profile_dir
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or("debug");
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let mut build = Command::new(cargo);
    build
        .args(["build", "--quiet", "--workspace", "--bin", "faber"])
        .arg("--target-dir")
        .arg(target_dir)
        .current_dir(workspace_root());
    match profile {
        "debug" => {}
        "release" => {
            build.arg("--release");
        }
        other => {
            build.args(["--profile", other]);
        }
    }
    let status = build.status().expect("cargo runs");
    assert!(
        status.success(),
        "building the faber binary failed: run `cargo build -p faber` (or set FABER_BIN)"
    );
    let bin = profile_dir.join(format!("faber{}", std::env::consts::EXE_SUFFIX));
    assert!(
        bin.is_file(),
        "{} is missing after the build",
        bin.display()
    );
    bin
}

/// Copies `from` (a folder) to `to`, recursively.
fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("create a folder");
    for e in std::fs::read_dir(from).expect("read a folder") {
        let e = e.expect("a folder entry");
        let p = e.path();
        let dest = to.join(e.file_name());
        if p.is_dir() {
            copy_dir(&p, &dest);
        } else {
            std::fs::copy(&p, &dest).expect("copy a file");
        }
    }
}

/// A fresh temporary folder.
fn temp(name: &str) -> PathBuf {
    let dir = std::env::temp_dir().join(format!("faber-lsp-{name}-{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&dir);
    std::fs::create_dir_all(&dir).expect("temp folder");
    dir
}

/// The 0-based number of the first line of `text` that contains `needle`
/// after `from`.
fn line_of(text: &str, needle: &str, from: usize) -> usize {
    text.lines()
        .enumerate()
        .skip(from)
        .find(|(_, l)| l.contains(needle))
        .map(|(i, _)| i)
        .unwrap_or_else(|| panic!("no line contains {needle:?}"))
}

/// Runs Neovim on the scenario; returns what it wrote.
fn run_nvim(repo: &Path, faber: &Path, file: &Path, dir: &Path, edits: &Value) -> Value {
    let out = dir.join("nvim-result.json");
    let init = repo.join("lsp/tests/neovim/init.lua");
    let state = dir.join("xdg");
    let mut child = Command::new("nvim")
        .args(["--headless", "--clean", "-n", "-u"])
        .arg(&init)
        .env("FABER_NVIM_REPO", repo)
        .env("FABER_NVIM_CMD", faber)
        .env("FABER_NVIM_FILE", file)
        .env("FABER_NVIM_OUT", &out)
        .env("FABER_NVIM_EDITS", edits.to_string())
        // The server's read-only stdlib copies, and Neovim's log and state,
        // stay in the temporary folder.
        .env("FABER_STDLIB_DIR", dir.join("stdlib"))
        .env("XDG_CACHE_HOME", state.join("cache"))
        .env("XDG_STATE_HOME", state.join("state"))
        .env("XDG_DATA_HOME", state.join("data"))
        .env("XDG_CONFIG_HOME", state.join("config"))
        .current_dir(dir)
        .stdin(Stdio::null())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("nvim starts");
    let started = Instant::now();
    loop {
        if child.try_wait().expect("wait for nvim").is_some() {
            break;
        }
        if started.elapsed() > NVIM_TIMEOUT {
            let _ = child.kill();
            let _ = child.wait();
            panic!(
                "nvim did not finish within {NVIM_TIMEOUT:?}; partial result: {}",
                std::fs::read_to_string(&out).unwrap_or_default()
            );
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    let output = child.wait_with_output().expect("nvim's output");
    let text = std::fs::read_to_string(&out).unwrap_or_else(|e| {
        panic!(
            "nvim wrote no result ({e}); status {}, stdout {}, stderr {}",
            output.status,
            String::from_utf8_lossy(&output.stdout),
            String::from_utf8_lossy(&output.stderr)
        )
    });
    let v: Value = serde_json::from_str(&text).unwrap_or_else(|e| panic!("{e}: {text}"));
    if let Some(err) = v.get("error") {
        panic!(
            "the Neovim scenario failed after steps {}: {}\nstderr: {}",
            v["steps"],
            err.as_str().unwrap_or_default(),
            String::from_utf8_lossy(&output.stderr)
        );
    }
    v
}

/// `faber check --json FILE`: (code, 0-based line, 0-based column) of each
/// diagnostic in `file` itself.
fn check(faber: &Path, file: &Path) -> Vec<(String, u64, u64)> {
    let o = Command::new(faber)
        .args(["check", "--json"])
        .arg(file)
        .output()
        .expect("faber check runs");
    let v: Value = serde_json::from_slice(&o.stdout).unwrap_or_else(|e| {
        panic!(
            "{e}: {}\n{}",
            String::from_utf8_lossy(&o.stdout),
            String::from_utf8_lossy(&o.stderr)
        )
    });
    let name = file
        .file_name()
        .and_then(|n| n.to_str())
        .unwrap_or_default();
    let mut out: Vec<_> = v["diagnostics"]
        .as_array()
        .expect("the document's diagnostics")
        .iter()
        .filter(|d| {
            d["span"]["file"]
                .as_str()
                .is_some_and(|f| f.ends_with(name))
        })
        .map(|d| {
            (
                d["code"].as_str().unwrap_or_default().to_string(),
                d["span"]["line"].as_u64().unwrap_or(0) - 1,
                d["span"]["column"].as_u64().unwrap_or(0) - 1,
            )
        })
        .collect();
    out.sort();
    out
}

/// `faber fmt -` on a text.
fn fmt(faber: &Path, text: &str) -> String {
    let mut child = Command::new(faber)
        .args(["fmt", "-"])
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("faber fmt runs");
    child
        .stdin
        .take()
        .expect("stdin")
        .write_all(text.as_bytes())
        .expect("write to faber fmt");
    let o = child.wait_with_output().expect("faber fmt finishes");
    assert!(
        o.status.success(),
        "faber fmt -: {}",
        String::from_utf8_lossy(&o.stderr)
    );
    String::from_utf8(o.stdout).expect("UTF-8")
}

#[test]
fn neovim_sees_diagnostics_jumps_into_the_stdlib_and_formats() {
    if !nvim_available("neovim_sees_diagnostics_jumps_into_the_stdlib_and_formats") {
        return;
    }
    let repo = workspace_root();
    let faber = faber_binary();
    let dir = temp("neovim");
    // The domain and the robot model its scene names (`../robots/…`).
    copy_dir(
        &repo.join("domains/tube_pull"),
        &dir.join("domains/tube_pull"),
    );
    copy_dir(&repo.join("domains/robots"), &dir.join("domains/robots"));
    let file = dir.join("domains/tube_pull/tube_pull.fab");
    let original = std::fs::read_to_string(&file).expect("the copy");
    let lines: Vec<&str> = original.lines().collect();

    // The edits: `handle_of` misspelled in position_tool's precondition, a
    // badly laid out object line, and go to definition on `in_gripper` in
    // pull's precondition (a fluent of std::gripper).
    let position_tool = line_of(&original, "action position_tool(", 0);
    let error_line = line_of(&original, "handle_of(h, t)", position_tool);
    let error_text = lines[error_line].replace("handle_of(", &format!("{MISSPELLED}("));
    let error_col = error_text.find(MISSPELLED).expect("the misspelling");
    let layout_line = line_of(&original, "object bench: table;", 0);
    let layout_text = "object   bench :table ;";
    let pull = line_of(&original, "action pull(", 0);
    let definition_line = line_of(&original, "in_gripper(t)", pull);
    let definition_col = lines[definition_line]
        .find("in_gripper")
        .expect("in_gripper")
        + 3;
    let edits = serde_json::json!({
        "error_line": error_line, "error_text": error_text,
        "layout_line": layout_line, "layout_text": layout_text,
        "definition_line": definition_line, "definition_col": definition_col,
    });

    let seen = run_nvim(&repo, &faber, &file, &dir, &edits);
    eprintln!(
        "{}",
        serde_json::to_string_pretty(&seen).unwrap_or_default()
    );

    assert_eq!(seen["filetype"], "faber", "the setup's filetype detection");
    assert_eq!(seen["server_capabilities"]["definition"], true);
    assert_eq!(seen["server_capabilities"]["formatting"], true);

    // The untouched domain has no diagnostics.
    assert_eq!(seen["initial_count"], 0, "{}", seen["initial"]);

    // The edited text's diagnostics, as Neovim holds them, are `faber
    // check`'s on the same text: the unknown predicate at its place.
    let edited = seen["edited_text"].as_str().expect("the edited text");
    let check_file = dir.join("domains/tube_pull/edited_copy.fab");
    std::fs::write(&check_file, edited).expect("write the edited copy");
    let expected = check(&faber, &check_file);
    let mut got: Vec<(String, u64, u64)> = seen["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .map(|d| {
            (
                d["code"].as_str().unwrap_or_default().to_string(),
                d["lnum"].as_u64().unwrap_or(u64::MAX),
                d["col"].as_u64().unwrap_or(u64::MAX),
            )
        })
        .collect();
    got.sort();
    assert!(!got.is_empty());
    assert_eq!(got, expected, "Neovim's diagnostics against faber check's");
    let unknown = seen["diagnostics"]
        .as_array()
        .expect("diagnostics")
        .iter()
        .find(|d| d["lnum"] == error_line && d["col"] == error_col)
        .unwrap_or_else(|| {
            panic!(
                "no diagnostic at {}:{} in {}",
                error_line, error_col, seen["diagnostics"]
            )
        });
    assert_eq!(unknown["code"], "E0302", "unknown predicate: {unknown}");
    assert_eq!(unknown["severity"], 1, "an error: {unknown}");
    assert_eq!(unknown["source"], "faber", "{unknown}");
    assert!(
        unknown["message"]
            .as_str()
            .is_some_and(|m| m.contains(MISSPELLED)),
        "{unknown}"
    );

    // The hover on `in_gripper` shows its declaration and its doc comment
    // (the comment line above it in std::gripper).
    let gripper = std::fs::read_to_string(repo.join("stdlib/gripper.fab")).expect("std::gripper");
    let decl = line_of(&gripper, "fluent in_gripper(", 0);
    let doc = gripper.lines().nth(decl - 1).expect("the doc line");
    let doc = doc
        .strip_prefix("% ")
        .expect("a doc comment above in_gripper");
    let hover = seen["hover"].as_str().expect("a hover");
    assert!(hover.contains("fluent in_gripper(o: object)"), "{hover}");
    assert!(hover.contains(doc), "{hover} lacks {doc:?}");

    // The definition of `in_gripper` is in std::gripper's read-only copy,
    // and Neovim jumped to its line.
    let defs = seen["definitions"].as_array().expect("definitions");
    assert_eq!(defs.len(), 1, "{defs:?}");
    let uri = defs[0]["uri"].as_str().expect("a URI");
    assert!(uri.starts_with("file://"), "{uri}");
    assert!(uri.ends_with("/gripper.fab"), "{uri}");
    let stdlib_dir = dir.join("stdlib");
    let jump = &seen["jump"];
    let jumped = PathBuf::from(jump["file"].as_str().expect("the jumped-to file"));
    assert!(
        jumped.starts_with(&stdlib_dir),
        "{} is not under {}",
        jumped.display(),
        stdlib_dir.display()
    );
    assert_eq!(
        std::fs::read_to_string(&jumped).expect("the stdlib copy"),
        gripper,
        "the copy is std::gripper"
    );
    assert_eq!(jump["line"], decl, "the cursor is on the declaration");
    let target = jump["text"].as_str().expect("the target line");
    assert!(
        target.contains("fluent in_gripper("),
        "Neovim's cursor is on {target:?}"
    );
    assert_eq!(jump["filetype"], "faber");
    assert_eq!(jump["perm"], "r--r--r--", "the stdlib copy is read-only");
    assert_eq!(
        jump["same_client"], true,
        "the stdlib buffer is served by the same server: {jump}"
    );

    // Formatting gives exactly what `faber fmt` writes for the same text.
    let formatted = seen["formatted_text"].as_str().expect("the formatted text");
    assert!(seen["format_edits"].as_u64().is_some_and(|n| n > 0));
    assert_ne!(formatted, edited, "the bad layout was mended");
    assert_eq!(formatted, fmt(&faber, edited));
    assert!(formatted.contains("\nobject bench: table;\n"));
    assert!(formatted.contains(&format!("{MISSPELLED}(h, t)")));

    assert_eq!(
        seen["active_clients"], 1,
        "one server for the domain and the stdlib"
    );
    let _ = std::fs::remove_dir_all(&dir);
}
