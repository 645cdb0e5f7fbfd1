//! The version space on the paper's own literal sets and on states of the
//! tube_pull domain: hs generalised by the constrained LGG (trial 1 + trial
//! 6 → `Side` shared), hg specialised by negative-based reduction, tools
//! chosen by structural similarity, and the properties that must hold
//! whatever the order of the examples (hs covers every positive; hg covers
//! no negative it was reduced against; hg covers whatever hs covers).

use faber_ir::ir::{self, Extent, Label, Medium, State, Symbol, Term};
use faber_learn::{Background, clause, ebl, lgg, reduce, select};
use proptest::prelude::*;
use proptest::test_runner::{Config, TestCaseError, TestRunner};

fn fixture() -> (ir::Domain, Background) {
    let d = faber_tests::compile_shipped("runtime/learn/tests/fixtures/paper_trials.fab");
    let bg = Background::new(&d).expect("the engine loads the fixture");
    (d, bg)
}

fn tube_pull() -> (ir::Domain, Background) {
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let bg = Background::new(&d).expect("the engine loads tube_pull");
    (d, bg)
}

/// The clause of a derived predicate of the fixture, with `tool_pose` as
/// its head's functor so that clauses of different predicates generalise.
fn trial(bg: &Background, name: &str) -> ir::Clause {
    let d = bg.domain();
    let f = d.symbols.get(name).expect("the fixture defines it");
    let tp = d.symbols.get("tool_pose").expect("tool_pose");
    let c = d
        .clauses
        .iter()
        .find(|c| matches!(&c.head, Term::Compound(g, _) if *g == f))
        .expect("a clause of it");
    let Term::Compound(_, args) = &c.head else {
        unreachable!("matched above")
    };
    let mut out = c.clone();
    out.head = Term::Compound(tp, args.clone());
    out
}

fn show(bg: &Background, c: &ir::Clause) -> String {
    let d = bg.domain();
    fn term(d: &ir::Domain, c: &ir::Clause, t: &Term) -> String {
        match t {
            Term::Var(v) => c
                .var_names
                .get(*v as usize)
                .map_or(format!("_{v}"), |s| d.symbols.name(*s).to_string()),
            Term::Atom(a) => d.symbols.name(*a).to_string(),
            Term::Int(i) => i.to_string(),
            Term::Compound(f, a) => format!(
                "{}({})",
                d.symbols.name(*f),
                a.iter()
                    .map(|x| term(d, c, x))
                    .collect::<Vec<_>>()
                    .join(", ")
            ),
            t => format!("{t:?}"),
        }
    }
    let body: Vec<String> = clause::literals(bg, &c.body)
        .iter()
        .map(|l| term(d, c, l))
        .collect();
    format!("{} :- {}", term(d, c, &c.head), body.join(", "))
}

fn var_named(bg: &Background, c: &ir::Clause, lit: &str) -> Option<String> {
    // the name of the variable in the last argument of the literal `lit(…)`
    let d = bg.domain();
    clause::literals(bg, &c.body).iter().find_map(|l| match l {
        Term::Compound(f, a) if d.symbols.name(*f) == lit => match a.last() {
            Some(Term::Var(v)) => Some(d.symbols.name(c.var_names[*v as usize]).to_string()),
            _ => None,
        },
        _ => None,
    })
}

#[test]
fn trials_1_and_6_generalise_to_a_shared_side() {
    let (_, bg) = fixture();
    let (t1, t6, want) = (
        trial(&bg, "trial_1"),
        trial(&bg, "trial_6"),
        trial(&bg, "trial_1_6"),
    );
    let g = lgg::generalise(&bg, &t1, &t6);
    assert!(
        clause::variant(&bg, &g, &want),
        "got {}\nwant {}",
        show(&bg, &g),
        show(&bg, &want)
    );
    // one variable for the pair (right, left), wherever it occurs
    let text = show(&bg, &g);
    for lit in [
        "in_tube_side(Box, Tube, Side)",
        "in_tube_side(Hook, Tube, Side)",
        "touching(Handle, Box, Side)",
        "attached_side(Handle, Hook, Side)",
        "touching(Hook, Box, back)",
    ] {
        assert!(text.contains(lit), "{lit} missing from {text}");
    }
    // commutative up to renaming
    let h = lgg::generalise(&bg, &t6, &t1);
    assert!(clause::variant(&bg, &g, &h), "{}", show(&bg, &h));
    // the LGG of a clause with itself is the clause
    assert!(clause::variant(&bg, &lgg::generalise(&bg, &t1, &t1), &t1));
}

