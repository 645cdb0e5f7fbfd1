//! `faber query FILE GOAL`: answers of a goal against a `.pl` program or a
//! `.fab` domain, printed as a Prolog top level prints them.
//!
//! ```text
//! $ faber query family.pl 'parent(tom, X)'
//! X = bob ;
//! X = liz.
//! ```
//!
//! `--state STATE.fab` gives the primitive state (object extents) that
//! spatial predicates are evaluated on: the file's `state NAME { … }` item
//! (the first, or `--state-name NAME`), its objects interned by name in the
//! database's symbol table. The protocol (which reply comes next, ` ;` or
//! `.`) is `faber_logic::toplevel::Session`'s; this module prints its
//! replies, as text or as one JSON object. Errors of the goal (syntax, or
//! an engine error such as a limit) are diagnostics at the goal's text.
//!
//! On a `.fab` domain the goal is checked first, as a clause body is
//! (`faber_compiler::check::check_goal`: unknown predicates with a
//! did-you-mean, arity, objects and values of the wrong sort), and spatial
//! literals range over objects of their parameters' sorts. Hypothesis
//! clauses are loaded only when asked (`--hypothesis tool_pose.hs`); a goal
//! that calls a hypothesis' concept without one gets a note saying so.
//! `.pl` programs are Prolog: their goals are not sort-checked.
//!
//! Exit codes: 0 at least one answer; 1 none (`false.`), or errors in the
//! file, the state file or the goal; 2 an unreadable file, a missing state,
//! or an engine error while answering (answers found before it are printed
//! first).

use super::{Exit, usage};
use faber_compiler::{Diagnostic, FileId, SourceMap, Span, ast, ir};
use faber_logic::toplevel::{self, Reply, Session};
use faber_logic::{Answer, Database, EngineError, Options, StateIndex};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Arguments of `faber query`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber query family.pl 'ancestor(tom, X)'\n  faber query domains/tube_pull/tube_pull.fab 'in_tube_side(cube, tube, S)' --state demo_state.fab\n  faber query domains/tube_pull/expected/initial.fab 'tool_pose(H, cube)' --hypothesis tool_pose.hs --state domains/tube_pull/tube_pull.fab\n  faber query lists.pl 'member(X, [a,b,c])' --limit 2 --json"
)]
pub struct QueryArgs {
    /// A Prolog program (`.pl`) or a faber domain (`.fab`).
    pub file: PathBuf,
    /// The goal, in Edinburgh syntax (a final `.` is optional).
    pub goal: String,
    /// Stop after this many answers.
    #[arg(long)]
    pub limit: Option<usize>,
    /// A `.fab` file with a `state NAME { obj: (xmin, ymin, xmax, ymax); … }` item.
    #[arg(long)]
    pub state: Option<PathBuf>,
    /// Which state of the `--state` file (default: the first).
    #[arg(long)]
    pub state_name: Option<String>,
    /// Load a hypothesis' clause: `CONCEPT.hs` (most specific) or
    /// `CONCEPT.hg` (most general); may be given more than once.
    #[arg(long, value_name = "NAME.hs|NAME.hg")]
    pub hypothesis: Vec<String>,
    /// Print the answers as JSON.
    #[arg(long)]
    pub json: bool,
    /// Inference limit (E0901 when exceeded).
    #[arg(long, default_value_t = 10_000_000)]
    pub max_steps: u64,
    /// Wall-clock limit in milliseconds (E0902 when exceeded).
    #[arg(long)]
    pub timeout_ms: Option<u64>,
}

fn is_prolog(p: &Path) -> bool {
    p.extension()
        .is_some_and(|e| e == "pl" || e == "pro" || e == "prolog")
}

/// Loads FILE into a database: a Prolog program (its directives' output
/// printed, load warnings on standard error) or a compiled domain, which is
/// returned too (for checking the goal and finding hypotheses).
fn load(args: &QueryArgs) -> Result<(Database, Option<ir::Domain>), Exit> {
    if !is_prolog(&args.file) {
        let (domain, _) = super::compile_domain(&args.file, args.json)?;
        let db = super::database(&args.file, &domain)?;
        return Ok((db, Some(domain)));
    }
    if !args.hypothesis.is_empty() {
        return Err(usage(format!(
            "{}: `--hypothesis` needs a `.fab` file: a Prolog program has no hypotheses",
            args.file.display()
        )));
    }
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| usage(format!("{}: {e}", args.file.display())))?;
    let mut sources = SourceMap::new();
    let file = sources.add(args.file.display().to_string(), text);
    let mut db = Database::new();
    let loaded = db.consult_source(&sources, file);
    if let Some(report) = &loaded.value {
        print!("{}", report.output);
    }
    if loaded.has_errors() {
        crate::render::emit(&sources, &loaded.diagnostics, args.json);
        return Err(Exit::Finding);
    }
    if !loaded.diagnostics.is_empty() {
        // warnings go to standard error even with --json: stdout is the answers' JSON
        crate::render::emit(&sources, &loaded.diagnostics, false);
    }
    Ok((db, None))
}

