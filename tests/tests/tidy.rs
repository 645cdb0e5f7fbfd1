//! Tidy checks over the whole source tree (every Rust file, found by the
//! one walker, `faber_tests::walk`):
//!
//! - every Rust file opens with `//!` docs, and no placeholder (`todo!`,
//!   `unimplemented!`) or disabled test (the `ignore` and `should_panic`
//!   attributes) is checked in;
//! - the crates' invariants that reading manifests and sources can check
//!   (ARCHITECTURE.md states them): only the CLI depends on `clap` or
//!   `ariadne`; the library crates below it (`ir/`, `compiler/`,
//!   `runtime/*`) use no `std::fs` outside their tests, benches and
//!   examples; they, the driver and the language server's library print
//!   nothing (only the CLI and the `faber-lsp` binary print); the
//!   simulator's dependency tree holds no compiler, planner or pest;
//!   `faber-ir` depends on no parser; no `include_str!` or
//!   `include_bytes!` reaches outside its crate's folder.
//!
//! Manifests are read as text: a dependency is a key of a
//! `[dependencies]`-like table (`[dev-dependencies]`,
//! `[target.….dependencies]`, `[dependencies.NAME]`), the root's
//! `[workspace.dependencies]` pins excepted.

use faber_tests::walk::{display, files_with_extension, rust_files, workspace_root};
use std::path::{Component, Path, PathBuf};

/// Every Rust file, with a floor so that a broken walk cannot pass.
fn workspace_files() -> Vec<PathBuf> {
    let files = rust_files();
    assert!(
        files.len() > 50,
        "found only {} Rust files under {}",
        files.len(),
        workspace_root().display()
    );
    files
}

fn read(p: &Path) -> String {
    std::fs::read_to_string(p).unwrap_or_else(|e| panic!("{}: {e}", p.display()))
}

#[test]
fn every_rust_file_has_module_docs() {
    let missing: Vec<String> = workspace_files()
        .into_iter()
        .filter(|p| !read(p).trim_start().starts_with("//!"))
        .map(|p| display(&p))
        .collect();
    assert!(
        missing.is_empty(),
        "files without `//!` module docs:\n{}",
        missing.join("\n")
    );
}

#[test]
fn no_placeholders_or_disabled_tests() {
    // Spelled in pieces so that this file does not match itself.
    let banned = [
        concat!("todo", "!("),
        concat!("unimplemented", "!("),
        // the ignore attribute with or without a reason
        concat!("#[", "ignore"),
        concat!("#[", "should_panic"),
    ];
    let mut found = vec![];
    for p in workspace_files() {
        for (i, line) in read(&p).lines().enumerate() {
            if let Some(b) = banned.iter().find(|b| line.contains(**b)) {
                found.push(format!("{}:{}: {b}", display(&p), i + 1));
            }
        }
    }
    assert!(
        found.is_empty(),
        "placeholders or disabled tests:\n{}",
        found.join("\n")
    );
}

/// Every crate manifest of the workspace (the root's and the fuzz crate's
/// included), with its crate folder.
fn manifests() -> Vec<(PathBuf, String)> {
    let found: Vec<(PathBuf, String)> = files_with_extension(&workspace_root(), "toml")
        .into_iter()
        .filter(|p| p.file_name().is_some_and(|n| n == "Cargo.toml"))
        .filter_map(|p| Some((p.parent()?.to_path_buf(), read(&p))))
        .collect();
    assert!(found.len() >= 9, "found only {} manifests", found.len());
    found
}

/// The dependencies a manifest declares, of every kind.
fn dependencies(manifest: &str) -> Vec<String> {
    let mut out = vec![];
    let mut in_deps = false;
    for line in manifest.lines().map(str::trim) {
        if let Some(header) = line.strip_prefix('[') {
            let table = header.trim_end_matches(']').trim();
            // `[dependencies.NAME]` names one dependency in its header.
            let (table, named) = match table.split_once("dependencies.") {
                Some((kind, name)) => (format!("{kind}dependencies"), Some(name)),
                None => (table.to_string(), None),
            };
            let is_deps = table.ends_with("dependencies") && !table.starts_with("workspace");
            in_deps = is_deps && named.is_none();
            out.extend(named.filter(|_| is_deps).map(str::to_string));
        } else if in_deps && !line.is_empty() && !line.starts_with('#') {
            let key = line.split(['=', '.']).next().unwrap_or_default();
            out.push(key.trim().trim_matches('"').to_string());
        }
    }
    out
}

