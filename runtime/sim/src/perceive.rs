//! Perception: the paper's algorithm 4 (section 5.2) on an overhead view.
//!
//! 1. Gaussian smoothing, then Canny edges (imageproc).
//! 2. Regions: the pixels enclosed by edges, grown from seeds over
//!    4-connected non-edge pixels whose smoothed intensity stays near the
//!    region's mean (so a gap in an edge line does not join two objects of
//!    different shades: touching objects come apart).
//! 3. The outer contour of each region (`imageproc::contours::find_contours`)
//!    and its geometric features: the minimum-area rectangle
//!    (`min_area_rect`, refined over the convex hull's edges), its long and
//!    short sides, the rectangularity (area over rectangle area), the
//!    convexity (area over hull area) and the perimeter.
//! 4. Each region is classified by its shape, not its intensity: a cube is
//!    a compact, convex, full square of the cube's size; a tube wall a long,
//!    thin, full rectangle of the wall's thickness and at least half the
//!    tube's length (the tube
//!    seen from above is two such strips, its open channel between them; its
//!    extent is their union, the tube's outer box); a tool candidate a
//!    region at least a handle wide and a third of a handle long or more
//!    (an L, a bare handle whose hook noise cut off, a piece of a broken
//!    handle, or two tools whose regions merged); the table the large
//!    rectangle of the table's size.
//! 5. A tool candidate's handles are its strips of full one-pixel bins
//!    across its long axis (the direction of the region's axis, its hull's
//!    long edges, or every 2° when those find none, whose profile across
//!    is most concentrated); each is then fitted on the smoothed image,
//!    not on the region: its direction by turning it to where the profile
//!    across it has the sharpest two edges, its sides at those edges, its
//!    ends where its summed darkness along it peaks; it is a handle only if
//!    its length is the handle's. Its hook is measured beside it: in a
//!    window at each end on each side, the rectangle of cells touching the
//!    handle whose darkness (between the table's level and the tool's)
//!    sums highest, the other handles masked and a gap of three columns
//!    ending it.
//!    **Naming by templates.** Every tool of the scene is then tried at
//!    every handle: its hook as its definition gives it (size, end, side),
//!    slid up to three pixels along the handle, scored on the raw image as
//!    a log-likelihood ratio against bare table, with the other handles
//!    and the other tools' hooks masked (twice: the second time with the
//!    hooks as first named) and cells hidden by a brighter, taller object
//!    counting as nothing. The best overall assignment of handles to the
//!    scene's tools (dynamic programming over the tools used) names them.
//!    A named tool's hook is the measured one where that agrees with the
//!    tool's to 6 mm, and otherwise the tool's hook placed at the measured
//!    handle (its size a prior from the scene, its position measured).
//!    **The tube's walls** are the pair of long bright strips whose union
//!    is nearest the tube's size; when noise broke one wall into pieces too
//!    short to find, its twin is looked for on the image beside the whole
//!    one, at the tube's width on either side, by the same kind of score.
//!
//! 6. Every side of a rectangle found is moved onto the image's edge to a
//!    fraction of a pixel: the intensity profile across the side, averaged
//!    along it, and the centroid of its gradient's peak.
//! 7. The camera sees the side faces that look toward it, so a silhouette
//!    is larger than the top face: each side of the silhouette whose face
//!    the camera sees is the box's bottom edge, and is moved back onto the
//!    footprint with the box's known height.
//!
//! Pixels become world coordinates through the camera model
//! ([`CameraModel::unproject`]) on the plane of each object's top face.
//! Those heights are priors from the scene, not measured: a cube's top is
//! its placement's z plus half its size z, the tube's likewise, a tool's is
//! its handle's top (placement z plus half the handle's height) and the
//! table's is z = 0. The scene also gives the sizes used to recognise and
//! name objects; every position is measured from the image.
//!
//! The table's extent is measured from its visible border (the outer
//! contour of its region), and only reported when the table lies wholly in
//! view (its region does not touch the image border).

use crate::camera::CameraModel;
use faber_ir::ir::{Bar, Camera, Domain, Extent, PartPose, Scene, Shape, State, Symbol};
use image::GrayImage;
use imageproc::contours::{BorderType, find_contours};
use imageproc::edges::canny;
use imageproc::filter::gaussian_blur_f32;
use imageproc::geometry::{convex_hull, min_area_rect};
use imageproc::point::Point;

mod detect;

/// The standard deviation of the smoothing before Canny (pixels; Canny
/// smooths again with σ = 1.4).
pub const SMOOTHING: f32 = 1.2;
/// Canny's hysteresis thresholds (Sobel gradient magnitude).
pub const CANNY_LOW: f32 = 30.0;
/// See [`CANNY_LOW`].
pub const CANNY_HIGH: f32 = 70.0;
/// The smoothing of the image whose intensities regions are grown on.
const REGION_SMOOTHING: f32 = 2.0;
/// How far (8-bit levels) a pixel may lie from its region's mean.
const REGION_SPREAD: f32 = 36.0;
/// Regions with fewer pixels are noise.
const MIN_PIXELS: usize = 12;
/// How far the true outline lies outside the outermost region pixel's
/// centre (pixels): half a pixel, plus the edge line the region stops at.
pub const INFLATE: f64 = 1.5;

pub use faber_ir::roles::{Role, roles};

/// The class of a detection.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Class {
    /// The table.
    Table,
    /// The tube (both walls).
    Tube,
    /// A cube.
    Cube,
    /// A tool (its handle and attached parts).
    Tool,
    /// A tool's handle that no tool of the scene could be named for.
    Unnamed,
}

/// What a tool's hook measures.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Hook {
    /// How far it reaches out from the handle's side (metres).
    pub reach: f64,
    /// Its size along the handle (metres).
    pub thickness: f64,
    /// +1 right of the handle, −1 left, looking toward the hook's end.
    pub side: i8,
}

/// One object found in the image.
#[derive(Debug, Clone, PartialEq)]
pub struct Detection {
    /// The object's name (a tool's name for a tool).
    pub name: String,
    /// The object's symbol.
    pub object: Symbol,
    /// Its class.
    pub class: Class,
    /// Its extent in the world (for a tool, of the whole tool).
    pub extent: Extent,
    /// The height of the plane it was back-projected onto (its top).
    pub z: f64,
    /// The corners of its minimum-area rectangle in the image (pixels; for
    /// the tube, of the union's box).
    pub corners: [[f64; 2]; 4],
    /// A tool's parts with their extents (empty for other classes).
    pub parts: Vec<(Symbol, Extent)>,
    /// A tool's hook as measured.
    pub hook: Option<Hook>,
    /// A named tool's margin: how far its template scored above every
    /// other tool's at its handle (pixels of darkness); below
    /// [`MIN_MARGIN`] the name is uncertain.
    pub margin: Option<f64>,
    /// A named tool's pose in the plane ([`ToolPose`]), as its handle and
    /// its template's end tell it (`None` for other classes).
    pub pose: Option<ToolPose>,
}

/// Where a tool seen lies: its frame (the handle's centre, +y toward the
/// handle's back end, where the definition attaches its parts) in the
/// plane.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct ToolPose {
    /// The handle's centre (metres).
    pub x: f64,
    /// See `x`.
    pub y: f64,
    /// The tool frame's yaw about +z (degrees; 0 when its +y is the
    /// world's).
    pub yaw: f64,
    /// The height of the handle's top the image was read on (a prior, as
    /// for every object: see the module documentation).
    pub top: f64,
}

pub use detect::MIN_MARGIN;

/// What perception found.
#[derive(Debug, Clone, PartialEq)]
pub struct Perceived {
    /// The primitive state (named after the scene): the table, the tube,
    /// the cubes and the tools' parts that were found, in that order.
    pub state: State,
    /// Every detection.
    pub detections: Vec<Detection>,
    /// What perception could not be sure of, in words: a handle no tool
    /// of the scene could be named for, a tool named with a margin below
    /// [`MIN_MARGIN`] (left out of the state), a tool of the scene not
    /// found.
    pub warnings: Vec<String>,
}

/// Why perception failed.
#[derive(Debug, Clone, PartialEq)]
pub enum PerceptionError {
    /// The camera has no pinhole model (empty resolution or a field of
    /// view not strictly between 0 and 180 degrees).
    BadCamera,
    /// The image is not of the camera's resolution.
    ImageSize {
        /// The camera's resolution.
        expected: [u32; 2],
        /// The image's size.
        found: [u32; 2],
    },
    /// No object of the scene was recognised.
    NothingFound,
}

impl std::fmt::Display for PerceptionError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            PerceptionError::BadCamera => write!(f, "the camera has no pinhole model"),
            PerceptionError::ImageSize { expected, found } => write!(
                f,
                "the image is {}x{} but the camera's resolution is {}x{}",
                found[0], found[1], expected[0], expected[1]
            ),
            PerceptionError::NothingFound => write!(f, "no object of the scene was found"),
        }
    }
}

impl std::error::Error for PerceptionError {}

/// The image smoothed for Canny, and smoothed more (for short sides).
type Views<'a> = (&'a GrayImage, &'a GrayImage);

/// A tool of the scene as perception expects it.
#[derive(Debug, Clone)]
struct ToolPrior {
    name: Symbol,
    handle: (Symbol, Bar),
    /// The one hook of a [`ToolPrior::simple`] tool (else the first
    /// attached part, or the handle for a bare handle).
    hook: (Symbol, Bar),
    side: i8,
    /// How far the hook's near face lies from its end of the handle.
    offset: f64,
    top: f64,
    /// Every part (the handle first): its object, its box and its pose in
    /// the tool frame (the definition's geometry, `ToolDef::poses`).
    parts: Vec<(Symbol, Bar, PartPose)>,
    /// A handle with one hook at a right angle to one side: the shape
    /// whose hook is fitted and measured beside the handle
    /// ([`measure_hook`]). Other tools (crossbars, angled or leaning
    /// parts, several parts, a bare handle) are named by templates of all
    /// their parts ([`template_parts`]).
    simple: bool,
}

