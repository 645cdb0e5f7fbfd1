//! Running a learning task into files, what `faber learn` and each seed of
//! `faber study` share: the learned file, its checkpoint (saved after every
//! trial, never shrunk by a resume's replay), the trial log and the
//! timeline, each written atomically; the lock that keeps two runs from
//! writing one file; the learned hypothesis as faber source.

use faber_compiler::ir::{self, Domain, Hypothesis, Label, Medium};
use faber_driver::write_atomic;
use faber_learn::run::{Checkpoint, Experiments, Labels, Learned, Places, Policy, TrialRecord};
use std::path::{Path, PathBuf};

/// The tool of the task's demonstration: the first argument of its action
/// that names a tool (`-` when none does).
pub fn demo_tool(d: &Domain, task: &ir::LearnTask) -> String {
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
pub fn writable(out: &Path, checkpoint: &Path) -> Result<(), String> {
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
pub struct Lock(PathBuf);

impl Lock {
    /// Takes the lock of `out`.
    pub fn take(out: &Path) -> Result<Lock, String> {
        let path = lock_path(out);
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
                    if pid.parse().is_ok_and(alive) {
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

/// Whether process `pid` runs (a zombie, killed but not yet reaped, does
/// not).
pub fn alive(pid: u32) -> bool {
    match std::fs::read_to_string(format!("/proc/{pid}/stat")) {
        // `pid (comm) S …`: the state follows the last `)`.
        Ok(stat) => stat
            .rsplit_once(')')
            .and_then(|(_, rest)| rest.trim_start().chars().next())
            .is_some_and(|state| state != 'Z' && state != 'X'),
        Err(_) => false,
    }
}

/// The lock of a run writing `out` (`OUT.lock`, holding its pid).
pub fn lock_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".lock");
    PathBuf::from(p)
}

/// The checkpoint of a run writing `out` (`OUT.checkpoint.json`).
pub fn checkpoint_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".checkpoint.json");
    PathBuf::from(p)
}

pub fn timeline_path(out: &Path) -> PathBuf {
    out.with_extension("timeline.svg")
}

/// The trials as a timeline, the paper's figure 5 as a picture: one box a
/// trial in the order run, coloured by its label, under a band per medium,
/// with the cube's place, the tool and the success rate over the repeats.
pub fn timeline(trials: &[TrialRecord], teacher_tool: &str) -> String {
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

pub fn log_path(out: &Path) -> PathBuf {
    let mut p = out.as_os_str().to_owned();
    p.push(".log.json");
    PathBuf::from(p)
}

pub fn medium_name(m: Medium) -> &'static str {
    match m {
        Medium::Sim => "sim",
        Medium::Real => "sim-gap",
    }
}

/// The learned hypothesis as faber source, in the formatter's layout.
pub fn source(domain_file: &Path, out: &Path, l: &Learned, seed: u64, states: &[String]) -> String {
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
pub fn hypothesis(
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

/// The learning policy's options, as `faber learn` and `faber study` take
/// them.
#[derive(Debug, clap::Args)]
pub struct PolicyArgs {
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
}

impl PolicyArgs {
    /// The policy they say.
    pub fn policy(&self) -> Policy {
        Policy {
            experiments: self.experiments,
            labels: self.labels,
            places: self.places,
        }
    }
}

/// Saves a run's checkpoint after every trial. While a resume replays the
/// recorded trials, the checkpoint it would write holds fewer than the one
/// it resumed from: it is not written until it holds as many (a kill
/// during the replay never shrinks it). A failure to save is said at once
/// (the run goes on, but a kill then would lose what the checkpoint does
/// not hold) and kept in `error`.
pub struct Saver {
    path: PathBuf,
    resumed: usize,
    /// The first save that failed.
    pub error: Option<String>,
}

impl Saver {
    /// A saver to `path`, resuming from `resumed` recorded trials.
    pub fn new(path: PathBuf, resumed: usize) -> Saver {
        Saver {
            path,
            resumed,
            error: None,
        }
    }

    /// Saves `c` (see the type).
    pub fn save(&mut self, c: &Checkpoint) {
        if c.trials.len() < self.resumed {
            return;
        }
        if let Ok(text) = serde_json::to_string(c)
            && let Err(e) = write_atomic(&self.path, text)
        {
            if self.error.is_none() {
                eprintln!(
                    "\nfaber: could not save the checkpoint {}: {e}",
                    self.path.display()
                );
            }
            self.error = Some(e.to_string());
        }
    }
}

/// Reads the checkpoint at `path`.
pub fn read_checkpoint(path: &Path) -> Result<Checkpoint, String> {
    let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: not a checkpoint: {e}", path.display()))
}

/// Writes a finished run's files: the learned hypothesis as source at
/// `output` (an example's state by name when `domain` defines it), the
/// trial log and the timeline beside it, each atomically.
pub fn write_results(
    domain_file: &Path,
    output: &Path,
    learned: &Learned,
    seed: u64,
    domain: &Domain,
    teacher_tool: &str,
) -> Result<(), String> {
    let states: Vec<String> = domain
        .states
        .iter()
        .map(|s| domain.name(s.name).to_string())
        .collect();
    let text = source(domain_file, output, learned, seed, &states);
    write_atomic(output, &text).map_err(|e| e.to_string())?;
    let log = serde_json::to_string_pretty(&learned.trials).unwrap_or_default();
    write_atomic(&log_path(output), log).map_err(|e| e.to_string())?;
    write_atomic(
        &timeline_path(output),
        timeline(&learned.trials, teacher_tool),
    )
    .map_err(|e| e.to_string())?;
    Ok(())
}
