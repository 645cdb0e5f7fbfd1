//! `faber sim`'s report: each step and behaviour call with its outcome,
//! each solved pose with the literals kept and dropped, the scenario's
//! verdict (the problem's goal on the perceived final state, which decides,
//! and on the true one beside it), the perceived and true
//! extents with their error, the digest and the times; as text or as one
//! JSON object; and the camera's views as PNG files.

use super::super::Exit;
use crate::cmd::draw;
use crate::svg::{self, Drawing, Kind, Marker, Shape};
use faber_compiler::ir::{self, Domain, Extent, Scene, State};
use faber_driver::write_atomic;
use faber_learn::scenario::{Judgement, literal_text};
use faber_sim::perceive::{Class, Perceived};
use faber_world::{CallOutcome, CallTrace, Shown, SolvedPose};
use serde_json::{Value, json};
use std::path::Path;

/// A step as shown: its text and its calls.
pub struct ShownStep {
    /// The step's text.
    pub text: String,
    /// Its calls.
    pub calls: Vec<CallTrace>,
}

/// What a trial did and came to.
pub struct TrialReport {
    /// The domain file.
    pub domain: String,
    /// The scene.
    pub scene: String,
    /// The problem.
    pub problem: String,
    /// The seed.
    pub seed: u64,
    /// The steps run.
    pub steps: Vec<ShownStep>,
    /// The step it stopped at and why.
    pub stop: Option<(usize, String)>,
    /// The goal judged on the perceived final state (what the robot
    /// knows: it decides the exit code), or why it cannot be.
    pub seen: Result<Judgement, String>,
    /// The goal judged on the true final state.
    pub truth: Result<Judgement, String>,
    /// The extents after the trial.
    pub rows: Vec<Row>,
    /// Objects the plan does not name that the trial moved (a neighbour
    /// the pulled tool knocked aside), with how far (metres), by the
    /// world's truth.
    pub knocked: Vec<(String, f64)>,
    /// What perception could not be sure of in the final view (a tool it
    /// could not name, or named with too small a margin, or did not find).
    pub warnings: Vec<String>,
    /// The trajectory digest.
    pub digest: u64,
    /// Physics steps.
    pub physics_steps: u64,
    /// Simulated seconds.
    pub simulated: f64,
    /// Wall seconds.
    pub wall: f64,
}

/// The solver's account of a pose (`Solution::describe`).
fn account(d: &Domain, p: &SolvedPose) -> Vec<String> {
    let Some(tool) = d.tools.iter().find(|t| t.name == p.tool) else {
        return vec![];
    };
    let problem = faber_solve::Problem {
        domain: d,
        tool,
        state: &p.state,
        hg: p.hg.clone(),
        hs: p.hs.clone(),
        obstacles: vec![],
    };
    p.solution.describe(&problem)
}

/// One object's true and perceived extents.
pub struct Row {
    object: String,
    truth: Extent,
    seen: Option<Extent>,
}

impl Row {
    /// The largest coordinate error (mm).
    fn error_mm(&self) -> Option<f64> {
        Some(self.truth.largest_difference(&self.seen?) * 1000.0)
    }
}

/// Each object of the true state with its perceived extent.
pub fn compare(d: &Domain, truth: Option<&State>, seen: Option<&State>) -> Vec<Row> {
    let Some(truth) = truth else { return vec![] };
    truth
        .extents
        .iter()
        .map(|(o, e)| Row {
            object: d.name(*o).to_string(),
            truth: *e,
            seen: seen.and_then(|s| s.extents.iter().find(|(x, _)| x == o).map(|(_, e)| *e)),
        })
        .collect()
}

/// An extent as text.
fn ext(e: &Extent) -> String {
    format!(
        "({:.3}, {:.3}, {:.3}, {:.3})",
        e.xmin, e.ymin, e.xmax, e.ymax
    )
}

/// An extent as JSON, to the micrometre.
fn ext_json(e: &Extent) -> Value {
    let r = |v: f64| (v * 1e6).round() / 1e6;
    json!({ "xmin": r(e.xmin), "ymin": r(e.ymin), "xmax": r(e.xmax), "ymax": r(e.ymax) })
}

/// The font of the PNGs' labels: DejaVu Sans, shipped in `cli/assets/fonts`
/// (its licence and source beside it).
const FONT: &[u8] = include_bytes!("../../../assets/fonts/DejaVuSans.ttf");

/// The height of the label strip under a PNG's view (pixels).
const STRIP: u32 = 46;

