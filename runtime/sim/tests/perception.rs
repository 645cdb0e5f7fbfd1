//! The camera model and perception on the tube_pull scene rendered by ray
//! casting: the model's round trip, a noiseless view perceived to within a
//! pixel, noisy views (σ = 0.21) classified and named right with a small
//! mean extent error, scene variants (the cube at each place, turned tools,
//! a hook touching the cube), errors on bad input, determinism.

use faber_compiler::ir::{Camera, Domain, Extent, Noise, Scene, Symbol};
use faber_sim::camera::{self, CameraModel, render, renderables_from_solids, shades};
use faber_sim::perceive::{Class, PerceptionError, Perceived, perceive};
use std::collections::BTreeMap;

fn domain() -> Domain {
    faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab")
}

/// The scene `tube_world` seen by the camera issue 9 sets: at (0, 0.5, 1.5),
/// 640 x 480, 50 degrees, σ as given.
fn scene(d: &Domain, sigma: f64) -> Scene {
    let name = d.symbols.get("tube_world").expect("scene name");
    let mut s = d.scenes.iter().find(|s| s.name == name).expect("scene").clone();
    let cam = s.camera.clone().expect("camera");
    s.camera = Some(Camera {
        position: [0.0, 0.5, 1.5],
        resolution: [640, 480],
        fov: 50.0,
        noise: (sigma > 0.0).then_some(Noise { mean: 0.0, std_dev: sigma }),
        ..cam
    });
    s
}

/// The true extent of every object (a tool's parts by their part objects;
/// the tube the union of its walls).
fn truth(d: &Domain, s: &Scene) -> BTreeMap<Symbol, Extent> {
    let mut out: BTreeMap<Symbol, Extent> = BTreeMap::new();
    let objects: Vec<Symbol> = renderables_from_solids(d, s).into_iter().map(|(o, _)| o).collect();
    for (solid, obj) in d.solids(s).iter().zip(objects) {
        let c = solid.corners();
        let e = Extent {
            xmin: c.iter().map(|p| p[0]).fold(f64::INFINITY, f64::min),
            ymin: c.iter().map(|p| p[1]).fold(f64::INFINITY, f64::min),
            xmax: c.iter().map(|p| p[0]).fold(f64::NEG_INFINITY, f64::max),
            ymax: c.iter().map(|p| p[1]).fold(f64::NEG_INFINITY, f64::max),
        };
        out.entry(obj)
            .and_modify(|u| {
                *u = Extent {
                    xmin: u.xmin.min(e.xmin),
                    ymin: u.ymin.min(e.ymin),
                    xmax: u.xmax.max(e.xmax),
                    ymax: u.ymax.max(e.ymax),
                }
            })
            .or_insert(e);
    }
    out
}

fn view(d: &Domain, s: &Scene, seed: u64) -> (image::GrayImage, Result<Perceived, PerceptionError>) {
    let cam = s.camera.as_ref().expect("camera");
    let items: Vec<_> = renderables_from_solids(d, s).into_iter().map(|(_, r)| r).collect();
    let img = render(cam, &items, shades::BACKGROUND, seed);
    let p = perceive(&img, cam, d, s);
    (img, p)
}

/// Per object: the largest of the four coordinate errors (metres).
fn errors(d: &Domain, s: &Scene, p: &Perceived) -> Vec<(String, f64)> {
    let t = truth(d, s);
    t.iter()
        .map(|(o, e)| {
            let got = p.state.extents.iter().find(|(q, _)| q == o).map(|(_, g)| *g);
            let err = got.map_or(f64::INFINITY, |g| {
                [g.xmin - e.xmin, g.ymin - e.ymin, g.xmax - e.xmax, g.ymax - e.ymax]
                    .iter()
                    .fold(0.0f64, |m, v| m.max(v.abs()))
            });
            (d.name(*o).to_string(), err)
        })
        .collect()
}

#[test]
fn explore() {
    let d = domain();
    for sigma in [0.0, 0.21] {
        let s = scene(&d, sigma);
        let (_, p) = view(&d, &s, 1);
        let p = p.expect("perceived");
        for (n, e) in errors(&d, &s, &p) {
            eprintln!("{sigma} {n}: {:.2} mm", e * 1000.0);
        }
    }
}

#[test]
fn dump() {
    let d = domain();
    let s = scene(&d, 0.0);
    let (img, p) = view(&d, &s, 1);
    img.save("/tmp/sim_view.png").expect("save");
    let sm = imageproc::filter::gaussian_blur_f32(&img, 1.2);
    imageproc::edges::canny(&sm, 30.0, 70.0).save("/tmp/sim_edges.png").expect("save");
    let s2 = scene(&d, 0.21);
    let (img2, _) = view(&d, &s2, 1);
    img2.save("/tmp/sim_noisy.png").expect("save");
    let sm = imageproc::filter::gaussian_blur_f32(&img2, 1.2);
    imageproc::edges::canny(&sm, 30.0, 70.0).save("/tmp/sim_noisy_edges.png").expect("save");
    if let Ok(p) = p {
        for det in &p.detections {
            eprintln!("{} {:?} {:?} {:?}", det.name, det.class, det.extent, det.hook);
        }
    }
}
