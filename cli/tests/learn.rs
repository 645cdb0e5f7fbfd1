//! `faber learn` end to end on the paper's domain: it converges to an hs
//! whose cube and hook literals share `Side` and `End`, the output passes
//! `faber check`, `faber fmt --check` and `faber test` (its negatives no
//! literal separates marked `unexplained`), the same seed gives the same
//! hypothesis file and trial log byte for byte, and a run killed at several
//! points and resumed ends with exactly what an uninterrupted run writes;
//! the timeline shows each trial's scene, place, tool and changes under a
//! legend of its colours, and the table's rows align with its header.

use crate::common::{faber, temp, text, twin_domain, variant_domain};
use faber_tests::workspace_root;
use std::path::{Path, PathBuf};
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// A temporary path as an argument (temporary folders have UTF-8 names).
fn arg(p: &Path) -> &str {
    p.to_str().expect("a UTF-8 temporary path")
}

/// `faber learn` on tube_pull with seed 7, writing `out`, started and not
/// waited for (unlike [`crate::common::faber`]), so that it can be killed.
fn learn(out: &Path, resume: bool) -> Child {
    spawn_learn(out, resume, &["--seed", "7"])
}

/// `faber learn` on tube_pull with the options `opts`, writing `out`.
fn spawn_learn(out: &Path, resume: bool, opts: &[&str]) -> Child {
    let mut c = Command::new(env!("CARGO_BIN_EXE_faber"));
    c.current_dir(workspace_root())
        .args(["learn", "domains/tube_pull"])
        .args(opts)
        .arg("-o")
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
    kill_run_after(learn(out, resume), out, trials);
}

fn kill_run_after(mut child: Child, out: &Path, trials: usize) {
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
    let a_dir = temp("learn-a");
    let a = a_dir.join("tool_pose.fab");
    let status = learn(&a, false).wait().expect("faber learn");
    assert!(status.success(), "the run converges (exit 0): {status}");
    let learned = std::fs::read_to_string(&a).expect("the hypothesis is written");
    for lit in [
        "in_tube_side(Cube, Tube, Side)",
        "in_tube_side(Hook, Tube, Side)",
        "in_tube_end(Cube, Tube, End)",
        "in_tube_end(Hook, Tube, End)",
        "attached_side(Handle, Hook, Side)",
        "touching(Hook, Cube, back)",
    ] {
        assert!(learned.contains(lit), "hs has {lit}:\n{learned}");
    }
    let check = faber(&["check", arg(&a)]);
    assert!(
        check.status.success(),
        "faber check passes on the learned file: {}",
        text(&check.stderr)
    );
    let fmt = faber(&["fmt", "--check", arg(&a)]);
    assert!(
        fmt.status.success(),
        "the learned file is in the formatter's layout: {}",
        text(&fmt.stdout)
    );

    // Cumulative learning, started from the learned file: a run refines
    // it only as the scene proves it wrong. From seed 7's file, seed 8 can
    // only generalise hs (a positive drops literals, it adds none) and
    // leaves hg as it is (no negative); from that file, seed 9 only
    // confirms it (examples added, hg and hs unchanged).
    let from = |seed: &str, from: &Path, out: &Path| {
        let o = faber(&[
            "learn",
            "domains/tube_pull",
            "--seed",
            seed,
            "--from",
            arg(from),
            "-o",
            arg(out),
        ]);
        assert!(
            o.status.success(),
            "the run from {} converges: {}\n{}",
            from.display(),
            o.status,
            text(&o.stderr)
        );
        table_aligns(&text(&o.stdout));
        let diff = faber(&["diff", "--json", arg(from), arg(out)]);
        serde_json::from_slice::<serde_json::Value>(&diff.stdout).expect("faber diff --json")
    };
    timeline_is_drawn(&a, "hook_n3");
    let c = a_dir.join("refined.fab");
    let refined = from("8", &a, &c);
    let shown = refined.to_string();
    assert!(shown.contains("examples"), "examples were added: {shown}");
    let e = a_dir.join("again.fab");
    let again = from("9", &c, &e);
    let shown = again.to_string();
    assert!(shown.contains("examples"), "examples were added: {shown}");
    let plain = text(&faber(&["diff", arg(&c), arg(&e)]).stdout);
    assert!(
        !plain.contains("hg") && !plain.contains("hs"),
        "hg and hs are unchanged: {plain}"
    );
    let plain = text(&faber(&["diff", arg(&a), arg(&c)]).stdout);
    assert!(!plain.contains("hg"), "hg is unchanged: {plain}");
    let added = plain
        .lines()
        .skip_while(|l| !l.trim_start().starts_with("hs:"))
        .skip(1)
        .take_while(|l| l.trim_start().starts_with(['+', '-']))
        .filter(|l| l.trim_start().starts_with('+'))
        .count();
    assert_eq!(added, 0, "hs only loses literals: {plain}");

    // Killed after 2 trials, resumed, killed again after 5, resumed to the
    // end: the same file and log as the uninterrupted run.
    let b_dir = temp("learn-b");
    let b = b_dir.join("tool_pose.fab");
    kill_after(&b, false, 2);
    kill_after(&b, true, 5);
    let status = learn(&b, true).wait().expect("faber learn --resume");
    assert!(status.success(), "the resumed run converges: {status}");
    assert_eq!(
        std::fs::read_to_string(&b).expect("written"),
        learned,
        "a resumed run writes the same hypothesis file"
    );
    assert_eq!(log(&b), log(&a), "and the same trial log");
    let timeline = |out: &Path| std::fs::read_to_string(out.with_extension("timeline.svg"));
    assert_eq!(
        timeline(&b).expect("the timeline"),
        timeline(&a).expect("the timeline"),
        "and the same timeline"
    );
    let _ = std::fs::remove_dir_all(&a_dir);
    let _ = std::fs::remove_dir_all(&b_dir);
}

