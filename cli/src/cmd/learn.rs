//! `faber learn DOMAIN`: the paper's experiment. The domain's learning task
//! is run through the simulator (and, for the `real` medium without a
//! robot, a second simulated world named `sim-gap`), one row per trial on
//! the terminal, the learned hypothesis written as faber source.

use super::Exit;
use crate::progress::{progress, progressln};
use clap::Parser;
use faber_compiler::ir::{self, Domain, Hypothesis, Label, Medium};
use faber_driver::write_atomic;
use faber_learn::run::{
    Checkpoint, Event, Experiments, Labels, LearnOptions, Learned, NotExcluded, Places, Policy,
    Provenance, RunError, TrialRecord, digest, learn,
};
use faber_learn::scenario::Scenario;
use faber_sim::worlds::SimWorlds;
use std::io::IsTerminal;
use std::path::{Path, PathBuf};
use std::time::Instant;

/// Arguments of `faber learn`.
#[derive(Debug, Parser)]
#[command(after_help = "Examples:\n  \
    faber learn domains/tube_pull\n  \
    faber learn domains/tube_pull --seed 7 -o out/tool_pose.fab\n  \
    faber learn domains/tube_pull --seed 7 --resume\n  \
    faber learn domains/tube_pull --from learned/tool_pose.fab -o learned/again.fab\n  \
    faber learn domains/tube_pull --places random   # the paper's cube moves\n\n\
    Each trial prints one row: the trial, its medium (sim, or sim-gap: the\n\
    second simulated world that stands in for the real robot), the cube's\n\
    place, the tool, the label with the success rate over the repeats, and\n\
    what changed in hs and hg; a negative that hg cannot exclude is said\n\
    there and marked `unexplained` in OUT.fab (`faber test` names it). The\n\
    run's state is saved after every trial (OUT.checkpoint.json); --resume\n\
    goes on from it.")]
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
    /// How experiments are chosen: `carry` carries the hypothesis over to
    /// the cube's new place (faber's), one guess a trial; `fit` carries it
    /// too, but tries the guesses in turn before the robot acts until one
    /// lets an offered tool be placed (no trial spent on a guess no tool
    /// can test, and a trial whose tools fit no guess does not end a run
    /// of successes); `paper` takes the tool and the pose from hs and hg as
    /// they stand (the paper's algorithm 1).
    #[arg(long, value_name = "carry|fit|paper", default_value = "carry")]
    pub experiments: Experiments,
    /// How a trial repeated with fresh noise is labelled: `clear` (positive
    /// at 50 % or more, negative only when every repeat failed, no example
    /// between) or `majority` (negative below 50 %).
    #[arg(long, value_name = "clear|majority", default_value = "clear")]
    pub labels: Labels,
    /// Where the cube goes after a success: `cover` (where no positive has
    /// been seen yet, the nearest such: one generalisation tested at a
    /// time; faber's) or `random` (another place drawn at random, as in the
    /// paper).
    #[arg(long, value_name = "cover|random", default_value = "cover")]
    pub places: Places,
    /// Print the table as JSON lines, one object per trial.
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

/// The tool of the task's demonstration: the first argument of its action
/// that names a tool (`-` when none does).
fn demo_tool(d: &Domain, task: &ir::LearnTask) -> String {
    d.demos
        .iter()
        .find(|x| x.name == task.demo)
        .and_then(|demo| match &demo.action {
            ir::Term::Compound(_, args) => args.iter().find_map(|a| match a {
                ir::Term::Atom(o) if d.tools.iter().any(|t| t.name == *o) => {
                    Some(d.name(*o).to_string())
                }
                _ => None,
            }),
            _ => None,
        })
        .unwrap_or_else(|| "-".into())
}