#[test]
fn a_generalised_side_pairs_with_a_constant_of_its_sort() {
    let (_, bg) = fixture();
    let t16 = trial(&bg, "trial_1_6");
    let t1 = trial(&bg, "trial_1");
    // Side (a side) with right: stays Side
    let g = lgg::generalise(&bg, &t16, &t1);
    assert!(clause::variant(&bg, &g, &t16), "{}", show(&bg, &g));
}

#[test]
fn different_ends_become_an_end_variable() {
    let (_, bg) = fixture();
    let g = lgg::generalise(&bg, &trial(&bg, "back_"), &trial(&bg, "front"));
    let want = trial(&bg, "back_front");
    assert!(clause::variant(&bg, &g, &want), "{}", show(&bg, &g));
    assert_eq!(var_named(&bg, &g, "in_tube_end").as_deref(), Some("End"));
}

#[test]
fn values_of_different_sorts_never_pair() {
    let (_, bg) = fixture();
    let g = lgg::generalise(&bg, &trial(&bg, "at_end"), &trial(&bg, "at_side"));
    let lits = clause::literals(&bg, &g.body);
    // touching(Handle, Box, back) and touching(Handle, Box, left) are left
    // out; num_attachment(Handle, 1) and (Handle, 2) give an integer variable
    assert_eq!(lits.len(), 1, "{}", show(&bg, &g));
    let text = show(&bg, &g);
    assert!(text.contains("num_attachment(Handle, Integer)"), "{text}");
}

// ------------------------------------------------------------ tube_pull states

/// The four places of the cube, with their centres, from the domain's
/// `place_centre` facts.
fn places(d: &ir::Domain) -> Vec<(Symbol, [f64; 2])> {
    let pc = d.symbols.get("place_centre").expect("place_centre");
    let num = |t: &Term| match t {
        Term::Float(x) => *x,
        Term::Int(i) => *i as f64,
        _ => f64::NAN,
    };
    d.clauses
        .iter()
        .filter_map(|c| match &c.head {
            Term::Compound(f, a) if *f == pc && a.len() == 3 => match &a[0] {
                Term::Atom(p) => Some((*p, [num(&a[1]), num(&a[2])])),
                _ => None,
            },
            _ => None,
        })
        .collect()
}

fn sym(d: &ir::Domain, n: &str) -> Symbol {
    d.symbols
        .get(n)
        .unwrap_or_else(|| panic!("{n} is a symbol"))
}

/// The teacher's state moved so that the cube is at `place`, with the tool
/// placed as the teacher placed it: the narrow right hook (hook_n3) for the
/// right places, its mirror (the narrow left hook hook_n4) for the left.
/// Returns the tool's handle and the state's extents of the cube, the
/// handle and the hook.
fn placed(d: &ir::Domain, place: (Symbol, [f64; 2])) -> (Symbol, Vec<(Symbol, Extent)>) {
    let teacher = &d.demos[0].state;
    let left = d.symbols.name(place.0).starts_with("left");
    let cube = sym(d, "cube");
    let ext = |n: &str| {
        teacher
            .extents
            .iter()
            .find(|(o, _)| *o == sym(d, n))
            .map(|(_, e)| *e)
            .expect("in the teacher's state")
    };
    let (c, h, k) = (ext("cube"), ext("hook_n3_handle"), ext("hook_n3_hook"));
    let flip = |e: Extent| {
        if left {
            Extent {
                xmin: -e.xmax,
                xmax: -e.xmin,
                ..e
            }
        } else {
            e
        }
    };
    let (c, h, k) = (flip(c), flip(h), flip(k));
    let (cx, cy) = ((c.xmin + c.xmax) / 2.0, (c.ymin + c.ymax) / 2.0);
    let (dx, dy) = (place.1[0] - cx, place.1[1] - cy);
    let mv = |e: Extent| Extent {
        xmin: e.xmin + dx,
        xmax: e.xmax + dx,
        ymin: e.ymin + dy,
        ymax: e.ymax + dy,
    };
    let tool = if left { "hook_n4" } else { "hook_n3" };
    let handle = sym(d, &format!("{tool}_handle"));
    let hook = sym(d, &format!("{tool}_hook"));
    (handle, vec![(cube, mv(c)), (handle, mv(h)), (hook, mv(k))])
}