/// Loads the clauses `--hypothesis` names (`CONCEPT.hs`, `CONCEPT.hg`).
fn load_hypotheses(args: &QueryArgs, db: &mut Database, d: &ir::Domain) -> Result<(), Exit> {
    for spec in &args.hypothesis {
        let Some((name, which)) = spec
            .rsplit_once('.')
            .filter(|(_, w)| *w == "hs" || *w == "hg")
        else {
            return Err(usage(format!(
                "`--hypothesis {spec}`: name a hypothesis' clause as `CONCEPT.hs` or `CONCEPT.hg`"
            )));
        };
        let Some(h) = d.hypotheses.iter().find(|h| d.name(h.concept) == name) else {
            let known: Vec<String> = d
                .hypotheses
                .iter()
                .map(|h| format!("`{}`", d.name(h.concept)))
                .collect();
            let known = if known.is_empty() {
                "it has none".to_string()
            } else {
                format!("it has {}", known.join(", "))
            };
            return Err(usage(format!(
                "{}: no hypothesis for `{name}`; {known}",
                args.file.display()
            )));
        };
        let clause = if which == "hs" { &h.hs } else { &h.hg };
        let errors = db.consult(std::slice::from_ref(clause));
        if !errors.is_empty() {
            for e in errors {
                eprintln!("faber: {}: {spec}: {e}", args.file.display());
            }
            return Err(Exit::Finding);
        }
    }
    Ok(())
}

/// The hypothesis concepts a goal calls whose clauses were not loaded: each
/// gets a note naming `--hypothesis`, so that `false.` is not the only word.
fn note_unloaded_concepts(args: &QueryArgs, d: &ir::Domain, goal: &ast::Term) {
    let mut called = Vec::new();
    called_predicates(goal, &mut called);
    for h in &d.hypotheses {
        let concept = d.name(h.concept);
        let arity = match &h.hs.head {
            ir::Term::Compound(_, a) => a.len(),
            _ => 0,
        };
        let loaded = args
            .hypothesis
            .iter()
            .any(|s| s.rsplit_once('.').is_some_and(|(n, _)| n == concept));
        if !loaded && called.contains(&(concept, arity)) {
            eprintln!(
                "faber: note: `{concept}/{arity}` is the concept of a hypothesis in {}, whose clauses are not loaded; add `--hypothesis {concept}.hs` (or `{concept}.hg`) to query with them",
                args.file.display()
            );
        }
    }
}

/// The predicates a goal calls: its literals, through control constructs
/// and the goal arguments of built-ins (`findall/3`, `\+`, …).
fn called_predicates<'t>(t: &'t ast::Term, out: &mut Vec<(&'t str, usize)>) {
    let (name, args): (&str, &[ast::Term]) = match &t.kind {
        ast::TermKind::Atom(a) => (a, &[]),
        ast::TermKind::Compound { functor, args } => (functor, args),
        _ => return,
    };
    out.push((name, args.len()));
    if faber_compiler::builtins::is_builtin(name, args.len()) {
        for &i in faber_compiler::builtins::goal_args(name, args.len()) {
            if let Some(a) = args.get(i) {
                called_predicates(a, out);
            }
        }
    }
}

/// Checks a goal against the domain (diagnostics at the goal); true when it
/// may run. A goal that does not parse is left to the engine's reader,
/// which reports it.
fn goal_checks(args: &QueryArgs, d: &ir::Domain, goal: &Goal) -> bool {
    let text = &goal.sources.get(goal.file).text;
    let Some(term) = faber_compiler::syntax::parse_term(goal.file, text).value else {
        return true;
    };
    let diags = faber_compiler::check::check_goal(d, &term);
    if !diags.is_empty() {
        goal.emit(&diags, args.json);
    }
    if diags.iter().any(Diagnostic::is_error) {
        return false;
    }
    note_unloaded_concepts(args, d, &term);
    true
}