/// Whether the learned file and its checkpoint can be written, checked
/// before the first trial: the output is not a folder, a checkpoint that
/// is there is not read-only (it is refused, not replaced), and a file can
/// be made in the output's folder.
fn writable(out: &Path, checkpoint: &Path) -> Result<(), String> {
    if out.is_dir() {
        return Err(format!(
            "{} is a folder: name the learned file",
            out.display()
        ));
    }
    for f in [out, checkpoint] {
        if let Ok(m) = std::fs::metadata(f)
            && m.permissions().readonly()
        {
            return Err(format!(
                "{} is read-only: faber will not replace it (make it writable, or write elsewhere with -o)",
                f.display()
            ));
        }
    }
    let dir = match out.parent() {
        Some(p) if !p.as_os_str().is_empty() => p.to_path_buf(),
        _ => PathBuf::from("."),
    };
    let probe = dir.join(format!(".faber-probe-{}", std::process::id()));
    std::fs::OpenOptions::new()
        .write(true)
        .create_new(true)
        .open(&probe)
        .map_err(|e| format!("cannot write in {}: {e}", dir.display()))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// `OUT.lock`, held while a run writes OUT: a second `faber learn` to the
/// same file is refused while the first runs (a lock whose process is gone
/// is taken over). Removed when dropped.
struct Lock(PathBuf);

impl Lock {
    fn take(out: &Path) -> Result<Lock, String> {
        let mut p = out.as_os_str().to_owned();
        p.push(".lock");
        let path = PathBuf::from(p);
        for _ in 0..2 {
            match std::fs::OpenOptions::new()
                .write(true)
                .create_new(true)
                .open(&path)
            {
                Ok(mut f) => {
                    use std::io::Write as _;
                    let _ = write!(f, "{}", std::process::id());
                    return Ok(Lock(path));
                }
                Err(e) if e.kind() == std::io::ErrorKind::AlreadyExists => {
                    let pid = std::fs::read_to_string(&path).unwrap_or_default();
                    let pid = pid.trim();
                    if !pid.is_empty() && Path::new("/proc").join(pid).exists() {
                        return Err(format!(
                            "{} is being written by another `faber learn` (pid {pid}): wait for it, or write elsewhere with -o",
                            out.display()
                        ));
                    }
                    // The process that held it is gone.
                    let _ = std::fs::remove_file(&path);
                }
                Err(e) => return Err(format!("{}: {e}", path.display())),
            }
        }
        Err(format!("{}: cannot take the lock", path.display()))
    }
}

impl Drop for Lock {
    fn drop(&mut self) {
        let _ = std::fs::remove_file(&self.0);
    }
}

fn checkpoint_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".checkpoint.json");
    PathBuf::from(p)
}

fn timeline_path(out: &Path) -> PathBuf {
    out.with_extension("timeline.svg")
}

/// The trials as a timeline, the paper's figure 5 as a picture: one box a
/// trial in the order run, coloured by its label, under a band per medium,
/// with the cube's place, the tool and the success rate over the repeats.
fn timeline(trials: &[TrialRecord], teacher_tool: &str) -> String {
    let (w, h, left, top) = (92.0, 96.0, 16.0, 44.0);
    let n = trials.len() + 1;
    let width = left * 2.0 + w * n as f64;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{:.0}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        top + h + 40.0
    );
    let mut cells: Vec<(String, String, String, String, &str)> = vec![(
        "1".into(),
        "teacher".into(),
        teacher_tool.to_string(),
        "positive".into(),
        "real",
    )];
    for t in trials {
        // The same words and rate as the table's row: the success rate
        // over the repeats, whatever the label.
        let word = match t.label {
            Some(Label::Positive) => "positive",
            Some(Label::Negative) => "negative",
            None => "no example",
        };
        let label = if t.outcome.repeats.is_empty() {
            word.to_string()
        } else {
            format!("{word} ({:.0}%)", t.success * 100.0)
        };
        cells.push((
            t.trial.to_string(),
            t.place.clone(),
            t.outcome.tool.clone().unwrap_or_else(|| "no tool".into()),
            label,
            if t.medium == Medium::Sim {
                "sim"
            } else {
                "sim-gap"
            },
        ));
    }
    // Medium bands.
    let mut i = 0;
    while i < cells.len() {
        let m = cells[i].4;
        let j = (i..cells.len())
            .find(|&k| cells[k].4 != m)
            .unwrap_or(cells.len());
        let x = left + w * i as f64;
        s.push_str(&format!(
            "<rect x=\"{x:.0}\" y=\"8\" width=\"{:.0}\" height=\"24\" fill=\"#eef\" stroke=\"#99b\"/>\
             <text x=\"{:.0}\" y=\"24\" text-anchor=\"middle\">{m}</text>\n",
            w * (j - i) as f64 - 4.0,
            x + w * (j - i) as f64 / 2.0
        ));
        i = j;
    }
    for (k, (trial, place, tool, label, _)) in cells.iter().enumerate() {
        let x = left + w * k as f64;
        let fill = if label.starts_with("positive") {
            "#cfe8cf"
        } else if label.starts_with("negative") {
            "#f3c9c9"
        } else {
            "#e4e4e4"
        };
        s.push_str(&format!(
            "<rect x=\"{x:.0}\" y=\"{top:.0}\" width=\"{:.0}\" height=\"{h:.0}\" rx=\"6\" fill=\"{fill}\" stroke=\"#555\"/>\n",
            w - 4.0
        ));
        let cx = x + (w - 4.0) / 2.0;
        for (line, (text, weight)) in [
            (format!("trial {trial}"), "bold"),
            (place.clone(), "normal"),
            (tool.clone(), "normal"),
            (label.clone(), "normal"),
        ]
        .iter()
        .enumerate()
        {
            s.push_str(&format!(
                "<text x=\"{cx:.0}\" y=\"{:.0}\" text-anchor=\"middle\" font-weight=\"{weight}\">{}</text>\n",
                top + 22.0 + 20.0 * line as f64,
                text.replace('&', "&amp;").replace('<', "&lt;")
            ));
        }
    }
    s.push_str(&format!(
        "<text x=\"{left:.0}\" y=\"{:.0}\">green: positive (the cube came out), red: negative; the rate is over the trial's repeats</text>\n</svg>\n",
        top + h + 26.0
    ));
    s
}

