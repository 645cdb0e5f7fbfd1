//! A study's summary: the table (Markdown, or one JSON document) and the
//! plots a reader wants (`--report DIR` writes them into the folder):
//! trials to converge per medium, held-out success per seed, the learning
//! curves (how many literals of hs hg has not yet taken, trial by trial),
//! failures by cause and wall time per seed, each an SVG in `DIR/plots/`.

use super::super::Exit;
use super::folder::Folder;
use crate::plot::{self, Labels, Line, Series};
use faber_driver::write_atomic;
use faber_learn::study::{CurvePoint, SeedResult, Summary, median};

/// The summary as Markdown.
pub fn markdown(folder: &Folder, rows: &[SeedResult], s: &Summary) -> String {
    let o = &folder.options;
    let mut t = format!(
        "## Study of {}\n\n{} of {} seeds done ({}..{}), {} held-out scenes each{}, policy {}.\n\n",
        o.domain.file_name().map_or_else(
            || o.domain.display().to_string(),
            |f| f.to_string_lossy().to_string()
        ),
        s.seeds,
        o.seeds,
        o.first,
        o.first + o.seeds,
        o.held_out,
        if o.scenes.is_empty() {
            String::new()
        } else {
            format!(" in each of {}", o.scenes.join(", "))
        },
        o.policy
    );
    if rows.is_empty() {
        t.push_str("No seed is done yet.\n");
        return t;
    }
    t.push_str(&format!(
        "Converged in every medium: {} of {}.\n\n",
        s.converged, s.seeds
    ));
    t.push_str(
        "| trials to converge | median | mean | max | converged runs: median | max | paper |\n",
    );
    t.push_str("|---|---:|---:|---:|---:|---:|---:|\n");
    t.push_str("| demonstration | 1 | 1 | 1 | 1 | 1 | 1 |\n");
    for m in &s.trials {
        t.push_str(&format!(
            "| {} | {} | {:.2} | {} | {} | {} | {} |\n",
            m.medium,
            num(m.median),
            m.mean,
            m.max,
            num(m.converged_median),
            m.converged_max,
            m.paper
        ));
    }
    t.push_str(&format!(
        "\nHeld-out success: mean {:.1} %, min {:.1} % ({} of {} seeds at ≥ 95 %; {} of {} scenes where no tool fits, counted as failures).\n",
        s.held_out_rate_mean * 100.0,
        s.held_out_rate_min * 100.0,
        s.seeds_at_target,
        s.seeds,
        s.no_tool_fits,
        s.held_out_scenes
    ));
    if let Some(x) = &s.transfer {
        t.push_str(&format!(
            "\nThe transfer gap ({} runs, {} held-out scenes each way): the hypothesis learned in sim alone, then after {}'s trials.\n\n| held-out success | sim only, in sim | sim only, in {w} | after {w}'s trials, in {w} |\n|---|---:|---:|---:|\n| all runs | {:.1} % | {:.1} % | {:.1} % |\n",
            x.runs,
            x.scenes,
            x.world,
            x.first_in_sim * 100.0,
            x.first_in_last * 100.0,
            x.final_in_last * 100.0,
            w = x.world
        ));
    }
    if !s.failures_by_cause.is_empty() {
        t.push_str("\n| held-out failures by cause | runs |\n|---|---:|\n");
        for (c, k) in &s.failures_by_cause {
            t.push_str(&format!("| {} | {k} |\n", c.replace('|', "\\|")));
        }
    }
    t.push_str(&format!(
        "\nWall time per seed: learning median {:.1} s (max {:.1} s), held-out evaluation median {:.1} s; {:.0} s of runs in all.\n",
        s.learn_seconds_median, s.learn_seconds_max, s.eval_seconds_median, s.seconds_total
    ));
    if !rows.is_empty() {
        t.push_str("\nPlots: plots/trials.svg, plots/held_out.svg, plots/curves.svg, plots/causes.svg, plots/wall.svg.\n");
    }
    t
}

/// A median or a count: no decimals when whole.
fn num(x: f64) -> String {
    if x.is_nan() {
        "-".into()
    } else if x.fract() == 0.0 {
        format!("{x:.0}")
    } else {
        format!("{x:.1}")
    }
}

/// The summary as one JSON document (`mode`: what the command did,
/// `run` or `report`).
fn json_doc(folder: &Folder, s: &Summary, mode: &str) -> serde_json::Value {
    serde_json::json!({
        "mode": mode,
        "study": folder.dir.display().to_string(),
        "options": folder.options,
        "summary": s,
    })
}

/// Prints the summary of the results there are (the end of a run).
pub fn summary(folder: &Folder, json: bool) {
    let rows = folder.results();
    let s = Summary::of(&rows);
    if json {
        crate::document::finish(json_doc(folder, &s, "run"));
    } else {
        print!("{}", markdown(folder, &rows, &s));
    }
}

