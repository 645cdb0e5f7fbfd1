//! `faber learn` end to end on the paper's domain: it converges to an hs
//! whose cube and hook literals share `Side` and `End`, the output passes
//! `faber check` and `faber fmt --check`, the same seed gives the same
//! hypothesis file and trial log byte for byte, and a run killed at several
//! points and resumed ends with exactly what an uninterrupted run writes.

use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

fn faber() -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_faber"));
    c.current_dir(concat!(env!("CARGO_MANIFEST_DIR"), "/.."));
    c
}

fn out_dir(name: &str) -> PathBuf {
    let d = std::env::temp_dir().join(format!("faber-learn-{}-{name}", std::process::id()));
    let _ = std::fs::remove_dir_all(&d);
    std::fs::create_dir_all(&d).expect("temp dir");
    d
}

fn learn(out: &Path, resume: bool) -> Child {
    let mut c = faber();
    c.args(["learn", "domains/tube_pull", "--seed", "7", "-o"])
        .arg(out)
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    if resume {
        c.arg("--resume");
    }
    c.spawn().expect("faber runs")
}

fn checkpoint_trials(out: &Path) -> usize {
    let mut p = out.as_os_str().to_owned();
    p.push(".checkpoint.json");
    std::fs::read_to_string(PathBuf::from(p))
        .ok()
        .map_or(0, |t| t.matches("\"trial\":").count())
}

fn log(out: &Path) -> String {
    let mut p = out.as_os_str().to_owned();
    p.push(".log.json");
    std::fs::read_to_string(PathBuf::from(p)).expect("the trial log is written")
}

/// Runs until the checkpoint holds at least `trials` trials, then kills it.
fn kill_after(out: &Path, resume: bool, trials: usize) {
    let mut child = learn(out, resume);
    let start = Instant::now();
    while checkpoint_trials(out) < trials {
        assert!(
            start.elapsed() < Duration::from_secs(600),
            "no checkpoint progress"
        );
        if let Ok(Some(status)) = child.try_wait() {
            panic!("the run ended before it was killed: {status}");
        }
        std::thread::sleep(Duration::from_millis(50));
    }
    child.kill().expect("kill");
    let _ = child.wait();
}

#[test]
fn learning_converges_repeats_for_a_seed_and_resumes_to_the_same_end() {
    let a_dir = out_dir("a");
    let a = a_dir.join("tool_pose.fab");
    let status = learn(&a, false).wait().expect("faber learn");
    assert!(status.success(), "the run converges (exit 0): {status}");
    let text = std::fs::read_to_string(&a).expect("the hypothesis is written");
    for lit in [
        "in_tube_side(Cube, Tube, Side)",
        "in_tube_side(Hook, Tube, Side)",
        "in_tube_end(Cube, Tube, End)",
        "in_tube_end(Hook, Tube, End)",
        "attached_side(Handle, Hook, Side)",
        "touching(Handle, Cube, Side)",
        "touching(Hook, Cube, back)",
    ] {
        assert!(text.contains(lit), "hs has {lit}:\n{text}");
    }
    let check = faber().arg("check").arg(&a).output().expect("check");
    assert!(
        check.status.success(),
        "faber check passes on the learned file: {}",
        String::from_utf8_lossy(&check.stderr)
    );
    let fmt = faber()
        .args(["fmt", "--check"])
        .arg(&a)
        .output()
        .expect("fmt");
    assert!(
        fmt.status.success(),
        "the learned file is in the formatter's layout: {}",
        String::from_utf8_lossy(&fmt.stdout)
    );

    // Cumulative learning: started from the learned file, the run only
    // confirms it (examples added, hg and hs unchanged).
    let c = a_dir.join("again.fab");
    let status = faber()
        .args(["learn", "domains/tube_pull", "--seed", "8", "--from"])
        .arg(&a)
        .arg("-o")
        .arg(&c)
        .stdout(Stdio::null())
        .stderr(Stdio::null())
        .status()
        .expect("faber learn --from");
    assert!(status.success(), "the confirming run converges: {status}");
    let diff = faber().arg("diff").arg(&a).arg(&c).output().expect("diff");
    let shown = String::from_utf8_lossy(&diff.stdout);
    assert!(shown.contains("examples"), "examples were added: {shown}");
    assert!(
        !shown.contains("hg") && !shown.contains("hs"),
        "hg and hs are unchanged: {shown}"
    );

    // Killed after 2 trials, resumed, killed again after 5, resumed to the
    // end: the same file and log as the uninterrupted run.
    let b_dir = out_dir("b");
    let b = b_dir.join("tool_pose.fab");
    kill_after(&b, false, 2);
    kill_after(&b, true, 5);
    let status = learn(&b, true).wait().expect("faber learn --resume");
    assert!(status.success(), "the resumed run converges: {status}");
    assert_eq!(
        std::fs::read_to_string(&b).expect("written"),
        text,
        "a resumed run writes the same hypothesis file"
    );
    assert_eq!(log(&b), log(&a), "and the same trial log");
    let _ = std::fs::remove_dir_all(&a_dir);
    let _ = std::fs::remove_dir_all(&b_dir);
}

#[test]
fn a_demonstration_recorded_in_simulation_checks_and_names_the_placed_tool() {
    let dir = out_dir("demo");
    let file = dir.join("left.fab");
    let out = faber()
        .args([
            "demo",
            "domains/tube_pull",
            "--tool",
            "hook_n4",
            "--place",
            "left_back",
            "--pose",
            "-0.015,0.562,0",
            "-o",
        ])
        .arg(&file)
        .output()
        .expect("faber demo");
    assert!(
        out.status.success(),
        "faber demo: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let text = std::fs::read_to_string(&file).expect("written");
    assert!(
        text.contains("action position_tool(hook_n4, hook_n4_handle, cube);"),
        "{text}"
    );
    assert!(
        text.contains("hook_n4_hook: ("),
        "the placed tool is seen: {text}"
    );
    let check = faber().arg("check").arg(&file).output().expect("check");
    assert!(
        check.status.success(),
        "faber check: {}",
        String::from_utf8_lossy(&check.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
