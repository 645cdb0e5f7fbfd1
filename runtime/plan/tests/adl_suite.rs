//! IPC ADL domains (`bench/data/pddl-adl`, with their source in
//! `SOURCE.txt`): conditional and universal effects (`when`, `forall`),
//! quantified, disjunctive and implied preconditions, effect conditions
//! and goals. The reader keeps effects conditional and turns conditions
//! beyond a conjunction of literals into helper derived predicates; the
//! grounder splits each ground operator's remaining conditional effects
//! into STRIPS operators, one per way the conditions can go.
//!
//! Every problem is solved by GBFS with h_FF, every plan is accepted by
//! faber's validator (which replays conditional effects by their meaning,
//! sharing no code with grounding), and by `pyval` (the Python registry's
//! `pddl-pyvalidator`, an independent ADL validator) when it is installed;
//! without it the check says so and passes. A plan cut short, or with a
//! step that only a conditional effect's failure would permit, is refused.
//! A second replay, `validate::adl::validate_written`, reads the domain as
//! written (ADL conditions whole, no helper predicates) and must agree
//! with the first on every plan and on every plan with a step dropped.

use faber_compiler::ir;
use faber_compiler::pddl;
use faber_compiler::span::SourceMap;
use faber_plan::{Options, Outcome, Step, plan, texts, validate};
use std::path::{Path, PathBuf};
use std::process::Command;

fn dir() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../../bench/data/pddl-adl")
}

fn load(domain: &str, problem: &str) -> (ir::Domain, pddl::PddlNames) {
    let (dp, pp) = (
        dir().join(domain).join("domain.pddl"),
        dir().join(domain).join(format!("{problem}.pddl")),
    );
    let dt = std::fs::read_to_string(&dp).unwrap_or_else(|e| panic!("{}: {e}", dp.display()));
    let pt = std::fs::read_to_string(&pp).unwrap_or_else(|e| panic!("{}: {e}", pp.display()));
    let mut map = SourceMap::new();
    let df = map.add(dp.display().to_string(), dt.clone());
    let pf = map.add(pp.display().to_string(), pt.clone());
    match pddl::read_ir(df, &dt, pf, &pt).into_result() {
        Ok((r, _)) => r,
        Err(e) => panic!("{domain}/{problem}: {e:#?}"),
    }
}

/// Every problem: (domain folder, problem, plan length found by GBFS
/// h_FF). Fast Downward's blind A* (optimal) gives 6 for simpleadl p01,
/// 9, 11 and 17 for fulladl p01–p03, 19 for assembly p01 and 3 for
/// schedule p01: GBFS finds optimal plans on these.
const CASES: &[(&str, &str, usize)] = &[
    ("miconic-simpleadl", "p01", 6),
    ("miconic-simpleadl", "p02", 9),
    ("miconic-simpleadl", "p03", 14),
    ("miconic-fulladl", "p01", 9),
    ("miconic-fulladl", "p02", 11),
    ("miconic-fulladl", "p03", 17),
    ("assembly", "p01", 19),
    ("assembly", "p02", 10),
    ("schedule", "p01", 3),
    ("schedule", "p02", 4),
];

fn solve(domain: &str, problem: &str) -> (ir::Domain, pddl::PddlNames, Vec<Step>) {
    let (d, names) = load(domain, problem);
    let p = &d.problems[0];
    let r = plan(&d, p, &Options::default()).expect("grounds");
    let Outcome::Solved(steps) = r.outcome else {
        panic!("{domain}/{problem}: {:?}", r.outcome);
    };
    (d, names, steps)
}

/// `pyval DOMAIN PROBLEM PLAN`: `None` when pyval is not installed, else
/// whether it accepts the plan, with its output.
fn pyval(domain: &Path, problem: &Path, plan: &str) -> Option<(bool, String)> {
    // One file per call: tests run in parallel in one process.
    static CALLS: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);
    let k = CALLS.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
    let file = std::env::temp_dir().join(format!(
        "faber-adl-{}-{k}-{}.plan",
        std::process::id(),
        problem.display().to_string().replace(['/', '\\', '.'], "_")
    ));
    std::fs::write(&file, plan).expect("writes the plan");
    let out = Command::new("pyval")
        .arg(domain)
        .arg(problem)
        .arg(&file)
        .output();
    let _ = std::fs::remove_file(&file);
    let out = out.ok()?;
    let text = format!(
        "{}{}",
        String::from_utf8_lossy(&out.stdout),
        String::from_utf8_lossy(&out.stderr)
    );
    Some((out.status.success(), text))
}

