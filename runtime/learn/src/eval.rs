//! Evaluating a learned hypothesis without learning from it (`faber eval`,
//! the learning study's held-out scenes).
//!
//! Each run is a situation the learner could have met: the cube at one of
//! the task's places and `offer` tools drawn from its pool, both drawn
//! with the run's seed. The tool and pose are chosen as a trial of the
//! learner chooses them ([`experiment::carry`] with the first guess, then
//! [`run::choose_tool`]) and the plan is run once through a fresh backend
//! ([`run::attempt`]); nothing is learned. A run where no offered tool
//! qualifies, or none that qualifies can be placed, is "no tool fits": it
//! is not executed (no doomed plan), and it is counted apart from
//! successes and failures.
//!
//! Rates come with a 95 % Wilson score interval ([`wilson`]), overall, per
//! cube place and per tool. Everything random is drawn from the seed and
//! the run's number, so a seed gives the same runs in any order.

use crate::run::{self, RunError, Stop, Worlds};
use crate::scenario::Scenario;
use crate::{Background, experiment, select};
use faber_ir::ir::{Hypothesis, Medium, Symbol};
use faber_solve::rng::{SplitMix64, shuffle};
use serde::{Deserialize, Serialize};

/// One evaluation run.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct EvalRun {
    /// Its number (from 1).
    pub run: u32,
    /// Its seed (noise, the solver's shuffle).
    pub seed: u64,
    /// The cube's place.
    pub place: String,
    /// The tools offered, in the pool's order.
    pub offered: Vec<String>,
    /// The tool chosen; None when no offered tool fits (not executed).
    pub tool: Option<String>,
    /// The scenario's success test held at the run's end.
    pub success: bool,
    /// Why the run stopped early, if it did.
    #[serde(default, deserialize_with = "run::read_stop")]
    pub stop: Option<Stop>,
    /// The solved pose (x, y, yaw), if one was.
    pub pose: Option<[f64; 3]>,
    /// How far the target moved, by the world's truth ([`run::Repeat::moved`]).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub moved: Option<f64>,
    /// What perception was not sure of in the view the tool was chosen
    /// from ([`faber_world::Backend::observation_warnings`]): a tool in
    /// doubt is left out of the state, so it is not chosen.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub warnings: Vec<String>,
}

/// What the robot's look at a run's situation gave: the state seen, what
/// perception doubted in it and the arm's actuator noise (the solver's
/// clearance follows it).
struct Look {
    seen: Result<faber_ir::ir::State, faber_world::WorldError>,
    warnings: Vec<String>,
    noise: Option<f64>,
}

fn mix(seed: u64, run: u64, k: u64) -> u64 {
    let mut r = SplitMix64::new(
        seed ^ run.wrapping_mul(0xd6e8_feb8_6659_fd93) ^ k.wrapping_mul(0xa076_1d64_78bd_642f),
    );
    r.next_u64()
}

/// The situation of run `run` (from 1) under `seed`: the place's index and
/// the offered tools, in the pool's order.
pub fn situation(scenario: &Scenario, seed: u64, run: u32) -> (usize, Vec<Symbol>) {
    let mut rng = SplitMix64::new(mix(seed, u64::from(run), 1));
    let place = rng.below(scenario.places().len() as u64) as usize;
    let all = scenario.pool();
    let mut pool = all.to_vec();
    shuffle(&mut pool, &mut rng);
    pool.truncate(scenario.offer());
    let offered = all.iter().copied().filter(|t| pool.contains(t)).collect();
    (place, offered)
}

/// How many runs an evaluation makes, where, and with what seed.
#[derive(Debug, Clone, Copy)]
pub struct EvalOptions {
    /// The medium whose world runs them.
    pub medium: Medium,
    /// How many runs.
    pub runs: u32,
    /// The seed every run's draws come from.
    pub seed: u64,
}

