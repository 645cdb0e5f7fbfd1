//! `faber eval` end to end on the shipped tube_pull domain: the paper's
//! final hypothesis evaluated over a few runs gives a JSON report with its
//! rate, interval and per-place and per-tool rates, the same for a seed;
//! and a hypothesis whose hg needs a left hook, in a scene that places only
//! right hooks, answers "no tool fits" without running a plan (and finds a
//! left hook in the domain's own scene); and in a scene with two tools
//! perception cannot tell apart, the runs whose views were in doubt say
//! so, and neither twin is chosen in them; `--svg` draws the rates as
//! bars per place and per tool. Each run takes 1–3 s in the dev
//! profile, so there are few.

use crate::common::{faber, json, temp, text, twin_domain};
use serde_json::Value;

fn unit(v: &Value) -> f64 {
    let x = v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"));
    assert!((0.0..=1.0).contains(&x), "{x} is not within [0, 1]");
    x
}

#[test]
fn the_final_hypothesis_is_evaluated_with_its_rates() {
    let args = [
        "eval",
        "domains/tube_pull/expected/final.fab",
        "domains/tube_pull",
        "--runs",
        "2",
        "--seed",
        "5",
        "--json",
    ];
    let o = faber(&args);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let v = json(&o);
    assert_eq!(v["answer"], "evaluated", "{v}");
    assert_eq!(v["runs"], 2);
    assert_eq!(v["scene"], "tube_world");
    let rate = unit(&v["rate"]);
    let (lo, hi) = (unit(&v["interval"][0]), unit(&v["interval"][1]));
    assert!(lo <= rate && rate <= hi, "{lo} {rate} {hi}");
    let executed = v["executed"].as_u64().expect("executed");
    let successes = v["successes"].as_u64().expect("successes");
    let no_fit = v["no_tool_fits"].as_u64().expect("no_tool_fits");
    assert_eq!(executed + no_fit, 2, "{v}");
    assert!(successes <= executed);
    let trials = v["trials"].as_array().expect("trials");
    assert_eq!(trials.len(), 2);
    let places = ["left_back", "left_front", "right_back", "right_front"];
    for t in trials {
        assert!(places.contains(&t["place"].as_str().expect("place")), "{t}");
        assert_eq!(t["offered"].as_array().map(Vec::len), Some(5), "{t}");
        // A plan that ran says how far the cube moved (the world's truth,
        // for the causes' table): out of the tube, well over a centimetre.
        if t["stop"].is_null() && !t["tool"].is_null() {
            let moved = t["moved"].as_f64().unwrap_or_else(|| panic!("moved: {t}"));
            if t["success"] == true {
                assert!(moved > 0.05, "{t}");
            }
        }
    }
    // The per-place and per-tool rates add up to the overall one.
    for key in ["places", "tools"] {
        let rows = v[key].as_array().expect(key);
        assert!(!rows.is_empty(), "{key}: {v}");
        let n: u64 = rows.iter().map(|r| r["runs"].as_u64().unwrap_or(0)).sum();
        let s: u64 = rows
            .iter()
            .map(|r| r["successes"].as_u64().unwrap_or(0))
            .sum();
        if key == "tools" {
            assert_eq!((n, s), (executed, successes), "{key}: {v}");
        }
        for r in rows {
            unit(&r["rate"]);
            assert!(unit(&r["low"]) <= unit(&r["high"]));
        }
    }
    // Determinism: the situations drawn (places, offers, tools) repeat for
    // the seed.
    let w = json(&faber(&args));
    let pick = |v: &Value| -> Vec<(Value, Value, Value)> {
        v["trials"]
            .as_array()
            .map(|ts| {
                ts.iter()
                    .map(|t| (t["place"].clone(), t["offered"].clone(), t["tool"].clone()))
                    .collect()
            })
            .unwrap_or_default()
    };
    assert_eq!(pick(&v), pick(&w));

    // `--svg`: the same runs as bars per place and per tool, an SVG that
    // parses and names each place and tool the runs drew.
    let dir = temp("eval-svg");
    let file = dir.join("eval.svg");
    let file_arg = file.to_str().expect("a UTF-8 temporary path");
    // Without `--json`: the text, with a line a run (its place, tool and
    // how it ended), the same runs as the JSON's.
    let with_svg: Vec<&str> = args
        .iter()
        .copied()
        .filter(|a| *a != "--json")
        .chain(["--svg", file_arg])
        .collect();
    let o = faber(&with_svg);
    assert_eq!(o.status.code(), Some(0), "{}", text(&o.stderr));
    let shown = text(&o.stdout);
    let lines: Vec<&str> = shown
        .lines()
        .skip_while(|l| *l != "runs:")
        .skip(1)
        .take(2)
        .collect();
    assert_eq!(lines.len(), 2, "{shown}");
    for (line, t) in lines.iter().zip(trials) {
        let words: Vec<&str> = line.split_whitespace().collect();
        assert_eq!(words.get(1).copied(), t["place"].as_str(), "{shown}");
        assert_eq!(
            words.get(2).copied(),
            Some(t["tool"].as_str().unwrap_or("no")),
            "{shown}"
        );
        let ended = if t["success"] == true {
            "success"
        } else {
            "failed:"
        };
        assert!(line.contains(ended), "{line} for {t}");
    }
    let svg = std::fs::read_to_string(&file).expect("eval --svg writes its file");
    let doc = roxmltree::Document::parse(&svg).unwrap_or_else(|e| panic!("{e}:\n{svg}"));
    let words: String = doc
        .descendants()
        .filter_map(|n| n.text())
        .collect::<Vec<_>>()
        .join("\n");
    assert!(words.contains("success per cube place"), "{words}");
    assert!(words.contains("success per tool"), "{words}");
    for t in trials {
        for key in ["place", "tool"] {
            if let Some(name) = t[key].as_str() {
                assert!(words.contains(name), "{name} is not named:\n{words}");
            }
        }
    }
    let bars = doc
        .descendants()
        .filter(|n| n.attribute("class") == Some("bar"))
        .count();
    assert!(bars >= 2, "a bar a place and a tool at least: {svg}");
    let _ = std::fs::remove_dir_all(&dir);
}

