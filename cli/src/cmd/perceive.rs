//! `faber perceive DOMAIN`: what the scene's camera sees, through the
//! simulator's perception (the paper's algorithm 4), printed as faber.
//!
//! The simulator is reset to the scene with the seed and one view taken;
//! or, with `--image FILE.png`, that image is taken as the camera's (it
//! must be of the camera's resolution). The perceived state is printed as
//! a `state perceived { obj: (xmin, ymin, xmax, ymax); … }` block that
//! passes `faber check` as it is: it starts with a `use` of the domain,
//! relative to the output file (`-o FILE`) or, on standard output, to the
//! current folder (where `> perceived.fab` puts it). With `--as-scene`, a
//! `scene perceived_scene { … }` instead: each object's position and size
//! in the plane as measured (a tool at its handle's centre, with the yaw of
//! its handle measured toward its hook), heights, masses, frictions, the
//! tube's wall, the robot (its path relative to where the text goes) and
//! the camera as the scene has them; an object
//! not seen keeps the scene's placement, with a comment saying so. What
//! perception could not be sure of (a handle it could not name, a tool
//! named with too small a margin, which is left out, a tool not found) is a
//! warning on standard error (in `warnings` with `--json`).
//! Exit codes: 0 perceived, 1 nothing recognised or errors in the input,
//! 2 a usage problem.

use super::Exit;
use faber_compiler::ir::{Domain, Extent, Placement, Scene, Shape};
use faber_learn::scenario::Scenario;
use faber_sim::perceive::{Class, Detection, Perceived, Role};
use faber_sim::sim::{Options as SimOptions, Sim};
use faber_world::Backend;
use serde_json::{Value, json};
use std::fmt::Write as _;
use std::path::PathBuf;

/// Arguments of `faber perceive`.
#[derive(clap::Args, Debug)]
#[command(after_help = "Examples:\n  \
    faber perceive domains/tube_pull --seed 1\n  \
    faber perceive domains/tube_pull --as-scene > perceived.fab\n  \
    faber perceive domains/tube_pull --seed 2 --json\n\n\
    --image FILE.png takes a grey image of the camera's resolution (the\n\
    scene's `camera … resolution`) instead of a simulated view.")]
pub struct Args {
    /// The domain: a `.fab` file, or a folder holding one named after it.
    pub domain: PathBuf,
    /// The scene to view (default: the first problem's, else the first).
    #[arg(long, value_name = "S")]
    pub scene: Option<String>,
    /// The seed of the world's settling and the camera's noise.
    #[arg(long, value_name = "N", default_value_t = 0)]
    pub seed: u64,
    /// Perceive this PNG as the scene's camera's image instead of a view.
    #[arg(long, value_name = "FILE.png")]
    pub image: Option<PathBuf>,
    /// Print a `scene` rebuilt from the image instead of a `state`.
    #[arg(long)]
    pub as_scene: bool,
    /// Print JSON (the state, every detection and the faber text).
    #[arg(long)]
    pub json: bool,
    /// Write the faber text to this file (atomically) instead of standard
    /// output; its `use` line and robot path are then relative to it.
    #[arg(short, long, value_name = "FILE.fab")]
    pub output: Option<PathBuf>,
}

/// Runs `faber perceive`.
pub fn run(args: &Args) -> Exit {
    match perceive(args) {
        Ok(e) | Err(e) => e,
    }
}

fn perceive(args: &Args) -> Result<Exit, Exit> {
    let json = args.json;
    if json {
        crate::document::begin("perceive");
    }
    let (path, d, sources) = super::compile_world_domain(&args.domain, json)?;
    let scenario = Scenario::of_problem(d, None, args.scene.as_deref())
        .map_err(crate::setup::scenario_error)?;
    let d = scenario.domain();
    let scene = scenario.scene().clone();
    let Some(camera) = scene.camera.clone() else {
        return Err(super::usage(format!(
            "scene `{}` has no camera to perceive through",
            d.name(scene.name)
        )));
    };
    let perceived = match &args.image {
        Some(file) => {
            let img = image::open(file)
                .map_err(|e| super::usage(format!("{}: {e}", file.display())))?
                .to_luma8();
            let [w, h] = camera.resolution;
            if (img.width(), img.height()) != (w, h) {
                return Err(super::usage(format!(
                    "{} is {}x{} but camera `{}` takes {w}x{h} images",
                    file.display(),
                    img.width(),
                    img.height(),
                    d.name(camera.name)
                )));
            }
            faber_sim::perceive::perceive(&img, &camera, d, &scene)
                .map_err(|e| finding(format!("perception: {e}")))?
        }
        None => {
            let urdf = crate::setup::robot(&sources, &scenario, &path, json)?;
            let mut sim = Sim::new(d.clone(), urdf, SimOptions::default());
            sim.reset(&scene, args.seed)
                .map_err(|e| finding(e.to_string()))?;
            match sim.perceive_view().map_err(|e| finding(e.to_string()))? {
                Some((_, p)) => p,
                None => return Err(finding("the scene's camera gives no view")),
            }
        }
    };
    let source = match &args.image {
        Some(f) => format!("{}", f.display()),
        None => format!("a view with seed {}", args.seed),
    };
    // The text `use`s the domain, so that it checks as it is: from the
    // output file, or (on standard output) from the current folder, where
    // `> perceived.fab` puts it.
    let written_at = args
        .output
        .clone()
        .filter(|o| o.as_os_str() != "-")
        .unwrap_or_else(|| PathBuf::from("perceived.fab"));
    let uses = format!(
        "use \"{}\";\n\n",
        crate::setup::relative(&written_at, &path)
    );
    let text = if args.as_scene {
        let robot = faber_driver::robot_path(&sources, &scene, &path)
            .map(|p| crate::setup::relative(&written_at, &p));
        scene_text(&scenario, &perceived, &source, &uses, robot.as_deref())
    } else {
        state_text(d, &scene, &perceived, &source, &uses)
    };
    if json {
        crate::document::finish(json_of(d, &scene, &perceived, &text, args));
    } else {
        for w in &perceived.warnings {
            eprintln!("warning: perception: {w}");
        }
        super::write_output(args.output.as_deref(), &text)
            .map_err(|e| super::report(&sources, e, false))?;
    }
    Ok(Exit::Ok)
}

