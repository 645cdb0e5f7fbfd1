//! The study folder: `study.json` (the options every seed is run with,
//! the domain's digest), a `seed-N/` folder per seed and, for a Slurm
//! study, `slurm.json` (the job arrays submitted) and `slurm/` (the batch
//! script and the tasks' output). What state a seed is in is read from its
//! folder: `result.json` (done), `failed.json` (failed, with the reason),
//! a live `learned.fab.lock` (running here) or a Slurm task of the study
//! in the queue (running or pending there).

use super::super::Exit;
use crate::learning;
use faber_driver::write_atomic;
use faber_learn::run::{Policy, digest};
use faber_learn::study::SeedResult;
use serde::{Deserialize, Serialize};
use std::path::{Path, PathBuf};

/// What a study is: the options that decide its results. Two runs into one
/// folder must agree on all of them.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct StudyOptions {
    /// The domain file, absolute.
    pub domain: PathBuf,
    /// The digest of its compiled IR: a domain edited since the study
    /// began is refused.
    pub domain_digest: String,
    /// The first seed and how many.
    pub first: u64,
    /// See `first`.
    pub seeds: u64,
    /// Held-out scenes per seed and scene.
    pub held_out: u32,
    /// The scenes evaluated in (empty: the demonstration's).
    pub scenes: Vec<String>,
    /// The learning policy.
    pub policy: Policy,
    /// Whether each seed also measures the transfer gap (`--transfer`).
    #[serde(default)]
    pub transfer: bool,
}

impl StudyOptions {
    /// The options of a study of `domain` over `seeds` from `first`, which
    /// is compiled (its diagnostics shown) to record its digest and check
    /// the scenes.
    pub fn new(
        domain: &Path,
        (first, seeds): (u64, u64),
        held_out: u32,
        scenes: Vec<String>,
        policy: Policy,
        transfer: bool,
        json: bool,
    ) -> Result<StudyOptions, Exit> {
        // The canonical path is compiled, as every task compiles it: the
        // digest covers the source names.
        let file = faber_driver::domain_file(domain).map_err(super::super::usage)?;
        let file = std::fs::canonicalize(&file)
            .map_err(|e| super::super::usage(faber_driver::io_message(&file, &e)))?;
        let (path, d, _) = super::super::compile_world_domain(&file, json)?;
        if d.learning.is_empty() {
            return Err(super::super::usage(format!(
                "{} has no learning task (`learn concept from demo {{ … }}`) to study",
                path.display()
            )));
        }
        let names: Vec<&str> = d.scenes.iter().map(|s| d.name(s.name)).collect();
        for s in &scenes {
            if !names.contains(&s.as_str()) {
                return Err(super::super::usage(super::super::unknown_name(
                    "scene", s, &names,
                )));
            }
        }
        Ok(StudyOptions {
            domain: path,
            domain_digest: domain_digest(&d),
            first,
            seeds,
            held_out,
            scenes,
            policy,
            transfer,
        })
    }

    /// The seeds, in order.
    pub fn seed_list(&self) -> impl Iterator<Item = u64> + '_ {
        self.first..self.first + self.seeds
    }
}

/// The digest a study records of its compiled domain.
pub fn domain_digest(d: &faber_compiler::ir::Domain) -> String {
    digest(d.to_json().unwrap_or_default().as_bytes())
}

/// `study.json`: the options, and the faber that began the study.
#[derive(Debug, Serialize, Deserialize)]
struct Record {
    /// The folder's format.
    format: u32,
    /// `faber --version` of the run that made the folder.
    faber: String,
    options: StudyOptions,
}

/// An open study folder.
pub struct Folder {
    /// The folder, absolute.
    pub dir: PathBuf,
    /// Its options.
    pub options: StudyOptions,
}

/// Where one seed stands.
#[derive(Debug, Clone, PartialEq)]
pub enum SeedState {
    /// `result.json` is written.
    Done,
    /// Its last attempt failed.
    Failed(String),
    /// A process here is running it (its pid).
    Running(u32),
    /// Not begun, or interrupted (`trials` recorded in its checkpoint).
    Left { trials: usize },
}

