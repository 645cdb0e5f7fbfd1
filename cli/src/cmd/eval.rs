//! `faber eval HYPOTHESIS DOMAIN`: a learned hypothesis run, without
//! relearning, on random situations of the domain's learning task: each
//! run puts the cube at one of the task's places and offers `offer` tools
//! of its pool, chooses the tool and pose as the learner does, and runs
//! the plan once through the simulator with fresh noise
//! (`faber_learn::eval`). The report: the success rate with its 95 %
//! Wilson interval, overall, per cube place and per tool, then a line a
//! run (its place, tool, pose and how it ended, a failure's cause in
//! `faber study`'s words); runs where no offered tool fits hg are counted
//! apart and never executed.
//!
//! Progress goes to standard error, a line per run. Exit codes: 0 the runs
//! were evaluated, 1 no run could be (no tool fits in any, or errors in
//! the input), 2 a usage problem.

use super::Exit;
use crate::progress::progressln;
use faber_compiler::ir::Medium;
use faber_learn::eval::{self, EvalOptions, EvalRun, Rate};
use faber_learn::scenario::Scenario;
use faber_sim::worlds::SimWorlds;
use serde_json::json;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU32, Ordering};
use std::time::Instant;

/// Arguments of `faber eval`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
    faber eval domains/tube_pull/expected/final.fab domains/tube_pull --runs 5\n  \
    faber eval domains/tube_pull/expected/final.fab domains/tube_pull --runs 5 --seed 3 --json\n  \
    faber eval domains/tube_pull/expected/final.fab domains/tube_pull --runs 5 --svg eval.svg\n\n\
    Each run draws the cube's place and the tools offered (the learning\n\
    task's `places`, `tools` and `offer`), chooses the tool and pose as the\n\
    learner does, and runs the plan once in the simulator. A run where no\n\
    offered tool satisfies hg is \"no tool fits\": counted apart, not run.")]
