//! What `faber draw` draws, not only its bytes: the goldens of
//! `tests/cli/draw_*.toml` pin the SVG text, these tests read the drawings
//! back and check their geometry against `domains/tube_pull/tube_pull.fab`.
//!
//! The scene (`--scene tube_world`): the bench's rectangle gives the
//! drawing's scale and origin; the tube's two walls stand at its sides, the
//! cube lies in the channel between them, and every tool's handle and hook
//! are where its placement and its definition put them. Each tool alone
//! (`--tool T`): the grid's ticks give the scale; the handle is centred at
//! the origin, the hook touches the handle's back end on the side its
//! definition says, and the grip marker is at the front end. The state
//! (`--state teacher_placed`): every extent as written, the tube's halves
//! at its middle, the cube in the right-back quarter.
//!
//! The SVG is read with string searches (`cli/src/svg.rs` writes one
//! element per `<`, numbers to 0.1 px). A shape is named by the label at
//! its centre: its name, or its legend number.

use crate::common::{faber, temp, text};
use faber_tests::workspace_root;

const DOMAIN: &str = "domains/tube_pull/tube_pull.fab";

/// Pixel coordinates are printed to 0.1 px; comparisons allow a little more.
const PX: f64 = 0.3;

// ------------------------------------------------------------------ the SVG

/// One SVG element: its tag, its attribute text and the text after `>`.
struct Element {
    tag: String,
    attrs: String,
    content: String,
}

fn elements(svg: &str) -> Vec<Element> {
    svg.split('<')
        .filter(|c| !c.is_empty() && !c.starts_with('/'))
        .map(|c| {
            let (head, content) = c.split_once('>').unwrap_or((c, ""));
            let tag = head.split_whitespace().next().unwrap_or("").to_string();
            Element {
                tag,
                attrs: head.to_string(),
                content: content.trim().to_string(),
            }
        })
        .collect()
}

impl Element {
    fn attr(&self, name: &str) -> Option<&str> {
        let key = format!(" {name}=\"");
        let at = self.attrs.find(&key)? + key.len();
        let rest = &self.attrs[at..];
        Some(&rest[..rest.find('"')?])
    }

    fn num(&self, name: &str) -> f64 {
        let v = self
            .attr(name)
            .unwrap_or_else(|| panic!("{name} in {}", self.attrs));
        v.parse().unwrap_or_else(|e| panic!("{name}={v}: {e}"))
    }
}

/// A `<polygon>`: its corners (pixels, y down) and fill.
#[derive(Debug, Clone)]
struct Poly {
    points: Vec<[f64; 2]>,
    fill: String,
}

impl Poly {
    /// `[xmin, ymin, xmax, ymax]` in pixels (`ymin` is the top).
    fn bbox(&self) -> [f64; 4] {
        self.points
            .iter()
            .fold([f64::MAX, f64::MAX, f64::MIN, f64::MIN], |b, p| {
                [
                    b[0].min(p[0]),
                    b[1].min(p[1]),
                    b[2].max(p[0]),
                    b[3].max(p[1]),
                ]
            })
    }

    fn centre(&self) -> [f64; 2] {
        let k = self.points.len() as f64;
        [
            self.points.iter().map(|p| p[0]).sum::<f64>() / k,
            self.points.iter().map(|p| p[1]).sum::<f64>() / k,
        ]
    }
}

/// The fills of `svg.rs`'s kinds.
const SURFACE: &str = "#f4efe4";
const TUBE: &str = "#c9d6e6";
const TOOL: &str = "#b9d8a8";
const OBJECT: &str = "#f3b9a2";

/// A drawing read back.
struct Svg {
    polys: Vec<Poly>,
    /// Names written on shapes, at their centres: `(centre, text)`; a legend
    /// number is replaced by its legend line.
    labels: Vec<([f64; 2], String)>,
    /// Grid values: x ticks `(px, metres)`, y ticks `(px, metres)`.
    xticks: Vec<(f64, f64)>,
    yticks: Vec<(f64, f64)>,
    /// Big circled crosses (a camera, a grip): their centres.
    markers: Vec<[f64; 2]>,
    /// Dashed lines: `[x1, y1, x2, y2]`.
    dashed: Vec<[f64; 4]>,
}