/// What the scene tells perception.
#[derive(Debug, Clone, Default)]
struct Priors {
    table: Option<(Symbol, [f64; 3])>,
    tube: Option<(Symbol, [f64; 3], f64, f64)>,
    cubes: Vec<(Symbol, [f64; 3], f64, [f64; 2])>,
    tools: Vec<ToolPrior>,
}

impl Priors {
    fn of(domain: &Domain, scene: &Scene) -> Priors {
        let mut out = Priors::default();
        for (p, role) in scene.placements.iter().zip(roles(domain, scene)) {
            match (role, p.size, p.shape) {
                (Role::Table, Some(s), _) => out.table = Some((p.object, s)),
                (Role::Tube, Some(s), Shape::Tube { wall }) => {
                    out.tube = Some((p.object, s, wall, p.position[2] + s[2] / 2.0));
                }
                (Role::Cube, Some(s), _) => out.cubes.push((
                    p.object,
                    s,
                    p.position[2] + s[2] / 2.0,
                    [p.position[0], p.position[1]],
                )),
                (Role::Tool, _, _) => {
                    let Some(t) = domain.tools.iter().find(|t| t.name == p.object) else {
                        continue;
                    };
                    let Some(h) = t.parts.first() else {
                        continue;
                    };
                    let k = t.parts.get(1).unwrap_or(h);
                    let side = k
                        .attachment
                        .as_ref()
                        .map_or(0, |a| domain.attach_frame(a).side);
                    let poses = t.poses(|a| domain.attach_frame(a));
                    let simple = t.parts.len() == 2
                        && side != 0
                        && k.attachment.as_ref().is_some_and(|a| {
                            a.lean.is_none()
                                && (a.degrees - 90.0).abs() <= faber_ir::ir::RIGHT_ANGLE_TOLERANCE
                        });
                    out.tools.push(ToolPrior {
                        name: t.name,
                        handle: (h.object, h.bar),
                        hook: (k.object, k.bar),
                        side,
                        offset: k.attachment.as_ref().map_or(0.0, |a| a.offset),
                        top: p.position[2] + h.bar.height / 2.0,
                        parts: t
                            .parts
                            .iter()
                            .zip(poses)
                            .map(|(q, pose)| (q.object, q.bar, pose))
                            .collect(),
                        simple,
                    });
                }
                _ => {}
            }
        }
        out
    }
}

/// A region of the image: its pixels and the features of its outline.
#[derive(Debug, Clone)]
struct Region {
    /// Its pixels' centres (pixel coordinates).
    pixels: Vec<[f64; 2]>,
    /// Its outer contour's points' centres.
    contour: Vec<[f64; 2]>,
    /// Whether it touches the image border.
    border: bool,
    /// The unit vector of its rectangle's long side (pixels).
    u: [f64; 2],
    /// Its extent along `u` and across it (`v = (-u.y, u.x)`), of pixel
    /// centres: `[smin, smax, tmin, tmax]`.
    span: [f64; 4],
    /// Pixel count over the rectangle's area (both of whole pixels).
    rectangularity: f64,
    /// Pixel count over the convex hull's area.
    convexity: f64,
}

impl Region {
    /// The long and short sides of its rectangle (pixels, outline inflated).
    fn sides(&self) -> (f64, f64) {
        (
            self.span[1] - self.span[0] + 2.0 * INFLATE,
            self.span[3] - self.span[2] + 2.0 * INFLATE,
        )
    }

    /// The corners of its rectangle, inflated (pixels).
    fn corners(&self) -> [[f64; 2]; 4] {
        let [s0, s1, t0, t1] = self.span;
        let (u, v) = (self.u, [-self.u[1], self.u[0]]);
        let at = |s: f64, t: f64| [s * u[0] + t * v[0], s * u[1] + t * v[1]];
        let i = INFLATE;
        [
            at(s0 - i, t0 - i),
            at(s1 + i, t0 - i),
            at(s1 + i, t1 + i),
            at(s0 - i, t1 + i),
        ]
    }
}

/// Perceives the objects of `scene` in a view of it taken by `camera`; see
/// the module documentation.
pub fn perceive(
    image: &GrayImage,
    camera: &Camera,
    domain: &Domain,
    scene: &Scene,
) -> Result<Perceived, PerceptionError> {
    let Prepared {
        model,
        smooth,
        edges,
        level,
    } = prepare(image, camera)?;
    let priors = Priors::of(domain, scene);
    let regions = regions(&edges, &smooth);
    let detections = classify(&detect::Frame {
        raw: image,
        img: (&smooth, &level),
        regions: &regions,
        model: &model,
        priors: &priors,
        domain,
    });
    if detections.is_empty() {
        return Err(PerceptionError::NothingFound);
    }
    let mut extents = vec![];
    for class in [Class::Table, Class::Tube, Class::Cube] {
        for d in detections.iter().filter(|d| d.class == class) {
            extents.push((d.object, d.extent));
        }
    }
    let mut warnings = vec![];
    for t in &priors.tools {
        let name = domain.name(t.name);
        match detections
            .iter()
            .find(|d| d.class == Class::Tool && d.object == t.name)
        {
            Some(d) if d.margin.is_some_and(|m| m < MIN_MARGIN) => warnings.push(format!(
                "`{name}` is named with a margin of {:.1} (below {MIN_MARGIN}): another tool of the scene fits the image almost as well, so it is left out of the state",
                d.margin.unwrap_or(0.0)
            )),
            Some(d) => extents.extend(d.parts.iter().copied()),
            None => warnings.push(format!("`{name}` was not found")),
        }
    }
    for d in detections.iter().filter(|d| d.class == Class::Unnamed) {
        let e = d.extent;
        warnings.push(format!(
            "a handle at ({:.3}, {:.3}) could not be named as any tool of the scene",
            (e.xmin + e.xmax) / 2.0,
            (e.ymin + e.ymax) / 2.0
        ));
    }
    Ok(Perceived {
        state: State {
            name: scene.name,
            extents,
        },
        detections,
        warnings,
    })
}

/// An image checked against its camera and smoothed for perception.
struct Prepared {
    model: CameraModel,
    /// Smoothed for Canny.
    smooth: GrayImage,
    /// Canny's edges.
    edges: GrayImage,
    /// Smoothed more, for the regions' levels.
    level: GrayImage,
}

/// `image` checked against `camera` (its pinhole model and resolution; an
/// image under 3 pixels a side shows nothing) and smoothed.
fn prepare(image: &GrayImage, camera: &Camera) -> Result<Prepared, PerceptionError> {
    let model = CameraModel::new(camera).ok_or(PerceptionError::BadCamera)?;
    let found = [image.width(), image.height()];
    if found != camera.resolution {
        return Err(PerceptionError::ImageSize {
            expected: camera.resolution,
            found,
        });
    }
    if found[0] < 3 || found[1] < 3 {
        return Err(PerceptionError::NothingFound);
    }
    let smooth = gaussian_blur_f32(image, SMOOTHING);
    let edges = canny(&smooth, CANNY_LOW, CANNY_HIGH);
    let level = gaussian_blur_f32(image, REGION_SMOOTHING);
    Ok(Prepared {
        model,
        smooth,
        edges,
        level,
    })
}

/// Where one tool lies in a view: `tool` looked for alone, its handle's top
/// on the plane at `top` (a held tool's height as the arm's kinematics
/// tell it; `None`: resting on the table as the scene places it). Of the
/// handles named `tool` the one nearest `near` (a point in the plane where
/// the caller expects it) is kept; `None` when none is seen, or none within
/// `within` metres of `near`.
pub fn locate_tool(
    image: &GrayImage,
    camera: &Camera,
    domain: &Domain,
    scene: &Scene,
    (tool, top): (Symbol, Option<f64>),
    (near, within): ([f64; 2], f64),
) -> Result<Option<ToolPose>, PerceptionError> {
    let Prepared {
        model,
        smooth,
        edges,
        level,
    } = match prepare(image, camera) {
        Err(PerceptionError::NothingFound) => return Ok(None),
        other => other?,
    };
    let mut priors = Priors::of(domain, scene);
    priors.tools.retain(|t| t.name == tool);
    let Some(t) = priors.tools.first_mut() else {
        return Ok(None);
    };
    if let Some(z) = top {
        t.top = z;
    }
    let z = t.top;
    // Only the regions that reach within `within` of where the tool is
    // expected: its handle runs through its centre, and a tool elsewhere
    // (one on the table, seen on the wrong plane) must not take its name.
    let at = model.project([near[0], near[1], z]);
    let r = within * model.pixels_per_metre(z);
    let regions: Vec<Region> = regions(&edges, &smooth)
        .into_iter()
        .filter(|g| {
            g.pixels
                .iter()
                .any(|p| (p[0] - at[0]).hypot(p[1] - at[1]) <= r)
        })
        .collect();
    let seen = detect::detect_tools(&detect::Frame {
        raw: image,
        img: (&smooth, &level),
        regions: &regions,
        model: &model,
        priors: &priors,
        domain,
    });
    let distance = |p: &ToolPose| (p.x - near[0]).hypot(p.y - near[1]);
    Ok(seen
        .iter()
        .filter(|d| d.object == tool)
        .filter_map(|d| d.pose)
        .filter(|p| distance(p) <= within)
        .min_by(|a, b| distance(a).total_cmp(&distance(b))))
}

