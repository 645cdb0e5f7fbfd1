//! Deep and long inputs through the binary (issue 12): generated files at
//! ten times the sizes that used to crash `faber` with a stack overflow.
//! Long flat chains work at any length: a clause body of 200,000 goals, a
//! `1 + 1 + …` of 500,000 terms (in a `.fab` and a `.pl` file) and a
//! spatial sum of 200,000 terms check, format (to a fixed point), compile
//! (to compact JSON that Python's `json` reads, or indented with
//! `--pretty`) and answer queries with the right sum, as does a query goal
//! of 30,000 `+` (a command-line argument is at most 128 KiB). 1,000,000
//! nested brackets are reported as E0009, and `faber check DIR` reports
//! them and goes on to the other files; so is a query goal of 60,000
//! nested brackets. No run may end by a signal.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn faber(args: &[&str], dir: &Path) -> Output {
    let out = Command::new(env!("CARGO_BIN_EXE_faber"))
        .args(args)
        .current_dir(dir)
        .output()
        .expect("run faber");
    assert!(
        out.status.code().is_some(),
        "faber {args:?} was killed by a signal: {}",
        tail(&out.stderr)
    );
    out
}

/// The end of a long output, for messages.
fn tail(bytes: &[u8]) -> String {
    let s = String::from_utf8_lossy(bytes);
    let start = s.len().saturating_sub(600);
    let start = (start..s.len())
        .find(|&i| s.is_char_boundary(i))
        .unwrap_or(s.len());
    s[start..].to_string()
}

