//! `faber query FILE GOAL`: answers of a goal against a `.pl` program or a
//! `.fab` domain, printed as a Prolog top level prints them. Without a
//! GOAL, `faber query FILE` is an interactive top level (`super::repl`),
//! which uses this module's loading and checking.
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
//! database's symbol table. Without `--state`, a `.fab` FILE that has a
//! `state` item is its own state (`--state-name`, or its first). The protocol (which reply comes next, ` ;` or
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
//! Answers print as SWI-Prolog 9's top level prints them
//! (`faber_logic::toplevel::format_answer`): one binding a line, `f(A, B)`
//! and `[1, 2]` with SWI's spacing, cut at depth 10 (`[1, 2, 3, 4, 5, 6,
//! 7, 8, 9|...]`) unless `--full`. A call of an unknown procedure at run time
//! says what the database has: the arities the name is defined with
//! (`` `app` takes 3 arguments, found 2 arguments ``) or a predicate of a
//! similar name (`faber_logic::toplevel::error_diagnostic`).
//!
//! With `--json`, standard output is one JSON object whatever happens:
//! `answers` (each binding's value as text), `count`, `more`, `output`,
//! `error` (`null`, or its `code` — `null` for a usage problem —,
//! `message`, and for an engine error its ISO `formal` term) and
//! `diagnostics` (spans with line and column, as `faber check --json`).
//!
//! Exit codes: 0 at least one answer; 1 none (`false.`), errors in the
//! file, the state file or the goal, or an engine error while answering (a
//! limit, an unknown procedure; answers found before it are printed
//! first); 2 an unreadable file or a missing state.

use super::{Exit, usage};
use faber_compiler::{Diagnostic, FileId, SourceMap, Span, ast, ir};
use faber_logic::toplevel::{self, Reply, Session};
use faber_logic::{Answer, Database, EngineError, Options, StateIndex};
use std::path::{Path, PathBuf};
use std::time::Duration;

/// Arguments of `faber query`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber query examples/family.pl 'ancestor(tom, X)'\n  faber query domains/tube_pull/tube_pull.fab 'in_tube_side(cube, tube, S)' --state domains/tube_pull/tube_pull.fab\n  faber query domains/tube_pull/expected/initial.fab 'tool_pose(H, cube)' --hypothesis tool_pose.hs --state domains/tube_pull/tube_pull.fab\n  faber query examples/family.pl 'member(X, [a,b,c])' --limit 2 --json\n  faber query examples/family.pl   # a top level: ?- ancestor(tom, X).  then ; the next answer, Enter stop, halt. leaves"
)]
pub struct QueryArgs {
    /// A Prolog program (`.pl`) or a faber domain (`.fab`).
    pub file: PathBuf,
    /// The goal, in Edinburgh syntax (a final `.` is optional); without
    /// one, an interactive top level (`?- ` prompt; `halt.` leaves).
    pub goal: Option<String>,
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
    /// Print answers in full: SWI-Prolog's top level (and faber's, by
    /// default) cuts them at depth 10 (`[1, 2, 3, 4, 5, 6, 7, 8, 9|...]`).
    #[arg(long)]
    pub full: bool,
    /// Inference limit (E0901 when exceeded).
    #[arg(long, default_value_t = 10_000_000)]
    pub max_steps: u64,
    /// Wall-clock limit in milliseconds (E0902 when exceeded).
    #[arg(long)]
    pub timeout_ms: Option<u64>,
    /// Unify with the occurs check, as SWI-Prolog's `occurs_check` flag
    /// set to `true`: `X = f(X)` fails instead of making a cyclic term.
    #[arg(long)]
    pub occurs_check: bool,
}

/// The engine's memory limit for this machine: a quarter of the smallest of
/// the address-space limit (`ulimit -v`), the cgroup's memory limit and the
/// physical memory (E0906 when exceeded; see `faber_logic::limits`).
pub(super) fn machine_max_cells() -> usize {
    let read = |p: &str| std::fs::read_to_string(p).ok();
    faber_logic::limits::fitted_max_cells(
        read("/proc/self/limits").as_deref(),
        read("/sys/fs/cgroup/memory.max").as_deref(),
        read("/proc/meminfo").as_deref(),
    )
}

pub(super) fn is_prolog(p: &Path) -> bool {
    p.extension()
        .is_some_and(|e| e == "pl" || e == "pro" || e == "prolog")
}