/// The regions of the image: grown over non-edge pixels (4-connected) near
/// their mean level, with their outlines' features.
fn regions(edges: &GrayImage, level: &GrayImage) -> Vec<Region> {
    let (w, h) = (edges.width() as usize, edges.height() as usize);
    let edge = edges.as_raw();
    let lv = level.as_raw();
    let mut label = vec![0u32; w * h];
    let mut out = vec![];
    let mut stack = vec![];
    let mut next = 0u32;
    for seed in 0..w * h {
        if label[seed] != 0 || edge[seed] != 0 {
            continue;
        }
        next += 1;
        let (sx, sy) = (seed % w, seed / w);
        let (mut sum, mut n) = (0.0f32, 0.0f32);
        for y in sy.saturating_sub(1)..(sy + 2).min(h) {
            for x in sx.saturating_sub(1)..(sx + 2).min(w) {
                if edge[y * w + x] == 0 {
                    sum += f32::from(lv[y * w + x]);
                    n += 1.0;
                }
            }
        }
        let mean0 = sum / n.max(1.0);
        let (mut sum, mut n) = (mean0, 1.0f32);
        let mut pixels = vec![];
        label[seed] = next;
        stack.push(seed);
        while let Some(i) = stack.pop() {
            pixels.push(i);
            sum += f32::from(lv[i]);
            n += 1.0;
            let (x, y) = (i % w, i / w);
            let mean = sum / n;
            let mut visit = |j: usize| {
                if label[j] == 0 && edge[j] == 0 && (f32::from(lv[j]) - mean).abs() < REGION_SPREAD
                {
                    label[j] = next;
                    stack.push(j);
                }
            };
            if x > 0 {
                visit(i - 1);
            }
            if x + 1 < w {
                visit(i + 1);
            }
            if y > 0 {
                visit(i - w);
            }
            if y + 1 < h {
                visit(i + w);
            }
        }
        if pixels.len() < MIN_PIXELS {
            continue;
        }
        if let Some(r) = region(&pixels, [w, h]) {
            out.push(r);
        }
    }
    out
}

/// The features of one region (its label in `label`).
fn region(pixels: &[usize], [w, h]: [usize; 2]) -> Option<Region> {
    let (mut x0, mut y0, mut x1, mut y1) = (usize::MAX, usize::MAX, 0, 0);
    for &i in pixels {
        let (x, y) = (i % w, i / w);
        x0 = x0.min(x);
        y0 = y0.min(y);
        x1 = x1.max(x);
        y1 = y1.max(y);
    }
    let border = x0 == 0 || y0 == 0 || x1 + 1 == w || y1 + 1 == h;
    let (cw, ch) = (x1 - x0 + 3, y1 - y0 + 3);
    let mut mask = GrayImage::new(cw as u32, ch as u32);
    for &i in pixels {
        let (x, y) = (i % w, i / w);
        mask.put_pixel((x - x0 + 1) as u32, (y - y0 + 1) as u32, image::Luma([255]));
    }
    let contours = find_contours::<i32>(&mask);
    let outer = contours
        .iter()
        .filter(|c| c.border_type == BorderType::Outer && c.parent.is_none())
        .max_by_key(|c| c.points.len())?;
    let shift = |p: &Point<i32>| {
        [
            f64::from(p.x) + x0 as f64 - 1.0 + 0.5,
            f64::from(p.y) + y0 as f64 - 1.0 + 0.5,
        ]
    };
    let contour: Vec<[f64; 2]> = outer.points.iter().map(shift).collect();
    let pts: Vec<Point<f64>> = contour.iter().map(|p| Point::new(p[0], p[1])).collect();
    let hull = convex_hull(pts.clone());
    let rough = if pts.len() >= 3 {
        let r = min_area_rect(&pts);
        let (dx, dy) = (r[1].x - r[0].x, r[1].y - r[0].y);
        dy.atan2(dx)
    } else {
        0.0
    };
    // Refine the angle over the hull's edges near the rough one.
    let mut best = (f64::INFINITY, rough);
    let mut candidates = vec![rough];
    for k in 0..hull.len() {
        let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
        candidates.push((b.y - a.y).atan2(b.x - a.x));
    }
    for a in candidates {
        let (c, s) = (a.cos(), a.sin());
        let sp = span(&contour, [c, s]);
        let area = (sp[1] - sp[0] + 1.0) * (sp[3] - sp[2] + 1.0);
        if area < best.0 - 1e-9 {
            best = (area, a);
        }
    }
    let (c, s) = (best.1.cos(), best.1.sin());
    let centres: Vec<[f64; 2]> = pixels
        .iter()
        .map(|&i| [(i % w) as f64 + 0.5, (i / w) as f64 + 0.5])
        .collect();
    let mut u = [c, s];
    let mut sp = robust_span(&centres, u, 1.0);
    if sp[3] - sp[2] > sp[1] - sp[0] {
        u = [s, -c];
        sp = robust_span(&centres, u, 1.0);
    }
    let hull_pts: Vec<[f64; 2]> = hull.iter().map(|p| [p.x, p.y]).collect();
    let hull_area = polygon_area(&hull_pts) + perimeter(&hull_pts) / 2.0 + 1.0;
    let n = pixels.len() as f64;
    Some(Region {
        pixels: centres,
        contour,
        border,
        u,
        span: sp,
        rectangularity: (n / ((sp[1] - sp[0] + 1.0) * (sp[3] - sp[2] + 1.0))).min(1.0),
        convexity: n / hull_area,
    })
}

/// `[smin, smax, tmin, tmax]` of points along `u` and `v = (-u.y, u.x)`,
/// ignoring thin spurs: histograms along each axis in bins of `bin`, whose
/// first and last bins holding at least a third of the median bin bound it.
fn robust_span(points: &[[f64; 2]], u: [f64; 2], bin: f64) -> [f64; 4] {
    let v = [-u[1], u[0]];
    let axis = |d: [f64; 2]| {
        let xs: Vec<f64> = points.iter().map(|p| p[0] * d[0] + p[1] * d[1]).collect();
        let lo = xs.iter().copied().fold(f64::INFINITY, f64::min);
        let mut bins: Vec<usize> = vec![];
        for x in &xs {
            let b = ((x - lo) / bin).round().max(0.0) as usize;
            if b >= bins.len() {
                bins.resize(b + 1, 0);
            }
            bins[b] += 1;
        }
        let mut nz: Vec<usize> = bins.iter().copied().filter(|&c| c > 0).collect();
        nz.sort_unstable();
        let cut = nz.get(nz.len() / 2).copied().unwrap_or(0) as f64 / 3.0;
        let first = bins.iter().position(|&c| c as f64 >= cut).unwrap_or(0);
        let last = bins.iter().rposition(|&c| c as f64 >= cut).unwrap_or(0);
        [lo + first as f64 * bin, lo + last as f64 * bin]
    };
    let (a, b) = (axis(u), axis(v));
    [a[0], a[1], b[0], b[1]]
}

/// `[smin, smax, tmin, tmax]` of points along `u` and `v = (-u.y, u.x)`.
fn span(points: &[[f64; 2]], u: [f64; 2]) -> [f64; 4] {
    let mut out = [
        f64::INFINITY,
        f64::NEG_INFINITY,
        f64::INFINITY,
        f64::NEG_INFINITY,
    ];
    for p in points {
        let s = p[0] * u[0] + p[1] * u[1];
        let t = -p[0] * u[1] + p[1] * u[0];
        out = [out[0].min(s), out[1].max(s), out[2].min(t), out[3].max(t)];
    }
    out
}

/// The area of a simple polygon.
fn polygon_area(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            a[0] * b[1] - b[0] * a[1]
        })
        .sum::<f64>()
        .abs()
        / 2.0
}

/// The perimeter of a closed polygon.
fn perimeter(p: &[[f64; 2]]) -> f64 {
    let n = p.len();
    (0..n)
        .map(|i| {
            let (a, b) = (p[i], p[(i + 1) % n]);
            (b[0] - a[0]).hypot(b[1] - a[1])
        })
        .sum()
}

/// The smallest extent holding both.
fn union(a: Extent, b: Extent) -> Extent {
    Extent {
        xmin: a.xmin.min(b.xmin),
        ymin: a.ymin.min(b.ymin),
        xmax: a.xmax.max(b.xmax),
        ymax: a.ymax.max(b.ymax),
    }
}

/// Whether `x` lies within `rel` (a fraction) of `want`.
fn near(x: f64, want: f64, rel: f64) -> bool {
    (x - want).abs() <= rel * want
}

/// The corners of an image box.
fn box_corners(b: [f64; 4]) -> [[f64; 2]; 4] {
    [[b[0], b[1]], [b[2], b[1]], [b[2], b[3]], [b[0], b[3]]]
}

/// A measured tool before naming.
struct ToolSeen {
    region: usize,
    /// The hook as measured, when one was fitted beside the handle.
    measured: Option<Measured>,
    /// Each of the scene's tools tried at this handle (by prior index).
    templates: Vec<Template>,
    /// The handle's silhouette on the plane of its top.
    silhouette: WRect,
    /// The handle's footprint.
    handle_rect: WRect,
    /// The tool's level and the table's beside it.
    levels: [f64; 2],
    z: f64,
}

/// A hook measured beside its handle.
#[derive(Debug, Clone, Copy)]
struct Measured {
    /// Its footprint.
    rect: WRect,
    /// Its size and side.
    hook: Hook,
    /// Whether it lies at the handle's high `s` end.
    high_end: bool,
}

/// A tool of the scene tried at a seen handle: its hook's footprint at the
/// end of the handle where the image bears it out best, and how well.
#[derive(Debug, Clone, Copy)]
struct Template {
    /// The log-likelihood ratio of the hook against bare table (in pixels
    /// of darkness: each one-pixel cell of the hook scores its darkness,
    /// between the table's level and the tool's, less a half).
    score: f64,
    /// Whether the hook lies at the handle's high `s` end.
    high_end: bool,
    /// The hook's footprint.
    hook: WRect,
    /// Every attached part's footprint, in the tool's part order (the
    /// handle's excluded; for a simple tool, the hook).
    parts: [Option<WRect>; MAX_PARTS],
}

