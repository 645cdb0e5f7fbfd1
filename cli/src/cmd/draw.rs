//! `faber draw DOMAIN (--state S | --scene S | --tool T) -o FILE.svg`: a
//! top-down drawing with labels, for people who would rather look than
//! read coordinates.
//!
//! A state is drawn as its extents (with a tube's left/right and
//! front/back halves as `in_tube_side` and `in_tube_end` split them), a
//! scene as its solids as they lie (`ir::Domain::solids`: a tube's walls,
//! a tool's parts, its camera as a marker), a tool from its definition
//! (`ir::ToolDef::poses`) at yaw 0 about its handle's centre, with its grip
//! end marked. `--json` prints what was drawn, in world metres.

use super::Exit;
use crate::svg::{self, Drawing, Kind, Line, Marker, Shape};
use faber_compiler::ir;
use serde_json::{Value, json};
use std::path::PathBuf;

/// Arguments of `faber draw`.
#[derive(clap::Args, Debug)]
#[command(
    after_help = "Examples:\n  faber draw domains/tube_pull/tube_pull.fab --scene tube_world -o world.svg\n  faber draw domains/tube_pull/tube_pull.fab --state teacher_placed -o teacher.svg --json\n  faber draw domains/tube_pull/tube_pull.fab --tool hook_n3 -o hook.svg"
)]
#[command(group(clap::ArgGroup::new("what").required(true).args(["state", "scene", "tool"])))]
pub struct Args {
    /// The domain file.
    pub domain: PathBuf,
    /// Draw this `state` item's extents.
    #[arg(long)]
    pub state: Option<String>,
    /// Draw this scene's placements as they lie.
    #[arg(long)]
    pub scene: Option<String>,
    /// Draw this tool alone, from its definition.
    #[arg(long)]
    pub tool: Option<String>,
    /// The SVG file to write (atomically); `-` for standard output.
    #[arg(short, long, value_name = "FILE.svg")]
    pub output: PathBuf,
    /// Print a JSON summary of what was drawn on standard output.
    #[arg(long)]
    pub json: bool,
}

/// Runs `faber draw`.
pub fn run(args: &Args) -> Exit {
    if args.json {
        crate::document::begin("draw");
    }
    if args.json && args.output == std::path::Path::new("-") {
        return super::usage(
            "`-o -` writes the SVG to standard output, where `--json` would write its summary too: give a file, or leave out --json",
        );
    }
    let d = match super::compile_domain(&args.domain, args.json) {
        Ok((d, _)) => d,
        Err(e) => return e,
    };
    let drawn = match (&args.state, &args.scene, &args.tool) {
        (Some(s), _, _) => state(&d, s),
        (_, Some(s), _) => scene(&d, s),
        (_, _, Some(t)) => tool(&d, t),
        _ => Err("say what to draw: `--state S`, `--scene S` or `--tool T`".to_string()),
    };
    let drawing = match drawn {
        Ok(dr) => dr,
        Err(msg) => return super::usage(msg),
    };
    if let Err(e) = super::write_output(Some(&args.output), &svg::render(&drawing)) {
        return super::usage(e);
    }
    if args.json {
        crate::document::finish(summary(&drawing, args));
    }
    Exit::Ok
}

/// A usage message for an unknown name: the names that exist.
fn unknown(what: &str, name: &str, names: &[&str]) -> String {
    if names.is_empty() {
        format!("no {what} named `{name}`: the domain has no {what}s")
    } else {
        let list: Vec<String> = names.iter().map(|n| format!("`{n}`")).collect();
        format!(
            "no {what} named `{name}`; the {what}s are {}",
            list.join(", ")
        )
    }
}

/// Metres in labels: millimetres shown.
fn m(v: f64) -> String {
    svg::metres(v, 3)
}

/// The four corners of an extent.
fn corners(e: &ir::Extent) -> Vec<[f64; 2]> {
    vec![
        [e.xmin, e.ymin],
        [e.xmax, e.ymin],
        [e.xmax, e.ymax],
        [e.xmin, e.ymax],
    ]
}

/// Whether an object's declared sort lies below the sort `sort`.
fn is_a(d: &ir::Domain, object: ir::Symbol, sort: &str) -> bool {
    let Some(sup) = d.sort_named(sort) else {
        return false;
    };
    d.objects
        .iter()
        .any(|o| o.name == object && d.is_subsort(o.sort, sup))
}

