//! The solver on hand-checked regions of the tube_pull domain (its
//! geometry: the tube's box x −0.1…0.1, y 0.5…0.8 with 1 cm walls; the cube
//! x 0.025…0.075, y 0.7…0.75; the tool hook_n3, a 0.4 m handle with a
//! 0.06 m hook on the right of its back end), and the paper's case: the
//! final hs of `expected/final.fab` bound to the teacher's tool and cube.

use faber_compiler::ir::{self, Domain, Term};
use faber_solve::{
    Infeasible, Options, Problem, Reason, Solution, YawFailure, holds_at, literal_text, obstacles,
    spatial_literals,
};

fn domain(rel: &str) -> Domain {
    faber_tests::compile_shipped(rel)
}

fn atom(d: &Domain, pred: &str, args: &[&str]) -> Term {
    let sym = |n: &str| d.symbols.get(n).unwrap_or_else(|| panic!("{n} is a name"));
    Term::Compound(sym(pred), args.iter().map(|a| Term::Atom(sym(a))).collect())
}

fn tool<'d>(d: &'d Domain, name: &str) -> &'d ir::ToolDef {
    let s = d.symbols.get(name).expect("tool name");
    d.tools.iter().find(|t| t.name == s).expect("tool")
}

fn state<'d>(d: &'d Domain, name: &str) -> &'d ir::State {
    let s = d.symbols.get(name).expect("state name");
    d.states.iter().find(|t| t.name == s).expect("state")
}

fn problem<'d>(d: &'d Domain, hg: Vec<Term>, hs: Vec<Term>) -> Problem<'d> {
    Problem {
        domain: d,
        tool: tool(d, "hook_n3"),
        state: state(d, "teacher_placed"),
        hg,
        hs,
        obstacles: vec![],
    }
}

fn solved(p: &Problem, o: &Options) -> Solution {
    faber_solve::solve(p, o).unwrap_or_else(|e| panic!("{e:?}"))
}

/// Every kept literal holds at the solution, by ir's semantics.
fn assert_kept_hold(p: &Problem, s: &Solution) {
    for &i in &s.kept {
        let lit = p.hg.iter().chain(&p.hs).nth(i).expect("index");
        let text = literal_text(p.domain, lit);
        assert_eq!(
            holds_at(p.domain, p.state, &s.parts, lit),
            Some(true),
            "{text}"
        );
    }
}

fn tube_pull() -> Domain {
    domain("domains/tube_pull/tube_pull.fab")
}

#[test]
fn a_feasible_region_gives_a_pose_where_every_kept_literal_holds() {
    let d = tube_pull();
    let hs = vec![
        atom(&d, "in_tube", &["hook_n3_hook", "tube"]),
        atom(&d, "behind", &["hook_n3_hook", "cube"]),
        atom(&d, "in_tube_side", &["hook_n3_hook", "tube", "left"]),
    ];
    let p = problem(&d, vec![], hs);
    let s = solved(&p, &Options::default());
    assert_eq!(s.kept.len(), 3, "{s:?}");
    assert!(s.dropped.is_empty());
    assert_kept_hold(&p, &s);
}

#[test]
fn of_two_contradicting_literals_the_later_is_dropped_and_names_the_earlier() {
    let d = tube_pull();
    let hg = vec![atom(&d, "right_of", &["hook_n3_handle", "cube"])];
    let hs = vec![
        atom(&d, "in_tube", &["hook_n3_hook", "tube"]),
        atom(&d, "left_of", &["hook_n3_handle", "cube"]),
    ];
    let p = problem(&d, hg, hs);
    let s = solved(&p, &Options::default());
    assert_eq!(
        s.dropped,
        vec![(2, Reason::Infeasible { with: vec![0] })],
        "{s:?}"
    );
    let report = s.describe(&p);
    assert!(
        report.contains(&"dropped left_of(hook_n3_handle, cube): infeasible with right_of(hook_n3_handle, cube)".to_string()),
        "{report:#?}"
    );
    assert_kept_hold(&p, &s);
}