fn read_svg(svg: &str) -> Svg {
    let els = elements(svg);
    // The legend: a 10×10 swatch, its number, then its line.
    let legend: Vec<String> = els
        .iter()
        .enumerate()
        .filter(|(_, e)| e.tag == "rect" && e.attr("width") == Some("10"))
        .map(|(i, _)| els[i + 2].content.clone())
        .collect();
    let mut out = Svg {
        polys: vec![],
        labels: vec![],
        xticks: vec![],
        yticks: vec![],
        markers: vec![],
        dashed: vec![],
    };
    for e in &els {
        match e.tag.as_str() {
            "polygon" => {
                let points = e
                    .attr("points")
                    .expect("points")
                    .split_whitespace()
                    .map(|p| {
                        let (x, y) = p.split_once(',').expect("x,y");
                        [x.parse().expect("x"), y.parse().expect("y")]
                    })
                    .collect();
                let fill = e.attr("fill").expect("fill").to_string();
                out.polys.push(Poly { points, fill });
            }
            "text" => {
                if let Some(t) = e
                    .attr("transform")
                    .filter(|_| e.attr("font-weight").is_none())
                {
                    // A name on its shape: rotate(angle cx cy) about its centre.
                    let nums: Vec<f64> = t
                        .trim_start_matches("rotate(")
                        .trim_end_matches(')')
                        .split_whitespace()
                        .map(|v| v.parse().expect("rotate"))
                        .collect();
                    if e.content.starts_with("y (m)") {
                        continue;
                    }
                    out.labels.push(([nums[1], nums[2]], e.content.clone()));
                } else if e.attr("fill") == Some("#aa2200")
                    && e.attr("text-anchor") == Some("middle")
                {
                    // A legend number at a shape's centre (3 px below it).
                    let k: usize = e.content.parse().expect("legend number");
                    let line = legend.get(k - 1).expect("legend line").clone();
                    out.labels.push(([e.num("x"), e.num("y") - 3.0], line));
                } else if e.attr("fill").is_none() && e.attr("font-size").is_none() {
                    // Inside the grid's group (fill and size set on the group).
                    let Ok(v) = e.content.parse::<f64>() else {
                        continue;
                    };
                    match e.attr("text-anchor") {
                        Some("middle") => out.xticks.push((e.num("x"), v)),
                        Some("end") => out.yticks.push((e.num("y") - 3.5, v)),
                        _ => {}
                    }
                }
            }
            "circle" if e.attr("r") == Some("6") => {
                out.markers.push([e.num("cx"), e.num("cy")]);
            }
            "line" if e.attr("stroke-dasharray") == Some("6 4") => {
                out.dashed
                    .push([e.num("x1"), e.num("y1"), e.num("x2"), e.num("y2")]);
            }
            _ => {}
        }
    }
    out
}

impl Svg {
    fn filled(&self, fill: &str) -> Vec<&Poly> {
        self.polys.iter().filter(|p| p.fill == fill).collect()
    }

    /// The name written at a shape's centre (or its legend line).
    fn name_of(&self, p: &Poly) -> Option<&str> {
        let c = p.centre();
        self.labels
            .iter()
            .find(|(at, _)| (at[0] - c[0]).abs() <= 0.15 && (at[1] - c[1]).abs() <= 0.15)
            .map(|(_, t)| t.as_str())
    }
}

/// Whether a label (a name, or a legend line starting with it) names `name`.
fn names(label: Option<&str>, name: &str) -> bool {
    label.is_some_and(|l| l == name || l.starts_with(&format!("{name} ")))
}

/// Runs `faber draw DOMAIN what… -o FILE` and returns the SVG written.
fn draw(what: &[&str], file: &str) -> String {
    let dir = temp(&format!("draw-geometry-{file}"));
    let path = dir.join(format!("{file}.svg"));
    let out_arg = path.to_string_lossy().into_owned();
    let mut args = vec!["draw", DOMAIN];
    args.extend_from_slice(what);
    args.extend_from_slice(&["-o", &out_arg]);
    let o = faber(&args);
    assert!(
        o.status.success(),
        "faber {args:?}: {}\n{}",
        text(&o.stdout),
        text(&o.stderr)
    );
    let svg = std::fs::read_to_string(&path).expect("the SVG is written");
    let _ = std::fs::remove_dir_all(&dir);
    svg
}

// ------------------------------------------------------------ world metres

/// Pixels to metres: a pixel `px` is the world point `w`, at `scale` px/m.
struct Map {
    px: [f64; 2],
    w: [f64; 2],
    scale: f64,
}

