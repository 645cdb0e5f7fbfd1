//! The experiment's tool (`run::choose_tool`): the most similar tool that
//! the constraint solver can place, in the teacher's state of
//! `domains/tube_pull` (the cube in the right half, at the back) without
//! the teacher's tool, with the offered tools where the scene lays them;
//! a tool the state does not show is not chosen.

use faber_ir::ir::{self, Hypothesis, Symbol, Term};
use faber_learn::{Background, clause, ebl, run, select};

fn tube_pull() -> (ir::Domain, Background, Hypothesis) {
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let mut bg = Background::new(&d).expect("the engine loads tube_pull");
    let h = ebl::initial_for_task(&mut bg, &d.learning[0]).expect("initial");
    (d, bg, h)
}

fn sym(d: &ir::Domain, n: &str) -> Symbol {
    d.symbols.get(n).expect("tube_pull names it")
}

/// hg: `attached(Handle, Hook)` (which links the hook to the head) and
/// hs's literals about the hook of the predicates named.
fn hg_of(bg: &Background, h: &Hypothesis, names: &[&str]) -> ir::Clause {
    let d = bg.domain();
    let var = |t: Option<&Term>, name: &str| matches!(t, Some(Term::Var(v)) if h.hs.var_names.get(*v as usize).is_some_and(|n| d.symbols.name(*n) == name));
    let lits: Vec<Term> = clause::literals(bg, &h.hs.body)
        .into_iter()
        .filter(|l| match l {
            Term::Compound(f, a) => {
                let f = d.symbols.name(*f);
                (f == "attached" && var(a.first(), "Handle") && var(a.get(1), "Hook"))
                    || (names.contains(&f) && var(a.first(), "Hook"))
            }
            _ => false,
        })
        .collect();
    assert_eq!(lits.len(), names.len() + 1, "hs has each literal once");
    clause::build(bg, h.hs.head.clone(), &lits, &h.hs.var_names)
}

/// The extents of the parts of `tools` where tube_pull's scene lays them.
fn on_table(d: &ir::Domain, tools: &[Symbol]) -> Vec<(Symbol, ir::Extent)> {
    let scene = &d.scenes[0];
    let solids = d.solids(scene);
    let mut out = vec![];
    for (i, p) in scene.placements.iter().enumerate() {
        let Some(tool) = d.tools.iter().find(|t| t.name == p.object) else {
            continue;
        };
        if !tools.contains(&tool.name) {
            continue;
        }
        let parts = solids.iter().filter(|s| s.placement == i);
        for (part, solid) in tool.parts.iter().zip(parts) {
            let c = solid.corners();
            let xs = c.map(|q| q[0]);
            let ys = c.map(|q| q[1]);
            let lo = |v: [f64; 4]| v.iter().copied().fold(f64::INFINITY, f64::min);
            let hi = |v: [f64; 4]| v.iter().copied().fold(f64::NEG_INFINITY, f64::max);
            out.push((
                part.object,
                ir::Extent {
                    xmin: lo(xs),
                    ymin: lo(ys),
                    xmax: hi(xs),
                    ymax: hi(ys),
                },
            ));
        }
    }
    out
}

fn choose(d: &ir::Domain, bg: &mut Background, h: &Hypothesis, offered: &[&str]) -> Option<String> {
    choose_seeing(d, bg, h, offered, offered)
}

/// [`choose`] with only the tools `seen` in the state.
fn choose_seeing(
    d: &ir::Domain,
    bg: &mut Background,
    h: &Hypothesis,
    offered: &[&str],
    seen: &[&str],
) -> Option<String> {
    let offered: Vec<Symbol> = offered.iter().map(|n| sym(d, n)).collect();
    let seen: Vec<Symbol> = seen.iter().map(|n| sym(d, n)).collect();
    let cube = sym(d, "cube");
    // The teacher's state without the teacher's tool, which lies where
    // the chosen one goes, and the offered tools where the scene lays
    // them (the robot picks up only a tool it sees).
    let mut state = d.demos[0].state.clone();
    state
        .extents
        .retain(|(o, _)| ["bench", "tube", "cube"].contains(&d.symbols.name(*o)));
    assert_eq!(state.extents.len(), 3);
    state.extents.extend(on_table(d, &seen));
    run::choose_tool(
        bg,
        h,
        &offered,
        &d.scenes[0],
        Some(&state),
        cube,
        &run::execute_options(7, None),
    )
    .expect("engine")
    .map(|t| d.symbols.name(t).to_string())
}