#[test]
fn contradicting_hg_literals_are_infeasible_at_every_yaw() {
    let d = tube_pull();
    let hg = vec![
        atom(&d, "right_of", &["hook_n3_handle", "cube"]),
        atom(&d, "left_of", &["hook_n3_handle", "cube"]),
    ];
    let p = problem(&d, hg, vec![]);
    let o = Options::default();
    let Err(Infeasible { yaws }) = faber_solve::solve(&p, &o) else {
        panic!("no pose is both left and right of the cube")
    };
    assert_eq!(yaws.len(), o.yaws.len());
}

#[test]
fn the_literal_dropped_is_the_later_in_the_seeded_order() {
    let d = tube_pull();
    let hs = vec![
        atom(&d, "right_of", &["hook_n3_handle", "cube"]),
        atom(&d, "left_of", &["hook_n3_handle", "cube"]),
    ];
    let p = problem(&d, vec![], hs);
    let mut seen = vec![];
    for seed in 0..16 {
        let s = solved(
            &p,
            &Options {
                seed,
                ..Options::default()
            },
        );
        assert_eq!(s.kept, vec![s.order[0]], "seed {seed}: {s:?}");
        let with = vec![s.order[0]];
        assert_eq!(s.dropped, vec![(s.order[1], Reason::Infeasible { with })]);
        seen.push(s.order[1]);
    }
    assert!(
        seen.contains(&0) && seen.contains(&1),
        "seeds change the order: {seen:?}"
    );
}

#[test]
fn a_literal_about_other_objects_is_checked_against_the_state() {
    let d = tube_pull();
    let hs = vec![
        atom(&d, "in_tube", &["hook_n3_hook", "tube"]),
        atom(&d, "in_tube", &["cube", "tube"]),
        atom(&d, "behind", &["cube", "tube"]),
    ];
    let p = problem(&d, vec![], hs);
    let s = solved(&p, &Options::default());
    assert!(s.kept.contains(&1), "{s:?}");
    assert_eq!(s.dropped, vec![(2, Reason::FalseInState)]);
}

#[test]
fn a_hypothesis_that_says_nothing_of_the_tools_parts_places_it_nowhere() {
    // Only literals about the cube: no pose of the tool is better than
    // another, and the table's bounds are no place to send the arm.
    let d = tube_pull();
    let hs = vec![atom(&d, "in_tube", &["cube", "tube"])];
    let p = problem(&d, vec![], hs);
    let e = faber_solve::solve(&p, &Options::default()).expect_err("no pose");
    assert!(!e.yaws.is_empty());
    assert!(
        e.yaws.iter().all(|(_, f)| *f == YawFailure::Unplaced),
        "{e:?}"
    );
}

#[test]
fn a_wide_region_keeps_the_margin_from_every_boundary() {
    let d = tube_pull();
    let hs = vec![atom(&d, "in_tube", &["hook_n3_hook", "tube"])];
    let p = problem(&d, vec![], hs);
    let o = Options {
        yaws: vec![0.0],
        ..Options::default()
    };
    let s = solved(&p, &o);
    assert!((s.slack - o.margin).abs() < 1e-9, "{s:?}");
    let hook = s.parts[1].1;
    for gap in [
        hook.xmin + 0.1,
        0.1 - hook.xmax,
        hook.ymin - 0.5,
        0.8 - hook.ymax,
    ] {
        assert!(
            gap >= o.margin - 1e-9,
            "{gap} from a wall of the tube's box: {hook:?}"
        );
    }
}

#[test]
fn a_narrow_region_is_solved_at_its_centre() {
    let d = tube_pull();
    // handle.xmax within 1 cm of cube.xmin: a strip 2 cm wide.
    let hs = vec![atom(&d, "touching", &["hook_n3_handle", "cube", "right"])];
    let p = problem(&d, vec![], hs);
    let s = solved(&p, &Options::default());
    let handle = s.parts[0].1;
    assert!((handle.xmax - 0.025).abs() < 1e-9, "{handle:?}");
    assert!((s.slack - 0.01).abs() < 1e-9, "{s:?}");
}

