//! A negative that no literal separates from the positives is said, not
//! passed over: seed 7's run on tube_pull (its checkpoint, written before
//! trials recorded this, replayed without physics) leaves the negatives of
//! trials 5 and 6 covered by hs and hg once trial 8 generalises hs
//! (`in_tube_end(Hook, Tube, back)` becomes `End`), and the learner
//! reports them on trial 8's record and marks them on their examples.

use faber_ir::ir::Label;
use faber_learn::run::{Checkpoint, LearnOptions, NotExcluded, Why, Worlds, learn};
use faber_learn::scenario::Scenario;
use faber_world::Backend;

/// Worlds that must never be asked for: every trial is replayed.
struct NoWorlds;

impl Worlds for NoWorlds {
    fn backend(&self, _: faber_ir::ir::Medium) -> Box<dyn Backend + Send> {
        panic!("a replayed run must not build a world")
    }
    fn name(&self, m: faber_ir::ir::Medium) -> String {
        format!("{m:?}").to_lowercase()
    }
}

#[test]
fn negatives_no_literal_separates_are_reported_and_marked() {
    let text = include_str!("fixtures/seed7.checkpoint.json");
    let checkpoint: Checkpoint = serde_json::from_str(text).expect("an older checkpoint reads");
    let d = faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab");
    let scenario = Scenario::of_task(d, 0, None).expect("the task's scenario");
    let options = LearnOptions {
        seed: Some(7),
        resume: Some(&checkpoint),
        ..LearnOptions::default()
    };
    let learned =
        learn(scenario, &NoWorlds, &options, &mut |_| {}, &mut |_| {}).expect("the replay runs");
    let said: Vec<(u32, Vec<NotExcluded>)> = learned
        .trials
        .iter()
        .filter(|t| !t.unexplained.is_empty())
        .map(|t| (t.trial, t.unexplained.clone()))
        .collect();
    let inseparable = |trial| NotExcluded {
        trial,
        why: Why::Inseparable,
    };
    assert_eq!(said, [(8, vec![inseparable(5), inseparable(6)])]);
    let reason = "no literal separates it from the positives (covered by hs and hg)";
    assert_eq!(Why::Inseparable.text(false), reason);
    let marked: Vec<(u32, Label, Option<&str>)> = learned
        .hypothesis
        .examples
        .iter()
        .filter(|e| e.unexplained.is_some() || e.label == Label::Negative)
        .map(|e| (e.trial, e.label, e.unexplained.as_deref()))
        .collect();
    assert_eq!(
        marked,
        [
            (3, Label::Negative, None),
            (5, Label::Negative, Some(reason)),
            (6, Label::Negative, Some(reason)),
            (7, Label::Negative, None),
        ],
        "only the negatives hg covers are marked"
    );
}