fn log_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".log.json");
    PathBuf::from(p)
}

/// Runs `faber learn`.
pub fn run(args: &Args) -> Exit {
    match go(args) {
        Ok(e) | Err(e) => e,
    }
}

fn medium_name(m: Medium) -> &'static str {
    match m {
        Medium::Sim => "sim",
        Medium::Real => "sim-gap",
    }
}

fn row(r: &TrialRecord) -> String {
    let label = match r.label {
        Some(Label::Positive) => "positive",
        Some(Label::Negative) => "negative",
        None => "no example",
    };
    let rate = if r.outcome.repeats.is_empty() {
        String::new()
    } else {
        format!(" ({:.0}%)", r.success * 100.0)
    };
    let mut changes: Vec<String> = r.hs_change.iter().map(|c| format!("hs {c}")).collect();
    changes.extend(r.hg_change.iter().map(|c| format!("hg {c}")));
    changes.extend(not_excluded(r.trial, &r.unexplained));
    changes.extend(in_doubt(&r.outcome.warnings));
    format!(
        "{:>5}  {:<7}  {:<11}  {:<8}  {:<16}  {}",
        r.trial,
        r.world,
        r.place,
        r.outcome.tool.as_deref().unwrap_or("-"),
        format!("{label}{rate}"),
        if changes.is_empty() {
            "-".to_string()
        } else {
            changes.join("; ")
        }
    )
}

/// What perception doubted in the trial's look, in a phrase: the objects
/// its warnings name (each warning names its object first, in backquotes),
/// which were left out of the state and so not chosen.
fn in_doubt(warnings: &[String]) -> Option<String> {
    let mut names: Vec<&str> = vec![];
    for w in warnings {
        let name = w.split('`').nth(1).unwrap_or(w.as_str());
        if !names.contains(&name) {
            names.push(name);
        }
    }
    (!names.is_empty()).then(|| format!("perception in doubt, left out: {}", names.join(", ")))
}

/// The negatives a trial left unexplained, in words, one phrase per
/// reason: `negative not excluded: …` for the trial's own, `negatives 5, 6
/// no longer excluded: …` for earlier ones.
fn not_excluded(trial: u32, marked: &[NotExcluded]) -> Vec<String> {
    let mut out = Vec::new();
    let mut whys: Vec<_> = marked.iter().map(|m| m.why).collect();
    whys.dedup();
    for why in whys {
        let trials: Vec<u32> = marked
            .iter()
            .filter(|m| m.why == why)
            .map(|m| m.trial)
            .collect();
        let several = trials.len() > 1;
        let which = match trials.as_slice() {
            [t] if *t == trial => "negative not excluded".to_string(),
            [t] => format!("negative {t} no longer excluded"),
            ts => {
                let ns: Vec<String> = ts.iter().map(u32::to_string).collect();
                format!("negatives {} not excluded", ns.join(", "))
            }
        };
        out.push(format!("{which}: {}", why.text(several)));
    }
    out
}