pub struct Args {
    /// A file that `use`s the domain and defines the concept's `hypothesis`
    /// (what `faber learn` writes).
    pub hypothesis: PathBuf,
    /// The domain: a `.fab` file, or a folder holding one named after it.
    pub domain: PathBuf,
    /// Run in this scene (default: the learning task's demonstration's);
    /// the pool is the task's tools that the scene places.
    #[arg(long, value_name = "S")]
    pub scene: Option<String>,
    /// How many runs.
    #[arg(long, value_name = "N", default_value_t = 20)]
    pub runs: u32,
    /// The seed of every draw (places, tools, noise).
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// Write an SVG of the results: the success rate per cube place and
    /// per tool, as bars (each with its runs and 95 % interval).
    #[arg(long, value_name = "FILE.svg")]
    pub svg: Option<PathBuf>,
    /// Print one JSON object instead of the report.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber eval`.
pub fn run(args: &Args) -> Exit {
    match go(args) {
        Ok(e) | Err(e) => e,
    }
}

fn pct(x: f64) -> String {
    format!("{:.1} %", x * 100.0)
}

fn rate_line(r: &Rate, w: usize) -> String {
    let no_fit = if r.no_tool_fits > 0 {
        format!("; no tool fits {}", r.no_tool_fits)
    } else {
        String::new()
    };
    if r.runs == 0 {
        return format!("  {:w$}  no run executed{no_fit}", r.name);
    }
    format!(
        "  {:w$}  {:>3}/{:<3} {:>7}  (95 % CI {} – {}){no_fit}",
        r.name,
        r.successes,
        r.runs,
        pct(r.rate),
        pct(r.low),
        pct(r.high)
    )
}

fn go(args: &Args) -> Result<Exit, Exit> {
    let start = Instant::now();
    let json = args.json;
    if json {
        crate::document::begin("eval");
    }
    if args.runs == 0 {
        return Err(super::usage("--runs must be at least 1"));
    }
    let (path, mut d, sources) = super::compile_world_domain(&args.domain, json)?;
    let Some(task) = d.learning.first() else {
        return Err(super::usage(format!(
            "{} has no learning task (`learn concept from demo {{ … }}`) to draw places and tools from",
            path.display()
        )));
    };
    let concept = d.predicates.get(task.concept.0 as usize).map(|p| p.name);
    let concept_name = concept.map(|c| d.name(c).to_string()).unwrap_or_default();
    let (h, _) = super::compile_domain(&args.hypothesis, json)?;
    let Some(hyp) = h
        .hypotheses
        .iter()
        .find(|x| h.name(x.concept) == concept_name)
        .or(h.hypotheses.first())
    else {
        return Err(super::usage(format!(
            "{} defines no `hypothesis` (for `{concept_name}`)",
            args.hypothesis.display()
        )));
    };
    let hyp = hyp.translated(&h.symbols, &mut d.symbols);
    let scene = match &args.scene {
        Some(n) => {
            let names: Vec<&str> = d.scenes.iter().map(|s| d.name(s.name)).collect();
            let Some(s) = d.scenes.iter().find(|s| d.name(s.name) == n) else {
                return Err(super::usage(super::unknown_name("scene", n, &names)));
            };
            Some(s.name)
        }
        None => None,
    };
    let scenario = Scenario::of_task(d.clone(), 0, scene)
        .map_err(|e| super::finding(format!("{}: {e}", path.display())))?;
    let urdf = crate::setup::robot(&sources, &scenario, &path, json)?;
    // The simulator with the learning task's noise: the `sim` medium.
    let world = SimWorlds::for_task(d.clone(), urdf, &d.learning[0]);
    let done = AtomicU32::new(0);
    let total = args.runs;
    let progress = |r: &EvalRun| {
        let k = done.fetch_add(1, Ordering::Relaxed) + 1;
        let what = match (&r.tool, r.success) {
            (None, _) => "no tool fits".to_string(),
            (Some(t), true) => format!("{t}: success"),
            (Some(t), false) => format!(
                "{t}: failure{}",
                r.stop
                    .as_ref()
                    .map(|s| format!(" ({s})"))
                    .unwrap_or_default()
            ),
        };
        progressln!("run {k}/{total} (#{} at {}): {what}", r.run, r.place);
    };
    let options = EvalOptions {
        medium: Medium::Sim,
        runs: args.runs,
        seed: args.seed,
    };
    let runs = eval::evaluate(&scenario, &hyp, &world, options, &progress)
        .map_err(|e| super::finding(format!("{}: {e}", args.hypothesis.display())))?;
    let s = eval::summary(&scenario, &runs);
    let wall = start.elapsed().as_secs_f64();
    let none_ran = s.overall.runs == 0;
    if let Some(file) = &args.svg {
        let file_name = args.hypothesis.file_name().unwrap_or_default();
        let title = format!(
            "{}, {}/{} runs",
            file_name.to_string_lossy(),
            s.overall.successes,
            s.overall.runs
        );
        super::write_output(Some(file), &chart(&title, &s)).map_err(super::usage)?;
    }
    let answer = if none_ran {
        "no tool fits"
    } else {
        "evaluated"
    };
    if json {
        let v = json!({
            "hypothesis": args.hypothesis.display().to_string(),
            "domain": path.display().to_string(),
            "scene": d.name(scenario.scene().name),
            "runs": args.runs,
            "seed": args.seed,
            "answer": answer,
            "executed": s.overall.runs,
            "successes": s.overall.successes,
            "no_tool_fits": s.overall.no_tool_fits,
            "rate": s.overall.rate,
            "interval": [s.overall.low, s.overall.high],
            "places": s.places,
            "tools": s.tools,
            "runs_with_perception_warnings": runs.iter().filter(|r| !r.warnings.is_empty()).count(),
            "trials": runs,
            "wall_seconds": wall,
        });
        crate::document::finish(v);
    } else {
        println!(
            "eval: {} on {} in scene `{}`: {} runs, seed {}",
            args.hypothesis.display(),
            path.display(),
            d.name(scenario.scene().name),
            args.runs,
            args.seed
        );
        let o = &s.overall;
        if none_ran {
            println!(
                "no tool fits: in every run, none of the offered tools satisfies hg's structural literals; nothing was executed"
            );
        } else {
            println!(
                "success rate: {}/{} = {} (95 % Wilson interval {} – {})",
                o.successes,
                o.runs,
                pct(o.rate),
                pct(o.low),
                pct(o.high)
            );
            if o.no_tool_fits > 0 {
                println!(
                    "no tool fits: {} of {} runs (not executed, not in the rate)",
                    o.no_tool_fits, args.runs
                );
            }
        }
        let w = s
            .places
            .iter()
            .chain(&s.tools)
            .map(|r| r.name.len())
            .max()
            .unwrap_or(0);
        println!("per cube place:");
        for r in &s.places {
            println!("{}", rate_line(r, w));
        }
        if !s.tools.is_empty() {
            println!("per tool:");
            for r in &s.tools {
                println!("{}", rate_line(r, w));
            }
        }
        println!("runs:");
        for line in run_lines(&runs) {
            println!("{line}");
        }
        for line in warning_lines(&runs) {
            println!("{line}");
        }
        println!("wall time: {wall:.2} s");
    }
    Ok(if none_ran { Exit::Finding } else { Exit::Ok })
}

/// One line a run: its number, the cube's place, the tool, the pose and
/// how it ended (a failure's cause in `faber study`'s words).
fn run_lines(runs: &[faber_learn::eval::EvalRun]) -> Vec<String> {
    let place_w = runs.iter().map(|r| r.place.len()).max().unwrap_or(0);
    let tool_w = runs
        .iter()
        .map(|r| r.tool.as_deref().map_or(7, str::len))
        .max()
        .unwrap_or(0);
    runs.iter()
        .map(|r| {
            let pose = r.pose.map_or("-".to_string(), |[x, y, yaw]| {
                format!("({x:.3}, {y:.3}, {yaw:.0})")
            });
            let end = if r.success {
                "success".to_string()
            } else {
                format!("failed: {}", faber_learn::study::cause(r))
            };
            format!(
                "  {:>3}  {:<place_w$}  {:<tool_w$}  {pose:<22}  {end}",
                r.run,
                r.place,
                r.tool.as_deref().unwrap_or("no tool")
            )
        })
        .collect()
}

/// The results as one SVG: bars of the success rate (%) per cube place,
/// then per tool, each bar's category named with its successes over its
/// runs (and the runs where no tool fitted, which are not in the rate).
fn chart(title: &str, s: &eval::Summary) -> String {
    let one = |what: &str, rates: &[Rate]| {
        let categories: Vec<String> = rates
            .iter()
            .map(|r| {
                let none = if r.no_tool_fits > 0 {
                    format!(" +{} no fit", r.no_tool_fits)
                } else {
                    String::new()
                };
                format!("{} {}/{}{none}", r.name, r.successes, r.runs)
            })
            .collect();
        let series = [crate::plot::Series {
            name: "success rate".into(),
            values: rates
                .iter()
                .map(|r| if r.runs > 0 { r.rate * 100.0 } else { f64::NAN })
                .collect(),
        }];
        let heading = format!("{title}: success per {what}");
        let labels = crate::plot::Labels {
            title: &heading,
            x: what,
            y: "success rate (%)",
        };
        crate::plot::bars(&labels, &categories, &series, Some(100.0), None)
    };
    let mut charts = vec![one("cube place", &s.places)];
    if !s.tools.is_empty() {
        charts.push(one("tool", &s.tools));
    }
    crate::plot::stack(&charts)
}

/// What perception was not sure of over the runs, for people: how many
/// runs' views had a warning, then the warnings of the first five such
/// runs; nothing when every view was sure.
fn warning_lines(runs: &[EvalRun]) -> Vec<String> {
    let unsure: Vec<&EvalRun> = runs.iter().filter(|r| !r.warnings.is_empty()).collect();
    if unsure.is_empty() {
        return vec![];
    }
    let mut out = vec![format!(
        "perception was not sure in {} of {} runs' views (a tool in doubt is left out of the state, so it is not chosen):",
        unsure.len(),
        runs.len()
    )];
    for r in unsure.iter().take(5) {
        out.push(format!("  run #{}: {}", r.run, r.warnings.join("; ")));
    }
    if unsure.len() > 5 {
        out.push(format!(
            "  … and {} more runs (`--json` lists each run's)",
            unsure.len() - 5
        ));
    }
    out
}