/// Loads FILE into a database: a Prolog program (its directives' output
/// printed, load warnings on standard error) or a compiled domain, which is
/// returned too (for checking the goal and finding hypotheses).
pub(super) fn load(args: &QueryArgs) -> Result<(Database, Option<ir::Domain>), Exit> {
    if !is_prolog(&args.file) {
        let domain = compile(args, &args.file)?;
        let db = Database::from_domain(&domain).map_err(|errs| {
            let msg: Vec<String> = errs
                .iter()
                .map(|e| format!("{}: {e}", args.file.display()))
                .collect();
            fail_usage(args, msg.join("\n"))
        })?;
        return Ok((db, Some(domain)));
    }
    if !args.hypothesis.is_empty() {
        return Err(fail_usage(
            args,
            format!(
                "{}: `--hypothesis` needs a `.fab` file: a Prolog program has no hypotheses",
                args.file.display()
            ),
        ));
    }
    let text = std::fs::read_to_string(&args.file)
        .map_err(|e| fail_usage(args, faber_driver::io_message(&args.file, &e)))?;
    let mut sources = SourceMap::new();
    let file = sources.add(args.file.display().to_string(), text);
    let mut db = Database::new();
    let loaded = db.consult_source(&sources, file);
    if let Some(report) = &loaded.value {
        // with --json standard output is the document: the directives'
        // output goes to standard error
        if args.json {
            eprint!("{}", report.output);
        } else {
            print!("{}", report.output);
        }
    }
    if loaded.has_errors() {
        return Err(fail_diags(args, &sources, &loaded.diagnostics));
    }
    if !loaded.diagnostics.is_empty() {
        // warnings go to standard error even with --json: stdout is the answers' JSON
        crate::render::emit(&sources, &loaded.diagnostics, false);
    }
    Ok((db, None))
}

/// Compiles a `.fab` file (FILE or `--state`): its warnings on standard
/// error, its errors ending the command.
pub(super) fn compile(args: &QueryArgs, path: &Path) -> Result<ir::Domain, Exit> {
    let mut sources = SourceMap::new();
    let reported = super::compile_file(&mut sources, path).map_err(|e| fail_usage(args, e))?;
    match reported.value {
        Some(d) if !reported.has_errors() => {
            crate::render::emit_some(&sources, &reported.diagnostics, false);
            Ok(d)
        }
        _ => Err(fail_diags(args, &sources, &reported.diagnostics)),
    }
}

/// The JSON object of `--json` (see the module docs).
fn json_report(
    answers: &[serde_json::Value],
    count: usize,
    more: bool,
    output: &str,
    error: serde_json::Value,
    diagnostics: serde_json::Value,
) {
    let v = serde_json::json!({
        "answers": answers,
        "count": count,
        "more": more,
        "output": output,
        "error": error,
        "diagnostics": diagnostics,
    });
    crate::document::finish(v);
}

/// Ends the command on diagnostics with errors (exit 1): rendered, or
/// with `--json` the JSON object with the first error as `error`.
fn fail_diags(args: &QueryArgs, sources: &SourceMap, diags: &[Diagnostic]) -> Exit {
    if args.json {
        let error = diags.iter().find(|d| d.is_error()).map_or(
            serde_json::Value::Null,
            |d| serde_json::json!({ "code": d.code, "message": d.message }),
        );
        json_report(
            &[],
            0,
            false,
            "",
            error,
            crate::render::to_json(sources, diags),
        );
    } else {
        crate::render::emit(sources, diags, false);
    }
    Exit::Finding
}

/// Ends the command on a usage problem (exit 2): one line on standard
/// error, or with `--json` the JSON object with a `null` code.
fn fail_usage(args: &QueryArgs, msg: impl std::fmt::Display) -> Exit {
    if args.json {
        let error = serde_json::json!({ "code": null, "message": msg.to_string() });
        json_report(&[], 0, false, "", error, serde_json::json!([]));
        Exit::Usage
    } else {
        usage(msg)
    }
}

