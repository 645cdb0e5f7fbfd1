//! `faber plan DOMAIN [PROBLEM]`: ground and search, print the plan with its
//! length and search statistics (`--json` for scripts).
//!
//! Inputs are faber (`.fab`) or PDDL (`.pddl`). For faber, DOMAIN and
//! PROBLEM may be one file: PROBLEM is then the name of one of its
//! `problem` items (optional when there is only one), or a `.fab` file that
//! `use`s the domain. For PDDL, PROBLEM is the problem file, and the plan is
//! written in the input's own names (`pick-up`). Exit codes: 0 a plan, 1 no
//! plan (proved unsolvable, or a limit hit: the message says which, and
//! which flag raises the limit) or errors in the input, 2 a usage problem
//! or an unreadable input.
//!
//! The planner's result is typed (`faber_plan::Report`); the words, the
//! advice about flags and the JSON are this module's.

use super::Exit;
use faber_compiler::SourceMap;
use faber_driver::{FsLoader, load_problem, write_atomic};
use faber_plan::{Algorithm, Heuristic, Limit, Limits, Options, Outcome, Report};
use serde_json::json;
use std::path::PathBuf;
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
    faber plan bench/data/pddl/blocks/domain.pddl bench/data/pddl/blocks/probBLOCKS-4-0.pddl --search astar --heuristic lmcut --json")]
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

/// Runs `faber plan`.
pub fn run(args: &Args) -> Exit {
    let start = std::time::Instant::now();
    if args.json {
        crate::document::begin("plan");
    }
    let mut sources = SourceMap::new();
    let loaded = match load_problem(
        &mut sources,
        &mut FsLoader::new(),
        &args.domain,
        args.problem.as_deref(),
    ) {
        Ok(l) => l,
        Err(e) => return super::report(&sources, e, args.json),
    };
    super::emit(&sources, &loaded.warnings, args.json);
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
        return super::usage("--time-limit must be a positive number of seconds");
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
        Err(e) => return super::usage(format!("cannot ground problem `{}`: {e}", d.name(p.name))),
    };
    if algorithm == Algorithm::Astar && !heuristic.admissible() && !args.json {
        eprintln!(
            "note: {} is not admissible; A* plans with it may be longer than optimal",
            heuristic.name()
        );
    }
    let steps = faber_plan::texts(
        d,
        report.outcome.plan().map_or(&[], Vec::as_slice),
        loaded.names.as_ref(),
    );
    if let (Some(f), Outcome::Solved(_)) = (&args.plan_file, &report.outcome) {
        let text: String = steps.iter().map(|s| format!("{s}\n")).collect();
        if let Err(e) = write_atomic(f, &text) {
            return super::usage(e);
        }
    }
    let shown = Shown {
        problem: d.name(p.name),
        opts: &opts,
        report: &report,
        steps: &steps,
    };
    if args.json {
        crate::document::finish(shown.json());
    } else {
        shown.print();
    }
    match report.outcome {
        Outcome::Solved(_) => Exit::Ok,
        _ => Exit::Finding,
    }
}

/// A planner's report as `faber plan` shows it.
struct Shown<'a> {
    problem: &'a str,
    opts: &'a Options,
    report: &'a Report,
    /// The plan's steps as text, in the input's names.
    steps: &'a [String],
}

impl Shown<'_> {
    /// Why there is no plan; for a limit, with the flag that raises it.
    fn reason(&self) -> Option<String> {
        let flag = match &self.report.outcome {
            Outcome::Limit(Limit::Time(_)) => "--time-limit",
            Outcome::Limit(Limit::Expansions(_)) => "--max-expansions",
            Outcome::Limit(Limit::Memory(_)) => "--memory-limit",
            other => return other.reason(),
        };
        let why = self.report.outcome.reason().unwrap_or_default();
        Some(format!("{why} (raise it with {flag})"))
    }

    fn search(&self) -> &'static str {
        match self.opts.algorithm {
            Algorithm::Gbfs => "gbfs",
            Algorithm::Astar => "astar",
        }
    }

    /// The JSON of `--json`.
    fn json(&self) -> serde_json::Value {
        let r = self.report;
        let s = &r.stats;
        let status = match r.outcome {
            Outcome::Solved(_) => "solved",
            Outcome::Unsolvable(_) => "unsolvable",
            Outcome::Limit(_) => "limit",
        };
        json!({
            "status": status,
            "plan": self.steps,
            "length": r.outcome.plan().map(Vec::len),
            "reason": self.reason(),
            "search": self.search(),
            "heuristic": self.opts.heuristic.name(),
            "facts": r.grounding.facts,
            "operators": r.grounding.operators,
            "ground_micros": r.grounding.micros,
            "stats": {
                "expanded": s.expanded,
                "generated": s.generated,
                "evaluated": s.evaluated,
                "reopened": s.reopened,
                "dead_ends": s.dead_ends,
                "states": s.states,
                "initial_h": s.initial_h,
                "search_micros": s.micros,
            },
            "problem": self.problem,
        })
    }

    /// The human-readable report.
    fn print(&self) {
        let (r, problem) = (self.report, self.problem);
        let s = &r.stats;
        match self.reason() {
            None => {
                println!("plan for `{problem}`:");
                for (i, step) in self.steps.iter().enumerate() {
                    println!("  {:>3}. {step}", i + 1);
                }
                println!("length: {}", self.steps.len());
            }
            Some(why) => println!("no plan for `{problem}`: {why}"),
        }
        println!(
            "search: {} with {}; {} expanded, {} generated, {} evaluated, {} states, {} dead ends{}; initial h {}",
            self.search(),
            self.opts.heuristic.name(),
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
            r.grounding.micros as f64 / 1000.0,
            r.grounding.facts,
            r.grounding.operators,
            s.micros as f64 / 1000.0
        );
    }
}
