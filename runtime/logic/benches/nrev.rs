//! Naive reverse of 30 elements: faber's LIPS beside SWI-Prolog's, in one run.
//!
//! `cargo bench -p faber-logic --bench nrev` loads
//! `bench/data/prolog/nrev.pl` (or `$FABER_NREV`), times
//! `loop_nrev(N, L)` minus `loop_dummy(N, L)` as the file's own `bench/1`
//! does (496 logical inferences per nrev30), and alternates with
//! `swipl -O -g 'bench(100000)' -t halt nrev.pl`, parsing SWI's printed LIPS.
//! Prints the medians and the ratio.
//!
//! Then the whole-process figures of the review's query,
//! `range(1, 30, L), loop_nrev(200000, L)` (99 million inferences), for
//! both systems in the same run: `/usr/bin/time` runs this bench's own
//! binary in child mode (`FABER_NREV_CHILD=N`: load, run the query once,
//! exit) and `swipl -O`, and the wall, user and system times and the peak
//! resident memory are printed side by side with their ratios. No
//! assertions: figures only.

use faber_logic::{Database, Options};
use std::process::Command;
use std::time::Instant;

fn nrev_path() -> String {
    std::env::var("FABER_NREV").unwrap_or_else(|_| {
        format!(
            "{}/../../bench/data/prolog/nrev.pl",
            env!("CARGO_MANIFEST_DIR")
        )
    })
}

fn time_query(db: &mut Database, goal: &str) -> f64 {
    let read = db.query_text(goal);
    let Some(q) = read.value else {
        eprintln!("cannot read {goal}: {:?}", read.diagnostics);
        return f64::NAN;
    };
    let opts = Options {
        max_steps: None,
        ..Options::default()
    };
    let t = Instant::now();
    let mut sols = db.solve(&q, opts, None);
    match sols.next() {
        Some(Ok(_)) => {}
        other => eprintln!("{goal}: unexpected {other:?}"),
    }
    t.elapsed().as_secs_f64()
}

/// LIPS of faber for `iters` nrev30 calls, in queries of `chunk` calls.
fn faber_lips(db: &mut Database, iters: u64, chunk: u64) -> f64 {
    let mut tn = 0.0;
    let mut td = 0.0;
    let mut done = 0;
    while done < iters {
        let n = chunk.min(iters - done);
        tn += time_query(db, &format!("range(1, 30, L), loop_nrev({n}, L)"));
        td += time_query(db, &format!("range(1, 30, L), loop_dummy({n}, L)"));
        done += n;
    }
    (496 * iters) as f64 / (tn - td)
}

fn swi_lips(path: &str, iters: u64) -> Option<f64> {
    let out = Command::new("swipl")
        .args(["-O", "-g", &format!("bench({iters})"), "-t", "halt", path])
        .output()
        .ok()?;
    let text = String::from_utf8_lossy(&out.stdout);
    let line = text.lines().find(|l| l.contains("LIPS="))?;
    let v = line.split("LIPS=").nth(1)?.split_whitespace().next()?;
    v.parse().ok()
}

fn median(mut v: Vec<f64>) -> f64 {
    v.sort_by(f64::total_cmp);
    v[v.len() / 2]
}

/// Child mode: one `loop_nrev(n, L)` query, nothing printed but errors.
fn child(path: &str, n: u64) {
    let Ok(text) = std::fs::read_to_string(path) else {
        eprintln!("nrev bench: cannot read {path}");
        std::process::exit(2);
    };
    let mut db = Database::new();
    db.consult_text(path, &text);
    let read = db.query_text(&format!("range(1, 30, L), loop_nrev({n}, L)"));
    let Some(q) = read.value else {
        std::process::exit(2);
    };
    let opts = Options {
        max_steps: None,
        ..Options::default()
    };
    let mut sols = db.solve(&q, opts, None);
    match sols.next() {
        Some(Ok(_)) => {}
        other => {
            eprintln!("loop_nrev({n}): {other:?}");
            std::process::exit(2);
        }
    }
}

/// `(wall s, user s, system s, peak KiB)` of a command under `/usr/bin/time`.
fn whole_process(cmd: &mut Command) -> Option<(f64, f64, f64, f64)> {
    let out = cmd.output().ok()?;
    let text = String::from_utf8_lossy(&out.stderr);
    let line = text.lines().rev().find(|l| l.starts_with("FABER_TIME "))?;
    let v: Vec<f64> = line
        .split_whitespace()
        .skip(1)
        .filter_map(|x| x.parse().ok())
        .collect();
    match v[..] {
        [e, u, s, m] => Some((e, u, s, m)),
        _ => None,
    }
}

/// The review's whole-process comparison, in this run.
fn whole_process_side_by_side(path: &str, n: u64) {
    let fmt = "FABER_TIME %e %U %S %M";
    let Ok(me) = std::env::current_exe() else {
        return;
    };
    let faber = whole_process(
        Command::new("/usr/bin/time")
            .args(["-f", fmt])
            .arg(&me)
            .env("FABER_NREV_CHILD", n.to_string()),
    );
    let goal = format!("range(1, 30, L), loop_nrev({n}, L)");
    let swi = whole_process(
        Command::new("/usr/bin/time")
            .args(["-f", fmt, "swipl", "-O", "-g", &goal, "-t", "halt", path]),
    );
    println!("whole process, {goal}:");
    println!("  system  wall s  user s  sys s  peak MiB");
    for (name, r) in [("faber", faber), ("swipl", swi)] {
        match r {
            Some((e, u, s, m)) => {
                println!("  {name:<6} {e:7.2} {u:7.2} {s:6.2} {:9.1}", m / 1024.0)
            }
            None => println!("  {name:<6} not measured (no /usr/bin/time or {name})"),
        }
    }
    if let (Some(f), Some(s)) = (faber, swi) {
        println!(
            "  faber/swipl: wall {:.2}x, user {:.2}x, peak memory {:.2}x",
            f.0 / s.0,
            f.1 / s.1,
            f.3 / s.3
        );
    }
}

fn main() {
    let path = nrev_path();
    if let Some(n) = std::env::var("FABER_NREV_CHILD")
        .ok()
        .and_then(|n| n.parse().ok())
    {
        child(&path, n);
        return;
    }
    let Ok(text) = std::fs::read_to_string(&path) else {
        eprintln!("nrev bench: cannot read {path} (set FABER_NREV)");
        return;
    };
    let mut db = Database::new();
    let r = db.consult_text(&path, &text);
    if !r.diagnostics.is_empty() {
        eprintln!("nrev.pl: {:?}", r.diagnostics);
    }
    let runs = 3;
    let (iters, chunk) = (100_000, 5_000);
    let mut faber = Vec::new();
    let mut swi = Vec::new();
    for i in 0..runs {
        let f = faber_lips(&mut db, iters, chunk);
        println!("run {}: faber {:.2} MLIPS", i + 1, f / 1e6);
        faber.push(f);
        match swi_lips(&path, iters) {
            Some(s) => {
                println!("run {}: swipl {:.2} MLIPS", i + 1, s / 1e6);
                swi.push(s);
            }
            None => println!("run {}: swipl not available", i + 1),
        }
    }
    let f = median(faber);
    println!("nrev30: faber median {:.2} MLIPS", f / 1e6);
    if !swi.is_empty() {
        let s = median(swi);
        println!("nrev30: swipl -O median {:.2} MLIPS", s / 1e6);
        println!("nrev30: ratio faber/swipl = {:.2}", f / s);
    }
    whole_process_side_by_side(&path, 200_000);
}
