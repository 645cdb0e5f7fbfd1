//! `faber study` end to end: a local study interrupted and resumed, run
//! again (nothing to do) and refused with other options; its report; and
//! the same study as a Slurm job array on the real one-node cluster that
//! `.ci/run` starts (`.ci/slurm.sh`), one of whose tasks is killed mid-run,
//! requeued and resumed, with results identical to the local study's.

use crate::common::{faber, json, temp, text};
use faber_learn::study::SeedResult;
use faber_tests::workspace_root;
use serde_json::Value;
use std::path::{Path, PathBuf};
use std::process::{Child, Command};
use std::time::{Duration, Instant};

/// Starts `faber args…` in its own process group (so that the test can
/// stop it and its children at once).
fn spawn(args: &[&str]) -> Child {
    use std::os::unix::process::CommandExt;
    Command::new(env!("CARGO_BIN_EXE_faber"))
        .args(args)
        .current_dir(workspace_root())
        .process_group(0)
        .stdout(std::process::Stdio::piped())
        .stderr(std::process::Stdio::piped())
        .spawn()
        .expect("faber starts")
}

/// Trials recorded in a seed's checkpoint (0 before the first).
fn recorded(study: &Path, seed: u64) -> usize {
    std::fs::read_to_string(study.join(format!("seed-{seed}/learned.fab.checkpoint.json")))
        .ok()
        .and_then(|t| serde_json::from_str::<Value>(&t).ok())
        .and_then(|v| v["trials"].as_array().map(Vec::len))
        .unwrap_or(0)
}

/// Waits (at most `limit`) until `seed` has recorded at least `trials`.
fn wait_for_trials(study: &Path, seed: u64, trials: usize, limit: Duration) {
    let start = Instant::now();
    while recorded(study, seed) < trials {
        assert!(
            start.elapsed() < limit,
            "seed {seed} recorded {} trials in {limit:?}",
            recorded(study, seed)
        );
        std::thread::sleep(Duration::from_millis(100));
    }
}

/// The pid in a seed's lock (the process running it), once there.
fn task_pid(study: &Path, seed: u64) -> Option<u32> {
    std::fs::read_to_string(study.join(format!("seed-{seed}/learned.fab.lock")))
        .ok()?
        .trim()
        .parse()
        .ok()
}

fn kill(pid: &str) {
    let ok = Command::new("kill")
        .args(["-KILL", "--", pid])
        .status()
        .expect("kill runs")
        .success();
    assert!(ok, "kill {pid}");
}

/// A seed's result.
fn result(study: &Path, seed: u64) -> SeedResult {
    let t = std::fs::read_to_string(study.join(format!("seed-{seed}/result.json")))
        .unwrap_or_else(|e| panic!("seed {seed} of {}: {e}", study.display()));
    serde_json::from_str(&t).expect("a result")
}

fn learned(study: &Path, seed: u64) -> String {
    std::fs::read_to_string(study.join(format!("seed-{seed}/learned.fab"))).expect("learned")
}

const SEEDS: u64 = 4;

