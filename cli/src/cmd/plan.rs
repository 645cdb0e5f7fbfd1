//! `faber plan DOMAIN [PROBLEM]`: ground and search, print the plan with its
//! length and search statistics (`--json` for scripts).
//!
//! Inputs are faber (`.fab`) or PDDL (`.pddl`). For faber, DOMAIN and
//! PROBLEM may be one file: PROBLEM is then the name of one of its
//! `problem` items (optional when there is only one), or a `.fab` file that
//! `use`s the domain. For PDDL, PROBLEM is the problem file. Exit codes: 0 a
//! plan, 1 no plan (proved unsolvable, or a limit hit: the message says
//! which), 2 unreadable or invalid input.

use crate::render;
use faber_compiler::diag::Diagnostic;
use faber_compiler::{SourceMap, ir, pddl};
use faber_plan::{Algorithm, Heuristic, Limits, Options};
use std::collections::HashMap;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Duration;

/// The search algorithm, as named on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum SearchArg {
    /// Greedy best-first search: fast, plans not necessarily shortest.
    Gbfs,
    /// A*: shortest plans with an admissible heuristic (max, lmcut).
    Astar,
}

/// The heuristic, as named on the command line.
#[derive(clap::ValueEnum, Clone, Copy, Debug, PartialEq, Eq)]
pub enum HeuristicArg {
    /// h_FF: relaxed plan length (with helpful actions in GBFS).
    Ff,
    /// h_add: sum of relaxed fact costs.
    Add,
    /// h_max: admissible, weak.
    Max,
    /// LM-cut: admissible, strong (the default for A*).
    Lmcut,
}

/// Arguments of `faber plan`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
    faber plan domains/tube_pull/tube_pull.fab cube_out\n  \
    faber plan domain.pddl p01.pddl --search astar --heuristic lmcut --json")]
pub struct Args {
    /// The domain: a `.fab` file (which may hold the problem too) or a PDDL domain.
    pub domain: PathBuf,
    /// The problem: a problem name in the `.fab` file, a `.fab` file, or a PDDL problem file.
    pub problem: Option<String>,
    /// The search algorithm.
    #[arg(long, value_enum, default_value = "gbfs")]
    pub search: SearchArg,
    /// The heuristic (default: ff for gbfs, lmcut for astar).
    #[arg(long, value_enum)]
    pub heuristic: Option<HeuristicArg>,
    /// Stop after this many seconds (parsing and grounding included).
    #[arg(long, value_name = "S")]
    pub time_limit: Option<f64>,
    /// Stop after this many expansions.
    #[arg(long, value_name = "N")]
    pub max_expansions: Option<u64>,
    /// Stop when states and open lists need more than this many MiB.
    #[arg(long, value_name = "MIB")]
    pub memory_limit: Option<u64>,
    /// Also write the plan in PDDL plan format to this file.
    #[arg(long, value_name = "FILE")]
    pub plan_file: Option<PathBuf>,
    /// Print the result (or the diagnostics) as JSON.
    #[arg(long)]
    pub json: bool,
}

/// A domain with the problem chosen, and the sources for diagnostics.
pub struct Loaded {
    /// Every file read.
    pub sources: SourceMap,
    /// The compiled domain.
    pub domain: ir::Domain,
    /// Index of the chosen problem in `domain.problems`.
    pub problem: usize,
    /// For PDDL inputs: faber name → PDDL name, for every name the import
    /// renamed (`pick_up` → `pick-up`), so that plans are written in the
    /// names other PDDL tools expect.
    pub pddl_names: HashMap<String, String>,
}

impl Loaded {
    /// A plan step `(action obj …)` with the input's PDDL names restored.
    pub fn step_text(&self, faber: &str) -> String {
        if self.pddl_names.is_empty() {
            return faber.to_string();
        }
        let inner = faber.trim_start_matches('(').trim_end_matches(')');
        let names: Vec<&str> = inner
            .split_whitespace()
            .map(|n| self.pddl_names.get(n).map_or(n, String::as_str))
            .collect();
        format!("({})", names.join(" "))
    }
}

