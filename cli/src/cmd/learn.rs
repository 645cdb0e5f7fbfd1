//! `faber learn DOMAIN`: the paper's experiment. The domain's learning task
//! is run through the simulator (and, for the `real` medium without a
//! robot, a second simulated world named `sim-gap`), one row per trial on
//! the terminal, the learned hypothesis written as faber source.

use super::Exit;
use crate::learning;
use crate::progress::{progress, progressln};
use clap::Parser;
use faber_compiler::ir::{self, Domain, Hypothesis};
use faber_learn::run::{
    Checkpoint, Event, LearnOptions, Provenance, RunError, TrialRecord, digest, learn,
};
use faber_learn::scenario::Scenario;
use faber_sim::worlds::SimWorlds;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `faber learn`.
#[derive(Debug, Parser)]
#[command(after_help = "Examples:\n  \
    faber learn domains/tube_pull --seed 3\n  \
    faber learn domains/tube_pull --seed 3 --resume\n  \
    faber learn domains/tube_pull --seed 4 --from learned/tool_pose.fab -o learned/again.fab\n  \
    faber learn domains/tube_pull --seed 3 --resume --json > run.json\n\n\
    Each trial prints one row: the trial, its medium (sim, or sim-gap: the\n\
    second simulated world that stands in for the real robot), the cube's\n\
    place, the tool, the label with the success rate over the repeats, and\n\
    what changed in hs and hg; a negative that hg cannot exclude is said\n\
    there and marked `unexplained` in OUT.fab (`faber test` names it). The\n\
    run's state is saved after every trial (OUT.checkpoint.json); --resume\n\
    goes on from it (a run already ended replays its checkpoint without\n\
    physics and writes its files again). OUT.timeline.svg draws the trials\n\
    (scene, tool, label, changes), OUT.log.json records them. The policy\n\
    options (--experiments, --labels, --places) say how experiments are\n\
    chosen and labelled: `--experiments fit --places random` is the\n\
    policy the README compares with the default.")]
pub struct Args {
    /// The domain: a `.fab` file, or a folder holding one named after it.
    pub domain: PathBuf,
    /// The run's seed (default: the learning task's `seed`, else 0).
    #[arg(long, value_name = "N")]
    pub seed: Option<u64>,
    /// Where the learned hypothesis goes (default: learned/CONCEPT.fab,
    /// after the learning task's concept).
    #[arg(short, long, value_name = "OUT.fab")]
    pub output: Option<PathBuf>,
    /// Go on from OUT.checkpoint.json (the trials recorded there are not
    /// rerun).
    #[arg(long)]
    pub resume: bool,
    /// The backend for the `real` medium: `sim-gap` (a second simulated
    /// world with its own friction, noise and perception error).
    #[arg(long, value_name = "BACKEND", default_value = "sim-gap")]
    pub real: String,
    /// Start from a hypothesis learned before (a file like OUT.fab):
    /// cumulative learning, which confirms it when it is right and refines
    /// it when the scene has changed.
    #[arg(long, value_name = "FILE.fab")]
    pub from: Option<PathBuf>,
    #[command(flatten)]
    pub policy: learning::PolicyArgs,
    /// Print one JSON document at the end: every trial, each medium's
    /// count, whether the run converged and the files written (progress
    /// stays on standard error).
    #[arg(long)]
    pub json: bool,
}

/// A learned file's hypothesis for `concept`, its symbols (clauses and
/// examples) interned into `to` by name.
fn start_from(
    file: &Path,
    concept: ir::Symbol,
    d: &mut Domain,
    json: bool,
) -> Result<Hypothesis, Exit> {
    let (h, _) = super::compile_domain(file, json)?;
    let name = d.name(concept).to_string();
    let Some(found) = h
        .hypotheses
        .iter()
        .find(|x| h.symbols.name(x.concept) == name)
    else {
        return Err(super::usage(format!(
            "{} has no hypothesis of `{name}`",
            file.display()
        )));
    };
    Ok(found.translated(&h.symbols, &mut d.symbols))
}

/// Runs `faber learn`.
pub fn run(args: &Args) -> Exit {
    match go(args) {
        Ok(e) | Err(e) => e,
    }
}

