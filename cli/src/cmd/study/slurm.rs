//! A study as one Slurm job array: `sbatch --array` of the seeds not done,
//! each array task running `faber study --task DIR --index I` through the
//! batch script `DIR/slurm/task.sh`. Tasks are submitted `--requeue`, so a
//! task that Slurm preempts or requeues (`scontrol requeue`) runs again
//! and resumes from its checkpoint; a task that fails is requeued by its
//! script while `SLURM_RESTART_COUNT` is below 2 (three attempts in all),
//! then left failed with its reason in `seed-N/failed.json`. The job ids
//! are kept in `DIR/slurm.json`; `squeue` tells which tasks still run.
//! Accounting (`sacct`) is not needed.

use super::super::Exit;
use super::folder::{Folder, SeedState};
use crate::progress::{progress, progressln};
use faber_driver::write_atomic;
use serde::{Deserialize, Serialize};
use std::io::IsTerminal;
use std::process::Command;
use std::time::{Duration, Instant};

/// A job array submitted for the study.
#[derive(Debug, Clone, Serialize, Deserialize)]
struct Job {
    /// Slurm's job id of the array.
    id: String,
    /// The seeds it runs.
    seeds: Vec<u64>,
    /// When (seconds since the Unix epoch).
    submitted: u64,
}

/// A task of the study in Slurm's queue.
#[derive(Debug, Clone, PartialEq)]
pub struct QueuedTask {
    /// `ARRAY_TASK` as Slurm names it (`12_3`).
    pub id: String,
    /// The task's seed.
    pub seed: u64,
    /// Its state (`RUNNING`, `PENDING`, `COMPLETING`, …).
    pub state: String,
    /// Slurm's reason (`None`, `Resources`, `BeginTime`, …).
    pub reason: String,
}

fn jobs(folder: &Folder) -> Vec<Job> {
    std::fs::read_to_string(folder.dir.join("slurm.json"))
        .ok()
        .and_then(|t| serde_json::from_str(&t).ok())
        .unwrap_or_default()
}

/// The study's tasks in Slurm's queue (none when it submitted none, or
/// when `squeue` cannot be run).
pub fn queue(folder: &Folder) -> Vec<QueuedTask> {
    let jobs = jobs(folder);
    if jobs.is_empty() {
        return vec![];
    }
    let ids: Vec<&str> = jobs.iter().map(|j| j.id.as_str()).collect();
    let Ok(out) = Command::new("squeue")
        .args(["-h", "-r", "-o", "%i|%K|%T|%r", "-j"])
        .arg(ids.join(","))
        .output()
    else {
        return vec![];
    };
    let first = folder.options.first;
    String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| {
            let f: Vec<&str> = l.split('|').collect();
            let index: u64 = f.get(1)?.trim().parse().ok()?;
            Some(QueuedTask {
                id: f.first()?.trim().to_string(),
                seed: first + index,
                state: f.get(2)?.trim().to_string(),
                reason: f.get(3).map_or("", |r| r.trim()).to_string(),
            })
        })
        .collect()
}

/// Quotes `s` for the shell.
fn quote(s: &str) -> String {
    format!("'{}'", s.replace('\'', r"'\''"))
}

/// The batch script of the study's tasks.
fn script(faber: &str, dir: &str) -> String {
    format!(
        "#!/bin/bash\n\
         # Written by `faber study --slurm`: one array task runs one seed of the\n\
         # study in DIR (index = seed - first). A failed task is requeued while\n\
         # SLURM_RESTART_COUNT < 2 (three attempts), and resumes from its checkpoint.\n\
         FABER={}\n\
         DIR={}\n\
         # The seed's run uses the task's CPUs (one unless --cpus-per-task).\n\
         export RAYON_NUM_THREADS=\"${{RAYON_NUM_THREADS:-${{SLURM_CPUS_PER_TASK:-1}}}}\"\n\
         \"$FABER\" study --task \"$DIR\" --index \"$SLURM_ARRAY_TASK_ID\"\n\
         rc=$?\n\
         if [ \"$rc\" -ne 0 ] && [ \"${{SLURM_RESTART_COUNT:-0}}\" -lt 2 ]; then\n\
         \x20   echo \"faber study: task $SLURM_ARRAY_TASK_ID failed (exit $rc) on attempt $(( ${{SLURM_RESTART_COUNT:-0}} + 1 )) of 3: requeued\" >&2\n\
         \x20   scontrol requeue \"${{SLURM_ARRAY_JOB_ID}}_${{SLURM_ARRAY_TASK_ID}}\"\n\
         fi\n\
         exit \"$rc\"\n",
        quote(faber),
        quote(dir)
    )
}