/// The state with the bench and the tube of the teacher's, the cube at
/// `cube_at` and the tool placed for `tool_for`: a positive example when
/// the two are the same place, a negative one otherwise.
fn example(d: &ir::Domain, cube_at: usize, tool_for: usize, label: Label) -> ir::Example {
    let ps = places(d);
    let teacher = &d.demos[0].state;
    let cube = sym(d, "cube");
    let (_, cube_ext) = placed(d, ps[cube_at]);
    let (handle, tool_ext) = placed(d, ps[tool_for]);
    let mut extents: Vec<(Symbol, Extent)> = teacher
        .extents
        .iter()
        .filter(|(o, _)| [sym(d, "bench"), sym(d, "tube")].contains(o))
        .copied()
        .collect();
    extents.extend(cube_ext.into_iter().filter(|(o, _)| *o == cube));
    extents.extend(tool_ext.into_iter().filter(|(o, _)| *o != cube));
    ir::Example {
        label,
        trial: 0,
        medium: Medium::Sim,
        atom: Term::Compound(
            sym(d, "tool_pose"),
            vec![Term::Atom(handle), Term::Atom(cube)],
        ),
        state: State {
            name: teacher.name,
            extents,
        },
        place: Some(ps[cube_at].0),
        tools: vec![],
        success: None,
        unexplained: None,
    }
}

fn index_of(d: &ir::Domain, place: &str) -> usize {
    places(d)
        .iter()
        .position(|(p, _)| d.symbols.name(*p) == place)
        .expect("a place")
}

#[test]
fn the_four_places_generalise_side_and_end() {
    let (d, mut bg) = tube_pull();
    let mut h = ebl::initial_for_task(&mut bg, &d.learning[0]).expect("initial");
    for p in ["left_back", "right_front", "left_front"] {
        let i = index_of(&d, p);
        let ex = example(&d, i, i, Label::Positive);
        let new = !bg.covers(&h.hs, &ex.atom, &ex.state).expect("engine");
        // left_front is covered once both Side and End are variables
        assert_eq!(new, p != "left_front", "{p}");
        let bottom = ebl::saturate(&mut bg, &ex.atom, &ex.state).expect("saturate");
        h.hs = lgg::generalise(&bg, &h.hs, &bottom);
        assert!(bg.covers(&h.hs, &ex.atom, &ex.state).expect("engine"));
    }
    let text = show(&bg, &h.hs);
    for lit in [
        "in_tube_side(Cube, Tube, Side)",
        "in_tube_side(Hook, Tube, Side)",
        "touching(Handle, Cube, Side)",
        "in_tube_end(Cube, Tube, End)",
        "in_tube_end(Hook, Tube, End)",
        "touching(Hook, Cube, back)",
        "attached_end(Handle, Hook, back)",
    ] {
        assert!(text.contains(lit), "{lit} missing from {text}");
    }
    assert_eq!(clause::literals(&bg, &h.hs.body).len(), 14, "{text}");
}

#[test]
fn a_moved_cube_is_ruled_out_by_one_literal() {
    let (d, mut bg) = tube_pull();
    let h = ebl::initial_for_task(&mut bg, &d.learning[0]).expect("initial");
    // trial 2 of the paper: the cube moved to the left-back, the tool as the
    // teacher placed it
    let neg = example(
        &d,
        index_of(&d, "left_back"),
        index_of(&d, "right_back"),
        Label::Negative,
    );
    assert!(bg.covers(&h.hg, &neg.atom, &neg.state).expect("engine"));
    let r = reduce::specialise(&mut bg, &h.hg, &h.hs, &neg).expect("engine");
    assert!(r.excluded);
    assert_eq!(r.added.len(), 1, "{}", show(&bg, &r.clause));
    assert!(
        show(&bg, &r.clause).ends_with(":- in_tube_side(Cube, Tube, right)"),
        "the first of hs's one-literal exclusions: {}",
        show(&bg, &r.clause)
    );
    assert!(!bg.covers(&r.clause, &neg.atom, &neg.state).expect("engine"));
    let teacher = &h.examples[0];
    assert!(
        bg.covers(&r.clause, &teacher.atom, &teacher.state)
            .expect("engine")
    );
}

#[test]
fn a_negative_that_hs_covers_is_not_excluded() {
    let (d, mut bg) = tube_pull();
    let h = ebl::initial_for_task(&mut bg, &d.learning[0]).expect("initial");
    let mut neg = h.examples[0].clone();
    neg.label = Label::Negative;
    let r = reduce::specialise(&mut bg, &h.hg, &h.hs, &neg).expect("engine");
    assert!(!r.excluded);
    assert!(r.added.is_empty());
    assert_eq!(r.clause, h.hg);
}

