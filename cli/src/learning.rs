//! Running a learning task into files, what `faber learn` and each seed of
//! `faber study` share: the learned file, its checkpoint (saved after every
//! trial, never shrunk by a resume's replay), the trial log and the
//! timeline, each written atomically; the lock that keeps two runs from
//! writing one file; the learned hypothesis as faber source.

use crate::cmd::draw;
use crate::svg::{self, Drawing, Kind};
use faber_compiler::diff::ClauseDiff;
use faber_compiler::ir::{self, Domain, Hypothesis, Label, Medium};
use faber_driver::write_atomic;
use faber_learn::run::{
    Checkpoint, Experiments, Labels, Learned, NotExcluded, Places, Policy, TrialRecord,
};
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
        .map_err(|e| format!("cannot write in {}", faber_driver::io_message(&dir, &e)))?;
    let _ = std::fs::remove_file(&probe);
    Ok(())
}

/// `OUT.lock`, held while a run writes OUT: a second `faber learn` to the
/// same file is refused while the first runs (a lock whose process is gone
/// is taken over). Removed when dropped. Taking it removes the temporary
/// files a killed run left beside OUT, its checkpoint, log and timeline.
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
                    // The run owns these files now: what a killed writer
                    // of them left half-written goes.
                    for file in [
                        out.to_path_buf(),
                        checkpoint_path(out),
                        log_path(out),
                        timeline_path(out),
                    ] {
                        faber_driver::remove_stale_temporaries(&file);
                    }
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
                Err(e) => return Err(faber_driver::io_message(&path, &e)),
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

/// Whether process `pid` runs ([`faber_driver::process_runs`]).
pub fn alive(pid: u32) -> bool {
    faber_driver::process_runs(pid)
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

/// The timeline of a run writing `out` (`OUT` with the extension
/// `.timeline.svg`): see [`timeline`].
pub fn timeline_path(out: &Path) -> PathBuf {
    out.with_extension("timeline.svg")
}

/// A trial's label with its success rate over the repeats, as the table
/// and the timeline both say it: `positive (60%)`, `negative (0%)`, `no
/// example (40%)`.
pub fn label_text(r: &TrialRecord) -> String {
    let word = label_word(r.label);
    if r.outcome.repeats.is_empty() {
        word.to_string()
    } else {
        format!("{word} ({:.0}%)", r.success * 100.0)
    }
}

fn label_word(l: Option<Label>) -> &'static str {
    match l {
        Some(Label::Positive) => "positive",
        Some(Label::Negative) => "negative",
        None => "no example",
    }
}

/// What a trial changed and met, in short phrases for people (the table's
/// changes cell and the timeline's notes): hs and hg's changes as `faber
/// diff` words them (`hs ~ right -> Side (generalised, in 3 literals)`),
/// the causes of its failed repeats in words (`failed 2 of 5: no pose
/// after the pick-up (step 2)`, as `faber study` words a held-out
/// failure), the negatives it left unexplained and what perception
/// doubted; first, a tool the experiment turned to a yaw no example shows.
pub fn notes(r: &TrialRecord) -> Vec<String> {
    let mut out: Vec<String> = r
        .outcome
        .turned
        .map(|y| format!("turned to yaw {y}: no tool fits at a yaw an example shows"))
        .into_iter()
        .collect();
    out.extend(clause_notes("hs", r.hs_diff.as_ref(), &r.hs_change));
    out.extend(clause_notes("hg", r.hg_diff.as_ref(), &r.hg_change));
    out.extend(failures(r));
    out.extend(not_excluded(r.trial, &r.unexplained));
    out.extend(in_doubt(&r.outcome.warnings));
    out
}

/// One clause's changes: from its diff, or (a record written before the
/// diff was recorded) from its `-l`/`+l` texts, unpaired.
fn clause_notes(which: &str, diff: Option<&ClauseDiff>, texts: &[String]) -> Vec<String> {
    match diff {
        Some(d) => crate::cmd::diff::summary(which, d),
        None => {
            let pick = |sign: char| -> Vec<String> {
                texts
                    .iter()
                    .filter_map(|t| t.strip_prefix(sign))
                    .map(str::to_string)
                    .collect()
            };
            let d = ClauseDiff {
                removed: pick('-'),
                added: pick('+'),
                ..ClauseDiff::default()
            };
            crate::cmd::diff::summary(which, &d)
        }
    }
}

