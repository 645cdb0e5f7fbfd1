//! The learning study (issue 10, "a study over 100 seeds"): the paper's
//! experiment (`faber learn domains/tube_pull`) run once per seed, each
//! learned hypothesis then evaluated on held-out scenes it never saw.
//!
//! ```text
//! cargo run --release -p faber-bench --bin learn_study -- --seeds 100 [--held-out 100] [--first 0] [--domain DIR] [--labels clear|majority] [--experiments carry|fit|paper] [--places cover|random] [--json]
//! ```
//!
//! For each seed `first .. first + seeds`: the learning task runs as `faber
//! learn` runs it (the simulator for `sim`, the sim-gap world for `real`,
//! the same options from the `learn` block), and the bench records whether
//! every medium converged (`consecutive` successes in a row), the trials
//! per medium and the wall time. The learned hypothesis is then run,
//! without learning, on `--held-out` random situations in the simulator
//! (`faber_learn::eval`: cube places, offered tools and noise drawn from
//! an evaluation seed distinct from the learning run's, so that no scene
//! repeats one of the run's trials but by chance) and its success rate
//! recorded, "no tool fits" counted apart.
//!
//! The table at the end: how many runs converged, trials per medium
//! (median, max) against the paper's 1 + 11 + 4 (the demonstration, the
//! simulator, the real robot), the held-out success rate (mean, min;
//! target ≥ 95 %), the held-out failures counted by cause (the physical
//! failure of the behaviour that stopped, as the simulator names it: jammed
//! against a wall, a collision of the arm, a timeout, …; no tool fits; or
//! the goal not holding after a plan that ran) and the wall time per run
//! (median). `--json` prints one
//! JSON object per seed (with its learned hg and hs and its failed
//! held-out runs) and the summary as a last line instead.

use faber_compiler::SourceMap;
use faber_compiler::ir::{self, Medium};
use faber_driver::FsLoader;
use faber_learn::eval::{self, EvalOptions};
use faber_learn::run::{LearnOptions, Policy, Worlds, learn};
use faber_learn::scenario::Scenario;
use faber_sim::worlds::SimWorlds;
use serde::Serialize;
use std::path::{Path, PathBuf};
use std::process::ExitCode;
use std::time::Instant;

/// The worlds `faber learn` builds from the domain's first learning task:
/// its scenario's robot, the task's noise.
fn worlds(path: &Path, scenario: &Scenario, sources: &SourceMap) -> Result<SimWorlds, String> {
    let d = scenario.domain();
    let task = scenario.task().ok_or("the domain has no learning task")?;
    let urdf = faber_driver::robot_urdf(sources, &FsLoader::new(), scenario.scene(), path)
        .map_err(|e| e.to_string())?;
    Ok(SimWorlds::for_task(d.clone(), urdf, task))
}

/// One seed's run.
#[derive(Debug, Serialize)]
struct SeedRun {
    seed: u64,
    /// Every medium ended by `consecutive` successes.
    converged: bool,
    /// (medium's world, trials, converged) in order.
    media: Vec<(String, u32, bool)>,
    /// The learning run's wall time (s).
    learn_seconds: f64,
    /// The held-out evaluation's seed.
    eval_seed: u64,
    /// Held-out scenes run (a tool fitted).
    held_out_runs: u32,
    /// Of those, successes.
    held_out_successes: u32,
    /// Held-out scenes where no offered tool fitted.
    no_tool_fits: u32,
    /// successes / scenes, "no tool fits" counted as a failure.
    held_out_rate: f64,
    /// The 95 % Wilson interval of that rate.
    held_out_interval: (f64, f64),
    /// The evaluation's wall time (s).
    eval_seconds: f64,
    /// The learned hg and hs, as text.
    hg: String,
    hs: String,
    /// The held-out runs that failed (no tool fitted, or the cube stayed
    /// in): the place, the tools offered, the tool chosen, the pose and why
    /// it stopped, for looking into a seed's rate.
    held_out_failures: Vec<eval::EvalRun>,
}

