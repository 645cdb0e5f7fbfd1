//! A top-down drawing of the table plane as SVG, written by hand (no
//! dependency): shapes in world metres (y up, `docs/language.md`) flipped
//! into SVG's y-down pixels, a labelled grid in metres, the axes named, the
//! robot's side marked at the bottom and a legend of every shape.
//!
//! Output is deterministic: every number is printed with a fixed number of
//! decimals, so a drawing can be compared byte for byte.

use std::fmt::Write;

/// What a shape is, for its fill colour.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A surface others lie on (the table).
    Surface,
    /// A tube or one of its walls.
    Tube,
    /// A tool's part.
    Tool,
    /// Anything else (the cube).
    Object,
}

impl Kind {
    /// Its fill colour (the legends of other pictures name it).
    pub fn fill(self) -> &'static str {
        match self {
            Kind::Surface => "#f4efe4",
            Kind::Tube => "#c9d6e6",
            Kind::Tool => "#b9d8a8",
            Kind::Object => "#f3b9a2",
        }
    }
}

/// A closed outline in world coordinates (metres), with its label.
#[derive(Debug, Clone)]
pub struct Shape {
    /// The name written on it (or, when it does not fit, its legend number).
    pub name: String,
    /// What the legend says of it after the name (sizes, extent).
    pub detail: String,
    /// Its corners, counter-clockwise or not.
    pub points: Vec<[f64; 2]>,
    /// Its fill.
    pub kind: Kind,
}

/// A dashed line with a label at its end (a tube's halves).
#[derive(Debug, Clone)]
pub struct Line {
    /// The label.
    pub name: String,
    /// One end (metres).
    pub from: [f64; 2],
    /// The other end, where the label is written.
    pub to: [f64; 2],
}

/// A point marked with a circled cross (a camera, a grip).
#[derive(Debug, Clone)]
pub struct Marker {
    /// The short label beside it.
    pub name: String,
    /// What the legend says of it after the name.
    pub detail: String,
    /// Where (metres).
    pub at: [f64; 2],
}

/// Everything drawn, in world coordinates.
#[derive(Debug, Clone, Default)]
pub struct Drawing {
    /// The title above the plot.
    pub title: String,
    /// Outlines, drawn largest first so none hides a smaller one.
    pub shapes: Vec<Shape>,
    /// Dashed lines.
    pub lines: Vec<Line>,
    /// Markers.
    pub markers: Vec<Marker>,
}

/// An axis-aligned box in metres: `[xmin, ymin, xmax, ymax]`.
pub type Bounds = [f64; 4];

/// The smallest box around a set of points.
pub fn bounds_of<'a>(points: impl IntoIterator<Item = &'a [f64; 2]>) -> Bounds {
    points.into_iter().fold(
        [
            f64::INFINITY,
            f64::INFINITY,
            f64::NEG_INFINITY,
            f64::NEG_INFINITY,
        ],
        |b, p| {
            [
                b[0].min(p[0]),
                b[1].min(p[1]),
                b[2].max(p[0]),
                b[3].max(p[1]),
            ]
        },
    )
}

impl Drawing {
    /// The box around every shape, line and marker (a unit box when empty).
    pub fn bounds(&self) -> Bounds {
        let points = self
            .shapes
            .iter()
            .flat_map(|s| s.points.iter())
            .chain(self.lines.iter().flat_map(|l| [&l.from, &l.to]))
            .chain(self.markers.iter().map(|m| &m.at));
        let b = bounds_of(points);
        if b[0].is_finite() {
            b
        } else {
            [0.0, 0.0, 1.0, 1.0]
        }
    }
}

/// The longer side of the plot area (pixels).
const PLOT: f64 = 720.0;
/// Space left of the plot (y tick labels, the y axis' name).
const LEFT: f64 = 70.0;
/// Space above the plot (the title).
const TOP: f64 = 40.0;
/// Space below the plot (x tick labels, the x axis' name, the robot).
const BOTTOM: f64 = 80.0;
/// Label font size (pixels).
const FONT: f64 = 11.0;
/// The smallest font a name is shrunk to before it becomes a number.
const MIN_FONT: f64 = 7.0;
/// Legend line height (pixels).
const LEGEND_LINE: f64 = 15.0;

/// The world-to-pixel map of one drawing and its grid.
struct Frame {
    /// The plotted box in metres, snapped out to grid lines.
    b: Bounds,
    /// Pixels per metre.
    scale: f64,
    /// Grid spacing (metres).
    step: f64,
}