impl Folder {
    /// Makes `dir` a study folder with `options`, or opens it when it is
    /// one with the same options; one with other options is refused.
    pub fn create(dir: &Path, options: &StudyOptions) -> Result<Folder, String> {
        std::fs::create_dir_all(dir).map_err(|e| faber_driver::io_message(dir, &e))?;
        let dir = std::fs::canonicalize(dir).map_err(|e| faber_driver::io_message(dir, &e))?;
        let file = dir.join("study.json");
        if file.exists() {
            let f = Folder::open(&dir)?;
            if f.options != *options {
                return Err(format!(
                    "{} holds a study with other options ({}): run it with its own options, or study into another folder",
                    dir.display(),
                    differences(&f.options, options).join("; ")
                ));
            }
            return Ok(f);
        }
        if std::fs::read_dir(&dir).is_ok_and(|mut e| e.next().is_some()) {
            return Err(format!(
                "{} is not empty and holds no study.json: study into an empty or new folder",
                dir.display()
            ));
        }
        let record = Record {
            format: 1,
            faber: crate::VERSION.to_string(),
            options: options.clone(),
        };
        let text = serde_json::to_string_pretty(&record).map_err(|e| e.to_string())?;
        write_atomic(&file, text).map_err(|e| e.to_string())?;
        Ok(Folder {
            dir,
            options: options.clone(),
        })
    }

    /// Opens the study folder `dir`.
    pub fn open(dir: &Path) -> Result<Folder, String> {
        let file = dir.join("study.json");
        let text = std::fs::read_to_string(&file).map_err(|e| {
            format!(
                "{} (is {} a study folder?)",
                faber_driver::io_message(&file, &e),
                dir.display()
            )
        })?;
        let record: Record = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a study record: {e}", file.display()))?;
        if record.format != 1 {
            return Err(format!(
                "{}: format {} (this faber reads format 1)",
                file.display(),
                record.format
            ));
        }
        let dir = std::fs::canonicalize(dir).map_err(|e| faber_driver::io_message(dir, &e))?;
        Ok(Folder {
            dir,
            options: record.options,
        })
    }

    /// A seed's folder.
    pub fn seed_dir(&self, seed: u64) -> PathBuf {
        self.dir.join(format!("seed-{seed}"))
    }

    /// A seed's learned file (its checkpoint, log and lock beside it).
    pub fn learned(&self, seed: u64) -> PathBuf {
        self.seed_dir(seed).join("learned.fab")
    }

    /// A seed's result, when done.
    pub fn result(&self, seed: u64) -> Option<SeedResult> {
        let text = std::fs::read_to_string(self.seed_dir(seed).join("result.json")).ok()?;
        serde_json::from_str(&text).ok()
    }

    /// Every result written, in seed order.
    pub fn results(&self) -> Vec<SeedResult> {
        self.options
            .seed_list()
            .filter_map(|s| self.result(s))
            .collect()
    }

    /// Whether `seed`'s result is written (one file's metadata: for
    /// loops that wait).
    pub fn is_done(&self, seed: u64) -> bool {
        self.seed_dir(seed).join("result.json").exists()
    }

    /// Where `seed` stands.
    pub fn state(&self, seed: u64) -> SeedState {
        let dir = self.seed_dir(seed);
        if self.is_done(seed) {
            return SeedState::Done;
        }
        if let Ok(pid) = std::fs::read_to_string(learning::lock_path(&self.learned(seed)))
            && let Ok(pid) = pid.trim().parse::<u32>()
            && learning::alive(pid)
        {
            return SeedState::Running(pid);
        }
        if let Ok(text) = std::fs::read_to_string(dir.join("failed.json")) {
            let reason = serde_json::from_str::<serde_json::Value>(&text)
                .ok()
                .and_then(|v| v["reason"].as_str().map(str::to_string))
                .unwrap_or(text);
            return SeedState::Failed(reason);
        }
        let trials = std::fs::read_to_string(learning::checkpoint_path(&self.learned(seed)))
            .ok()
            .and_then(|t| serde_json::from_str::<serde_json::Value>(&t).ok())
            .and_then(|v| v["trials"].as_array().map(Vec::len))
            .unwrap_or(0);
        SeedState::Left { trials }
    }
}

