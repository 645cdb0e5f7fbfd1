//! Every `--help` example runs: the top level's, each command's and each
//! nested command's (`faber pddl import`), read from the `Examples:`
//! section of its `--help` (the indented lines after it, up to a blank
//! line), each run in a folder of its own that holds copies of the
//! repository's shipped files (`domains/`, `stdlib/`, `examples/`,
//! `bench/data/`), so that what an example writes stays there.
//!
//! An example is a line a shell would run, in the form this test runs
//! (and the help texts keep to): `faber` commands joined by `&&`, words in
//! single or double quotes, `< FILE` and `> FILE`, and a `#` comment at the
//! end; `# exit N` there says that the example ends with exit N (a
//! finding), else it must end with 0, and every command before an `&&`
//! with 0. No example may panic. An example with `--json` must print one
//! JSON document (to standard output, or to its `> FILE`) with the
//! version and `command` fields. The examples of one command run in order
//! (`faber learn --resume` goes on from the example before it); the
//! commands run side by side, a few at a time.
//!
//! Two kinds of example are run with care: `faber lsp` gets a client's
//! `initialize`, `shutdown` and `exit` on its standard input (and must
//! exit 0); an example with `--slurm` submits a job array, so it runs only
//! where a Slurm cluster answers (`SLURM_CONF` set, `sinfo` answers; the
//! CI's one-node cluster), and its jobs are cancelled afterwards.
//! Elsewhere it is skipped with a line on standard error that says so.

use crate::common::{temp, text};
use faber_tests::workspace_root;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, Output, Stdio};
use std::sync::Mutex;

/// What the examples may name, copied into each command's folder.
const SHIPPED: &[&str] = &["domains", "stdlib", "examples", "bench/data"];

/// How many commands' examples run at once.
const AT_ONCE: usize = 3;

/// `faber ARGS… --help`'s standard output.
fn help(args: &[String]) -> String {
    let o = Command::new(env!("CARGO_BIN_EXE_faber"))
        .args(args)
        .arg("--help")
        .output()
        .expect("faber runs");
    assert!(
        o.status.success(),
        "faber {args:?} --help: {}",
        text(&o.stderr)
    );
    text(&o.stdout)
}

/// The indented lines of a help's section `title` (`Commands:`,
/// `Examples:`), trimmed, up to the first blank or unindented line.
fn section(help: &str, title: &str) -> Vec<String> {
    help.lines()
        .skip_while(|l| l.trim() != title)
        .skip(1)
        .take_while(|l| l.starts_with("  ") && !l.trim().is_empty())
        .map(|l| l.trim().to_string())
        .collect()
}

/// Every command as its words (`[]` for the top level, `["pddl",
/// "import"]`), with its help.
pub fn commands() -> Vec<(Vec<String>, String)> {
    let mut out = vec![];
    let mut todo: Vec<Vec<String>> = vec![vec![]];
    while let Some(words) = todo.pop() {
        let h = help(&words);
        for line in section(&h, "Commands:") {
            let name = line.split_whitespace().next().unwrap_or_default();
            if name != "help" {
                let mut sub = words.clone();
                sub.push(name.to_string());
                todo.push(sub);
            }
        }
        out.push((words, h));
    }
    out.sort();
    out
}

/// A word of an example, or one of the shell's operators.
#[derive(Debug, PartialEq)]
enum Token {
    Word(String),
    And,
    In,
    Out,
}