impl Frame {
    fn new(content: Bounds) -> Frame {
        let span = (content[2] - content[0])
            .max(content[3] - content[1])
            .max(0.01);
        let step = [0.01, 0.02, 0.05, 0.1, 0.2, 0.5, 1.0, 2.0, 5.0]
            .into_iter()
            .find(|s| span / s <= 12.0)
            .unwrap_or(10.0);
        // Pad by a fraction of a step so nothing lies on the plot's edge.
        let pad = step / 4.0;
        let b = [
            ((content[0] - pad) / step).floor() * step,
            ((content[1] - pad) / step).floor() * step,
            ((content[2] + pad) / step).ceil() * step,
            ((content[3] + pad) / step).ceil() * step,
        ];
        let scale = PLOT / (b[2] - b[0]).max(b[3] - b[1]);
        Frame { b, scale, step }
    }

    fn width(&self) -> f64 {
        (self.b[2] - self.b[0]) * self.scale
    }

    fn height(&self) -> f64 {
        (self.b[3] - self.b[1]) * self.scale
    }

    /// World (y up) to pixels (y down).
    fn px(&self, p: [f64; 2]) -> [f64; 2] {
        [
            LEFT + (p[0] - self.b[0]) * self.scale,
            TOP + (self.b[3] - p[1]) * self.scale,
        ]
    }

    /// The grid lines' values along one axis, from `lo` to `hi`.
    fn ticks(&self, lo: f64, hi: f64) -> Vec<f64> {
        let (first, last) = (
            (lo / self.step).round() as i64,
            (hi / self.step).round() as i64,
        );
        (first..=last).map(|k| k as f64 * self.step).collect()
    }

    /// Decimals that show the grid's values exactly.
    fn decimals(&self) -> usize {
        match self.step {
            s if s >= 1.0 => 0,
            s if s >= 0.1 => 1,
            _ => 2,
        }
    }
}

/// A pixel coordinate, one decimal, never `-0.0`.
fn n(v: f64) -> String {
    let r = (v * 10.0).round() / 10.0;
    format!("{:.1}", if r == 0.0 { 0.0 } else { r })
}

/// A length or coordinate in metres for a label, at `d` decimals.
pub fn metres(v: f64, d: usize) -> String {
    let s = format!("{v:.d$}");
    if s.trim_start_matches('-')
        .chars()
        .all(|c| c == '0' || c == '.')
    {
        s.trim_start_matches('-').to_string()
    } else {
        s
    }
}

/// `s` as SVG text (XML's five escapes but `'`).
pub fn escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
        .replace('"', "&quot;")
}

/// The width of a label in pixels (an estimate: SVG has no text metrics).
fn text_width(s: &str, font: f64) -> f64 {
    s.chars().count() as f64 * font * 0.6
}

/// A placed label's box in pixels, to keep labels from overlapping.
type Rect = [f64; 4];

fn overlaps(a: &Rect, b: &Rect) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

/// Where a shape's name goes: its centre, along its longer side, turned
/// as that side runs, when it fits inside and clear of labels placed
/// before; else `None` (the shape gets its legend number).
fn label_at(f: &Frame, s: &Shape, taken: &[Rect]) -> Option<Label> {
    let pts: Vec<[f64; 2]> = s.points.iter().map(|p| f.px(*p)).collect();
    let (a, b, c) = (pts.first()?, pts.get(1)?, pts.get(2)?);
    let (e1, e2) = ([b[0] - a[0], b[1] - a[1]], [c[0] - b[0], c[1] - b[1]]);
    let len = |v: [f64; 2]| v[0].hypot(v[1]);
    let (long, short) = if len(e1) >= len(e2) {
        (e1, e2)
    } else {
        (e2, e1)
    };
    // The largest font up to FONT that fits, down to MIN_FONT.
    let chars = s.name.chars().count().max(1) as f64;
    let font = FONT
        .min(len(short) - 2.0)
        .min((len(long) - 6.0) / (0.6 * chars));
    if font < MIN_FONT {
        return None;
    }
    let w = text_width(&s.name, font);
    let mut angle = long[1].atan2(long[0]).to_degrees();
    // Text reads left to right, or bottom to top.
    if angle > 90.0 + 1e-9 {
        angle -= 180.0;
    } else if angle <= -90.0 - 1e-9 {
        angle += 180.0;
    }
    let centre = [
        pts.iter().map(|p| p[0]).sum::<f64>() / pts.len() as f64,
        pts.iter().map(|p| p[1]).sum::<f64>() / pts.len() as f64,
    ];
    let (cos, sin) = (
        angle.to_radians().cos().abs(),
        angle.to_radians().sin().abs(),
    );
    let (hw, hh) = ((w * cos + FONT * sin) / 2.0, (w * sin + FONT * cos) / 2.0);
    let rect = [
        centre[0] - hw,
        centre[1] - hh,
        centre[0] + hw,
        centre[1] + hh,
    ];
    if taken.iter().any(|t| overlaps(t, &rect)) {
        return None;
    }
    Some(Label {
        at: centre,
        angle,
        font,
        rect,
    })
}