#[test]
fn every_adl_problem_is_solved_and_both_validators_accept_the_plan() {
    let mut checked_by_pyval = 0;
    for &(domain, problem, length) in CASES {
        let (d, names, steps) = solve(domain, problem);
        let p = &d.problems[0];
        assert_eq!(steps.len(), length, "{domain}/{problem}");
        if let Err(f) = validate(&d, p, &steps) {
            panic!(
                "{domain}/{problem}: {}",
                f.message(&texts(&d, &steps, None))
            );
        }
        let text: String = texts(&d, &steps, Some(&names))
            .iter()
            .map(|s| format!("{s}\n"))
            .collect();
        let (dp, pp) = (
            dir().join(domain).join("domain.pddl"),
            dir().join(domain).join(format!("{problem}.pddl")),
        );
        match pyval(&dp, &pp, &text) {
            Some((true, _)) => checked_by_pyval += 1,
            Some((false, out)) => panic!("{domain}/{problem}: pyval rejects\n{text}\n{out}"),
            None => {}
        }
    }
    if checked_by_pyval == 0 {
        eprintln!(
            "pyval is not installed (pip install pddl-pyvalidator): \
             the ADL plans were checked by faber's validator only"
        );
    } else {
        assert_eq!(checked_by_pyval, CASES.len());
    }
}

#[test]
fn a_plan_cut_short_is_refused_at_the_goal() {
    for &(domain, problem, _) in CASES {
        let (d, _, steps) = solve(domain, problem);
        let cut = &steps[..steps.len() - 1];
        let f = validate(&d, &d.problems[0], cut).expect_err("the goal needs the last step");
        assert!(
            matches!(f, faber_plan::Failure::GoalNotReached { .. }),
            "{domain}/{problem}: {f:?}"
        );
    }
}

#[test]
fn pyval_rejects_a_plan_cut_short_so_its_acceptance_means_something() {
    let (domain, problem) = ("miconic-simpleadl", "p01");
    let (d, names, steps) = solve(domain, problem);
    let text: String = texts(&d, &steps[..steps.len() - 1], Some(&names))
        .iter()
        .map(|s| format!("{s}\n"))
        .collect();
    let (dp, pp) = (
        dir().join(domain).join("domain.pddl"),
        dir().join(domain).join(format!("{problem}.pddl")),
    );
    match pyval(&dp, &pp, &text) {
        Some((accepted, out)) => assert!(!accepted, "pyval accepts a short plan:\n{out}"),
        None => eprintln!("pyval is not installed (pip install pddl-pyvalidator): skipped"),
    }
}

#[test]
fn a_star_lm_cut_finds_the_optimal_lengths_fast_downward_finds() {
    for (domain, problem, optimal) in [
        ("miconic-simpleadl", "p01", 6),
        ("miconic-fulladl", "p01", 9),
        ("miconic-fulladl", "p02", 11),
        ("schedule", "p01", 3),
    ] {
        let (d, _) = load(domain, problem);
        let p = &d.problems[0];
        let opts = Options {
            algorithm: faber_plan::Algorithm::Astar,
            heuristic: faber_plan::Heuristic::LmCut,
            ..Options::default()
        };
        let r = plan(&d, p, &opts).expect("grounds");
        let steps = r.outcome.plan().expect("solved").to_vec();
        assert_eq!(steps.len(), optimal, "{domain}/{problem}");
        validate(&d, p, &steps).expect("valid");
    }
}

