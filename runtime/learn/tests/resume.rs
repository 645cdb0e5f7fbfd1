//! A checkpoint records the run's seed and policy, and a resume that asks
//! for another seed or policy is refused before any world is built: its
//! replayed trials would have been chosen and labelled otherwise.

use faber_learn::run::{
    Checkpoint, Experiments, Labels, LearnOptions, Places, Policy, RunError, Worlds, learn,
};
use faber_learn::scenario::Scenario;
use faber_world::Backend;

/// Worlds that must never be asked for: a refused resume builds none.
struct NoWorlds;

impl Worlds for NoWorlds {
    fn backend(&self, _: faber_ir::ir::Medium) -> Box<dyn Backend + Send> {
        panic!("a refused resume must not build a world")
    }
    fn name(&self, _: faber_ir::ir::Medium) -> String {
        "none".into()
    }
}

fn resume(checkpoint: &Checkpoint, seed: u64, policy: Policy) -> Result<(), String> {
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let options = LearnOptions {
        seed: Some(seed),
        resume: Some(checkpoint),
        policy,
        ..LearnOptions::default()
    };
    let scenario = Scenario::of_task(d, 0, None).expect("the task's scenario");
    match learn(scenario, &NoWorlds, &options, &mut |_| {}, &mut |_| {}) {
        Ok(_) => Ok(()),
        Err(RunError::Resume(m)) => Err(m),
        Err(e) => panic!("not a setup error: {e}"),
    }
}

fn checkpoint(seed: u64, policy: Policy) -> Checkpoint {
    Checkpoint {
        seed,
        policy,
        trials: vec![],
        provenance: None,
    }
}

#[test]
fn a_resume_with_another_policy_is_refused_naming_the_checkpoints() {
    let paper = Policy {
        experiments: Experiments::Paper,
        labels: Labels::Majority,
        places: Places::Random,
    };
    let e = resume(&checkpoint(0, paper), 0, Policy::default()).expect_err("refused");
    assert!(
        e.contains("made with experiments paper, labels majority, places random")
            && e.contains("not experiments carry, labels clear, places cover"),
        "{e}"
    );
}

#[test]
fn a_resume_with_another_seed_is_refused() {
    let e = resume(&checkpoint(3, Policy::default()), 4, Policy::default()).expect_err("refused");
    assert!(
        e.contains("seed 3, not 4") && e.contains("with seed 3"),
        "{e}"
    );
}

#[test]
fn the_policy_round_trips_and_an_older_checkpoint_reads_as_the_legacy_policy() {
    let c = checkpoint(
        5,
        Policy {
            experiments: Experiments::Paper,
            labels: Labels::Majority,
            places: Places::Cover,
        },
    );
    let text = serde_json::to_string(&c).expect("serialises");
    assert!(text.contains(r#""labels":"majority""#), "{text}");
    let back: Checkpoint = serde_json::from_str(&text).expect("reads back");
    assert_eq!(back, c);
    let old: Checkpoint = serde_json::from_str(r#"{"seed":5,"trials":[]}"#).expect("reads");
    assert_eq!(old.policy, Policy::legacy());
    assert_eq!(old.policy.places, Places::Random);
    // A policy recorded before `places` was: the cube's places were drawn.
    let older: Checkpoint =
        serde_json::from_str(r#"{"seed":5,"policy":{"carry":true,"labels":"clear"},"trials":[]}"#)
            .expect("reads");
    assert_eq!(older.policy, Policy::legacy());
    // A policy recorded before `fit` was: one guess a trial.
    let no_fit: Checkpoint = serde_json::from_str(
        r#"{"seed":5,"policy":{"carry":true,"labels":"clear","places":"cover"},"trials":[]}"#,
    )
    .expect("reads");
    assert_eq!(no_fit.policy, Policy::default());
}

#[test]
fn checkpoints_of_the_two_switches_read_as_the_named_experiments() {
    // Checkpoints before the policy was an enum recorded `carry` and `fit`.
    let read = |policy: &str| -> Policy {
        let text = format!(r#"{{"seed":5,"policy":{policy},"trials":[]}}"#);
        serde_json::from_str::<Checkpoint>(&text)
            .expect("reads")
            .policy
    };
    let two = |carry: bool, fit: bool| {
        read(&format!(
            r#"{{"carry":{carry},"fit":{fit},"labels":"clear","places":"cover"}}"#
        ))
        .experiments
    };
    assert_eq!(two(true, false), Experiments::Carry);
    assert_eq!(two(true, true), Experiments::Fit);
    assert_eq!(two(false, false), Experiments::Paper);
    // `fit` without `carry` (only in a hand-edited file) is the paper's.
    assert_eq!(two(false, true), Experiments::Paper);
    // Today's form names the experiments.
    let p = Policy {
        experiments: Experiments::Fit,
        ..Policy::default()
    };
    let text = serde_json::to_string(&p).expect("serialises");
    assert_eq!(
        text,
        r#"{"experiments":"fit","labels":"clear","places":"cover"}"#
    );
    assert_eq!(read(&text), p);
}