/// Loads the clauses `--hypothesis` names (`CONCEPT.hs`, `CONCEPT.hg`).
pub(super) fn load_hypotheses(
    args: &QueryArgs,
    db: &mut Database,
    d: &ir::Domain,
) -> Result<(), Exit> {
    for spec in &args.hypothesis {
        let Some((name, which)) = spec
            .rsplit_once('.')
            .filter(|(_, w)| *w == "hs" || *w == "hg")
        else {
            return Err(fail_usage(
                args,
                format!(
                    "`--hypothesis {spec}`: name a hypothesis' clause as `CONCEPT.hs` or `CONCEPT.hg`"
                ),
            ));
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
            return Err(fail_usage(
                args,
                format!(
                    "{}: no hypothesis for `{name}`; {known}",
                    args.file.display()
                ),
            ));
        };
        let clause = if which == "hs" { &h.hs } else { &h.hg };
        let errors = db.consult(std::slice::from_ref(clause));
        if !errors.is_empty() {
            let msg: Vec<String> = errors
                .iter()
                .map(|e| format!("{}: {spec}: {e}", args.file.display()))
                .collect();
            fail_usage(args, msg.join("\n"));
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
pub(super) fn goal_checks(args: &QueryArgs, d: &ir::Domain, goal: &Goal) -> bool {
    let text = &goal.sources.get(goal.file).text;
    let Some(term) = faber_compiler::syntax::parse_term(goal.file, text).value else {
        return true;
    };
    let diags = faber_compiler::check::check_goal(d, &term);
    if diags.iter().any(Diagnostic::is_error) {
        fail_diags(args, &goal.sources, &diags);
        return false;
    }
    if !diags.is_empty() {
        goal.emit(&diags, false);
    }
    note_unloaded_concepts(args, d, &term);
    true
}

/// The primitive state spatial literals are evaluated on, interned by name
/// in `db`'s table: `--state`'s, or else the state FILE itself defines
/// (a `.fab` domain with a `state` item: `--state-name`, or its first).
pub(super) fn load_state(
    args: &QueryArgs,
    db: &mut Database,
    domain: Option<&ir::Domain>,
) -> Result<Option<StateIndex>, Exit> {
    let compiled;
    let (d, path) = match &args.state {
        Some(path) => {
            compiled = compile(args, path)?;
            (&compiled, path)
        }
        None => match domain.filter(|d| !d.states.is_empty()) {
            Some(d) => (d, &args.file),
            None => return Ok(None),
        },
    };
    let state = super::named_state(d, args.state_name.as_deref())
        .map_err(|what| fail_usage(args, format!("{}: {what}", path.display())))?;
    StateIndex::from_state(db, state, &d.symbols)
        .map(Some)
        .map_err(|e| fail_usage(args, format!("{}: {e}", path.display())))
}

/// The goal as a source of its own, so that its diagnostics point into it.
pub(super) struct Goal {
    pub(super) sources: SourceMap,
    pub(super) file: FileId,
}

impl Goal {
    pub(super) fn new(text: &str) -> Goal {
        let mut sources = SourceMap::new();
        let file = sources.add("<goal>", text.to_string());
        Goal { sources, file }
    }

    pub(super) fn span(&self) -> Span {
        Span::new(self.file, 0, self.sources.get(self.file).text.len())
    }

    pub(super) fn emit(&self, diags: &[Diagnostic], json: bool) {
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
fn reply_all(db: &Database, session: &mut Session<'_>, json: bool, full: bool) -> Outcome {
    let mut out = Outcome::default();
    let depth = (!full).then_some(toplevel::ANSWER_MAX_DEPTH);
    for reply in session {
        match reply {
            Reply::Output(text) if json => out.output.push_str(&text),
            Reply::Output(text) => print!("{text}"),
            Reply::Answer { answer, last } => {
                if !json {
                    let text = toplevel::format_answer_with(db, &answer, depth);
                    println!("{text}{}", toplevel::answer_end(&text, last));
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

/// An answer as a JSON object: each binding's value as text, variables
/// `_G<n>`; a cyclic answer's `% where` substitutions (`_S1`, …) as keys of
/// their own, so that the values stay finite and say the whole term.
fn answer_json(db: &Database, a: &Answer) -> serde_json::Value {
    let mut obj = serde_json::Map::new();
    let text = |v| toplevel::write_with(db, a, v, &|n| format!("_G{n}"));
    for b in &a.bindings {
        obj.insert(b.name.clone(), serde_json::Value::String(text(&b.value)));
        for (name, v) in &b.cycles {
            obj.insert(name.clone(), serde_json::Value::String(text(v)));
        }
    }
    serde_json::Value::Object(obj)
}

/// Runs `faber query`.
pub fn run(args: &QueryArgs) -> Exit {
    let Some(goal) = &args.goal else {
        return super::repl::run(args);
    };
    if args.json {
        crate::document::begin("query");
    }
    match answer(args, goal) {
        Ok(e) | Err(e) => e,
    }
}

fn answer(args: &QueryArgs, goal: &str) -> Result<Exit, Exit> {
    let (mut db, domain) = load(args)?;
    let goal = Goal::new(goal);
    if let Some(d) = &domain {
        load_hypotheses(args, &mut db, d)?;
        if !goal_checks(args, d, &goal) {
            return Err(Exit::Finding);
        }
    }
    let state = load_state(args, &mut db, domain.as_ref())?;
    let prepared = db.query_source(&goal.sources, goal.file);
    let Some(q) = prepared.value else {
        return Err(fail_diags(args, &goal.sources, &prepared.diagnostics));
    };
    let opts = Options {
        max_steps: Some(args.max_steps),
        timeout: args.timeout_ms.map(Duration::from_millis),
        max_cells: machine_max_cells(),
        occurs_check: args.occurs_check,
        ..Options::default()
    };
    let mut session =
        Session::new(&db, &q, opts, state).with_limit(args.limit.unwrap_or(usize::MAX));
    let out = reply_all(&db, &mut session, args.json, args.full);
    let diag = out
        .error
        .as_ref()
        .map(|e| toplevel::error_diagnostic(&db, e, goal.span()));
    if args.json {
        let err = match (&out.error, &diag) {
            (Some(e), Some(d)) => {
                serde_json::json!({ "code": e.code(), "message": d.message, "formal": e.formal() })
            }
            _ => serde_json::Value::Null,
        };
        let diags = crate::render::to_json(&goal.sources, diag.as_slice());
        json_report(
            &out.answers,
            session.answers(),
            session.stopped_at_limit(),
            &out.output,
            err,
            diags,
        );
    }
    if let Some(d) = diag {
        if !args.json {
            goal.emit(&[d], false);
        }
        // An engine error (a limit, an unknown procedure) is a finding, as
        // a goal's syntax error is: the README's exit codes.
        return Ok(Exit::Finding);
    }
    Ok(if session.answers() == 0 {
        Exit::Finding
    } else {
        Exit::Ok
    })
}
