//! Perception over noisy views of the tool zoo (`runtime/sim-tests/data/
//! zoo.fab`: thirteen tools of every kind the language defines, two with
//! near-identical definitions, two touching in the image), at the camera
//! noise the zoo's scene gives (σ = 0.21, tube_pull's): how many tools are
//! found, named right, named wrong or held back as uncertain, and the
//! extent error of every part of the tools named right (the largest of its
//! four sides' errors against the simulator's solids), per kind of tool.
//! `cargo bench -p faber-sim-tests --bench zoo`; `ZOO_VIEWS` (default 100)
//! and `ZOO_SEED` (the first view's seed, default 1) choose other views.

use faber_sim::perceive::{Class, MIN_MARGIN};
use faber_sim::sim::{Options, Sim};
use faber_world::Backend;
use std::collections::BTreeMap;
use std::time::Instant;

fn main() {
    let d = faber_tests::compile_shipped("runtime/sim-tests/data/zoo.fab");
    let scene = d.scenes[0].clone();
    let var = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let (views, first) = (var("ZOO_VIEWS", 100), var("ZOO_SEED", 1));
    let tools: Vec<_> = d
        .tools
        .iter()
        .filter(|t| scene.placements.iter().any(|p| p.object == t.name))
        .collect();
    // Per tool: [views, found, named right, named wrong, uncertain], and its
    // parts' errors (metres) when named right.
    let mut counts: BTreeMap<String, [usize; 5]> = BTreeMap::new();
    let mut errors: BTreeMap<String, Vec<f64>> = BTreeMap::new();
    let mut wrong: Vec<(u64, String, String)> = vec![];
    let started = Instant::now();
    for k in 0..views {
        let seed = first + k;
        let mut sim = Sim::new(d.clone(), None, Options::default());
        sim.reset(&scene, seed).expect("reset");
        let truth = sim.ground_truth().expect("truth");
        let (_, p) = sim.perceive_view().expect("a view").expect("a camera");
        for t in &tools {
            let name = d.name(t.name).to_string();
            let c = counts.entry(name.clone()).or_default();
            c[0] += 1;
            let handle = t.parts[0].object;
            let Some((_, te)) = truth.extents.iter().find(|(o, _)| *o == handle) else {
                continue;
            };
            let (hx, hy) = ((te.xmin + te.xmax) / 2.0, (te.ymin + te.ymax) / 2.0);
            // The detection whose handle is this tool's (nearest, within a
            // handle's width).
            let det = p
                .detections
                .iter()
                .filter(|x| matches!(x.class, Class::Tool | Class::Unnamed))
                .find(|x| {
                    let h = x.parts.first().map_or(x.extent, |(_, e)| *e);
                    let (cx, cy) = ((h.xmin + h.xmax) / 2.0, (h.ymin + h.ymax) / 2.0);
                    (cx - hx).hypot(cy - hy) < 0.02
                });
            let Some(det) = det else { continue };
            c[1] += 1;
            if det.class == Class::Unnamed {
                continue;
            }
            if det.margin.is_some_and(|m| m < MIN_MARGIN) {
                c[4] += 1;
                continue;
            }
            if det.object != t.name {
                c[3] += 1;
                wrong.push((seed, name.clone(), det.name.clone()));
                continue;
            }
            c[2] += 1;
            for (o, e) in &det.parts {
                if let Some((_, tr)) = truth.extents.iter().find(|(x, _)| x == o) {
                    let err = e.largest_difference(tr);
                    errors.entry(name.clone()).or_default().push(err);
                }
            }
        }
    }
    let wall = started.elapsed().as_secs_f64();
    println!(
        "perception over {views} views of the tool zoo (seeds {first}..{}), noise σ 0.21",
        first + views - 1
    );
    println!(
        "{:<11} {:>6} {:>7} {:>7} {:>7} {:>9} {:>11} {:>10}",
        "tool", "views", "found", "right", "wrong", "uncertain", "mean err mm", "max err mm"
    );
    let (mut all, mut all_err) = ([0usize; 5], vec![]);
    for (name, c) in &counts {
        let e = errors.get(name).cloned().unwrap_or_default();
        let mean = if e.is_empty() {
            f64::NAN
        } else {
            e.iter().sum::<f64>() / e.len() as f64
        };
        let max = e.iter().copied().fold(0.0f64, f64::max);
        println!(
            "{name:<11} {:>6} {:>7} {:>7} {:>7} {:>9} {:>11.2} {:>10.2}",
            c[0],
            c[1],
            c[2],
            c[3],
            c[4],
            mean * 1000.0,
            max * 1000.0
        );
        for i in 0..5 {
            all[i] += c[i];
        }
        all_err.extend(e);
    }
    let mean = all_err.iter().sum::<f64>() / all_err.len().max(1) as f64;
    let named = all[2] + all[3];
    println!(
        "all: {} of {} found ({:.1} %), {} named right and {} wrong of {} named ({:.2} % right), {} uncertain (held back), mean part error {:.2} mm",
        all[1],
        all[0],
        100.0 * all[1] as f64 / all[0].max(1) as f64,
        all[2],
        all[3],
        named,
        100.0 * all[2] as f64 / named.max(1) as f64,
        all[4],
        mean * 1000.0
    );
    for (seed, t, n) in &wrong {
        println!("  seed {seed}: {t} named {n}");
    }
    println!(
        "wall time: {wall:.1} s ({:.0} ms a view)",
        1000.0 * wall / views.max(1) as f64
    );
}