/// The timeline beside `out` parses as SVG and shows what the table does:
/// the teacher's tool (`teacher`, as the domain names it) in trial 1, the
/// places with their underscores, a change of hs in `faber diff`'s words,
/// one sketch of the scene for every trial that solved a pose (and a note
/// for any that did not), and a legend entry for every colour.
fn timeline_is_drawn(out: &Path, teacher: &str) {
    let svg = std::fs::read_to_string(out.with_extension("timeline.svg")).expect("the timeline");
    let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}:\n{svg}"));
    let text_of = |n: roxmltree::Node| -> String {
        n.descendants()
            .filter(|x| x.is_text() && x.parent().is_some_and(|p| p.tag_name().name() != "title"))
            .filter_map(|x| x.text())
            .collect::<Vec<_>>()
            .join("\n")
    };
    let class = |c: &str| -> Vec<roxmltree::Node> {
        doc.descendants()
            .filter(|n| n.attribute("class") == Some(c))
            .collect()
    };
    let trials = class("trial");
    assert!(trials.len() >= 5, "a box a trial: {svg}");
    let first = text_of(trials[0]);
    assert!(
        first.contains("trial 1") && first.contains(teacher),
        "trial 1 shows the teacher's {teacher}: {first}"
    );
    let all = text_of(doc.root());
    assert!(
        !all.contains("right-back") && !all.contains("left-front"),
        "{all}"
    );
    assert!(
        ["right_back", "right_front", "left_back", "left_front"]
            .iter()
            .any(|p| all.contains(p)),
        "the places as the domain writes them: {all}"
    );
    assert!(
        all.contains("hs ~ ") || all.contains("hs - "),
        "a change of hs in faber diff's words: {all}"
    );
    for key in ["positive:", "negative:", "no example:", "tube", "the cube"] {
        assert!(
            class("legend").iter().any(|l| text_of(*l).contains(key)),
            "the legend says {key}: {svg}"
        );
    }
    for t in &trials {
        let sketches = t
            .descendants()
            .filter(|n| n.attribute("class") == Some("sketch"))
            .count();
        let unsolved = text_of(*t).contains("no pose solved");
        assert_eq!(
            sketches + usize::from(unsolved),
            1,
            "one scene a trial: {}",
            text_of(*t)
        );
    }
    assert!(
        class("sketch").len() >= 2,
        "the trials' scenes are drawn: {svg}"
    );
}