/// The options that differ, in words.
fn differences(a: &StudyOptions, b: &StudyOptions) -> Vec<String> {
    let mut out = vec![];
    if a.domain != b.domain {
        out.push(format!(
            "domain {} there, {} now",
            a.domain.display(),
            b.domain.display()
        ));
    } else if a.domain_digest != b.domain_digest {
        out.push("the domain has changed since the study began".into());
    }
    if (a.first, a.seeds) != (b.first, b.seeds) {
        out.push(format!(
            "seeds {}..{} there, {}..{} now",
            a.first,
            a.first + a.seeds,
            b.first,
            b.first + b.seeds
        ));
    }
    if a.held_out != b.held_out {
        out.push(format!(
            "--held-out {} there, {} now",
            a.held_out, b.held_out
        ));
    }
    if a.scenes != b.scenes {
        out.push(format!("--scenes {:?} there, {:?} now", a.scenes, b.scenes));
    }
    if a.policy != b.policy {
        out.push(format!("policy {} there, {} now", a.policy, b.policy));
    }
    if a.transfer != b.transfer {
        out.push(format!(
            "the transfer gap {} there, {} now",
            if a.transfer {
                "measured"
            } else {
                "not measured"
            },
            if b.transfer {
                "measured"
            } else {
                "not measured"
            }
        ));
    }
    out
}

/// `faber study --status DIR`: each seed's state, counted; with Slurm's
/// view of the study's tasks when it has any.
pub fn print_status(folder: &Folder, json: bool) -> Exit {
    let queue = super::slurm::queue(folder);
    let mut done = vec![];
    let mut failed = vec![];
    let mut running = vec![];
    let mut left = vec![];
    for seed in folder.options.seed_list() {
        let state = folder.state(seed);
        let slurm = queue.iter().find(|t| t.seed == seed);
        match (state, slurm) {
            (SeedState::Done, _) => done.push(seed),
            (SeedState::Running(pid), s) => running.push((
                seed,
                match s {
                    Some(t) => format!("Slurm task {} {}, pid {pid}", t.id, t.state),
                    None => format!("pid {pid}"),
                },
            )),
            (_, Some(t)) if t.state == "RUNNING" || t.state == "PENDING" => running.push((
                seed,
                format!("Slurm task {} {} ({})", t.id, t.state, t.reason),
            )),
            (SeedState::Failed(why), _) => failed.push((seed, why)),
            (SeedState::Left { trials }, _) => left.push((seed, trials)),
        }
    }
    if json {
        let v = serde_json::json!({
            "mode": "status",
            "study": folder.dir.display().to_string(),
            "seeds": folder.options.seeds,
            "done": done,
            "running": running.iter().map(|(s, w)| serde_json::json!({"seed": s, "where": w})).collect::<Vec<_>>(),
            "failed": failed.iter().map(|(s, w)| serde_json::json!({"seed": s, "reason": w})).collect::<Vec<_>>(),
            "left": left.iter().map(|(s, t)| serde_json::json!({"seed": s, "trials_recorded": t})).collect::<Vec<_>>(),
        });
        crate::document::finish(v);
    } else {
        println!(
            "study {}: {} seeds ({}..{}): {} done, {} running, {} failed, {} left",
            folder.dir.display(),
            folder.options.seeds,
            folder.options.first,
            folder.options.first + folder.options.seeds,
            done.len(),
            running.len(),
            failed.len(),
            left.len()
        );
        for (s, w) in &running {
            println!("  running  seed {s}: {w}");
        }
        for (s, w) in &failed {
            println!("  failed   seed {s}: {w}");
        }
        let resumable: Vec<String> = left
            .iter()
            .filter(|(_, t)| *t > 0)
            .map(|(s, t)| format!("{s} ({t} trials recorded)"))
            .collect();
        if !resumable.is_empty() {
            println!(
                "  interrupted (resumed on the next run): {}",
                resumable.join(", ")
            );
        }
    }
    if failed.is_empty() {
        Exit::Ok
    } else {
        Exit::Finding
    }
}