/// A briefcase of `n` items moved between two rooms: every item in the
/// case moves with it (a `forall` of `when`s over every item, each with a
/// condition of its own), and the goal puts them all in the second room.
fn briefcase(n: usize) -> (String, String) {
    let domain = "(define (domain briefcase) (:requirements :adl)
  (:types room item)
  (:predicates (at ?x - item ?r - room) (here ?r - room) (in ?x - item))
  (:action move :parameters (?from ?to - room)
    :precondition (and (here ?from) (not (= ?from ?to)))
    :effect (and (here ?to) (not (here ?from))
      (forall (?x - item) (when (in ?x) (and (at ?x ?to) (not (at ?x ?from)))))))
  (:action put-in :parameters (?x - item ?r - room)
    :precondition (and (at ?x ?r) (here ?r) (not (in ?x)))
    :effect (in ?x))
  (:action take-out :parameters (?x - item)
    :precondition (in ?x)
    :effect (not (in ?x))))"
        .to_string();
    let items: Vec<String> = (0..n).map(|i| format!("i{i}")).collect();
    let init: String = items.iter().map(|i| format!("(at {i} r1) ")).collect();
    let goal: String = items.iter().map(|i| format!("(at {i} r2) ")).collect();
    let problem = format!(
        "(define (problem b{n}) (:domain briefcase) (:objects r1 r2 - room {} - item)
  (:init (here r1) {init}) (:goal (and {goal})))",
        items.join(" ")
    );
    (domain, problem)
}

fn read(dt: &str, pt: &str) -> ir::Domain {
    let mut map = SourceMap::new();
    let df = map.add("d.pddl", dt.to_string());
    let pf = map.add("p.pddl", pt.to_string());
    match pddl::read_ir(df, dt, pf, pt).into_result() {
        Ok(((d, _), _)) => d,
        Err(e) => panic!("{e:#?}"),
    }
}

#[test]
fn few_conditional_effects_become_strips_operators_and_many_stay_conditional() {
    // 3 items: a move has 3 one-literal effects, 2^3 = 8 STRIPS variants.
    // 10 items: 2^10 = 1024 variants is past the limit, so each move keeps
    // its 10 effects. Both are solved with plans both validators accept.
    for (n, variants, conditional) in [(3, 8, 0), (10, 0, 2)] {
        let (dt, pt) = briefcase(n);
        let d = read(&dt, &pt);
        let p = &d.problems[0];
        let task = faber_plan::ground(&d, p).expect("grounds");
        let moves: Vec<&faber_plan::task::Operator> =
            task.ops.iter().filter(|o| o.schema == 0).collect();
        let with_effects = moves.iter().filter(|o| !o.effects.is_empty()).count();
        assert_eq!(with_effects, conditional, "{n} items");
        if conditional == 0 {
            // Two moves (r1 → r2, r2 → r1), each split into its variants.
            assert_eq!(moves.len(), 2 * variants, "{n} items");
        } else {
            assert!(moves.iter().all(|o| o.effects.len() == n), "{n} items");
        }
        let r = plan(&d, p, &Options::default()).expect("grounds");
        let steps = r.outcome.plan().expect("solved").to_vec();
        // Each item in, one move, each item out (out is not needed).
        assert_eq!(steps.len(), n + 1, "{n} items");
        validate(&d, p, &steps).expect("valid");
    }
}

#[test]
fn the_validator_applies_a_conditional_effect_only_where_its_condition_held() {
    // Item i1 is not in the case: it stays in r1, so the goal fails.
    let (dt, pt) = briefcase(2);
    let d = read(&dt, &pt);
    let p = &d.problems[0];
    let r = plan(&d, p, &Options::default()).expect("grounds");
    let steps = r.outcome.plan().expect("solved").to_vec();
    let names = texts(&d, &steps, None);
    let skip = names
        .iter()
        .position(|t| t == "(put_in i1 r1)")
        .expect("i1 is put in");
    let mut wrong = steps.clone();
    wrong.remove(skip);
    let f = validate(&d, p, &wrong).expect_err("i1 is left behind");
    assert!(
        f.message(&texts(&d, &wrong, None)).contains("at(i1, r2)"),
        "{f:?}"
    );
}

/// The domain and problem as the reader writes them, for
/// [`faber_plan::validate::adl::validate_written`].
fn written(dt: &str, pt: &str) -> (pddl::model::Domain, pddl::model::Problem) {
    let (d, _) = pddl::read::read_domain(faber_compiler::span::FileId(0), dt)
        .into_result()
        .expect("domain reads");
    let (p, _) = pddl::read::read_problem(faber_compiler::span::FileId(1), pt, &d)
        .into_result()
        .expect("problem reads");
    (d, p)
}

