//! A study: one learning run per seed, each learned hypothesis evaluated
//! on held-out scenes it never saw (`faber study`). This module is the
//! study's data, with no IO: what one seed's run yields ([`SeedResult`],
//! written as `seed-N/result.json`), the evaluation seed of a learning
//! seed, the cause of a held-out failure in words, and the summary of a
//! set of results ([`Summary`]: trials per medium, held-out rates, failures
//! by cause, wall times). Running the seeds, locally or as a Slurm job
//! array, and drawing the report are the command line's.

use crate::eval::{self, EvalRun};
use crate::run::{Learned, Stop};
use faber_solve::rng::SplitMix64;
use serde::{Deserialize, Serialize};

/// The evaluation seed of a learning seed: a stream apart from the
/// learning run's (whose draws mix the seed with trial numbers), so that
/// no held-out scene repeats one of the run's trials but by chance.
pub fn eval_seed(seed: u64) -> u64 {
    let mut r = SplitMix64::new(seed ^ 0x4845_4c44_4f55_5421);
    r.next_u64()
}

/// One medium of a run: its world's name, trials run, whether it ended by
/// `consecutive` successes.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct MediumTrials {
    /// The medium's world (`sim`, `sim-gap`).
    pub world: String,
    /// Trials run in it.
    pub trials: u32,
    /// Whether it converged.
    pub converged: bool,
}

/// A point of a run's learning curve: after `trial`, how many literals hs
/// and hg hold (the version space's boundaries; they meet as it narrows).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct CurvePoint {
    /// The trial (the demonstration is 1).
    pub trial: u32,
    /// Its medium's world.
    pub world: String,
    /// Literals of hs after it.
    pub hs_literals: usize,
    /// Literals of hg after it.
    pub hg_literals: usize,
}

/// What one seed of a study yields.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct SeedResult {
    /// The learning run's seed.
    pub seed: u64,
    /// Every medium ended by `consecutive` successes.
    pub converged: bool,
    /// The media in order.
    pub media: Vec<MediumTrials>,
    /// The learning run's wall time (s), replayed trials of a resume
    /// included.
    pub learn_seconds: f64,
    /// The held-out evaluation's seed ([`eval_seed`]).
    pub eval_seed: u64,
    /// The scenes evaluated in (the task's demonstration's by default).
    pub scenes: Vec<String>,
    /// Held-out scenes run (a tool fitted).
    pub held_out_runs: u32,
    /// Of those, successes.
    pub held_out_successes: u32,
    /// Held-out scenes where no offered tool fitted.
    pub no_tool_fits: u32,
    /// successes / scenes, "no tool fits" counted as a failure.
    pub held_out_rate: f64,
    /// The 95 % Wilson interval of that rate.
    pub held_out_interval: (f64, f64),
    /// The evaluation's wall time (s).
    pub eval_seconds: f64,
    /// The learned hg and hs, as text.
    pub hg: String,
    /// See `hg`.
    pub hs: String,
    /// The learning curve, a point per trial after the demonstration.
    pub curve: Vec<CurvePoint>,
    /// The held-out runs that failed (no tool fitted, or the goal did not
    /// hold): the place, the tools offered, the tool chosen, the pose and
    /// why it stopped.
    pub held_out_failures: Vec<EvalRun>,
    /// The transfer gap, when the study measures it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub transfer: Option<Transfer>,
}

/// The transfer gap of one run: the hypothesis as the first medium (the
/// simulator) left it, on the held-out scenes in the simulator and in the
/// last medium's world (`sim-gap`), and the final hypothesis there too:
/// what learning in simulation alone is worth in the other world, and what
/// the other world's trials added.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Transfer {
    /// The last medium's world.
    pub world: String,
    /// Scenes in each of the three evaluations (the same scenes).
    pub scenes: u32,
    /// Successes of the first medium's hypothesis in the simulator.
    pub first_in_sim: u32,
    /// Successes of the first medium's hypothesis in the last world.
    pub first_in_last: u32,
    /// Successes of the final hypothesis in the last world.
    pub final_in_last: u32,
}

