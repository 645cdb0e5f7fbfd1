//! One detector per class of object, each on the regions of one view and
//! the scene's priors; [`super::classify`] runs them in turn (the table,
//! the tube, the cubes, the tools).

use super::{
    Class, Detection, HOOK_TOLERANCE, HandleShape, HookLimits, Priors, Region, ToolSeen, Views,
    WRect, assign, box_corners, near, split_tool, template, tool_seen, twin_wall, union,
    world_rect,
};
use crate::camera::CameraModel;
use faber_ir::ir::{Domain, Extent};
use image::GrayImage;

/// What every detector reads of one view: the raw image, its two smoothed
/// images, its regions, the camera model, the scene's priors and the
/// domain (for names).
#[derive(Clone, Copy)]
pub(super) struct Frame<'a> {
    /// The raw image (the tools' templates are scored on it).
    pub(super) raw: &'a GrayImage,
    /// The image smoothed for Canny, and smoothed more.
    pub(super) img: Views<'a>,
    /// The regions found.
    pub(super) regions: &'a [Region],
    /// The camera model.
    pub(super) model: &'a CameraModel,
    /// What the scene tells perception.
    pub(super) priors: &'a Priors,
    /// The domain.
    pub(super) domain: &'a Domain,
}

/// The table: the largest region of its size wholly in view.
pub(super) fn detect_table(f: &Frame<'_>) -> Option<Detection> {
    let Frame {
        img,
        regions,
        model,
        priors,
        domain,
        ..
    } = *f;
    let (obj, size) = priors.table?;
    let s = model.pixels_per_metre(0.0);
    let best = regions
        .iter()
        .filter(|r| !r.border)
        .filter(|r| {
            let (l, w) = r.sides();
            let (a, b) = (size[0].max(size[1]) * s, size[0].min(size[1]) * s);
            near(l, a, 0.1) && near(w, b, 0.1)
        })
        .max_by_key(|r| r.contour.len())?;
    Some(Detection {
        name: domain.name(obj).to_string(),
        object: obj,
        class: Class::Table,
        extent: world_rect(img, model, best, 0.0)
            .footprint(model, 0.0, -size[2])
            .extent(),
        z: 0.0,
        corners: best.corners(),
        parts: vec![],
        hook: None,
        margin: None,
        pose: None,
    })
}

/// The tube's walls: long thin full regions (pieces that are parallel and
/// in line joined into one wall) of at least half the tube's length, as
/// footprints with their directions (world axes); `size`, `wall` and `top`
/// are the tube's.
fn tube_walls(
    img: Views<'_>,
    regions: &[Region],
    model: &CameraModel,
    (size, wall, top): ([f64; 3], f64, f64),
) -> Vec<(Extent, [f64; 2])> {
    let s = model.pixels_per_metre(top);
    let length = size[0].max(size[1]);
    // Wall pieces: noise may break a wall into collinear pieces.
    let pieces: Vec<&Region> = regions
        .iter()
        .filter(|r| !r.border && r.rectangularity > 0.6)
        .filter(|r| {
            let (l, w) = r.sides();
            l >= 0.2 * length * s
                && l <= 1.15 * length * s
                && w >= 0.4 * wall * s
                && w <= 2.5 * wall * s
        })
        .collect();
    let wall_ext = |r: &Region| {
        world_rect(img, model, r, top)
            .footprint(model, top, top - size[2])
            .extent()
    };
    // Pieces that are parallel and in line make one wall.
    let mut walls: Vec<(Extent, [f64; 2], [f64; 2])> = vec![];
    for r in pieces {
        let e = wall_ext(r);
        let c = [(e.xmin + e.xmax) / 2.0, (e.ymin + e.ymax) / 2.0];
        let u = [r.u[0], -r.u[1]];
        let joined = walls.iter_mut().find(|(_, gu, gc)| {
            let across = (c[0] - gc[0]) * -gu[1] + (c[1] - gc[1]) * gu[0];
            (u[0] * gu[0] + u[1] * gu[1]).abs() > 0.995 && across.abs() < 1.5 * wall
        });
        match joined {
            Some(g) => g.0 = union(g.0, e),
            None => walls.push((e, u, c)),
        }
    }
    // Walls of at least half the tube's length (noise may cut a wall
    // short at one end: the pair's union is then still whole).
    walls
        .into_iter()
        .filter(|(e, _, _)| (e.xmax - e.xmin).max(e.ymax - e.ymin) >= 0.5 * length)
        .map(|(e, u, _)| (e, u))
        .collect()
}