impl Map {
    /// A pixel box as a world box `[xmin, ymin, xmax, ymax]` (y up).
    fn rect(&self, p: &Poly) -> [f64; 4] {
        let b = p.bbox();
        [
            self.w[0] + (b[0] - self.px[0]) / self.scale,
            self.w[1] - (b[3] - self.px[1]) / self.scale,
            self.w[0] + (b[2] - self.px[0]) / self.scale,
            self.w[1] - (b[1] - self.px[1]) / self.scale,
        ]
    }

    fn point(&self, q: [f64; 2]) -> [f64; 2] {
        [
            self.w[0] + (q[0] - self.px[0]) / self.scale,
            self.w[1] - (q[1] - self.px[1]) / self.scale,
        ]
    }

    /// Whether two world boxes agree to the drawing's precision.
    fn same(&self, a: [f64; 4], b: [f64; 4]) -> bool {
        a.iter()
            .zip(&b)
            .all(|(x, y)| (x - y).abs() <= PX / self.scale)
    }
}

/// The map that puts the centre of `p`'s box at the world box `world`'s
/// centre, at the scale of their widths; checks the heights agree.
fn map_from(p: &Poly, world: [f64; 4]) -> Map {
    let b = p.bbox();
    let scale = (b[2] - b[0]) / (world[2] - world[0]);
    let other = (b[3] - b[1]) / (world[3] - world[1]);
    assert!(
        (scale - other).abs() * (world[3] - world[1]) <= PX,
        "one scale on both axes: {scale} and {other} px/m"
    );
    Map {
        px: [(b[0] + b[2]) / 2.0, (b[1] + b[3]) / 2.0],
        w: [(world[0] + world[2]) / 2.0, (world[1] + world[3]) / 2.0],
        scale,
    }
}

// ------------------------------------------------------ the domain's text

fn domain_text() -> String {
    std::fs::read_to_string(workspace_root().join(DOMAIN)).expect("the domain file")
}

/// The numbers in the parentheses after `key` in `line`.
fn numbers_after(line: &str, key: &str) -> Option<Vec<f64>> {
    let at = line.find(key)? + key.len();
    let rest = &line[at..];
    let inside = &rest[..rest.find(')')?];
    Some(
        inside
            .split(',')
            .map(|v| {
                v.trim()
                    .parse()
                    .unwrap_or_else(|e| panic!("{v} in {line}: {e}"))
            })
            .collect(),
    )
}

/// The lines of the block that opens with `head` (up to its `}`).
fn block<'t>(text: &'t str, head: &str) -> Vec<&'t str> {
    text.lines()
        .map(str::trim)
        .skip_while(|l| !l.starts_with(head))
        .skip(1)
        .take_while(|l| *l != "}")
        .collect()
}

/// A placement of the scene: its position and, for a box, its size.
#[derive(Debug)]
struct Placed {
    name: String,
    at: Vec<f64>,
    size: Option<Vec<f64>>,
    wall: Option<f64>,
}

fn scene_placements(text: &str) -> Vec<Placed> {
    block(text, "scene tube_world {")
        .into_iter()
        .filter(|l| l.contains(" at (") && !l.starts_with("robot") && !l.starts_with("camera"))
        .map(|l| {
            assert!(!l.contains(" yaw "), "these tests draw yaw 0 only: {l}");
            Placed {
                name: l.split_whitespace().next().expect("name").to_string(),
                at: numbers_after(l, " at (").expect("at"),
                size: numbers_after(l, " size ("),
                wall: numbers_after(l, " tube(").map(|v| v[0]),
            }
        })
        .collect()
}

/// A tool as its definition gives it: the handle's length and width, the
/// hook's reach (across the handle) and thickness (along it), and the side.
#[derive(Debug)]
struct ToolDef {
    name: String,
    handle: [f64; 2],
    reach: f64,
    thickness: f64,
    right: bool,
}