/// At most this many attached parts of a tool are templated (the rest are
/// ignored in naming and not reported).
pub const MAX_PARTS: usize = 6;

/// Classifies the regions and names the detections: the table, the tube,
/// the cubes and the tools, in that order.
fn classify(f: &detect::Frame<'_>) -> Vec<Detection> {
    let mut out = vec![];
    out.extend(detect::detect_table(f));
    out.extend(detect::detect_tube(f));
    out.extend(detect::detect_cubes(f));
    out.extend(detect::detect_tools(f));
    out
}

/// The tube's other wall, looked for beside the wall `e` (an extent on the
/// plane of the walls' tops at `z`, running along the unit vector `u`
/// given in world axes): the wall's box moved `apart` across it to either
/// side, each scored on the image as a log-likelihood ratio against bare
/// table (the wall's level from inside `e`, the table's from a band beside
/// it) in one-pixel cells; the side that scores higher, if it scores above
/// nothing.
fn twin_wall(
    img: &GrayImage,
    model: &CameraModel,
    z: f64,
    e: Extent,
    u: [f64; 2],
    apart: f64,
) -> Option<Extent> {
    let m = 1.0 / model.pixels_per_metre(z);
    let at = |p: [f64; 2]| sample(img, model.project([p[0], p[1], z]));
    let across = [-u[1], u[0]];
    let shift = |e: Extent, d: f64| Extent {
        xmin: e.xmin + d * across[0],
        xmax: e.xmax + d * across[0],
        ymin: e.ymin + d * across[1],
        ymax: e.ymax + d * across[1],
    };
    // One-pixel cells inside an extent, a pixel in from its sides.
    let cells = |e: Extent| {
        let (w, h) = (e.xmax - e.xmin - 2.0 * m, e.ymax - e.ymin - 2.0 * m);
        let (nx, ny) = (
            ((w / m).round() as usize).max(1),
            ((h / m).round() as usize).max(1),
        );
        let mut out = Vec::with_capacity(nx * ny);
        for i in 0..nx {
            for j in 0..ny {
                out.push([
                    e.xmin + m + w * (i as f64 + 0.5) / nx as f64,
                    e.ymin + m + h * (j as f64 + 0.5) / ny as f64,
                ]);
            }
        }
        out
    };
    let fg = median(cells(e).into_iter().map(at).collect());
    let band = 3.0 * m;
    let beside: Vec<f64> = [-1.0, 1.0]
        .iter()
        .flat_map(|&d| {
            let half =
                ((e.xmax - e.xmin) * across[0].abs() + (e.ymax - e.ymin) * across[1].abs()) / 2.0;
            cells(shift(e, d * (half + band)))
        })
        .map(at)
        .collect();
    let bg = median(beside);
    if (fg - bg).abs() < 10.0 {
        return None;
    }
    let score = |e: Extent| {
        cells(e)
            .into_iter()
            .map(|p| darkness(at(p), [fg, bg]).clamp(-1.0, 2.0) - 0.5)
            .sum::<f64>()
    };
    let (a, b) = (shift(e, apart), shift(e, -apart));
    let (sa, sb) = (score(a), score(b));
    let (twin, best) = if sa >= sb { (a, sa) } else { (b, sb) };
    (best > 0.0).then_some(twin)
}

/// A rectangle in a world plane: `s` along the unit vector `u`, `t` along
/// `v = (-u.y, u.x)`.
#[derive(Debug, Clone, Copy, PartialEq)]
struct WRect {
    u: [f64; 2],
    s: [f64; 2],
    t: [f64; 2],
}

impl WRect {
    /// The distance between its centre and another's.
    fn centre_distance(&self, o: &WRect) -> f64 {
        let c = |r: &WRect| {
            let (u, v) = (r.u, [-r.u[1], r.u[0]]);
            let (s, t) = ((r.s[0] + r.s[1]) / 2.0, (r.t[0] + r.t[1]) / 2.0);
            [s * u[0] + t * v[0], s * u[1] + t * v[1]]
        };
        let (a, b) = (c(self), c(o));
        (a[0] - b[0]).hypot(a[1] - b[1])
    }

    /// Whether it holds a point, grown by `margin`.
    fn holds(&self, p: [f64; 2], margin: f64) -> bool {
        let (u, v) = (self.u, [-self.u[1], self.u[0]]);
        let (s, t) = (p[0] * u[0] + p[1] * u[1], p[0] * v[0] + p[1] * v[1]);
        s >= self.s[0] - margin
            && s <= self.s[1] + margin
            && t >= self.t[0] - margin
            && t <= self.t[1] + margin
    }

    /// Its corners.
    fn corners(&self) -> [[f64; 2]; 4] {
        let (u, v) = (self.u, [-self.u[1], self.u[0]]);
        let at = |s: f64, t: f64| [s * u[0] + t * v[0], s * u[1] + t * v[1]];
        [
            at(self.s[0], self.t[0]),
            at(self.s[1], self.t[0]),
            at(self.s[1], self.t[1]),
            at(self.s[0], self.t[1]),
        ]
    }

    /// The pose of a tool whose handle's footprint this is, its back end
    /// at the high `s` end when `high_end` (`top`: the plane it was read
    /// on).
    fn tool_pose(&self, high_end: bool, top: f64) -> ToolPose {
        let [x, y] = detect::centre(self);
        let ay = if high_end {
            self.u
        } else {
            [-self.u[0], -self.u[1]]
        };
        ToolPose {
            x,
            y,
            yaw: crate::world::axis_yaw(ay),
            top,
        }
    }

    /// Its axis-aligned extent.
    fn extent(&self) -> Extent {
        Extent::around(self.corners())
    }

    /// The silhouette on the plane at `top` of a box whose footprint this
    /// is and whose bottom is at `bottom`: the inverse of
    /// [`WRect::footprint`].
    fn silhouette(&self, model: &CameraModel, top: f64, bottom: f64) -> WRect {
        self.near_sides_scaled(model, (model.centre[2] - top) / (model.centre[2] - bottom))
    }

    /// The footprint of a box whose silhouette this is (back-projected on
    /// its top plane at `top`) and whose bottom is at `bottom`: a side face
    /// the camera looks at shows below the top edge, so that side of the
    /// silhouette is the bottom edge and moves toward the box.
    fn footprint(&self, model: &CameraModel, top: f64, bottom: f64) -> WRect {
        self.near_sides_scaled(model, (model.centre[2] - bottom) / (model.centre[2] - top))
    }

    /// Its sides that face the camera's nadir (the camera lies beyond
    /// them) moved by the factor `k` about it.
    fn near_sides_scaled(&self, model: &CameraModel, k: f64) -> WRect {
        let c = [model.centre[0], model.centre[1]];
        let (u, v) = (self.u, [-self.u[1], self.u[0]]);
        let (cs, ct) = (c[0] * u[0] + c[1] * u[1], c[0] * v[0] + c[1] * v[1]);
        let fix = |lo: f64, hi: f64, cam: f64| {
            let lo = if cam < lo { cam + (lo - cam) * k } else { lo };
            let hi = if cam > hi { cam + (hi - cam) * k } else { hi };
            [lo, hi]
        };
        WRect {
            u,
            s: fix(self.s[0], self.s[1], cs),
            t: fix(self.t[0], self.t[1], ct),
        }
    }
}

/// A region's outline as a world rectangle on the plane at `z` (grown to
/// the outline by [`INFLATE`], then its sides refined on `img`).
fn world_rect(img: Views<'_>, model: &CameraModel, r: &Region, z: f64) -> WRect {
    let pts: Vec<[f64; 2]> = r.pixels.iter().map(|&p| model.unproject(p, z)).collect();
    let m = 1.0 / model.pixels_per_metre(z);
    let u = [r.u[0], -r.u[1]];
    let sp = robust_span(&pts, u, m);
    let g = INFLATE * m;
    let rect = WRect {
        u,
        s: [sp[0] - g, sp[1] + g],
        t: [sp[2] - g, sp[3] + g],
    };
    refine(img, model, z, rect, [true; 4])
}

