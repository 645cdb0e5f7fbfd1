//! Perception of any tool the language defines, on the tool zoo
//! (`runtime/sim-tests/data/zoo.fab`): in noisy views at tube_pull's camera
//! noise, every tool is found, none is named wrong (a name in doubt is held
//! back with a warning, never given), and the parts of the tools named have
//! their extents to a few millimetres; a tool the scene does not define is
//! not given a name. `cargo bench -p faber-sim-tests --bench zoo` measures
//! the same over 100 views.

use faber_sim::perceive::{Class, MIN_MARGIN};
use faber_sim::sim::{Options, Sim};
use faber_world::Backend;

#[test]
fn every_tool_of_the_zoo_is_found_and_named_right_or_held_back() {
    let d = faber_tests::compile_shipped("runtime/sim-tests/data/zoo.fab");
    let scene = d.scenes[0].clone();
    let tools: Vec<_> = d
        .tools
        .iter()
        .filter(|t| scene.placements.iter().any(|p| p.object == t.name))
        .collect();
    assert_eq!(tools.len(), 13);
    let mut errors = vec![];
    for seed in 1..=3 {
        let mut sim = Sim::new(d.clone(), None, Options::default());
        sim.reset(&scene, seed).expect("reset");
        let truth = sim.ground_truth().expect("truth");
        let (_, p) = sim.perceive_view().expect("a view").expect("a camera");
        for t in &tools {
            let name = d.name(t.name);
            let det = p
                .detections
                .iter()
                .find(|x| x.class == Class::Tool && x.object == t.name)
                .unwrap_or_else(|| panic!("seed {seed}: {name} not found: {:?}", p.warnings));
            // Named right: its handle lies where this tool's handle lies.
            let (h, th) = (
                det.parts[0].1,
                truth
                    .extents
                    .iter()
                    .find(|(o, _)| *o == t.parts[0].object)
                    .expect("truth")
                    .1,
            );
            let off = ((h.xmin + h.xmax - th.xmin - th.xmax) / 2.0)
                .hypot((h.ymin + h.ymax - th.ymin - th.ymax) / 2.0);
            assert!(
                off < 0.01,
                "seed {seed}: {name} is named at another tool's handle ({off:.3} m off)"
            );
            let held = det.margin.is_some_and(|m| m < MIN_MARGIN);
            let in_state = p.state.extents.iter().any(|(o, _)| *o == t.parts[0].object);
            assert_eq!(
                in_state, !held,
                "seed {seed}: {name}: a name in doubt is left out of the state, and only then"
            );
            if held {
                assert!(
                    p.warnings.iter().any(|w| w.contains(name)),
                    "{:?}",
                    p.warnings
                );
                continue;
            }
            assert_eq!(
                det.parts.len(),
                t.parts.len(),
                "seed {seed}: {name}'s parts"
            );
            for (o, e) in &det.parts {
                let tr = truth.extents.iter().find(|(x, _)| x == o).expect("truth").1;
                let err = e.largest_difference(&tr);
                assert!(
                    err < 0.012,
                    "seed {seed}: {} off by {:.1} mm",
                    d.name(*o),
                    err * 1000.0
                );
                errors.push(err);
            }
        }
    }
    let mean = errors.iter().sum::<f64>() / errors.len() as f64;
    assert!(mean < 0.005, "mean part error {:.2} mm", mean * 1000.0);
}

#[test]
fn a_tool_the_scene_does_not_define_is_not_named() {
    let mut d = faber_tests::compile_shipped("runtime/sim-tests/data/zoo.fab");
    let mut scene = d.scenes[0].clone();
    // The stick is on the table, but perception is told of every tool but
    // it: its handle is seen and named nothing (a warning), never another
    // tool's name; the other tools are named as before.
    let stick = d.symbols.get("stick").expect("stick");
    let mut sim = Sim::new(d.clone(), None, Options::default());
    sim.reset(&scene, 2).expect("reset");
    let (image, _) = sim.perceive_view().expect("a view").expect("a camera");
    scene.placements.retain(|p| p.object != stick);
    d.scenes[0] = scene.clone();
    let camera = scene.camera.clone().expect("camera");
    let p = faber_sim::perceive(&image, &camera, &d, &scene).expect("perceived");
    assert!(
        p.detections.iter().all(|x| x.object != stick),
        "the stick is not named"
    );
    let unnamed = p
        .detections
        .iter()
        .filter(|x| x.class == Class::Unnamed)
        .count();
    let named: Vec<&str> = p
        .detections
        .iter()
        .filter(|x| x.class == Class::Tool)
        .map(|x| x.name.as_str())
        .collect();
    assert_eq!(named.len(), 12, "{named:?}");
    assert!(
        unnamed >= 1,
        "the stick's handle is seen and left unnamed: {:?}",
        p.warnings
    );
    assert!(
        p.warnings.iter().any(|w| w.contains("could not be named")),
        "{:?}",
        p.warnings
    );
}