/// Seed 42's solution of the paper's case, committed as printed once from
/// the current code: a checkpoint written today must replay the same draws
/// tomorrow. The pose is the same for every seed here (all eight literals
/// are kept), so the literals' order is what pins the seed's draws.
#[test]
fn seed_42_gives_its_committed_solution() {
    let d = final_hypothesis();
    let hs = spatial_literals(&d, &d.hypotheses[0].hs, &teacher_bindings());
    let p = problem(&d, vec![], hs);
    let o = Options {
        seed: 42,
        ..Options::default()
    };
    let s = solved(&p, &o);
    let close = |got: f64, want: f64| (got - want).abs() < 1e-9;
    assert!(
        close(s.x, 0.015) && close(s.y, 0.562) && close(s.yaw, 0.0) && close(s.slack, 0.01),
        "{s:?}"
    );
    assert_eq!(s.order, [3, 1, 6, 2, 4, 0, 7, 5], "{s:?}");
    assert_eq!(s.kept, s.order, "every literal is kept: {s:?}");
    assert!(s.dropped.is_empty() && s.separated.is_empty(), "{s:?}");
}

#[test]
fn a_part_is_moved_out_of_an_obstacle_in_its_way() {
    let d = tube_pull();
    let hs = vec![atom(&d, "in_tube", &["hook_n3_hook", "tube"])];
    let mut p = problem(&d, vec![], hs);
    let o = Options::default();
    let free = solved(&p, &o);
    let hook = free.parts[1].1;
    p.obstacles = vec![faber_solve::Obstacle {
        fixed: true,
        name: "block".into(),
        extent: ir::Extent {
            xmin: hook.xmin - 0.01,
            ..hook
        },
    }];
    let s = solved(&p, &o);
    assert!(!s.separated.is_empty(), "{s:?}");
    for (_, e) in &s.parts {
        assert!(!obstacles::collide(e, &p.obstacles[0].extent), "{e:?}");
    }
    assert_kept_hold(&p, &s);
}

fn final_hypothesis() -> Domain {
    domain("domains/tube_pull/expected/final.fab")
}

fn teacher_bindings() -> Vec<(&'static str, &'static str)> {
    vec![
        ("Handle", "hook_n3_handle"),
        ("Box", "cube"),
        ("Hook", "hook_n3_hook"),
        ("Tube", "tube"),
        ("Side", "right"),
        ("End", "back"),
    ]
}

#[test]
fn the_papers_final_hs_puts_the_hook_behind_the_cube_on_its_right() {
    let d = final_hypothesis();
    let h = &d.hypotheses[0];
    let b = teacher_bindings();
    let hg = spatial_literals(&d, &h.hg, &b);
    let hs = spatial_literals(&d, &h.hs, &b);
    assert_eq!(hs.len(), 8, "the final hs has eight spatial literals");
    let scene = d.scenes.first().expect("the tube_world scene");
    let st = state(&d, "teacher_placed");
    let p = Problem {
        domain: &d,
        tool: tool(&d, "hook_n3"),
        state: st,
        hg,
        hs,
        obstacles: obstacles::from_scene(&d, scene, st),
    };
    let s = solved(&p, &Options::default());
    assert!(s.dropped.is_empty(), "{s:?}");
    assert_eq!(s.yaw, 0.0);
    // The teacher's own pose: the handle's centre at (0.015, 0.562), the
    // handle flush with the cube's left face, the hook flush with its back.
    assert!(
        (s.x - 0.015).abs() < 1e-6 && (s.y - 0.562).abs() < 1e-6,
        "{s:?}"
    );
    assert_kept_hold(&p, &s);
    let parts = &s.parts;
    let check = |pred: &str, args: &[&str]| holds_at(&d, st, parts, &atom(&d, pred, args));
    assert_eq!(
        check("touching", &["hook_n3_hook", "cube", "back"]),
        Some(true)
    );
    assert_eq!(
        check("touching", &["hook_n3_handle", "cube", "right"]),
        Some(true)
    );
    assert_eq!(
        check("in_tube_side", &["hook_n3_hook", "tube", "right"]),
        Some(true)
    );
    assert_eq!(check("behind", &["hook_n3_hook", "cube"]), Some(true));
    for (_, e) in parts {
        for o in &p.obstacles {
            assert!(!obstacles::collide(e, &o.extent), "{e:?} in {}", o.name);
        }
    }
}

