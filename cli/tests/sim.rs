//! `faber sim` and `faber perceive` end to end, on the shipped tube_pull
//! domain: a trial with the default (final) hypothesis pulls the cube out
//! and repeats its trajectory for a seed; what perception prints passes
//! `faber check` after a `use` of the domain, and a perceived scene runs in
//! `faber sim`, writing its before and after views (labelled, compressed
//! PNGs) and its solved pose (`--svg`). Each simulated trial
//! takes 1–3 s in the dev profile, so there are few. A trial succeeds
//! when the problem's goal holds: with two cubes in the tube and a goal
//! that names the second, pulling the second out succeeds and pulling only
//! the first out fails. On side_drag, a hook turned to yaw 270 slides the
//! cube sideways out of its slot.

use crate::common::{faber, json, temp, text, variant_domain};
use faber_tests::workspace_root;
use serde_json::Value;
use std::path::Path;

#[test]
fn a_trial_repeats_for_a_seed_and_the_final_hypothesis_pulls_the_cube_out() {
    // The views and the pose are drawn too (`--image`, `--svg`), which
    // changes nothing of the trial.
    let dir = temp("sim-pictures");
    let images = dir.join("views");
    let (images_arg, svg_arg) = (
        images.display().to_string(),
        dir.join("pose.svg").display().to_string(),
    );
    let args = [
        "sim",
        "domains/tube_pull",
        "--seed",
        "3",
        "--json",
        "--image",
        &images_arg,
        "--svg",
        &svg_arg,
    ];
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
    // What the trial moved that the plan does not name, by the world's
    // truth: on seed 3 the pulled tool knocks its neighbour `hook_n1` aside
    // (measured: 7.5 cm); never the tool used nor the cube.
    let aside = ja["moved_aside"].as_array().expect("moved_aside");
    let names: Vec<&str> = aside.iter().filter_map(|m| m["object"].as_str()).collect();
    assert_eq!(names, ["hook_n1"], "{ja}");
    assert!(
        aside[0]["metres"].as_f64().is_some_and(|m| m > 0.05),
        "{ja}"
    );
    assert_eq!(ja["moved_aside"], jb["moved_aside"]);
    assert_eq!(
        ja["goal"]["seen"]["achieved"],
        Value::Bool(true),
        "the goal is not seen to hold: stop {}, goal {}",
        ja["stop"],
        ja["goal"]
    );
    assert_eq!(
        ja["goal"]["true"]["achieved"],
        Value::Bool(true),
        "{}",
        ja["goal"]
    );
    // What perception was not sure of in the final view is reported (the
    // same for the same seed).
    assert!(ja["perception_warnings"].is_array(), "{ja}");
    assert_eq!(ja["perception_warnings"], jb["perception_warnings"]);
    assert_eq!(a.status.code(), Some(0), "{}", text(&a.stderr));

    // `--image`: labelled, compressed PNGs.
    let views: Vec<(u64, Option<image::RgbImage>)> = ["before.png", "after.png"]
        .iter()
        .map(|n| {
            let path = images.join(n);
            let bytes = std::fs::metadata(&path).map_or(0, |m| m.len());
            (bytes, image::open(&path).ok().map(|i| i.to_rgb8()))
        })
        .collect();
    let svg = std::fs::read_to_string(dir.join("pose.svg")).unwrap_or_default();
    let _ = std::fs::remove_dir_all(&dir);
    for (bytes, view) in views {
        let view = view.expect("the PNG decodes");
        // The camera's 640 × 480 view and a 46-pixel label strip below.
        assert_eq!(view.dimensions(), (640, 526));
        // Compressed: a raw frame was 922 KB; these are about 125 KB.
        assert!(bytes < 300_000, "{bytes} bytes");
        // The strip is labelled: white text on its dark ground.
        let white = (480..526)
            .flat_map(|y| (0..640).map(move |x| (x, y)))
            .filter(|&(x, y)| view.get_pixel(x, y).0.iter().all(|&c| c > 160))
            .count();
        assert!(white > 500, "{white} light pixels in the label strip");
        // And the boxes are named: white text on each box's colour.
        let named = view.pixels().filter(|p| p.0 == [255, 255, 255]).count();
        assert!(named > 20, "{named} white pixels of names");
    }
    // `--svg`: the pose over the perceived scene, an SVG that parses, with
    // the tool placed and the outcome in its title.
    let j = &ja;
    let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}:\n{svg}"));
    let words: Vec<&str> = doc.descendants().filter_map(|n| n.text()).collect();
    let literal = j["steps"]
        .as_array()
        .into_iter()
        .flatten()
        .flat_map(|s| s["calls"].as_array().into_iter().flatten())
        .flat_map(|c| c["poses"].as_array().into_iter().flatten())
        .find_map(|p| p["literal"].as_str())
        .expect("a solved pose")
        .to_string();
    let title = words
        .iter()
        .find(|w| w.contains(" at x ") && w.contains("the goal holds as seen"))
        .unwrap_or_else(|| panic!("no title with the pose and the outcome: {words:?}"));
    let tool = title.split(' ').next().unwrap_or_default();
    assert!(
        tool.starts_with("hook_") && literal.contains(tool),
        "the title names the tool of {literal}: {title}"
    );
    for name in ["tube", "cube", "pose"] {
        assert!(words.iter().any(|w| w.contains(name)), "{name}: {words:?}");
    }
}

