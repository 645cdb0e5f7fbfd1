//! The study report's charts (`faber study --report DIR`): grouped bars,
//! horizontal bars and line charts, each a standalone SVG document written
//! by hand (no dependency). The caller builds the data; this module draws.
//!
//! Output is deterministic: every coordinate is printed with one decimal and
//! every tick value by one rule, so the same data gives the same bytes.
//! Nothing panics: empty or all-NaN data gives a chart saying "no data".

use std::fmt::Write;

/// One named series of values (one value per category for [`bars`]).
#[derive(Debug, Clone, PartialEq)]
pub struct Series {
    /// Its name in the legend.
    pub name: String,
    /// Its values, one per category; NaN or negative draws no bar.
    pub values: Vec<f64>,
}

/// One line of a line chart.
#[derive(Debug, Clone, PartialEq)]
pub struct Line {
    /// Its legend entry (a weak line's: the entry all weak lines share).
    pub name: String,
    /// Its points (x, y) in data units, in drawing order.
    pub points: Vec<(f64, f64)>,
    /// Thick and dark (the median), else thin and light (one seed).
    pub strong: bool,
}

/// A chart's labels.
#[derive(Debug, Clone, Copy)]
pub struct Labels<'a> {
    /// The title above the chart.
    pub title: &'a str,
    /// The x axis' name.
    pub x: &'a str,
    /// The y axis' name.
    pub y: &'a str,
}

/// The document's width and (but for [`hbars`]) height, in pixels.
const W: f64 = 720.0;
const H: f64 = 400.0;
/// Margins around the plot area; one horizontal bar's row (pixels).
const LEFT: f64 = 70.0;
const TOP: f64 = 44.0;
const BOTTOM: f64 = 56.0;
const RIGHT: f64 = 20.0;
const ROW: f64 = 24.0;
/// The series' colours, the first the darkest; weak lines' colour.
const PALETTE: [&str; 6] = [
    "#1f4e9a", "#d9622b", "#2e8b57", "#8e44ad", "#c9a227", "#17a2b8",
];
const WEAK: &str = "#b8c7dc";
/// Attributes: text anchors, tick values, grid lines, the reference line.
const MID: &str = r#"text-anchor="middle""#;
const END: &str = r#"text-anchor="end""#;
const TICK_X: &str = r##"text-anchor="middle" fill="#555555""##;
const TICK_Y: &str = r##"text-anchor="end" fill="#555555""##;
const GRID: &str = r##"stroke="#e2e2e2""##;
const REFERENCE: &str = r##"stroke="#aa2200" stroke-width="1.5" stroke-dasharray="6 4""##;
const CAPTION: &str = r##"text-anchor="end" fill="#aa2200""##;

fn colour(i: usize) -> &'static str {
    PALETTE[i % PALETTE.len()]
}

/// Whether a value gets a bar.
fn drawable(v: f64) -> bool {
    v.is_finite() && v >= 0.0
}

/// The largest drawable value (NaN when there is none).
fn peak(values: impl IntoIterator<Item = f64>) -> f64 {
    values
        .into_iter()
        .filter(|&v| drawable(v))
        .fold(f64::NAN, f64::max)
}

/// A pixel coordinate, one decimal, never `-0.0`.
fn n(v: f64) -> String {
    let r = (v * 10.0).round() / 10.0;
    format!("{:.1}", if r == 0.0 { 0.0 } else { r })
}

/// A tick's or value's label: integers without decimals, else up to two.
fn num(v: f64) -> String {
    let s = format!("{v:.2}");
    let s = s.trim_end_matches('0').trim_end_matches('.');
    if s == "-0" { "0".into() } else { s.into() }
}

fn escape(s: &str) -> String {
    let s = s.replace('&', "&amp;").replace('<', "&lt;");
    s.replace('>', "&gt;").replace('"', "&quot;")
}