/// The tube: the pair of walls whose union is nearest its size, or a whole
/// wall and its twin found on the image beside it.
pub(super) fn detect_tube(f: &Frame<'_>) -> Option<Detection> {
    let Frame {
        img,
        regions,
        model,
        priors,
        domain,
        ..
    } = *f;
    let (obj, size, wall, top) = priors.tube?;
    let length = size[0].max(size[1]);
    let walls = tube_walls(img, regions, model, (size, wall, top));
    // The pair whose union is nearest the tube's size.
    let tube_cost = |e: Extent| {
        let (ex, ey) = (e.xmax - e.xmin, e.ymax - e.ymin);
        (ex.max(ey) - size[0].max(size[1])).abs() + (ex.min(ey) - size[0].min(size[1])).abs()
    };
    let mut best: Option<(f64, Extent)> = None;
    for i in 0..walls.len() {
        for j in i + 1..walls.len() {
            let e = union(walls[i].0, walls[j].0);
            let cost = tube_cost(e);
            if best.is_none_or(|b| cost < b.0) {
                best = Some((cost, e));
            }
        }
    }
    // No pair: a whole wall, and its twin looked for on the image at
    // the tube's width on either side (noise may break the other wall
    // into pieces too short to find).
    if best.is_none_or(|b| b.0 >= 0.3 * size[0].min(size[1])) {
        let whole = walls
            .iter()
            .filter(|(e, _)| near((e.xmax - e.xmin).max(e.ymax - e.ymin), length, 0.1));
        for &(e, u) in whole {
            if let Some(twin) = twin_wall(img.0, model, top, e, u, size[0].min(size[1]) - wall) {
                let e = union(e, twin);
                let cost = tube_cost(e);
                if best.is_none_or(|b| cost < b.0) {
                    best = Some((cost, e));
                }
            }
        }
    }
    let (_, extent) = best.filter(|&(cost, _)| cost < 0.3 * size[0].min(size[1]))?;
    let a = model.project([extent.xmin, extent.ymax, top]);
    let b = model.project([extent.xmax, extent.ymin, top]);
    Some(Detection {
        name: domain.name(obj).to_string(),
        object: obj,
        class: Class::Tube,
        extent,
        z: top,
        corners: box_corners([a[0], a[1], b[0], b[1]]),
        parts: vec![],
        hook: None,
        margin: None,
        pose: None,
    })
}

/// The cubes: compact full squares of a cube's size, each region given to
/// the nearest cube of the scene first (identical cubes cannot be told
/// apart by sight).
pub(super) fn detect_cubes(f: &Frame<'_>) -> Vec<Detection> {
    let Frame {
        img,
        regions,
        model,
        priors,
        domain,
        ..
    } = *f;
    let mut out = vec![];
    // Cubes: compact full squares of a cube's size.
    let mut cubes: Vec<(usize, usize)> = vec![];
    for (ci, (_, size, top, _)) in priors.cubes.iter().enumerate() {
        let s = model.pixels_per_metre(*top);
        for (ri, r) in regions.iter().enumerate() {
            let (l, w) = r.sides();
            if !r.border
                && r.rectangularity > 0.8
                && r.convexity > 0.7
                && near(l, size[0].max(size[1]) * s, 0.3)
                && near(w, size[0].min(size[1]) * s, 0.3)
            {
                cubes.push((ci, ri));
            }
        }
    }
    let mut used = vec![false; priors.cubes.len()];
    let mut taken: Vec<usize> = vec![];
    // Nearest prior first (identical cubes cannot be told apart by sight).
    let mut pairs: Vec<(f64, usize, usize, Extent)> = cubes
        .iter()
        .map(|&(ci, ri)| {
            let r = &regions[ri];
            let (_, size, top, at) = priors.cubes[ci];
            let e = world_rect(img, model, r, top)
                .footprint(model, top, top - size[2])
                .extent();
            let c = [(e.xmin + e.xmax) / 2.0, (e.ymin + e.ymax) / 2.0];
            ((c[0] - at[0]).hypot(c[1] - at[1]), ci, ri, e)
        })
        .collect();
    pairs.sort_by(|a, b| a.0.total_cmp(&b.0));
    for (_, ci, ri, e) in pairs {
        if used[ci] || taken.contains(&ri) {
            continue;
        }
        used[ci] = true;
        taken.push(ri);
        let r = &regions[ri];
        let (obj, _, top, _) = priors.cubes[ci];
        out.push(Detection {
            name: domain.name(obj).to_string(),
            object: obj,
            class: Class::Cube,
            extent: e,
            z: top,
            corners: r.corners(),
            parts: vec![],
            hook: None,
            margin: None,
            pose: None,
        });
    }
    out
}

/// The handles of the tool candidates among the regions (on the plane of
/// the handles' tops at `top`), each with its region, found once.
fn find_handles(
    img: Views<'_>,
    regions: &[Region],
    model: &CameraModel,
    top: f64,
    shape: HandleShape,
) -> Vec<(WRect, usize)> {
    let (hl, hw) = (shape.length, shape.width);
    let s = model.pixels_per_metre(top);
    let mut handles: Vec<(WRect, usize)> = vec![];
    for (ri, r) in regions.iter().enumerate() {
        // An L of the handle's length, or a piece of one that noise
        // cut off (its handle is then followed along the image).
        let (l, w) = r.sides();
        if r.border || l < 0.3 * hl * s || l > 1.2 * hl * s || w < 0.5 * hw * s || w > 0.8 * l {
            continue;
        }
        let mut split = split_tool(img, r, ri, model, top, shape, false);
        if split.is_empty() {
            split = split_tool(img, r, ri, model, top, shape, true);
        }
        for (h, ri) in split {
            // Pieces of one handle find it more than once.
            let dup = handles
                .iter()
                .any(|(o, _): &(WRect, usize)| o.centre_distance(&h) < hw);
            if !dup {
                handles.push((h, ri));
            }
        }
    }
    handles
}