#[test]
fn the_tool_most_like_the_teachers_is_chosen() {
    let (d, mut bg) = tube_pull();
    let h = ebl::initial_for_task(&mut bg, &d.learning[0]).expect("initial");
    let t = |n: &str| sym(&d, n);
    let s =
        |bg: &mut Background, n: &str| select::score(bg, &h.hs, &h.hg, t(n), None).expect("engine");
    let n3 = s(&mut bg, "hook_n3");
    assert!(n3.qualifies);
    assert_eq!((n3.secondary, n3.secondary_of), (6, 6));
    // a wide right hook is not narrower; a narrow left hook is on the wrong side
    assert_eq!(s(&mut bg, "hook_w3").secondary, 5);
    assert_eq!(s(&mut bg, "hook_n4").secondary, 5);
    assert_eq!(s(&mut bg, "hook_w2").secondary, 4);
    let pool = [t("hook_w2"), t("hook_w3"), t("hook_n4"), t("hook_n3")];
    let best = select::best_tool(&mut bg, &h.hs, &h.hg, &pool).expect("engine");
    assert_eq!(best, Some(t("hook_n3")));
    // ties go to the first offered
    let tie = [t("hook_n4"), t("hook_w3")];
    let best = select::best_tool(&mut bg, &h.hs, &h.hg, &tie).expect("engine");
    assert_eq!(best, Some(t("hook_n4")));
    // an hg that asks for a left hook: only left hooks qualify
    let lits: Vec<Term> = clause::literals(&bg, &h.hs.body)
        .into_iter()
        .filter(|l| matches!(l, Term::Compound(f, _) if bg.domain().symbols.name(*f) == "attached_side"))
        .map(|l| match l {
            Term::Compound(f, mut a) => {
                a[2] = Term::Atom(t("left"));
                Term::Compound(f, a)
            }
            l => l,
        })
        .collect();
    assert_eq!(lits.len(), 1);
    let hg = clause::build(&bg, h.hs.head.clone(), &lits, &h.hs.var_names);
    let w3 = select::score(&mut bg, &h.hs, &hg, t("hook_w3"), None).expect("engine");
    assert!(!w3.qualifies);
    let pool = [t("hook_w3"), t("hook_n3"), t("hook_w2"), t("hook_n4")];
    let best = select::best_tool(&mut bg, &h.hs, &hg, &pool).expect("engine");
    assert_eq!(best, Some(t("hook_n4")));
    let none =
        select::best_tool(&mut bg, &h.hs, &hg, &[t("hook_w3"), t("hook_n3")]).expect("engine");
    assert_eq!(none, None);
}

// ------------------------------------------------------------ properties

/// One event of a run: a positive example at a place, or a negative one
/// with the cube at one place and the tool placed for another.
#[derive(Debug, Clone, Copy)]
enum Event {
    Positive(usize),
    Negative(usize, usize),
}

fn event() -> impl Strategy<Value = Event> {
    prop_oneof![
        (0..4usize).prop_map(Event::Positive),
        (0..4usize, 1..4usize).prop_map(|(p, k)| Event::Negative(p, (p + k) % 4)),
    ]
}

fn check(ok: bool, what: String) -> Result<(), TestCaseError> {
    if ok {
        Ok(())
    } else {
        Err(TestCaseError::fail(what))
    }
}

