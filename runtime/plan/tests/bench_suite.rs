//! The 46 benchmark problems: GBFS with h_FF solves all and every plan
//! validates; A* with LM-cut returns the optimal lengths of
//! `OPTIMAL_PLAN_LENGTHS.tsv` wherever it finishes within a CI-sized bound.

use faber_plan::{Algorithm, Heuristic, Limit, Limits, Options, Outcome, plan, texts, validate};
use std::time::Duration;

#[test]
fn gbfs_ff_solves_all_46_and_every_plan_validates() {
    let mut failures = Vec::new();
    for c in crate::common::cases() {
        let ir = crate::common::load(&c);
        let p = &ir.problems[0];
        let opts = Options {
            algorithm: Algorithm::Gbfs,
            heuristic: Heuristic::Ff,
            limits: Limits {
                time: Some(Duration::from_secs(120)),
                ..Limits::default()
            },
        };
        let r = plan(&ir, p, &opts).expect("grounds");
        let Outcome::Solved(steps) = &r.outcome else {
            failures.push(format!("{}/{}: {:?}", c.domain, c.problem, r.outcome));
            continue;
        };
        if let Err(f) = validate(&ir, p, steps) {
            failures.push(format!(
                "{}/{}: {}",
                c.domain,
                c.problem,
                f.message(&texts(&ir, steps, None))
            ));
        }
        if let Some(o) = c.optimal {
            assert!(
                steps.len() >= o,
                "{}/{}: shorter than optimal",
                c.domain,
                c.problem
            );
        }
    }
    assert!(failures.is_empty(), "{failures:#?}");
}

#[test]
fn astar_lmcut_finds_the_optimal_lengths_where_it_finishes() {
    let mut finished = 0;
    let mut wrong = Vec::new();
    for c in crate::common::cases() {
        let ir = crate::common::load(&c);
        let p = &ir.problems[0];
        let opts = Options {
            algorithm: Algorithm::Astar,
            heuristic: Heuristic::LmCut,
            limits: Limits {
                expansions: Some(400),
                ..Limits::default()
            },
        };
        let r = plan(&ir, p, &opts).expect("grounds");
        if let Outcome::Solved(steps) = &r.outcome {
            finished += 1;
            assert!(
                validate(&ir, p, steps).is_ok(),
                "{}/{}",
                c.domain,
                c.problem
            );
            if c.optimal != Some(steps.len()) {
                wrong.push(format!(
                    "{}/{}: {} vs {:?}",
                    c.domain,
                    c.problem,
                    steps.len(),
                    c.optimal
                ));
            }
        } else {
            assert_eq!(
                r.outcome,
                Outcome::Limit(Limit::Expansions(400)),
                "{}/{}",
                c.domain,
                c.problem
            );
        }
    }
    assert!(wrong.is_empty(), "{wrong:#?}");
    // With 400 expansions, 31 of the 46 finish (measured); the benchmark binary
    // runs the full optimal suite with a 60 s limit.
    assert!(finished >= 31, "only {finished} problems finished");
}