/// Names the seen tools: each of the scene's tools tried at each seen
/// handle, the other handles masked; then again with the other tools'
/// hooks as first named masked too (a neighbour's hook that points at this
/// handle is not this tool's). Sets each seen tool's templates and gives
/// the index in `priors.tools` each is named.
fn name_tools(
    (raw, img): (&GrayImage, Views<'_>),
    model: &CameraModel,
    (top, height): (f64, f64),
    priors: &Priors,
    seen: &mut [ToolSeen],
) -> Vec<Option<usize>> {
    let mut names = vec![];
    let measured = |t: &ToolSeen| vec![t.measured.map_or(t.handle_rect, |h| h.rect)];
    let mut hooks: Vec<Vec<WRect>> = seen.iter().map(measured).collect();
    // What each tool's handle length misses at each seen handle, beyond
    // the nearest tool's: a template pays it (the same in both passes).
    let misses: Vec<Vec<f64>> = seen
        .iter()
        .map(|t| {
            let miss: Vec<f64> = priors
                .tools
                .iter()
                .map(|p| super::handle_miss(model, top, &t.handle_rect, p))
                .collect();
            let least = miss.iter().copied().fold(f64::INFINITY, f64::min);
            miss.iter().map(|m| m - least).collect()
        })
        .collect();
    for _ in 0..2 {
        for k in 0..seen.len() {
            let masks: Vec<WRect> = seen
                .iter()
                .zip(&hooks)
                .enumerate()
                .filter(|&(j, _)| j != k)
                .flat_map(|(_, (o, h))| std::iter::once(o.silhouette).chain(h.iter().copied()))
                .collect();
            let t = &seen[k];
            let templates = priors
                .tools
                .iter()
                .zip(&misses[k])
                .map(|(p, miss)| {
                    let at = (t.silhouette, t.handle_rect);
                    let mut tpl =
                        template((raw, img.0), model, (top, height), at, t.levels, p, &masks);
                    tpl.score -= miss;
                    tpl
                })
                .collect();
            seen[k].templates = templates;
        }
        names = assign(seen, &priors.tools);
        hooks = seen
            .iter()
            .zip(&names)
            .map(|(t, n)| {
                n.map_or(measured(t), |j| {
                    t.templates[j].parts.iter().flatten().copied().collect()
                })
            })
            .collect();
    }
    names
}

/// The tools seen (their handles, each hook fitted with the other handles
/// masked: a hook ends short of its neighbour's handle), and the index in
/// `priors.tools` each is named.
fn seen_tools(
    raw: &GrayImage,
    img: Views<'_>,
    regions: &[Region],
    model: &CameraModel,
    priors: &Priors,
) -> (Vec<ToolSeen>, Vec<Option<usize>>) {
    let mut seen = vec![];
    let Some(first) = priors.tools.first() else {
        return (seen, vec![]);
    };
    let top = first.top;
    // Handles of each length and width the scene's tools have (once each:
    // one found for two shapes is kept for the first).
    let mut handles: Vec<(WRect, usize)> = vec![];
    let mut shapes: Vec<(f64, f64)> = vec![];
    for t in &priors.tools {
        let shape = (t.handle.1.length, t.handle.1.width);
        if shapes
            .iter()
            .any(|s| (s.0 - shape.0).abs() < 1e-3 && (s.1 - shape.1).abs() < 1e-3)
        {
            continue;
        }
        shapes.push(shape);
        let found = find_handles(
            img,
            regions,
            model,
            top,
            HandleShape {
                length: shape.0,
                width: shape.1,
            },
        );
        for (h, ri) in found {
            if !handles
                .iter()
                .any(|(o, _)| o.centre_distance(&h) < shape.1 && o.holds(centre(&h), 0.0))
            {
                handles.push((h, ri));
            }
        }
    }
    // The hooks, each fitted with the other handles masked (a hook
    // ends short of its neighbour's handle).
    let limits = HookLimits::of(&priors.tools);
    let height = first.handle.1.height;
    for (k, &(h, ri)) in handles.iter().enumerate() {
        let others: Vec<WRect> = handles
            .iter()
            .enumerate()
            .filter(|&(j, _)| j != k)
            .map(|(_, o)| o.0)
            .collect();
        if let Some(t) = tool_seen(img, model, top, height, limits, h, &others) {
            seen.push(ToolSeen { region: ri, ..t });
        }
    }
    let names = name_tools((raw, img), model, (top, height), priors, &mut seen);
    (seen, names)
}

/// The centre of a rectangle.
pub(super) fn centre(r: &WRect) -> [f64; 2] {
    let (u, v) = (r.u, [-r.u[1], r.u[0]]);
    let (s, t) = ((r.s[0] + r.s[1]) / 2.0, (r.t[0] + r.t[1]) / 2.0);
    [s * u[0] + t * v[0], s * u[1] + t * v[1]]
}

/// How far (in the templates' units: pixels of darkness) a named tool's
/// template must score above every other tool's at its handle for the
/// name to be trusted; below it the tool is reported as uncertain and left
/// out of the state (never a silent wrong name).
pub const MIN_MARGIN: f64 = 2.0;

/// The tools: L shapes of a handle's length, named after the scene's tools
/// by templates, each with its handle's and hook's extents.
pub(super) fn detect_tools(f: &Frame<'_>) -> Vec<Detection> {
    let Frame {
        raw,
        img,
        regions,
        model,
        priors,
        domain,
        ..
    } = *f;
    let mut out = vec![];
    let (seen, names) = seen_tools(raw, img, regions, model, priors);
    for (k, t) in seen.iter().enumerate() {
        let Some(ti) = names[k] else {
            out.push(Detection {
                name: String::new(),
                object: faber_ir::ir::Symbol(u32::MAX),
                class: Class::Unnamed,
                extent: t.handle_rect.extent(),
                z: t.z,
                corners: regions[t.region].corners(),
                parts: vec![],
                hook: t.measured.map(|h| h.hook),
                margin: None,
                pose: None,
            });
            continue;
        };
        let p = &priors.tools[ti];
        let margin = naming_margin(&seen, &names, k);
        if !p.simple {
            let tpl = t.templates[ti];
            let mut parts = vec![(p.handle.0, t.handle_rect.extent())];
            let mut extent = t.handle_rect.extent();
            for ((object, _, _), r) in p.parts[1..].iter().zip(tpl.parts.iter()) {
                let Some(r) = r else { break };
                let e = measured_part(img, model, t.z, r);
                extent = union(extent, e);
                parts.push((*object, e));
            }
            out.push(Detection {
                name: domain.name(p.name).to_string(),
                object: p.name,
                class: Class::Tool,
                extent,
                z: t.z,
                corners: regions[t.region].corners(),
                parts,
                hook: None,
                margin: Some(margin),
                pose: Some(t.handle_rect.tool_pose(tpl.high_end, t.z)),
            });
            continue;
        }
        // The hook as measured where it agrees with the named tool's;
        // otherwise (noise cut it short, or a neighbour's hook drew it on)
        // the tool's hook placed at the measured handle.
        let tpl = t.templates[ti];
        let hook = match t.measured {
            Some(h)
                if h.hook.side == p.side
                    && h.high_end == tpl.high_end
                    && (h.hook.reach - p.hook.1.length).abs() <= HOOK_TOLERANCE
                    && (h.hook.thickness - p.hook.1.width).abs() <= HOOK_TOLERANCE =>
            {
                h.rect.extent()
            }
            _ => tpl.hook.extent(),
        };
        out.push(Detection {
            name: domain.name(p.name).to_string(),
            object: p.name,
            class: Class::Tool,
            extent: union(t.handle_rect.extent(), hook),
            z: t.z,
            corners: regions[t.region].corners(),
            parts: vec![(p.handle.0, t.handle_rect.extent()), (p.hook.0, hook)],
            hook: t.measured.map(|h| h.hook),
            margin: Some(margin),
            pose: Some(t.handle_rect.tool_pose(tpl.high_end, t.z)),
        });
    }
    out
}

/// How much better the naming of seen tool `k` scores than its best
/// alternative by one change: naming it after a tool that names nothing
/// seen (its template's score against the named one's), or swapping names
/// with another seen tool (the two templates' scores against the swapped
/// ones'). In the templates' units (pixels of darkness); infinite when no
/// other tool could take its name.
fn naming_margin(seen: &[ToolSeen], names: &[Option<usize>], k: usize) -> f64 {
    let Some(j) = names[k] else {
        return f64::NEG_INFINITY;
    };
    let score = |a: usize, b: usize| seen[a].templates[b].score;
    let used: Vec<usize> = names.iter().flatten().copied().collect();
    let mut margin = f64::INFINITY;
    for i in 0..seen[k].templates.len() {
        if i != j && !used.contains(&i) {
            margin = margin.min(score(k, j) - score(k, i));
        }
    }
    for (o, n) in names.iter().enumerate() {
        if let (true, Some(i)) = (o != k, *n) {
            let kept = score(k, j) + score(o, i);
            let swapped = score(k, i) + score(o, j);
            margin = margin.min(kept - swapped);
        }
    }
    margin
}

/// A part's extent: its template's footprint (the definition's box at the
/// seen handle) with each side moved onto the image's edge where one lies
/// within a pixel and a half of it (a side with no clear edge, or one
/// drawn onto a neighbour's, stays where the definition puts it).
fn measured_part(img: Views<'_>, model: &CameraModel, z: f64, r: &WRect) -> Extent {
    let fine = super::refine(img, model, z, *r, [true; 4]);
    let m = 1.0 / model.pixels_per_metre(z);
    let keep = |a: f64, b: f64| if (a - b).abs() <= 1.5 * m { a } else { b };
    WRect {
        u: r.u,
        s: [keep(fine.s[0], r.s[0]), keep(fine.s[1], r.s[1])],
        t: [keep(fine.t[0], r.t[0]), keep(fine.t[1], r.t[1])],
    }
    .extent()
}

#[cfg(test)]
mod tests {
    //! Each detector on a synthetic overhead view drawn by hand: a table
    //! (0.6 m × 0.44 m, top at z = 0) under a camera 0.8 m above its
    //! centre (320 × 240 pixels, 50°: about 2.3 mm a pixel on the table),
    //! with a tube (two bright walls 0.012 m thick), a bright cube
    //! (0.04 m) and a dark L-shaped tool (a 0.2 m handle, a hook reaching
    //! 0.04 m right at its back end) on it; and the same view without each
    //! object.

    use super::super::{
        CANNY_HIGH, CANNY_LOW, Priors, REGION_SMOOTHING, Region, SMOOTHING, regions,
    };
    use super::*;
    use crate::camera::shades;
    use faber_ir::ir::{Attachment, Bar, Camera, Part, Placement, Scene, Shape, Symbol, ToolDef};
    use faber_ir::roles::{Role, with_role};
    use imageproc::edges::canny;
    use imageproc::filter::gaussian_blur_f32;

    /// How far (metres) a detected side may lie from the drawn one: about
    /// a pixel (2.3 mm on the table, 2.2 mm on the tube's top).
    const TOL: f64 = 0.0025;

    /// The camera of the synthetic views.
    fn camera() -> Camera {
        Camera {
            name: Symbol(0),
            position: [0.0, 0.0, 0.8],
            resolution: [320, 240],
            noise: None,
            fov: 50.0,
        }
    }

    /// A solid drawn in the view: its box (`[xmin, ymin, xmax, ymax]`, its
    /// bottom and top z) and its shade.
    #[derive(Clone, Copy)]
    struct Solid {
        rect: [f64; 4],
        z: [f64; 2],
        shade: f32,
    }

    /// The table's box.
    const TABLE: Solid = Solid {
        rect: [-0.3, -0.22, 0.3, 0.22],
        z: [-0.04, 0.0],
        shade: shades::TABLE,
    };
    /// The tube's outer box (its walls run along y).
    const TUBE: [f64; 4] = [-0.21, -0.01, -0.11, 0.13];
    /// The tube's wall thickness.
    const WALL: f64 = 0.012;
    /// The cube's box.
    const CUBE: Solid = Solid {
        rect: [0.14, 0.08, 0.18, 0.12],
        z: [0.0, 0.04],
        shade: shades::CUBE,
    };
    /// The tool's handle (along y, its back end at high y).
    const HANDLE: Solid = Solid {
        rect: [-0.01, -0.19, 0.01, 0.01],
        z: [0.0, 0.02],
        shade: shades::TOOL,
    };
    /// The tool's hook: flush with the handle's back end, to its right.
    const HOOK: Solid = Solid {
        rect: [0.01, -0.01, 0.05, 0.01],
        z: [0.0, 0.02],
        shade: shades::TOOL,
    };

    /// The tube's two walls.
    fn walls() -> [Solid; 2] {
        let [x0, y0, x1, y1] = TUBE;
        let wall = |a: f64, b: f64| Solid {
            rect: [a, y0, b, y1],
            z: [0.0, 0.04],
            shade: shades::TUBE,
        };
        [wall(x0, x0 + WALL), wall(x1 - WALL, x1)]
    }

    /// What the camera sees of `solids` over a black floor: each pixel the
    /// shade of the solid its ray (through the pixel's centre) meets
    /// highest, without noise.
    fn draw(solids: &[Solid]) -> GrayImage {
        let cam = camera();
        let model = CameraModel::new(&cam).expect("model");
        let [w, h] = cam.resolution;
        GrayImage::from_fn(w, h, |i, j| {
            let p = [f64::from(i) + 0.5, f64::from(j) + 0.5];
            // The ray's (x, y) is c + k (cz − z): linear in d = cz − z.
            let c = model.centre;
            let k = [
                (p[0] - model.size[0] / 2.0) / model.focal,
                -(p[1] - model.size[1] / 2.0) / model.focal,
            ];
            let mut best = (f64::NEG_INFINITY, shades::BACKGROUND);
            for s in solids {
                let (mut lo, mut hi) = (c[2] - s.z[1], c[2] - s.z[0]);
                for a in 0..2 {
                    let (min, max) = (s.rect[a], s.rect[a + 2]);
                    if k[a] == 0.0 {
                        if c[a] < min || c[a] > max {
                            hi = f64::NEG_INFINITY;
                        }
                        continue;
                    }
                    let (d0, d1) = ((min - c[a]) / k[a], (max - c[a]) / k[a]);
                    lo = lo.max(d0.min(d1));
                    hi = hi.min(d0.max(d1));
                }
                if lo <= hi && c[2] - lo > best.0 {
                    best = (c[2] - lo, s.shade);
                }
            }
            image::Luma([(best.1 * 255.0).round() as u8])
        })
    }

    /// The view of the table with every object but those `without` names.
    fn view(without: &[Class]) -> GrayImage {
        let mut solids = vec![];
        if !without.contains(&Class::Table) {
            solids.push(TABLE);
        }
        if !without.contains(&Class::Tube) {
            solids.extend(walls());
        }
        if !without.contains(&Class::Cube) {
            solids.push(CUBE);
        }
        if !without.contains(&Class::Tool) {
            solids.extend([HANDLE, HOOK]);
        }
        draw(&solids)
    }

    /// A box placement.
    fn placement(
        object: Symbol,
        position: [f64; 3],
        size: Option<[f64; 3]>,
        shape: Shape,
    ) -> Placement {
        Placement {
            object,
            position,
            size,
            yaw: 0.0,
            shape,
            mass: None,
            friction: 1.0,
            restitution: 0.0,
        }
    }

    /// The domain and scene of the synthetic views: a table, a tube, a
    /// cube and a tool of two parts, a handle and a hook.
    fn world() -> (Domain, Scene) {
        let mut d = Domain::default();
        let mut sym = |n: &str| d.symbols.intern(n);
        // Names unlike any shipped domain's: the detectors go by shape and
        // by the scene's definitions, and the tests by roles.
        let (bench, tube, cube, tool) =
            (sym("surface"), sym("channel"), sym("block"), sym("tool_a"));
        let (handle, hook) = (sym("tool_a_shaft"), sym("tool_a_tip"));
        let (back, right, right_angle) = (sym("back"), sym("right"), sym("right_angle"));
        let part = |name: Symbol, object: Symbol, length: f64, width: f64| Part {
            name,
            object,
            bar: Bar {
                length,
                width,
                height: 0.02,
            },
            attachment: None,
        };
        d.tools.push(ToolDef {
            name: tool,
            family: None,
            parts: vec![
                part(handle, handle, 0.2, 0.02),
                Part {
                    attachment: Some(Attachment {
                        to: 0,
                        end: back,
                        offset: 0.0,
                        side: Some(right),
                        angle: right_angle,
                        degrees: 90.0,
                        lean: None,
                    }),
                    ..part(hook, hook, 0.04, 0.02)
                },
            ],
            facts: vec![],
            span: None,
        });
        let [tx0, ty0, tx1, ty1] = TUBE;
        let centre = |r: [f64; 4], z: f64| [(r[0] + r[2]) / 2.0, (r[1] + r[3]) / 2.0, z];
        let scene = Scene {
            name: d.symbols.intern("synthetic"),
            robot: None,
            camera: Some(camera()),
            placements: vec![
                placement(
                    bench,
                    centre(TABLE.rect, -0.02),
                    Some([0.6, 0.44, 0.04]),
                    Shape::Box,
                ),
                placement(
                    tube,
                    centre(TUBE, 0.02),
                    Some([tx1 - tx0, ty1 - ty0, 0.04]),
                    Shape::Tube { wall: WALL },
                ),
                placement(cube, centre(CUBE.rect, 0.02), Some([0.04; 3]), Shape::Box),
                placement(tool, [0.0, -0.09, 0.01], None, Shape::Tool),
            ],
            friction: 1.0,
            restitution: 0.0,
            span: None,
        };
        (d, scene)
    }

    /// Everything a detector is given for a view: the raw image, its two
    /// smoothed images, its regions, the camera model and the priors.
    struct Input {
        raw: GrayImage,
        smooth: GrayImage,
        level: GrayImage,
        regions: Vec<Region>,
        model: CameraModel,
        priors: Priors,
        domain: Domain,
        scene: Scene,
    }

    impl Input {
        /// The input for a view, as [`super::super::perceive`] makes it.
        fn of(raw: GrayImage) -> Input {
            let (domain, scene) = world();
            let smooth = gaussian_blur_f32(&raw, SMOOTHING);
            let edges = canny(&smooth, CANNY_LOW, CANNY_HIGH);
            let level = gaussian_blur_f32(&raw, REGION_SMOOTHING);
            let regions = regions(&edges, &smooth);
            Input {
                raw,
                smooth,
                level,
                regions,
                model: CameraModel::new(&camera()).expect("model"),
                priors: Priors::of(&domain, &scene),
                domain,
                scene,
            }
        }

        /// The images a detector reads.
        fn views(&self) -> Views<'_> {
            (&self.smooth, &self.level)
        }

        /// The detectors' view of it.
        fn frame(&self) -> Frame<'_> {
            Frame {
                raw: &self.raw,
                img: (&self.smooth, &self.level),
                regions: &self.regions,
                model: &self.model,
                priors: &self.priors,
                domain: &self.domain,
            }
        }

        /// What [`detect_table`] finds.
        fn table(&self) -> Option<Detection> {
            detect_table(&self.frame())
        }

        /// What [`detect_tube`] finds.
        fn tube(&self) -> Option<Detection> {
            detect_tube(&self.frame())
        }

        /// What [`detect_cubes`] finds.
        fn cubes(&self) -> Vec<Detection> {
            detect_cubes(&self.frame())
        }

        /// What [`detect_tools`] finds.
        fn tools(&self) -> Vec<Detection> {
            detect_tools(&self.frame())
        }

        /// The one object of the scene with `role`.
        fn of_role(&self, role: Role) -> Symbol {
            let found = with_role(&self.domain, &self.scene, role);
            assert_eq!(found.len(), 1, "{role:?}: {found:?}");
            found[0]
        }

        /// The name of the one object with `role`.
        fn name_of(&self, role: Role) -> String {
            self.domain.name(self.of_role(role)).to_string()
        }

        /// The parts of the scene's tool, as its definition lists them.
        fn parts(&self) -> Vec<Symbol> {
            let tool = self.of_role(Role::Tool);
            let def = self.domain.tools.iter().find(|t| t.name == tool);
            def.map(|t| t.parts.iter().map(|p| p.object).collect())
                .unwrap_or_default()
        }
    }

    /// Asserts that an extent is `want` (`[xmin, ymin, xmax, ymax]`) to
    /// within [`TOL`] on every side.
    #[track_caller]
    fn assert_extent(e: Extent, want: [f64; 4]) {
        let got = [e.xmin, e.ymin, e.xmax, e.ymax];
        for (g, w) in got.iter().zip(want) {
            assert!((g - w).abs() <= TOL, "extent {got:?}, want {want:?}");
        }
    }

    #[test]
    fn the_table_is_found_by_its_border() {
        let input = Input::of(view(&[]));
        let d = input.table().expect("the table");
        assert_eq!(d.class, Class::Table);
        assert_eq!(d.object, input.of_role(Role::Table));
        assert_eq!(d.name, input.name_of(Role::Table));
        assert_eq!(d.z, 0.0);
        assert_extent(d.extent, TABLE.rect);
        assert!(d.parts.is_empty() && d.hook.is_none());
    }

    #[test]
    fn no_table_is_found_without_one_or_across_the_views_edge() {
        assert_eq!(Input::of(view(&[Class::Table])).table(), None);
        // Moved 8 cm right, the table's right edge lies 7 mm beyond the
        // view: its region is still of its size (to 10 %) but touches the
        // border, so its extent is not known.
        let [x0, y0, x1, y1] = TABLE.rect;
        let moved = Solid {
            rect: [x0 + 0.08, y0, x1 + 0.08, y1],
            ..TABLE
        };
        assert_eq!(Input::of(draw(&[moved])).table(), None);
    }

    #[test]
    fn the_tube_is_found_as_its_two_walls() {
        let input = Input::of(view(&[]));
        let (_, size, wall, top) = input.priors.tube.expect("a tube prior");
        let (img, r, m) = (input.views(), &input.regions, &input.model);
        let found = tube_walls(img, r, m, (size, wall, top));
        assert_eq!(found.len(), 2, "{found:?}");
        for ((e, u), w) in found.iter().zip(walls()) {
            assert_extent(*e, w.rect);
            assert!(u[1].abs() > 0.999, "a wall along y: {u:?}");
        }
        let d = input.tube().expect("the tube");
        assert_eq!(d.class, Class::Tube);
        assert_eq!(d.object, input.of_role(Role::Tube));
        assert_eq!(d.z, 0.04);
        assert_extent(d.extent, TUBE);
        assert!(d.parts.is_empty() && d.hook.is_none());
    }

    #[test]
    fn the_tube_is_found_from_one_wall_and_its_twin_on_the_image() {
        // The right wall cut by 8 mm gaps into six pieces, each shorter
        // than a fifth of the tube (too short to be a piece of a wall):
        // only the left wall is found, and its twin beside it on the image.
        let [left, right] = walls();
        let [x0, y0, x1, y1] = right.rect;
        let (n, gap) = (6, 0.008);
        let len = (y1 - y0 - gap * f64::from(n - 1)) / f64::from(n);
        let mut solids = vec![TABLE, left];
        solids.extend((0..n).map(|i| {
            let a = y0 + f64::from(i) * (len + gap);
            Solid {
                rect: [x0, a, x1, a + len],
                ..right
            }
        }));
        let input = Input::of(draw(&solids));
        let (_, size, wall, top) = input.priors.tube.expect("a tube prior");
        let (img, r, m) = (input.views(), &input.regions, &input.model);
        let found = tube_walls(img, r, m, (size, wall, top));
        assert_eq!(found.len(), 1, "{found:?}");
        assert_extent(found[0].0, left.rect);
        let d = input.tube().expect("the tube");
        assert_eq!(d.class, Class::Tube);
        assert_extent(d.extent, TUBE);
    }

    #[test]
    fn no_tube_is_found_without_one() {
        assert_eq!(Input::of(view(&[Class::Tube])).tube(), None);
        // One wall alone is no tube.
        assert_eq!(Input::of(draw(&[TABLE, walls()[0]])).tube(), None);
    }

    #[test]
    fn the_cube_is_found_as_a_square_of_its_size() {
        let input = Input::of(view(&[]));
        let found = input.cubes();
        assert_eq!(found.len(), 1, "{found:?}");
        let d = &found[0];
        assert_eq!(d.class, Class::Cube);
        assert_eq!(d.object, input.of_role(Role::Cube));
        assert_eq!(d.z, 0.04);
        assert_extent(d.extent, CUBE.rect);
    }

    #[test]
    fn each_cube_is_named_after_the_nearest_of_the_scene() {
        // A second cube of the same size, 20 cm nearer the robot; its
        // prior (placed 1 cm off) comes first, so naming in order would
        // give it the first region found (the image's top row: the far
        // cube).
        let [x0, y0, x1, y1] = CUBE.rect;
        let near_cube = Solid {
            rect: [x0, y0 - 0.2, x1, y1 - 0.2],
            ..CUBE
        };
        let mut solids = vec![TABLE, CUBE, near_cube];
        solids.extend(walls());
        let mut input = Input::of(draw(&solids));
        let other = input.domain.symbols.intern("block_b");
        let prior = (other, [0.04; 3], 0.04, [0.15, -0.09]);
        input.priors.cubes.insert(0, prior);
        let found = input.cubes();
        assert_eq!(found.len(), 2, "{found:?}");
        for d in &found {
            assert_eq!(d.class, Class::Cube);
            if d.object == other {
                assert_eq!(d.name, "block_b");
                assert_extent(d.extent, near_cube.rect);
            } else {
                assert_eq!(d.object, input.of_role(Role::Cube));
                assert_extent(d.extent, CUBE.rect);
            }
        }
        assert_ne!(found[0].object, found[1].object);
    }

    #[test]
    fn no_cube_is_found_without_one() {
        assert_eq!(Input::of(view(&[Class::Cube])).cubes(), vec![]);
    }

    #[test]
    fn the_tool_is_found_and_named_with_its_parts() {
        let input = Input::of(view(&[]));
        let found = input.tools();
        assert_eq!(found.len(), 1, "{found:?}");
        let d = &found[0];
        assert_eq!(d.class, Class::Tool);
        assert_eq!(d.object, input.of_role(Role::Tool));
        assert_eq!(d.name, input.name_of(Role::Tool));
        assert_eq!(d.z, 0.02);
        assert_extent(d.extent, [-0.01, -0.19, 0.05, 0.01]);
        let parts: Vec<Symbol> = d.parts.iter().map(|p| p.0).collect();
        assert_eq!(parts, input.parts());
        assert_eq!(parts.len(), 2, "a handle and a hook");
        assert_extent(d.parts[0].1, HANDLE.rect);
        assert_extent(d.parts[1].1, HOOK.rect);
        let hook = d.hook.expect("a measured hook");
        assert_eq!(hook.side, 1);
        assert!((hook.reach - 0.04).abs() <= TOL, "{hook:?}");
        assert!((hook.thickness - 0.02).abs() <= TOL, "{hook:?}");
    }

    #[test]
    fn a_hook_unlike_the_tools_is_the_tools_placed_at_the_handle() {
        // The hook drawn 1 cm longer than the tool's (beyond the 6 mm a
        // measured hook may differ by): the tool is still named, its hook
        // reported as measured, and its hook part is the tool's own hook
        // at the measured handle.
        let [x0, y0, x1, y1] = HOOK.rect;
        let long = Solid {
            rect: [x0, y0, x1 + 0.01, y1],
            ..HOOK
        };
        let input = Input::of(draw(&[TABLE, HANDLE, long]));
        let found = input.tools();
        assert_eq!(found.len(), 1, "{found:?}");
        let d = &found[0];
        assert_eq!(d.object, input.of_role(Role::Tool));
        let hook = d.hook.expect("a measured hook");
        assert!((hook.reach - 0.05).abs() <= TOL, "{hook:?}");
        assert_extent(d.parts[1].1, HOOK.rect);
        assert_extent(d.extent, [-0.01, -0.19, 0.05, 0.01]);
    }

    #[test]
    fn no_tool_is_found_without_one() {
        assert_eq!(Input::of(view(&[Class::Tool])).tools(), vec![]);
    }

    #[test]
    fn classify_runs_the_detectors_in_order() {
        let input = Input::of(view(&[]));
        let found = super::super::classify(&input.frame());
        let classes: Vec<Class> = found.iter().map(|d| d.class).collect();
        assert_eq!(
            classes,
            [Class::Table, Class::Tube, Class::Cube, Class::Tool]
        );
        let mut each = vec![];
        each.extend(input.table());
        each.extend(input.tube());
        each.extend(input.cubes());
        each.extend(input.tools());
        assert_eq!(found, each);
    }
}