fn as_written(texts: &[String]) -> Vec<pddl::plan::Step> {
    let text: String = texts.iter().map(|s| format!("{s}\n")).collect();
    let (steps, _) = pddl::plan::read_plan(faber_compiler::span::FileId(2), &text)
        .into_result()
        .expect("plan reads");
    steps
}

#[test]
fn the_written_adl_validator_accepts_every_plan_and_refuses_short_ones() {
    // Independent of the normalisation into helper predicates: the
    // conditions are evaluated as the PDDL file wrote them.
    let mut cases: Vec<(PathBuf, PathBuf)> = CASES
        .iter()
        .map(|(d, p, _)| {
            (
                dir().join(d).join("domain.pddl"),
                dir().join(d).join(format!("{p}.pddl")),
            )
        })
        .collect();
    let phil = dir().join("../pddl-derived/philosophers");
    cases.push((phil.join("domain.pddl"), phil.join("p01-phil2.pddl")));
    cases.push((phil.join("domain.pddl"), phil.join("p02-phil3.pddl")));
    for (dp, pp) in cases {
        let (dt, pt) = (
            std::fs::read_to_string(&dp).expect("reads"),
            std::fs::read_to_string(&pp).expect("reads"),
        );
        let d = read(&dt, &pt);
        let names = {
            let mut map = SourceMap::new();
            let df = map.add("d", dt.clone());
            let pf = map.add("p", pt.clone());
            pddl::read_ir(df, &dt, pf, &pt)
                .into_result()
                .expect("reads")
                .0
                .1
        };
        let r = plan(&d, &d.problems[0], &Options::default()).expect("grounds");
        let steps = r.outcome.plan().expect("solved").to_vec();
        let (md, mp) = written(&dt, &pt);
        let full = as_written(&texts(&d, &steps, Some(&names)));
        if let Err(f) = faber_plan::validate::adl::validate_written(&md, &mp, &full) {
            panic!("{}: {}", pp.display(), f.message(&texts(&d, &steps, None)));
        }
        let short = &full[..full.len() - 1];
        let f = faber_plan::validate::adl::validate_written(&md, &mp, short)
            .expect_err("the last step is needed");
        assert!(
            matches!(f, faber_plan::Failure::GoalNotReached { .. }),
            "{}: {f:?}",
            pp.display()
        );
    }
}

#[test]
fn the_written_and_the_lowered_validators_agree_on_every_plan_with_a_step_dropped() {
    // A differential test of the two replays (ADL as written against the
    // normalised IR): dropping any one step of a found plan gives the
    // same verdict from both, and most such plans are invalid.
    let mut invalid = 0;
    let mut total = 0;
    for &(domain, problem, _) in CASES.iter().filter(|c| c.0 != "assembly") {
        let (dp, pp) = (
            dir().join(domain).join("domain.pddl"),
            dir().join(domain).join(format!("{problem}.pddl")),
        );
        let (dt, pt) = (
            std::fs::read_to_string(&dp).expect("reads"),
            std::fs::read_to_string(&pp).expect("reads"),
        );
        let (d, names, steps) = solve(domain, problem);
        let (md, mp) = written(&dt, &pt);
        let all = texts(&d, &steps, Some(&names));
        for i in 0..all.len() {
            let mut cut = all.clone();
            cut.remove(i);
            let plan = as_written(&cut);
            let a = faber_plan::validate::adl::validate_written(&md, &mp, &plan);
            let b = faber_plan::resolve(&d, &d.problems[0], &plan)
                .and_then(|s| validate(&d, &d.problems[0], &s));
            assert_eq!(
                a.is_ok(),
                b.is_ok(),
                "{domain}/{problem} without step {}: {a:?} / {b:?}",
                i + 1
            );
            total += 1;
            invalid += usize::from(a.is_err());
        }
    }
    assert!(total >= 60 && invalid * 2 > total, "{invalid} of {total}");
}

