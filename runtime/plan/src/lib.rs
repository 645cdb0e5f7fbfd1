//! faber's STRIPS planner: grounding, heuristic search and plan validation.
//!
//! ```text
//! ir::Domain + ir::Problem ──ground──▶ Task (bitset states, reachable operators)
//!        │                                 │
//!        │                        search: GBFS / A* × h_FF, h_add, h_max, LM-cut
//!        │                                 ▼
//!        └──────────validate◀──────── plan: Steps (schema index + object symbols)
//! ```
//!
//! The crate is pure: it takes compiled domains (from faber source through
//! the checker, or from PDDL through [`faber_compiler::pddl`]) and returns
//! typed values: [`plan`] gives a [`Report`] (an [`Outcome`]: solved with
//! [`Step`]s, unsolvable, or which [`Limit`] was hit; search [`Stats`]; what
//! [`Grounding`] made). Steps become text only through [`step_text`]. The
//! CLI (`faber plan`, `faber validate`) reads files, words the advice
//! about its flags, builds JSON and prints. Architecture invariant: the
//! validator ([`validate`]) shares no code with grounding or search, so
//! that it is a real check of their plans.

pub mod ground;
pub mod heuristic;
pub mod lmcut;
pub mod search;
pub mod step;
pub mod task;
pub mod validate;

pub use ground::{GroundError, ground};
pub use search::{Algorithm, Heuristic, Limit, Limits, Outcome, Stats};
pub use step::{Step, pddl_text, step_text, texts};
pub use task::Task;
pub use validate::{Failure, Why, resolve, validate};

use faber_compiler::ir::{Domain, Problem};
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

/// What grounding made of a problem.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Grounding {
    /// Fluent facts after grounding.
    pub facts: usize,
    /// Ground operators after reachability pruning.
    pub operators: usize,
    /// Grounding time in microseconds.
    pub micros: u64,
}

/// The result of [`plan`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Report {
    /// A plan, no plan, or the limit hit.
    pub outcome: Outcome,
    /// What the search did.
    pub stats: Stats,
    /// What grounding made.
    pub grounding: Grounding,
}

/// Grounds and searches one problem. The time limit counts grounding too.
pub fn plan(d: &Domain, p: &Problem, opts: &Options) -> Result<Report, GroundError> {
    let t0 = Instant::now();
    let task = ground(d, p)?;
    let grounding = Grounding {
        facts: task.facts.len(),
        operators: task.ops.len(),
        micros: t0.elapsed().as_micros() as u64,
    };
    let mut limits = opts.limits;
    if let Some(t) = limits.time {
        limits.time = Some(t.saturating_sub(t0.elapsed()));
    }
    let (outcome, stats) = search::search(&task, opts.algorithm, opts.heuristic, limits);
    Ok(Report {
        outcome: outcome.map(|ops| task.steps(&ops)),
        stats,
        grounding,
    })
}
