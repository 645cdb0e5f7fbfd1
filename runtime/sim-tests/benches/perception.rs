//! Perception over 100 noisy views of tube_world (σ = 0.21, the cube at
//! each of the four places in turn, a fresh seed each): extent errors
//! against the solids (of the objects named right), how many are found and
//! named right, render and perception time, and every view's objects not
//! found or not named right.
//! `cargo bench -p faber-sim-tests --bench perception`; the environment
//! variables `PERCEPTION_VIEWS` (default 100) and `PERCEPTION_SEED` (the
//! first view's noise seed, default 1000) choose other views.

use faber_compiler::ir::{Camera, Extent, Noise};
use faber_sim::camera::{render, renderables_from_solids, shades};
use faber_sim::perceive::perceive;
use std::time::Instant;

fn main() {
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let name = d.symbols.get("tube_world").expect("scene");
    let base = d
        .scenes
        .iter()
        .find(|s| s.name == name)
        .expect("scene")
        .clone();
    let cube = d.symbols.get("cube").expect("cube");
    let places = [(-0.05, 0.725), (-0.05, 0.575), (0.05, 0.725), (0.05, 0.575)];
    // Per kind: [objects, found, found and named right], and the coordinate
    // errors of those named right.
    let kinds = ["table", "tube", "cube", "tool part"];
    let mut counts = [[0usize; 3]; 4];
    let mut errs: Vec<Vec<f64>> = vec![vec![]; 4];
    let (mut t_render, mut t_perceive) = (0.0, 0.0);
    // The objects not found or not named right: (view, object, worst error).
    let mut failures: Vec<(u64, String, Option<f64>)> = vec![];
    let var = |name: &str, default: u64| {
        std::env::var(name)
            .ok()
            .and_then(|v| v.parse().ok())
            .unwrap_or(default)
    };
    let (views, first) = (var("PERCEPTION_VIEWS", 100), var("PERCEPTION_SEED", 1000));
    for k in 0..views {
        let mut s = base.clone();
        let cam = s.camera.clone().expect("camera");
        s.camera = Some(Camera {
            position: [0.0, 0.5, 1.5],
            resolution: [640, 480],
            fov: 50.0,
            noise: Some(Noise {
                mean: 0.0,
                std_dev: 0.21,
            }),
            ..cam
        });
        let (x, y) = places[k as usize % 4];
        if let Some(p) = s.placements.iter_mut().find(|p| p.object == cube) {
            p.position[0] = x;
            p.position[1] = y;
        }
        let cam = s.camera.clone().expect("camera");
        let items = renderables_from_solids(&d, &s);
        let objects: Vec<_> = items.iter().map(|(o, _)| *o).collect();
        let rs: Vec<_> = items.into_iter().map(|(_, r)| r).collect();
        let t = Instant::now();
        let img = render(&cam, &rs, shades::BACKGROUND, first + k);
        t_render += t.elapsed().as_secs_f64();
        let t = Instant::now();
        let p = perceive(&img, &cam, &d, &s);
        t_perceive += t.elapsed().as_secs_f64();
        let mut truth: Vec<(faber_compiler::ir::Symbol, Extent)> = vec![];
        for (solid, o) in d.solids(&s).iter().zip(objects) {
            let c = solid.corners();
            let e = Extent {
                xmin: c.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
                ymin: c.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min),
                xmax: c.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max),
                ymax: c.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max),
            };
            match truth.iter_mut().find(|(q, _)| *q == o) {
                Some((_, u)) => {
                    *u = Extent {
                        xmin: u.xmin.min(e.xmin),
                        ymin: u.ymin.min(e.ymin),
                        xmax: u.xmax.max(e.xmax),
                        ymax: u.ymax.max(e.ymax),
                    }
                }
                None => truth.push((o, e)),
            }
        }
        let k_view = k;
        for (o, e) in &truth {
            let k = match d.name(*o) {
                "bench" => 0,
                "tube" => 1,
                "cube" => 2,
                _ => 3,
            };
            counts[k][0] += 1;
            let got = p
                .as_ref()
                .ok()
                .and_then(|p| p.state.extents.iter().find(|(q, _)| q == o));
            if let Some((_, g)) = got {
                counts[k][1] += 1;
                let v = [
                    g.xmin - e.xmin,
                    g.ymin - e.ymin,
                    g.xmax - e.xmax,
                    g.ymax - e.ymax,
                ];
                // A wrong name puts the extent centimetres off.
                if v.iter().all(|x| x.abs() < 0.015) {
                    counts[k][2] += 1;
                    errs[k].extend(v.iter().map(|x| x.abs()));
                } else {
                    let worst = v.iter().fold(0.0f64, |m, x| m.max(x.abs()));
                    failures.push((k_view, d.name(*o).to_string(), Some(worst)));
                }
            } else {
                failures.push((k_view, d.name(*o).to_string(), None));
            }
        }
    }
    println!(
        "perception: {views} views of tube_world (noise seeds {first}–{}), 640x480, fov 50, σ 0.21, cube at each place in turn",
        first + views - 1
    );
    println!(
        "render {:.1} ms, perceive {:.1} ms per view (mean)",
        t_render * 1000.0 / views as f64,
        t_perceive * 1000.0 / views as f64
    );
    println!();
    println!("| kind | objects | found | named right | mean error | max error |");
    println!("|---|---|---|---|---|---|");
    let mut all = vec![];
    let mut total = [0usize; 3];
    for (k, kind) in kinds.iter().enumerate() {
        let e = &errs[k];
        all.extend(e.iter().copied());
        for i in 0..3 {
            total[i] += counts[k][i];
        }
        let mean = e.iter().sum::<f64>() / e.len().max(1) as f64;
        let max = e.iter().copied().fold(0.0, f64::max);
        println!(
            "| {kind} | {} | {} | {} | {:.2} mm | {:.2} mm |",
            counts[k][0],
            counts[k][1],
            counts[k][2],
            mean * 1e3,
            max * 1e3
        );
    }
    let mean = all.iter().sum::<f64>() / all.len().max(1) as f64;
    let max = all.iter().copied().fold(0.0, f64::max);
    println!(
        "| all | {} | {} ({:.1} %) | {} ({:.1} %) | {:.2} mm | {:.2} mm |",
        total[0],
        total[1],
        100.0 * total[1] as f64 / total[0].max(1) as f64,
        total[2],
        100.0 * total[2] as f64 / total[0].max(1) as f64,
        mean * 1e3,
        max * 1e3
    );
    if !failures.is_empty() {
        println!();
        println!("not found or not named right (view: cube place, object, worst corner error):");
        for (k, name, worst) in &failures {
            let (x, y) = places[*k as usize % 4];
            match worst {
                Some(e) => println!(
                    "  view {k} (cube at {x}, {y}): {name} {:.1} mm off",
                    e * 1e3
                ),
                None => println!("  view {k} (cube at {x}, {y}): {name} not found"),
            }
        }
    }
}