/// What an object of a state or scene is drawn as.
pub fn kind_of(d: &ir::Domain, object: ir::Symbol) -> Kind {
    let is_part = d
        .tools
        .iter()
        .any(|t| t.name == object || t.parts.iter().any(|p| p.object == object));
    if is_part {
        Kind::Tool
    } else if is_a(d, object, "tube") {
        Kind::Tube
    } else if is_a(d, object, "table") {
        Kind::Surface
    } else {
        Kind::Object
    }
}

/// A state: each extent as its rectangle; a tube's halves dashed.
fn state(d: &ir::Domain, name: &str) -> Result<Drawing, String> {
    let Some(s) = d.states.iter().find(|s| d.name(s.name) == name) else {
        let names: Vec<&str> = d.states.iter().map(|s| d.name(s.name)).collect();
        return Err(unknown("state", name, &names));
    };
    Ok(extents(
        d,
        format!("state {name}: extents seen from above"),
        s.extents.iter().map(|(o, e)| (*o, *e)),
    ))
}

/// Extents (a state's, or the parts of a placed tool) as their
/// rectangles, each named by its object and filled by what it is
/// ([`kind_of`]); a tube's halves dashed. `faber draw --state`, and the
/// scenes of `faber sim --svg` and of the learning timeline.
pub fn extents(
    d: &ir::Domain,
    title: String,
    extents: impl IntoIterator<Item = (ir::Symbol, ir::Extent)>,
) -> Drawing {
    let mut out = Drawing {
        title,
        ..Drawing::default()
    };
    for (object, e) in extents {
        let kind = kind_of(d, object);
        out.shapes.push(Shape {
            name: d.name(object).to_string(),
            detail: format!(
                "({}, {})–({}, {})",
                m(e.xmin),
                m(e.ymin),
                m(e.xmax),
                m(e.ymax)
            ),
            points: corners(&e),
            kind,
        });
        if kind == Kind::Tube {
            out.lines.extend(halves(d.name(object), &e));
        }
    }
    out
}

/// A tube's halves: left/right split at its x mid (`in_tube_side`),
/// front/back at its y mid (`in_tube_end`).
fn halves(tube: &str, e: &ir::Extent) -> [Line; 2] {
    let (xmid, ymid) = ((e.xmin + e.xmax) / 2.0, (e.ymin + e.ymax) / 2.0);
    [
        Line {
            name: format!("{tube} x mid {}: left | right", m(xmid)),
            from: [xmid, e.ymin],
            to: [xmid, e.ymax],
        },
        Line {
            name: format!("{tube} y mid {}: front / back", m(ymid)),
            from: [e.xmin, ymid],
            to: [e.xmax, ymid],
        },
    ]
}

/// A scene: every solid as it lies, named by its placement (a tool's
/// parts by their part objects), and the camera.
fn scene(d: &ir::Domain, name: &str) -> Result<Drawing, String> {
    let Some(sc) = d.scenes.iter().find(|s| d.name(s.name) == name) else {
        let names: Vec<&str> = d.scenes.iter().map(|s| d.name(s.name)).collect();
        return Err(unknown("scene", name, &names));
    };
    let mut out = Drawing {
        title: format!("scene {name}: solids seen from above"),
        ..Drawing::default()
    };
    let solids = d.solids(sc);
    for (i, p) in sc.placements.iter().enumerate() {
        let mine: Vec<&ir::Solid> = solids.iter().filter(|s| s.placement == i).collect();
        let object = d.name(p.object);
        let parts = d
            .tools
            .iter()
            .find(|t| t.name == p.object)
            .map(|t| t.parts.as_slice())
            .unwrap_or_default();
        let walls = mine.len();
        for (k, s) in mine.into_iter().enumerate() {
            let (name, what) = match (parts.get(k), p.shape) {
                (Some(part), _) => (d.name(part.object).to_string(), "part"),
                (None, ir::Shape::Tube { .. }) if walls == 2 => (
                    object.to_string(),
                    if k == 0 { "left wall" } else { "right wall" },
                ),
                _ => (object.to_string(), "box"),
            };
            out.shapes.push(Shape {
                detail: format!(
                    "{what} {} × {} at ({}, {}), yaw {}°",
                    m(2.0 * s.half[0]),
                    m(2.0 * s.half[1]),
                    m(s.centre[0]),
                    m(s.centre[1]),
                    svg::metres(p.yaw, 1)
                ),
                name,
                points: s.corners().to_vec(),
                kind: kind_of(d, p.object),
            });
        }
    }
    if let Some(c) = &sc.camera {
        out.markers.push(Marker {
            name: format!("camera {}", d.name(c.name)),
            detail: format!(
                "at ({}, {}), height {}",
                m(c.position[0]),
                m(c.position[1]),
                m(c.position[2])
            ),
            at: [c.position[0], c.position[1]],
        });
    }
    Ok(out)
}