/// The widest label's width at the 12-pixel font (an estimate: SVG has no
/// text metrics).
fn widest<'a>(labels: impl IntoIterator<Item = &'a str>) -> f64 {
    let chars = labels.into_iter().map(|s| s.chars().count()).max();
    chars.unwrap_or(0) as f64 * 7.2
}

/// A label cut to 36 characters (35 and an ellipsis), so bars keep room.
fn clip(s: &str) -> String {
    if s.chars().count() <= 36 {
        return s.into();
    }
    s.chars().take(35).chain(['…']).collect()
}

/// A "nice" axis top for a maximum value: the smallest of 1, 2, 2.5, 5
/// times a power of ten that is >= `v` (`v` <= 0, NaN or infinite gives 1).
pub fn nice_max(v: f64) -> f64 {
    if !v.is_finite() || v <= 0.0 {
        return 1.0;
    }
    // Divide for negative powers: 2.5 / 10 is exact, 2.5 * 0.1 is not.
    let scaled = |m: f64, e: i32| {
        if e >= 0 {
            m * 10f64.powi(e)
        } else {
            m / 10f64.powi(-e)
        }
    };
    let e0 = v.log10().floor() as i32;
    (e0 - 1..=e0 + 1)
        .flat_map(|e| [1.0, 2.0, 2.5, 5.0].map(|m| scaled(m, e)))
        .find(|c| c.is_finite() && *c >= v)
        .unwrap_or(v)
}

/// One axis' data range and tick spacing.
struct Axis {
    lo: f64,
    hi: f64,
    step: f64,
}

impl Axis {
    /// From zero to `top` (a bad top: 1), in five steps.
    fn from_zero(top: f64) -> Axis {
        let hi = if top.is_finite() && top > 0.0 {
            top
        } else {
            1.0
        };
        let (lo, step) = (0.0, hi / 5.0);
        Axis { lo, hi, step }
    }

    /// Around `lo..=hi` (widened when empty), snapped out to a nice step.
    fn around(lo: f64, hi: f64) -> Axis {
        let (lo, hi) = match hi - lo {
            d if d > 0.0 => (lo, hi),
            _ if lo == 0.0 => (0.0, 1.0),
            _ => (lo - 1.0, hi + 1.0),
        };
        let step = nice_max((hi - lo) / 5.0);
        let lo = (lo / step + 1e-9).floor() * step;
        let hi = (hi / step - 1e-9).ceil() * step;
        Axis { lo, hi, step }
    }

    /// Where `v` falls: 0 at `lo`, 1 at `hi`.
    fn frac(&self, v: f64) -> f64 {
        let span = self.hi - self.lo;
        let good = span > 0.0 && span.is_finite();
        if good { (v - self.lo) / span } else { 0.5 }
    }

    fn ticks(&self) -> Vec<f64> {
        let k = ((self.hi - self.lo) / self.step).round().clamp(0.0, 50.0) as usize;
        (0..=k).map(|i| self.lo + i as f64 * self.step).collect()
    }
}

/// The plot area in pixels.
struct Area {
    left: f64,
    top: f64,
    right: f64,
    bottom: f64,
}

impl Area {
    /// The plot area from `left` to `right` of a chart `h` high.
    fn new(left: f64, right: f64, h: f64) -> Area {
        let (top, bottom) = (TOP, h - BOTTOM);
        Area {
            left,
            top,
            right,
            bottom,
        }
    }

    fn x(&self, a: &Axis, v: f64) -> f64 {
        self.left + a.frac(v) * (self.right - self.left)
    }

    fn y(&self, a: &Axis, v: f64) -> f64 {
        self.bottom - a.frac(v) * (self.bottom - self.top)
    }
}

/// An SVG document being written.
struct Doc(String);