/// The barb of `tests/data/angled.fab` (a hook at 45°) placed with its
/// hook against the cube's back: the problem and the free solution.
fn barb_problem(d: &Domain) -> Problem<'_> {
    Problem {
        domain: d,
        tool: tool(d, "barb"),
        state: state(d, "seen"),
        hg: vec![],
        hs: vec![atom(d, "touching", &["barb_hook", "cube", "back"])],
        obstacles: vec![],
    }
}

/// A fixed box of side `2·half` centred at `c`.
fn fixed_box(c: [f64; 2], half: f64) -> faber_solve::Obstacle {
    faber_solve::Obstacle {
        name: "box".into(),
        extent: ir::Extent {
            xmin: c[0] - half,
            ymin: c[1] - half,
            xmax: c[0] + half,
            ymax: c[1] + half,
        },
        fixed: true,
    }
}

#[test]
fn a_box_inside_a_turned_hooks_bounds_but_clear_of_its_bar_is_no_obstacle() {
    let d = domain("runtime/solve/tests/data/angled.fab");
    let o = Options {
        yaws: vec![0.0],
        ..Options::default()
    };
    let mut p = barb_problem(&d);
    let free = solved(&p, &o);
    let hook = faber_solve::pose::placed_parts(&d, p.tool, 0.0)[1];
    assert!(!hook.is_axis_aligned());
    let at = (free.x, free.y);
    let e = hook.extent(free.x, free.y);
    // The corner of the hook's bounds furthest from its bar, and a 6 mm box
    // just inside it.
    let half = 0.003;
    let corners = [
        [e.xmin + half, e.ymin + half],
        [e.xmax - half, e.ymin + half],
        [e.xmin + half, e.ymax - half],
        [e.xmax - half, e.ymax - half],
    ];
    let gap = |c: [f64; 2]| obstacles::part_gap(&hook, at, &fixed_box(c, half).extent);
    let corner = corners
        .into_iter()
        .max_by(|a, b| gap(*a).total_cmp(&gap(*b)))
        .expect("four corners");
    let b = fixed_box(corner, half);
    assert!(
        obstacles::overlap(&e, &b.extent) > 0.0,
        "the box lies in the bounds"
    );
    assert!(
        gap(corner) > faber_solve::CLEARANCE,
        "the box is clear of the bar: {}",
        gap(corner)
    );
    p.obstacles = vec![b];
    let s = solved(&p, &o);
    assert!(s.separated.is_empty(), "{s:?}");
    assert_eq!((s.x, s.y), (free.x, free.y));
}

#[test]
fn a_turned_hook_is_kept_its_clearance_from_a_box_on_its_bar() {
    let d = domain("runtime/solve/tests/data/angled.fab");
    let o = Options {
        yaws: vec![0.0],
        ..Options::default()
    };
    let mut p = barb_problem(&d);
    let free = solved(&p, &o);
    let parts = faber_solve::pose::placed_parts(&d, p.tool, 0.0);
    let hook = parts[1];
    // A box on the middle of the hook's bar.
    let c = [free.x + hook.offset[0], free.y + hook.offset[1]];
    p.obstacles = vec![fixed_box(c, 0.004)];
    assert!(obstacles::part_gap(&hook, (free.x, free.y), &p.obstacles[0].extent) < 0.0);
    let s = solved(&p, &o);
    assert!(!s.separated.is_empty(), "{s:?}");
    for part in &parts {
        let g = obstacles::part_gap(part, (s.x, s.y), &p.obstacles[0].extent);
        assert!(g >= faber_solve::CLEARANCE - 1e-9, "{g}");
    }
}
