//! Issue 26, item 1: `faber query FILE` without a goal is an interactive
//! top level. Driven through a pipe (lines, no prompts: the exact
//! transcript) and through a pseudo-terminal (rexpect: the prompt,
//! single keys in raw mode, Ctrl-C as the terminal sends it): two answers
//! with `;`, a stop with Enter, a runaway goal interrupted (SIGINT) after
//! which a further goal answers, a consult, `halt.`. Every wait has a
//! timeout, so a top level that hangs fails the test instead.

use super::common::{temp, text};
use std::io::{Read, Write};
use std::path::Path;
use std::process::{Command, Stdio};
use std::sync::mpsc;
use std::time::Duration;

/// How long any one wait may take.
const TIMEOUT: Duration = Duration::from_secs(30);

/// Writes the programs the tests load: `family.pl` (the FILE) and
/// `colours.pl` (consulted at the prompt).
fn programs(dir: &Path) {
    std::fs::write(
        dir.join("family.pl"),
        "parent(tom, bob).\nparent(tom, liz).\nparent(bob, ann).\n",
    )
    .expect("family.pl");
    std::fs::write(dir.join("colours.pl"), "colour(red).\ncolour(green).\n").expect("colours.pl");
}

/// The top level of `faber query family.pl` in `dir`, with its history in
/// `dir` (never the user's).
fn top_level(dir: &Path) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_faber"));
    c.args(["query", "family.pl", "--max-steps", "1000000000000"])
        .current_dir(dir)
        .env("XDG_STATE_HOME", dir.join("state"))
        .env("NO_COLOR", "1");
    c
}

