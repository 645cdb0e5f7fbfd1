//! `faber test FILE…`: each hypothesis' hs and hg on its own labelled
//! examples (and, with `--state S`, on a state of another file), reported
//! per example: covered or not, and whether that agrees with the label.
//!
//! ```text
//! $ faber test domains/tube_pull/expected/initial.fab
//! domains/tube_pull/expected/initial.fab: hypothesis tool_pose
//!   example 1 (positive, real) tool_pose(hook_n3_handle, cube) in teacher_placed: covered by hs and hg: agrees
//! 1 example: all agree with their labels
//! ```
//!
//! A hypothesis is also tested on the examples of its concept that stand
//! in `examples concept { … }` blocks of the file (or of a file it uses
//! wholesale), each block shown with its place (`FILE:LINE`; `"set"` in
//! JSON). Examples of a concept with no hypothesis in the file are
//! reported as untested, and make the exit 1: a test set is written to be
//! run (`use` the hypothesis' file beside it).
//!
//! A version space agrees with its examples when both boundaries cover
//! every positive example and neither covers a negative one; the test
//! itself is `faber_logic::test_hypothesis`, this module prints it. The
//! atoms of the examples are also tested in the `--state` state (there is
//! no label to agree with there; it shows what a hypothesis would say of a
//! new scene).
//!
//! An example the learner could not explain is marked so in the file
//! (`example 5 negative sim: … unexplained "no literal separates it from
//! the positives (covered by hs and hg)";`, as `faber learn` writes it): its
//! disagreement is a marked exception, shown with the reason and listed in
//! the summary, and does not fail the test; an unmarked disagreement does.
//! A marked example that agrees is said to need its mark no more. In JSON,
//! a marked example carries its `"unexplained"` reason, `"disagreements"`
//! counts the unmarked ones only, and `"unexplained"` the marked
//! exceptions (when there are any).
//!
//! Exit codes: 0 every example agrees or is a marked exception; 1 an example disagrees, an example
//! set has no hypothesis to test it, a file has errors, or an engine error
//! (a limit) while testing; 2 an unreadable file or a missing state.

use super::Exit;
use faber_compiler::unlower::VarNames;
use faber_compiler::{SourceMap, ir};
use faber_logic::{Boundaries, Covered, Database, EngineError, ExampleTest, Options, StateIndex};
use serde_json::{Value, json};
use std::path::{Path, PathBuf};

/// Arguments of `faber test`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber test domains/tube_pull/expected/initial.fab\n  faber test domains/tube_pull/expected/initial.fab domains/tube_pull/expected/final.fab --json\n  faber test domains/tube_pull/expected/final.fab --state examples/teacher_mirrored.fab --state-name teacher_mirrored"
)]
pub struct Args {
    /// `.fab` files with `hypothesis` items.
    #[arg(required = true)]
    pub files: Vec<PathBuf>,
    /// A `.fab` file with a `state` item: every example's atom is also
    /// tested in it.
    #[arg(long)]
    pub state: Option<PathBuf>,
    /// Which state of the `--state` file (default: the first).
    #[arg(long)]
    pub state_name: Option<String>,
    /// Print the results as one JSON object on standard output.
    #[arg(long)]
    pub json: bool,
    /// Inference limit of each coverage test (E0901 when exceeded).
    #[arg(long, default_value_t = 10_000_000)]
    pub max_steps: u64,
}

/// The `--state` state, with the symbol table it was compiled with.
struct Given {
    state: ir::State,
    symbols: ir::Interner,
    name: String,
}

/// Runs `faber test`.
pub fn run(args: &Args) -> Exit {
    if args.json {
        crate::document::begin("test");
    }
    let given = match load_given(args) {
        Ok(g) => g,
        Err(e) => return e,
    };
    let mut exit = Exit::Ok;
    let mut files = Vec::new();
    let mut tally = Tally::default();
    for path in &args.files {
        match test_file(args, path, given.as_ref(), &mut tally) {
            Ok(v) => files.push(v),
            Err(e) => {
                exit = worse(exit, e);
                files.push(json!({ "file": path.display().to_string(), "error": true }));
            }
        }
    }
    if tally.disagree > 0 || tally.untested > 0 {
        exit = worse(exit, Exit::Finding);
    }
    if args.json {
        let mut v = json!({
            "files": files,
            "examples": tally.examples,
            "disagreements": tally.disagree,
        });
        if !tally.marked.is_empty() {
            v["unexplained"] = json!(tally.marked.len());
        }
        if tally.untested > 0 {
            v["untested"] = json!(tally.untested);
        }
        crate::document::finish(v);
    } else {
        println!("{}", tally.summary());
    }
    exit
}