/// The view with the perceived extents drawn, each box named in its colour
/// at its top-left corner, and a strip below saying which view it is and
/// `caption` (the tool, the pose and the outcome), as PNG bytes at the
/// best compression.
fn png(
    d: &Domain,
    scene: &Scene,
    view: &(image::GrayImage, Perceived),
    which: &str,
    caption: &str,
) -> Result<Vec<u8>, String> {
    use ab_glyph::{FontRef, PxScale};
    use image::{Rgb, RgbImage};
    use imageproc::drawing::{draw_filled_rect_mut, draw_text_mut, text_size};
    use imageproc::rect::Rect;
    let Some(camera) = &scene.camera else {
        return Err("the scene has no camera".into());
    };
    let font = FontRef::try_from_slice(FONT).map_err(|e| format!("the label font: {e}"))?;
    let (image, p) = view;
    let mut boxes = vec![];
    // Each name, the box it is written at, and whether below it (a tool's
    // name once, under its first part, the handle: its parts' names would
    // crowd each other).
    let mut names: Vec<(String, usize, bool)> = vec![];
    for det in &p.detections {
        if det.class == Class::Tool && !det.parts.is_empty() {
            names.push((det.name.clone(), boxes.len(), true));
            for (part, e) in &det.parts {
                boxes.push((d.name(*part).to_string(), *e, det.z));
            }
        } else {
            names.push((det.name.clone(), boxes.len(), false));
            boxes.push((det.name.clone(), det.extent, det.z));
        }
    }
    // Shown as perception smooths it before it looks for edges: the
    // camera's noise hides less, and the picture compresses.
    let mut smooth = imageproc::filter::gaussian_blur_f32(image, faber_sim::perceive::SMOOTHING);
    // 32 grey levels are plenty for people and halve the file again.
    for p in smooth.pixels_mut() {
        p.0[0] &= 0xf8;
    }
    let drawn = faber_sim::camera::draw_extents(&smooth, camera, &boxes);
    let (w, h) = drawn.dimensions();
    let mut out = RgbImage::from_pixel(w, h + STRIP, Rgb([32, 32, 32]));
    image::imageops::replace(&mut out, &drawn, 0, 0);
    // The names, each at its box's top-left corner (above it when there
    // is room), white on the box's colour.
    let small = PxScale::from(12.0);
    let palette = faber_sim::camera::PALETTE;
    let mut below = 0;
    for (name, k, under) in &names {
        let Some((_, e, z)) = boxes.get(*k) else {
            continue;
        };
        let a = faber_sim::camera::project(camera, [e.xmin, e.ymax, *z]);
        let b = faber_sim::camera::project(camera, [e.xmax, e.ymin, *z]);
        let (x0, y0, y1) = (a[0].min(b[0]), a[1].min(b[1]), a[1].max(b[1]));
        if !(x0.is_finite() && y0.is_finite() && y1.is_finite()) {
            continue;
        }
        let (tw, th) = text_size(small, &font, name);
        let (tw, th) = (tw as i32, th as i32);
        let x = (x0 as i32 - 2).clamp(0, (w as i32 - tw - 3).max(0));
        let y = if *under {
            // Neighbours' names alternate between two rows.
            below += 1;
            (y1 as i32 + 3 + (below % 2) * (th + 6)).min(h as i32 - th - 4)
        } else if y0 as i32 - th - 4 >= 0 {
            y0 as i32 - th - 4
        } else {
            y0 as i32 + 1
        };
        let colour = Rgb(palette[k % palette.len()]);
        let size = Rect::at(x, y).of_size(tw.max(1) as u32 + 3, th.max(1) as u32 + 4);
        draw_filled_rect_mut(&mut out, size, colour);
        draw_text_mut(&mut out, Rgb([255, 255, 255]), x + 1, y, small, &font, name);
    }
    let big = PxScale::from(15.0);
    let white = Rgb([255, 255, 255]);
    draw_text_mut(&mut out, white, 6, h as i32 + 4, big, &font, which);
    draw_text_mut(&mut out, white, 6, h as i32 + 24, big, &font, caption);
    let mut bytes = Vec::new();
    let encoder = image::codecs::png::PngEncoder::new_with_quality(
        &mut bytes,
        image::codecs::png::CompressionType::Best,
        image::codecs::png::FilterType::Adaptive,
    );
    out.write_with_encoder(encoder).map_err(|e| e.to_string())?;
    Ok(bytes)
}