/// Moves the sides of a rectangle on the plane at `z` (those `which` marks:
/// `s` low, `s` high, `t` low, `t` high) onto the image's edges: along
/// each side, away from its ends, the strongest intensity gradient across
/// it within two pixels, to a quarter pixel with a parabola's peak; the
/// median over the side. A side with too few clear samples stays.
fn refine(
    (img, coarse): Views<'_>,
    model: &CameraModel,
    z: f64,
    r: WRect,
    which: [bool; 4],
) -> WRect {
    /// The half window, in quarter pixels.
    const HALF: i32 = 12;
    let m = 1.0 / model.pixels_per_metre(z);
    let (u, v) = (r.u, [-r.u[1], r.u[0]]);
    let mut out = r;
    for (side, &on) in which.iter().enumerate() {
        if !on {
            continue;
        }
        // The side's position, its range along itself, and whether it runs
        // along s (a t side) or along t (an s side).
        let (pos, lo, hi, along_s) = match side {
            0 => (r.s[0], r.t[0], r.t[1], false),
            1 => (r.s[1], r.t[0], r.t[1], false),
            2 => (r.t[0], r.s[0], r.s[1], true),
            _ => (r.t[1], r.s[0], r.s[1], true),
        };
        let len = hi - lo;
        let n = ((len / m) as usize).clamp(1, 400);
        // Short sides are read on the smoother image.
        let img = if n < 30 { coarse } else { img };
        let at = |s: f64, t: f64| {
            let p = [s * u[0] + t * v[0], s * u[1] + t * v[1]];
            sample(img, model.project([p[0], p[1], z]))
        };
        let mut pos = pos;
        let mut found = None;
        // Twice: a peak at the window's edge moves the window onto it.
        for _ in 0..2 {
            let mut f = vec![0.0; (2 * HALF + 1) as usize];
            for k in 0..n {
                let a = lo + len * (0.15 + 0.7 * (k as f64 + 0.5) / n as f64);
                for (j, fj) in f.iter_mut().enumerate() {
                    let d = f64::from(j as i32 - HALF) * 0.25 * m;
                    *fj += if along_s {
                        at(a, pos + d)
                    } else {
                        at(pos + d, a)
                    };
                }
            }
            for fj in f.iter_mut() {
                *fj /= n as f64;
            }
            let g: Vec<f64> = (1..f.len() - 1)
                .map(|j| (f[j + 1] - f[j - 1]).abs())
                .collect();
            let (jm, gm) = g
                .iter()
                .enumerate()
                .fold((0, 0.0), |b, (j, &x)| if x > b.1 { (j, x) } else { b });
            if gm < 4.0 {
                break;
            }
            // g[j] is centred on f[j + 1], at (j + 1 - HALF) quarter pixels.
            let at_j = |j: f64| (j + 1.0 - f64::from(HALF)) * 0.25 * m;
            // The centroid of the gradient's peak (where it stays above half).
            let (mut lo_j, mut hi_j) = (jm, jm);
            while lo_j > 0 && g[lo_j - 1] >= 0.5 * gm {
                lo_j -= 1;
            }
            while hi_j + 1 < g.len() && g[hi_j + 1] >= 0.5 * gm {
                hi_j += 1;
            }
            if lo_j == 0 || hi_j + 1 == g.len() {
                pos += at_j(jm as f64);
                continue;
            }
            let (mut sw, mut sj) = (0.0, 0.0);
            for (j, &x) in g.iter().enumerate().take(hi_j + 1).skip(lo_j) {
                sw += x;
                sj += x * j as f64;
            }
            found = Some(pos + at_j(sj / sw));
            break;
        }
        let Some(edge) = found else { continue };
        match side {
            0 => out.s[0] = edge,
            1 => out.s[1] = edge,
            2 => out.t[0] = edge,
            _ => out.t[1] = edge,
        }
    }
    out
}

/// The image's intensity at a continuous pixel position (bilinear; pixel
/// centres at half-integers, clamped at the border).
fn sample(img: &GrayImage, p: [f64; 2]) -> f64 {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let raw = img.as_raw();
    let x = (p[0] - 0.5).clamp(0.0, (w - 1) as f64);
    let y = (p[1] - 0.5).clamp(0.0, (h - 1) as f64);
    let (x0, y0) = (x.floor() as usize, y.floor() as usize);
    let (x1, y1) = ((x0 + 1).min(w - 1), (y0 + 1).min(h - 1));
    let (fx, fy) = (x - x0 as f64, y - y0 as f64);
    let v = |x: usize, y: usize| f64::from(raw[y * w + x]);
    (v(x0, y0) * (1.0 - fx) + v(x1, y0) * fx) * (1.0 - fy)
        + (v(x0, y1) * (1.0 - fx) + v(x1, y1) * fx) * fy
}

/// Finds the handles in a tool candidate's region, in the world plane of
/// its top at `z`: the direction along them is the one (of the region's
/// axis and its hull's long edges, and with `sweep` every 2°) whose
/// profile across is most concentrated; each strip of full bins across it
/// is then fitted as a handle.
fn split_tool(
    img: Views<'_>,
    r: &Region,
    ri: usize,
    model: &CameraModel,
    z: f64,
    shape: HandleShape,
    sweep: bool,
) -> Vec<(WRect, usize)> {
    let m = 1.0 / model.pixels_per_metre(z);
    let pts: Vec<[f64; 2]> = r.pixels.iter().map(|&p| model.unproject(p, z)).collect();
    let outline: Vec<[f64; 2]> = r.contour.iter().map(|&p| model.unproject(p, z)).collect();
    // The handle's direction: the one whose profile across has the highest
    // one-pixel bin (the handle's full-length strip).
    let profile = |u: [f64; 2]| {
        let v = [-u[1], u[0]];
        let t0 = pts
            .iter()
            .map(|p| p[0] * v[0] + p[1] * v[1])
            .fold(f64::INFINITY, f64::min);
        let mut bins: Vec<usize> = vec![];
        for p in &pts {
            let b = (((p[0] * v[0] + p[1] * v[1]) - t0) / m).round().max(0.0) as usize;
            if b >= bins.len() {
                bins.resize(b + 1, 0);
            }
            bins[b] += 1;
        }
        (bins, t0)
    };
    let score = |u: [f64; 2]| {
        let (bins, _) = profile(u);
        bins.iter().map(|&b| b * b).sum::<usize>()
    };
    let hull = convex_hull(
        outline
            .iter()
            .map(|p| Point::new(p[0], p[1]))
            .collect::<Vec<_>>(),
    );
    let mut angles = vec![(-r.u[1]).atan2(r.u[0])];
    for k in 0..hull.len() {
        let (a, b) = (hull[k], hull[(k + 1) % hull.len()]);
        if (b.x - a.x).hypot(b.y - a.y) > 20.0 * m {
            angles.push((b.y - a.y).atan2(b.x - a.x));
        }
    }
    if sweep {
        // Every direction in 2° steps: two tools whose regions merged may
        // have no hull edge along their handles.
        angles.extend((0..90).map(|k| f64::from(k) * 2f64.to_radians()));
    }
    let dir = |a: f64| [a.cos(), a.sin()];
    let mut best = (0usize, angles[0]);
    for &a in &angles {
        let sc = score(dir(a));
        if sc > best.0 {
            best = (sc, a);
        }
    }
    // Refine it on the handle's strip alone: its principal axis, while that
    // makes the profile more concentrated.
    let mut u = dir(best.1);
    for _ in 0..3 {
        let (bins, t0) = profile(u);
        let full = bins.iter().copied().max().unwrap_or(0) as f64 * 0.5;
        let (Some(b0), Some(b1)) = (
            bins.iter().position(|&c| c as f64 >= full),
            bins.iter().rposition(|&c| c as f64 >= full),
        ) else {
            break;
        };
        let v = [-u[1], u[0]];
        let (lo, hi) = (t0 + (b0 as f64 - 0.5) * m, t0 + (b1 as f64 + 0.5) * m);
        let strip: Vec<[f64; 2]> = pts
            .iter()
            .copied()
            .filter(|p| (lo..=hi).contains(&(p[0] * v[0] + p[1] * v[1])))
            .collect();
        let Some(axis) = principal_axis(&strip) else {
            break;
        };
        let turned = if axis[0] * u[0] + axis[1] * u[1] < 0.0 {
            [-axis[0], -axis[1]]
        } else {
            axis
        };
        if score(turned) < score(u) {
            // Less concentrated: the strip held more than one handle (two
            // tools' regions merged), and its axis is neither's.
            break;
        }
        u = turned;
    }
    // Every strip of bins at least half the fullest one is a handle (two
    // tools whose regions merged give two).
    let v = [-u[1], u[0]];
    let (bins, t0) = profile(u);
    let full = bins.iter().copied().max().unwrap_or(0) as f64 * 0.5;
    let mut runs: Vec<(usize, usize)> = vec![];
    for (b, &c) in bins.iter().enumerate() {
        if (c as f64) < full {
            continue;
        }
        match runs.last_mut() {
            Some(run) if run.1 + 1 == b => run.1 = b,
            _ => runs.push((b, b)),
        }
    }
    let g = INFLATE * m;
    let mut out = vec![];
    for (hb0, hb1) in runs {
        let (ht0, ht1) = (t0 + hb0 as f64 * m - g, t0 + hb1 as f64 * m + g);
        let on: Vec<[f64; 2]> = pts
            .iter()
            .copied()
            .filter(|p| (ht0..=ht1).contains(&(p[0] * v[0] + p[1] * v[1])))
            .collect();
        let sp = robust_span(&on, u, m);
        let seed = WRect {
            u,
            s: [sp[0] - g, sp[1] + g],
            t: [ht0, ht1],
        };
        let Some(seen) = fit_handle(img.0, model, z, seed, shape) else {
            continue;
        };
        let seen = refine(img, model, z, seen, [true, true, false, false]);
        if !near(seen.s[1] - seen.s[0], shape.length, 0.1) {
            continue;
        }
        out.push((seen, ri));
    }
    out
}

/// What a handle looks like: its length and width (metres).
#[derive(Debug, Clone, Copy)]
struct HandleShape {
    length: f64,
    width: f64,
}

/// A tool measured from its handle's silhouette `seen` (on the plane of
/// its top at `z`): the hook fitted beside it, both footprints (its
/// `region` is left 0 for the caller to set).
fn tool_seen(
    img: Views<'_>,
    model: &CameraModel,
    z: f64,
    height: f64,
    limits: HookLimits,
    seen: WRect,
    others: &[WRect],
) -> Option<ToolSeen> {
    let handle = seen.footprint(model, z, z - height);
    // The hook: fitted on the image beside the handle's ends, not read off
    // the region (noise often cuts a thin hook off its handle's region).
    let (levels, fit) = fit_hook(img.0, model, z, seen, limits, others)?;
    Some(ToolSeen {
        region: 0,
        measured: fit.map(|fit| measure_hook(img, model, (z, height), (seen, handle), fit)),
        templates: vec![],
        silhouette: seen,
        handle_rect: handle,
        levels,
        z,
    })
}

