//! `faber sim` and `faber perceive` end to end, on the shipped tube_pull
//! domain: a trial with the default (final) hypothesis pulls the cube out
//! and repeats its trajectory for a seed; what perception prints passes
//! `faber check` after a `use` of the domain, and a perceived scene runs in
//! `faber sim`, writing its before and after views. Each simulated trial
//! takes 1–3 s in the dev profile, so there are three.

use crate::common::{faber, json, temp, text};
use faber_tests::workspace_root;
use serde_json::Value;
use std::path::Path;

#[test]
fn a_trial_repeats_for_a_seed_and_the_final_hypothesis_pulls_the_cube_out() {
    let args = ["sim", "domains/tube_pull", "--seed", "3", "--json"];
    let (a, b) = (faber(&args), faber(&args));
    let (ja, jb) = (json(&a), json(&b));
    assert!(ja["digest"].as_str().is_some_and(|d| d.len() == 16), "{ja}");
    assert_eq!(
        ja["digest"], jb["digest"],
        "the same seed, another trajectory"
    );
    assert_eq!(ja["physics_steps"], jb["physics_steps"]);
    assert!(ja["physics_steps"].as_u64().is_some_and(|n| n > 0), "{ja}");
    assert_eq!(
        ja["extents"], jb["extents"],
        "the same seed, another perception"
    );
    let calls: Vec<&str> = ja["steps"]
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|s| s["calls"].as_array().into_iter().flatten())
        .filter_map(|c| c["call"].as_str())
        .collect();
    assert_eq!(calls.len(), 3, "grasp, place_tool, pull_back: {calls:?}");
    assert_eq!(
        ja["cube_out"],
        Value::Bool(true),
        "the cube stayed in the tube: stop {}, cube {}, tube {}",
        ja["stop"],
        ja["cube"],
        ja["tube"]
    );
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));
}

/// `use "<domain>";` then `body`, written to `path`.
fn with_domain(path: &Path, body: &str) {
    let domain = workspace_root().join("domains/tube_pull/tube_pull.fab");
    let text = format!("use {:?};\n\n{body}", domain.display().to_string());
    std::fs::write(path, text).expect("writes");
}

#[test]
fn perception_prints_a_state_and_a_scene_that_check_and_the_scene_runs() {
    let dir = temp("perceive");
    let state = faber(&["perceive", "domains/tube_pull", "--seed", "1"]);
    assert_eq!(state.status.code(), Some(0), "{}", text(&state.stderr));
    let state_text = text(&state.stdout);
    assert!(state_text.contains("state perceived {"), "{state_text}");
    assert!(state_text.contains("    cube: ("), "{state_text}");
    let file = dir.join("state.fab");
    with_domain(&file, &state_text);
    let checked = faber(&["check", &file.display().to_string()]);
    assert_eq!(
        checked.status.code(),
        Some(0),
        "{state_text}\n{}",
        text(&checked.stderr)
    );

    // The scene keeps the robot's path as written beside the domain
    // (`../robots/…`), so it is written one folder down, beside a copy.
    let scene = faber(&["perceive", "domains/tube_pull", "--seed", "1", "--as-scene"]);
    assert_eq!(scene.status.code(), Some(0), "{}", text(&scene.stderr));
    let scene_text = text(&scene.stdout);
    assert!(
        scene_text.contains("scene perceived_scene {"),
        "{scene_text}"
    );
    std::fs::create_dir_all(dir.join("robots")).expect("temp folder");
    std::fs::create_dir_all(dir.join("perceived")).expect("temp folder");
    std::fs::copy(
        workspace_root().join("domains/robots/baxter_left_arm.urdf"),
        dir.join("robots/baxter_left_arm.urdf"),
    )
    .expect("copies the URDF");
    let file = dir.join("perceived/scene.fab");
    with_domain(&file, &scene_text);
    let file = file.display().to_string();
    let checked = faber(&["check", &file]);
    assert_eq!(
        checked.status.code(),
        Some(0),
        "{scene_text}\n{}",
        text(&checked.stderr)
    );
    let hypothesis = workspace_root().join("domains/tube_pull/expected/final.fab");
    let images = dir.join("views");
    let run = faber(&[
        "sim",
        &file,
        "--scene",
        "perceived_scene",
        "--hypothesis",
        &hypothesis.display().to_string(),
        "--seed",
        "1",
        "--no-perception",
        "--image",
        &images.display().to_string(),
        "--json",
    ]);
    let j = json(&run);
    let sizes: Vec<Option<(u32, u32)>> = ["before.png", "after.png"]
        .iter()
        .map(|n| image::image_dimensions(images.join(n)).ok())
        .collect();
    let _ = std::fs::remove_dir_all(&dir);
    assert_eq!(j["scene"], "perceived_scene");
    assert!(j["stop"].is_null(), "{}", j["stop"]);
    assert_eq!(j["cube_out"], Value::Bool(true), "{j}");
    assert_eq!(sizes, vec![Some((640, 480)); 2]);
}
