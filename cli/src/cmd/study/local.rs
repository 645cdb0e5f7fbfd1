//! A study run on this machine: the seeds not done yet, `jobs` at a time,
//! each a child process `faber study --task DIR --index I` whose output
//! goes to `DIR/seed-N/task.log` (appended, so an interrupted seed's log
//! keeps both attempts). A progress line names the seeds finished and
//! running; at the end, the summary table (or the JSON report).
//!
//! Interrupting the study (Ctrl-C) stops its children with it; their
//! checkpoints stay, and the same command resumes them.

use super::super::Exit;
use super::folder::{Folder, SeedState};
use crate::progress::{progress, progressln};
use std::io::IsTerminal;
use std::process::{Child, Command, Stdio};
use std::time::{Duration, Instant};

/// Runs the seeds of `folder` not done yet, `jobs` at once.
pub fn run(folder: &Folder, jobs: usize, json: bool) -> Result<Exit, Exit> {
    let exe = std::env::current_exe()
        .map_err(|e| super::super::usage(format!("cannot find faber's own binary: {e}")))?;
    let mut todo: Vec<u64> = vec![];
    for seed in folder.options.seed_list() {
        match folder.state(seed) {
            SeedState::Done => {}
            SeedState::Running(pid) => {
                return Err(super::super::usage(format!(
                    "seed {seed} of {} is being run by another process (pid {pid}): wait for it, or see `faber study --status {}`",
                    folder.dir.display(),
                    folder.dir.display()
                )));
            }
            SeedState::Failed(_) | SeedState::Left { .. } => todo.push(seed),
        }
    }
    let total = folder.options.seeds as usize;
    let already = total - todo.len();
    if todo.is_empty() {
        progressln!("study {}: all {total} seeds are done", folder.dir.display());
    } else {
        progressln!(
            "study {}: {} seeds to run ({already} done), {} at a time",
            folder.dir.display(),
            todo.len(),
            jobs.min(todo.len())
        );
    }
    // Each seed's run parallelises its repeats and held-out scenes
    // (rayon); `jobs` of them share the cores (2 seeds with a thread each
    // took 14 % less time here than with two each, 19.4 s against 22.6 s,
    // debug: idle rayon threads spin).
    let cores = std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get);
    let threads = std::env::var("RAYON_NUM_THREADS")
        .unwrap_or_else(|_| (cores / jobs.max(1)).max(1).to_string());
    let tty = std::io::stderr().is_terminal();
    let start = Instant::now();
    let mut queue = todo.into_iter();
    let mut running: Vec<(u64, Child, Instant)> = vec![];
    let mut finished = 0usize;
    let mut failed: Vec<u64> = vec![];
    let mut last_running: Vec<u64> = vec![];
    loop {
        while running.len() < jobs
            && let Some(seed) = queue.next()
        {
            let dir = folder.seed_dir(seed);
            std::fs::create_dir_all(&dir)
                .map_err(|e| super::super::usage(faber_driver::io_message(&dir, &e)))?;
            let log = std::fs::OpenOptions::new()
                .create(true)
                .append(true)
                .open(dir.join("task.log"))
                .map_err(|e| super::super::usage(faber_driver::io_message(&dir, &e)))?;
            let err = log
                .try_clone()
                .map_err(|e| super::super::usage(e.to_string()))?;
            let child = Command::new(&exe)
                .arg("study")
                .arg("--task")
                .arg(&folder.dir)
                .arg("--index")
                .arg((seed - folder.options.first).to_string())
                .env("RAYON_NUM_THREADS", &threads)
                .stdin(Stdio::null())
                .stdout(log)
                .stderr(err)
                .spawn()
                .map_err(|e| super::super::usage(format!("cannot start {}: {e}", exe.display())))?;
            running.push((seed, child, Instant::now()));
        }
        if running.is_empty() {
            break;
        }
        let mut k = 0;
        while k < running.len() {
            match running[k].1.try_wait() {
                Ok(Some(status)) => {
                    let (seed, _, began) = running.remove(k);
                    finished += 1;
                    let ok = status.success() && folder.result(seed).is_some();
                    if !ok {
                        failed.push(seed);
                    }
                    if tty {
                        progress!("\r{:78}\r", "");
                    }
                    progressln!(
                        "seed {seed}: {} ({:.0} s)",
                        if ok {
                            "done".to_string()
                        } else {
                            match folder.state(seed) {
                                SeedState::Failed(why) => format!("failed: {why}"),
                                _ => format!("failed ({status})"),
                            }
                        },
                        began.elapsed().as_secs_f64()
                    );
                }
                Ok(None) => k += 1,
                Err(e) => {
                    let (seed, _, _) = running.remove(k);
                    failed.push(seed);
                    progressln!("seed {seed}: lost: {e}");
                }
            }
        }
        let now: Vec<u64> = running.iter().map(|(s, _, _)| *s).collect();
        let names: Vec<String> = now.iter().map(u64::to_string).collect();
        let line = format!(
            "{}/{total} seeds done, running {} ({:.0} s)",
            already + finished - failed.len(),
            if names.is_empty() {
                "none".to_string()
            } else {
                names.join(", ")
            },
            start.elapsed().as_secs_f64()
        );
        // On a terminal the line is rewritten twice a second; to a file, a
        // line when what runs changes.
        if tty {
            progress!("\r{line:78}");
        } else if now != last_running && !now.is_empty() {
            progressln!("{line}");
        }
        last_running = now;
        std::thread::sleep(Duration::from_millis(if tty { 500 } else { 200 }));
    }
    if tty {
        progress!("\r{:78}\r", "");
    }
    super::report::summary(folder, json);
    if !failed.is_empty() {
        eprintln!(
            "faber: {} of {total} seeds failed ({}): see DIR/seed-N/task.log; the same command retries them",
            failed.len(),
            failed
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", ")
        );
        return Ok(Exit::Finding);
    }
    Ok(Exit::Ok)
}