/// The widths of the table's place and tool columns: wide enough for the
/// domain's longest place and tool names, so that every row aligns with
/// the header (rows are printed as trials end, so the widths are fixed
/// before the first).
struct Columns {
    place: usize,
    tool: usize,
}

/// How wide the changes column is wrapped (characters).
const CHANGES_WIDTH: usize = 72;

impl Columns {
    fn of(scenario: &Scenario, teacher_tool: &str) -> Columns {
        let d = scenario.domain();
        let place = scenario
            .places()
            .iter()
            .map(|p| d.name(p.name).chars().count())
            .chain([10, "(teacher)".len()])
            .max()
            .unwrap_or(11);
        let tool = d
            .tools
            .iter()
            .map(|t| d.name(t.name).chars().count())
            .chain([8, teacher_tool.chars().count()])
            .max()
            .unwrap_or(8);
        Columns { place, tool }
    }

    fn header(&self) -> String {
        self.line(
            "trial",
            "medium",
            "cube place",
            "tool",
            "label",
            &["changes".into()],
        )
    }

    /// A row, its changes wrapped under the changes column.
    fn line(
        &self,
        trial: &str,
        medium: &str,
        place: &str,
        tool: &str,
        label: &str,
        changes: &[String],
    ) -> String {
        let lead = format!(
            "{trial:>5}  {medium:<7}  {place:<pw$}  {tool:<tw$}  {label:<16}  ",
            pw = self.place,
            tw = self.tool
        );
        let indent = " ".repeat(lead.chars().count());
        let mut out = lead;
        let mut width = 0;
        for (i, c) in changes.iter().enumerate() {
            let n = c.chars().count();
            if i > 0 && width + 2 + n > CHANGES_WIDTH {
                out.push_str(";\n");
                out.push_str(&indent);
                width = 0;
            } else if i > 0 {
                out.push_str("; ");
                width += 2;
            }
            out.push_str(c);
            width += n;
        }
        if changes.is_empty() {
            out.push('-');
        }
        out
    }

    fn row(&self, r: &TrialRecord) -> String {
        self.line(
            &r.trial.to_string(),
            &r.world,
            &r.place,
            r.outcome.tool.as_deref().unwrap_or("-"),
            &learning::label_text(r),
            &learning::notes(r),
        )
    }
}