impl Doc {
    /// The opening, white background and title of a chart `h` high.
    fn new(h: f64, title: &str) -> Doc {
        let (w, hh, mut doc) = (n(W), n(h), Doc(String::new()));
        let _ = writeln!(
            doc.0,
            r#"<svg xmlns="http://www.w3.org/2000/svg" width="{w}" height="{hh}" viewBox="0 0 {w} {hh}" font-family="sans-serif" font-size="12">"#
        );
        doc.rect([0.0, 0.0, W, h], r##"fill="#ffffff""##, "");
        let bold = r#"font-size="15" font-weight="bold" text-anchor="middle""#;
        doc.text([W / 2.0, 26.0], bold, title);
        doc
    }

    /// One element: `names` (space-separated) set to `values` in pixels,
    /// then `attrs` as given, then `body` (escaped already) if any.
    fn el(&mut self, tag: &str, names: &str, values: &[f64], attrs: &str, body: &str) {
        let _ = write!(self.0, "<{tag}");
        for (k, v) in names.split(' ').zip(values) {
            let _ = write!(self.0, r#" {k}="{}""#, n(*v));
        }
        if !attrs.is_empty() {
            let _ = write!(self.0, " {attrs}");
        }
        let _ = match body {
            "" => writeln!(self.0, "/>"),
            _ => writeln!(self.0, ">{body}</{tag}>"),
        };
    }

    fn text(&mut self, at: [f64; 2], attrs: &str, s: &str) {
        self.el("text", "x y", &at, attrs, &escape(s));
    }

    fn line(&mut self, p: [f64; 4], attrs: &str) {
        self.el("line", "x1 y1 x2 y2", &p, attrs, "");
    }

    fn rect(&mut self, r: [f64; 4], attrs: &str, body: &str) {
        self.el("rect", "x y width height", &r, attrs, body);
    }

    /// Grid lines at the x axis' ticks (values below) and at the y axis'
    /// (values at the left).
    fn grid(&mut self, a: &Area, xa: Option<&Axis>, ya: Option<&Axis>) {
        if let Some(xa) = xa {
            for t in xa.ticks() {
                let x = a.x(xa, t);
                self.line([x, a.top, x, a.bottom], GRID);
                self.text([x, a.bottom + 16.0], TICK_X, &num(t));
            }
        }
        if let Some(ya) = ya {
            for t in ya.ticks() {
                let y = a.y(ya, t);
                self.line([a.left, y, a.right, y], GRID);
                self.text([a.left - 6.0, y + 4.0], TICK_Y, &num(t));
            }
        }
    }

    /// The axis lines, the axes' names (the y name at `yx`), the legend
    /// (a coloured key and a name per entry) and the document's end.
    fn finish(mut self, a: &Area, labels: &Labels, yx: f64, keys: &[(&str, &str)]) -> String {
        let [l, t, r, b] = [a.left, a.top, a.right, a.bottom].map(n);
        let axis = r##"fill="none" stroke="#555555""##;
        let _ = writeln!(
            self.0,
            r#"<polyline points="{l},{t} {l},{b} {r},{b}" {axis}/>"#
        );
        let (mx, my) = ((a.left + a.right) / 2.0, (a.top + a.bottom) / 2.0);
        self.text([mx, a.bottom + 40.0], MID, labels.x);
        let turn = format!(r#"{MID} transform="rotate(-90 {} {})""#, n(yx), n(my));
        self.text([yx, my], &turn, labels.y);
        for (i, (fill, name)) in keys.iter().enumerate() {
            let y = a.top + i as f64 * 18.0;
            let key = format!(r#"class="key" fill="{fill}""#);
            self.rect([a.right + 20.0, y, 12.0, 12.0], &key, "");
            self.text([a.right + 38.0, y + 10.0], "", name);
        }
        self.0 + "</svg>\n"
    }
}

/// A chart `h` high with its title and "no data" in the middle.
fn no_data(title: &str, h: f64) -> String {
    let mut doc = Doc::new(h, title);
    doc.text([W / 2.0, h / 2.0], MID, "no data");
    doc.0 + "</svg>\n"
}

/// The legend's width for its entries (0 without entries).
fn legend_width(keys: &[(&str, &str)]) -> f64 {
    let w = widest(keys.iter().map(|k| k.1));
    if keys.is_empty() {
        0.0
    } else {
        (w + 40.0).clamp(100.0, 220.0)
    }
}

/// Grouped vertical bars: one group per category (labels under the x axis,
/// only every k-th when they would overlap), one bar per series in each
/// group, a legend naming the series when there are two or more.
/// `reference`: an optional horizontal dashed line at y with a caption
/// (e.g. `(0.95, "target 95 %")`). `y_max`: the axis top (None: from the
/// data and the reference, rounded up by [`nice_max`]). Values that are
/// NaN or negative are drawn as no bar; values above `y_max` are cut off.
pub fn bars(
    labels: &Labels,
    categories: &[String],
    series: &[Series],
    y_max: Option<f64>,
    reference: Option<(f64, &str)>,
) -> String {
    let k = categories.len();
    let most = peak(series.iter().flat_map(|s| s.values.iter().take(k).copied()));
    if most.is_nan() {
        return no_data(labels.title, H);
    }
    let reference = reference.filter(|r| drawable(r.0));
    let top = match y_max {
        Some(t) if t.is_finite() && t > 0.0 => t,
        _ => nice_max(reference.map_or(most, |r| most.max(r.0))),
    };
    let named = series.iter().enumerate().filter(|_| series.len() > 1);
    let keys: Vec<_> = named.map(|(j, s)| (colour(j), s.name.as_str())).collect();
    let area = Area::new(LEFT, W - RIGHT - legend_width(&keys), H);
    let axis = Axis::from_zero(top);
    let mut doc = Doc::new(H, labels.title);
    doc.grid(&area, None, Some(&axis));
    let gw = (area.right - area.left) / k as f64;
    let bw = gw * 0.8 / series.len() as f64;
    let gap = if bw > 4.0 { 1.0 } else { 0.0 };
    let every = ((widest(categories.iter().map(String::as_str)) + 8.0) / gw).ceil();
    for (i, cat) in categories.iter().enumerate() {
        let gx = area.left + i as f64 * gw;
        for (j, s) in series.iter().enumerate() {
            let v = s.values.get(i).copied().unwrap_or(f64::NAN);
            if !drawable(v) {
                continue;
            }
            let (x, y) = (gx + 0.1 * gw + j as f64 * bw, area.y(&axis, v.min(top)));
            let fill = format!(r#"class="bar" fill="{}""#, colour(j));
            let tip = escape(&format!("{cat}, {}: {}", s.name, num(v)));
            let r = [x, y, bw - gap, area.bottom - y];
            doc.rect(r, &fill, &format!("<title>{tip}</title>"));
        }
        if i % (every.max(1.0) as usize) == 0 {
            let at = [gx + gw / 2.0, area.bottom + 16.0];
            doc.text(at, r#"class="cat" text-anchor="middle""#, cat);
        }
    }
    if let Some((r, caption)) = reference.filter(|r| r.0 <= top) {
        let y = area.y(&axis, r);
        doc.line([area.left, y, area.right, y], REFERENCE);
        doc.text([area.right - 4.0, y - 5.0], CAPTION, caption);
    }
    doc.finish(&area, labels, LEFT - 50.0, &keys)
}

/// Horizontal bars, one per item in the order given (label at the left,
/// value printed at the bar's end; NaN or negative: no bar), for counts by
/// cause. The chart grows in height with the number of items.
pub fn hbars(labels: &Labels, items: &[(String, f64)]) -> String {
    let h = TOP + ROW * items.len().max(3) as f64 + BOTTOM;
    let most = peak(items.iter().map(|i| i.1));
    if most.is_nan() {
        return no_data(labels.title, h);
    }
    let names: Vec<String> = items.iter().map(|i| clip(&i.0)).collect();
    let left = 30.0 + widest(names.iter().map(String::as_str)).max(40.0);
    let area = Area::new(left, W - 70.0, h);
    let axis = Axis::from_zero(nice_max(most));
    let mut doc = Doc::new(h, labels.title);
    doc.grid(&area, Some(&axis), None);
    for (i, (name, &(_, v))) in names.iter().zip(items).enumerate() {
        let y = TOP + i as f64 * ROW;
        doc.text([area.left - 6.0, y + 16.0], END, name);
        if drawable(v) {
            let end = area.x(&axis, v);
            let fill = format!(r#"class="bar" fill="{}""#, colour(0));
            let r = [area.left, y + 4.0, end - area.left, ROW - 8.0];
            doc.rect(r, &fill, "");
            doc.text([end + 4.0, y + 16.0], "", &num(v));
        }
    }
    doc.finish(&area, labels, 16.0, &[])
}

/// A line chart: weak lines (one seed) thin and light, strong lines (the
/// median) thick and dark, drawn last so they lie on top. Each strong line
/// is named in the legend; the weak lines share one entry, named by the
/// first weak line (e.g. "each seed"). Points with NaN are skipped.
pub fn lines(labels: &Labels, lines: &[Line]) -> String {
    let finite = |&(x, y): &(f64, f64)| x.is_finite() && y.is_finite();
    let (mut lo, mut hi) = ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]);
    let all = lines.iter().flat_map(|l| l.points.iter().copied());
    for (x, y) in all.filter(finite) {
        (lo, hi) = ([lo[0].min(x), lo[1].min(y)], [hi[0].max(x), hi[1].max(y)]);
    }
    if lo[0] > hi[0] {
        return no_data(labels.title, H);
    }
    let weak = lines.iter().filter(|l| !l.strong).map(|l| (l, WEAK, 1.0));
    let strong = lines.iter().filter(|l| l.strong).enumerate();
    let strong = strong.map(|(k, l)| (l, colour(k), 2.5));
    let mut keys: Vec<_> = strong.clone().map(|(l, c, _)| (c, &l.name[..])).collect();
    if let Some(w) = lines.iter().find(|l| !l.strong) {
        keys.push((WEAK, w.name.as_str()));
    }
    let area = Area::new(LEFT, W - RIGHT - legend_width(&keys), H);
    let xa = Axis::around(lo[0], hi[0]);
    let ya = Axis::around(lo[1].min(0.0), hi[1]);
    let mut doc = Doc::new(H, labels.title);
    doc.grid(&area, Some(&xa), Some(&ya));
    let at = |(x, y): (f64, f64)| [area.x(&xa, x), area.y(&ya, y)];
    for (l, stroke, width) in weak.chain(strong) {
        let pts: Vec<[f64; 2]> = l.points.iter().copied().filter(finite).map(at).collect();
        let title = format!("<title>{}</title>", escape(&l.name));
        if let [p] = pts.as_slice() {
            let fill = format!(r#"class="line" fill="{stroke}""#);
            let c = [p[0], p[1], width + 1.5];
            doc.el("circle", "cx cy r", &c, &fill, &title);
        } else if !pts.is_empty() {
            let mut d = String::new();
            for p in &pts {
                let _ = write!(d, "{},{} ", n(p[0]), n(p[1]));
            }
            let style = format!(r#"fill="none" stroke="{stroke}" stroke-width="{width}""#);
            let (d, svg) = (d.trim_end(), &mut doc.0);
            let _ = writeln!(
                svg,
                r#"<polyline class="line" points="{d}" {style}>{title}</polyline>"#
            );
        }
    }
    doc.finish(&area, labels, LEFT - 50.0, &keys)
}

/// Charts (each a document from this module) one above the other in one
/// SVG document, each kept whole as a nested `<svg>` (`faber eval --svg`:
/// success per place above success per tool).
pub fn stack(charts: &[String]) -> String {
    let height = |c: &str| -> f64 {
        c.split_once("height=\"")
            .and_then(|(_, rest)| rest.split_once('"'))
            .and_then(|(h, _)| h.parse().ok())
            .unwrap_or(H)
    };
    let total: f64 = charts.iter().map(|c| height(c)).sum();
    let mut out = format!(
        r#"<svg xmlns="http://www.w3.org/2000/svg" width="{}" height="{}" viewBox="0 0 {} {}">"#,
        n(W),
        n(total),
        n(W),
        n(total)
    );
    out.push('\n');
    let mut y = 0.0;
    for c in charts {
        // The chart's root opens at `<svg `: placed at its offset.
        let placed = c.replacen("<svg ", &format!(r#"<svg x="0" y="{}" "#, n(y)), 1);
        out.push_str(&placed);
        y += height(c);
    }
    out.push_str("</svg>\n");
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    const L: Labels = Labels {
        title: "t",
        x: "x",
        y: "y",
    };

    fn series(name: &str, values: &[f64]) -> Series {
        let (name, values) = (name.into(), values.to_vec());
        Series { name, values }
    }

    fn line(name: &str, points: &[(f64, f64)], strong: bool) -> Line {
        let (name, points) = (name.into(), points.to_vec());
        Line {
            name,
            points,
            strong,
        }
    }

    fn cats(k: usize) -> Vec<String> {
        (0..k).map(|i| format!("c{i:02}")).collect()
    }

    /// Checks the document is closed and has no bad number; its bars.
    fn bar_count(svg: &str) -> usize {
        assert_eq!(svg.matches("<svg").count(), 1);
        assert_eq!(svg.matches("</svg>").count(), 1);
        assert!(svg.ends_with("</svg>\n"), "{svg}");
        assert!(!svg.contains("NaN") && !svg.contains("inf"), "{svg}");
        svg.matches(r#"class="bar""#).count()
    }

    #[test]
    fn nice_max_rounds_up_to_one_two_two_and_a_half_or_five() {
        let some = [
            (0.0, 1.0),
            (f64::NAN, 1.0),
            (-3.0, 1.0),
            (3.2, 5.0),
            (0.96, 1.0),
        ];
        let more = [
            (1.0, 1.0),
            (120.0, 200.0),
            (2.1, 2.5),
            (0.22, 0.25),
            (1e3, 1e3),
        ];
        for (v, top) in some.into_iter().chain(more) {
            assert_eq!(nice_max(v), top, "nice_max({v})");
        }
        let ticks = [2.0, 0.25, 0.6000001, -0.0001, 120.0].map(num);
        assert_eq!(ticks, ["2", "0.25", "0.6", "0", "120"]);
    }

    #[test]
    fn bars_draw_each_drawable_value_with_a_legend_and_reference() {
        let a = series("alpha", &[1.0, f64::NAN, 3.0]);
        let s = [a, series("beta", &[2.0, -1.0, 0.5])];
        let svg = bars(&L, &cats(3), &s, None, Some((0.95, "target 95 %")));
        assert_eq!(bar_count(&svg), 4);
        assert_eq!(svg.matches(r#"class="key""#).count(), 2);
        assert!(svg.contains(">alpha</text>") && svg.contains(">beta</text>"));
        assert!(svg.contains(">target 95 %</text>") && svg.contains("dasharray"));
        let one = bars(&L, &cats(3), &s[..1], Some(5.0), None);
        assert_eq!(bar_count(&one), 2);
        assert!(!one.contains(r#"class="key""#) && one.contains(">5</text>"));
        let many = bars(&L, &cats(100), &[series("s", &[1.0; 100])], None, None);
        assert_eq!(bar_count(&many), 100);
        let labelled = many.matches(r#"class="cat""#).count();
        assert!((2..100).contains(&labelled), "{labelled}");
    }

    #[test]
    fn text_is_escaped() {
        let l = Labels {
            title: "a<b & \"c\"",
            x: "x>y",
            y: "y",
        };
        let svg = bars(&l, &["p<q".into()], &[series("s", &[1.0])], None, None);
        assert!(svg.contains("a&lt;b &amp; &quot;c&quot;") && !svg.contains("a<b"));
        assert!(svg.contains("x&gt;y") && svg.contains("p&lt;q"));
        assert!(hbars(&l, &[("a<b".into(), 2.0)]).contains(">a&lt;b</text>"));
        let ls = lines(&l, &[line("m<n", &[(0.0, 1.0), (1.0, 2.0)], true)]);
        assert!(ls.contains(">m&lt;n</text>"));
    }

    #[test]
    fn nothing_to_draw_says_no_data() {
        let nan = [series("s", &[f64::NAN, f64::NAN])];
        let ls = [line("m", &[], true), line("s", &[(f64::NAN, 1.0)], false)];
        for svg in [
            bars(&L, &[], &[], None, None),
            bars(&L, &cats(2), &[], None, None),
            bars(&L, &cats(2), &nan, None, Some((0.5, "r"))),
            hbars(&L, &[]),
            hbars(&L, &[("a".into(), f64::NAN)]),
            lines(&L, &[]),
            lines(&L, &ls),
        ] {
            assert_eq!(bar_count(&svg), 0);
            assert!(svg.contains(">no data</text>"), "{svg}");
        }
    }

    #[test]
    fn horizontal_bars_grow_with_their_items() {
        let items: Vec<_> = (0..10)
            .map(|i| (format!("cause {i}"), f64::from(i)))
            .collect();
        let svg = hbars(&L, &items);
        assert_eq!(bar_count(&svg), 10);
        assert!(svg.contains(">cause 9</text>") && svg.contains(">9</text>"));
        assert!(svg.contains(r#"height="340.0""#));
        assert!(hbars(&L, &items[..3]).contains(r#"height="172.0""#));
        assert!(hbars(&L, &[("x".repeat(100), 1.0)]).contains('…'));
    }

    #[test]
    fn strong_lines_are_named_and_drawn_last() {
        let ls = [
            line("median", &[(1.0, 0.2), (2.0, 0.6), (3.0, 0.9)], true),
            line("each seed", &[(1.0, 0.1), (2.0, 0.5)], false),
            line("seed 2", &[(1.0, 0.3), (2.0, f64::NAN), (3.0, 1.0)], false),
        ];
        let svg = lines(&L, &ls);
        assert_eq!(bar_count(&svg), 0);
        assert_eq!(svg.matches(r#"class="line""#).count(), 3);
        assert_eq!(svg.matches(">each seed</text>").count(), 1);
        assert!(svg.contains(">median</text>") && !svg.contains(">seed 2</text>"));
        let m = svg.find("<title>median</title>");
        let s = svg.find("<title>seed 2</title>");
        assert!(m.is_some() && s.is_some() && m > s);
    }

    #[test]
    fn a_point_a_flat_line_and_negative_values_still_draw() {
        let one: &[(f64, f64)] = &[(2.0, 0.5)];
        for pts in [
            one,
            &[(3.0, 0.0), (3.0, 0.0)],
            &[(-5.0, -2.0), (-1.0, -7.5)],
        ] {
            let svg = lines(&L, &[line("l", pts, false)]);
            assert_eq!(bar_count(&svg), 0);
            assert_eq!(svg.matches(r#"class="line""#).count(), 1);
        }
    }

    #[test]
    fn the_same_data_gives_the_same_bytes() {
        let s = [series("a", &[1.0, 2.5]), series("b", &[0.3, 4.0])];
        let b = || bars(&L, &cats(2), &s, None, Some((2.0, "r")));
        assert_eq!(b(), b());
        let ls = [line("m", &[(0.0, 1.0), (1.0, 3.0)], true)];
        assert_eq!(lines(&L, &ls), lines(&L, &ls));
        let items = [("a".to_string(), 3.0)];
        assert_eq!(hbars(&L, &items), hbars(&L, &items));
    }
}