/// The hook fitted beside a seen handle (`seen`, its silhouette on the
/// plane of its top at `z`, and `handle`, its footprint; `height` the
/// tool's), its sides moved onto the image's edges, as a footprint.
fn measure_hook(
    img: Views<'_>,
    model: &CameraModel,
    (z, height): (f64, f64),
    (seen, handle): (WRect, WRect),
    fit: HookFit,
) -> Measured {
    let (u, v) = (seen.u, [-seen.u[1], seen.u[0]]);
    let handle_low = fit.side_high;
    let hook_r = WRect {
        u,
        s: fit.s,
        t: if handle_low {
            [seen.t[1], fit.far]
        } else {
            [fit.far, seen.t[0]]
        },
    };
    // Its sides onto the image's edges, where they stay near the fit (a
    // short side's profile may hold a stronger edge of the handle's).
    let fine = refine(img, model, z, hook_r, [true, true, !handle_low, handle_low]);
    let m = 1.0 / model.pixels_per_metre(z);
    let keep = |a: f64, b: f64| if (a - b).abs() <= 1.5 * m { a } else { b };
    let mut along = [keep(fine.s[0], hook_r.s[0]), keep(fine.s[1], hook_r.s[1])];
    if along[1] - along[0] < 0.6 * (hook_r.s[1] - hook_r.s[0]) {
        // Both sides drawn onto one edge (a bright neighbour's): the fit's.
        along = hook_r.s;
    }
    let hook_r = WRect {
        u,
        s: along,
        t: [keep(fine.t[0], hook_r.t[0]), keep(fine.t[1], hook_r.t[1])],
    }
    .footprint(model, z, z - height);
    let hook_r = WRect {
        t: if handle_low {
            [handle.t[1], hook_r.t[1]]
        } else {
            [hook_r.t[0], handle.t[0]]
        },
        ..hook_r
    };
    // Toward the hook's end, and out toward the hook's side.
    let back = if (hook_r.s[0] + hook_r.s[1]) > (handle.s[0] + handle.s[1]) {
        1.0
    } else {
        -1.0
    };
    let out = if handle_low { 1.0 } else { -1.0 };
    let b = [back * u[0], back * u[1]];
    let o = [out * v[0], out * v[1]];
    let right = [b[1], -b[0]];
    let side = if right[0] * o[0] + right[1] * o[1] > 0.0 {
        1
    } else {
        -1
    };
    Measured {
        rect: hook_r,
        hook: Hook {
            reach: hook_r.t[1] - hook_r.t[0],
            thickness: hook_r.s[1] - hook_r.s[0],
            side,
        },
        high_end: back > 0.0,
    }
}

/// How far a tool's handle misses the handle seen (`handle`, measured on
/// the image), in the templates' units: the cells by which the
/// definition's handle is longer or shorter than the one seen, each
/// counted as a cell of the wrong level (half a pixel of darkness), over
/// the seen handle's width. A template pays what its tool misses by more
/// than the tool of the nearest length (the naming in `detect`): tools
/// of one handle length pay nothing, and two hooks alike on handles of 25
/// and 50 cm are told apart by their lengths.
fn handle_miss(model: &CameraModel, z: f64, handle: &WRect, p: &ToolPrior) -> f64 {
    let m = 1.0 / model.pixels_per_metre(z);
    let miss = ((handle.s[1] - handle.s[0]) - p.handle.1.length).abs() / m;
    let width = (handle.t[1] - handle.t[0]).max(0.0) / m;
    0.5 * miss * width
}

/// The scene's tool `p` tried at a seen handle (`seen`, its silhouette on
/// the plane of its top at `z`, and `handle`, its footprint; `height` the
/// tool's): its hook's footprint placed at each end of the handle on the
/// side the tool's definition gives, and scored on the raw image (whose
/// noise is white) as a log-likelihood ratio against bare table (`levels`:
/// the tool's intensity and the table's). The score is summed over the
/// hook's silhouette outside the handle's, in one-pixel cells: a cell of a
/// mask (other tools' handles and hooks) counts as table, and a cell far
/// brighter than the table on the smoothed image (a taller object hiding
/// the hook) as nothing. The hook is tried at each end, slid up to
/// [`SLIDE`] pixels along the handle; the best is kept. A tool that is not
/// simple is scored by all its parts ([`template_parts`]).
fn template(
    (raw, smooth): (&GrayImage, &GrayImage),
    model: &CameraModel,
    (z, height): (f64, f64),
    (seen, handle): (WRect, WRect),
    [fg, bg]: [f64; 2],
    p: &ToolPrior,
    masks: &[WRect],
) -> Template {
    if !p.simple {
        return template_parts((raw, smooth), model, z, (seen, handle), [fg, bg], p, masks);
    }
    let m = 1.0 / model.pixels_per_metre(z);
    let (u, v) = (seen.u, [-seen.u[1], seen.u[0]]);
    let (reach, thick) = (p.hook.1.length, p.hook.1.width);
    let mut best: Option<Template> = None;
    for high_end in [false, true] {
        let s = if high_end {
            [handle.s[1] - p.offset - thick, handle.s[1] - p.offset]
        } else {
            [handle.s[0] + p.offset, handle.s[0] + p.offset + thick]
        };
        // Looking toward the hook's end, right of the handle is low `t`
        // at the high end and high `t` at the low end.
        let out_high = (if high_end { -1 } else { 1 }) * i32::from(p.side) > 0;
        let t = if out_high {
            [handle.t[1], handle.t[1] + reach]
        } else {
            [handle.t[0] - reach, handle.t[0]]
        };
        let mut sil = WRect { u, s, t }.silhouette(model, z, z - height);
        if out_high {
            sil.t[0] = sil.t[0].max(seen.t[1]);
        } else {
            sil.t[1] = sil.t[1].min(seen.t[0]);
        }
        let cells = |a: [f64; 2]| (((a[1] - a[0]) / m).round() as usize).max(1);
        let (ns, nt) = (cells(sil.s), cells(sil.t));
        let (ps, pt) = (
            (sil.s[1] - sil.s[0]) / ns as f64,
            (sil.t[1] - sil.t[0]) / nt as f64,
        );
        let weight = ps.max(0.0) * pt.max(0.0) / (m * m);
        // Rows of cells across the hook, from SLIDE rows before it to
        // SLIDE after: the hook slid k rows is the sum of ns of them (its
        // end is measured to a pixel or two).
        let slide = SLIDE as usize;
        let rows: Vec<f64> = (0..ns + 2 * slide)
            .map(|i| {
                let a = sil.s[0] + ps * (i as f64 + 0.5 - slide as f64);
                (0..nt)
                    .map(|j| {
                        let b = sil.t[0] + pt * (j as f64 + 0.5);
                        let q = [a * u[0] + b * v[0], a * u[1] + b * v[1]];
                        if masks.iter().any(|o| o.holds(q, m)) {
                            return -0.5 * weight;
                        }
                        let at = model.project([q[0], q[1], z]);
                        let level = |x: f64| darkness(x, [fg, bg]);
                        // Far brighter than the table on the smoothed
                        // image: an object in front (the taller cube)
                        // hides it, and it tells nothing.
                        if level(sample(smooth, at)) < OCCLUDED {
                            return 0.0;
                        }
                        weight * (level(sample(raw, at)) - 0.5)
                    })
                    .sum()
            })
            .collect();
        for k in 0..=2 * slide {
            let score: f64 = rows[k..k + ns].iter().sum();
            if best.is_none_or(|b| score > b.score) {
                let d = ps * (k as f64 - slide as f64);
                let hook = WRect {
                    u,
                    s: [s[0] + d, s[1] + d],
                    t,
                };
                let mut parts = [None; MAX_PARTS];
                parts[0] = Some(hook);
                best = Some(Template {
                    score,
                    high_end,
                    hook,
                    parts,
                });
            }
        }
    }
    best.expect("two ends tried")
}

/// The footprint of a part at `pose` (the tool frame) of a tool whose
/// handle's footprint is `handle` (axis `u`), with the tool's back end at
/// the handle's high `s` end when `high_end`, moved `d` along the handle.
fn part_rect(handle: &WRect, high_end: bool, bar: Bar, pose: &PartPose, d: f64) -> WRect {
    let u = handle.u;
    let v = [-u[1], u[0]];
    let (cs, ct) = (
        (handle.s[0] + handle.s[1]) / 2.0 + d,
        (handle.t[0] + handle.t[1]) / 2.0,
    );
    let centre = [cs * u[0] + ct * v[0], cs * u[1] + ct * v[1]];
    // The tool frame's +y (toward the back end) and +x (its right).
    let (ay, ax) = if high_end {
        (u, [-v[0], -v[1]])
    } else {
        ([-u[0], -u[1]], v)
    };
    let world = |x: f64, y: f64| [x * ax[0] + y * ay[0], x * ax[1] + y * ay[1]];
    let c = world(pose.centre[0], pose.centre[1]);
    let c = [centre[0] + c[0], centre[1] + c[1]];
    let a = world(pose.axis[0], pose.axis[1]);
    let b = [-a[1], a[0]];
    let (s, t) = (c[0] * a[0] + c[1] * a[1], c[0] * b[0] + c[1] * b[1]);
    WRect {
        u: a,
        s: [s - bar.length / 2.0, s + bar.length / 2.0],
        t: [t - bar.width / 2.0, t + bar.width / 2.0],
    }
}

/// How a bare handle scores: a little above nothing, so that it names a
/// handle with nothing beside it, and any tool whose parts the image bears
/// out beats it.
const BARE_HANDLE: f64 = 1.0;