/// `use "<domain>";` then `body`, written to `path`.
#[test]
fn a_plan_with_no_hypothesis_to_solve_with_is_refused_before_the_physics() {
    // A copy of tube_pull without its expected/ folder: no hypothesis.
    let dir = temp("no_hypothesis");
    let domain = variant_domain(&dir, "tube_pull", "bare", &[]);
    let out = faber(&["sim", &domain.display().to_string(), "--seed", "1"]);
    let err = text(&out.stderr);
    assert_eq!(out.status.code(), Some(2), "{err}");
    assert!(
        err.contains("step 2 `(position_tool")
            && err.contains("solves `tool_pose`, which has no hypothesis")
            && err.contains("--hypothesis FILE"),
        "{err}"
    );
    // Nothing ran: no behaviour's progress, no grasp.
    assert!(!err.contains("grasp("), "{err}");
    let _ = std::fs::remove_dir_all(&dir);
}

fn with_domain(path: &Path, body: &str) {
    let domain = workspace_root().join("domains/tube_pull/tube_pull.fab");
    let text = format!("use {:?};\n\n{body}", domain.display().to_string());
    std::fs::write(path, text).expect("writes");
}

#[test]
fn perception_prints_a_state_and_a_scene_that_check_and_the_scene_runs() {
    let dir = temp("perceive");
    // On standard output the text `use`s the domain from the current
    // folder (the workspace root here), so it checks written there.
    let state = faber(&["perceive", "domains/tube_pull", "--seed", "1"]);
    assert_eq!(state.status.code(), Some(0), "{}", text(&state.stderr));
    let state_text = text(&state.stdout);
    assert!(state_text.contains("state perceived {"), "{state_text}");
    assert!(state_text.contains("    cube: ("), "{state_text}");
    assert!(
        state_text.contains("use \"domains/tube_pull/tube_pull.fab\";"),
        "{state_text}"
    );
    // With `-o`, the `use` line and the robot's path are relative to the
    // file written, wherever it is: it checks as it is.
    let file = dir.join("state.fab");
    let written = faber(&[
        "perceive",
        "domains/tube_pull",
        "--seed",
        "1",
        "-o",
        &file.display().to_string(),
    ]);
    assert_eq!(written.status.code(), Some(0), "{}", text(&written.stderr));
    let checked = faber(&["check", &file.display().to_string()]);
    assert_eq!(
        checked.status.code(),
        Some(0),
        "{state_text}\n{}",
        text(&checked.stderr)
    );

    // Into a folder that does not exist yet: it is made.
    let file = dir.join("perceived/scene.fab");
    let scene = faber(&[
        "perceive",
        "domains/tube_pull",
        "--seed",
        "1",
        "--as-scene",
        "-o",
        &file.display().to_string(),
    ]);
    assert_eq!(scene.status.code(), Some(0), "{}", text(&scene.stderr));
    let scene_text = std::fs::read_to_string(&file).expect("the scene is written");
    assert!(
        scene_text.contains("scene perceived_scene {"),
        "{scene_text}"
    );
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
    assert_eq!(j["goal"]["seen"]["achieved"], Value::Bool(true), "{j}");
    // The camera's 640 × 480 view and the label strip below it.
    assert_eq!(sizes, vec![Some((640, 526)); 2]);
}

/// The extent of `object` in a sim report's `extents`, from `which`
/// (`perceived` or `true`).
fn extent(report: &Value, object: &str, which: &str) -> [f64; 4] {
    let row = report["extents"]
        .as_array()
        .into_iter()
        .flatten()
        .find(|r| r["object"] == object)
        .unwrap_or_else(|| panic!("no row for {object}: {report}"));
    let e = &row[which];
    ["xmin", "ymin", "xmax", "ymax"].map(|k| e[k].as_f64().unwrap_or(f64::NAN))
}