impl SeedResult {
    /// The result of a learning run and its held-out runs (`runs`, over
    /// `scenes`); `hg` and `hs` are the learned clauses as text.
    #[allow(clippy::too_many_arguments)]
    pub fn new(
        seed: u64,
        learned: &Learned,
        world_name: &dyn Fn(faber_ir::ir::Medium) -> String,
        (hg, hs): (String, String),
        scenes: Vec<String>,
        runs: &[EvalRun],
        (learn_seconds, eval_seconds): (f64, f64),
    ) -> SeedResult {
        let media: Vec<MediumTrials> = learned
            .media
            .iter()
            .map(|(m, n, done)| MediumTrials {
                world: world_name(*m),
                trials: *n,
                converged: *done,
            })
            .collect();
        let successes = runs.iter().filter(|r| r.success).count() as u32;
        let executed = runs.iter().filter(|r| r.tool.is_some()).count() as u32;
        let no_fit = runs.len() as u32 - executed;
        let scenes_run = runs.len() as u32;
        let rate = if scenes_run == 0 {
            0.0
        } else {
            f64::from(successes) / f64::from(scenes_run)
        };
        SeedResult {
            seed,
            converged: media.iter().all(|m| m.converged),
            media,
            learn_seconds,
            eval_seed: eval_seed(seed),
            scenes,
            held_out_runs: executed,
            held_out_successes: successes,
            no_tool_fits: no_fit,
            held_out_rate: rate,
            held_out_interval: eval::wilson(successes, scenes_run),
            eval_seconds,
            hg,
            hs,
            curve: learned
                .trials
                .iter()
                .map(|t| CurvePoint {
                    trial: t.trial,
                    world: t.world.clone(),
                    hs_literals: t.hs_literals,
                    hg_literals: t.hg_literals,
                })
                .collect(),
            held_out_failures: runs.iter().filter(|r| !r.success).cloned().collect(),
            transfer: None,
        }
    }

    /// Whether two results are the same run: everything but the wall
    /// times (a study run locally and on a cluster must agree on this).
    pub fn same_run(&self, other: &SeedResult) -> bool {
        let strip = |r: &SeedResult| SeedResult {
            learn_seconds: 0.0,
            eval_seconds: 0.0,
            ..r.clone()
        };
        strip(self) == strip(other)
    }
}

/// Why a held-out run failed, in a few words: the behaviour's physical
/// failure with its step (`jammed against the tube's wall (step 3)`,
/// `timeout (step 4)`, …), no tool fits, no pose after the pick-up, or a
/// plan that ran with the goal not holding at its end.
pub fn cause(r: &EvalRun) -> String {
    cause_of(r.tool.as_deref(), r.stop.as_ref(), r.moved)
}

/// [`cause`] of a run that chose `tool`, stopped at `stop` and moved the
/// target `moved` (a learning trial's repeat as much as a held-out run).
pub fn cause_of(tool: Option<&str>, stop: Option<&Stop>, moved: Option<f64>) -> String {
    match (tool, stop) {
        (None, _) => "no tool fits".into(),
        (_, Some(Stop::Failed { step, cause })) => format!("{cause} (step {step})"),
        (_, Some(Stop::NoPose { step })) => format!("no pose after the pick-up (step {step})"),
        (_, Some(other)) => other.to_string(),
        (_, None) => match moved {
            Some(m) if m < crate::run::MOVED => "the plan ran; the target was not moved".into(),
            Some(_) => "the plan ran; the target moved but the goal did not hold".into(),
            None => "the plan ran; the goal did not hold".into(),
        },
    }
}

/// The median of `v` (NaN when empty).
pub fn median(v: &[f64]) -> f64 {
    let mut v: Vec<f64> = v.iter().copied().filter(|x| !x.is_nan()).collect();
    if v.is_empty() {
        return f64::NAN;
    }
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n % 2 == 1 {
        v[n / 2]
    } else {
        (v[n / 2 - 1] + v[n / 2]) / 2.0
    }
}

/// Trials in one medium over a study's runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct MediumSummary {
    /// The medium's world.
    pub medium: String,
    /// Median and max over every run.
    pub median: f64,
    /// See `median`.
    pub max: u32,
    /// Mean over every run.
    pub mean: f64,
    /// Median and max over the runs that converged in this medium.
    pub converged_median: f64,
    /// See `converged_median`.
    pub converged_max: u32,
    /// The paper's count for this medium (`-` for a world it did not have).
    pub paper: &'static str,
}

/// The summary of a study's results.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct Summary {
    /// Results summarised.
    pub seeds: usize,
    /// Runs in which every medium converged.
    pub converged: usize,
    /// Trials per medium, in the media's order.
    pub trials: Vec<MediumSummary>,
    /// Held-out success rate over seeds: mean, min.
    pub held_out_rate_mean: f64,
    /// See `held_out_rate_mean`.
    pub held_out_rate_min: f64,
    /// Seeds whose rate is at least 95 %.
    pub seeds_at_target: usize,
    /// Held-out scenes in all, and those where no tool fitted.
    pub held_out_scenes: u32,
    /// See `held_out_scenes`.
    pub no_tool_fits: u32,
    /// Held-out failures by [`cause`], the commonest first.
    pub failures_by_cause: Vec<(String, usize)>,
    /// Wall time per seed (s): learning median and max, evaluation median,
    /// and the sum of both over every seed.
    pub learn_seconds_median: f64,
    /// See `learn_seconds_median`.
    pub learn_seconds_max: f64,
    /// See `learn_seconds_median`.
    pub eval_seconds_median: f64,
    /// See `learn_seconds_median`.
    pub seconds_total: f64,
    /// The transfer gap over the runs that measured it: held-out success
    /// (of all their scenes) of the first medium's hypothesis in the
    /// simulator and in the last world, and of the final one there.
    #[serde(skip_serializing_if = "Option::is_none")]
    pub transfer: Option<TransferSummary>,
}