/// [`template`] for a tool that is not simple: every attached part placed
/// by the tool's definition at the seen handle (`handle`, its footprint;
/// `seen`, its silhouette), with the back end at either end of the handle
/// and slid up to [`SLIDE`] pixels along it, each part's top face scored in
/// one-pixel cells as [`template`] scores a hook (cells on the handle's
/// silhouette or on an earlier part count once, masks as table, occluded
/// cells as nothing); the best placement is kept.
fn template_parts(
    (raw, smooth): (&GrayImage, &GrayImage),
    model: &CameraModel,
    z: f64,
    (seen, handle): (WRect, WRect),
    [fg, bg]: [f64; 2],
    p: &ToolPrior,
    masks: &[WRect],
) -> Template {
    let m = 1.0 / model.pixels_per_metre(z);
    let attached = &p.parts[1.min(p.parts.len())..];
    let attached = &attached[..attached.len().min(MAX_PARTS)];
    let mut best: Option<Template> = None;
    for high_end in [false, true] {
        for k in -(SLIDE as i32)..=(SLIDE as i32) {
            let d = f64::from(k) * m;
            let rects: Vec<WRect> = attached
                .iter()
                .map(|(_, bar, pose)| part_rect(&handle, high_end, *bar, pose, d))
                .collect();
            let mut score = if rects.is_empty() { BARE_HANDLE } else { 0.0 };
            for (i, r) in rects.iter().enumerate() {
                let cells = |a: [f64; 2]| (((a[1] - a[0]) / m).round() as usize).max(1);
                let (ns, nt) = (cells(r.s), cells(r.t));
                let (ps, pt) = ((r.s[1] - r.s[0]) / ns as f64, (r.t[1] - r.t[0]) / nt as f64);
                let weight = ps.max(0.0) * pt.max(0.0) / (m * m);
                let (u, v) = (r.u, [-r.u[1], r.u[0]]);
                for a in 0..ns {
                    for b in 0..nt {
                        let sa = r.s[0] + ps * (a as f64 + 0.5);
                        let tb = r.t[0] + pt * (b as f64 + 0.5);
                        let q = [sa * u[0] + tb * v[0], sa * u[1] + tb * v[1]];
                        if seen.holds(q, 0.0) || rects[..i].iter().any(|o| o.holds(q, 0.0)) {
                            continue;
                        }
                        if masks.iter().any(|o| o.holds(q, m)) {
                            score -= 0.5 * weight;
                            continue;
                        }
                        let at = model.project([q[0], q[1], z]);
                        let level = |x: f64| darkness(x, [fg, bg]);
                        if level(sample(smooth, at)) < OCCLUDED {
                            continue;
                        }
                        score += weight * (level(sample(raw, at)) - 0.5);
                    }
                }
            }
            if best.is_none_or(|b| score > b.score) {
                let mut parts = [None; MAX_PARTS];
                for (slot, r) in parts.iter_mut().zip(&rects) {
                    *slot = Some(*r);
                }
                best = Some(Template {
                    score,
                    high_end,
                    hook: rects.first().copied().unwrap_or(handle),
                    parts,
                });
            }
        }
    }
    best.unwrap_or(Template {
        score: BARE_HANDLE,
        high_end: true,
        hook: handle,
        parts: [None; MAX_PARTS],
    })
}

/// Fits a handle's silhouette on the smoothed image from a rough one
/// (`seed`, on the plane at `z`): its direction, by turning it about its
/// centre to where the profile across it, averaged along it, has the
/// sharpest two edges; its sides, at those edges' gradient peaks; its ends,
/// by following the strip's darkness (between the table's level beside it
/// and the tool's inside it) along its axis to where its sum less a half
/// peaks (eight lighter pixels in a row end the search).
/// `None` when no strip of about the handle's width is found.
fn fit_handle(
    img: &GrayImage,
    model: &CameraModel,
    z: f64,
    seed: WRect,
    shape: HandleShape,
) -> Option<WRect> {
    let m = 1.0 / model.pixels_per_metre(z);
    let at = |u: [f64; 2], s: f64, t: f64| {
        let v = [-u[1], u[0]];
        let p = [s * u[0] + t * v[0], s * u[1] + t * v[1]];
        sample(img, model.project([p[0], p[1], z]))
    };
    let c = [(seed.s[0] + seed.s[1]) / 2.0, (seed.t[0] + seed.t[1]) / 2.0];
    let u0 = seed.u;
    let v0 = [-u0[1], u0[0]];
    let centre = [c[0] * u0[0] + c[1] * v0[0], c[0] * u0[1] + c[1] * v0[1]];
    let half_len = 0.35 * (seed.s[1] - seed.s[0]);
    let reach = shape.width / 2.0 + 4.0 * m;
    let nt = (2.0 * reach / (0.5 * m)).ceil() as usize + 1;
    let ns = ((2.0 * half_len / (2.0 * m)).ceil() as usize).max(3);
    // The profile across the strip turned by `a` radians: t from the
    // centre, and the mean intensity.
    let profile = |a: f64| {
        let (sa, ca) = a.sin_cos();
        let u = [ca * u0[0] - sa * u0[1], sa * u0[0] + ca * u0[1]];
        let v = [-u[1], u[0]];
        let (cs, ct) = (
            centre[0] * u[0] + centre[1] * u[1],
            centre[0] * v[0] + centre[1] * v[1],
        );
        let mut f = vec![0.0; nt];
        for (j, fj) in f.iter_mut().enumerate() {
            let t = ct - reach + j as f64 * 0.5 * m;
            for k in 0..ns {
                let s = cs - half_len + 2.0 * half_len * (k as f64 + 0.5) / ns as f64;
                *fj += at(u, s, t);
            }
            *fj /= ns as f64;
        }
        (u, cs, ct, f)
    };
    // The two edges: the strongest fall and rise of the gradient (two
    // half-pixel steps), to a fraction of a step.
    let edges = |f: &[f64]| {
        let g: Vec<f64> = (2..f.len().saturating_sub(2))
            .map(|j| f[j + 2] - f[j - 2])
            .collect();
        let peak = |sign: f64| {
            let (j, x) = g
                .iter()
                .enumerate()
                .fold((0, f64::NEG_INFINITY), |b, (j, &x)| {
                    if sign * x > b.1 { (j, sign * x) } else { b }
                });
            let frac = if j > 0 && j + 1 < g.len() {
                let (a, b, c) = (sign * g[j - 1], x, sign * g[j + 1]);
                let den = a - 2.0 * b + c;
                if den < 0.0 { 0.5 * (a - c) / den } else { 0.0 }
            } else {
                0.0
            };
            ((j as f64 + frac + 2.0) * 0.5 * m, x)
        };
        (peak(-1.0), peak(1.0))
    };
    let score = |a: f64| {
        let (_, _, _, f) = profile(a);
        let ((_, x), (_, y)) = edges(&f);
        x + y
    };
    let mut best = (score(0.0), 0.0);
    for (step, n) in [(1.0f64, 4), (0.25, 3), (0.05, 5)] {
        let base = best.1;
        for k in -n..=n {
            let a = base + f64::from(k) * step.to_radians();
            if k == 0 {
                continue;
            }
            let sc = score(a);
            if sc > best.0 {
                best = (sc, a);
            }
        }
    }
    let (u, cs, ct, f) = profile(best.1);
    let ((e0, _), (e1, _)) = edges(&f);
    // Dark strip: the fall comes first; a bright one (the tube's wall)
    // rises first. Either way the sides are the two edges.
    let (ta, tb) = (ct - reach + e0.min(e1), ct - reach + e0.max(e1));
    let width = tb - ta;
    if !(width > 0.6 * shape.width && width < 1.7 * shape.width) {
        return None;
    }
    // The levels: the tool's inside, the table's beside.
    let mut inside = vec![];
    let mut beside = vec![];
    for k in 0..ns {
        let s = cs - half_len + 2.0 * half_len * (k as f64 + 0.5) / ns as f64;
        inside.push(at(u, s, (ta + tb) / 2.0));
        beside.push(at(u, s, ta - 3.0 * m));
        beside.push(at(u, s, tb + 3.0 * m));
    }
    let (fg, bg) = (median(inside), median(beside));
    if (fg - bg).abs() < 10.0 {
        return None;
    }
    let dark = |s: f64| {
        let mut x = 0.0;
        for k in 0..5 {
            x += at(u, s, ta + (tb - ta) * (0.2 + 0.15 * f64::from(k)));
        }
        darkness(x / 5.0, [fg, bg])
    };
    // Out from the centre to where the summed darkness less a half peaks:
    // a few pixels that noise lightens inside the handle do not end it,
    // eight in a row do.
    let walk = |dir: f64| {
        let (mut cum, mut best, mut last) = (0.0, 0.0, cs);
        let mut gap = 0;
        let mut k = 1.0;
        while k * m < shape.length {
            let s = cs + dir * k * m;
            let d = dark(s).clamp(-1.0, 2.0);
            cum += d - 0.5;
            if cum > best {
                (best, last) = (cum, s);
            }
            gap = if d > 0.5 { 0 } else { gap + 1 };
            if gap >= 8 {
                break;
            }
            k += 1.0;
        }
        last + dir * 0.5 * m
    };
    Some(WRect {
        u,
        s: [walk(-1.0), walk(1.0)],
        t: [ta, tb],
    })
}

/// Where a hook may lie beside its handle (metres), from the scene's tools.
#[derive(Debug, Clone, Copy)]
struct HookLimits {
    /// How far out from the handle's side it may reach, at most.
    reach: f64,
    /// How far from the handle's end its far face may lie, at most.
    along: f64,
}

impl HookLimits {
    /// The limits of the scene's tools, with a margin.
    fn of(tools: &[ToolPrior]) -> HookLimits {
        let mut out = HookLimits {
            reach: 0.0,
            along: 0.0,
        };
        for t in tools.iter().filter(|t| t.simple) {
            out.reach = out.reach.max(t.hook.1.length);
            out.along = out.along.max(t.offset + t.hook.1.width);
        }
        HookLimits {
            reach: 1.1 * out.reach,
            along: 1.5 * out.along,
        }
    }
}

