//! `faber sim`'s report: each step and behaviour call with its outcome,
//! each solved pose with the literals kept and dropped, the scenario's
//! verdict (the problem's goal on the perceived final state, which decides,
//! and on the true one beside it), the perceived and true
//! extents with their error, the digest and the times; as text or as one
//! JSON object; and the camera's views as PNG files.

use super::super::Exit;
use faber_compiler::ir::{Domain, Extent, Scene, State};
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

/// The view with the perceived extents drawn, as PNG bytes.
fn png(d: &Domain, scene: &Scene, view: &(image::GrayImage, Perceived)) -> Result<Vec<u8>, String> {
    let Some(camera) = &scene.camera else {
        return Err("the scene has no camera".into());
    };
    let (image, p) = view;
    let mut boxes = vec![];
    for det in &p.detections {
        if det.class == Class::Tool && !det.parts.is_empty() {
            for (part, e) in &det.parts {
                boxes.push((d.name(*part).to_string(), *e, det.z));
            }
        } else {
            boxes.push((det.name.clone(), det.extent, det.z));
        }
    }
    let rgb = faber_sim::camera::draw_extents(image, camera, &boxes);
    let mut bytes = std::io::Cursor::new(Vec::new());
    rgb.write_to(&mut bytes, image::ImageFormat::Png)
        .map_err(|e| e.to_string())?;
    Ok(bytes.into_inner())
}

/// Writes before.png and after.png into `dir`.
pub fn write_images(
    d: &Domain,
    dir: &Path,
    scene: &Scene,
    before: Option<&(image::GrayImage, Perceived)>,
    after: Option<&(image::GrayImage, Perceived)>,
) -> Result<(), Exit> {
    if before.is_none() && after.is_none() {
        return Err(super::super::usage("--image: the scene has no camera"));
    }
    std::fs::create_dir_all(dir)
        .map_err(|e| super::super::usage(format!("{}: {e}", dir.display())))?;
    for (name, view) in [("before.png", before), ("after.png", after)] {
        let Some(view) = view else { continue };
        let bytes = png(d, scene, view).map_err(super::super::usage)?;
        let path = dir.join(name);
        write_atomic(&path, &bytes).map_err(super::super::usage)?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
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
            "digest": format!("{:016x}", self.digest),
            "physics_steps": self.physics_steps,
            "simulated_seconds": (self.simulated * 1000.0).round() / 1000.0,
            "wall_seconds": self.wall,
        })
    }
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