/// The primitive state of `--state`, interned by name in `db`'s table.
fn load_state(args: &QueryArgs, db: &mut Database) -> Result<Option<StateIndex>, Exit> {
    let Some(path) = &args.state else {
        return Ok(None);
    };
    let (d, _) = super::compile_domain(path, args.json)?;
    let state = super::named_state(&d, args.state_name.as_deref())
        .map_err(|what| usage(format!("{}: {what}", path.display())))?;
    StateIndex::from_state(db, state, &d.symbols)
        .map(Some)
        .map_err(|e| usage(format!("{}: {e}", path.display())))
}

/// The goal as a source of its own, so that its diagnostics point into it.
struct Goal {
    sources: SourceMap,
    file: FileId,
}

impl Goal {
    fn new(text: &str) -> Goal {
        let mut sources = SourceMap::new();
        let file = sources.add("<goal>", text.to_string());
        Goal { sources, file }
    }

    fn span(&self) -> Span {
        Span::new(self.file, 0, self.sources.get(self.file).text.len())
    }

    fn emit(&self, diags: &[Diagnostic], json: bool) {
        crate::render::emit(&self.sources, diags, json);
    }
}

/// What was replied, for the JSON object and the exit code.
#[derive(Default)]
struct Outcome {
    answers: Vec<serde_json::Value>,
    output: String,
    error: Option<EngineError>,
}

/// Prints the replies as a top level does (text mode) or collects them
/// (`--json`).
fn reply_all(db: &Database, session: &mut Session<'_>, json: bool) -> Outcome {
    let mut out = Outcome::default();
    for reply in session {
        match reply {
            Reply::Output(text) if json => out.output.push_str(&text),
            Reply::Output(text) => print!("{text}"),
            Reply::Answer { answer, last } => {
                if !json {
                    let end = if last { "." } else { " ;" };
                    println!("{}{end}", toplevel::format_answer(db, &answer));
                }
                out.answers.push(answer_json(db, &answer));
            }
            Reply::False if !json => println!("false."),
            Reply::False => {}
            Reply::Error(e) => out.error = Some(e),
        }
    }
    out
}

/// An answer as a JSON object: each binding's value as text, variables `_G<n>`.
fn answer_json(db: &Database, a: &Answer) -> serde_json::Value {
    let mut obj = serde_json::Map::new();
    for b in &a.bindings {
        let text = toplevel::write_with(db, a, &b.value, &|n| format!("_G{n}"));
        obj.insert(b.name.clone(), serde_json::Value::String(text));
    }
    serde_json::Value::Object(obj)
}

/// Runs `faber query`.
pub fn run(args: &QueryArgs) -> Exit {
    match answer(args) {
        Ok(e) | Err(e) => e,
    }
}

fn answer(args: &QueryArgs) -> Result<Exit, Exit> {
    let (mut db, domain) = load(args)?;
    let goal = Goal::new(&args.goal);
    if let Some(d) = &domain {
        load_hypotheses(args, &mut db, d)?;
        if !goal_checks(args, d, &goal) {
            return Err(Exit::Finding);
        }
    }
    let state = load_state(args, &mut db)?;
    let prepared = db.query_source(&goal.sources, goal.file);
    let Some(q) = prepared.value else {
        goal.emit(&prepared.diagnostics, args.json);
        return Err(Exit::Finding);
    };
    let opts = Options {
        max_steps: Some(args.max_steps),
        timeout: args.timeout_ms.map(Duration::from_millis),
        ..Options::default()
    };
    let mut session =
        Session::new(&db, &q, opts, state).with_limit(args.limit.unwrap_or(usize::MAX));
    let out = reply_all(&db, &mut session, args.json);
    if args.json {
        let err = out.error.as_ref().map(|e| {
            serde_json::json!({ "code": e.code(), "message": e.to_string(), "formal": e.formal() })
        });
        let v = serde_json::json!({
            "answers": out.answers,
            "count": session.answers(),
            "more": session.stopped_at_limit(),
            "output": out.output,
            "error": err,
        });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    }
    if let Some(e) = out.error {
        if !args.json {
            goal.emit(&[e.to_diagnostic(goal.span())], false);
        }
        return Ok(Exit::Usage);
    }
    Ok(if session.answers() == 0 {
        Exit::Finding
    } else {
        Exit::Ok
    })
}