/// A hook fitted beside a handle.
#[derive(Debug, Clone, Copy)]
struct HookFit {
    /// Whether it reaches out on the handle's high `t` side.
    side_high: bool,
    /// Its span along the handle.
    s: [f64; 2],
    /// Its far side's `t`.
    far: f64,
    /// Its score (the summed darkness above half, in pixels).
    score: f64,
}

/// How dark an intensity `x` is between the table's level `bg` (0) and the
/// tool's `fg` (1); the one scale every fit and template scores on.
fn darkness(x: f64, [fg, bg]: [f64; 2]) -> f64 {
    (x - bg) / (fg - bg)
}

/// The median of some numbers (0 when there are none).
fn median(mut xs: Vec<f64>) -> f64 {
    if xs.is_empty() {
        return 0.0;
    }
    xs.sort_by(f64::total_cmp);
    xs[xs.len() / 2]
}

/// Fits a hook beside the seen handle `h` (a rectangle on the plane at `z`)
/// on the smoothed image: in a window at each end on each side, one-pixel
/// cells scored by their darkness between the table's level (the windows'
/// median) and the tool's (the handle's median) less a half: the rectangle
/// of cells that starts at the handle's side (its first column more tool
/// than table), crosses no [`GAP`] columns more table than tool in a row,
/// and holds the highest sum (a column more table than tool counting
/// thrice). The windows reach a little beyond the longest hook of the
/// scene; the cells of `others` (the other handles) count as table. With
/// it, the tool's level and the table's; `None` when they do not differ,
/// and no fit when no window holds a hook two pixels long.
fn fit_hook(
    img: &GrayImage,
    model: &CameraModel,
    z: f64,
    h: WRect,
    lim: HookLimits,
    others: &[WRect],
) -> Option<([f64; 2], Option<HookFit>)> {
    let m = 1.0 / model.pixels_per_metre(z);
    let (u, v) = (h.u, [-h.u[1], h.u[0]]);
    let at = |s: f64, t: f64| {
        let p = [s * u[0] + t * v[0], s * u[1] + t * v[1]];
        sample(img, model.project([p[0], p[1], z]))
    };
    let (len, wid) = (h.s[1] - h.s[0], h.t[1] - h.t[0]);
    let mut inside = vec![];
    for i in 0..60 {
        for j in 0..3 {
            let s = h.s[0] + len * (0.1 + 0.8 * (f64::from(i) + 0.5) / 60.0);
            let t = h.t[0] + wid * (0.3 + 0.4 * (f64::from(j) + 0.5) / 3.0);
            inside.push(at(s, t));
        }
    }
    let fg = median(inside);
    let ns = (lim.along / m).ceil() as usize + 2;
    let nt = (lim.reach / m).ceil() as usize + 3;
    let cell = |high_end: bool, side_high: bool, i: usize, j: usize| {
        // Rows count inward from a pixel beyond the end, columns outward
        // from the handle's side.
        let di = (i as f64 + 0.5) * m;
        let s = if high_end {
            h.s[1] + m - di
        } else {
            h.s[0] - m + di
        };
        let dj = (j as f64 + 0.5) * m;
        let t = if side_high { h.t[1] + dj } else { h.t[0] - dj };
        (s, t)
    };
    let mut grids = vec![];
    let mut all = vec![];
    for high_end in [false, true] {
        for side_high in [false, true] {
            let mut g = Vec::with_capacity(ns * nt);
            for i in 0..ns {
                for j in 0..nt {
                    let (s, t) = cell(high_end, side_high, i, j);
                    let p = [s * u[0] + t * v[0], s * u[1] + t * v[1]];
                    // Another handle's cells are nobody's hook.
                    let masked = others.iter().any(|o| o.holds(p, m));
                    g.push(if masked { f64::NAN } else { at(s, t) });
                }
            }
            all.extend(g.iter().copied().filter(|x| !x.is_nan()));
            grids.push((high_end, side_high, g));
        }
    }
    let bg = median(all);
    if (bg - fg).abs() < 10.0 {
        return None;
    }
    let mut best: Option<HookFit> = None;
    for (high_end, side_high, g) in grids {
        let d: Vec<f64> = g
            .iter()
            .map(|&x| {
                if x.is_nan() {
                    -0.5
                } else {
                    darkness(x, [fg, bg]).clamp(-1.0, 2.0) - 0.5
                }
            })
            .collect();
        for a in 0..ns {
            let mut col = vec![0.0; nt];
            for b in a..ns {
                for (j, c) in col.iter_mut().enumerate() {
                    *c += d[b * nt + j];
                }
                // Out to the best sum (the window ends a little beyond the
                // longest hook, short of a neighbour's handle).
                let (mut cum, mut score, mut r, mut gap) = (0.0, 0.0, 0, 0);
                for (j, &c) in col.iter().enumerate() {
                    gap = if c > 0.0 { 0 } else { gap + 1 };
                    if gap >= GAP || (j == 0 && c <= 0.0) {
                        break;
                    }
                    // A column more table than tool costs thrice: a gap
                    // to another tool's hook is not crossed for its sake.
                    cum += if c > 0.0 { c } else { 3.0 * c };
                    if cum > score {
                        (score, r) = (cum, j + 1);
                    }
                }
                if r >= 2 && best.is_none_or(|f| score > f.score) {
                    let (sa, _) = cell(high_end, side_high, a, 0);
                    let (sb, _) = cell(high_end, side_high, b, 0);
                    let (_, far) = cell(high_end, side_high, 0, r - 1);
                    let half = if side_high { 0.5 * m } else { -0.5 * m };
                    best = Some(HookFit {
                        side_high,
                        s: [sa.min(sb) - 0.5 * m, sa.max(sb) + 0.5 * m],
                        far: far + half,
                        score,
                    });
                }
            }
        }
    }
    Some(([fg, bg], best))
}

/// A template's cell darker than this (0 the table's level, 1 the tool's;
/// negative is brighter than the table) is hidden by a brighter object.
const OCCLUDED: f64 = -0.6;

/// How far (pixels) a tool's hook is slid along its handle's measured end
/// to meet the image.
const SLIDE: u32 = 3;

/// How far (metres) a measured hook's reach or thickness may lie from the
/// named tool's before the tool's own hook, placed at the measured handle,
/// stands for it.
const HOOK_TOLERANCE: f64 = 0.006;

/// How many columns more table than tool end a hook.
const GAP: usize = 3;

/// The unit major axis of a set of points (their second moments), if they
/// are more than one.
fn principal_axis(points: &[[f64; 2]]) -> Option<[f64; 2]> {
    if points.len() < 2 {
        return None;
    }
    let n = points.len() as f64;
    let (mx, my) = points
        .iter()
        .fold((0.0, 0.0), |(a, b), p| (a + p[0] / n, b + p[1] / n));
    let (mut sxx, mut sxy, mut syy) = (0.0, 0.0, 0.0);
    for p in points {
        let (dx, dy) = (p[0] - mx, p[1] - my);
        sxx += dx * dx;
        sxy += dx * dy;
        syy += dy * dy;
    }
    let angle = 0.5 * (2.0 * sxy).atan2(sxx - syy);
    Some([angle.cos(), angle.sin()])
}

/// The best overall assignment of seen tools to the scene's tools (each
/// used at most once): `names[k]` is the prior of seen tool `k`.
fn assign(seen: &[ToolSeen], tools: &[ToolPrior]) -> Vec<Option<usize>> {
    // Each seen tool's templates are log-likelihood ratios: naming one
    // costs what its template falls short of the seen tool's best. A
    // template that the image does not bear out (more table than tool)
    // names nothing.
    let cost = |t: &ToolSeen, j: usize| {
        let sc = t.templates[j].score;
        if sc <= 0.0 {
            return f64::INFINITY;
        }
        let best = t.templates.iter().map(|x| x.score).fold(sc, f64::max);
        best - sc
    };
    const UNNAMED: f64 = 400.0;
    let (n, m) = (seen.len(), tools.len());
    if m <= 16 && n <= 32 {
        // dp over the seen tools with the set of priors used.
        let states = 1usize << m;
        let mut dp = vec![vec![f64::INFINITY; states]; n + 1];
        let mut choice = vec![vec![None; states]; n + 1];
        dp[0][0] = 0.0;
        for k in 0..n {
            for mask in 0..states {
                let base = dp[k][mask];
                if !base.is_finite() {
                    continue;
                }
                if base + UNNAMED < dp[k + 1][mask] {
                    dp[k + 1][mask] = base + UNNAMED;
                    choice[k + 1][mask] = Some((mask, None));
                }
                for j in 0..m {
                    if mask & (1 << j) != 0 {
                        continue;
                    }
                    let nm = mask | (1 << j);
                    let c = base + cost(&seen[k], j);
                    if c < dp[k + 1][nm] {
                        dp[k + 1][nm] = c;
                        choice[k + 1][nm] = Some((mask, Some(j)));
                    }
                }
            }
        }
        let mut mask = (0..states)
            .min_by(|&a, &b| dp[n][a].total_cmp(&dp[n][b]))
            .unwrap_or(0);
        let mut names = vec![None; n];
        for k in (1..=n).rev() {
            let Some((prev, j)) = choice[k][mask] else {
                break;
            };
            names[k - 1] = j;
            mask = prev;
        }
        names
    } else {
        // Greedy for many tools.
        let mut used = vec![false; m];
        seen.iter()
            .map(|t| {
                let j = (0..m)
                    .filter(|&j| !used[j])
                    .filter(|&j| cost(t, j).is_finite())
                    .min_by(|&a, &b| cost(t, a).total_cmp(&cost(t, b)))?;
                used[j] = true;
                Some(j)
            })
            .collect()
    }
}