/// A finding: one line, exit 1.
fn finding(msg: impl std::fmt::Display) -> Exit {
    super::finding(msg)
}

/// A number as faber source: at most four decimals, at least one.
fn num(v: f64) -> String {
    let v = if v.abs() < 5e-5 { 0.0 } else { v };
    let s = format!("{v:.4}");
    let s = s.trim_end_matches('0');
    if s.ends_with('.') {
        format!("{s}0")
    } else {
        s.to_string()
    }
}

fn tuple(values: &[f64]) -> String {
    let v: Vec<String> = values.iter().map(|x| num(*x)).collect();
    format!("({})", v.join(", "))
}

/// The `state perceived { … }` block.
fn state_text(d: &Domain, scene: &Scene, p: &Perceived, source: &str, uses: &str) -> String {
    let mut out = format!(
        "% What the camera of scene `{}` saw ({source}), as faber perception gives it.\n{uses}",
        d.name(scene.name)
    );
    out.push_str("state perceived {\n");
    for (o, e) in &p.state.extents {
        let _ = writeln!(
            out,
            "    {}: {};",
            d.name(*o),
            tuple(&[e.xmin, e.ymin, e.xmax, e.ymax])
        );
    }
    out.push_str("}\n");
    out
}

/// The detection of a placement's object.
fn detection<'a>(p: &'a Perceived, placement: &Placement, class: Class) -> Option<&'a Detection> {
    p.detections
        .iter()
        .find(|d| d.class == class && d.object == placement.object)
}

fn centre(e: &Extent) -> [f64; 2] {
    [(e.xmin + e.xmax) / 2.0, (e.ymin + e.ymax) / 2.0]
}

/// A measured box: its centre and size in the plane from its extent, its
/// height and z from the scene.
fn measured_box(placement: &Placement, e: &Extent) -> ([f64; 3], Option<[f64; 3]>) {
    let c = centre(e);
    let size = placement
        .size
        .map(|s| [e.xmax - e.xmin, e.ymax - e.ymin, s[2]]);
    ([c[0], c[1], placement.position[2]], size)
}

/// A tool's handle centre and yaw (degrees): the centre of the handle's
/// extent, and the turn that takes the hook's centre, as the tool's
/// definition places it from the handle's centre at yaw 0, to where its
/// extent's centre was seen (a box's centre is its extent's centre at
/// every yaw, so only the two parts' measured positions enter).
fn measured_tool(domain: &Domain, det: &Detection) -> Option<([f64; 2], f64)> {
    let tool = domain.tools.iter().find(|t| t.name == det.object)?;
    let poses = tool.poses(|a| domain.attach_frame(a));
    let (h0, k0) = (poses.first()?.centre, poses.get(1)?.centre);
    let (handle, hook) = (det.parts.first()?.1, det.parts.get(1)?.1);
    let (hc, kc) = (centre(&handle), centre(&hook));
    let expected = (k0[1] - h0[1]).atan2(k0[0] - h0[0]);
    let seen = (kc[1] - hc[1]).atan2(kc[0] - hc[0]);
    // In (-180, 180], to a tenth of a degree.
    let yaw = (seen - expected).to_degrees().rem_euclid(360.0);
    let yaw = ((if yaw > 180.0 { yaw - 360.0 } else { yaw }) * 10.0).round() / 10.0;
    Some((hc, if yaw == -180.0 { 180.0 } else { yaw }))
}