/// The more serious of two exits (usage over finding over success).
fn worse(a: Exit, b: Exit) -> Exit {
    let rank = |e: Exit| match e {
        Exit::Ok => 0,
        Exit::Finding => 1,
        Exit::Usage => 2,
    };
    if rank(b) > rank(a) { b } else { a }
}

/// Examples seen and disagreements found, over all files, the marked
/// exceptions (disagreements the file marks `unexplained`: file and
/// trial), and examples left untested for want of a hypothesis.
#[derive(Default)]
struct Tally {
    examples: usize,
    disagree: usize,
    marked: Vec<(String, u32)>,
    untested: usize,
}

impl Tally {
    fn summary(&self) -> String {
        let n = self.examples;
        let s = if n == 1 { "" } else { "s" };
        let tested = match self.disagree {
            0 if n == 0 => "no examples to test".to_string(),
            0 => format!("{n} example{s}: all agree with their labels"),
            1 => format!("{n} example{s}: 1 disagrees with its label"),
            d => format!("{n} example{s}: {d} disagree with their labels"),
        };
        let verb = if self.marked.len() == 1 {
            "disagrees"
        } else {
            "disagree"
        };
        let tested = match (self.marked.len(), self.disagree) {
            (0, _) => tested,
            (m, 0) => format!(
                "{n} example{s}: {} agree with their labels, {m} {verb} as marked unexplained ({})",
                n - m,
                self.marked_list()
            ),
            (m, _) => format!(
                "{tested}; {m} more {verb} as marked unexplained ({})",
                self.marked_list()
            ),
        };
        match self.untested {
            0 => tested,
            1 => format!("{tested}; 1 example untested (no hypothesis)"),
            u => format!("{tested}; {u} examples untested (no hypothesis)"),
        }
    }
}

impl Tally {
    /// The marked exceptions, by file: `f.fab: examples 5, 6`.
    fn marked_list(&self) -> String {
        let mut files: Vec<(&str, Vec<String>)> = Vec::new();
        for (file, trial) in &self.marked {
            match files.iter_mut().find(|(f, _)| f == file) {
                Some((_, ts)) => ts.push(trial.to_string()),
                None => files.push((file, vec![trial.to_string()])),
            }
        }
        let parts: Vec<String> = files
            .iter()
            .map(|(f, ts)| {
                let s = if ts.len() == 1 { "" } else { "s" };
                format!("{f}: example{s} {}", ts.join(", "))
            })
            .collect();
        parts.join("; ")
    }
}

fn load_given(args: &Args) -> Result<Option<Given>, Exit> {
    let Some(path) = &args.state else {
        return Ok(None);
    };
    // diagnostics go to standard error: standard output is the results'
    let (d, _) = super::compile_domain(path, false)?;
    let state = super::named_state(&d, args.state_name.as_deref())
        .map_err(|what| super::usage(format!("{}: {what}", path.display())))?;
    Ok(Some(Given {
        name: d.name(state.name).to_string(),
        state: state.clone(),
        symbols: d.symbols.clone(),
    }))
}

/// Tests every hypothesis of one file, on its own examples and on the
/// example sets of its concept; its results as JSON (and, in text mode,
/// printed on the way).
fn test_file(
    args: &Args,
    path: &Path,
    given: Option<&Given>,
    tally: &mut Tally,
) -> Result<Value, Exit> {
    let (d, sources) = super::compile_domain(path, false)?;
    let mut db = super::database(path, &d)?;
    let state = match given {
        Some(g) => Some(
            StateIndex::from_state(&mut db, &g.state, &g.symbols)
                .map_err(|e| super::usage(format!("{}: {e}", path.display())))?,
        ),
        None => None,
    };
    if d.hypotheses.is_empty() && d.example_sets.is_empty() && !args.json {
        println!("{}: no hypotheses", path.display());
    }
    let run = FileRun {
        args,
        path,
        d: &d,
        sources: &sources,
        given,
        state,
        opts: Options {
            max_steps: Some(args.max_steps),
            ..Options::default()
        },
    };
    let mut hypotheses = Vec::new();
    for h in &d.hypotheses {
        hypotheses.push(run.hypothesis(&mut db, h, tally)?);
    }
    let mut v = json!({ "file": path.display().to_string(), "hypotheses": hypotheses });
    let untested = run.untested(tally);
    if !untested.is_empty() {
        v["untested"] = Value::Array(untested);
    }
    Ok(v)
}