fn tool_defs(text: &str) -> Vec<ToolDef> {
    text.lines()
        .map(str::trim)
        .filter(|l| l.starts_with("tool ") && l.contains(" = "))
        .map(|l| {
            let (name, call) = l["tool ".len()..].split_once(" = ").expect("=");
            let family = &call[..call.find('(').expect("(")];
            let args = numbers_after(call, "(").expect("arguments");
            let body = block(text, &format!("tool {family}("));
            let handle = body
                .iter()
                .find_map(|b| numbers_after(b, "part handle: bar("))
                .expect("a handle");
            let hook = body
                .iter()
                .find(|b| b.starts_with("part hook:"))
                .expect("a hook");
            assert!(
                hook.starts_with("part hook: bar(reach, thickness,")
                    && hook.contains("attached to handle at back,")
                    && hook.contains("angle right_angle"),
                "the shape these tests expect: {hook}"
            );
            let right = hook.contains("side right");
            assert!(right || hook.contains("side left"), "{hook}");
            ToolDef {
                name: name.to_string(),
                handle: [handle[0], handle[1]],
                reach: args[0],
                thickness: args[1],
                right,
            }
        })
        .collect()
}

/// The handle's and the hook's boxes for a tool at yaw 0 with its handle's
/// centre at `(x, y)`: the handle along y, the hook across the back (+y)
/// end, flush with it, on the definition's side.
fn tool_boxes(t: &ToolDef, x: f64, y: f64) -> ([f64; 4], [f64; 4]) {
    let [len, width] = t.handle;
    let handle = [
        x - width / 2.0,
        y - len / 2.0,
        x + width / 2.0,
        y + len / 2.0,
    ];
    let back = handle[3];
    let hook = if t.right {
        [handle[2], back - t.thickness, handle[2] + t.reach, back]
    } else {
        [handle[0] - t.reach, back - t.thickness, handle[0], back]
    };
    (handle, hook)
}

fn extent(centre: &[f64], size: &[f64]) -> [f64; 4] {
    [
        centre[0] - size[0] / 2.0,
        centre[1] - size[1] / 2.0,
        centre[0] + size[0] / 2.0,
        centre[1] + size[1] / 2.0,
    ]
}

fn placed<'p>(ps: &'p [Placed], name: &str) -> &'p Placed {
    ps.iter()
        .find(|p| p.name == name)
        .unwrap_or_else(|| panic!("{name} is placed"))
}

/// The one polygon of `fill` drawn as the world box `want`.
fn the_one<'s>(svg: &'s Svg, map: &Map, fill: &str, want: [f64; 4], what: &str) -> &'s Poly {
    let found: Vec<&Poly> = svg
        .filled(fill)
        .into_iter()
        .filter(|p| map.same(map.rect(p), want))
        .collect();
    let drawn: Vec<[f64; 4]> = svg.filled(fill).iter().map(|p| map.rect(p)).collect();
    assert_eq!(found.len(), 1, "{what} at {want:?}; drawn: {drawn:?}");
    found[0]
}

/// The two drawn parts of tool `t` with its handle centred `at`: its
/// handle's and its hook's polygon, each the only one where it belongs.
fn tool_drawn<'s>(svg: &'s Svg, map: &Map, t: &ToolDef, at: [f64; 2]) -> (&'s Poly, &'s Poly) {
    let (handle_box, hook_box) = tool_boxes(t, at[0], at[1]);
    let handle = the_one(svg, map, TOOL, handle_box, &format!("{}'s handle", t.name));
    let hook = the_one(svg, map, TOOL, hook_box, &format!("{}'s hook", t.name));
    (handle, hook)
}

// ------------------------------------------------------------------- tests