/// The causes of a trial's failed repeats, each with how many repeats it
/// stopped, worded as `faber study` words a failure
/// ([`faber_learn::study::cause_of`]); None when none failed.
fn failures(r: &TrialRecord) -> Option<String> {
    let tool = r.outcome.tool.as_deref();
    let mut causes: Vec<(String, usize)> = vec![];
    let mut failed = 0;
    for rep in r.outcome.repeats.iter().filter(|x| !x.success) {
        failed += 1;
        let c = faber_learn::study::cause_of(tool, rep.stop.as_ref(), rep.moved);
        match causes.iter_mut().find(|(x, _)| *x == c) {
            Some((_, n)) => *n += 1,
            None => causes.push((c, 1)),
        }
    }
    if failed == 0 && tool.is_some() {
        return None;
    }
    if tool.is_none() && r.outcome.repeats.is_empty() {
        return Some("no tool fits".into());
    }
    let total = r.outcome.repeats.len();
    let words: Vec<String> = match causes.as_slice() {
        [(c, _)] => vec![c.clone()],
        many => many.iter().map(|(c, n)| format!("{n} × {c}")).collect(),
    };
    Some(if total == 1 {
        format!("failed: {}", words.join(", "))
    } else {
        format!("failed {failed} of {total}: {}", words.join(", "))
    })
}