#[test]
fn the_most_similar_tool_that_can_be_placed_is_chosen() {
    let (d, mut bg, mut h) = tube_pull();
    // With hg `true` every tool can be placed: the most similar wins.
    assert_eq!(
        choose(&d, &mut bg, &h, &["hook_n4", "hook_w3", "hook_n3"]).as_deref(),
        Some("hook_n3")
    );
    // A tool the state does not show (out of view, or left out by
    // perception as in doubt) is not picked up: another one is.
    let unseen = choose_seeing(
        &d,
        &mut bg,
        &h,
        &["hook_n4", "hook_w3", "hook_n3"],
        &["hook_n4", "hook_w3"],
    );
    assert!(
        unseen.as_deref().is_some_and(|t| t != "hook_n3"),
        "{unseen:?}"
    );
    // Seeing none of them, the robot picks up none.
    assert_eq!(
        choose_seeing(&d, &mut bg, &h, &["hook_n4", "hook_w3", "hook_n3"], &[]),
        None
    );
    // hg asks the hook to be in the tube's right half, behind the cube.
    h.hg = hg_of(&bg, &h, &["in_tube_side", "touching"]);
    // hook_n4 (a narrow left hook) scores as hook_w3 (a wide right one)
    // and comes first, so similarity alone takes it...
    let n4 = sym(&d, "hook_n4");
    let w3 = sym(&d, "hook_w3");
    assert_eq!(
        select::best_tool(&mut bg, &h.hs, &h.hg, &[n4, w3]).expect("engine"),
        Some(n4)
    );
    // ...but no pose puts a left hook behind a cube in the right half.
    assert_eq!(
        choose(&d, &mut bg, &h, &["hook_n4", "hook_w3"]).as_deref(),
        Some("hook_w3")
    );
    // Only left hooks offered: no tool fits (no doomed plan).
    assert_eq!(choose(&d, &mut bg, &h, &["hook_n4", "hook_w2"]), None);
    // Without a state to solve in, similarity alone decides.
    let none = run::choose_tool(
        &mut bg,
        &h,
        &[n4, w3],
        &d.scenes[0],
        None,
        sym(&d, "cube"),
        &run::execute_options(7, None),
    )
    .expect("engine");
    assert_eq!(none, Some(n4));
}

#[test]
fn of_equally_similar_tools_the_one_placed_with_more_room_is_chosen() {
    let (d, mut bg, mut h) = tube_pull();
    h.hg = hg_of(&bg, &h, &["in_tube_side", "touching"]);
    // Two wide right hooks score the same; the longer one (7.5 cm) only
    // fits between the cube and the tube's right wall with a millimetre to
    // spare, the shorter (6 cm) with more: it is chosen though offered
    // second.
    let w5 = sym(&d, "hook_w5");
    let w3 = sym(&d, "hook_w3");
    let ranked = select::ranked(&mut bg, &h.hs, &h.hg, &[w5, w3]).expect("engine");
    assert_eq!(ranked.len(), 2);
    assert_eq!(ranked[0].1, ranked[1].1, "equally similar: {ranked:?}");
    assert_eq!(
        choose(&d, &mut bg, &h, &["hook_w5", "hook_w3"]).as_deref(),
        Some("hook_w3")
    );
}

/// A world that says the arm can or cannot reach every pose, and does
/// nothing else: what [`run::choose_turned`] asks of the world it looked at.
struct Reach(Option<bool>);

impl faber_world::Backend for Reach {
    fn reset(&mut self, _: &ir::Scene, _: u64) -> Result<(), faber_world::WorldError> {
        Ok(())
    }
    fn observe(&mut self) -> Result<ir::State, faber_world::WorldError> {
        Err(faber_world::WorldError::NotReset)
    }
    fn perform(
        &mut self,
        _: &faber_world::Call,
    ) -> Result<faber_world::CallOutcome, faber_world::WorldError> {
        Err(faber_world::WorldError::NotReset)
    }
    fn behaviours(&self) -> Vec<String> {
        vec![]
    }
    fn reachable(&self, _: Symbol, _: [f64; 3]) -> Option<bool> {
        self.0
    }
}

#[test]
fn a_tool_that_fits_only_turned_is_turned_where_the_arm_reaches() {
    let (d, mut bg, mut h) = tube_pull();
    // hg asks the hook to be in the tube's right half, behind the cube;
    // only left hooks are offered, and none fits at the teacher's yaw 0.
    h.hg = hg_of(&bg, &h, &["in_tube_side", "touching"]);
    assert_eq!(choose(&d, &mut bg, &h, &["hook_n4", "hook_w2"]), None);
    let options = run::execute_options(7, None);
    assert_eq!(
        run::unseen_yaws(bg.domain(), &h, &options),
        vec![90.0, 180.0, 270.0]
    );
    let offered = [sym(&d, "hook_n4"), sym(&d, "hook_w2")];
    let ranked = select::ranked(&mut bg, &h.hs, &h.hg, &offered).expect("engine");
    let mut state = d.demos[0].state.clone();
    state
        .extents
        .retain(|(o, _)| ["bench", "tube", "cube"].contains(&d.symbols.name(*o)));
    state.extents.extend(on_table(&d, &offered));
    let learner = bg.domain().clone();
    let turned = |reach: Option<bool>| {
        run::choose_turned(
            &learner,
            &h,
            &ranked,
            (&d.scenes[0], &state, sym(&d, "cube")),
            &options,
            &Reach(reach),
        )
        .map(|(t, pose)| (d.symbols.name(t).to_string(), pose))
    };
    // Turned half round, a left hook's hook points right, at the handle's
    // near end: behind the cube with the handle out of the tube's back
    // (its centre 0.95 m out, where `kin.rs` asks the simulated arm).
    let (tool, [x, y, yaw]) = turned(Some(true)).expect("a turned tool");
    assert!(["hook_n4", "hook_w2"].contains(&tool.as_str()), "{tool}");
    assert_eq!(yaw, 180.0);
    assert!(
        (x - 0.015).abs() < 0.01 && (y - 0.95).abs() < 0.01,
        "({x}, {y})"
    );
    // A world that cannot say is tried as one that can.
    assert_eq!(turned(None).map(|(_, [.., y])| y), Some(180.0));
    // Where the arm cannot take it there, it is not turned.
    assert_eq!(turned(Some(false)), None);
}