/// Runs `options.runs` evaluation runs of `hypothesis` (its symbols the
/// scenario's domain's) in `options.medium`'s world; the attempts run in
/// parallel and `progress` is called (from any thread) as each ends. The
/// runs are in order of their numbers.
pub fn evaluate(
    scenario: &Scenario,
    hypothesis: &Hypothesis,
    worlds: &dyn Worlds,
    options: EvalOptions,
    progress: &(dyn Fn(&EvalRun) + Sync),
) -> Result<Vec<EvalRun>, RunError> {
    use rayon::prelude::*;
    let EvalOptions { medium, runs, seed } = options;
    scenario.judgeable().map_err(RunError::Scenario)?;
    let domain = scenario.domain();
    let Some(cube) = scenario.target() else {
        return Ok(vec![]);
    };
    let mut bg = Background::new(domain).map_err(RunError::Learn)?;
    // The robot's look at each situation (physics and perception) in
    // parallel, then the experiments and the tools' similarity (the
    // engine is not shared between threads), then the solver's poses and
    // the attempts' physics in parallel.
    let looks: Vec<_> = (1..=runs)
        .into_par_iter()
        .map(|r| {
            let (place, offered) = situation(scenario, seed, r);
            let scene = scenario.trial_scene(place, &offered);
            let mut look = worlds.backend(medium);
            let seen = look
                .reset(&scene, mix(seed, u64::from(r), 3))
                .and_then(|()| look.observe());
            let looked = Look {
                seen,
                warnings: look.observation_warnings(),
                noise: look.actuator_noise(),
            };
            (r, place, offered, scene, looked)
        })
        .collect();
    let mut planned = vec![];
    for (r, place, offered, scene, looked) in looks {
        let seen = &looked.seen;
        let hyp = match &seen {
            Ok(state) => {
                experiment::carry(&mut bg, hypothesis, cube, state, 0)
                    .map_err(RunError::Learn)?
                    .0
            }
            Err(_) => hypothesis.clone(),
        };
        let ranked =
            select::ranked(&mut bg, &hyp.hs, &hyp.hg, &offered).map_err(RunError::Learn)?;
        planned.push((r, place, offered, scene, looked, hyp, ranked));
    }
    let learner = bg.domain();
    planned
        .into_par_iter()
        .map(|(r, place, offered, scene, looked, hyp, ranked)| {
            let run_seed = mix(seed, u64::from(r), 100);
            let tool = match &looked.seen {
                Ok(state) => {
                    let options = run::execute_options(run_seed, looked.noise);
                    run::placeable(learner, &hyp, &ranked, &scene, state, cube, &options)
                }
                Err(_) => ranked.first().map(|(t, _)| *t),
            };
            let p = scenario.places()[place].name;
            let mut record = EvalRun {
                run: r,
                seed: run_seed,
                place: domain.name(p).to_string(),
                offered: offered
                    .iter()
                    .map(|o| domain.name(*o).to_string())
                    .collect(),
                tool: tool.map(|t| domain.name(t).to_string()),
                success: false,
                stop: None,
                pose: None,
                moved: None,
                warnings: looked.warnings,
            };
            if let Some(t) = tool {
                let mut d = scenario.trial_domain(scene, t);
                d.symbols = learner.symbols.clone();
                let mut b = worlds.backend(medium);
                let (rep, _) = run::attempt(&d, scenario, &hyp, b.as_mut(), record.seed, None)
                    .map_err(RunError::World)?;
                record.success = rep.success;
                record.stop = rep.stop;
                record.pose = rep.pose;
                record.moved = rep.moved;
            }
            progress(&record);
            Ok(record)
        })
        .collect()
}

/// The 95 % Wilson score interval `(low, high)` of `successes` in `n`
/// trials; `(0, 1)` when `n` is 0.
pub fn wilson(successes: u32, n: u32) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let z = 1.959_963_984_540_054_f64;
    let n = f64::from(n);
    let p = f64::from(successes) / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    ((centre - half).max(0.0), (centre + half).min(1.0))
}

/// A success rate over the runs that were executed.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Rate {
    /// What it is the rate of (`all`, a place, a tool).
    pub name: String,
    /// Runs executed (a tool fitted).
    pub runs: u32,
    /// Of those, how many got the cube out.
    pub successes: u32,
    /// Runs where no offered tool fitted (not executed).
    pub no_tool_fits: u32,
    /// successes / runs (0 when none ran).
    pub rate: f64,
    /// The 95 % Wilson interval's low end.
    pub low: f64,
    /// Its high end.
    pub high: f64,
}

fn rate<'a>(name: &str, runs: impl Iterator<Item = &'a EvalRun>) -> Rate {
    let (mut n, mut s, mut none) = (0u32, 0u32, 0u32);
    for r in runs {
        if r.tool.is_none() {
            none += 1;
        } else {
            n += 1;
            s += u32::from(r.success);
        }
    }
    let (low, high) = wilson(s, n);
    Rate {
        name: name.to_string(),
        runs: n,
        successes: s,
        no_tool_fits: none,
        rate: if n == 0 {
            0.0
        } else {
            f64::from(s) / f64::from(n)
        },
        low,
        high,
    }
}

/// The rates of an evaluation.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Summary {
    /// Over every run.
    pub overall: Rate,
    /// Per cube place, in the scenario's order (places no run drew left out).
    pub places: Vec<Rate>,
    /// Per tool chosen, in the pool's order (the runs where it was chosen).
    pub tools: Vec<Rate>,
}

/// The rates of `runs`, overall, per place and per chosen tool.
pub fn summary(scenario: &Scenario, runs: &[EvalRun]) -> Summary {
    let domain = scenario.domain();
    let places = scenario
        .places()
        .iter()
        .map(|p| domain.name(p.name))
        .filter(|p| runs.iter().any(|r| r.place == *p))
        .map(|p| rate(p, runs.iter().filter(|r| r.place == p)))
        .collect();
    let tools = scenario
        .pool()
        .iter()
        .map(|t| domain.name(*t))
        .filter(|t| runs.iter().any(|r| r.tool.as_deref() == Some(*t)))
        .map(|t| rate(t, runs.iter().filter(|r| r.tool.as_deref() == Some(t))))
        .collect();
    Summary {
        overall: rate("all", runs.iter()),
        places,
        tools,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn wilson_matches_known_values() {
        // 8 of 10: (0.490, 0.943) (Wilson 1927; Newcombe 1998, table I).
        let (lo, hi) = wilson(8, 10);
        assert!((lo - 0.4902).abs() < 1e-3, "{lo}");
        assert!((hi - 0.9433).abs() < 1e-3, "{hi}");
        // All successes: the interval stays below 1 at its low end.
        let (lo, hi) = wilson(20, 20);
        assert!((lo - 0.8389).abs() < 1e-3, "{lo}");
        assert!((hi - 1.0).abs() < 1e-9);
        assert_eq!(wilson(0, 0), (0.0, 1.0));
        let (lo, hi) = wilson(0, 5);
        assert!(lo.abs() < 1e-12 && (hi - 0.4345).abs() < 1e-3, "{hi}");
    }
}