/// What testing one file's hypotheses needs at hand.
struct FileRun<'a> {
    args: &'a Args,
    path: &'a Path,
    d: &'a ir::Domain,
    sources: &'a SourceMap,
    given: Option<&'a Given>,
    /// The `--state` state, indexed with this file's symbols.
    state: Option<StateIndex>,
    opts: Options,
}

impl FileRun<'_> {
    /// One hypothesis on its own examples, then on each example set of its
    /// concept (headed by the set's place in text, `"set"` in JSON).
    fn hypothesis(
        &self,
        db: &mut Database,
        h: &ir::Hypothesis,
        tally: &mut Tally,
    ) -> Result<Value, Exit> {
        let concept = self.d.name(h.concept);
        if !self.args.json {
            println!("{}: hypothesis {concept}", self.path.display());
        }
        let bounds = db
            .prepare_boundaries(h)
            .map_err(|e| self.engine_error(h, &e))?;
        let tests = self.tests(db, &bounds, h, &h.examples)?;
        let mut examples = self.report(&h.examples, &tests, None, tally);
        for set in self
            .d
            .example_sets
            .iter()
            .filter(|s| s.concept == h.concept)
        {
            let place = self.place(set);
            if !self.args.json {
                println!("  examples {concept} at {place}:");
            }
            let tests = self.tests(db, &bounds, h, &set.examples)?;
            examples.extend(self.report(&set.examples, &tests, Some(&place), tally));
        }
        Ok(json!({ "concept": concept, "examples": examples }))
    }

    /// hs and hg of `h` (prepared as `bounds`) on `examples`; an engine
    /// error is a usage exit.
    fn tests(
        &self,
        db: &Database,
        bounds: &Boundaries,
        h: &ir::Hypothesis,
        examples: &[ir::Example],
    ) -> Result<Vec<ExampleTest>, Exit> {
        bounds
            .test(db, examples, self.opts.clone(), self.state.as_ref())
            .map_err(|e| self.engine_error(h, &e))
    }

    /// An engine error while testing `h`: a finding (exit 1), as an
    /// engine error is for every command.
    fn engine_error(&self, h: &ir::Hypothesis, e: &EngineError) -> Exit {
        eprintln!(
            "faber: {}: hypothesis {}: {e} [{}]",
            self.path.display(),
            self.d.name(h.concept),
            e.code()
        );
        Exit::Finding
    }

    /// Tallies and prints (in text mode) tested examples; their JSON, with
    /// the set's place for the examples of a set.
    fn report(
        &self,
        examples: &[ir::Example],
        tests: &[ExampleTest],
        set: Option<&str>,
        tally: &mut Tally,
    ) -> Vec<Value> {
        let indent = if set.is_some() { 4 } else { 2 };
        let mut out = Vec::with_capacity(tests.len());
        for t in tests {
            let ex = &examples[t.index];
            let agrees = t.own.agrees(ex.label);
            tally.examples += 1;
            if !agrees {
                match ex.unexplained {
                    Some(_) => tally
                        .marked
                        .push((self.path.display().to_string(), ex.trial)),
                    None => tally.disagree += 1,
                }
            }
            let shown = Shown::new(self.d, ex, t, self.given);
            if !self.args.json {
                shown.print(agrees, indent);
            }
            let mut v = shown.json(agrees);
            if let Some(place) = set {
                v["set"] = json!(place);
            }
            out.push(v);
        }
        out
    }

    /// The example sets of concepts the file has no hypothesis for: each
    /// reported (in text mode), tallied as untested, and as JSON.
    fn untested(&self, tally: &mut Tally) -> Vec<Value> {
        let d = self.d;
        let mut out = Vec::new();
        for set in &d.example_sets {
            if d.hypotheses.iter().any(|h| h.concept == set.concept) {
                continue;
            }
            let (concept, place, n) = (d.name(set.concept), self.place(set), set.examples.len());
            tally.untested += n;
            if !self.args.json {
                let s = if n == 1 { "" } else { "s" };
                println!(
                    "{}: examples {concept} at {place}: {n} example{s} untested: no hypothesis of `{concept}` (`use` a file with one)",
                    self.path.display()
                );
            }
            out.push(json!({ "concept": concept, "set": place, "examples": n }));
        }
        out
    }

    /// Where an example set is written: `FILE:LINE` of its `examples`.
    fn place(&self, set: &ir::ExampleSet) -> String {
        match set.span {
            Some(sp) => {
                let file = self.sources.get(sp.file);
                let (line, _) = file.line_col(sp.start as usize);
                format!("{}:{line}", file.name)
            }
            None => self.path.display().to_string(),
        }
    }
}