/// The top level in `dir` with its three streams piped (no terminal).
fn piped(dir: &Path) -> std::process::Child {
    top_level(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .expect("faber starts")
}

/// Waits (at most [`TIMEOUT`]) until process `pid` has used 0.3 s more
/// CPU than when called: a runaway goal is running, rather than the
/// goals before it or the wait for input (a fixed sleep raced with a
/// loaded machine).
fn wait_busy(pid: u32) {
    let cpu = || -> u64 {
        let stat = std::fs::read_to_string(format!("/proc/{pid}/stat")).unwrap_or_default();
        // `pid (comm) state …`: utime and stime are the 12th and 13th
        // fields after the `)`.
        let rest = stat.rsplit_once(')').map_or("", |(_, r)| r);
        let f: Vec<u64> = rest
            .split_whitespace()
            .skip(11)
            .take(2)
            .filter_map(|x| x.parse().ok())
            .collect();
        f.iter().sum()
    };
    let start = std::time::Instant::now();
    let before = cpu();
    while cpu() < before + 30 {
        assert!(start.elapsed() < TIMEOUT, "the goal never ran (pid {pid})");
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// The pid of the `faber query` running in `dir` (rexpect does not say
/// its child's pid): the process whose working folder is `dir`.
#[cfg(unix)]
fn pid_in(dir: &Path) -> u32 {
    let dir = std::fs::canonicalize(dir).expect("the folder");
    let start = std::time::Instant::now();
    loop {
        let found = std::fs::read_dir("/proc")
            .into_iter()
            .flatten()
            .flatten()
            .filter_map(|e| e.file_name().to_str()?.parse::<u32>().ok())
            .find(|pid| {
                let cwd = std::fs::read_link(format!("/proc/{pid}/cwd")).ok();
                let cmd = std::fs::read(format!("/proc/{pid}/cmdline")).unwrap_or_default();
                cwd.as_deref() == Some(dir.as_path())
                    && String::from_utf8_lossy(&cmd).contains("query")
            });
        if let Some(pid) = found {
            return pid;
        }
        assert!(
            start.elapsed() < TIMEOUT,
            "no faber query runs in {}",
            dir.display()
        );
        std::thread::sleep(Duration::from_millis(20));
    }
}

/// Sends SIGINT to a process, as Ctrl-C on its terminal would.
fn interrupt(pid: u32) {
    let ok = Command::new("kill")
        .args(["-INT", &pid.to_string()])
        .status()
        .expect("kill runs");
    assert!(ok.success(), "kill -INT {pid}");
}

#[test]
fn the_top_level_on_a_pipe_answers_one_at_a_time_and_survives_ctrl_c() {
    let dir = temp("repl-pipe");
    programs(&dir);
    let mut child = piped(&dir);
    let mut stdin = child.stdin.take().expect("stdin");
    let mut stdout = child.stdout.take().expect("stdout");
    let mut stderr = child.stderr.take().expect("stderr");
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let mut out = String::new();
        let _ = stdout.read_to_string(&mut out);
        let mut err = String::new();
        let _ = stderr.read_to_string(&mut err);
        let _ = tx.send((out, err));
    });
    let mut send = |s: &str| {
        stdin.write_all(s.as_bytes()).expect("written");
        stdin.flush().expect("flushed");
    };
    // two answers with `;`; the same goal stopped after one (an empty line)
    send("parent(tom, X).\n;\nparent(tom,\n  X).\n\n");
    // a runaway goal, stopped by SIGINT once it runs
    send("repeat, fail.\n");
    wait_busy(child.id());
    interrupt(child.id());
    send("between(1, inf, N), fail.\n");
    wait_busy(child.id());
    interrupt(child.id());
    // the top level goes on: a further goal, a consult, its predicate
    send("X = 1.\n[colours].\ncolour(C).\n;\nhalt.\nX = not_reached.\n");
    drop(stdin);
    let Ok((out, err)) = rx.recv_timeout(TIMEOUT) else {
        let _ = child.kill();
        panic!("the top level did not end within {TIMEOUT:?}");
    };
    let status = child.wait().expect("faber ends");
    assert_eq!(
        out,
        "X = bob ;\nX = liz.\n\n\
         X = bob .\n\n\
         % Execution Aborted (E0912: query interrupted)\n\n\
         % Execution Aborted (E0912: query interrupted)\n\n\
         X = 1.\n\n\
         true.\n\n\
         C = red ;\nC = green.\n\n",
        "stderr: {err}"
    );
    assert_eq!(err, "");
    assert_eq!(status.code(), Some(0));
}

#[test]
fn the_top_level_on_a_pipe_ends_at_the_end_of_input() {
    let dir = temp("repl-eof");
    programs(&dir);
    let mut child = piped(&dir);
    let mut stdin = child.stdin.take().expect("stdin");
    // `true` has no bindings; a goal with no answers; an unfinished goal
    // at the end of input is still answered; the reply to a waiting answer
    // that never comes stops it
    stdin
        .write_all(b"true.\nparent(nobody, X).\nparent(tom, X)")
        .expect("written");
    drop(stdin);
    let (tx, rx) = mpsc::channel();
    std::thread::spawn(move || {
        let _ = tx.send(child.wait_with_output());
    });
    let Ok(Ok(out)) = rx.recv_timeout(TIMEOUT) else {
        panic!("the top level did not end within {TIMEOUT:?}");
    };
    assert_eq!(
        text(&out.stdout),
        "true.\n\nfalse.\n\nX = bob .\n\n",
        "{}",
        text(&out.stderr)
    );
    assert_eq!(out.status.code(), Some(0));
}

#[test]
fn the_top_level_refuses_json_without_a_goal() {
    let dir = temp("repl-json");
    programs(&dir);
    let out = top_level(&dir)
        .arg("--json")
        .stdin(Stdio::null())
        .output()
        .expect("faber runs");
    assert_eq!(out.status.code(), Some(2));
    assert_eq!(text(&out.stdout), "");
    assert!(
        text(&out.stderr).starts_with("faber: `--json` needs a GOAL"),
        "{}",
        text(&out.stderr)
    );
}

/// The terminal's session: rexpect's, each expectation with [`TIMEOUT`]
/// (an expectation consumes the output up to the end of what it matched,
/// so each takes up where the last left off).
#[cfg(unix)]
mod pty {
    use super::*;
    use rexpect::session::PtySession;

    fn expect(p: &mut PtySession, what: &str) {
        if let Err(e) = p.exp_string(what) {
            panic!("expected {what:?} from the top level: {e}");
        }
    }

    fn send(p: &mut PtySession, what: &str) {
        p.send(what).expect("sent");
        p.flush().expect("flushed");
    }

    #[test]
    fn the_top_level_on_a_terminal_reads_keys_and_survives_ctrl_c() {
        let dir = temp("repl-pty");
        programs(&dir);
        let mut cmd = top_level(&dir);
        cmd.env("TERM", "xterm");
        let timeout = u64::try_from(TIMEOUT.as_millis()).ok();
        let mut p = rexpect::session::spawn_command(cmd, timeout).expect("faber starts in a pty");
        expect(&mut p, "?- ");
        // two answers: `;` is one key, no Enter
        send(&mut p, "parent(tom, X).\r");
        expect(&mut p, "X = bob ");
        send(&mut p, ";");
        expect(&mut p, ";\r\nX = liz.\r\n");
        // a goal over two lines, stopped with Enter
        expect(&mut p, "?- ");
        send(&mut p, "parent(tom,\r");
        expect(&mut p, "|    ");
        send(&mut p, "X).\r");
        expect(&mut p, "X = bob ");
        send(&mut p, "\r");
        expect(&mut p, ".\r\n");
        // a runaway goal, stopped by Ctrl-C from the terminal
        expect(&mut p, "?- ");
        send(&mut p, "repeat, fail.\r");
        wait_busy(pid_in(&dir));
        p.send_control('c').expect("Ctrl-C");
        expect(&mut p, "% Execution Aborted (E0912: query interrupted)\r\n");
        // Ctrl-C while editing clears the line; the top level stays
        expect(&mut p, "?- ");
        send(&mut p, "this is dropped");
        p.send_control('c').expect("Ctrl-C");
        expect(&mut p, "?- ");
        send(&mut p, "X = 1.\r");
        expect(&mut p, "X = 1.\r\n");
        // a consult, and its predicate
        expect(&mut p, "?- ");
        send(&mut p, "[colours].\r");
        expect(&mut p, "true.\r\n");
        expect(&mut p, "?- ");
        send(&mut p, "colour(C).\r");
        expect(&mut p, "C = red ");
        send(&mut p, ";");
        expect(&mut p, ";\r\nC = green.\r\n");
        expect(&mut p, "?- ");
        send(&mut p, "halt.\r");
        if let Err(e) = p.exp_eof() {
            panic!("the top level did not leave at `halt.`: {e}");
        }
        let status = p.process().wait().expect("faber ends");
        assert!(
            matches!(status, rexpect::process::WaitStatus::Exited(_, 0)),
            "{status:?}"
        );
        // the goals are in the history, where XDG_STATE_HOME says
        let history = std::fs::read_to_string(dir.join("state/faber/history"))
            .expect("the history is written");
        assert!(history.contains("colour(C)."), "{history}");
    }
}