fn go(args: &Args) -> Result<Exit, Exit> {
    let start = Instant::now();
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
    let teacher_tool = demo_tool(&d, &task);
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
    let scenario = Scenario::of_task(d.clone(), 0, None).map_err(|e| {
        eprintln!("faber: {}: {e}", path.display());
        Exit::Finding
    })?;
    let urdf = crate::setup::robot(&sources, &scenario, &path, args.json)?;
    let worlds = SimWorlds::for_task(d.clone(), urdf, &task);
    let checkpoint = checkpoint_path(output);
    let resume: Option<Checkpoint> = if args.resume {
        match std::fs::read_to_string(&checkpoint) {
            Ok(text) => Some(serde_json::from_str(&text).map_err(|e| {
                super::usage(format!("{}: not a checkpoint: {e}", checkpoint.display()))
            })?),
            Err(e) => {
                return Err(super::usage(format!("{}: {e}", checkpoint.display())));
            }
        }
    } else {
        None
    };
    if let Some(parent) = output.parent()
        && !parent.as_os_str().is_empty()
    {
        std::fs::create_dir_all(parent)
            .map_err(|e| super::usage(format!("{}: {e}", parent.display())))?;
    }
    writable(output, &checkpoint).map_err(super::usage)?;
    let _lock = Lock::take(output).map_err(super::usage)?;
    if !args.json {
        println!(
            "{:>5}  {:<7}  {:<11}  {:<8}  {:<16}  changes",
            "trial", "medium", "cube place", "tool", "label"
        );
        println!(
            "{:>5}  {:<7}  {:<11}  {:<8}  {:<16}  -",
            1, "real", "(teacher)", "(teacher)", "positive"
        );
    }
    let mut save_error = None;
    // While a resume replays the recorded trials, the checkpoint it writes
    // holds fewer than the one it resumed from: it is not written until it
    // holds as many (a kill during the replay never shrinks it).
    let resumed = resume.as_ref().map_or(0, |c| c.trials.len());
    let mut on_trial = |c: &Checkpoint| {
        if c.trials.len() < resumed {
            return;
        }
        if let Ok(text) = serde_json::to_string(c)
            && let Err(e) = write_atomic(&checkpoint, text)
        {
            // Said at once, not at the end: the run goes on, but a kill
            // now would lose what the checkpoint does not hold.
            if save_error.is_none() {
                eprintln!(
                    "\nfaber: could not save the checkpoint {}: {e}",
                    checkpoint.display()
                );
            }
            save_error = Some(e.to_string());
        }
    };
    let json = args.json;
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
                println!("{}", serde_json::to_string(r).unwrap_or_default());
            } else {
                println!("{}", row(r));
            }
        }
    };
    let options = LearnOptions {
        seed: args.seed,
        start: from.as_ref(),
        resume: resume.as_ref(),
        policy: Policy {
            experiments: args.experiments,
            labels: args.labels,
            places: args.places,
        },
        provenance: Some(&provenance),
    };
    let learned =
        learn(scenario, &worlds, &options, &mut on_trial, &mut progress).map_err(|e| {
            eprintln!("faber: {}: {e}", path.display());
            // A resume that does not fit its checkpoint is a usage error,
            // not a run that did not converge.
            if matches!(e, RunError::Resume(_)) {
                Exit::Usage
            } else {
                Exit::Finding
            }
        })?;
    if let Some(e) = save_error {
        eprintln!("faber: could not save the checkpoint: {e}");
    }
    let states: Vec<String> = d
        .states
        .iter()
        .map(|s| d.name(s.name).to_string())
        .collect();
    let text = source(
        &path,
        output,
        &learned,
        args.seed.or(task.seed).unwrap_or(0),
        &states,
    );
    write_atomic(output, &text).map_err(super::usage)?;
    let log = serde_json::to_string_pretty(&learned.trials).unwrap_or_default();
    write_atomic(&log_path(output), log).map_err(super::usage)?;
    write_atomic(
        &timeline_path(output),
        timeline(&learned.trials, &teacher_tool),
    )
    .map_err(super::usage)?;
    let converged = learned.media.iter().all(|(_, _, done)| *done);
    if !args.json {
        for (m, n, done) in &learned.media {
            println!(
                "{}: {n} trials, {}",
                medium_name(*m),
                if *done {
                    "converged"
                } else {
                    "did not converge within its trial budget"
                }
            );
        }
    }
    eprintln!(
        "wrote {}, {} and {} ({:.1} s)",
        output.display(),
        log_path(output).display(),
        timeline_path(output).display(),
        start.elapsed().as_secs_f64()
    );
    Ok(if converged { Exit::Ok } else { Exit::Finding })
}