/// The solved pose over the scene perceived, for `--svg`: the state each
/// pose was solved in (what the robot saw before it acted; else `last`,
/// the final state) without the table and without the placed tool where
/// it lay, the placed tool's parts where the solver put them, its
/// handle's centre marked with the pose; the tool, the pose and the
/// outcome in the title.
pub fn pose_drawing(d: &Domain, report: &TrialReport, last: Option<&State>) -> Drawing {
    let poses = solved(report);
    let title = caption(d, report);
    let placed = |t: ir::Symbol| -> Vec<ir::Symbol> {
        d.tools
            .iter()
            .filter(|x| x.name == t)
            .flat_map(|x| std::iter::once(x.name).chain(x.parts.iter().map(|p| p.object)))
            .collect()
    };
    let Some(first) = poses.first() else {
        let shown = last
            .map(|s| {
                s.extents
                    .iter()
                    .filter(|(o, _)| draw::kind_of(d, *o) != Kind::Surface)
                    .copied()
                    .collect::<Vec<_>>()
            })
            .unwrap_or_default();
        return draw::extents(d, title, shown);
    };
    let moved: Vec<ir::Symbol> = poses.iter().flat_map(|p| placed(p.tool)).collect();
    let scene = first
        .state
        .extents
        .iter()
        .filter(|(o, _)| !moved.contains(o) && draw::kind_of(d, *o) != Kind::Surface)
        .copied();
    let mut out = draw::extents(d, title, scene);
    for p in &poses {
        for (part, e) in &p.solution.parts {
            out.shapes.push(Shape {
                name: d.name(*part).to_string(),
                detail: format!(
                    "placed at ({}, {})–({}, {})",
                    svg::metres(e.xmin, 3),
                    svg::metres(e.ymin, 3),
                    svg::metres(e.xmax, 3),
                    svg::metres(e.ymax, 3)
                ),
                points: vec![
                    [e.xmin, e.ymin],
                    [e.xmax, e.ymin],
                    [e.xmax, e.ymax],
                    [e.xmin, e.ymax],
                ],
                kind: Kind::Tool,
            });
        }
        out.markers.push(Marker {
            name: "pose".to_string(),
            detail: format!(
                "{}'s handle centre, yaw {}°",
                d.name(p.tool),
                svg::metres(p.solution.yaw, 0)
            ),
            at: [p.solution.x, p.solution.y],
        });
    }
    out
}