/// The `scene perceived_scene { … }` rebuilt from the image.
fn scene_text(
    scenario: &Scenario,
    p: &Perceived,
    source: &str,
    uses: &str,
    robot: Option<&str>,
) -> String {
    let (d, scene) = (scenario.domain(), scenario.scene());
    let mut out = format!(
        "% Scene `{}` as its camera saw it ({source}): positions, sizes and yaws in\n\
         % the plane measured; heights, masses, frictions, the tube's wall, the\n\
         % robot and the camera as the scene has them.\n{uses}",
        d.name(scene.name)
    );
    out.push_str("scene perceived_scene {\n");
    if let Some(r) = &scene.robot {
        let _ = writeln!(
            out,
            "    robot {:?} at {} yaw {};",
            robot.unwrap_or(&r.path),
            tuple(&r.position),
            num(r.yaw)
        );
    }
    if let Some(c) = &scene.camera {
        let noise = c.noise.map_or(String::new(), |n| {
            format!(" noise gaussian({}, {})", num(n.mean), num(n.std_dev))
        });
        let _ = writeln!(
            out,
            "    camera {} at {} resolution ({}, {}) fov {}{noise};",
            d.name(c.name),
            tuple(&c.position),
            c.resolution[0],
            c.resolution[1],
            num(c.fov)
        );
    }
    let _ = writeln!(
        out,
        "    default friction {} restitution {};",
        num(scene.friction),
        num(scene.restitution)
    );
    let roles = scenario.roles();
    for (placement, role) in scene.placements.iter().zip(roles) {
        let name = d.name(placement.object);
        let class = match role {
            Role::Table => Some(Class::Table),
            Role::Tube => Some(Class::Tube),
            Role::Cube => Some(Class::Cube),
            Role::Tool => Some(Class::Tool),
            Role::Other => None,
        };
        let det = class.and_then(|c| detection(p, placement, c));
        let (position, size, yaw) = match (role, det) {
            (Role::Tool, Some(det)) => match measured_tool(d, det) {
                Some((c, yaw)) => ([c[0], c[1], placement.position[2]], None, yaw),
                None => (placement.position, None, placement.yaw),
            },
            (_, Some(det)) if role != Role::Tool => {
                let (at, size) = measured_box(placement, &det.extent);
                (at, size, 0.0)
            }
            _ => {
                let _ = writeln!(out, "    % {name}: not seen; placed as the scene has it");
                (placement.position, placement.size, placement.yaw)
            }
        };
        let mut line = format!("    {name} at {}", tuple(&position));
        if let Some(s) = size {
            let _ = write!(line, " size {}", tuple(&s));
        }
        if yaw != 0.0 {
            let _ = write!(line, " yaw {}", num(yaw));
        }
        if let Shape::Tube { wall } = placement.shape {
            let _ = write!(line, " shape tube({})", num(wall));
        }
        if let Some(m) = placement.mass {
            let _ = write!(line, " mass {}", num(m));
        }
        if placement.friction != scene.friction {
            let _ = write!(line, " friction {}", num(placement.friction));
        }
        if placement.restitution != scene.restitution {
            let _ = write!(line, " restitution {}", num(placement.restitution));
        }
        let _ = writeln!(out, "{line};");
    }
    out.push_str("}\n");
    out
}

fn ext_json(e: &Extent) -> Value {
    let r = |v: f64| (v * 1e6).round() / 1e6;
    json!({ "xmin": r(e.xmin), "ymin": r(e.ymin), "xmax": r(e.xmax), "ymax": r(e.ymax) })
}

fn json_of(d: &Domain, scene: &Scene, p: &Perceived, text: &str, args: &Args) -> Value {
    let state: Vec<Value> = p
        .state
        .extents
        .iter()
        .map(|(o, e)| json!({ "object": d.name(*o), "extent": ext_json(e) }))
        .collect();
    let detections: Vec<Value> = p
        .detections
        .iter()
        .map(|det| {
            let class = match det.class {
                Class::Table => "table",
                Class::Tube => "tube",
                Class::Cube => "cube",
                Class::Tool => "tool",
                Class::Unnamed => "unnamed",
            };
            let parts: Vec<Value> = det
                .parts
                .iter()
                .map(|(o, e)| json!({ "object": d.name(*o), "extent": ext_json(e) }))
                .collect();
            json!({
                "name": det.name,
                "class": class,
                "extent": ext_json(&det.extent),
                "z": det.z,
                "parts": parts,
                "margin": det.margin,
                "hook": det.hook.map(|h| json!({
                    "reach": h.reach,
                    "thickness": h.thickness,
                    "side": if h.side > 0 { "right" } else { "left" },
                })),
            })
        })
        .collect();
    json!({
        "scene": d.name(scene.name),
        "seed": args.seed,
        "image": args.image.as_ref().map(|p| p.display().to_string()),
        "state": state,
        "detections": detections,
        "warnings": p.warnings,
        "text": text,
    })
}