fn go(args: &Args) -> Result<Exit, Exit> {
    let start = Instant::now();
    if args.json {
        crate::document::begin("learn");
    }
    if args.real != "sim-gap" {
        return Err(super::usage(format!(
            "no backend `{}` for the real medium: this build has `sim-gap` (the ROS backend is not built yet)",
            args.real
        )));
    }
    let (path, mut d, sources) = super::compile_world_domain(&args.domain, args.json)?;
    // What the run learns from, recorded in its checkpoint: a resume from
    // another domain or another `--from` is refused.
    let provenance = Provenance {
        domain: digest(d.to_json().unwrap_or_default().as_bytes()),
        from: args
            .from
            .as_ref()
            .and_then(|f| std::fs::read(f).ok())
            .map(|b| digest(&b)),
    };
    let Some(task) = d.learning.first() else {
        return Err(super::usage(format!(
            "{} has no learning task (`learn concept from demo {{ … }}`)",
            path.display()
        )));
    };
    let task = task.clone();
    let concept_name = d
        .predicates
        .get(task.concept.0 as usize)
        .map_or("concept", |p| d.name(p.name))
        .to_string();
    let output = args
        .output
        .clone()
        .unwrap_or_else(|| PathBuf::from(format!("learned/{concept_name}.fab")));
    let output = &output;
    let teacher_tool = learning::demo_tool(&d, &task);
    let from = match &args.from {
        Some(f) => {
            let concept = d
                .predicates
                .get(task.concept.0 as usize)
                .map(|p| p.name)
                .ok_or_else(|| super::usage("the learning task's concept is not a predicate"))?;
            Some(start_from(f, concept, &mut d, args.json)?)
        }
        None => None,
    };
    let scenario = Scenario::of_task(d.clone(), 0, None)
        .map_err(|e| super::finding(format!("{}: {e}", path.display())))?;
    let urdf = crate::setup::robot(&sources, &scenario, &path, args.json)?;
    let worlds = SimWorlds::for_task(d.clone(), urdf, &task);
    let checkpoint = learning::checkpoint_path(output);
    let resume: Option<Checkpoint> = if args.resume {
        Some(learning::read_checkpoint(&checkpoint).map_err(super::usage)?)
    } else {
        None
    };
    super::make_folder_of(output).map_err(super::usage)?;
    learning::writable(output, &checkpoint).map_err(super::usage)?;
    let _lock = learning::Lock::take(output).map_err(super::usage)?;
    let columns = Columns::of(&scenario, &teacher_tool);
    if !args.json {
        println!("{}", columns.header());
        println!(
            "{}",
            columns.line("1", "real", "(teacher)", &teacher_tool, "positive", &[])
        );
    }
    let mut saver = learning::Saver::new(checkpoint, resume.as_ref().map_or(0, |c| c.trials.len()));
    let mut on_trial = |c: &Checkpoint| saver.save(c);
    let json = args.json;
    // With --json, the trials go into the document at the end.
    let mut trials: Vec<serde_json::Value> = vec![];
    // On a terminal the progress line is rewritten in place (`\r`); to a
    // file or a pipe each trial's start is one line of its own.
    let tty = std::io::stderr().is_terminal();
    let mut progress = |e: Event| match e {
        Event::Trial { trial, world } if tty => {
            progress!("\rtrial {trial} ({world}): running the physics …");
        }
        Event::Trial { trial, world } => {
            progressln!("trial {trial} ({world}): running the physics …");
        }
        Event::Done(r) => {
            if tty {
                progress!("\r{:60}\r", "");
            }
            if json {
                trials.push(serde_json::to_value(r).unwrap_or_default());
            } else {
                println!("{}", columns.row(r));
            }
        }
    };
    let options = LearnOptions {
        seed: args.seed,
        start: from.as_ref(),
        resume: resume.as_ref(),
        policy: args.policy.policy(),
        provenance: Some(&provenance),
    };
    let learned =
        learn(scenario, &worlds, &options, &mut on_trial, &mut progress).map_err(|e| {
            let msg = format!("{}: {e}", path.display());
            // A resume that does not fit its checkpoint is a usage error,
            // not a run that did not converge.
            if matches!(e, RunError::Resume(_)) {
                super::usage(msg)
            } else {
                super::finding(msg)
            }
        })?;
    if let Some(e) = &saver.error {
        eprintln!("faber: could not save the checkpoint: {e}");
    }
    learning::write_results(
        &path,
        output,
        &learned,
        args.seed.or(task.seed).unwrap_or(0),
        &d,
        &teacher_tool,
    )
    .map_err(super::usage)?;
    let converged = learned.media.iter().all(|(_, _, done)| *done);
    if json {
        let media: Vec<serde_json::Value> = learned
            .media
            .iter()
            .map(|(m, n, done)| {
                serde_json::json!({ "medium": learning::medium_name(*m), "trials": n, "converged": done })
            })
            .collect();
        crate::document::finish(serde_json::json!({
            "domain": path.display().to_string(),
            "seed": args.seed.or(task.seed).unwrap_or(0),
            "trials": trials,
            "media": media,
            "converged": converged,
            "checkpoint_error": saver.error,
            "files": {
                "learned": output.display().to_string(),
                "checkpoint": learning::checkpoint_path(output).display().to_string(),
                "log": learning::log_path(output).display().to_string(),
                "timeline": learning::timeline_path(output).display().to_string(),
            },
            "wall_seconds": start.elapsed().as_secs_f64(),
        }));
    }
    if !args.json {
        for (m, n, done) in &learned.media {
            println!(
                "{}: {n} trials, {}",
                learning::medium_name(*m),
                if *done {
                    "converged"
                } else {
                    "did not converge within its trial budget"
                }
            );
        }
    }
    eprintln!(
        "wrote {}, {}, {} and {} ({:.1} s)",
        output.display(),
        learning::checkpoint_path(output).display(),
        learning::log_path(output).display(),
        learning::timeline_path(output).display(),
        start.elapsed().as_secs_f64()
    );
    Ok(if converged { Exit::Ok } else { Exit::Finding })
}