/// One tested example, in words.
struct Shown<'a> {
    ex: &'a ir::Example,
    test: &'a ExampleTest,
    atom: String,
    state: String,
    given: Option<&'a str>,
}

impl<'a> Shown<'a> {
    fn new(
        d: &ir::Domain,
        ex: &'a ir::Example,
        test: &'a ExampleTest,
        given: Option<&'a Given>,
    ) -> Shown<'a> {
        let atom = faber_compiler::print::term(&faber_compiler::unlower::term(
            &ex.atom,
            &d.symbols,
            VarNames::Letters,
        ));
        let state = match d.name(ex.state.name) {
            "_" => "its own state".to_string(),
            n => n.to_string(),
        };
        Shown {
            ex,
            test,
            atom,
            state,
            given: given.map(|g| g.name.as_str()),
        }
    }

    fn label(&self) -> &'static str {
        match self.ex.label {
            ir::Label::Positive => "positive",
            ir::Label::Negative => "negative",
        }
    }

    fn medium(&self) -> &'static str {
        match self.ex.medium {
            ir::Medium::Sim => "sim",
            ir::Medium::Real => "real",
        }
    }

    /// The example's line at `indent` columns, and its coverage in the
    /// `--state` state below it.
    fn print(&self, agrees: bool, indent: usize) {
        let verdict = if let Some(why) = &self.ex.unexplained {
            if agrees {
                "agrees (marked unexplained, but the hypothesis explains it now: the mark can go)"
                    .to_string()
            } else {
                format!("disagrees as marked: unexplained: {why}")
            }
        } else if agrees {
            "agrees".to_string()
        } else {
            let want = match self.ex.label {
                ir::Label::Positive => "a positive example must be covered by hs and hg",
                ir::Label::Negative => "a negative example must be covered by neither",
            };
            format!("DISAGREES ({want})")
        };
        let pad = " ".repeat(indent);
        println!(
            "{pad}example {} ({}, {}) {} in {}: {}: {verdict}",
            self.ex.trial,
            self.label(),
            self.medium(),
            self.atom,
            self.state,
            coverage(self.test.own),
        );
        if let (Some(c), Some(name)) = (self.test.given, self.given) {
            println!("{pad}  in {name} (--state): {}", coverage(c));
        }
    }

    fn json(&self, agrees: bool) -> Value {
        let given = match (self.test.given, self.given) {
            (Some(c), Some(name)) => json!({ "state": name, "hs": c.hs, "hg": c.hg }),
            _ => Value::Null,
        };
        let mut v = json!({
            "trial": self.ex.trial,
            "label": self.label(),
            "medium": self.medium(),
            "atom": self.atom,
            "state": self.state,
            "hs": self.test.own.hs,
            "hg": self.test.own.hg,
            "agrees": agrees,
            "given": given,
        });
        if let Some(why) = &self.ex.unexplained {
            v["unexplained"] = json!(why);
        }
        v
    }
}

/// Which boundaries cover an example, in words.
fn coverage(c: Covered) -> &'static str {
    match (c.hs, c.hg) {
        (true, true) => "covered by hs and hg",
        (true, false) => "covered by hs only",
        (false, true) => "covered by hg only",
        (false, false) => "covered by neither",
    }
}