/// An example's words and operators, and its comment (after `#`).
fn tokens(line: &str) -> Result<(Vec<Token>, String), String> {
    let mut out = vec![];
    let mut chars = line.chars().peekable();
    let mut comment = String::new();
    while let Some(&c) = chars.peek() {
        match c {
            ' ' | '\t' => {
                chars.next();
            }
            '#' => {
                comment = chars.collect();
                break;
            }
            '&' => {
                chars.next();
                if chars.next() != Some('&') {
                    return Err(format!("`&` that is not `&&` in `{line}`"));
                }
                out.push(Token::And);
            }
            '<' => {
                chars.next();
                out.push(Token::In);
            }
            '>' => {
                chars.next();
                out.push(Token::Out);
            }
            '|' | ';' | '$' | '`' | '*' | '~' => {
                return Err(format!(
                    "`{c}` is more shell than this test runs, in `{line}`"
                ));
            }
            _ => {
                let mut word = String::new();
                while let Some(&c) = chars.peek() {
                    match c {
                        ' ' | '\t' | '<' | '>' | '&' => break,
                        '\'' | '"' => {
                            chars.next();
                            let mut closed = false;
                            for q in chars.by_ref() {
                                if q == c {
                                    closed = true;
                                    break;
                                }
                                word.push(q);
                            }
                            if !closed {
                                return Err(format!("an unclosed quote in `{line}`"));
                            }
                        }
                        '|' | ';' | '$' | '`' | '*' | '~' | '?' => {
                            return Err(format!(
                                "`{c}` is more shell than this test runs, in `{line}`"
                            ));
                        }
                        _ => {
                            word.push(c);
                            chars.next();
                        }
                    }
                }
                out.push(Token::Word(word));
            }
        }
    }
    Ok((out, comment))
}

/// One command of an example: its arguments (after `faber`) and
/// redirections.
#[derive(Debug, Default)]
struct Step {
    args: Vec<String>,
    stdin: Option<String>,
    stdout: Option<String>,
}

/// An example as its commands (split at `&&`) and the exit its last
/// command must end with.
fn parse(line: &str) -> Result<(Vec<Step>, i32), String> {
    let (tokens, comment) = tokens(line)?;
    let exit = comment
        .split_once("exit ")
        .and_then(|(_, n)| n.split(|c: char| !c.is_ascii_digit()).next())
        .and_then(|n| n.parse().ok())
        .unwrap_or(0);
    let mut steps = vec![];
    let mut words = tokens.into_iter().peekable();
    loop {
        let mut step = Step::default();
        match words.next() {
            Some(Token::Word(w)) if w == "faber" => {}
            other => {
                return Err(format!(
                    "`{line}`: a command that is not `faber` ({other:?})"
                ));
            }
        }
        while let Some(t) = words.next() {
            match t {
                Token::Word(w) => step.args.push(w),
                Token::In | Token::Out => {
                    let Some(Token::Word(file)) = words.next() else {
                        return Err(format!("`{line}`: a redirection without a file"));
                    };
                    if t == Token::In {
                        step.stdin = Some(file);
                    } else {
                        step.stdout = Some(file);
                    }
                }
                Token::And => break,
            }
        }
        steps.push(step);
        if words.peek().is_none() {
            return Ok((steps, exit));
        }
    }
}

/// A copy of the shipped files in a fresh folder for `name`.
fn sandbox(name: &str) -> PathBuf {
    let dir = temp(&format!("help-{name}"));
    let root = workspace_root();
    for s in SHIPPED {
        copy_dir(&root.join(s), &dir.join(s));
    }
    dir
}

fn copy_dir(from: &Path, to: &Path) {
    std::fs::create_dir_all(to).expect("a folder");
    for e in std::fs::read_dir(from).expect("a shipped folder") {
        let e = e.expect("an entry");
        let target = to.join(e.file_name());
        if e.file_type().expect("a type").is_dir() {
            copy_dir(&e.path(), &target);
        } else {
            std::fs::copy(e.path(), &target).expect("copied");
        }
    }
}

/// An LSP message with its header.
fn lsp_message(body: &str) -> String {
    format!("Content-Length: {}\r\n\r\n{body}", body.len())
}

/// What a client says to start a server and stop it again.
fn lsp_session() -> String {
    [
        r#"{"jsonrpc":"2.0","id":1,"method":"initialize","params":{"capabilities":{}}}"#,
        r#"{"jsonrpc":"2.0","method":"initialized","params":{}}"#,
        r#"{"jsonrpc":"2.0","id":2,"method":"shutdown"}"#,
        r#"{"jsonrpc":"2.0","method":"exit"}"#,
    ]
    .iter()
    .map(|m| lsp_message(m))
    .collect()
}