/// The learn table's rows align with its header: every row's label and
/// changes start where the header's do, and no line runs past 160
/// characters (long changes are wrapped under the changes column).
fn table_aligns(table: &str) {
    let mut lines = table.lines();
    let header = lines.next().expect("the header");
    let label = header.find("label").expect("a label column");
    let changes = header.find("changes").expect("a changes column");
    for line in lines.take_while(|l| !l.starts_with("sim")) {
        assert!(line.chars().count() <= 160, "a long line: {line}");
        if line.trim_start().starts_with(|c: char| c.is_ascii_digit()) {
            let at = |i: usize| line.get(i - 2..i).unwrap_or_default();
            assert_eq!(at(label), "  ", "the label column: {line}\n{header}");
            assert_eq!(at(changes), "  ", "the changes column: {line}\n{header}");
            assert!(
                !line[label..].starts_with(' ') && !line[changes..].starts_with(' '),
                "misaligned:\n{header}\n{line}"
            );
        } else {
            assert!(
                line.get(..changes).is_some_and(|l| l.trim().is_empty()),
                "a wrapped line starts under the changes column:\n{header}\n{line}"
            );
        }
    }
}

/// The checkpoint's trials, as JSON.
fn checkpoint(out: &Path) -> Vec<serde_json::Value> {
    let mut p = out.as_os_str().to_owned();
    p.push(".checkpoint.json");
    let text = std::fs::read_to_string(PathBuf::from(p)).expect("a checkpoint");
    let v: serde_json::Value = serde_json::from_str(&text).expect("JSON");
    v["trials"].as_array().expect("trials").clone()
}