#[test]
fn conditional_effects_are_exported_as_pddl_that_reads_back_to_the_same_plans() {
    let (dt, pt) = briefcase(3);
    let d = read(&dt, &pt);
    let p = &d.problems[0];
    let dt2 = pddl::write::write_domain(&d).expect("exports");
    let pt2 = pddl::write::write_problem(&d, p).expect("exports");
    assert!(
        dt2.contains(":conditional-effects") && dt2.contains("(when"),
        "{dt2}"
    );
    let d2 = read(&dt2, &pt2);
    assert_eq!(d2.cond_effects.len(), d.cond_effects.len());
    let a = plan(&d, p, &Options::default()).expect("grounds");
    let b = plan(&d2, &d2.problems[0], &Options::default()).expect("grounds");
    let (a, b) = (
        a.outcome.plan().expect("solved"),
        b.outcome.plan().expect("solved"),
    );
    assert_eq!(texts(&d, a, None), texts(&d2, b, None));
    validate(&d2, &d2.problems[0], b).expect("valid");
}

#[test]
fn a_false_adl_condition_names_the_literal_that_decides_it_and_the_binding() {
    // assembly p01 with its first two steps swapped: `assemble` needs
    // every resource its whole requires committed to it, and the pliers
    // are not yet. The precondition is shown as written with the step's
    // objects; the literal inside the `forall` that fails is pointed at in
    // the domain file, with the binding that falsifies it.
    let (dp, pp) = (
        dir().join("assembly").join("domain.pddl"),
        dir().join("assembly").join("p01.pddl"),
    );
    let (dt, pt) = (
        std::fs::read_to_string(&dp).expect("reads"),
        std::fs::read_to_string(&pp).expect("reads"),
    );
    let (d, names, steps) = solve("assembly", "p01");
    let mut all = texts(&d, &steps, Some(&names));
    assert_eq!(
        all[..2],
        ["(commit pliers wire)", "(assemble contraption wire)"]
    );
    all.swap(0, 1);
    let (md, mp) = written(&dt, &pt);
    let f = faber_plan::validate::adl::validate_written(&md, &mp, &as_written(&all))
        .expect_err("the pliers are not committed");
    let faber_plan::Failure::NotApplicable {
        step: 0,
        precondition,
        why: Some(why),
    } = &f
    else {
        panic!("{f:?}");
    };
    assert_eq!(
        precondition,
        "(forall (?res - resource) (imply (requires wire ?res) (committed ?res wire)))"
    );
    assert_eq!(
        why.text,
        "`(committed pliers wire)` does not hold, with `?res` = `pliers`"
    );
    assert_eq!(&dt[why.at.range()], "(committed ?res ?whole)");
    // The diagnostic points at the step and labels the literal.
    let plan_span =
        |i: usize| faber_compiler::span::Span::new(faber_compiler::span::FileId(2), i, i + 1);
    let diag = f.diagnostic(&all, &[plan_span(0), plan_span(1)], plan_span(0));
    assert_eq!(diag.code, "E0809");
    assert!(
        diag.labels
            .iter()
            .any(|l| l.span == why.at && l.message == why.text),
        "{diag:?}"
    );

    // miconic-fulladl p01 without its last step: the universal goal is
    // false for the passenger left unserved.
    let (dp, pp) = (
        dir().join("miconic-fulladl").join("domain.pddl"),
        dir().join("miconic-fulladl").join("p01.pddl"),
    );
    let (dt, pt) = (
        std::fs::read_to_string(&dp).expect("reads"),
        std::fs::read_to_string(&pp).expect("reads"),
    );
    let (d, names, steps) = solve("miconic-fulladl", "p01");
    let all = texts(&d, &steps, Some(&names));
    let (md, mp) = written(&dt, &pt);
    let f =
        faber_plan::validate::adl::validate_written(&md, &mp, &as_written(&all[..all.len() - 1]))
            .expect_err("a passenger is left");
    let faber_plan::Failure::GoalNotReached {
        goal,
        why: Some(why),
    } = &f
    else {
        panic!("{f:?}");
    };
    assert_eq!(goal, "(forall (?p - passenger) (served ?p))");
    assert!(
        why.text.starts_with("`(served p") && why.text.contains("does not hold, with `?p` = `p"),
        "{}",
        why.text
    );
    assert_eq!(&pt[why.at.range()], "(served ?p)");
}