fn study_args<'a>(out: &'a str, extra: &[&'a str]) -> Vec<&'a str> {
    let mut a = vec![
        "study",
        "domains/tube_pull",
        "--seeds",
        "4",
        "--held-out",
        "1",
        "-o",
        out,
    ];
    a.extend_from_slice(extra);
    a
}

/// Whether the one-node cluster of `.ci/slurm.sh` is up (SLURM_CONF set,
/// `sinfo` answers). In CI it must be: the Slurm half is not skipped there.
fn slurm_up() -> bool {
    let up = std::env::var_os("SLURM_CONF").is_some()
        && Command::new("sinfo")
            .args(["-h", "-o", "%T"])
            .output()
            .is_ok_and(|o| o.status.success() && !o.stdout.is_empty());
    if !up {
        assert!(
            std::env::var_os("CI").is_none(),
            "CI runs the study on Slurm: start the cluster (.ci/slurm.sh start) and export SLURM_CONF"
        );
        eprintln!(
            "the Slurm study is not run: no cluster (start one with `.ci/slurm.sh start` and export SLURM_CONF)"
        );
    }
    up
}

#[test]
fn a_study_resumes_refuses_other_options_and_agrees_with_slurm() {
    let dir = temp("study");
    let local: PathBuf = dir.join("local");
    let local_s = local.display().to_string();

    // A local study, stopped (the whole process group, as Ctrl-C would)
    // once seed 0 has recorded two trials.
    let mut run = spawn(&study_args(&local_s, &["--jobs", "2"]));
    wait_for_trials(&local, 0, 2, Duration::from_secs(240));
    kill(&format!("-{}", run.id()));
    let _ = run.wait();
    // Until the killed tasks are gone.
    let start = Instant::now();
    let st = loop {
        let st = json(&faber(&["study", "--status", &local_s, "--json"]));
        if st["running"].as_array().is_some_and(Vec::is_empty) {
            break st;
        }
        assert!(start.elapsed() < Duration::from_secs(10), "{st}");
        std::thread::sleep(Duration::from_millis(100));
    };
    assert_eq!(st["seeds"], 4);
    let left = st["left"].as_array().expect("left");
    assert!(
        left.iter()
            .any(|s| s["seed"] == 0 && s["trials_recorded"].as_u64() >= Some(2)),
        "seed 0 interrupted with its trials: {st}"
    );

    // The same command resumes it and runs the rest.
    let o = faber(&study_args(&local_s, &["--jobs", "2"]));
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stdout).contains("4 of 4 seeds done"),
        "{}",
        text(&o.stdout)
    );
    let log0 = std::fs::read_to_string(local.join("seed-0/task.log")).expect("log");
    assert!(log0.contains("resuming from its checkpoint"), "{log0}");

    // Again: nothing to do, nothing rewritten.
    let stamp = std::fs::metadata(local.join("seed-3/result.json"))
        .and_then(|m| m.modified())
        .expect("stamp");
    let o = faber(&study_args(&local_s, &[]));
    assert!(o.status.success(), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("all 4 seeds are done"),
        "{}",
        text(&o.stderr)
    );
    assert_eq!(
        std::fs::metadata(local.join("seed-3/result.json"))
            .and_then(|m| m.modified())
            .expect("stamp"),
        stamp
    );

    // Other options into the same folder: refused, nothing run.
    let o = faber(&[
        "study",
        "domains/tube_pull",
        "--seeds",
        "4",
        "--held-out",
        "5",
        "-o",
        &local_s,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(
        text(&o.stderr).contains("--held-out 1 there, 5 now"),
        "{}",
        text(&o.stderr)
    );

    // The report: its table, JSON and plots.
    let o = faber(&["study", "--report", &local_s, "--json"]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let doc = json(&o);
    assert_eq!(doc["summary"]["seeds"], 4);
    assert_eq!(doc["options"]["held_out"], 1);
    let md = std::fs::read_to_string(local.join("report.md")).expect("report.md");
    assert!(md.contains("| sim |"), "{md}");
    for plot in ["trials", "held_out", "curves", "causes", "wall"] {
        let svg = std::fs::read_to_string(local.join(format!("plots/{plot}.svg")))
            .unwrap_or_else(|e| panic!("{plot}: {e}"));
        assert!(
            svg.starts_with("<svg") && svg.trim_end().ends_with("</svg>"),
            "{plot}"
        );
    }
    let curves = std::fs::read_to_string(local.join("plots/curves.svg")).expect("curves");
    assert!(
        curves.contains("hs, median over seeds") && curves.contains("hg, median over seeds"),
        "{curves}"
    );

    // Its `--json` documents (issue 26: one document each; `json.rs`
    // checks the failures): the run with nothing left to do, `--status`,
    // and a seed's learning replayed from its checkpoint (no physics).
    let v = crate::json::doc("study", &study_args(&local_s, &["--json"]), 0);
    assert_eq!(v["mode"], "run", "{v}");
    let v = crate::json::doc("study", &["study", "--status", &local_s, "--json"], 0);
    assert_eq!(v["done"], serde_json::json!([0, 1, 2, 3]), "{v}");
    let learned0 = local.join("seed-0/learned.fab");
    let domain = std::fs::canonicalize(workspace_root().join("domains/tube_pull/tube_pull.fab"))
        .expect("the domain");
    let (domain_s, learned_s) = (domain.display().to_string(), learned0.display().to_string());
    let v = crate::json::doc(
        "learn",
        &[
            "learn", &domain_s, "--seed", "0", "-o", &learned_s, "--resume", "--json",
        ],
        0,
    );
    assert!(v["trials"].as_array().is_some_and(|t| !t.is_empty()), "{v}");
    assert_eq!(v["files"]["learned"], learned_s.as_str());
    assert_eq!(v["converged"], true);

    if !slurm_up() {
        return;
    }
    // The same study as a job array, with seed 2's task killed once it has
    // recorded two trials: its script requeues it, and it resumes.
    let cluster = dir.join("slurm");
    let cluster_s = cluster.display().to_string();
    let mut run = spawn(&study_args(&cluster_s, &["--slurm", "--wait"]));
    wait_for_trials(&cluster, 2, 2, Duration::from_secs(240));
    let pid = task_pid(&cluster, 2).expect("seed 2's task holds its lock");
    kill(&pid.to_string());
    let status = faber(&["study", "--status", &cluster_s]);
    assert!(
        text(&status.stdout).contains("study "),
        "{}",
        text(&status.stdout)
    );
    let start = Instant::now();
    let out = loop {
        if let Some(s) = run.try_wait().expect("wait") {
            break s;
        }
        assert!(
            start.elapsed() < Duration::from_secs(300),
            "the Slurm study did not finish in 300 s"
        );
        std::thread::sleep(Duration::from_millis(200));
    };
    let mut stderr = String::new();
    if let Some(mut e) = run.stderr.take() {
        use std::io::Read;
        let _ = e.read_to_string(&mut stderr);
    }
    assert!(out.success(), "{stderr}");
    let jobs: Value = serde_json::from_str(
        &std::fs::read_to_string(cluster.join("slurm.json")).expect("slurm.json"),
    )
    .expect("jobs");
    let job = jobs[0]["id"].as_str().expect("a job id").to_string();
    let task_out =
        std::fs::read_to_string(cluster.join(format!("slurm/{job}_2.out"))).expect("task output");
    assert!(task_out.contains("requeued"), "{task_out}");
    assert!(
        task_out.contains("resuming from its checkpoint"),
        "{task_out}"
    );
    for seed in 0..SEEDS {
        let (a, b) = (result(&local, seed), result(&cluster, seed));
        assert!(a.same_run(&b), "seed {seed}: {a:?}\n{b:?}");
        assert_eq!(
            learned(&local, seed),
            learned(&cluster, seed),
            "seed {seed}"
        );
    }
}

#[test]
fn a_slurm_task_that_keeps_failing_is_reported_after_three_attempts() {
    if !slurm_up() {
        return;
    }
    let dir = temp("study-fails");
    let domain = crate::common::variant_domain(&dir, "tube_pull", "tube_fails", &[]);
    let file = domain.join("tube_fails.fab");
    let study = dir.join("study");
    let (domain_s, study_s) = (domain.display().to_string(), study.display().to_string());
    // Submitted held, so that the domain is edited before any task runs:
    // every attempt then finds it changed since the study began.
    let o = faber(&[
        "study",
        &domain_s,
        "--seeds",
        "1",
        "--held-out",
        "1",
        "-o",
        &study_s,
        "--slurm",
        "--sbatch=--hold",
        "--json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let job = json(&o)["job"].as_str().expect("a job id").to_string();
    let source = std::fs::read_to_string(&file).expect("the domain");
    let edited = source.replace(
        "tool hook_w5 = right_hook(0.075, 0.02);",
        "tool hook_w5 = right_hook(0.075, 0.021);",
    );
    assert_ne!(edited, source);
    std::fs::write(&file, edited).expect("edited");
    let released = Command::new("scontrol")
        .args(["release", &job])
        .status()
        .expect("scontrol runs");
    assert!(released.success());
    let start = Instant::now();
    loop {
        let q = Command::new("squeue")
            .args(["-h", "-j", &job, "-o", "%i"])
            .output()
            .expect("squeue runs");
        if q.stdout.is_empty() {
            break;
        }
        assert!(
            start.elapsed() < Duration::from_secs(180),
            "job {job} still queued after 180 s"
        );
        std::thread::sleep(Duration::from_millis(250));
    }
    let failed: Value = serde_json::from_str(
        &std::fs::read_to_string(study.join("seed-0/failed.json")).expect("failed.json"),
    )
    .expect("json");
    assert_eq!(failed["attempt"], 3, "{failed}");
    assert!(
        failed["reason"]
            .as_str()
            .is_some_and(|r| r.contains("has changed since the study began")),
        "{failed}"
    );
    let out = std::fs::read_to_string(study.join(format!("slurm/{job}_0.out"))).expect("output");
    assert_eq!(out.matches("requeued").count(), 2, "{out}");
    let st = faber(&["study", "--status", &study_s, "--json"]);
    assert_eq!(st.status.code(), Some(1), "a failed seed is a finding");
    assert_eq!(json(&st)["failed"][0]["seed"], 0);
}

#[test]
fn a_study_measures_the_transfer_gap_when_asked() {
    let dir = temp("study-transfer");
    let out = dir.join("t");
    let out_s = out.display().to_string();
    let o = faber(&[
        "study",
        "domains/tube_pull",
        "--seeds",
        "1",
        "--held-out",
        "1",
        "--transfer",
        "-o",
        &out_s,
        "--json",
    ]);
    assert!(o.status.success(), "{}", text(&o.stderr));
    let doc = json(&o);
    let t = &doc["summary"]["transfer"];
    assert_eq!(t["world"], "sim-gap", "{doc}");
    assert_eq!(
        (t["runs"].as_u64(), t["scenes"].as_u64()),
        (Some(1), Some(1))
    );
    for k in ["first_in_sim", "first_in_last", "final_in_last"] {
        let r = t[k].as_f64().expect("a rate");
        assert!((0.0..=1.0).contains(&r), "{k} {r}");
    }
    let seed: Value = serde_json::from_str(
        &std::fs::read_to_string(out.join("seed-0/result.json")).expect("result"),
    )
    .expect("json");
    assert_eq!(seed["transfer"]["scenes"], 1);
    // Without --transfer into the same folder: other options, refused.
    let o = faber(&[
        "study",
        "domains/tube_pull",
        "--seeds",
        "1",
        "--held-out",
        "1",
        "-o",
        &out_s,
    ]);
    assert_eq!(o.status.code(), Some(2));
    assert!(text(&o.stderr).contains("the transfer gap measured there, not measured now"));
}
