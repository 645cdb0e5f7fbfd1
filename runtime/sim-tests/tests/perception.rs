//! The camera model and perception on the tube_pull scene rendered by ray
//! casting: the model's round trip, a noiseless view perceived to within a
//! pixel, noisy views (σ = 0.21) classified and named right with a small
//! mean extent error, scene variants (the cube at each place, turned tools,
//! a hook touching the cube), the bench's views where narrow hooks were
//! once lost, errors on bad input, determinism.

use faber_compiler::ir::{Camera, Domain, Extent, Noise, Scene, Symbol};
use faber_sim::camera::{self, CameraModel, render, renderables_from_solids, shades};
use faber_sim::perceive::{Class, Perceived, PerceptionError, perceive};
use std::collections::BTreeMap;

fn domain() -> Domain {
    faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab")
}

/// The scene `tube_world` seen by the camera issue 9 sets: at (0, 0.5, 1.5),
/// 640 x 480, 50 degrees, σ as given.
fn scene(d: &Domain, sigma: f64) -> Scene {
    let name = d.symbols.get("tube_world").expect("scene name");
    let mut s = d
        .scenes
        .iter()
        .find(|s| s.name == name)
        .expect("scene")
        .clone();
    let cam = s.camera.clone().expect("camera");
    s.camera = Some(Camera {
        position: [0.0, 0.5, 1.5],
        resolution: [640, 480],
        fov: 50.0,
        noise: (sigma > 0.0).then_some(Noise {
            mean: 0.0,
            std_dev: sigma,
        }),
        ..cam
    });
    s
}