struct Args {
    seeds: u64,
    first: u64,
    held_out: u32,
    domain: PathBuf,
    json: bool,
    policy: Policy,
}

fn parse_args() -> Result<Args, String> {
    let mut a = Args {
        seeds: 100,
        first: 0,
        held_out: 100,
        domain: Path::new(env!("CARGO_MANIFEST_DIR")).join("../domains/tube_pull"),
        json: false,
        policy: Policy::default(),
    };
    let mut it = std::env::args().skip(1);
    while let Some(x) = it.next() {
        let mut value = |name: &str| it.next().ok_or(format!("{name} takes a value"));
        match x.as_str() {
            "--seeds" => {
                a.seeds = value("--seeds")?
                    .parse()
                    .map_err(|e| format!("--seeds: {e}"))?
            }
            "--first" => {
                a.first = value("--first")?
                    .parse()
                    .map_err(|e| format!("--first: {e}"))?
            }
            "--held-out" => {
                a.held_out = value("--held-out")?
                    .parse()
                    .map_err(|e| format!("--held-out: {e}"))?;
            }
            "--domain" => a.domain = PathBuf::from(value("--domain")?),
            "--json" => a.json = true,
            "--labels" => a.policy.labels = value("--labels")?.parse()?,
            "--experiments" => a.policy.experiments = value("--experiments")?.parse()?,
            "--places" => a.policy.places = value("--places")?.parse()?,
            "-h" | "--help" => {
                return Err(
                    "usage: learn_study [--seeds N] [--first S] [--held-out M] [--domain DIR] [--labels clear|majority] [--experiments carry|fit|paper] [--places cover|random] [--json]"
                        .into(),
                );
            }
            other => return Err(format!("unknown argument `{other}`")),
        }
    }
    Ok(a)
}