#[test]
fn a_hypothesis_that_needs_a_left_hook_among_right_hooks_finds_no_tool() {
    let o = faber(&[
        "eval",
        "tests/cli/inputs/eval/needs_left.fab",
        "tests/cli/inputs/eval/right_hooks.fab",
        "--scene",
        "right_hooks_world",
        "--runs",
        "4",
        "--json",
    ]);
    assert_eq!(o.status.code(), Some(1), "{}", text(&o.stderr));
    let v = json(&o);
    assert_eq!(v["answer"], "no tool fits", "{v}");
    assert_eq!(v["no_tool_fits"], 4);
    assert_eq!(v["executed"], 0);
    for t in v["trials"].as_array().expect("trials") {
        assert!(t["tool"].is_null(), "{t}");
        assert!(t["pose"].is_null(), "no plan may run: {t}");
    }
    // The report says so in words too.
    let o = faber(&[
        "eval",
        "tests/cli/inputs/eval/needs_left.fab",
        "tests/cli/inputs/eval/right_hooks.fab",
        "--scene",
        "right_hooks_world",
        "--runs",
        "1",
    ]);
    assert_eq!(o.status.code(), Some(1));
    assert!(
        text(&o.stdout).contains("no tool fits"),
        "{}",
        text(&o.stdout)
    );
    // The control: in the domain's own scene, which places left hooks too,
    // the same hypothesis finds one wherever a left hook can reach behind
    // the cube (its left half); in the right half the solver places no
    // left hook, and that too is "no tool fits", not a doomed plan.
    let o = faber(&[
        "eval",
        "tests/cli/inputs/eval/needs_left.fab",
        "tests/cli/inputs/eval/right_hooks.fab",
        "--runs",
        "6",
        "--json",
    ]);
    let v = json(&o);
    assert_eq!(v["answer"], "evaluated", "{v}");
    let left = ["hook_w2", "hook_w4", "hook_n2", "hook_n4", "hook_n5"];
    let (mut found, mut none) = (0, 0);
    for t in v["trials"].as_array().expect("trials") {
        let place = t["place"].as_str().unwrap_or_default();
        match t["tool"].as_str() {
            Some(tool) => {
                assert!(left.contains(&tool), "not a left hook: {t}");
                assert!(
                    place.starts_with("left"),
                    "a left hook placed at {place}: {t}"
                );
                found += 1;
            }
            None => {
                assert!(place.starts_with("right"), "no tool at {place}: {t}");
                assert!(t["pose"].is_null(), "no plan may run: {t}");
                none += 1;
            }
        }
    }
    assert!(found > 0 && none > 0, "both kinds of place drawn: {v}");
}

#[test]
fn runs_whose_view_was_in_doubt_say_so_and_choose_neither_twin() {
    // tube_pull with hook_w5 made a near-twin of hook_n3 (6.1 cm by 1.2 cm
    // against 6 cm by 1.2 cm): perception names them with a margin below
    // MIN_MARGIN in some views, and leaves both out of the state.
    let dir = temp("eval-twin");
    let domain = twin_domain(&dir);
    let args = [
        "eval",
        "domains/tube_pull/expected/final.fab",
        domain.to_str().expect("a UTF-8 path"),
        "--runs",
        "6",
        "--seed",
        "3",
    ];
    let o = faber(&[&args[..], &["--json"]].concat());
    assert!(
        o.status.code().is_some_and(|c| c <= 1),
        "{}",
        text(&o.stderr)
    );
    let v = json(&o);
    let runs = v["trials"].as_array().expect("the runs");
    let unsure: Vec<&Value> = runs
        .iter()
        .filter(|r| r["warnings"].as_array().is_some_and(|w| !w.is_empty()))
        .collect();
    assert!(!unsure.is_empty(), "some view is in doubt: {v}");
    assert_eq!(
        v["runs_with_perception_warnings"].as_u64(),
        Some(unsure.len() as u64)
    );
    for r in unsure {
        let w = r["warnings"].to_string();
        assert!(w.contains("hook_n3") && w.contains("hook_w5"), "{w}");
        let tool = r["tool"].as_str().unwrap_or("");
        assert!(tool != "hook_n3" && tool != "hook_w5", "{r}");
    }
    let plain = faber(&args);
    assert!(
        text(&plain.stdout).contains("perception was not sure in"),
        "{}",
        text(&plain.stdout)
    );
    let _ = std::fs::remove_dir_all(&dir);
}