#[test]
fn fit_tries_the_carried_guesses_before_it_spends_a_trial_with_no_tool() {
    // Seed 6: after the first positive at right_back, the cube goes to
    // left_back. The trial's first guess keeps the hook's side (`right`),
    // and no offered tool can then be placed: under `carry` trial 3 runs no
    // tool (no example). Under `fit` the learner tries the next guesses
    // before the robot acts, and trial 3 runs a left hook, a positive that
    // shares `Side` between the cube and the hook.
    let dir = temp("learn-fit");
    let trial3 = |experiments: &str| {
        let out = dir.join(format!("{experiments}.fab"));
        let child = spawn_learn(&out, false, &["--seed", "6", "--experiments", experiments]);
        kill_run_after(child, &out, 2);
        let trials = checkpoint(&out);
        let t = trials
            .iter()
            .find(|t| t["trial"] == 3)
            .unwrap_or_else(|| panic!("trial 3 under {experiments}: {trials:?}"))
            .clone();
        assert_eq!(t["place"], "left_back", "{experiments}: {t}");
        t
    };
    let carry = trial3("carry");
    assert!(
        carry["outcome"]["tool"].is_null(),
        "carry: no tool fits: {carry}"
    );
    assert!(carry["label"].is_null(), "carry: no example: {carry}");
    let fit = trial3("fit");
    let tool = fit["outcome"]["tool"].as_str().expect("fit: a tool");
    assert!(tool.starts_with("hook_"), "{fit}");
    assert_eq!(fit["label"], "positive", "{fit}");
    assert!(
        fit["hs_change"]
            .to_string()
            .contains("in_tube_side(Hook, Tube, Side)"),
        "the positive generalises the side: {fit}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_demonstration_recorded_in_simulation_checks_and_names_the_placed_tool() {
    let dir = temp("learn-demo");
    let file = dir.join("left.fab");
    let out = faber(&[
        "demo",
        "domains/tube_pull",
        "--tool",
        "hook_n4",
        "--place",
        "left_back",
        "--pose",
        "-0.015,0.562,0",
        "-o",
        arg(&file),
    ]);
    assert!(out.status.success(), "faber demo: {}", text(&out.stderr));
    let demo = std::fs::read_to_string(&file).expect("written");
    assert!(
        demo.contains("action position_tool(hook_n4, hook_n4_handle, cube);"),
        "{demo}"
    );
    assert!(
        demo.contains("hook_n4_hook: ("),
        "the placed tool is seen: {demo}"
    );
    let check = faber(&["check", arg(&file)]);
    assert!(
        check.status.success(),
        "faber check: {}",
        text(&check.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_file_learned_from_another_domains_file_checks() {
    // The domain copied with its teacher's state renamed: the examples the
    // shipped hypothesis names `teacher_placed` are written in full.
    let dir = temp("learn-other");
    let root = workspace_root();
    let source = std::fs::read_to_string(root.join("domains/tube_pull/tube_pull.fab"))
        .expect("the domain")
        .replace("teacher_placed", "seen_placed")
        .replace("module tube_pull;", "module tube_other;");
    std::fs::create_dir_all(dir.join("other")).expect("dir");
    std::fs::create_dir_all(dir.join("robots")).expect("dir");
    std::fs::copy(
        root.join("domains/robots/baxter_left_arm.urdf"),
        dir.join("robots/baxter_left_arm.urdf"),
    )
    .expect("the robot");
    let domain = dir.join("other/tube_other.fab");
    std::fs::write(&domain, source).expect("written");
    let out = dir.join("other/out/tool_pose.fab");
    let from = root.join("domains/tube_pull/expected/final.fab");
    let run = faber(&[
        "learn",
        arg(&domain),
        "--seed",
        "3",
        "--from",
        arg(&from),
        "-o",
        arg(&out),
    ]);
    assert!(
        run.status.code().is_some_and(|c| c <= 1),
        "{}",
        text(&run.stderr)
    );
    let learned = std::fs::read_to_string(&out).expect("the learned file");
    assert!(!learned.contains("teacher_placed"), "{learned}");
    let check = faber(&["check", arg(&out)]);
    assert!(check.status.success(), "{}", text(&check.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn what_the_learner_cannot_explain_is_marked_and_faber_test_names_it() {
    // push_channel without `std::fit` (seed 3): no literal says that a
    // tool sits square on the block, so the sim-gap negative of trial 8
    // (the spatula pushed off centre) is covered by hs and hg. The file
    // marks it and `faber test` passes naming it; without the mark, it
    // fails on it.
    let dir = temp("learn-marks");
    let domain = variant_domain(
        &dir,
        "push_channel",
        "push_nofit",
        &[("use std::fit;\n", "")],
    );
    let a = dir.join("tool_pose.fab");
    let run = faber(&["learn", arg(&domain), "--seed", "3", "-o", arg(&a)]);
    assert!(
        run.status.success(),
        "the run converges (exit 0): {}",
        text(&run.stderr)
    );
    let learned = std::fs::read_to_string(&a).expect("the hypothesis is written");
    let reason =
        "unexplained \"no literal separates it from the positives (covered by hs and hg)\"";
    assert_eq!(learned.matches(reason).count(), 1, "{learned}");
    let test = faber(&["test", arg(&a)]);
    let out = text(&test.stdout);
    assert!(test.status.success(), "faber test passes: {out}");
    assert!(
        out.contains(&format!(
            "12 examples: 11 agree with their labels, 1 disagrees as marked unexplained ({}: example 8)",
            a.display()
        )),
        "{out}"
    );
    let unmarked = dir.join("unmarked.fab");
    std::fs::write(&unmarked, learned.replace(&format!(" {reason}"), "")).expect("written");
    let test = faber(&["test", arg(&unmarked)]);
    let out = text(&test.stdout);
    assert_eq!(test.status.code(), Some(1), "unmarked, it fails: {out}");
    assert!(
        out.contains("12 examples: 1 disagrees with its label"),
        "{out}"
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_run_that_cannot_keep_what_it_learns_is_refused_before_its_first_trial() {
    let dir = temp("learn-refused");
    let run = |out: &Path, extra: &[&str]| {
        let mut args = vec!["learn", "domains/tube_pull", "--seed", "7", "-o", arg(out)];
        args.extend_from_slice(extra);
        faber(&args)
    };
    // The output is a folder.
    let folder = dir.join("out.fab");
    std::fs::create_dir_all(&folder).expect("dir");
    let o = run(&folder, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("is a folder"),
        "{}",
        text(&o.stderr)
    );
    assert!(
        !text(&o.stderr).contains("running the physics"),
        "refused before any trial"
    );
    // A read-only checkpoint is refused, not replaced.
    let out = dir.join("ro.fab");
    let cp = dir.join("ro.fab.checkpoint.json");
    std::fs::write(&cp, "{}").expect("written");
    let mut perms = std::fs::metadata(&cp).expect("meta").permissions();
    perms.set_readonly(true);
    std::fs::set_permissions(&cp, perms).expect("read-only");
    let o = run(&out, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(text(&o.stderr).contains("read-only"), "{}", text(&o.stderr));
    assert_eq!(std::fs::read_to_string(&cp).expect("kept"), "{}");
    // An output another run holds (its lock names a live process: this
    // test's own) is refused.
    let held = dir.join("held.fab");
    std::fs::write(dir.join("held.fab.lock"), std::process::id().to_string()).expect("lock");
    let o = run(&held, &[]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("another `faber learn`"),
        "{}",
        text(&o.stderr)
    );
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_resume_from_another_domains_checkpoint_is_a_usage_error() {
    // A checkpoint recorded from a domain whose digest differs (its
    // provenance edited to another digest) is refused on resume, exit 2.
    let dir = temp("learn-provenance");
    let out = dir.join("tool_pose.fab");
    kill_after(&out, false, 1);
    let cp = PathBuf::from(format!("{}.checkpoint.json", out.display()));
    let text_cp = std::fs::read_to_string(&cp).expect("a checkpoint");
    let mut v: serde_json::Value = serde_json::from_str(&text_cp).expect("json");
    assert!(
        v["provenance"]["domain"].is_string(),
        "the checkpoint records its domain: {v}"
    );
    v["provenance"]["domain"] = serde_json::Value::String("0000000000000000".into());
    std::fs::write(&cp, v.to_string()).expect("written");
    let o = faber(&[
        "learn",
        "domains/tube_pull",
        "--seed",
        "7",
        "-o",
        arg(&out),
        "--resume",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    assert!(
        text(&o.stderr).contains("another domain"),
        "{}",
        text(&o.stderr)
    );
    // And a wrong seed is a usage error too, not "did not converge".
    v["provenance"] = serde_json::Value::Null;
    std::fs::write(&cp, v.to_string()).expect("written");
    let o = faber(&[
        "learn",
        "domains/tube_pull",
        "--seed",
        "8",
        "-o",
        arg(&out),
        "--resume",
    ]);
    assert_eq!(o.status.code(), Some(2), "{}", text(&o.stderr));
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn push_channel_converges_centred_on_the_block_and_its_file_passes_faber_test() {
    // The domain's own learning block (seed 1): the stick and the spatula
    // push the block out; `std::fit`'s `aligned` keeps the handle square on
    // the block's face, so a hook (whose hook would reach into a wall) is
    // never placed.
    let run = learn_shipped("push_channel");
    let (table, learned) = (&run.table, &run.learned);
    assert!(table.contains("sim: 4 trials, converged"), "{table}");
    assert!(!table.contains(" hook_"), "no hook is tried: {table}");
    let hs = run.hs();
    assert!(hs.contains("aligned(Handle, Block)"), "{learned}");
    assert!(hs.contains("touching(Handle, Block, front)"), "{learned}");
    run.faber_test_says("all agree with their labels");
}

/// A shipped domain's own learning block (`domains/NAME`, its seed), learned
/// into a folder of its own, which it removes when dropped; the run must
/// converge.
struct Learned {
    dir: PathBuf,
    out: PathBuf,
    table: String,
    learned: String,
}

fn learn_shipped(name: &str) -> Learned {
    let dir = temp(&format!("learn-{name}"));
    let out = dir.join(format!("{name}.fab"));
    let run = faber(&["learn", &format!("domains/{name}"), "-o", arg(&out)]);
    assert!(run.status.success(), "converges: {}", text(&run.stderr));
    let learned = std::fs::read_to_string(&out).expect("the learned file");
    Learned {
        table: text(&run.stdout),
        learned,
        dir,
        out,
    }
}

impl Learned {
    /// The learned file from its hs on.
    fn hs(&self) -> &str {
        &self.learned[self.learned.find("hs:").expect("an hs")..]
    }

    /// `faber test` on the learned file passes and says `line`.
    fn faber_test_says(&self, line: &str) {
        let test = faber(&["test", arg(&self.out)]);
        let out = text(&test.stdout);
        assert!(test.status.success(), "{out}");
        assert!(out.contains(line), "{out}");
    }
}

impl Drop for Learned {
    fn drop(&mut self) {
        let _ = std::fs::remove_dir_all(&self.dir);
    }
}

#[test]
fn side_drag_learns_turned_hooks_that_drag_the_cube_sideways_and_its_file_passes_faber_test() {
    // The domain's own learning block (seed 1): tools lying and placed at
    // the teacher's yaw 270, dragged out of the slot with `slide`. The left
    // hooks serve the back places and the right hooks the front ones; the
    // stick and the 8 cm hook cannot be placed and are never taken.
    let run = learn_shipped("side_drag");
    let (table, learned) = (&run.table, &run.learned);
    assert!(table.contains("sim: 10 trials, converged"), "{table}");
    assert!(table.contains("sim-gap: 6 trials, converged"), "{table}");
    for never in [" stick ", " hook_l8 "] {
        assert!(!table.contains(never), "{never} is never taken: {table}");
    }
    assert!(run.hs().contains("touching(Hook, Cube, left)"), "{learned}");
    // Every pose the trials ran was at the teacher's yaw, but those of
    // trial 7: no offered tool fit at 270, so the experiment turned the
    // right hook to 90 (the arm reaches the pose), and the hand met the
    // slot: a negative no literal separates, marked as such.
    let turned: Vec<&str> = table
        .lines()
        .filter(|l| l.contains("turned to yaw"))
        .collect();
    assert_eq!(turned.len(), 1, "{table}");
    assert!(turned[0].trim_start().starts_with("7  sim "), "{table}");
    assert!(turned[0].contains("turned to yaw 90"), "{table}");
    let log: serde_json::Value = serde_json::from_str(
        &std::fs::read_to_string(run.dir.join("side_drag.fab.log.json")).expect("the trial log"),
    )
    .expect("JSON");
    let mut yaws: Vec<(u64, f64)> = vec![];
    for t in log.as_array().expect("trials") {
        let n = t["trial"].as_u64().unwrap_or(0);
        for r in t["outcome"]["repeats"].as_array().into_iter().flatten() {
            if let Some(y) = r["pose"][2].as_f64() {
                yaws.push((n, y));
            }
        }
    }
    assert!(yaws.len() >= 40, "{yaws:?}");
    for (trial, yaw) in &yaws {
        let want = if *trial == 7 { 90.0 } else { 270.0 };
        assert!((yaw - want).abs() < 1e-9, "trial {trial}: {yaws:?}");
    }
    run.faber_test_says(
        "15 examples: 14 agree with their labels, 1 disagrees as marked unexplained",
    );
}

#[test]
fn deep_tube_keeps_what_the_teachers_handle_reached_and_its_file_passes_faber_test() {
    // The domain's own learning block (seed 1), with `std::reach`: the
    // teacher's long handle reaches out of the tube's front end, so hs
    // keeps `reaches_out(Handle, Tube)`, and the solver, keeping the most
    // literals, takes a handle that reaches out where one is offered.
    let run = learn_shipped("deep_tube");
    let (table, learned) = (&run.table, &run.learned);
    assert!(table.contains("sim: 6 trials, converged"), "{table}");
    assert!(table.contains("sim-gap: 9 trials, converged"), "{table}");
    assert!(run.hs().contains("reaches_out(Handle, Tube)"), "{learned}");
    run.faber_test_says("14 examples: all agree with their labels");
}

#[test]
fn a_trial_whose_look_doubted_a_tool_says_so_and_does_not_pick_it_up() {
    // The twin domain, seed 1: in trial 4 (right_front) the README's run
    // takes hook_n3; here perception cannot tell it from hook_w5, leaves
    // both out, and another hook is taken; the row says so, and so does
    // the trial log.
    let dir = temp("learn-twin");
    let domain = twin_domain(&dir);
    let out = dir.join("twin.fab");
    let run = faber(&["learn", arg(&domain), "-o", arg(&out)]);
    assert!(run.status.success(), "{}", text(&run.stderr));
    let table = text(&run.stdout);
    let doubted: Vec<&str> = table
        .lines()
        .filter(|l| l.contains("perception in doubt, left out: hook_n3, hook_w5"))
        .collect();
    assert!(!doubted.is_empty(), "{table}");
    for row in &doubted {
        let tool = row.split_whitespace().nth(3).unwrap_or("");
        assert!(tool != "hook_n3" && tool != "hook_w5", "{row}");
    }
    let log = std::fs::read_to_string(dir.join("twin.fab.log.json")).expect("the trial log");
    assert!(log.contains("is named with a margin of"), "{log}");
    let _ = std::fs::remove_dir_all(&dir);
}