fn median(v: &mut [f64]) -> f64 {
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

/// The evaluation seed of a learning seed: a different stream from the
/// learning run's (whose draws mix the seed with trial numbers).
fn eval_seed(seed: u64) -> u64 {
    let mut r = faber_solve::rng::SplitMix64::new(seed ^ 0x4845_4c44_4f55_5421);
    r.next_u64()
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(e) => {
            eprintln!("learn_study: {e}");
            return ExitCode::from(2);
        }
    };
    let path = match faber_driver::domain_file(&args.domain) {
        Ok(p) => p,
        Err(e) => {
            eprintln!("learn_study: {e}");
            return ExitCode::from(2);
        }
    };
    let mut sources = SourceMap::new();
    let d = match faber_driver::compile_file(&mut sources, &mut FsLoader::new(), &path) {
        Ok(r) => match r.value {
            Some(d) => d,
            None => {
                eprintln!("learn_study: {} does not compile", path.display());
                return ExitCode::from(1);
            }
        },
        Err(e) => {
            eprintln!("learn_study: {e}");
            return ExitCode::from(2);
        }
    };
    let scenario = match Scenario::of_task(d.clone(), 0, None) {
        Ok(s) => s,
        Err(e) => {
            eprintln!("learn_study: {e}");
            return ExitCode::from(1);
        }
    };
    let worlds = match worlds(&path, &scenario, &sources) {
        Ok(w) => w,
        Err(e) => {
            eprintln!("learn_study: {e}");
            return ExitCode::from(1);
        }
    };
    let study = Instant::now();
    let mut rows: Vec<SeedRun> = vec![];
    for seed in args.first..args.first + args.seeds {
        eprint!("seed {seed}: learning …");
        let start = Instant::now();
        let options = LearnOptions {
            seed: Some(seed),
            policy: args.policy,
            ..LearnOptions::default()
        };
        let learned = match learn(
            scenario.clone(),
            &worlds,
            &options,
            &mut |_| {},
            &mut |_| {},
        ) {
            Ok(l) => l,
            Err(e) => {
                eprintln!("\nlearn_study: seed {seed}: {e}");
                return ExitCode::from(1);
            }
        };
        let learn_seconds = start.elapsed().as_secs_f64();
        let media: Vec<(String, u32, bool)> = learned
            .media
            .iter()
            .map(|(m, n, done)| (worlds.name(*m), *n, *done))
            .collect();
        let converged = media.iter().all(|m| m.2);
        eprint!(" {learn_seconds:.1} s; held-out scenes …");
        // The learned clauses are in the learner's symbols, which extend
        // the domain's.
        let mut held_out_scenario = scenario.clone();
        held_out_scenario.domain_mut().symbols = learned.symbols.clone();
        let start = Instant::now();
        let es = eval_seed(seed);
        let held_out = EvalOptions {
            medium: Medium::Sim,
            runs: args.held_out,
            seed: es,
        };
        let runs = match eval::evaluate(
            &held_out_scenario,
            &learned.hypothesis,
            &worlds,
            held_out,
            &|_| {},
        ) {
            Ok(r) => r,
            Err(e) => {
                eprintln!("\nlearn_study: seed {seed}: {e}");
                return ExitCode::from(1);
            }
        };
        let eval_seconds = start.elapsed().as_secs_f64();
        let s = eval::summary(&held_out_scenario, &runs).overall;
        let scenes = s.runs + s.no_tool_fits;
        let rate = if scenes == 0 {
            0.0
        } else {
            f64::from(s.successes) / f64::from(scenes)
        };
        let text = |c: &ir::Clause| {
            faber_compiler::print::ir_clause(
                c,
                &learned.symbols,
                faber_compiler::unlower::VarNames::Table(&c.var_names),
            )
        };
        let row = SeedRun {
            seed,
            converged,
            media,
            learn_seconds,
            eval_seed: es,
            held_out_runs: s.runs,
            held_out_successes: s.successes,
            no_tool_fits: s.no_tool_fits,
            held_out_rate: rate,
            held_out_interval: eval::wilson(s.successes, scenes),
            eval_seconds,
            hg: text(&learned.hypothesis.hg),
            hs: text(&learned.hypothesis.hs),
            held_out_failures: runs.iter().filter(|r| !r.success).cloned().collect(),
        };
        eprintln!(
            " {:.0} % of {scenes} ({eval_seconds:.1} s); trials {}; {}",
            rate * 100.0,
            row.media
                .iter()
                .map(|(w, n, _)| format!("{w} {n}"))
                .collect::<Vec<_>>()
                .join(", "),
            if converged {
                "converged"
            } else {
                "NOT converged"
            }
        );
        if args.json {
            println!("{}", serde_json::to_string(&row).unwrap_or_default());
        }
        rows.push(row);
    }
    let total = study.elapsed().as_secs_f64();
    report(&rows, &args, total);
    ExitCode::SUCCESS
}

/// Why a held-out run failed, in a few words: the behaviour's failure
/// with its step left out (`jammed against the tube's wall`, `collision
/// with tube (the arm's hand)`, `timeout`, …), no tool fits, no pose, or a
/// plan that ran with the goal not holding at its end.
fn cause(r: &eval::EvalRun) -> String {
    use faber_learn::run::Stop;
    match (&r.tool, &r.stop) {
        (None, _) => "no tool fits".into(),
        (_, Some(Stop::Failed { step, cause })) => format!("{cause} (step {step})"),
        (_, Some(Stop::NoPose { step })) => format!("no pose after the pick-up (step {step})"),
        (_, Some(other)) => other.to_string(),
        (_, None) => "the plan ran; the goal did not hold".into(),
    }
}

/// The held-out failures of every row by [`cause`], the commonest first.
fn causes(rows: &[SeedRun]) -> Vec<(String, usize)> {
    let mut out: Vec<(String, usize)> = vec![];
    for c in rows
        .iter()
        .flat_map(|r| r.held_out_failures.iter().map(cause))
    {
        match out.iter_mut().find(|(x, _)| *x == c) {
            Some((_, n)) => *n += 1,
            None => out.push((c, 1)),
        }
    }
    out.sort_by(|a, b| b.1.cmp(&a.1).then(a.0.cmp(&b.0)));
    out
}