/// A tool alone at yaw 0, its handle's centre at the origin: each part
/// with its bar's sizes; the handle's front (grip) end marked.
fn tool(d: &ir::Domain, name: &str) -> Result<Drawing, String> {
    let Some(t) = d.tools.iter().find(|t| d.name(t.name) == name) else {
        let names: Vec<&str> = d.tools.iter().map(|t| d.name(t.name)).collect();
        return Err(unknown("tool", name, &names));
    };
    let mut out = Drawing {
        title: format!("tool {name}: its definition at yaw 0, handle centred at the origin"),
        ..Drawing::default()
    };
    let poses = t.poses(|a| d.attach_frame(a));
    for (part, pose) in t.parts.iter().zip(&poses) {
        let b = part.bar;
        let solid = ir::Solid {
            placement: 0,
            centre: [pose.centre[0], pose.centre[1], pose.z],
            axis: pose.axis,
            half: [b.width / 2.0, b.length / 2.0, b.height / 2.0],
        };
        let attached = part.attachment.as_ref().map_or(String::new(), |a| {
            format!(", at {} {}°", d.name(a.end), svg::metres(a.degrees, 1))
        });
        out.shapes.push(Shape {
            name: format!("{} {}×{}", d.name(part.name), m(b.length), m(b.width)),
            detail: format!(
                "({}): bar {} × {} × {}{attached}",
                d.name(part.object),
                m(b.length),
                m(b.width),
                m(b.height)
            ),
            points: solid.corners().to_vec(),
            kind: Kind::Tool,
        });
    }
    if let (Some(handle), Some(pose)) = (t.parts.first(), poses.first()) {
        let back = handle.bar.length / 2.0;
        out.markers.push(Marker {
            name: "grip".to_string(),
            detail: "the handle's front end".to_string(),
            at: [
                pose.centre[0] - back * pose.axis[0],
                pose.centre[1] - back * pose.axis[1],
            ],
        });
    }
    Ok(out)
}

/// A coordinate for the JSON summary, to the micrometre (no float noise).
fn r(v: f64) -> f64 {
    let x = (v * 1e6).round() / 1e6;
    if x == 0.0 { 0.0 } else { x }
}

fn bounds_json(b: svg::Bounds) -> Value {
    json!({ "xmin": r(b[0]), "ymin": r(b[1]), "xmax": r(b[2]), "ymax": r(b[3]) })
}

/// What was drawn, in world metres.
fn summary(dr: &Drawing, args: &Args) -> Value {
    let (view, name) = match (&args.state, &args.scene, &args.tool) {
        (Some(s), _, _) => ("state", s.as_str()),
        (_, Some(s), _) => ("scene", s.as_str()),
        (_, _, Some(t)) => ("tool", t.as_str()),
        _ => ("", ""),
    };
    let objects: Vec<Value> = dr
        .shapes
        .iter()
        .map(|s| {
            let corners: Vec<Value> = s.points.iter().map(|p| json!([r(p[0]), r(p[1])])).collect();
            json!({
                "name": s.name,
                "rect": bounds_json(svg::bounds_of(&s.points)),
                "corners": corners,
            })
        })
        .collect();
    let lines: Vec<Value> = dr
        .lines
        .iter()
        .map(|l| json!({ "name": l.name, "from": [r(l.from[0]), r(l.from[1])], "to": [r(l.to[0]), r(l.to[1])] }))
        .collect();
    let markers: Vec<Value> = dr
        .markers
        .iter()
        .map(|mk| json!({ "name": mk.name, "at": [r(mk.at[0]), r(mk.at[1])] }))
        .collect();
    json!({
        "output": args.output.display().to_string(),
        "view": view,
        "name": name,
        "bbox": bounds_json(dr.bounds()),
        "objects": objects,
        "lines": lines,
        "markers": markers,
    })
}