/// A name placed on its shape.
struct Label {
    /// Its centre (pixels).
    at: [f64; 2],
    /// Its turn (degrees, clockwise on the page as SVG turns).
    angle: f64,
    /// Its font size.
    font: f64,
    /// Its box (pixels).
    rect: Rect,
}

/// A container's name (a shape other shapes lie on or in): horizontal in
/// its top-left inner corner, clear of what lies inside.
fn corner_label(f: &Frame, s: &Shape, taken: &[Rect]) -> Option<Label> {
    let b = bounds_of(&s.points);
    let tl = f.px([b[0], b[3]]);
    let w = text_width(&s.name, FONT);
    let at = [tl[0] + 4.0 + w / 2.0, tl[1] + 4.0 + FONT / 2.0];
    let rect = [
        at[0] - w / 2.0,
        at[1] - FONT / 2.0,
        at[0] + w / 2.0,
        at[1] + FONT / 2.0,
    ];
    let fits = w + 8.0 <= (b[2] - b[0]) * f.scale && FONT + 8.0 <= (b[3] - b[1]) * f.scale;
    (fits && !taken.iter().any(|t| overlaps(t, &rect))).then_some(Label {
        at,
        angle: 0.0,
        font: FONT,
        rect,
    })
}

/// Whether another shape's centre lies inside this one's bounds.
fn contains_another(d: &Drawing, i: usize) -> bool {
    let b = bounds_of(&d.shapes[i].points);
    d.shapes.iter().enumerate().any(|(j, o)| {
        let c = centroid(&o.points);
        j != i && b[0] < c[0] && c[0] < b[2] && b[1] < c[1] && c[1] < b[3]
    })
}

/// The SVG text of a drawing.
pub fn render(d: &Drawing) -> String {
    let f = Frame::new(d.bounds());
    let (w, h) = (f.width(), f.height());
    let legend_h =
        TOP + LEGEND_LINE * (d.shapes.len() + d.lines.len() + d.markers.len() + 2) as f64;
    let legend_w = legend_width(d);
    let total_w = LEFT + w + 20.0 + legend_w;
    let total_h = (TOP + h + BOTTOM).max(legend_h);
    let mut out = String::new();
    let _ = writeln!(
        out,
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}" font-family="sans-serif" font-size="{}">"#,
        n(total_w),
        n(total_h),
        n(total_w),
        n(total_h),
        n(FONT)
    );
    let _ = writeln!(
        out,
        r##"<rect x="0" y="0" width="{}" height="{}" fill="#ffffff"/>"##,
        n(total_w),
        n(total_h)
    );
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" font-size="14" font-weight="bold">{}</text>"#,
        n(LEFT),
        n(TOP - 16.0),
        escape(&d.title)
    );
    grid(&mut out, &f);
    let labels = shapes(&mut out, &f, d);
    lines_and_markers(&mut out, &f, d);
    axes(&mut out, &f);
    legend(&mut out, d, &labels, LEFT + w + 20.0);
    out.push_str("</svg>\n");
    out
}