#[test]
fn manifests_are_read_for_every_kind_of_dependency() {
    let text = "[package]\nname = \"x\"\n[dependencies]\nclap.workspace = true\n\"pest\" = \"2\"\n\
                [dev-dependencies]\n# a comment\ninsta = \"1\"\n[target.'cfg(unix)'.dependencies]\nlibc = \"0.2\"\n\
                [dependencies.ariadne]\nversion = \"0.6\"\n[workspace.dependencies]\nserde = \"1\"\n";
    assert_eq!(
        dependencies(text),
        ["clap", "pest", "insta", "libc", "ariadne"]
    );
}

#[test]
fn only_the_cli_depends_on_clap_or_ariadne() {
    let cli = workspace_root().join("cli");
    let wrong: Vec<String> = manifests()
        .into_iter()
        .filter(|(dir, _)| *dir != cli)
        .flat_map(|(dir, text)| {
            dependencies(&text)
                .into_iter()
                .filter(|d| d == "clap" || d == "ariadne")
                .map(move |d| format!("{} depends on {d}", display(&dir.join("Cargo.toml"))))
        })
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

#[test]
fn only_the_simulator_depends_on_the_physics() {
    let sim = workspace_root().join("runtime/sim");
    let physics = ["rapier3d", "rapier3d-urdf", "parry3d", "faber-sim"];
    let wrong: Vec<String> = manifests()
        .into_iter()
        .filter(|(dir, _)| *dir != sim)
        // The CLI, the benches and the simulator's own tests run it;
        // nothing below them may.
        .filter(|(dir, _)| {
            !dir.ends_with("cli") && !dir.ends_with("bench") && !dir.ends_with("sim-tests")
        })
        .flat_map(|(dir, text)| {
            dependencies(&text)
                .into_iter()
                .filter(|d| physics.contains(&d.as_str()))
                .map(move |d| format!("{} depends on {d}", display(&dir.join("Cargo.toml"))))
        })
        .collect();
    assert!(wrong.is_empty(), "{}", wrong.join("\n"));
}

/// The normal (not dev or build) dependencies of a manifest: its
/// `[dependencies]` table only.
fn normal_dependencies(manifest: &str) -> Vec<String> {
    let mut out = vec![];
    let mut in_deps = false;
    for line in manifest.lines().map(str::trim) {
        if let Some(header) = line.strip_prefix('[') {
            in_deps = header.trim_end_matches(']').trim() == "dependencies";
        } else if in_deps && !line.is_empty() && !line.starts_with('#') {
            let key = line.split(['=', '.']).next().unwrap_or_default();
            out.push(key.trim().trim_matches('"').to_string());
        }
    }
    out
}

/// Every package `krate` links, through the workspace's crates (a
/// workspace crate's own dependencies are followed; others are leaves).
fn linked(krate: &str) -> std::collections::BTreeSet<String> {
    let root = workspace_root();
    let members: Vec<(String, String)> = manifests()
        .into_iter()
        .filter_map(|(_, text)| {
            let name = text
                .lines()
                .find_map(|l| l.trim().strip_prefix("name = "))?
                .trim_matches('"')
                .to_string();
            Some((name, text))
        })
        .collect();
    let mut seen = std::collections::BTreeSet::new();
    let mut todo = vec![krate.to_string()];
    while let Some(k) = todo.pop() {
        if !seen.insert(k.clone()) {
            continue;
        }
        if let Some((_, text)) = members.iter().find(|(n, _)| *n == k) {
            todo.extend(normal_dependencies(text));
        }
    }
    assert!(
        members.iter().any(|(n, _)| n == krate),
        "{krate} is not a crate of {}",
        display(&root)
    );
    seen
}

#[test]
fn the_simulator_links_neither_the_compiler_nor_a_parser() {
    let sim = linked("faber-sim");
    // What it must link, so that a broken walk cannot pass.
    for needed in ["faber-ir", "faber-world", "faber-solve", "rapier3d"] {
        assert!(sim.contains(needed), "faber-sim links {sim:?}");
    }
    let wrong: Vec<&String> = sim
        .iter()
        .filter(|d| {
            d.starts_with("pest")
                || ["faber-compiler", "faber-plan", "faber-logic", "faber-learn"]
                    .contains(&d.as_str())
        })
        .collect();
    assert!(wrong.is_empty(), "faber-sim links {wrong:?}");
    let world = linked("faber-world");
    assert!(
        !world.contains("faber-plan") && !world.contains("faber-compiler"),
        "faber-world links {world:?}"
    );
}

#[test]
fn faber_ir_depends_on_no_parser() {
    let text = read(&workspace_root().join("ir/Cargo.toml"));
    let deps = dependencies(&text);
    assert!(
        deps.contains(&"serde".to_string()),
        "ir/Cargo.toml read as {deps:?}"
    );
    let parsers: Vec<&String> = deps
        .iter()
        .filter(|d| d.starts_with("pest") || *d == "faber-compiler")
        .collect();
    assert!(parsers.is_empty(), "faber-ir depends on {parsers:?}");
}

/// The library folders of the crates below the CLI, which do no file IO.
fn pure_crate_sources() -> Vec<PathBuf> {
    let root = workspace_root();
    let mut dirs = vec![root.join("ir/src"), root.join("compiler/src")];
    let runtime = std::fs::read_dir(root.join("runtime")).expect("runtime/ exists");
    let mut crates: Vec<PathBuf> = runtime
        .filter_map(|e| e.ok().map(|e| e.path().join("src")))
        .filter(|d| d.is_dir())
        .collect();
    crates.sort();
    dirs.extend(crates);
    dirs
}

/// The Rust files of `dirs` but their `tests.rs` files, with a floor so
/// that a folder moved away cannot make a scan of them pass.
fn library_files(dirs: &[PathBuf]) -> Vec<PathBuf> {
    assert!(dirs.len() >= 4, "found only {dirs:?}");
    let files: Vec<PathBuf> = dirs
        .iter()
        .flat_map(|d| files_with_extension(d, "rs"))
        .filter(|p| p.file_name().is_none_or(|n| n != "tests.rs"))
        .collect();
    assert!(files.len() > 30, "found only {} library files", files.len());
    files
}

#[test]
fn the_library_crates_use_no_file_system_outside_tests() {
    let mut found = vec![];
    for p in library_files(&pure_crate_sources()) {
        let text = read(&p);
        let code = without_tests(&text);
        for (i, line) in code.lines().enumerate() {
            if line.contains("std::fs") && !line.trim_start().starts_with("//") {
                found.push(format!("{}:{}: {}", display(&p), i + 1, line.trim()));
            }
        }
    }
    assert!(
        found.is_empty(),
        "file IO in a library crate (only the CLI does IO):\n{}",
        found.join("\n")
    );
}

/// Lines of a library crate's sources (tests left out) that use a print
/// macro: `print!`, `println!`, `eprint!`, `eprintln!` (not `format!` or
/// `write!`).
fn print_macros(text: &str) -> Vec<(usize, String)> {
    let code = without_tests(text);
    code.lines()
        .enumerate()
        .filter(|(_, l)| !l.trim_start().starts_with("//"))
        .filter(|(_, l)| {
            ["print!(", "println!(", "eprint!(", "eprintln!("]
                .iter()
                .any(|m| l.contains(m))
        })
        .map(|(i, l)| (i + 1, l.trim().to_string()))
        .collect()
}

/// `text` with every `#[cfg(test)]` item blanked out (its lines kept, as
/// empty lines, so that line numbers still point into the file): the
/// item's braces are matched, so code after a test module is still read.
fn without_tests(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut rest = text;
    while let Some(at) = rest.find("#[cfg(test)]") {
        out.push_str(&rest[..at]);
        let item = &rest[at..];
        // The item ends at its first `;` before any `{`, or at the brace
        // that closes its first `{`.
        let mut depth = 0usize;
        let mut end = item.len();
        for (i, c) in item.char_indices() {
            match c {
                ';' if depth == 0 => {
                    end = i + 1;
                    break;
                }
                '{' => depth += 1,
                '}' => {
                    depth = depth.saturating_sub(1);
                    if depth == 0 {
                        end = i + 1;
                        break;
                    }
                }
                _ => {}
            }
        }
        out.extend(item[..end].chars().filter(|c| *c == '\n'));
        rest = &item[end..];
    }
    out.push_str(rest);
    out
}

#[test]
fn code_after_a_test_module_is_still_read() {
    let text = "fn a() {}\n#[cfg(test)]\nmod tests {\n    fn t() { println!(\"ok\"); }\n}\nfn b() { println!(\"late\"); }\n";
    let code = without_tests(text);
    assert_eq!(code.lines().count(), text.lines().count());
    assert!(!code.contains("\"ok\""), "{code}");
    assert_eq!(
        print_macros(text),
        [(6, "fn b() { println!(\"late\"); }".to_string())]
    );
    let one_line = "#[cfg(test)]\nmod tests;\nfn c() { eprintln!(\"x\"); }\n";
    assert_eq!(print_macros(one_line).len(), 1);
}

#[test]
fn print_macros_are_found_and_format_is_not_one() {
    let found = print_macros("let a = format!(\"x\");\nprintln!(\"y\");\n// eprintln!(\"z\")\n");
    assert_eq!(found, [(2, "println!(\"y\");".to_string())]);
}

#[test]
fn only_the_cli_prints() {
    let mut dirs = pure_crate_sources();
    dirs.push(workspace_root().join("driver/src"));
    // The language server's library; its binary (`src/bin`) is a front end
    // like the CLI and may print.
    dirs.push(workspace_root().join("lsp/src"));
    let mut found = vec![];
    let bin = workspace_root().join("lsp/src/bin");
    for p in library_files(&dirs)
        .into_iter()
        .filter(|p| !p.starts_with(&bin))
    {
        for (line, text) in print_macros(&read(&p)) {
            found.push(format!("{}:{line}: {text}", display(&p)));
        }
    }
    assert!(
        found.is_empty(),
        "printing outside the CLI (libraries return values; cli/ prints):\n{}",
        found.join("\n")
    );
}

/// The folder of the crate a file belongs to: the nearest one above it
/// with a `Cargo.toml`.
fn crate_dir(file: &Path) -> PathBuf {
    let mut dir = file.parent();
    while let Some(d) = dir {
        if d.join("Cargo.toml").is_file() {
            return d.to_path_buf();
        }
        dir = d.parent();
    }
    workspace_root()
}

/// `.` and `..` removed lexically.
fn normalise(p: &Path) -> PathBuf {
    let mut out = PathBuf::new();
    for c in p.components() {
        match c {
            Component::CurDir => {}
            Component::ParentDir => {
                out.pop();
            }
            c => out.push(c),
        }
    }
    out
}

/// The files a source includes with `include_str!`/`include_bytes!`: the
/// first string literal of each call, relative to the file (or to the
/// crate folder, after `env!("CARGO_MANIFEST_DIR")`).
fn includes(file: &Path, text: &str) -> Vec<PathBuf> {
    let mut out = vec![];
    for call in text
        .split(concat!("include_", "str!("))
        .skip(1)
        .chain(text.split(concat!("include_", "bytes!(")).skip(1))
    {
        let arg = call.split(");").next().unwrap_or_default();
        let (base, rest) = match arg.split_once("CARGO_MANIFEST_DIR\")") {
            Some((_, rest)) => (crate_dir(file), rest),
            None => (
                file.parent().map(Path::to_path_buf).unwrap_or_default(),
                arg,
            ),
        };
        if let Some(lit) = rest.split('"').nth(1) {
            out.push(normalise(&base.join(lit.trim_start_matches('/'))));
        }
    }
    out
}

#[test]
fn no_include_reaches_outside_its_crate() {
    let mut found = vec![];
    let mut seen = 0;
    for p in workspace_files() {
        let text = read(&p);
        let home = crate_dir(&p);
        for inc in includes(&p, &text) {
            seen += 1;
            if !inc.starts_with(&home) {
                found.push(format!("{} includes {}", display(&p), display(&inc)));
            }
        }
    }
    assert!(seen >= 4, "found only {seen} includes: is the scan broken?");
    assert!(found.is_empty(), "{}", found.join("\n"));
}

#[test]
fn includes_are_resolved_against_the_file_or_the_crate() {
    let root = workspace_root();
    let file = root.join("stdlib/src/lib.rs");
    let text = concat!(
        "include_",
        "str!(\"../a.fab\"); include_",
        "bytes!(concat!(env!(\"CARGO_MANIFEST_DIR\"), \"/../b\"));"
    );
    assert_eq!(
        includes(&file, text),
        [root.join("stdlib/a.fab"), root.join("b")]
    );
}