/// Writes before.png and after.png into `dir`, each labelled with
/// `caption` ([`caption`]).
pub fn write_images(
    d: &Domain,
    dir: &Path,
    scene: &Scene,
    before: Option<&(image::GrayImage, Perceived)>,
    after: Option<&(image::GrayImage, Perceived)>,
    caption: &str,
) -> Result<(), Exit> {
    if before.is_none() && after.is_none() {
        return Err(super::super::usage("--image: the scene has no camera"));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| super::super::usage(faber_driver::io_message(dir, &e)))?;
    let views = [
        (
            "before.png",
            "before: the camera's view as the trial starts, and what perception found",
            before,
        ),
        (
            "after.png",
            "after: the camera's view at the trial's end, and what perception found",
            after,
        ),
    ];
    for (name, which, view) in views {
        let Some(view) = view else { continue };
        let bytes = png(d, scene, view, which, caption).map_err(super::super::usage)?;
        let path = dir.join(name);
        write_atomic(&path, &bytes).map_err(super::super::usage)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// What a trial did in a line, for the pictures: each tool at its solved
/// pose (`hook_w1 at x 0.014 y 0.568 yaw 0°`), then the outcome (`the goal
/// holds as seen`, or where and why it stopped).
pub fn caption(d: &Domain, report: &TrialReport) -> String {
    let poses: Vec<String> = solved(report)
        .iter()
        .map(|p| {
            format!(
                "{} at x {} y {} yaw {}°",
                d.name(p.tool),
                svg::metres(p.solution.x, 3),
                svg::metres(p.solution.y, 3),
                svg::metres(p.solution.yaw, 0)
            )
        })
        .collect();
    let outcome = match (&report.stop, report.achieved()) {
        (Some((i, why)), _) => format!("stopped at step {}: {why}", i + 1),
        (None, true) => "the goal holds as seen".to_string(),
        (None, false) => "the goal does not hold as seen".to_string(),
    };
    if poses.is_empty() {
        format!("no pose solved: {outcome}")
    } else {
        format!("{}: {outcome}", poses.join(", "))
    }
}

/// Every pose the trial solved, in order.
fn solved(report: &TrialReport) -> Vec<&SolvedPose> {
    report
        .steps
        .iter()
        .flat_map(|s| s.calls.iter().flat_map(|c| c.poses.iter()))
        .collect()
}

impl TrialReport {
    /// The report as text on standard output.
    pub fn print(&self, d: &Domain) {
        println!(
            "trial: {} scene `{}`, problem `{}`, seed {}",
            self.domain, self.scene, self.problem, self.seed
        );
        for (i, s) in self.steps.iter().enumerate() {
            println!("  {:>2}. {}", i + 1, s.text);
            for c in &s.calls {
                for p in &c.poses {
                    println!("      solved {}:", faber_solve::literal_text(d, &p.literal));
                    for line in account(d, p) {
                        println!("        {line}");
                    }
                }
                println!("      {}: {}", c.call.shown(d), c.outcome.shown(d));
            }
        }
        if let Some((i, why)) = &self.stop {
            println!("stopped at step {}: {why}", i + 1);
        }
        self.print_goal(d);
        for (o, m) in &self.knocked {
            println!(
                "moved aside: `{o}` by {:.1} cm (the plan does not name it)",
                m * 100.0
            );
        }
        for w in &self.warnings {
            println!("perception: {w}");
        }
        self.print_extents();
        println!("digest: {:016x}", self.digest);
        println!(
            "simulated: {:.2} s ({} steps)",
            self.simulated, self.physics_steps
        );
        println!(
            "wall time: {:.2} s ({:.1}x real time)",
            self.wall,
            if self.wall > 0.0 {
                self.simulated / self.wall
            } else {
                0.0
            }
        );
    }

    /// The table of extents after the trial.
    fn print_extents(&self) {
        let rows = &self.rows;
        if rows.is_empty() {
            return;
        }
        let w = rows.iter().map(|r| r.object.len()).max().unwrap_or(0);
        println!("extents after the trial:");
        println!(
            "  {:w$}  {:32}  {:32}  error",
            "object", "perceived", "true"
        );
        for r in rows {
            let seen = r.seen.as_ref().map_or("not seen".to_string(), ext);
            let err = r
                .error_mm()
                .map_or("-".to_string(), |e| format!("{e:.1} mm"));
            println!("  {:w$}  {seen:32}  {:32}  {err}", r.object, ext(&r.truth));
        }
    }

    /// The report as one JSON object.
    pub fn json(&self, d: &Domain) -> Value {
        let steps: Vec<Value> = self
            .steps
            .iter()
            .map(|s| {
                let calls: Vec<Value> = s.calls.iter().map(|c| call_json(d, c)).collect();
                json!({ "step": s.text, "calls": calls })
            })
            .collect();
        let extents: Vec<Value> = self
            .rows
            .iter()
            .map(|r| {
                json!({
                    "object": r.object,
                    "perceived": r.seen.as_ref().map(ext_json),
                    "true": ext_json(&r.truth),
                    "error_mm": r.error_mm().map(|e| (e * 100.0).round() / 100.0),
                })
            })
            .collect();
        json!({
            "domain": self.domain,
            "scene": self.scene,
            "problem": self.problem,
            "seed": self.seed,
            "steps": steps,
            "stop": self.stop.as_ref().map(|(i, why)| json!({ "step": i + 1, "reason": why })),
            "goal": self.goal_json(d),
            "extents": extents,
            "perception_warnings": self.warnings,
            "moved_aside": self
                .knocked
                .iter()
                .map(|(o, m)| json!({ "object": o, "metres": (m * 10000.0).round() / 10000.0 }))
                .collect::<Vec<_>>(),
            "digest": format!("{:016x}", self.digest),
            "physics_steps": self.physics_steps,
            "simulated_seconds": (self.simulated * 1000.0).round() / 1000.0,
            "wall_seconds": self.wall,
        })
    }
}

/// How far an object must move to be said moved aside (metres).
pub const KNOCKED: f64 = 0.01;

/// The objects (a tool by its parts together) that moved more than
/// [`KNOCKED`] between `before` and `after`, the true states, leaving out
/// the objects the plan names (`named`: its tool, its target) and the
/// static ones; the largest move of an object's boxes, largest first.
pub fn knocked(
    d: &Domain,
    before: Option<&State>,
    after: Option<&State>,
    named: &[faber_compiler::ir::Symbol],
) -> Vec<(String, f64)> {
    let (Some(before), Some(after)) = (before, after) else {
        return vec![];
    };
    // A part's tool, so that a tool is one object.
    let owner = |o: faber_compiler::ir::Symbol| {
        d.tools
            .iter()
            .find(|t| t.parts.iter().any(|p| p.object == o))
            .map_or(o, |t| t.name)
    };
    let mut moved: Vec<(faber_compiler::ir::Symbol, f64)> = vec![];
    for (o, e) in &after.extents {
        let Some((_, was)) = before.extents.iter().find(|(b, _)| b == o) else {
            continue;
        };
        let whole = owner(*o);
        if named.contains(&whole) || named.contains(o) {
            continue;
        }
        let ([x0, y0], [x1, y1]) = (was.centre(), e.centre());
        let m = (x1 - x0).hypot(y1 - y0);
        match moved.iter_mut().find(|(w, _)| *w == whole) {
            Some((_, best)) => *best = best.max(m),
            None => moved.push((whole, m)),
        }
    }
    let mut out: Vec<(String, f64)> = moved
        .into_iter()
        .filter(|(_, m)| *m > KNOCKED)
        .map(|(o, m)| (d.name(o).to_string(), m))
        .collect();
    out.sort_by(|a, b| b.1.total_cmp(&a.1).then_with(|| a.0.cmp(&b.0)));
    out
}

impl TrialReport {
    /// Whether the trial reached its goal as the robot sees it.
    pub fn achieved(&self) -> bool {
        self.seen.as_ref().is_ok_and(|j| j.achieved)
    }

    /// `goal out_of_tube(cube, tube): achieved as seen (true state:
    /// achieved)`, a line per literal when there are several.
    fn print_goal(&self, d: &Domain) {
        let word = |j: &Result<Judgement, String>| match j {
            Ok(j) if j.achieved => "achieved".to_string(),
            Ok(_) => "not achieved".to_string(),
            Err(why) => format!("not judged ({why})"),
        };
        let goal: Vec<String> = match (&self.seen, &self.truth) {
            (Ok(j), _) | (_, Ok(j)) => j.literals.iter().map(|(l, _)| literal_text(d, l)).collect(),
            _ => vec![],
        };
        println!(
            "goal {}: {} as seen (true state: {})",
            goal.join(", "),
            word(&self.seen),
            word(&self.truth)
        );
        if goal.len() > 1 {
            let holds = |j: &Result<Judgement, String>, i: usize| match j {
                Ok(j) => {
                    if j.literals[i].1 {
                        "holds"
                    } else {
                        "fails"
                    }
                }
                Err(_) => "-",
            };
            for (i, g) in goal.iter().enumerate() {
                println!(
                    "  {g}: {} as seen, {} in truth",
                    holds(&self.seen, i),
                    holds(&self.truth, i)
                );
            }
        }
    }

    /// The goal's verdicts as JSON.
    fn goal_json(&self, d: &Domain) -> Value {
        let one = |j: &Result<Judgement, String>| match j {
            Ok(j) => json!({
                "achieved": j.achieved,
                "literals": j.literals.iter().map(|(l, h)| json!({
                    "literal": literal_text(d, l),
                    "holds": h,
                })).collect::<Vec<_>>(),
            }),
            Err(why) => json!({ "achieved": null, "unjudged": why }),
        };
        json!({ "seen": one(&self.seen), "true": one(&self.truth) })
    }
}

/// A call with its outcome and solved poses, as JSON.
fn call_json(d: &Domain, c: &CallTrace) -> Value {
    let poses: Vec<Value> = c.poses.iter().map(|p| pose_json(d, p)).collect();
    let (outcome, reason) = match &c.outcome {
        CallOutcome::Completed => ("completed", None),
        CallOutcome::Failed(f) => ("failed", Some(f.to_string())),
    };
    json!({
        "call": c.call.shown(d).to_string(),
        "outcome": outcome,
        "reason": reason,
        "poses": poses,
    })
}

/// A solved pose, with the literals it kept and dropped, as JSON.
fn pose_json(d: &Domain, p: &SolvedPose) -> Value {
    let names = |v: &[usize]| -> Vec<String> {
        v.iter()
            .filter_map(|&i| {
                let n = p.hg.len();
                let t = if i < n { p.hg.get(i) } else { p.hs.get(i - n) };
                t.map(|t| faber_solve::literal_text(d, t))
            })
            .collect()
    };
    let dropped: Vec<usize> = p.solution.dropped.iter().map(|(i, _)| *i).collect();
    json!({
        "literal": faber_solve::literal_text(d, &p.literal),
        "x": p.solution.x,
        "y": p.solution.y,
        "yaw": p.solution.yaw,
        "slack": p.solution.slack,
        "kept": names(&p.solution.kept),
        "dropped": names(&dropped),
        "account": account(d, p),
    })
}