/// A drawing small, for a picture of many (the learning timeline's one
/// scene a trial): its outlines alone, largest first as [`render`] draws
/// them, `view` (default: the drawing's bounds; one view for all keeps
/// one scale) fitted into the `size` box (pixels) whose top-left corner is `at`,
/// without grid, labels or legend; each outline carries its name as a
/// tooltip (`<title>`). A `<g>` element, to go inside another SVG.
pub fn sketch(d: &Drawing, view: Option<Bounds>, at: [f64; 2], size: [f64; 2]) -> String {
    let b = view.unwrap_or_else(|| d.bounds());
    let (bw, bh) = ((b[2] - b[0]).max(1e-6), (b[3] - b[1]).max(1e-6));
    let scale = (size[0] / bw).min(size[1] / bh);
    // Centred in the box.
    let ox = at[0] + (size[0] - bw * scale) / 2.0;
    let oy = at[1] + (size[1] - bh * scale) / 2.0;
    let px = |p: &[f64; 2]| [ox + (p[0] - b[0]) * scale, oy + (b[3] - p[1]) * scale];
    let area = |s: &Shape| {
        let r = bounds_of(&s.points);
        (r[2] - r[0]) * (r[3] - r[1])
    };
    let mut order: Vec<&Shape> = d.shapes.iter().collect();
    order.sort_by(|a, c| area(c).total_cmp(&area(a)));
    let mut out = format!(r#"<g class="sketch"><title>{}</title>"#, escape(&d.title));
    out.push('\n');
    for s in order {
        let pts: Vec<String> = s
            .points
            .iter()
            .map(|p| {
                let q = px(p);
                format!("{},{}", n(q[0]), n(q[1]))
            })
            .collect();
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="{}" stroke="#333333" stroke-width="0.5"><title>{}</title></polygon>"##,
            pts.join(" "),
            s.kind.fill(),
            escape(&s.name)
        );
    }
    out.push_str("</g>\n");
    out
}

/// The grid in metres with its values along the bottom and left edges.
fn grid(out: &mut String, f: &Frame) {
    let dec = f.decimals();
    let (x0, y0) = (f.px([f.b[0], f.b[1]]), f.px([f.b[2], f.b[3]]));
    let _ = writeln!(out, r##"<g stroke="#e2e2e2" stroke-width="1">"##);
    for x in f.ticks(f.b[0], f.b[2]) {
        let p = f.px([x, 0.0])[0];
        let _ = writeln!(
            out,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
            n(p),
            n(y0[1]),
            n(p),
            n(x0[1])
        );
    }
    for y in f.ticks(f.b[1], f.b[3]) {
        let p = f.px([0.0, y])[1];
        let _ = writeln!(
            out,
            r#"<line x1="{}" y1="{}" x2="{}" y2="{}"/>"#,
            n(x0[0]),
            n(p),
            n(y0[0]),
            n(p)
        );
    }
    out.push_str("</g>\n");
    let _ = writeln!(out, r##"<g fill="#777777" font-size="10">"##);
    for x in f.ticks(f.b[0], f.b[2]) {
        let p = f.px([x, 0.0])[0];
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" text-anchor="middle">{}</text>"#,
            n(p),
            n(x0[1] + 14.0),
            metres(x, dec)
        );
    }
    for y in f.ticks(f.b[1], f.b[3]) {
        let p = f.px([0.0, y])[1];
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" text-anchor="end">{}</text>"#,
            n(x0[0] - 6.0),
            n(p + 3.5),
            metres(y, dec)
        );
    }
    out.push_str("</g>\n");
}

/// The outlines, largest first, and their names where they fit; returns
/// which shapes (by index) got their name on the drawing.
fn shapes(out: &mut String, f: &Frame, d: &Drawing) -> Vec<bool> {
    let area = |s: &Shape| {
        let b = bounds_of(&s.points);
        (b[2] - b[0]) * (b[3] - b[1])
    };
    let mut order: Vec<usize> = (0..d.shapes.len()).collect();
    order.sort_by(|&a, &b| area(&d.shapes[b]).total_cmp(&area(&d.shapes[a])));
    for &i in &order {
        let s = &d.shapes[i];
        let pts: Vec<String> = s
            .points
            .iter()
            .map(|p| {
                let q = f.px(*p);
                format!("{},{}", n(q[0]), n(q[1]))
            })
            .collect();
        let _ = writeln!(
            out,
            r##"<polygon points="{}" fill="{}" stroke="#333333" stroke-width="1"/>"##,
            pts.join(" "),
            s.kind.fill()
        );
    }
    // Names: smallest shapes first, so a big shape's name yields to them.
    let mut named = vec![false; d.shapes.len()];
    let mut taken: Vec<Rect> = vec![];
    for &i in order.iter().rev() {
        let s = &d.shapes[i];
        let placed = if contains_another(d, i) {
            corner_label(f, s, &taken)
        } else {
            label_at(f, s, &taken)
        };
        let l = match placed {
            Some(l) => {
                taken.push(l.rect);
                named[i] = true;
                l
            }
            None => {
                let tag = (i + 1).to_string();
                let c = f.px(centroid(&s.points));
                let hw = text_width(&tag, 9.0) / 2.0 + 2.0;
                taken.push([c[0] - hw, c[1] - 6.0, c[0] + hw, c[1] + 6.0]);
                let _ = writeln!(
                    out,
                    r##"<text x="{}" y="{}" font-size="9" text-anchor="middle" fill="#aa2200">{}</text>"##,
                    n(c[0]),
                    n(c[1] + 3.0),
                    tag
                );
                continue;
            }
        };
        let _ = writeln!(
            out,
            r#"<text x="{}" y="{}" font-size="{}" text-anchor="middle" transform="rotate({} {} {})">{}</text>"#,
            n(l.at[0]),
            n(l.at[1] + l.font * 0.35),
            n(l.font),
            n(l.angle),
            n(l.at[0]),
            n(l.at[1]),
            escape(&s.name)
        );
    }
    named
}