/// The true extent of every object (a tool's parts by their part objects;
/// the tube the union of its walls).
fn truth(d: &Domain, s: &Scene) -> BTreeMap<Symbol, Extent> {
    let mut out: BTreeMap<Symbol, Extent> = BTreeMap::new();
    let objects: Vec<Symbol> = renderables_from_solids(d, s)
        .into_iter()
        .map(|(o, _)| o)
        .collect();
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

fn view(
    d: &Domain,
    s: &Scene,
    seed: u64,
) -> (image::GrayImage, Result<Perceived, PerceptionError>) {
    let cam = s.camera.as_ref().expect("camera");
    let items: Vec<_> = renderables_from_solids(d, s)
        .into_iter()
        .map(|(_, r)| r)
        .collect();
    let img = render(cam, &items, shades::BACKGROUND, seed);
    let p = perceive(&img, cam, d, s);
    (img, p)
}

/// Per object: the largest of the four coordinate errors and their mean
/// (metres; infinite when the object was not found).
fn errors(d: &Domain, s: &Scene, p: &Perceived) -> Vec<(String, f64, f64)> {
    let t = truth(d, s);
    t.iter()
        .map(|(o, e)| {
            let got = p
                .state
                .extents
                .iter()
                .find(|(q, _)| q == o)
                .map(|(_, g)| *g);
            let (max, mean) = got.map_or((f64::INFINITY, f64::INFINITY), |g| {
                let v = [
                    g.xmin - e.xmin,
                    g.ymin - e.ymin,
                    g.xmax - e.xmax,
                    g.ymax - e.ymax,
                ];
                (
                    v.iter().fold(0.0f64, |m, v| m.max(v.abs())),
                    v.iter().map(|v| v.abs()).sum::<f64>() / 4.0,
                )
            });
            (d.name(*o).to_string(), max, mean)
        })
        .collect()
}

/// The mean coordinate error and the largest over the objects found
/// (metres), and the names of objects not found.
fn summary(d: &Domain, s: &Scene, p: &Perceived) -> (f64, f64, Vec<String>) {
    let errs = errors(d, s, p);
    let missing: Vec<String> = errs
        .iter()
        .filter(|e| !e.1.is_finite())
        .map(|e| e.0.clone())
        .collect();
    let found: Vec<&(String, f64, f64)> = errs.iter().filter(|e| e.1.is_finite()).collect();
    let mean = found.iter().map(|e| e.2).sum::<f64>() / found.len().max(1) as f64;
    (mean, found.iter().map(|e| e.1).fold(0.0, f64::max), missing)
}

#[test]
fn the_camera_model_round_trips() {
    let d = domain();
    let s = scene(&d, 0.0);
    let cam = s.camera.as_ref().expect("camera");
    let m = CameraModel::new(cam).expect("model");
    for p in [
        [0.0, 0.5, 0.0],
        [0.3, 0.9, 0.05],
        [-0.6, 0.0, -0.04],
        [0.1, 0.2, 0.08],
    ] {
        let px = camera::project(cam, p);
        let back = camera::unproject(cam, px, p[2]);
        assert!(
            (back[0] - p[0]).abs() < 1e-12 && (back[1] - p[1]).abs() < 1e-12,
            "{p:?}"
        );
    }
    // The optical axis meets the image centre; +x is to the right, +y up.
    let c = m.project([0.0, 0.5, 0.0]);
    assert!((c[0] - 320.0).abs() < 1e-9 && (c[1] - 240.0).abs() < 1e-9);
    let r = m.project([0.1, 0.6, 0.0]);
    assert!(r[0] > 320.0 && r[1] < 240.0);
    // 50 degrees across 640 pixels at 1.5 m.
    let edge = m.unproject([640.0, 240.0], 0.0);
    assert!((edge[0] - 1.5 * 25f64.to_radians().tan()).abs() < 1e-9);
}

#[test]
fn a_noiseless_view_is_perceived_within_a_pixel() {
    let d = domain();
    let s = scene(&d, 0.0);
    let (_, p) = view(&d, &s, 1);
    let p = p.expect("perceived");
    let (mean, max, missing) = summary(&d, &s, &p);
    assert!(missing.is_empty(), "not found: {missing:?}");
    // One pixel is 2.2 mm on the table.
    assert!(max <= 0.0022, "max error {:.2} mm", max * 1e3);
    assert!(mean <= 0.001, "mean error {:.2} mm", mean * 1e3);
    let tools = p
        .detections
        .iter()
        .filter(|d| d.class == Class::Tool)
        .count();
    assert_eq!(tools, 10);
}

#[test]
fn noisy_views_name_every_object_right() {
    let d = domain();
    let s = scene(&d, 0.21);
    let (mut right, mut total, mut sum) = (0usize, 0usize, 0.0);
    for seed in 0..20 {
        let (_, p) = view(&d, &s, seed);
        let p = p.expect("perceived");
        for (name, max, mean) in errors(&d, &s, &p) {
            total += 1;
            if max < 0.015 {
                right += 1;
                sum += mean;
            } else {
                eprintln!("seed {seed}: {name} {:.1} mm off", max * 1e3);
            }
        }
    }
    let rate = right as f64 / total as f64;
    let mean = sum / right.max(1) as f64;
    eprintln!(
        "σ 0.21, 20 views: {right} of {total} found and named right, mean error {:.2} mm",
        mean * 1e3
    );
    // Measured: 460 of 460, mean 0.97 mm (455 before tools were named by
    // their templates).
    assert_eq!(
        right, total,
        "{right} of {total} found and named right ({rate})"
    );
    assert!(mean <= 0.0015, "mean error {:.2} mm", mean * 1e3);
}

#[test]
fn noisy_views_find_the_tube() {
    let d = domain();
    let s = scene(&d, 0.21);
    for seed in 0..5 {
        let (_, p) = view(&d, &s, seed);
        let p = p.expect("perceived");
        assert!(
            p.detections.iter().any(|d| d.class == Class::Tube),
            "seed {seed}"
        );
    }
}

#[test]
fn a_blank_view_or_a_wrong_size_is_an_error() {
    let d = domain();
    let s = scene(&d, 0.21);
    let cam = s.camera.as_ref().expect("camera");
    let blank = render(cam, &[], shades::BACKGROUND, 3);
    assert_eq!(
        perceive(&blank, cam, &d, &s),
        Err(PerceptionError::NothingFound)
    );
    let small = image::GrayImage::new(10, 10);
    assert!(matches!(
        perceive(&small, cam, &d, &s),
        Err(PerceptionError::ImageSize { .. })
    ));
}

#[test]
fn the_same_seed_gives_the_same_image_and_state() {
    let d = domain();
    let s = scene(&d, 0.21);
    let (a, pa) = view(&d, &s, 7);
    let (b, pb) = view(&d, &s, 7);
    let (c, _) = view(&d, &s, 8);
    assert_eq!(a, b);
    assert_ne!(a, c);
    assert_eq!(pa.expect("a").state, pb.expect("b").state);
}

/// The scene with the cube at `(x, y)`.
fn with_cube(d: &Domain, mut s: Scene, at: (f64, f64)) -> Scene {
    let cube = d.symbols.get("cube").expect("cube");
    let p = s
        .placements
        .iter_mut()
        .find(|p| p.object == cube)
        .expect("cube placed");
    p.position[0] = at.0;
    p.position[1] = at.1;
    s
}

/// Asserts every object is found and named right (a wrong name puts an
/// extent centimetres off) and returns the mean coordinate error.
fn assert_named(d: &Domain, s: &Scene, p: &Perceived, skip: &[&str], what: &str) -> f64 {
    let (mean, _, missing) = summary(d, s, p);
    let missing: Vec<_> = missing
        .into_iter()
        .filter(|m| !skip.contains(&m.as_str()))
        .collect();
    assert!(missing.is_empty(), "{what}: not found {missing:?}");
    for (name, max, _) in errors(d, s, p) {
        if max.is_finite() {
            assert!(max < 0.015, "{what}: {name} is {:.1} mm off", max * 1e3);
        }
    }
    mean
}

#[test]
fn the_cube_is_found_at_each_of_its_four_places() {
    let d = domain();
    for at in [(-0.05, 0.725), (-0.05, 0.575), (0.05, 0.725), (0.05, 0.575)] {
        let s = with_cube(&d, scene(&d, 0.0), at);
        let (_, p) = view(&d, &s, 1);
        let p = p.expect("perceived");
        let mean = assert_named(&d, &s, &p, &[], &format!("noiseless {at:?}"));
        assert!(mean <= 0.0015, "{at:?}: mean {:.2} mm", mean * 1e3);
        // Under noise the cube must be found right at every place; a tool
        // may be missed in one view (the bench measures how often).
        let s = with_cube(&d, scene(&d, 0.21), at);
        let (_, p) = view(&d, &s, 11);
        let p = p.expect("perceived");
        let (mean, _, missing) = summary(&d, &s, &p);
        assert!(
            !missing.iter().any(|m| m == "cube"),
            "noisy {at:?}: the cube is found"
        );
        let cube = errors(&d, &s, &p)
            .into_iter()
            .find(|(n, _, _)| n == "cube")
            .expect("the cube's error");
        assert!(
            cube.1 < 0.005,
            "noisy {at:?}: the cube is {:.1} mm off",
            cube.1 * 1e3
        );
        assert!(missing.is_empty(), "noisy {at:?}: missed {missing:?}");
        assert!(mean <= 0.005, "{at:?}: mean {:.2} mm", mean * 1e3);
    }
}

#[test]
fn turned_tools_are_split_and_named() {
    let d = domain();
    let mut s = scene(&d, 0.0);
    let keep = ["hook_w1", "hook_n3", "hook_w5", "hook_n5"];
    let at = [(-0.33, 0.1), (0.33, 0.1), (-0.33, 0.28), (0.33, 0.28)];
    s.placements.retain(|p| {
        let n = d.name(p.object);
        !n.starts_with("hook_") || keep.contains(&n)
    });
    for p in &mut s.placements {
        if let Some(k) = keep.iter().position(|k| *k == d.name(p.object)) {
            p.yaw = 90.0;
            p.position[0] = at[k].0;
            p.position[1] = at[k].1;
        }
    }
    for sigma in [0.0, 0.21] {
        let mut s = s.clone();
        if let Some(c) = s.camera.as_mut() {
            c.noise = (sigma > 0.0).then_some(Noise {
                mean: 0.0,
                std_dev: sigma,
            });
        }
        let (_, p) = view(&d, &s, 5);
        let p = p.expect("perceived");
        let skip: &[&str] = if sigma > 0.0 { &["tube"] } else { &[] };
        let mean = assert_named(&d, &s, &p, skip, &format!("turned, σ {sigma}"));
        assert!(
            mean <= if sigma > 0.0 { 0.005 } else { 0.0015 },
            "mean {:.2} mm",
            mean * 1e3
        );
        let tools: Vec<_> = p
            .detections
            .iter()
            .filter(|d| d.class == Class::Tool)
            .collect();
        assert_eq!(tools.len(), 4);
        for t in tools {
            // Its pose: where the placement puts its frame, turned 90°.
            let placed = s
                .placements
                .iter()
                .find(|p| p.object == t.object)
                .expect("placed");
            let pose = t.pose.expect("a named tool's pose");
            let off = (pose.x - placed.position[0]).hypot(pose.y - placed.position[1]);
            let turn = (pose.yaw - placed.yaw + 540.0).rem_euclid(360.0) - 180.0;
            assert!(
                off < 0.003 && turn.abs() < 1.0,
                "σ {sigma}: {} seen {:.1} mm and {turn:.2}° off",
                t.name,
                off * 1e3
            );
            let hook = t.hook.expect("hook measured");
            let want = if ["hook_w1", "hook_w5", "hook_n3"].contains(&t.name.as_str()) {
                1
            } else {
                -1
            };
            assert_eq!(hook.side, want, "{}", t.name);
        }
    }
}

#[test]
fn a_hook_touching_the_cube_comes_apart_from_it() {
    // As in `teacher_placed`: the narrow right hook behind the cube.
    let d = domain();
    let n3 = d.symbols.get("hook_n3").expect("hook_n3");
    let place = |sigma: f64| {
        let mut s = with_cube(&d, scene(&d, sigma), (0.05, 0.725));
        let p = s
            .placements
            .iter_mut()
            .find(|p| p.object == n3)
            .expect("placed");
        p.position[0] = 0.015;
        p.position[1] = 0.562;
        s
    };
    let s = place(0.0);
    let (_, p) = view(&d, &s, 2);
    let p = p.expect("perceived");
    let mean = assert_named(&d, &s, &p, &[], "touching, noiseless");
    assert!(mean <= 0.0015, "mean {:.2} mm", mean * 1e3);
    // Under σ = 0.21 the thin hook beside the bright cube is not always
    // seen well enough to be named (an unnamed tool is not reported), but
    // the cube always comes apart from it.
    let s = place(0.21);
    let t = truth(&d, &s);
    let handle = t[&d.symbols.get("hook_n3_handle").expect("part")];
    let cube = t[&d.symbols.get("cube").expect("cube")];
    let off = |a: Extent, b: Extent| {
        [
            a.xmin - b.xmin,
            a.ymin - b.ymin,
            a.xmax - b.xmax,
            a.ymax - b.ymax,
        ]
        .iter()
        .fold(0.0f64, |m, v| m.max(v.abs()))
    };
    let mut handles = 0;
    for seed in 0..6 {
        let (_, p) = view(&d, &s, seed);
        let p = p.expect("perceived");
        let c = p
            .detections
            .iter()
            .find(|d| d.class == Class::Cube)
            .expect("cube");
        assert!(
            off(c.extent, cube) < 0.005,
            "seed {seed}: cube {:?}",
            c.extent
        );
        let near = p
            .detections
            .iter()
            .filter(|d| d.class == Class::Tool)
            .any(|d| d.parts.first().is_some_and(|h| off(h.1, handle) < 0.008));
        handles += usize::from(near);
    }
    eprintln!("touching, σ 0.21: hook_n3's handle found in {handles} of 6 views");
    // Measured: 5 of 6 (3 before tools were named by their templates,
    // which count the cells the taller cube hides as nothing: it hides
    // most of the 5-pixel hook behind it).
    assert!(
        handles >= 5,
        "hook_n3's handle found in {handles} of 6 views"
    );
}

/// The bench's view `k` (cube at each place in turn, seed 1000 + k).
fn bench_view(d: &Domain, k: u64) -> Scene {
    let places = [(-0.05, 0.725), (-0.05, 0.575), (0.05, 0.725), (0.05, 0.575)];
    with_cube(d, scene(d, 0.21), places[k as usize % 4])
}

/// Views of the bench (`benches/perception.rs`) in which the old pipeline
/// lost or misnamed a narrow hook: two tools whose regions merged (4, 65),
/// a hook that noise cut off its handle's region (25, 26), two hooks of
/// near reach swapped (12). Every object is found and named right now.
#[test]
fn hooks_lost_in_regions_are_fitted_on_the_image() {
    let d = domain();
    for k in [4, 12, 25, 26, 65] {
        let s = bench_view(&d, k);
        let (_, p) = view(&d, &s, 1000 + k);
        let p = p.expect("perceived");
        let mean = assert_named(&d, &s, &p, &[], &format!("bench view {k}"));
        assert!(mean <= 0.002, "view {k}: mean {:.2} mm", mean * 1e3);
    }
}

/// Views of the bench in which the pipeline before templates failed: two
/// narrow hooks of near reach swapped, one measured short (11, 19, 85); a
/// hook measured on the wrong side or short (14, 56); two tools whose
/// regions merged with the handles' direction off by 3° (48); a region
/// too broken to fit its handle's end or hook (28, 59, 82, 98); a tube
/// wall cut short or lost (28, 43, 71, 92); and a view of another seed
/// where a handle measured 7 mm long moved its hook off the image's
/// (20083). Every object is found and named right now.
#[test]
fn tools_are_named_by_their_templates_and_walls_by_their_twins() {
    let d = domain();
    let views = [11, 14, 19, 28, 43, 48, 56, 59, 71, 82, 85, 92, 98, 20083];
    for k in views {
        let (s, seed) = if k < 1000 {
            (bench_view(&d, k), 1000 + k)
        } else {
            (bench_view(&d, k - 20000), k)
        };
        let (_, p) = view(&d, &s, seed);
        let p = p.expect("perceived");
        let mean = assert_named(&d, &s, &p, &[], &format!("view of seed {seed}"));
        assert!(mean <= 0.002, "seed {seed}: mean {:.2} mm", mean * 1e3);
    }
}

#[test]
fn hooks_alike_on_handles_of_three_lengths_are_named_by_their_lengths() {
    // deep_tube's six tools: one hook each, the same 5 cm hook to either
    // side, on handles of 22, 35 and 45 cm. Their hooks cannot tell them
    // apart; the handle's measured length must (each was named with a
    // margin of 0 and left out before the templates paid for it).
    let d = faber_tests::compile_shipped("domains/deep_tube/deep_tube.fab");
    let s = d.scenes[0].clone();
    for seed in 1..=3 {
        let (_, p) = view(&d, &s, seed);
        let p = p.expect("a view");
        let what = format!("seed {seed}");
        assert!(
            p.warnings.iter().all(|w| !w.contains("margin")),
            "{what}: {:?}",
            p.warnings
        );
        let mean = assert_named(&d, &s, &p, &[], &what);
        assert!(mean < 0.005, "{what}: mean error {:.1} mm", mean * 1e3);
    }
}