/// Runs one command of an example in `dir`.
fn run_step(dir: &Path, step: &Step) -> Output {
    let mut c = Command::new(env!("CARGO_BIN_EXE_faber"));
    c.args(&step.args)
        .current_dir(dir)
        .stdout(Stdio::piped())
        .stderr(Stdio::piped());
    let lsp = step.args.first().is_some_and(|a| a == "lsp");
    match &step.stdin {
        Some(f) => {
            c.stdin(std::fs::File::open(dir.join(f)).expect("the example's input"));
        }
        None if lsp => {
            c.stdin(Stdio::piped());
        }
        None => {
            c.stdin(Stdio::null());
        }
    }
    let mut child = c.spawn().expect("faber runs");
    if lsp && let Some(mut stdin) = child.stdin.take() {
        stdin
            .write_all(lsp_session().as_bytes())
            .expect("the session is written");
    }
    let out = child.wait_with_output().expect("faber ends");
    if let Some(f) = &step.stdout {
        std::fs::write(dir.join(f), &out.stdout).expect("the example's output");
    }
    out
}

/// Whether a Slurm cluster answers here.
fn slurm_up() -> bool {
    std::env::var_os("SLURM_CONF").is_some()
        && Command::new("sinfo")
            .args(["-h", "-o", "%T"])
            .output()
            .is_ok_and(|o| o.status.success() && !o.stdout.is_empty())
}