fn centroid(points: &[[f64; 2]]) -> [f64; 2] {
    let k = points.len().max(1) as f64;
    [
        points.iter().map(|p| p[0]).sum::<f64>() / k,
        points.iter().map(|p| p[1]).sum::<f64>() / k,
    ]
}

fn lines_and_markers(out: &mut String, f: &Frame, d: &Drawing) {
    for l in &d.lines {
        let (a, b) = (f.px(l.from), f.px(l.to));
        let _ = writeln!(
            out,
            r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#1f4e9a" stroke-width="1.5" stroke-dasharray="6 4"/>"##,
            n(a[0]),
            n(a[1]),
            n(b[0]),
            n(b[1])
        );
        // The label past the line's end, in the direction it runs.
        let vertical = (b[0] - a[0]).abs() < (b[1] - a[1]).abs();
        let (x, y, anchor) = if vertical {
            (b[0], b[1] - 5.0, "middle")
        } else {
            (b[0] + 5.0, b[1] + 4.0, "start")
        };
        let _ = writeln!(
            out,
            r##"<text x="{}" y="{}" text-anchor="{}" fill="#1f4e9a" font-size="10">{}</text>"##,
            n(x),
            n(y),
            anchor,
            escape(&l.name)
        );
    }
    for m in &d.markers {
        let c = f.px(m.at);
        let _ = writeln!(
            out,
            r##"<g stroke="#aa2200" stroke-width="1.5" fill="none"><circle cx="{0}" cy="{1}" r="6"/><line x1="{2}" y1="{1}" x2="{3}" y2="{1}"/><line x1="{0}" y1="{4}" x2="{0}" y2="{5}"/></g>"##,
            n(c[0]),
            n(c[1]),
            n(c[0] - 9.0),
            n(c[0] + 9.0),
            n(c[1] - 9.0),
            n(c[1] + 9.0)
        );
        let _ = writeln!(
            out,
            r##"<text x="{}" y="{}" fill="#aa2200" font-size="10">{}</text>"##,
            n(c[0] + 11.0),
            n(c[1] - 8.0),
            escape(&m.name)
        );
    }
}

/// The plot's frame, the axes' names and the robot's side at the bottom.
fn axes(out: &mut String, f: &Frame) {
    let (w, h) = (f.width(), f.height());
    let _ = writeln!(
        out,
        r##"<rect x="{}" y="{}" width="{}" height="{}" fill="none" stroke="#999999"/>"##,
        n(LEFT),
        n(TOP),
        n(w),
        n(h)
    );
    let bottom = TOP + h;
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="end">x (m) → +x: the robot's right</text>"#,
        n(LEFT + w),
        n(bottom + 30.0)
    );
    let (yx, yy) = (LEFT - 48.0, TOP + h / 2.0);
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle" transform="rotate(-90 {} {})">y (m) → +y: away from the robot</text>"#,
        n(yx),
        n(yy),
        n(yx),
        n(yy)
    );
    let _ = writeln!(
        out,
        r##"<rect x="{}" y="{}" width="{}" height="8" fill="#555555"/>"##,
        n(LEFT),
        n(bottom + 44.0),
        n(w)
    );
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" text-anchor="middle" font-weight="bold">the robot's side (front, small y)</text>"#,
        n(LEFT + w / 2.0),
        n(bottom + 68.0)
    );
}