/// A fresh folder under the system's temporary one.
fn scratch(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("faber_deep_{name}_{}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("create a scratch folder");
    d
}

fn long_body(n: usize) -> String {
    format!(
        "module long;\n\nderived p(x: object);\nderived q(x: object);\n\nq(X) :- X = X.\np(X) :- {}.\n",
        vec!["q(X)"; n].join(", ")
    )
}

#[test]
fn check_dir_reports_each_deep_file_and_goes_on() {
    let dir = scratch("check");
    std::fs::write(dir.join("a_long.fab"), long_body(200_000)).expect("write");
    let sum = format!(
        "module sum;\n\nderived r(x: number);\n\nr(X) :- X is 1{}.\n",
        " + 1".repeat(500_000)
    );
    std::fs::write(dir.join("b_sum.fab"), sum).expect("write");
    let n = 1_000_000;
    let deep = format!(
        "module deep;\n\nderived r(x: object);\n\nr(X) :- X = {}a{}.\n",
        "(".repeat(n),
        ")".repeat(n)
    );
    std::fs::write(dir.join("c_deep.fab"), deep).expect("write");
    std::fs::write(
        dir.join("d_good.fab"),
        "module good;\n\nderived p;\nderived q;\n\np :- q.\n",
    )
    .expect("write");
    let out = faber(&["check", "--json", "."], &dir);
    assert_eq!(out.status.code(), Some(1), "{}", tail(&out.stderr));
    let doc: serde_json::Value = serde_json::from_slice(&out.stdout).expect("a JSON document");
    let found: Vec<(String, String)> = doc["diagnostics"]
        .as_array()
        .expect("a list")
        .iter()
        .map(|d| {
            (
                d["code"].as_str().unwrap_or("").into(),
                d["span"]["file"].as_str().unwrap_or("").into(),
            )
        })
        .collect();
    let files: Vec<&str> = found
        .iter()
        .map(|(_, f)| f.rsplit('/').next().unwrap_or(f))
        .collect();
    assert!(found.iter().all(|(c, _)| c == "E0009"), "{found:?}");
    // The long sum is a flat chain, which may be of any length; only the
    // nesting is too deep.
    assert_eq!(files, vec!["c_deep.fab"], "{found:?}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_long_body_formats_compiles_and_runs() {
    let dir = scratch("long");
    std::fs::write(dir.join("long.fab"), long_body(200_000)).expect("write");
    // Unformatted (every goal on one line): `--check` says so with a diff,
    // one line against 200,000 (a plain Myers diff of these ran for more
    // than 30 minutes; it has a deadline now).
    let out = faber(&["fmt", "--check", "long.fab"], &dir);
    assert_eq!(out.status.code(), Some(1), "{}", tail(&out.stderr));
    let diff = String::from_utf8_lossy(&out.stdout);
    assert!(diff.starts_with("--- long.fab"), "{}", tail(&out.stdout));
    assert!(
        diff.lines().filter(|l| l.starts_with('+')).count() > 200_000,
        "the diff adds a line per goal"
    );
    let out = faber(&["fmt", "long.fab"], &dir);
    assert_eq!(out.status.code(), Some(0), "{}", tail(&out.stderr));
    let out = faber(&["fmt", "--check", "long.fab"], &dir);
    assert_eq!(
        out.status.code(),
        Some(0),
        "not a fixed point: {}",
        tail(&out.stdout)
    );
    let formatted = std::fs::read_to_string(dir.join("long.fab")).expect("read");
    // Seven lines of declarations and the head, then a goal per line.
    assert_eq!(formatted.lines().count(), 7 + 200_000, "one goal per line");

    let out = faber(&["compile", "long.fab"], &dir);
    assert_eq!(out.status.code(), Some(0), "{}", tail(&out.stderr));
    assert_eq!(
        out.stdout.iter().filter(|&&b| b == b'\n').count(),
        1,
        "compact: one line"
    );
    let ir: serde_json::Value = serde_json::from_slice(&out.stdout).expect("JSON IR");
    assert_eq!(
        ir["clauses"][1]["body"].as_array().map(Vec::len),
        Some(200_000)
    );
    assert_eq!(ir["files"][0], "long.fab");
    let pretty = faber(&["compile", "--pretty", "long.fab"], &dir);
    assert!(pretty.stdout.iter().filter(|&&b| b == b'\n').count() > 200_000);

    let out = faber(&["query", "long.fab", "p(X)"], &dir);
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        "true.",
        "{}",
        tail(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_deep_query_goal_is_too_deep_not_a_crash() {
    let dir = scratch("query");
    std::fs::write(dir.join("p.pl"), "p(_).\n").expect("write");
    // A goal is one argument, which Linux caps at 128 KiB: far past the
    // limit all the same.
    let n = 60_000;
    let goal = format!("p({}a{})", "[".repeat(n), "]".repeat(n));
    let out = faber(&["query", "--json", "p.pl", &goal], &dir);
    assert_eq!(out.status.code(), Some(1));
    let text = String::from_utf8_lossy(&out.stdout);
    assert!(text.contains("E0009"), "{}", tail(&out.stdout));
    // A chain of 30,000 `+` is flat: it is evaluated.
    let goal = format!("X is 1{}", " + 1".repeat(29_999));
    let out = faber(&["query", "p.pl", &goal], &dir);
    assert_eq!(out.status.code(), Some(0), "{}", tail(&out.stderr));
    assert_eq!(String::from_utf8_lossy(&out.stdout).trim(), "X = 30000.");
    let _ = std::fs::remove_dir_all(&dir);
}

/// Checks, formats (to a fixed point) and compiles `file` in `dir`; the
/// IR as JSON. Python's `json` module must read it too, where `python3`
/// is on the path.
fn check_fmt_compile(dir: &Path, file: &str) -> serde_json::Value {
    let out = faber(&["check", file], dir);
    assert_eq!(out.status.code(), Some(0), "{}", tail(&out.stderr));
    let out = faber(&["fmt", file], dir);
    assert_eq!(out.status.code(), Some(0), "{}", tail(&out.stderr));
    let out = faber(&["fmt", "--check", file], dir);
    assert_eq!(
        out.status.code(),
        Some(0),
        "not a fixed point: {}",
        tail(&out.stdout)
    );
    let ir_file = format!("{file}.json");
    let out = faber(&["compile", file, "-o", &ir_file], dir);
    assert_eq!(out.status.code(), Some(0), "{}", tail(&out.stderr));
    let json = std::fs::read(dir.join(&ir_file)).expect("the IR");
    match Command::new("python3")
        .arg("-c")
        .arg("import json,sys; json.load(open(sys.argv[1])); print('ok')")
        .arg(dir.join(&ir_file))
        .output()
    {
        Err(e) => eprintln!("python3 is not available ({e}): the Python reader was not tried"),
        Ok(out) => assert!(
            out.status.success(),
            "python3 could not read the IR: {}",
            tail(&out.stderr)
        ),
    }
    serde_json::from_slice(&json).expect("JSON IR")
}

#[test]
fn a_sum_of_500000_terms_formats_compiles_and_runs() {
    let dir = scratch("sum");
    let n = 500_000;
    let text = format!(
        "module sum;\n\nderived r(x: number);\n\nr(X) :- X is 1{}.\n",
        " + 1".repeat(n - 1)
    );
    std::fs::write(dir.join("sum.fab"), text).expect("write");
    let ir = check_fmt_compile(&dir, "sum.fab");
    let links = &ir["clauses"][0]["body"][0]["Compound"][1][1]["Left"][1];
    assert_eq!(links.as_array().map(Vec::len), Some(n - 1), "written flat");
    let formatted = std::fs::read_to_string(dir.join("sum.fab")).expect("read");
    assert_eq!(formatted.matches(" + 1").count(), n - 1);
    let out = faber(&["query", "sum.fab", "r(X)"], &dir);
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        format!("X = {n}."),
        "{}",
        tail(&out.stderr)
    );
    // The same chain read by the Prolog reader.
    let pl = format!("r(X) :- X is 1{}.\n", " - 1".repeat(n - 1));
    std::fs::write(dir.join("sum.pl"), pl).expect("write");
    let out = faber(&["query", "sum.pl", "r(X)"], &dir);
    assert_eq!(
        String::from_utf8_lossy(&out.stdout).trim(),
        format!("X = {}.", 2 - n as i64),
        "{}",
        tail(&out.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_spatial_sum_of_200000_terms_formats_and_compiles() {
    let dir = scratch("spatial");
    let n = 200_000;
    let text = format!(
        "module spatial;\n\nspatial s(a: object, b: object) {{\n    a.xmin{} <= b.xmax;\n}}\n",
        " + a.xmin".repeat(n - 1)
    );
    std::fs::write(dir.join("s.fab"), text).expect("write");
    let ir = check_fmt_compile(&dir, "s.fab");
    let terms = &ir["spatial"][0]["body"]["All"][0]["expr"]["terms"];
    assert_eq!(terms[0][0], n as f64, "{terms}");
    let formatted = std::fs::read_to_string(dir.join("s.fab")).expect("read");
    assert_eq!(formatted.matches(" + a.xmin").count(), n - 1);
    let _ = std::fs::remove_dir_all(&dir);
}