#[test]
fn the_scene_draws_the_cube_between_the_tube_walls_and_each_tool_where_it_is_placed() {
    let text = domain_text();
    let ps = scene_placements(&text);
    let tools = tool_defs(&text);
    assert_eq!(tools.len(), 10, "{tools:?}");
    let svg = read_svg(&draw(&["--scene", "tube_world"], "scene"));

    // The bench: one surface, its rectangle the scale and the origin.
    let bench = placed(&ps, "bench");
    let surfaces = svg.filled(SURFACE);
    assert_eq!(surfaces.len(), 1, "one table");
    let bench_box = extent(&bench.at, bench.size.as_deref().expect("size"));
    let map = map_from(surfaces[0], bench_box);

    // The tube: two walls, of its wall thickness, at its two sides, its depth.
    let tube = placed(&ps, "tube");
    let tube_box = extent(&tube.at, tube.size.as_deref().expect("size"));
    let wall = tube.wall.expect("a tube shape");
    let walls = svg.filled(TUBE);
    assert_eq!(walls.len(), 2, "a tube is drawn as its two walls");
    let left = the_one(
        &svg,
        &map,
        TUBE,
        [tube_box[0], tube_box[1], tube_box[0] + wall, tube_box[3]],
        "the left wall",
    );
    let right = the_one(
        &svg,
        &map,
        TUBE,
        [tube_box[2] - wall, tube_box[1], tube_box[2], tube_box[3]],
        "the right wall",
    );
    for w in [left, right] {
        assert!(names(svg.name_of(w), "tube"), "{:?}", svg.name_of(w));
    }

    // The cube: where it is placed, inside the channel between the walls.
    let cube = placed(&ps, "cube");
    let cube_box = extent(&cube.at, cube.size.as_deref().expect("size"));
    let cube_poly = the_one(&svg, &map, OBJECT, cube_box, "the cube");
    assert_eq!(svg.filled(OBJECT).len(), 1);
    assert!(names(svg.name_of(cube_poly), "cube"));
    let (c, l, r) = (cube_poly.bbox(), left.bbox(), right.bbox());
    assert!(
        l[2] < c[0] && c[2] < r[0],
        "the cube {c:?} lies between the walls' inner faces {} and {}",
        l[2],
        r[0]
    );
    assert!(
        l[1] <= c[1] && c[3] <= l[3],
        "the cube {c:?} lies within the walls' depth {l:?}"
    );

    // Every tool: its handle centred at its placement, along y, and its
    // hook across the back end on its definition's side.
    assert_eq!(svg.filled(TOOL).len(), 2 * tools.len(), "two parts a tool");
    for t in &tools {
        let at = &placed(&ps, &t.name).at;
        let (handle, hook) = tool_drawn(&svg, &map, t, [at[0], at[1]]);
        let handle_name = format!("{}_handle", t.name);
        let hook_name = format!("{}_hook", t.name);
        assert!(
            names(svg.name_of(handle), &handle_name),
            "{handle_name}: {:?}",
            svg.name_of(handle)
        );
        assert!(
            names(svg.name_of(hook), &hook_name),
            "{hook_name}: {:?}",
            svg.name_of(hook)
        );
        let centre = map.point(handle.centre());
        assert!(
            (centre[0] - at[0]).abs() * map.scale <= PX
                && (centre[1] - at[1]).abs() * map.scale <= PX,
            "{}'s handle is centred at its placement {at:?}: {centre:?}",
            t.name
        );
        touches_on_its_side(t, handle, hook);
    }

    // The camera: its marker at its (x, y).
    let camera = text
        .lines()
        .find_map(|l| numbers_after(l.trim(), "camera overhead at ("))
        .expect("a camera");
    assert_eq!(svg.markers.len(), 1);
    let m = map.point(svg.markers[0]);
    assert!(
        (m[0] - camera[0]).abs() * map.scale <= PX && (m[1] - camera[1]).abs() * map.scale <= PX,
        "the camera's marker {m:?} at {camera:?}"
    );
}

/// The hook's inner edge is the handle's edge on the definition's side,
/// its far (top, +y) edge the handle's back end, and it lies outside the
/// handle, on that side.
fn touches_on_its_side(t: &ToolDef, handle: &Poly, hook: &Poly) {
    let (h, k) = (handle.bbox(), hook.bbox());
    let near = |a: f64, b: f64| (a - b).abs() <= 0.15;
    assert!(
        near(k[1], h[1]),
        "{}: the hook {k:?} is flush with the handle's back end {h:?}",
        t.name
    );
    if t.right {
        assert!(
            near(k[0], h[2]) && k[2] > h[2] + 1.0,
            "{}: the hook {k:?} touches the handle {h:?} on its right",
            t.name
        );
    } else {
        assert!(
            near(k[2], h[0]) && k[0] < h[0] - 1.0,
            "{}: the hook {k:?} touches the handle {h:?} on its left",
            t.name
        );
    }
}