/// The legend's width: its longest line's.
fn legend_width(d: &Drawing) -> f64 {
    let lines = d
        .shapes
        .iter()
        .map(|s| format!("{} {}", s.name, s.detail))
        .chain(d.lines.iter().map(|l| l.name.clone()))
        .chain(d.markers.iter().map(|m| format!("{} {}", m.name, m.detail)));
    lines
        .map(|l| 40.0 + text_width(&l, 10.0))
        .fold(160.0, f64::max)
}

/// Every shape with its number (where its name did not fit) and details.
fn legend(out: &mut String, d: &Drawing, named: &[bool], x: f64) {
    let mut y = TOP + 10.0;
    let _ = writeln!(
        out,
        r#"<text x="{}" y="{}" font-weight="bold">legend (metres)</text>"#,
        n(x),
        n(y)
    );
    for (i, s) in d.shapes.iter().enumerate() {
        y += LEGEND_LINE;
        let tag = if named.get(i).copied().unwrap_or(false) {
            "  ".to_string()
        } else {
            format!("{}", i + 1)
        };
        let _ = writeln!(
            out,
            r##"<rect x="{}" y="{}" width="10" height="10" fill="{}" stroke="#333333"/><text x="{}" y="{}" fill="#aa2200" font-size="9">{}</text><text x="{}" y="{}" font-size="10">{} {}</text>"##,
            n(x),
            n(y - 9.0),
            s.kind.fill(),
            n(x + 14.0),
            n(y),
            tag,
            n(x + 30.0),
            n(y),
            escape(&s.name),
            escape(&s.detail)
        );
    }
    for l in &d.lines {
        y += LEGEND_LINE;
        let _ = writeln!(
            out,
            r##"<line x1="{}" y1="{}" x2="{}" y2="{}" stroke="#1f4e9a" stroke-dasharray="4 2"/><text x="{}" y="{}" font-size="10">{}</text>"##,
            n(x),
            n(y - 4.0),
            n(x + 24.0),
            n(y - 4.0),
            n(x + 30.0),
            n(y),
            escape(&l.name)
        );
    }
    for m in &d.markers {
        y += LEGEND_LINE;
        let _ = writeln!(
            out,
            r##"<circle cx="{}" cy="{}" r="4" stroke="#aa2200" fill="none"/><text x="{}" y="{}" font-size="10">{} {}</text>"##,
            n(x + 5.0),
            n(y - 4.0),
            n(x + 30.0),
            n(y),
            escape(&m.name),
            escape(&m.detail)
        );
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn square(name: &str, x: f64, y: f64, side: f64) -> Shape {
        Shape {
            name: name.to_string(),
            detail: String::new(),
            points: vec![[x, y], [x + side, y], [x + side, y + side], [x, y + side]],
            kind: Kind::Object,
        }
    }

    #[test]
    fn the_world_y_axis_points_up_the_page() {
        let f = Frame::new([0.0, 0.0, 1.0, 1.0]);
        assert!(f.px([0.0, 0.9])[1] < f.px([0.0, 0.1])[1]);
        assert!(f.px([0.9, 0.0])[0] > f.px([0.1, 0.0])[0]);
    }

    #[test]
    fn the_same_drawing_renders_to_the_same_text() {
        let d = Drawing {
            title: "t".into(),
            shapes: vec![square("a", 0.0, 0.0, 0.1), square("b", 0.3, 0.1, 0.05)],
            ..Drawing::default()
        };
        assert_eq!(render(&d), render(&d));
        assert!(render(&d).contains(">a</text>"));
    }

    #[test]
    fn a_name_too_long_for_its_shape_becomes_a_legend_number() {
        let d = Drawing {
            title: "t".into(),
            shapes: vec![
                square("big", 0.0, 0.0, 1.0),
                square("a_very_long_name_indeed", 0.5, 0.5, 0.01),
            ],
            ..Drawing::default()
        };
        let svg = render(&d);
        assert!(!svg.contains(">a_very_long_name_indeed</text><"));
        assert!(svg.contains(r##"fill="#aa2200">2</text>"##));
    }

    #[test]
    fn negative_zero_is_printed_as_zero() {
        assert_eq!(n(-0.01), "0.0");
        assert_eq!(metres(-0.0001, 2), "0.00");
        assert_eq!(metres(-0.25, 2), "-0.25");
    }
}
