//! `faber study DOMAIN --seeds N -o DIR`: one learning run per seed, each
//! learned hypothesis evaluated on held-out scenes it never saw, run on
//! this machine's cores (`local.rs`) or as one Slurm job array
//! (`slurm.rs`); `--status DIR` says where it stands, `--report DIR`
//! writes its table and plots (`report.rs`).
//!
//! The study folder (`folder.rs`) records the study's options in
//! `study.json`; each seed's task (`task.rs`, the hidden `faber study
//! --task DIR --index I` that both runners start) writes its learned file,
//! checkpoint, trial log and `result.json` atomically into `DIR/seed-N/`.
//! Running the same command again skips the seeds that are done and
//! resumes the others from their checkpoints; other options into the same
//! folder are refused. The data of a result and the summary are the
//! library's (`faber_learn::study`).

mod folder;
mod local;
mod report;
mod slurm;
mod task;

use super::Exit;
use folder::{Folder, StudyOptions};
use std::path::PathBuf;

/// Arguments of `faber study`.
#[derive(Debug, clap::Args)]
#[command(after_help = "Examples:\n  \
    faber study domains/tube_pull --seeds 1 --held-out 2 --experiments fit --places random --transfer -o studies/fit-random\n  \
    faber study --status studies/fit-random\n  \
    faber study --report studies/fit-random --json\n  \
    faber study domains/tube_pull --seeds 2 --held-out 2 -o studies/slurm --slurm --partition debug --time 1:00:00\n\n\
    The README's studies are larger (`--seeds 25 --held-out 100`, or 100\n\
    seeds): each seed is a learning run.\n\n\
    Each seed's run (as `faber learn --seed N`) writes DIR/seed-N/: the\n\
    learned file, its checkpoint, trial log and timeline, and result.json\n\
    (trials per medium, the held-out success rate and failures). Running\n\
    the same command again skips finished seeds and resumes interrupted\n\
    ones; other options into the same folder are refused. --report writes\n\
    DIR/report.md, DIR/report.json and the plots in DIR/plots/.")]
pub struct Args {
    /// The domain: a `.fab` file, or a folder holding one named after it.
    #[arg(required_unless_present_any = ["status", "report", "task"])]
    pub domain: Option<PathBuf>,
    /// How many seeds (learning runs).
    #[arg(long, value_name = "N", default_value_t = 25)]
    pub seeds: u64,
    /// The first seed.
    #[arg(long, value_name = "K", default_value_t = 0)]
    pub first: u64,
    /// Held-out scenes per seed (in each of `--scenes`).
    #[arg(long, value_name = "M", default_value_t = 100)]
    pub held_out: u32,
    /// The scenes of the domain to evaluate in (default: the learning
    /// task's demonstration's).
    #[arg(long, value_name = "SCENE", num_args = 1..)]
    pub scenes: Vec<String>,
    #[command(flatten)]
    pub policy: crate::learning::PolicyArgs,
    /// Also measure the transfer gap: the hypothesis as the simulator left
    /// it, on the held-out scenes in the simulator and in the second
    /// medium's world, and the final one there.
    #[arg(long)]
    pub transfer: bool,
    /// The study folder.
    #[arg(short, long, value_name = "DIR")]
    pub output: Option<PathBuf>,
    /// Seeds run at once on this machine (default: its cores).
    #[arg(long, value_name = "J")]
    pub jobs: Option<usize>,
    /// Submit the seeds as one Slurm job array (`sbatch --array`), not
    /// run them here.
    #[arg(long)]
    pub slurm: bool,
    /// Slurm: the partition.
    #[arg(long, value_name = "P", requires = "slurm")]
    pub partition: Option<String>,
    /// Slurm: each task's time limit (`sbatch --time`).
    #[arg(long, value_name = "T", requires = "slurm")]
    pub time: Option<String>,
    /// Slurm: each task's memory (`sbatch --mem`).
    #[arg(long, value_name = "M", requires = "slurm")]
    pub mem: Option<String>,
    /// Slurm: an extra `sbatch` option, passed through (repeatable).
    #[arg(
        long,
        value_name = "OPT",
        requires = "slurm",
        allow_hyphen_values = true
    )]
    pub sbatch: Vec<String>,
    /// Slurm: wait for the array to finish, then print the summary.
    #[arg(long, requires = "slurm")]
    pub wait: bool,
    /// Say what is done, running, failed and left in a study folder.
    #[arg(long, value_name = "DIR", conflicts_with_all = ["report", "task"])]
    pub status: Option<PathBuf>,
    /// Write a study folder's table and plots (DIR/report.md,
    /// DIR/report.json, DIR/plots/*.svg) and print the table.
    #[arg(long, value_name = "DIR", conflicts_with = "task")]
    pub report: Option<PathBuf>,
    /// Run one seed of a study folder (what each local process and Slurm
    /// task runs).
    #[arg(long, value_name = "DIR", hide = true, requires = "index")]
    pub task: Option<PathBuf>,
    /// The seed's index in the study (with --task).
    #[arg(long, value_name = "I", hide = true)]
    pub index: Option<u64>,
    /// Print one JSON document instead of text.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber study`.
pub fn run(args: &Args) -> Exit {
    match go(args) {
        Ok(e) | Err(e) => e,
    }
}

fn go(args: &Args) -> Result<Exit, Exit> {
    if let (Some(dir), Some(index)) = (&args.task, args.index) {
        return Ok(task::run(&Folder::open(dir).map_err(super::usage)?, index));
    }
    if args.json {
        crate::document::begin("study");
    }
    if let Some(dir) = &args.status {
        let folder = Folder::open(dir).map_err(super::usage)?;
        return Ok(folder::print_status(&folder, args.json));
    }
    if let Some(dir) = &args.report {
        let folder = Folder::open(dir).map_err(super::usage)?;
        return report::run(&folder, args.json);
    }
    let Some(domain) = &args.domain else {
        return Err(super::usage("name the domain to study"));
    };
    let Some(out) = &args.output else {
        return Err(super::usage(
            "name the study folder with -o DIR (each seed's files go in DIR/seed-N/)",
        ));
    };
    if args.seeds == 0 {
        return Err(super::usage("--seeds must be at least 1"));
    }
    if args.held_out == 0 {
        return Err(super::usage("--held-out must be at least 1"));
    }
    if args.jobs == Some(0) {
        return Err(super::usage("--jobs must be at least 1"));
    }
    let options = StudyOptions::new(
        domain,
        (args.first, args.seeds),
        args.held_out,
        args.scenes.clone(),
        args.policy.policy(),
        args.transfer,
        args.json,
    )?;
    let folder = Folder::create(out, &options).map_err(super::usage)?;
    if args.slurm {
        slurm::submit(&folder, args)
    } else {
        let jobs = args.jobs.unwrap_or_else(|| {
            std::thread::available_parallelism().map_or(1, std::num::NonZeroUsize::get)
        });
        local::run(&folder, jobs, args.json)
    }
}
