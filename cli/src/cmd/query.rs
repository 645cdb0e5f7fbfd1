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
//! (the first, or `--state-name NAME`). Exit codes: 0 at least one answer,
//! 1 none (`false.`), 2 an error (bad file, bad goal, a limit, a runtime
//! error; answers found before it are printed first).

use faber_compiler::{SourceMap, ir};
use faber_logic::{Database, EngineError, Options, StateIndex, toplevel};
use std::path::PathBuf;
use std::process::ExitCode;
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

fn is_prolog(p: &std::path::Path) -> bool {
    p.extension()
        .is_some_and(|e| e == "pl" || e == "pro" || e == "prolog")
}

/// Loads FILE into a database.
fn load(args: &QueryArgs) -> Result<Database, ExitCode> {
    if is_prolog(&args.file) {
        let text = std::fs::read_to_string(&args.file)
            .map_err(|e| super::fail(format!("{}: {e}", args.file.display())))?;
        let mut sources = SourceMap::new();
        let file = sources.add(args.file.display().to_string(), text);
        let mut db = Database::new();
        let report = match db.consult_source(&sources, file) {
            Ok(r) => r,
            Err(r) => r,
        };
        print!("{}", report.output);
        if !report.diagnostics.is_empty() {
            crate::render::emit(&sources, &report.diagnostics, args.json);
            return Err(ExitCode::from(2));
        }
        for e in &report.errors {
            eprintln!("warning: {}: {e}", args.file.display());
        }
        Ok(db)
    } else {
        let domain = compile(&args.file, args.json)?;
        Database::from_domain(&domain).map_err(|errs| {
            for e in errs {
                eprintln!("faber: {}: {e}", args.file.display());
            }
            ExitCode::from(2)
        })
    }
}

fn compile(path: &std::path::Path, json: bool) -> Result<ir::Domain, ExitCode> {
    let mut sources = SourceMap::new();
    let (domain, diags) = super::compile_file(&mut sources, path).map_err(super::fail)?;
    if !diags.is_empty() {
        crate::render::emit(&sources, &diags, json);
    }
    domain.ok_or(ExitCode::from(2))
}

/// The primitive state of `--state`, with its symbols re-interned in `db`.
fn load_state(args: &QueryArgs, db: &mut Database) -> Result<Option<StateIndex>, ExitCode> {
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
        return Err(super::fail(format!("{}: {what}", path.display())));
    };
    let extents: Vec<_> = state
        .extents
        .iter()
        .map(|(o, e)| (db.intern(d.name(*o)), *e))
        .collect();
    Ok(Some(StateIndex::from_extents(extents)))
}

/// Runs `faber query`.
pub fn run(args: &QueryArgs) -> ExitCode {
    let mut db = match load(args) {
        Ok(db) => db,
        Err(code) => return code,
    };
    let state = match load_state(args, &mut db) {
        Ok(s) => s,
        Err(code) => return code,
    };
    let q = match db.query_text(&args.goal) {
        Ok(q) => q,
        Err(e) => return super::fail(format!("in the goal: {e}")),
    };
    let opts = Options {
        max_steps: Some(args.max_steps),
        timeout: args.timeout_ms.map(Duration::from_millis),
        ..Options::default()
    };
    let mut sols = db.solve(&q, opts, state);
    let limit = args.limit.unwrap_or(usize::MAX);
    let mut answers: Vec<String> = Vec::new();
    let mut json_answers = Vec::new();
    let mut error: Option<EngineError> = None;
    let mut more = false;
    let mut output = String::new();
    // one answer of lookahead decides between ` ;` and `.`
    let mut pending: Option<String> = None;
    loop {
        if answers.len() + usize::from(pending.is_some()) >= limit {
            more = true;
            break;
        }
        let next = sols.next();
        let out = sols.take_output();
        match next {
            Some(Ok(a)) => {
                if let Some(p) = pending.take() {
                    if !args.json {
                        println!("{p} ;");
                    }
                    answers.push(p);
                }
                if args.json {
                    output.push_str(&out);
                } else {
                    print!("{out}");
                }
                let mut obj = serde_json::Map::new();
                for b in &a.bindings {
                    let text = toplevel::write_with(&db, &a, &b.value, &|n| format!("_G{n}"));
                    obj.insert(b.name.clone(), serde_json::Value::String(text));
                }
                json_answers.push(serde_json::Value::Object(obj));
                pending = Some(toplevel::format_answer(&db, &a));
            }
            Some(Err(e)) => {
                if args.json {
                    output.push_str(&out);
                } else {
                    print!("{out}");
                }
                error = Some(e);
                break;
            }
            None => {
                if args.json {
                    output.push_str(&out);
                } else {
                    print!("{out}");
                }
                break;
            }
        }
    }
    if let Some(p) = pending.take() {
        if !args.json {
            println!("{p}.");
        }
        answers.push(p);
    }
    if args.json {
        let err = error.as_ref().map(|e| {
            serde_json::json!({ "code": e.code(), "message": e.to_string(), "formal": e.formal() })
        });
        let v = serde_json::json!({
            "answers": json_answers,
            "count": answers.len(),
            "more": more,
            "output": output,
            "error": err,
        });
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else if answers.is_empty() && error.is_none() {
        println!("false.");
    }
    if let Some(e) = error {
        if !args.json {
            eprintln!("error: {e}");
        }
        return ExitCode::from(2);
    }
    if answers.is_empty() {
        ExitCode::from(1)
    } else {
        ExitCode::SUCCESS
    }
}