/// The names of PDDL texts that faber renames on import, faber name → PDDL name.
fn renamed(texts: &[&str]) -> HashMap<String, String> {
    let mut out = HashMap::new();
    for t in texts {
        for line in t.lines() {
            let code = line.split(';').next().unwrap_or("");
            for tok in code.split(|c: char| c.is_whitespace() || c == '(' || c == ')') {
                let tok = tok.trim_start_matches('?').to_ascii_lowercase();
                if tok.is_empty() || tok.starts_with(':') {
                    continue;
                }
                let m = pddl::mangle(&tok);
                if m != tok {
                    out.entry(m).or_insert(tok);
                }
            }
        }
    }
    out
}

fn is_pddl(p: &Path) -> bool {
    p.extension()
        .is_some_and(|e| e.eq_ignore_ascii_case("pddl"))
}

/// Shows diagnostics (the one place `plan`, `validate` and `pddl` render them).
pub fn emit(sources: &SourceMap, diags: &[Diagnostic], json: bool) {
    if !diags.is_empty() {
        render::emit(sources, diags, json);
    }
}

/// Reads and compiles DOMAIN and PROBLEM as `faber plan` and `faber validate` take them.
pub fn load(domain: &Path, problem: Option<&str>, json: bool) -> Result<Loaded, ExitCode> {
    let mut sources = SourceMap::new();
    if is_pddl(domain) {
        let Some(prob) = problem else {
            return Err(super::fail(
                "a PDDL domain needs a PDDL problem file as PROBLEM",
            ));
        };
        let read = |p: &Path| {
            std::fs::read_to_string(p).map_err(|e| super::fail(format!("{}: {e}", p.display())))
        };
        let dt = read(domain)?;
        let pt = read(Path::new(prob))?;
        let df = sources.add(domain.display().to_string(), dt.clone());
        let pf = sources.add(prob.to_string(), pt.clone());
        return match pddl::read_ir(df, &dt, pf, &pt) {
            Ok((ir, warns)) => {
                emit(&sources, &warns, json);
                Ok(Loaded {
                    sources,
                    domain: ir,
                    problem: 0,
                    pddl_names: renamed(&[&dt, &pt]),
                })
            }
            Err(diags) => {
                emit(&sources, &diags, json);
                Err(ExitCode::from(2))
            }
        };
    }
    // faber: PROBLEM is a `.fab` file that uses the domain, or a problem name.
    let (root, name) = match problem {
        Some(p) if p.ends_with(".fab") => (PathBuf::from(p), None),
        other => (domain.to_path_buf(), other),
    };
    let (ir, diags) = match super::compile_file(&mut sources, &root) {
        Ok(r) => r,
        Err(e) => return Err(super::fail(e)),
    };
    emit(&sources, &diags, json);
    let Some(ir) = ir else {
        return Err(ExitCode::from(2));
    };
    let names: Vec<String> = ir
        .problems
        .iter()
        .map(|p| ir.name(p.name).to_string())
        .collect();
    let index = match name {
        Some(n) => names.iter().position(|m| m == n),
        None if names.len() == 1 => Some(0),
        None => None,
    };
    let Some(problem) = index else {
        let what = match name {
            Some(n) => format!("no problem named `{n}` in {}", root.display()),
            None if names.is_empty() => format!("{} has no `problem` item", root.display()),
            None => format!("{} has several problems; name one", root.display()),
        };
        let list = if names.is_empty() {
            String::new()
        } else {
            format!(" (problems: {})", names.join(", "))
        };
        return Err(super::fail(format!("{what}{list}")));
    };
    Ok(Loaded {
        sources,
        domain: ir,
        problem,
        pddl_names: HashMap::new(),
    })
}

