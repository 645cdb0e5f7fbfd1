//! 300 kills of a replaying resume (the reliability review's
//! `finalkill.py`, as a test): a finished run's checkpoint is resumed again
//! and again, each resume killed (SIGKILL) after a delay drawn across the
//! time a whole resume takes, so that kills land while the checkpoint is
//! replayed, while it is saved and while the learned file, its log and its
//! timeline are written. After every kill: the checkpoint reads and holds
//! every trial (a replay never shrinks it); the learned file, when there,
//! is the finished run's byte for byte, and never there without its log
//! and timeline (the three are written as one set, the learned file last).
//! At the end one resume runs to its end: the same files as the first run,
//! no lock and no temporary file left behind.

use crate::common::temp;
use std::path::Path;
use std::process::{Command, Stdio};
use std::time::{Duration, Instant};

const KILLS: u32 = 300;

fn learn(out: &Path, resume: bool) -> Command {
    let mut c = Command::new(env!("CARGO_BIN_EXE_faber"));
    c.args(["-q", "learn", "domains/tube_pull", "--seed", "5", "-o"])
        .arg(out)
        .current_dir(faber_tests::workspace_root())
        .stdout(Stdio::null())
        .stderr(Stdio::null());
    if resume {
        c.arg("--resume");
    }
    c
}

/// The number of trials a checkpoint holds (panics on one that does not read).
fn trials(checkpoint: &Path) -> usize {
    let text = std::fs::read_to_string(checkpoint).expect("the checkpoint is there");
    let v: serde_json::Value =
        serde_json::from_str(&text).unwrap_or_else(|e| panic!("the checkpoint does not read: {e}"));
    v["trials"].as_array().map_or(0, Vec::len)
}

/// splitmix64: the kills' delays, the same every run.
fn next(state: &mut u64) -> u64 {
    *state = state.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *state;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}

#[test]
fn three_hundred_kills_of_a_replaying_resume_lose_nothing() {
    let dir = temp("kills");
    let out = dir.join("x.fab");
    let status = learn(&out, false).status().expect("faber runs");
    assert!(status.success(), "the first run converges: {status}");
    let checkpoint = dir.join("x.fab.checkpoint.json");
    let log = dir.join("x.fab.log.json");
    let timeline = dir.join("x.timeline.svg");
    let read = |p: &Path| std::fs::read(p).unwrap_or_default();
    let (want_out, want_log, want_timeline) = (read(&out), read(&log), read(&timeline));
    let full = trials(&checkpoint);
    assert!(full > 0 && !want_out.is_empty() && !want_log.is_empty());

    // How long a whole resume takes here, to spread the kills over it.
    let start = Instant::now();
    assert!(learn(&out, true).status().expect("runs").success());
    let whole = start.elapsed().max(Duration::from_millis(5));

    let mut seed = 5u64;
    let mut killed = 0;
    for k in 0..KILLS {
        // Every fourth time the outputs go first, so that the kill can
        // land while they are written anew.
        if k % 4 == 0 {
            for f in [&out, &log, &timeline] {
                let _ = std::fs::remove_file(f);
            }
        }
        let delay = whole.mul_f64((next(&mut seed) % 1000) as f64 / 1000.0);
        let mut child = learn(&out, true).spawn().expect("faber runs");
        std::thread::sleep(delay);
        if child.try_wait().expect("waits").is_none() {
            killed += 1;
        }
        let _ = child.kill();
        let _ = child.wait();
        assert_eq!(trials(&checkpoint), full, "kill {k}: the checkpoint shrank");
        if out.exists() {
            assert_eq!(
                read(&out),
                want_out,
                "kill {k}: a learned file not the run's"
            );
            assert!(
                log.exists() && timeline.exists(),
                "kill {k}: the learned file without its log or timeline"
            );
        }
        if log.exists() {
            assert_eq!(read(&log), want_log, "kill {k}: a log not the run's");
        }
    }
    eprintln!("{killed} of {KILLS} kills landed while the resume ran ({whole:?} a resume)");
    assert!(
        killed >= KILLS / 4,
        "only {killed} of {KILLS} kills landed while the resume ran ({whole:?} a resume)"
    );

    assert!(learn(&out, true).status().expect("runs").success());
    assert_eq!(read(&out), want_out);
    assert_eq!(read(&log), want_log);
    assert_eq!(read(&timeline), want_timeline);
    let left: Vec<String> = std::fs::read_dir(&dir)
        .expect("the folder")
        .flatten()
        .map(|e| e.file_name().to_string_lossy().into_owned())
        .filter(|n| n.contains("faber-tmp") || n.ends_with(".lock"))
        .collect();
    assert!(left.is_empty(), "left behind: {left:?}");
    let _ = std::fs::remove_dir_all(&dir);
}
