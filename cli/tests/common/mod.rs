//! Helpers the CLI's end-to-end tests share: running the built `faber`
//! from the workspace root, reading its output as text or JSON, and a
//! fresh temporary folder, and a domain with two tools perception cannot
//! tell apart. Each test binary uses a part of them.
#![allow(dead_code)]

use faber_tests::workspace_root;
use serde_json::Value;
use std::path::{Path, PathBuf};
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

/// A shipped domain (`domains/NAME/NAME.fab`) copied to
/// `dir/MODULE/MODULE.fab` with the robot beside it, its module renamed and
/// each `(from, to)` of `edits` made (each must be found): the variant's
/// folder.
pub fn variant_domain(dir: &Path, name: &str, module: &str, edits: &[(&str, &str)]) -> PathBuf {
    let root = workspace_root();
    std::fs::create_dir_all(dir.join(module)).expect("dir");
    std::fs::create_dir_all(dir.join("robots")).expect("dir");
    std::fs::copy(
        root.join("domains/robots/baxter_left_arm.urdf"),
        dir.join("robots/baxter_left_arm.urdf"),
    )
    .expect("the robot");
    let mut source = std::fs::read_to_string(root.join(format!("domains/{name}/{name}.fab")))
        .expect("the domain")
        .replace(&format!("module {name};"), &format!("module {module};"));
    for (from, to) in edits {
        assert!(source.contains(from), "{name} has `{from}`");
        source = source.replace(from, to);
    }
    std::fs::write(dir.join(format!("{module}/{module}.fab")), source).expect("written");
    dir.join(module)
}

/// tube_pull with `hook_w5` made a near-twin of `hook_n3` (6.1 cm by 1.2 cm
/// against 6 cm by 1.2 cm), written as `dir/tube_twin/tube_twin.fab` with
/// the robot beside it: perception names the two with a margin below
/// `MIN_MARGIN` in some views and leaves both out of the state. The
/// domain's folder.
pub fn twin_domain(dir: &Path) -> PathBuf {
    variant_domain(
        dir,
        "tube_pull",
        "tube_twin",
        &[(
            "tool hook_w5 = right_hook(0.075, 0.02);",
            "tool hook_w5 = right_hook(0.061, 0.012);",
        )],
    )
}