/// The learned hypothesis as faber source, in the formatter's layout.
fn source(domain_file: &Path, out: &Path, l: &Learned, seed: u64, states: &[String]) -> String {
    let mut text = format!(
        "% Learned by `faber learn` (seed {seed}) from the demonstration in\n\
         % {}: hg and hs of the version space, and every labelled example\n\
         % with the state it was tested in.\nuse \"{}\";\n\n",
        domain_file.display(),
        crate::setup::relative(out, domain_file)
    );
    text.push_str(&hypothesis(&l.symbols, &l.hypothesis, &l.trials, states));
    let mut sources = faber_compiler::SourceMap::new();
    let id = sources.add("learned", text.clone());
    let (module, diags) = faber_compiler::syntax::parse(id, &sources.get(id).text);
    if diags.iter().any(|x| x.is_error()) {
        return text;
    }
    faber_compiler::print::module(&module, &sources.get(id).text)
}

/// The hypothesis item; an example's state is written by name only when
/// the learned domain defines a state of that name (`states`: the
/// teacher's, from the domain the file `use`s), else in full, so that a
/// file learned `--from` another domain's file checks.
fn hypothesis(
    symbols: &ir::Interner,
    h: &Hypothesis,
    trials: &[TrialRecord],
    states: &[String],
) -> String {
    use faber_compiler::print::ir_clause;
    use faber_compiler::unlower::VarNames;
    let clause = |c: &ir::Clause| ir_clause(c, symbols, VarNames::Table(&c.var_names));
    let name = |s: ir::Symbol| symbols.name(s).to_string();
    let mut s = format!("hypothesis {} {{\n", name(h.concept));
    s.push_str(&format!("    hg: {}\n", clause(&h.hg)));
    s.push_str(&format!("    hs: {}\n", clause(&h.hs)));
    for e in &h.examples {
        let label = match e.label {
            Label::Positive => "positive",
            Label::Negative => "negative",
        };
        let medium = match e.medium {
            Medium::Sim => "sim",
            Medium::Real => "real",
        };
        let atom = faber_compiler::print::term(&faber_compiler::unlower::term(
            &e.atom,
            symbols,
            VarNames::Letters,
        ));
        let state = if e.trial == 1 && states.contains(&name(e.state.name)) {
            name(e.state.name)
        } else {
            let mut b = String::from("{ ");
            for (o, x) in &e.state.extents {
                b.push_str(&format!(
                    "{}: ({:.4}, {:.4}, {:.4}, {:.4}); ",
                    name(*o),
                    x.xmin,
                    x.ymin,
                    x.xmax,
                    x.ymax
                ));
            }
            b.push('}');
            b
        };
        let mut notes = String::new();
        if let Some(t) = trials.iter().find(|t| t.trial == e.trial) {
            notes.push_str(&format!(" place {}", t.place));
            if !t.offered.is_empty() {
                notes.push_str(&format!(" tools {}", t.offered.join(", ")));
            }
            notes.push_str(&format!(" success {:.2}", t.success));
        }
        if let Some(why) = &e.unexplained {
            notes.push_str(&format!(
                " unexplained {}",
                faber_compiler::escape::quoted(why, faber_compiler::escape::Quote::Str)
            ));
        }
        s.push_str(&format!(
            "    example {} {label} {medium}: {atom} in {state}{notes};\n",
            e.trial
        ));
    }
    s.push_str("}\n");
    s
}