#[test]
fn the_goal_names_the_second_cube_and_only_its_coming_out_succeeds() {
    let dir = temp("two_cubes");
    let file = dir.join("two_cubes.fab");
    // Two cubes in the tube; the goal names the one in the right back,
    // which the compiler finds from the `where` conditions.
    with_domain(
        &file,
        "object cube_a: cube;\n\n\
         scene two_cubes = tube_world with {\n    \
             cube_a at (-0.05, 0.725, 0.025) size (0.05, 0.05, 0.05) mass 0.1 friction 0.5;\n}\n\n\
         problem second_out in two_cubes {\n    \
             init: hand_empty, on_table(hook_n3), on_table(hook_n4);\n    \
             goal: out_of_tube(C, tube) where C: cube, in_tube(C, tube), in_tube_side(C, tube, right);\n}\n",
    );
    let path = file.display().to_string();
    let checked = faber(&["check", &path]);
    assert_eq!(checked.status.code(), Some(0), "{}", text(&checked.stderr));
    let run = |tool: &str, pose: &str| {
        let out = faber(&[
            "sim",
            &path,
            "--problem",
            "second_out",
            "--tool",
            tool,
            "--pose",
            pose,
            "--json",
        ]);
        (out.status.code(), json(&out))
    };
    // The right hook behind the right cube (the goal's): it comes out.
    let (code, right) = run("hook_n3", "0.015,0.562,0");
    let literal = &right["goal"]["true"]["literals"][0]["literal"];
    assert_eq!(literal, "out_of_tube(cube, tube)", "{}", right["goal"]);
    assert_eq!(
        right["goal"]["true"]["achieved"],
        Value::Bool(true),
        "{right}"
    );
    assert_eq!(
        right["goal"]["seen"]["achieved"],
        Value::Bool(true),
        "{right}"
    );
    assert_eq!(code, Some(0), "{right}");
    // The left hook behind the left cube: that one comes out, the goal's
    // stays in, and the trial fails.
    let (code, left) = run("hook_n4", "-0.015,0.562,0");
    let tube = extent(&left, "tube", "true");
    let first = extent(&left, "cube_a", "true");
    let second = extent(&left, "cube", "true");
    assert!(
        first[3] <= tube[1],
        "cube_a is out of the tube: {first:?} {tube:?}"
    );
    assert!(
        second[3] > tube[1],
        "the goal's cube stayed in: {second:?} {tube:?}"
    );
    assert_eq!(
        left["goal"]["true"]["achieved"],
        Value::Bool(false),
        "{left}"
    );
    assert_eq!(
        left["goal"]["seen"]["achieved"],
        Value::Bool(false),
        "{left}"
    );
    assert_eq!(code, Some(1), "{left}");
}

#[test]
fn a_turned_hook_slides_the_cube_sideways_out_of_the_slot() {
    // side_drag (seed 0): the right hook at yaw 270, its handle behind the
    // cube at the far front place, slid 26 cm to the left: every behaviour
    // completes and the cube comes out of the slot's left end, as seen and
    // truly. The left hook at the same place (its hook pointing away from
    // the robot) has no room in front of the cube and drags nothing.
    // Without the slide's hover the right hook was turned in the hand and
    // blocked (timeout, the cube not out: checked).
    let run = |tool: &str| {
        json(&faber(&[
            "sim",
            "domains/side_drag",
            "--tool",
            tool,
            "--place",
            "far_front",
            "--json",
        ]))
    };
    let r5 = run("hook_r5");
    let calls: Vec<(String, String)> = r5["steps"]
        .as_array()
        .expect("steps")
        .iter()
        .flat_map(|s| s["calls"].as_array().cloned().unwrap_or_default())
        .map(|c| {
            let f = |k: &str| c[k].as_str().unwrap_or_default().to_string();
            (f("call"), f("outcome"))
        })
        .collect();
    assert_eq!(calls.len(), 3, "{r5}");
    assert!(calls[1].0.ends_with(", 270))"), "placed turned: {calls:?}");
    assert!(
        calls[2].0.starts_with("slide(hook_r5, -0.26, 0)"),
        "{calls:?}"
    );
    assert!(calls.iter().all(|(_, o)| o == "completed"), "{calls:?}");
    assert_eq!(r5["goal"]["seen"]["achieved"], true, "{r5}");
    assert_eq!(r5["goal"]["true"]["achieved"], true, "{r5}");
    let l5 = run("hook_l5");
    assert_eq!(l5["goal"]["true"]["achieved"], false, "{l5}");
}