#[test]
fn each_tool_alone_has_its_hook_at_the_back_end_on_its_definitions_side() {
    let tools = tool_defs(&domain_text());
    assert!(tools.iter().any(|t| t.right) && tools.iter().any(|t| !t.right));
    for t in &tools {
        let svg = read_svg(&draw(&["--tool", &t.name], &t.name));
        // The grid's values give the scale and the origin.
        let (xs, ys) = (&svg.xticks, &svg.yticks);
        assert!(
            xs.len() >= 2 && ys.len() >= 2,
            "{}: the grid's ticks",
            t.name
        );
        let (x0, x1) = (xs[0], xs[xs.len() - 1]);
        let (y0, y1) = (ys[0], ys[ys.len() - 1]);
        let scale = (x1.0 - x0.0) / (x1.1 - x0.1);
        let yscale = (y0.0 - y1.0) / (y1.1 - y0.1);
        assert!((scale - yscale).abs() < 0.5, "{scale} and {yscale} px/m");
        let map = Map {
            px: [x0.0, y0.0],
            w: [x0.1, y0.1],
            scale,
        };

        assert_eq!(svg.polys.len(), 2, "{}: a handle and a hook", t.name);
        let (handle, hook) = tool_drawn(&svg, &map, t, [0.0, 0.0]);
        assert!(
            names(svg.name_of(handle), "handle"),
            "{:?}",
            svg.name_of(handle)
        );
        assert!(names(svg.name_of(hook), "hook"), "{:?}", svg.name_of(hook));
        touches_on_its_side(t, handle, hook);

        // The grip: the handle's front end, the end away from the hook.
        assert_eq!(svg.markers.len(), 1, "{}: one grip", t.name);
        let g = map.point(svg.markers[0]);
        let front = [0.0, -t.handle[0] / 2.0];
        assert!(
            (g[0] - front[0]).abs() * scale <= PX && (g[1] - front[1]).abs() * scale <= PX,
            "{}: the grip {g:?} at the handle's front end {front:?}",
            t.name
        );
    }
}

#[test]
fn the_state_draws_its_extents_and_the_cube_in_the_tubes_right_back_quarter() {
    let text = domain_text();
    let extents: Vec<(String, [f64; 4])> = block(&text, "state teacher_placed {")
        .into_iter()
        .map(|l| {
            let (name, rest) = l.split_once(':').expect("name: extent");
            let v = numbers_after(rest, "(").expect("an extent");
            (name.to_string(), [v[0], v[1], v[2], v[3]])
        })
        .collect();
    let get = |n: &str| {
        extents
            .iter()
            .find(|(m, _)| m == n)
            .map(|e| e.1)
            .unwrap_or_else(|| panic!("{n} in the state"))
    };
    let svg = read_svg(&draw(&["--state", "teacher_placed"], "state"));
    let surfaces = svg.filled(SURFACE);
    assert_eq!(surfaces.len(), 1, "one table");
    let map = map_from(surfaces[0], get("bench"));
    assert_eq!(svg.polys.len(), extents.len(), "one rectangle an extent");

    let tube = the_one(&svg, &map, TUBE, get("tube"), "the tube");
    let cube = the_one(&svg, &map, OBJECT, get("cube"), "the cube");
    for part in ["hook_n3_handle", "hook_n3_hook"] {
        let p = the_one(&svg, &map, TOOL, get(part), part);
        assert!(names(svg.name_of(p), part), "{part}: {:?}", svg.name_of(p));
    }

    // The halves: a vertical line at the tube's x middle, a horizontal one
    // at its y middle, each across the tube.
    let tb = tube.bbox();
    let mid = [(tb[0] + tb[2]) / 2.0, (tb[1] + tb[3]) / 2.0];
    let near = |a: f64, b: f64| (a - b).abs() <= 0.15;
    assert_eq!(svg.dashed.len(), 2, "{:?}", svg.dashed);
    let vertical = svg
        .dashed
        .iter()
        .find(|l| near(l[0], l[2]))
        .expect("a vertical half line");
    let horizontal = svg
        .dashed
        .iter()
        .find(|l| near(l[1], l[3]))
        .expect("a horizontal half line");
    assert!(near(vertical[0], mid[0]), "{vertical:?} at x {}", mid[0]);
    assert!(near(vertical[1].max(vertical[3]), tb[3]) && near(vertical[1].min(vertical[3]), tb[1]));
    assert!(
        near(horizontal[1], mid[1]),
        "{horizontal:?} at y {}",
        mid[1]
    );
    assert!(
        near(horizontal[0].min(horizontal[2]), tb[0])
            && near(horizontal[0].max(horizontal[2]), tb[2])
    );

    // The cube: right of the x middle, beyond (above, on the page) the y
    // middle, inside the tube: its right-back quarter.
    let c = cube.bbox();
    assert!(c[0] > vertical[0] && c[2] < tb[2], "right half: {c:?}");
    assert!(c[3] < horizontal[1] && c[1] > tb[1], "back half: {c:?}");
}