/// Cancels the job arrays a `--slurm` example submitted into its `-o`
/// folder (`slurm.json`).
fn cancel_jobs(dir: &Path, step: &Step) {
    let Some(folder) = step
        .args
        .iter()
        .position(|a| a == "-o")
        .and_then(|i| step.args.get(i + 1))
    else {
        return;
    };
    let jobs: serde_json::Value = std::fs::read_to_string(dir.join(folder).join("slurm.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default();
    for job in jobs.as_array().into_iter().flatten() {
        if let Some(id) = job["id"].as_str() {
            let _ = Command::new("scancel").arg(id).output();
        }
    }
}

/// Runs one example in `dir`: the problems found, as text.
fn run_example(dir: &Path, line: &str) -> Vec<String> {
    let (steps, exit) = match parse(line) {
        Ok(p) => p,
        Err(e) => return vec![e],
    };
    let slurm = steps.iter().any(|s| s.args.iter().any(|a| a == "--slurm"));
    if slurm && !slurm_up() {
        eprintln!("not run, for want of a Slurm cluster here (SLURM_CONF and `sinfo`): `{line}`");
        return vec![];
    }
    let mut problems = vec![];
    for (i, step) in steps.iter().enumerate() {
        let out = run_step(dir, step);
        let want = if i + 1 == steps.len() { exit } else { 0 };
        let err = text(&out.stderr);
        let shown = || {
            format!(
                "`{line}` (`faber {}`): exit {:?}, expected {want}\n--- stdout\n{}\n--- stderr\n{err}",
                step.args.join(" "),
                out.status.code(),
                tail(&text(&out.stdout)),
            )
        };
        if out.status.code() != Some(want) {
            problems.push(shown());
        } else if err.contains("internal error") || err.contains("panicked") {
            problems.push(format!("panicked: {}", shown()));
        } else if step.args.iter().any(|a| a == "--json") {
            let printed = match &step.stdout {
                Some(f) => std::fs::read_to_string(dir.join(f)).unwrap_or_default(),
                None => text(&out.stdout),
            };
            match serde_json::from_str::<serde_json::Value>(&printed) {
                Ok(v) if v["faber_json"].is_u64() && v["command"].is_string() => {}
                Ok(v) => problems.push(format!(
                    "`{line}`: a document without `faber_json` and `command`: {}",
                    tail(&v.to_string())
                )),
                Err(e) => problems.push(format!(
                    "`{line}`: not one JSON document ({e}): {}",
                    tail(&printed)
                )),
            }
        }
        if slurm {
            cancel_jobs(dir, step);
        }
        if !problems.is_empty() {
            break;
        }
    }
    problems
}

/// The end of a long text.
fn tail(s: &str) -> String {
    let n = s.chars().count();
    s.chars().skip(n.saturating_sub(3000)).collect()
}

/// The command's words as a name (`faber pddl import`).
fn name(words: &[String]) -> String {
    std::iter::once("faber")
        .chain(words.iter().map(String::as_str))
        .collect::<Vec<_>>()
        .join(" ")
}

#[test]
fn every_command_has_examples_in_the_form_this_test_runs() {
    let all = commands();
    assert!(
        all.len() > 15,
        "the commands: {:?}",
        all.iter().map(|c| name(&c.0)).collect::<Vec<_>>()
    );
    assert!(
        all.iter().any(|(w, _)| w == &["pddl", "import"]),
        "nested commands are read"
    );
    let mut problems = vec![];
    for (words, h) in &all {
        let examples = section(h, "Examples:");
        if examples.is_empty() {
            problems.push(format!("{}: no `Examples:` section", name(words)));
        }
        for e in &examples {
            match parse(e) {
                Ok((steps, _))
                    if !steps.iter().any(|s| s.args.first() == words.first())
                        && !words.is_empty() =>
                {
                    problems.push(format!(
                        "{}: the example `{e}` does not run it",
                        name(words)
                    ));
                }
                Ok(_) => {}
                Err(err) => problems.push(format!("{}: {err}", name(words))),
            }
        }
    }
    assert!(problems.is_empty(), "{}", problems.join("\n"));
}

#[test]
fn every_help_example_runs() {
    let all = commands();
    let queue = Mutex::new(all.iter().collect::<Vec<_>>());
    let problems = Mutex::new(Vec::<String>::new());
    std::thread::scope(|s| {
        for _ in 0..AT_ONCE {
            s.spawn(|| {
                loop {
                    let next = queue.lock().map(|mut q| q.pop()).ok().flatten();
                    let Some((words, h)) = next else { break };
                    let tag = if words.is_empty() {
                        "top".to_string()
                    } else {
                        words.join("-")
                    };
                    let dir = sandbox(&tag);
                    for e in section(h, "Examples:") {
                        let found = run_example(&dir, &e);
                        if !found.is_empty() {
                            if let Ok(mut p) = problems.lock() {
                                p.push(format!("{}:\n{}", name(words), found.join("\n")));
                            }
                            break;
                        }
                    }
                    let _ = std::fs::remove_dir_all(&dir);
                }
            });
        }
    });
    let problems = problems.into_inner().unwrap_or_default();
    assert!(problems.is_empty(), "{}", problems.join("\n\n"));
}

#[test]
fn examples_are_read_as_a_shell_reads_them() {
    let (steps, exit) = parse(
        "faber plan d.pddl 'p 1.pddl' > plan.txt && faber validate d.pddl \"p 1.pddl\" plan.txt   # exit 1: no",
    )
    .expect("parses");
    assert_eq!(exit, 1);
    assert_eq!(steps.len(), 2);
    assert_eq!(steps[0].args, ["plan", "d.pddl", "p 1.pddl"]);
    assert_eq!(steps[0].stdout.as_deref(), Some("plan.txt"));
    assert_eq!(
        steps[1].args,
        ["validate", "d.pddl", "p 1.pddl", "plan.txt"]
    );
    let (steps, exit) = parse("faber fmt - < a.fab > b.fab").expect("parses");
    assert_eq!(exit, 0);
    assert_eq!(steps[0].stdin.as_deref(), Some("a.fab"));
    assert_eq!(steps[0].stdout.as_deref(), Some("b.fab"));
    assert!(parse("faber test d/*.fab").is_err(), "a glob is refused");
    assert!(parse("ls | faber check").is_err());
    assert_eq!(
        section(
            "x\nExamples:\n  faber a\n  faber b\n\nmore\n  faber c\n",
            "Examples:"
        ),
        ["faber a", "faber b"]
    );
}