/// Runs `faber plan`.
pub fn run(args: &Args) -> ExitCode {
    let start = std::time::Instant::now();
    let loaded = match load(&args.domain, args.problem.as_deref(), args.json) {
        Ok(l) => l,
        Err(code) => return code,
    };
    let algorithm = match args.search {
        SearchArg::Gbfs => Algorithm::Gbfs,
        SearchArg::Astar => Algorithm::Astar,
    };
    let heuristic = match (args.heuristic, algorithm) {
        (Some(HeuristicArg::Ff), _) | (None, Algorithm::Gbfs) => Heuristic::Ff,
        (Some(HeuristicArg::Add), _) => Heuristic::Add,
        (Some(HeuristicArg::Max), _) => Heuristic::Max,
        (Some(HeuristicArg::Lmcut), _) | (None, Algorithm::Astar) => Heuristic::LmCut,
    };
    if let Some(t) = args.time_limit
        && !(t.is_finite() && t > 0.0)
    {
        return super::fail("--time-limit must be a positive number of seconds");
    }
    let limits = Limits {
        time: args.time_limit.map(|t| {
            Duration::try_from_secs_f64(t)
                .unwrap_or(Duration::MAX)
                .saturating_sub(start.elapsed())
        }),
        expansions: args.max_expansions,
        memory: args.memory_limit.map(|m| m.saturating_mul(1 << 20)),
    };
    let d = &loaded.domain;
    let p = &d.problems[loaded.problem];
    let opts = Options {
        algorithm,
        heuristic,
        limits,
    };
    let report = match faber_plan::plan(d, p, &opts) {
        Ok(r) => r,
        Err(e) => return super::fail(format!("cannot ground problem `{}`: {e}", d.name(p.name))),
    };
    if algorithm == Algorithm::Astar && !heuristic.admissible() && !args.json {
        eprintln!(
            "note: {} is not admissible; A* plans with it may be longer than optimal",
            heuristic.name()
        );
    }
    if let (Some(f), "solved") = (&args.plan_file, report.status) {
        let text: String = report
            .steps
            .iter()
            .map(|s| loaded.step_text(&s.pddl()) + "\n")
            .collect();
        if let Err(e) = crate::loader::write_atomic(f, &text) {
            return super::fail(format!("{}: {e}", f.display()));
        }
    }
    if args.json {
        let mut v = serde_json::to_value(&report).unwrap_or_default();
        if let Some(o) = v.as_object_mut() {
            o.insert("problem".into(), d.name(p.name).into());
            let steps: Vec<String> = report
                .steps
                .iter()
                .map(|s| loaded.step_text(&s.pddl()))
                .collect();
            o.insert("plan".into(), steps.into());
        }
        println!("{}", serde_json::to_string_pretty(&v).unwrap_or_default());
    } else {
        print_report(d.name(p.name), &report, &loaded);
    }
    if report.status == "solved" {
        ExitCode::SUCCESS
    } else {
        ExitCode::from(1)
    }
}

fn print_report(problem: &str, r: &faber_plan::Report, loaded: &Loaded) {
    let s = &r.stats;
    match r.status {
        "solved" => {
            println!("plan for `{problem}`:");
            for (i, step) in r.steps.iter().enumerate() {
                println!("  {:>3}. {}", i + 1, loaded.step_text(&step.pddl()));
            }
            println!("length: {}", r.steps.len());
        }
        _ => println!(
            "no plan for `{problem}`: {}",
            r.reason.as_deref().unwrap_or("")
        ),
    }
    println!(
        "search: {} with {}; {} expanded, {} generated, {} evaluated, {} states, {} dead ends{}; initial h {}",
        r.search,
        r.heuristic,
        s.expanded,
        s.generated,
        s.evaluated,
        s.states,
        s.dead_ends,
        if s.reopened > 0 {
            format!(", {} reopened", s.reopened)
        } else {
            String::new()
        },
        s.initial_h
            .map_or("∞ (dead end)".to_string(), |h| h.to_string()),
    );
    println!(
        "time: grounding {:.1} ms ({} facts, {} operators), search {:.1} ms",
        r.ground_micros as f64 / 1000.0,
        r.facts,
        r.operators,
        s.micros as f64 / 1000.0
    );
}