#[test]
fn the_version_space_stays_consistent_whatever_the_order() {
    let (d, mut bg) = tube_pull();
    let initial = ebl::initial_for_task(&mut bg, &d.learning[0]).expect("initial");
    let cell = std::cell::RefCell::new(bg);
    // (positives generalised, negatives excluded, literals added to hg)
    let seen = std::cell::Cell::new((0usize, 0usize, 0usize));
    let mut runner = TestRunner::new(Config {
        cases: 64,
        failure_persistence: None,
        ..Config::default()
    });
    let strategy = proptest::collection::vec(event(), 1..7);
    runner
        .run(&strategy, |events| {
            let mut guard = cell.borrow_mut();
            let bg: &mut Background = &mut guard;
            let e = |r: Result<bool, faber_learn::LearnError>| {
                r.map_err(|e| TestCaseError::fail(e.to_string()))
            };
            let (mut hs, mut hg) = (initial.hs.clone(), initial.hg.clone());
            let mut positives = vec![initial.examples[0].clone()];
            let mut negatives: Vec<ir::Example> = vec![];
            for ev in events {
                match ev {
                    Event::Positive(p) => {
                        let ex = example(&d, p, p, Label::Positive);
                        let bottom = ebl::saturate(bg, &ex.atom, &ex.state)
                            .map_err(|e| TestCaseError::fail(e.to_string()))?;
                        hs = lgg::generalise(bg, &hs, &bottom);
                        let (p, n, a) = seen.get();
                        seen.set((p + 1, n, a));
                        // hg follows hs up, then is specialised again against
                        // the negatives it covers once more
                        hg = lgg::generalise(bg, &hg, &hs);
                        positives.push(ex);
                        for n in &negatives {
                            if e(bg.covers(&hg, &n.atom, &n.state))? {
                                let r = reduce::specialise(bg, &hg, &hs, n)
                                    .map_err(|e| TestCaseError::fail(e.to_string()))?;
                                check(r.excluded, format!("{ev:?}: not re-excluded"))?;
                                hg = r.clause;
                            }
                        }
                    }
                    Event::Negative(p, q) => {
                        let n = example(&d, p, q, Label::Negative);
                        check(
                            !e(bg.covers(&hs, &n.atom, &n.state))?,
                            format!("hs covers the negative {ev:?}: {}", show(bg, &hs)),
                        )?;
                        let r = reduce::specialise(bg, &hg, &hs, &n)
                            .map_err(|e| TestCaseError::fail(e.to_string()))?;
                        check(r.excluded, format!("{ev:?} not excluded"))?;
                        check(
                            !e(bg.covers(&r.clause, &n.atom, &n.state))?,
                            format!("hg covers the negative {ev:?} it was reduced against"),
                        )?;
                        let (p, k, a) = seen.get();
                        seen.set((p, k + 1, a + r.added.len()));
                        hg = r.clause;
                        negatives.push(n);
                    }
                }
                for x in &positives {
                    check(
                        e(bg.covers(&hs, &x.atom, &x.state))?,
                        format!("hs misses a positive after {ev:?}: {}", show(bg, &hs)),
                    )?;
                }
                for n in &negatives {
                    check(
                        !e(bg.covers(&hg, &n.atom, &n.state))?,
                        format!("hg covers a negative after {ev:?}: {}", show(bg, &hg)),
                    )?;
                }
                for x in positives.iter().chain(&negatives) {
                    if e(bg.covers(&hs, &x.atom, &x.state))? {
                        check(
                            e(bg.covers(&hg, &x.atom, &x.state))?,
                            format!(
                                "hg is not more general than hs after {ev:?}:\nhg {}\nhs {}",
                                show(bg, &hg),
                                show(bg, &hs)
                            ),
                        )?;
                    }
                }
            }
            Ok(())
        })
        .unwrap_or_else(|e| panic!("{e}"));
    let (p, n, a) = seen.get();
    eprintln!("{p} positives generalised, {n} negatives excluded, {a} literals added");
    assert!(
        p >= 10 && n >= 10 && a >= 5,
        "{p} {n} {a}: the runs did little"
    );
}

#[test]
fn when_no_single_literal_excludes_golems_prefix_step_finds_a_set() {
    let d = faber_tests::compile_shipped("runtime/learn/tests/fixtures/golem.fab");
    let mut bg = Background::new(&d).expect("the engine loads the fixture");
    let hs = d.clauses.last().expect("goal's clause").clone();
    let hg = clause::build(&bg, hs.head.clone(), &[], &hs.var_names);
    let neg = ir::Example {
        label: Label::Negative,
        trial: 2,
        medium: Medium::Sim,
        atom: Term::Compound(sym(&d, "goal"), vec![Term::Atom(sym(&d, "h"))]),
        state: State {
            name: sym(&d, "h"),
            extents: vec![],
        },
        place: None,
        tools: vec![],
        success: None,
        unexplained: None,
    };
    assert!(!bg.covers(&hs, &neg.atom, &neg.state).expect("engine"));
    let r = reduce::specialise(&mut bg, &hg, &hs, &neg).expect("engine");
    assert!(r.excluded, "{}", show(&bg, &r.clause));
    assert_eq!(r.added.len(), 3, "{}", show(&bg, &r.clause));
    assert!(
        clause::variant(&bg, &r.clause, &hs),
        "{}",
        show(&bg, &r.clause)
    );
}
