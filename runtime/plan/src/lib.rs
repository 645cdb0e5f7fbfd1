//! faber's STRIPS planner: grounding, heuristic search and plan validation.
//!
//! ```text
//! ir::Domain + ir::Problem ──ground──▶ Task (bitset states, reachable operators)
//!        │                                 │
//!        │                        search: GBFS / A* × h_FF, h_add, h_max, LM-cut
//!        │                                 ▼
//!        └──────────validate◀──────── plan (steps in PDDL plan format)
//! ```
//!
//! The crate is pure: it takes compiled domains (from faber source through
//! the checker, or from PDDL through [`faber_compiler::pddl`]) and returns
//! values. The CLI (`faber plan`, `faber validate`) reads files and prints.
//! Architecture invariant: the validator ([`validate`]) shares no code with
//! grounding or search, so that it is a real check of their plans.

pub mod ground;
pub mod heuristic;
pub mod lmcut;
pub mod search;
pub mod task;
pub mod validate;

pub use ground::{GroundError, ground};
pub use search::{Algorithm, Heuristic, Limit, Limits, Outcome, Stats};
pub use task::Task;
pub use validate::{Failure, Step, validate};

use faber_compiler::ir::{Domain, Problem};
use serde::Serialize;
use std::time::Instant;

/// How to plan.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Options {
    /// GBFS or A*.
    pub algorithm: Algorithm,
    /// The heuristic.
    pub heuristic: Heuristic,
    /// Resource limits.
    pub limits: Limits,
}

impl Default for Options {
    fn default() -> Options {
        Options {
            algorithm: Algorithm::Gbfs,
            heuristic: Heuristic::Ff,
            limits: Limits::default(),
        }
    }
}

/// The result of [`plan`]: the outcome with statistics, serialisable for `--json`.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Report {
    /// `"solved"`, `"unsolvable"` or `"limit"`.
    pub status: &'static str,
    /// The plan's steps in PDDL plan format (`(pick a b)`), when solved.
    pub plan: Option<Vec<String>>,
    /// Its length.
    pub length: Option<usize>,
    /// Why no plan exists, or which limit was hit.
    pub reason: Option<String>,
    /// `gbfs` or `astar`.
    pub search: &'static str,
    /// The heuristic's name.
    pub heuristic: &'static str,
    /// Fluent facts after grounding.
    pub facts: usize,
    /// Ground operators after reachability pruning.
    pub operators: usize,
    /// Grounding time in microseconds.
    pub ground_micros: u64,
    /// Search statistics.
    pub stats: Stats,
    /// The plan's steps as values, for validation (not serialised).
    #[serde(skip)]
    pub steps: Vec<Step>,
}

/// The steps of a plan of operator indices.
pub fn steps(task: &Task, ops: &[u32]) -> Vec<Step> {
    ops.iter()
        .map(|&o| {
            let op = &task.ops[o as usize];
            Step {
                action: task
                    .schema_names
                    .get(op.schema)
                    .cloned()
                    .unwrap_or_default(),
                args: op.args.clone(),
                span: None,
            }
        })
        .collect()
}

/// Grounds and searches one problem.
pub fn plan(d: &Domain, p: &Problem, opts: &Options) -> Result<Report, GroundError> {
    let t0 = Instant::now();
    let task = ground(d, p)?;
    let ground_micros = t0.elapsed().as_micros() as u64;
    let mut limits = opts.limits;
    if let Some(t) = limits.time {
        limits.time = Some(t.saturating_sub(t0.elapsed()));
    }
    let (outcome, stats) = search::search(&task, opts.algorithm, opts.heuristic, limits);
    let (status, steps, reason) = match outcome {
        Outcome::Plan(ops) => ("solved", steps(&task, &ops), None),
        Outcome::Unsolvable(why) => (
            "unsolvable",
            Vec::new(),
            Some(format!("no plan exists: {why}")),
        ),
        Outcome::Limit(l) => ("limit", Vec::new(), Some(l.to_string())),
    };
    let solved = status == "solved";
    Ok(Report {
        status,
        plan: solved.then(|| steps.iter().map(Step::pddl).collect()),
        length: solved.then_some(steps.len()),
        reason,
        search: match opts.algorithm {
            Algorithm::Gbfs => "gbfs",
            Algorithm::Astar => "astar",
        },
        heuristic: opts.heuristic.name(),
        facts: task.facts.len(),
        operators: task.ops.len(),
        ground_micros,
        stats,
        steps,
    })
}