/// What perception doubted in the trial's look, in a phrase: the objects
/// its warnings name (each warning names its object first, in backquotes),
/// which were left out of the state and so not chosen.
fn in_doubt(warnings: &[String]) -> Option<String> {
    let mut names: Vec<&str> = vec![];
    for w in warnings {
        // A handle no tool could be named for has no name: its place.
        let name = w
            .split('`')
            .nth(1)
            .or_else(|| w.split(" could not be named").next())
            .unwrap_or(w.as_str());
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

/// The scene a trial was tried in, seen from above, for the timeline: the
/// example's state (the tool's parts where the solver put them) without
/// the table and without the tools not used; None when the trial solved
/// no pose.
fn trial_scene(
    d: &Domain,
    tool: Option<&str>,
    extents: &[(String, ir::Extent)],
) -> Option<Drawing> {
    let parts_of = |t: &ir::ToolDef| -> Vec<ir::Symbol> {
        std::iter::once(t.name)
            .chain(t.parts.iter().map(|p| p.object))
            .collect()
    };
    let used: Vec<ir::Symbol> = d
        .tools
        .iter()
        .filter(|t| Some(d.name(t.name)) == tool)
        .flat_map(parts_of)
        .collect();
    let every_part: Vec<ir::Symbol> = d.tools.iter().flat_map(parts_of).collect();
    let shown: Vec<(ir::Symbol, ir::Extent)> = extents
        .iter()
        .filter_map(|(name, e)| Some((d.symbols.get(name)?, *e)))
        .filter(|(o, _)| !every_part.contains(o) || used.contains(o))
        .filter(|(o, _)| draw::kind_of(d, *o) != Kind::Surface)
        .collect();
    (!shown.is_empty()).then(|| draw::extents(d, String::new(), shown))
}

/// The trials as a timeline, the paper's figure 5 as a picture: one box a
/// trial in the order run (the demonstration first, with the teacher's
/// tool), under a band per medium, coloured by its label, with the cube's
/// place, the tool, the label and rate as the table says them, a sketch
/// of the scene from above with the tool where the solver placed it, and
/// the trial's notes (hs and hg's changes, the causes of failures:
/// [`notes`]); a legend of every colour below.
pub fn timeline(d: &Domain, trials: &[TrialRecord], teacher_tool: &str) -> String {
    struct Cell {
        trial: String,
        place: String,
        tool: String,
        label: String,
        kind: Option<Label>,
        medium: &'static str,
        scene: Option<Drawing>,
        notes: Vec<String>,
    }
    let teacher_state = d
        .learning
        .first()
        .and_then(|task| d.demos.iter().find(|x| x.name == task.demo))
        .map(|demo| {
            demo.state
                .extents
                .iter()
                .map(|(o, e)| (d.name(*o).to_string(), *e))
                .collect::<Vec<_>>()
        })
        .unwrap_or_default();
    let mut cells = vec![Cell {
        trial: "1".into(),
        place: "(teacher)".into(),
        tool: teacher_tool.to_string(),
        label: "positive".into(),
        kind: Some(Label::Positive),
        medium: "real",
        scene: trial_scene(d, Some(teacher_tool), &teacher_state),
        notes: vec!["the demonstration".into()],
    }];
    for t in trials {
        let extents: Vec<(String, ir::Extent)> = t
            .outcome
            .state
            .iter()
            .flatten()
            .map(|(o, x)| {
                (
                    o.clone(),
                    ir::Extent {
                        xmin: x[0],
                        ymin: x[1],
                        xmax: x[2],
                        ymax: x[3],
                    },
                )
            })
            .collect();
        cells.push(Cell {
            trial: t.trial.to_string(),
            place: t.place.clone(),
            tool: t.outcome.tool.clone().unwrap_or_else(|| "no tool".into()),
            label: label_text(t),
            kind: t.label,
            medium: medium_name(t.medium),
            scene: trial_scene(d, t.outcome.tool.as_deref(), &extents),
            notes: notes(t),
        });
    }
    // Geometry (pixels): a cell's box, its four text lines, its sketch and
    // up to NOTE_LINES lines of notes.
    const W: f64 = 180.0;
    const LEFT: f64 = 16.0;
    const TOP: f64 = 44.0;
    const SKETCH: f64 = 110.0;
    const NOTE_LINES: usize = 9;
    const NOTE_CHARS: usize = 32;
    let sketch_top = TOP + 84.0;
    let notes_top = sketch_top + SKETCH + 16.0;
    let note_lines =
        |c: &Cell| -> usize { c.notes.iter().map(|n| wrap(n, NOTE_CHARS).len()).sum() };
    let most = cells
        .iter()
        .map(note_lines)
        .max()
        .unwrap_or(1)
        .clamp(1, NOTE_LINES);
    let h = notes_top - TOP + 12.0 * most as f64;
    // One view for every sketch, so that all are drawn to one scale.
    let view = svg::bounds_of(
        cells
            .iter()
            .filter_map(|c| c.scene.as_ref())
            .flat_map(|sc| sc.shapes.iter().flat_map(|x| x.points.iter())),
    );
    let view = view[0].is_finite().then_some(view);
    let legend_top = TOP + h + 22.0;
    let width = LEFT * 2.0 + W * cells.len() as f64;
    let mut s = format!(
        "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"{width:.0}\" height=\"{:.0}\" \
         font-family=\"sans-serif\" font-size=\"11\">\n\
         <rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n",
        legend_top + 4.0 * 18.0 + 8.0
    );
    // Medium bands.
    let mut i = 0;
    while i < cells.len() {
        let m = cells[i].medium;
        let j = (i..cells.len())
            .find(|&k| cells[k].medium != m)
            .unwrap_or(cells.len());
        let x = LEFT + W * i as f64;
        s.push_str(&format!(
            "<rect x=\"{x:.0}\" y=\"8\" width=\"{:.0}\" height=\"24\" fill=\"#eef\" stroke=\"#99b\"/>\
             <text x=\"{:.0}\" y=\"24\" text-anchor=\"middle\">{m}</text>\n",
            W * (j - i) as f64 - 4.0,
            x + W * (j - i) as f64 / 2.0
        ));
        i = j;
    }
    for (k, c) in cells.iter().enumerate() {
        let x = LEFT + W * k as f64;
        s.push_str(&format!(
            "<g class=\"trial\" id=\"trial-{}\">\n<rect x=\"{x:.0}\" y=\"{TOP:.0}\" width=\"{:.0}\" height=\"{h:.0}\" rx=\"6\" fill=\"{}\" stroke=\"#555\"/>\n",
            svg::escape(&c.trial),
            W - 4.0,
            fill(c.kind)
        ));
        let cx = x + (W - 4.0) / 2.0;
        for (line, (text, weight)) in [
            (format!("trial {}", c.trial), "bold"),
            (c.place.clone(), "normal"),
            (c.tool.clone(), "normal"),
            (c.label.clone(), "normal"),
        ]
        .iter()
        .enumerate()
        {
            s.push_str(&format!(
                "<text x=\"{cx:.0}\" y=\"{:.0}\" text-anchor=\"middle\" font-weight=\"{weight}\">{}</text>\n",
                TOP + 20.0 + 18.0 * line as f64,
                svg::escape(text)
            ));
        }
        s.push_str(&format!(
            "<rect x=\"{:.0}\" y=\"{sketch_top:.0}\" width=\"{:.0}\" height=\"{SKETCH:.0}\" fill=\"white\" stroke=\"#999\"/>\n",
            x + 6.0,
            W - 16.0
        ));
        match &c.scene {
            Some(scene) => s.push_str(&svg::sketch(
                scene,
                view,
                [x + 10.0, sketch_top + 4.0],
                [W - 24.0, SKETCH - 8.0],
            )),
            None => s.push_str(&format!(
                "<text x=\"{cx:.0}\" y=\"{:.0}\" text-anchor=\"middle\" fill=\"#777\">no pose solved</text>\n",
                sketch_top + SKETCH / 2.0
            )),
        }
        let mut lines = vec![];
        for note in &c.notes {
            for l in wrap(note, NOTE_CHARS) {
                lines.push((l, note));
            }
        }
        if lines.len() > most {
            lines.truncate(most - 1);
            lines.push(("… (the table has the rest)".into(), &c.trial));
        }
        for (i, (l, whole)) in lines.iter().enumerate() {
            s.push_str(&format!(
                "<text class=\"note\" x=\"{:.0}\" y=\"{:.0}\" font-size=\"9\"><title>{}</title>{}</text>\n",
                x + 6.0,
                notes_top + 12.0 * i as f64,
                svg::escape(whole),
                svg::escape(l)
            ));
        }
        s.push_str("</g>\n");
    }
    // The legend: every colour drawn.
    let entries = [
        (fill(Some(Label::Positive)), "positive: labelled a success (the rate: the share of the trial's repeats in which the cube came out)".to_string()),
        (fill(Some(Label::Negative)), "negative: labelled a failure".to_string()),
        (fill(None), "no example: its repeats too mixed to label, so not learned from".to_string()),
        ("#eef", "a band: the medium the trials ran in (sim, or sim-gap for the real robot)".to_string()),
    ];
    let sketch_entries = [
        (Kind::Tube.fill(), "tube"),
        (Kind::Object.fill(), "the cube"),
        (Kind::Tool.fill(), "the tool where the solver placed it"),
    ];
    s.push_str("<g class=\"legend\">\n");
    for (i, (colour, words)) in entries.iter().enumerate() {
        let y = legend_top + 18.0 * i as f64;
        s.push_str(&format!(
            "<rect x=\"{LEFT:.0}\" y=\"{:.0}\" width=\"14\" height=\"12\" fill=\"{colour}\" stroke=\"#555\"/>\
             <text x=\"{:.0}\" y=\"{:.0}\">{}</text>\n",
            y - 10.0,
            LEFT + 20.0,
            y,
            svg::escape(words)
        ));
    }
    let x2 = LEFT + 640.0;
    s.push_str(&format!(
        "<text x=\"{x2:.0}\" y=\"{legend_top:.0}\">each sketch, seen from above (y away from the robot):</text>\n"
    ));
    for (i, (colour, words)) in sketch_entries.iter().enumerate() {
        let y = legend_top + 18.0 * (i + 1) as f64;
        s.push_str(&format!(
            "<rect x=\"{x2:.0}\" y=\"{:.0}\" width=\"14\" height=\"12\" fill=\"{colour}\" stroke=\"#333\"/>\
             <text x=\"{:.0}\" y=\"{y:.0}\">{words}</text>\n",
            y - 10.0,
            x2 + 20.0
        ));
    }
    s.push_str("</g>\n</svg>\n");
    s
}

/// A cell's fill by its label.
fn fill(label: Option<Label>) -> &'static str {
    match label {
        Some(Label::Positive) => "#cfe8cf",
        Some(Label::Negative) => "#f3c9c9",
        None => "#e4e4e4",
    }
}

/// `text` in lines of at most `width` characters, broken at spaces (a
/// word longer than a line is a line of its own).
fn wrap(text: &str, width: usize) -> Vec<String> {
    let mut lines: Vec<String> = vec![];
    let mut line = String::new();
    for word in text.split(' ') {
        if !line.is_empty() && line.chars().count() + 1 + word.chars().count() > width {
            lines.push(std::mem::take(&mut line));
        }
        if !line.is_empty() {
            line.push(' ');
        }
        line.push_str(word);
    }
    if !line.is_empty() {
        lines.push(line);
    }
    lines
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
    let text = std::fs::read_to_string(path).map_err(|e| faber_driver::io_message(path, &e))?;
    serde_json::from_str(&text).map_err(|e| format!("{}: not a checkpoint: {e}", path.display()))
}

/// Writes a finished run's files: the learned hypothesis as source at
/// `output` (an example's state by name when `domain` defines it), the
/// trial log and the timeline beside it, as one set
/// (`faber_driver::write_atomic_set`): a failure writing any of them
/// replaces none.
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
    let log = serde_json::to_string_pretty(&learned.trials).unwrap_or_default();
    let picture = timeline(domain, &learned.trials, teacher_tool);
    let (log_file, picture_file) = (log_path(output), timeline_path(output));
    // One set: all three written in full before any replaces its old
    // version, the learned file last.
    faber_driver::write_atomic_set(&[
        (&log_file, log.as_bytes()),
        (&picture_file, picture.as_bytes()),
        (output, text.as_bytes()),
    ])
    .map_err(|e| e.to_string())
}

#[cfg(test)]
mod tests {
    use super::in_doubt;

    #[test]
    fn what_perception_doubted_is_named_by_its_object_or_its_place() {
        let w = |s: &str| s.to_string();
        assert_eq!(in_doubt(&[]), None);
        assert_eq!(
            in_doubt(&[
                w("`hook_n3` is named with a margin of 0.4 (below 2): another tool of the scene fits the image almost as well, so it is left out of the state"),
                w("`hook_n3` was not found"),
                w("a handle at (-0.098, 0.606) could not be named as any tool of the scene"),
            ])
            .as_deref(),
            Some("perception in doubt, left out: hook_n3, a handle at (-0.098, 0.606)")
        );
    }
}