/// [`Transfer`] over a study's runs.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct TransferSummary {
    /// The last medium's world.
    pub world: String,
    /// Runs that measured it, and scenes in each evaluation in all.
    pub runs: usize,
    /// See `runs`.
    pub scenes: u32,
    /// Success rates: the first medium's hypothesis in the simulator, in
    /// the last world; the final one in the last world.
    pub first_in_sim: f64,
    /// See `first_in_sim`.
    pub first_in_last: f64,
    /// See `first_in_sim`.
    pub final_in_last: f64,
}

/// The paper's trials per medium: 11 in simulation, 4 on the robot.
fn paper(world: &str) -> &'static str {
    match world {
        "sim" => "11",
        "sim-gap" | "real" => "4",
        _ => "-",
    }
}

impl Summary {
    /// The summary of `rows` (in any order).
    pub fn of(rows: &[SeedResult]) -> Summary {
        let worlds: Vec<String> = rows
            .first()
            .map(|r| r.media.iter().map(|m| m.world.clone()).collect())
            .unwrap_or_default();
        let trials = worlds
            .iter()
            .enumerate()
            .map(|(i, w)| {
                let all: Vec<u32> = rows
                    .iter()
                    .filter_map(|r| r.media.get(i).map(|m| m.trials))
                    .collect();
                let conv: Vec<u32> = rows
                    .iter()
                    .filter_map(|r| r.media.get(i).filter(|m| m.converged).map(|m| m.trials))
                    .collect();
                let f = |v: &[u32]| v.iter().map(|x| f64::from(*x)).collect::<Vec<f64>>();
                MediumSummary {
                    medium: w.clone(),
                    median: median(&f(&all)),
                    max: all.iter().copied().max().unwrap_or(0),
                    mean: f(&all).iter().sum::<f64>() / all.len().max(1) as f64,
                    converged_median: median(&f(&conv)),
                    converged_max: conv.iter().copied().max().unwrap_or(0),
                    paper: paper(w),
                }
            })
            .collect();
        let rates: Vec<f64> = rows.iter().map(|r| r.held_out_rate).collect();
        let mut failures: Vec<(String, usize)> = vec![];
        for c in rows
            .iter()
            .flat_map(|r| r.held_out_failures.iter().map(cause))
        {
            match failures.iter_mut().find(|(x, _)| *x == c) {
                Some((_, n)) => *n += 1,
                None => failures.push((c, 1)),
            }
        }
        failures.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
        let learn: Vec<f64> = rows.iter().map(|r| r.learn_seconds).collect();
        let evals: Vec<f64> = rows.iter().map(|r| r.eval_seconds).collect();
        Summary {
            seeds: rows.len(),
            converged: rows.iter().filter(|r| r.converged).count(),
            trials,
            held_out_rate_mean: rates.iter().sum::<f64>() / rates.len().max(1) as f64,
            held_out_rate_min: if rates.is_empty() {
                0.0
            } else {
                rates.iter().copied().fold(f64::INFINITY, f64::min)
            },
            seeds_at_target: rates.iter().filter(|r| **r >= 0.95).count(),
            held_out_scenes: rows.iter().map(|r| r.held_out_runs + r.no_tool_fits).sum(),
            no_tool_fits: rows.iter().map(|r| r.no_tool_fits).sum(),
            failures_by_cause: failures,
            learn_seconds_median: median(&learn),
            learn_seconds_max: learn.iter().copied().fold(0.0, f64::max),
            eval_seconds_median: median(&evals),
            seconds_total: learn.iter().sum::<f64>() + evals.iter().sum::<f64>(),
            transfer: {
                let t: Vec<&Transfer> = rows.iter().filter_map(|r| r.transfer.as_ref()).collect();
                let scenes: u32 = t.iter().map(|x| x.scenes).sum();
                let rate = |f: fn(&Transfer) -> u32| {
                    f64::from(t.iter().map(|x| f(x)).sum::<u32>()) / f64::from(scenes.max(1))
                };
                t.first().map(|x| TransferSummary {
                    world: x.world.clone(),
                    runs: t.len(),
                    scenes,
                    first_in_sim: rate(|x| x.first_in_sim),
                    first_in_last: rate(|x| x.first_in_last),
                    final_in_last: rate(|x| x.final_in_last),
                })
            },
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn row(seed: u64, sim: u32, gap: u32, rate: f64, failures: Vec<EvalRun>) -> SeedResult {
        SeedResult {
            seed,
            converged: gap < 10,
            media: vec![
                MediumTrials {
                    world: "sim".into(),
                    trials: sim,
                    converged: true,
                },
                MediumTrials {
                    world: "sim-gap".into(),
                    trials: gap,
                    converged: gap < 10,
                },
            ],
            learn_seconds: f64::from(sim),
            eval_seed: eval_seed(seed),
            scenes: vec!["s".into()],
            held_out_runs: 10,
            held_out_successes: (rate * 10.0) as u32,
            no_tool_fits: 0,
            held_out_rate: rate,
            held_out_interval: (0.0, 1.0),
            eval_seconds: 1.0,
            hg: String::new(),
            hs: String::new(),
            curve: vec![],
            held_out_failures: failures,
            transfer: None,
        }
    }

    fn failed(tool: Option<&str>, stop: Option<Stop>) -> EvalRun {
        EvalRun {
            run: 1,
            seed: 0,
            place: "p".into(),
            offered: vec![],
            tool: tool.map(str::to_string),
            success: false,
            stop,
            pose: None,
            moved: None,
            warnings: vec![],
        }
    }

    #[test]
    fn a_plan_that_ran_and_failed_is_named_by_how_far_the_target_moved() {
        let with = |moved| EvalRun {
            moved,
            ..failed(Some("h"), None)
        };
        assert_eq!(
            cause(&with(Some(0.002))),
            "the plan ran; the target was not moved"
        );
        assert_eq!(
            cause(&with(Some(0.08))),
            "the plan ran; the target moved but the goal did not hold"
        );
        assert_eq!(cause(&with(None)), "the plan ran; the goal did not hold");
    }

    #[test]
    fn medians_and_counts() {
        assert!(median(&[]).is_nan());
        assert_eq!(median(&[3.0, 1.0, 2.0]), 2.0);
        assert_eq!(median(&[4.0, 1.0, 2.0, 3.0]), 2.5);
        let rows = vec![
            row(0, 5, 4, 1.0, vec![]),
            row(
                1,
                7,
                12,
                0.9,
                vec![failed(None, None), failed(Some("h"), None)],
            ),
            row(2, 6, 4, 0.8, vec![failed(None, None)]),
        ];
        let s = Summary::of(&rows);
        assert_eq!((s.seeds, s.converged, s.seeds_at_target), (3, 2, 1));
        assert_eq!(s.trials[0].median, 6.0);
        assert_eq!(s.trials[1].max, 12);
        assert_eq!(s.trials[1].converged_max, 4);
        assert_eq!(s.trials[1].paper, "4");
        assert!((s.held_out_rate_mean - 0.9).abs() < 1e-12);
        assert_eq!(s.held_out_rate_min, 0.8);
        assert_eq!(
            s.failures_by_cause,
            vec![
                ("no tool fits".to_string(), 2),
                ("the plan ran; the goal did not hold".to_string(), 1)
            ]
        );
        assert_eq!(s.seconds_total, 18.0 + 3.0);
    }

    #[test]
    fn the_transfer_gap_is_summed_over_the_runs_that_measured_it() {
        let mut a = row(0, 5, 4, 1.0, vec![]);
        a.transfer = Some(Transfer {
            world: "sim-gap".into(),
            scenes: 10,
            first_in_sim: 10,
            first_in_last: 6,
            final_in_last: 9,
        });
        let mut b = row(1, 5, 4, 1.0, vec![]);
        b.transfer = Some(Transfer {
            world: "sim-gap".into(),
            scenes: 10,
            first_in_sim: 8,
            first_in_last: 8,
            final_in_last: 10,
        });
        let c = row(2, 5, 4, 1.0, vec![]);
        let t = Summary::of(&[a, b, c]).transfer.expect("measured");
        assert_eq!((t.runs, t.scenes), (2, 20));
        assert!((t.first_in_sim - 0.9).abs() < 1e-12);
        assert!((t.first_in_last - 0.7).abs() < 1e-12);
        assert!((t.final_in_last - 0.95).abs() < 1e-12);
        assert!(Summary::of(&[row(3, 5, 4, 1.0, vec![])]).transfer.is_none());
    }

    #[test]
    fn same_run_ignores_wall_times_only() {
        let a = row(3, 5, 4, 1.0, vec![]);
        let mut b = a.clone();
        b.learn_seconds = 99.0;
        b.eval_seconds = 42.0;
        assert!(a.same_run(&b));
        b.hs = "x".into();
        assert!(!a.same_run(&b));
    }

    #[test]
    fn eval_seeds_differ_from_the_learning_seed() {
        assert_ne!(eval_seed(0), 0);
        assert_ne!(eval_seed(1), eval_seed(2));
        assert_eq!(eval_seed(7), eval_seed(7));
    }
}