/// `faber study --slurm`: submits the seeds not done as one job array.
pub fn submit(folder: &Folder, args: &super::Args) -> Result<Exit, Exit> {
    let active: Vec<QueuedTask> = queue(folder)
        .into_iter()
        .filter(|t| t.state != "COMPLETED")
        .collect();
    if let Some(t) = active.first() {
        return Err(super::super::usage(format!(
            "the study in {} has tasks in Slurm's queue (task {} {}): wait for them (`faber study --status {}`), or scancel them",
            folder.dir.display(),
            t.id,
            t.state,
            folder.dir.display()
        )));
    }
    let mut todo = vec![];
    for seed in folder.options.seed_list() {
        match folder.state(seed) {
            SeedState::Done => {}
            SeedState::Running(pid) => {
                return Err(super::super::usage(format!(
                    "seed {seed} is being run here (pid {pid}): wait for it"
                )));
            }
            _ => todo.push(seed),
        }
    }
    if todo.is_empty() {
        progressln!(
            "study {}: all {} seeds are done",
            folder.dir.display(),
            folder.options.seeds
        );
        super::report::summary(folder, args.json);
        return Ok(Exit::Ok);
    }
    let exe = std::env::current_exe()
        .map_err(|e| super::super::usage(format!("cannot find faber's own binary: {e}")))?;
    let slurm_dir = folder.dir.join("slurm");
    std::fs::create_dir_all(&slurm_dir)
        .map_err(|e| super::super::usage(faber_driver::io_message(&slurm_dir, &e)))?;
    let script_path = slurm_dir.join("task.sh");
    write_atomic(
        &script_path,
        script(
            &exe.display().to_string(),
            &folder.dir.display().to_string(),
        ),
    )
    .map_err(super::super::usage)?;
    let indices: Vec<String> = todo
        .iter()
        .map(|s| (s - folder.options.first).to_string())
        .collect();
    let mut cmd = Command::new("sbatch");
    cmd.arg("--parsable")
        .arg("--job-name=faber-study")
        .arg(format!("--array={}", indices.join(",")))
        .arg("--requeue")
        .arg("--open-mode=append")
        .arg(format!("--output={}/%A_%a.out", slurm_dir.display()));
    if let Some(p) = &args.partition {
        cmd.arg(format!("--partition={p}"));
    }
    if let Some(t) = &args.time {
        cmd.arg(format!("--time={t}"));
    }
    if let Some(m) = &args.mem {
        cmd.arg(format!("--mem={m}"));
    }
    cmd.args(&args.sbatch);
    cmd.arg(&script_path);
    let out = cmd.output().map_err(|e| {
        super::super::usage(format!(
            "cannot run sbatch: {e} (is Slurm installed, and SLURM_CONF set?)"
        ))
    })?;
    if !out.status.success() {
        return Err(super::super::usage(format!(
            "sbatch refused the study: {}",
            String::from_utf8_lossy(&out.stderr).trim()
        )));
    }
    // `--parsable` prints `id` or `id;cluster`.
    let id = String::from_utf8_lossy(&out.stdout)
        .trim()
        .split(';')
        .next()
        .unwrap_or_default()
        .to_string();
    if id.is_empty() {
        return Err(super::super::usage("sbatch printed no job id"));
    }
    let mut all = jobs(folder);
    all.push(Job {
        id: id.clone(),
        seeds: todo.clone(),
        submitted: std::time::SystemTime::now()
            .duration_since(std::time::UNIX_EPOCH)
            .map_or(0, |d| d.as_secs()),
    });
    write_atomic(
        &folder.dir.join("slurm.json"),
        serde_json::to_string_pretty(&all).unwrap_or_default(),
    )
    .map_err(super::super::usage)?;
    progressln!(
        "submitted Slurm job {id}: {} tasks (seeds {}); `faber study --status {}` says where they stand",
        todo.len(),
        todo.iter()
            .map(u64::to_string)
            .collect::<Vec<_>>()
            .join(", "),
        folder.dir.display()
    );
    if !args.wait {
        if args.json {
            crate::document::finish(serde_json::json!({
                "mode": "submitted",
                "study": folder.dir.display().to_string(),
                "job": id,
                "seeds": todo,
            }));
        }
        return Ok(Exit::Ok);
    }
    wait(folder, &id, &todo);
    super::report::summary(folder, args.json);
    let undone: Vec<u64> = todo
        .iter()
        .copied()
        .filter(|s| !folder.is_done(*s))
        .collect();
    if undone.is_empty() {
        Ok(Exit::Ok)
    } else {
        eprintln!(
            "faber: seeds not done: {} (see `faber study --status {}`)",
            undone
                .iter()
                .map(u64::to_string)
                .collect::<Vec<_>>()
                .join(", "),
            folder.dir.display()
        );
        Ok(Exit::Finding)
    }
}

/// Waits until job `id` has no task left in the queue, with a progress
/// line of the seeds done.
fn wait(folder: &Folder, id: &str, seeds: &[u64]) {
    let tty = std::io::stderr().is_terminal();
    let start = Instant::now();
    let mut last = usize::MAX;
    loop {
        let out = Command::new("squeue")
            .args(["-h", "-r", "-o", "%i", "-j", id])
            .output();
        let left = match &out {
            Ok(o) if o.status.success() => String::from_utf8_lossy(&o.stdout).lines().count(),
            // A job that has left Slurm's memory is done.
            _ => 0,
        };
        let done = seeds.iter().filter(|s| folder.is_done(**s)).count();
        let line = format!(
            "job {id}: {done}/{} seeds done, {left} tasks in the queue ({:.0} s)",
            seeds.len(),
            start.elapsed().as_secs_f64()
        );
        if tty {
            progress!("\r{line:78}");
        } else if done != last {
            progressln!("{line}");
        }
        last = done;
        if left == 0 {
            break;
        }
        std::thread::sleep(Duration::from_millis(500));
    }
    if tty {
        progress!("\r{:78}\r", "");
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_script_quotes_paths_and_requeues_twice_at_most() {
        let s = script("/opt/fa ber", "/tmp/it's");
        assert!(s.contains("FABER='/opt/fa ber'"));
        assert!(s.contains(r"DIR='/tmp/it'\''s'"));
        assert!(s.contains("-lt 2 ]"));
        assert!(s.contains("scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${SLURM_ARRAY_TASK_ID}\""));
        assert!(s.starts_with("#!/bin/bash\n"));
    }
}
