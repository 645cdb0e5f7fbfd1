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
//! Exit codes: 0 at least one answer; 1 none (`false.`), or errors in the
//! file, the state file or the goal; 2 an unreadable file, a missing state,
//! or an engine error while answering (answers found before it are printed
//! first).

use super::Exit;
use faber_compiler::{Diagnostic, FileId, SourceMap, Span, ir};
use faber_logic::toplevel::{self, Reply, Session};
use faber_logic::{Answer, Database, EngineError, Options, StateIndex};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Arguments of `faber query`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber query family.pl 'ancestor(tom, X)'\n  faber query domains/tube_pull/tube_pull.fab 'in_tube_side(cube, tube, S)' --state demo_state.fab\n  faber query lists.pl 'member(X, [a,b,c])' --limit 2 --json"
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

/// A usage or IO problem: printed, exit 2.
fn usage(msg: impl std::fmt::Display) -> Exit {
    eprintln!("faber: {msg}");
    Exit::Usage
}

/// Loads FILE into a database: a Prolog program (its directives' output
/// printed, load warnings on standard error) or a compiled domain.
fn load(args: &QueryArgs) -> Result<Database, Exit> {
    if !is_prolog(&args.file) {
        let domain = compile(&args.file, args.json)?;
        return Database::from_domain(&domain).map_err(|errs| {
            for e in errs {
                eprintln!("faber: {}: {e}", args.file.display());
            }
            Exit::Finding
        });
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
    Ok(db)
}

fn compile(path: &Path, json: bool) -> Result<ir::Domain, Exit> {
    let mut sources = SourceMap::new();
    let (domain, diags) = super::compile_file(&mut sources, path).map_err(usage)?;
    if !diags.is_empty() {
        crate::render::emit(&sources, &diags, json);
    }
    domain.ok_or(Exit::Finding)
}

/// The primitive state of `--state`, interned by name in `db`'s table.
fn load_state(args: &QueryArgs, db: &mut Database) -> Result<Option<StateIndex>, Exit> {
    let Some(path) = &args.state else {
        return Ok(None);
    };
    let d = compile(path, args.json)?;
    let state = match &args.state_name {
        Some(n) => d.states.iter().find(|s| d.name(s.name) == n),
        None => d.states.first(),
    };
    let Some(state) = state else {
        let what = args.state_name.as_deref().map_or_else(
            || "no `state` item".to_string(),
            |n| format!("no state named `{n}`"),
        );
        return Err(usage(format!("{}: {what}", path.display())));
    };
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
    let mut db = load(args)?;
    let state = load_state(args, &mut db)?;
    let goal = Goal::new(&args.goal);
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