/// The summary: as a table, or as one JSON object with `--json`.
fn report(rows: &[SeedRun], args: &Args, total: f64) {
    let n = rows.len();
    let failures = causes(rows);
    let converged = rows.iter().filter(|r| r.converged).count();
    let worlds: Vec<String> = rows
        .first()
        .map(|r| r.media.iter().map(|m| m.0.clone()).collect())
        .unwrap_or_default();
    let paper = |w: &str| match w {
        "sim" => "11",
        "sim-gap" => "4",
        _ => "-",
    };
    let per_medium: Vec<(String, f64, u32, f64, u32)> = worlds
        .iter()
        .enumerate()
        .map(|(i, w)| {
            let all: Vec<u32> = rows
                .iter()
                .filter_map(|r| r.media.get(i).map(|m| m.1))
                .collect();
            let conv: Vec<u32> = rows
                .iter()
                .filter_map(|r| r.media.get(i).filter(|m| m.2).map(|m| m.1))
                .collect();
            let mut a: Vec<f64> = all.iter().map(|x| f64::from(*x)).collect();
            let mut c: Vec<f64> = conv.iter().map(|x| f64::from(*x)).collect();
            (
                w.clone(),
                median(&mut a),
                all.iter().copied().max().unwrap_or(0),
                median(&mut c),
                conv.iter().copied().max().unwrap_or(0),
            )
        })
        .collect();
    let rates: Vec<f64> = rows.iter().map(|r| r.held_out_rate).collect();
    let mean = rates.iter().sum::<f64>() / rates.len().max(1) as f64;
    let min = rates.iter().copied().fold(f64::INFINITY, f64::min);
    let at_target = rates.iter().filter(|r| **r >= 0.95).count();
    let no_fit: u32 = rows.iter().map(|r| r.no_tool_fits).sum();
    let mut learn: Vec<f64> = rows.iter().map(|r| r.learn_seconds).collect();
    let mut evals: Vec<f64> = rows.iter().map(|r| r.eval_seconds).collect();
    let (learn_median, eval_median) = (median(&mut learn), median(&mut evals));
    let learn_max = learn.iter().copied().fold(0.0, f64::max);
    if args.json {
        let v = serde_json::json!({
            "seeds": n,
            "first": args.first,
            "held_out_per_seed": args.held_out,
            "converged": converged,
            "trials": per_medium.iter().map(|(w, m, x, cm, cx)| serde_json::json!({
                "medium": w, "median": m, "max": x,
                "converged_median": cm, "converged_max": cx,
                "paper": paper(w),
            })).collect::<Vec<_>>(),
            "held_out_rate_mean": mean,
            "held_out_rate_min": min,
            "seeds_at_target": at_target,
            "no_tool_fits": no_fit,
            "failures_by_cause": failures.iter().map(|(c, k)| serde_json::json!({"cause": c, "runs": k})).collect::<Vec<_>>(),
            "learn_seconds_median": learn_median,
            "learn_seconds_max": learn_max,
            "eval_seconds_median": eval_median,
            "total_seconds": total,
        });
        println!("{v}");
        return;
    }
    println!();
    println!(
        "learning study: {n} seeds ({}..{}), {} held-out scenes each, {total:.0} s in all",
        args.first,
        args.first + n as u64,
        args.held_out
    );
    println!("converged (every medium): {converged} of {n}");
    println!("trials to converge    median  max   (converged runs: median  max)   paper");
    println!("  demonstration          1      1                        1      1       1");
    for (w, m, x, cm, cx) in &per_medium {
        println!(
            "  {w:<18} {m:>6.1} {x:>5}                   {cm:>6.1} {cx:>5}   {:>5}",
            paper(w)
        );
    }
    println!(
        "held-out success rate: mean {:.1} %, min {:.1} % ({at_target} of {n} seeds at >= 95 %; {no_fit} scenes where no tool fits, counted as failures)",
        mean * 100.0,
        min * 100.0
    );
    if !failures.is_empty() {
        println!("held-out failures by cause:");
        for (c, k) in &failures {
            println!("  {k:>5}  {c}");
        }
    }
    println!(
        "wall time per run: learning median {learn_median:.1} s (max {learn_max:.1} s), held-out evaluation median {eval_median:.1} s"
    );
}