/// `faber study --report DIR`: writes `report.md`, `report.json` and the
/// plots, and prints the table (or the JSON document).
pub fn run(folder: &Folder, json: bool) -> Result<Exit, Exit> {
    let rows = folder.results();
    let s = Summary::of(&rows);
    let md = markdown(folder, &rows, &s);
    let doc = json_doc(folder, &s, "report");
    let write = |name: &str, text: String| {
        write_atomic(&folder.dir.join(name), text).map_err(super::super::usage)
    };
    write("report.md", md.clone())?;
    write(
        "report.json",
        serde_json::to_string_pretty(&crate::document::stamped("study", doc.clone()))
            .unwrap_or_default(),
    )?;
    let plots = folder.dir.join("plots");
    std::fs::create_dir_all(&plots)
        .map_err(|e| super::super::usage(format!("{}: {e}", plots.display())))?;
    for (name, svg) in charts(&rows, &s) {
        write(&format!("plots/{name}"), svg)?;
    }
    if json {
        crate::document::finish(doc);
    } else {
        print!("{md}");
        eprintln!(
            "wrote {0}/report.md, {0}/report.json and {0}/plots/",
            folder.dir.display()
        );
    }
    Ok(if rows.is_empty() {
        Exit::Finding
    } else {
        Exit::Ok
    })
}

/// The plots: (file name, SVG).
fn charts(rows: &[SeedResult], s: &Summary) -> Vec<(&'static str, String)> {
    let seeds: Vec<String> = rows.iter().map(|r| r.seed.to_string()).collect();
    // Trials to converge: how many runs took each number of trials, a
    // series per medium.
    let most = s.trials.iter().map(|m| m.max).max().unwrap_or(0);
    let counts: Vec<String> = (1..=most).map(|n| n.to_string()).collect();
    let per_medium: Vec<Series> = s
        .trials
        .iter()
        .enumerate()
        .map(|(i, m)| Series {
            name: m.medium.clone(),
            values: (1..=most)
                .map(|n| {
                    rows.iter()
                        .filter(|r| r.media.get(i).is_some_and(|x| x.trials == n))
                        .count() as f64
                })
                .collect(),
        })
        .collect();
    let trials = plot::bars(
        &Labels {
            title: "Trials to converge, per medium",
            x: "trials in the medium",
            y: "runs (seeds)",
        },
        &counts,
        &per_medium,
        None,
        None,
    );
    let held_out = plot::bars(
        &Labels {
            title: "Held-out success per seed",
            x: "seed",
            y: "success rate",
        },
        &seeds,
        &[Series {
            name: "held-out success".into(),
            values: rows.iter().map(|r| r.held_out_rate).collect(),
        }],
        Some(1.0),
        Some((0.95, "target 95 %")),
    );
    // Learning curves: the literals of hs (which generalisation shrinks)
    // and of hg (which negatives grow) after each trial, a thin line per
    // seed and the median across seeds; a seed that has stopped keeps its
    // last value.
    let last = rows
        .iter()
        .flat_map(|r| r.curve.iter().map(|p| p.trial))
        .max()
        .unwrap_or(0);
    let mut lines: Vec<Line> = vec![];
    for (name, of) in [
        (
            "hs",
            (|p: &CurvePoint| p.hs_literals as f64) as fn(&CurvePoint) -> f64,
        ),
        ("hg", |p: &CurvePoint| p.hg_literals as f64),
    ] {
        lines.extend(rows.iter().map(|r| {
            Line {
                name: "each seed".into(),
                points: r
                    .curve
                    .iter()
                    .map(|p| (f64::from(p.trial), of(p)))
                    .collect(),
                strong: false,
            }
        }));
        let med: Vec<(f64, f64)> = (2..=last)
            .filter_map(|t| {
                let at: Vec<f64> = rows
                    .iter()
                    .filter_map(|r| r.curve.iter().rev().find(|p| p.trial <= t).map(of))
                    .collect();
                (!at.is_empty()).then(|| (f64::from(t), median(&at)))
            })
            .collect();
        lines.push(Line {
            name: format!("{name}, median over seeds"),
            points: med,
            strong: true,
        });
    }
    let curves = plot::lines(
        &Labels {
            title: "Learning curves: the literals of hs and hg after each trial",
            x: "trial (the demonstration is 1)",
            y: "literals",
        },
        &lines,
    );
    let causes = plot::hbars(
        &Labels {
            title: "Held-out failures by cause (all seeds)",
            x: "runs",
            y: "",
        },
        &s.failures_by_cause
            .iter()
            .map(|(c, k)| (c.clone(), *k as f64))
            .collect::<Vec<_>>(),
    );
    let wall = plot::bars(
        &Labels {
            title: "Wall time per seed",
            x: "seed",
            y: "seconds",
        },
        &seeds,
        &[
            Series {
                name: "learning".into(),
                values: rows.iter().map(|r| r.learn_seconds).collect(),
            },
            Series {
                name: "held-out evaluation".into(),
                values: rows.iter().map(|r| r.eval_seconds).collect(),
            },
        ],
        None,
        None,
    );
    vec![
        ("trials.svg", trials),
        ("held_out.svg", held_out),
        ("curves.svg", curves),
        ("causes.svg", causes),
        ("wall.svg", wall),
    ]
}
