//! The learning loop a trial at a time, over a SCRIPTED WORLD: a test
//! double of `faber_world::Backend` with no physics, defined below. It
//! observes the scene's boxes where the domain's geometry puts them
//! (`Domain::solids`), performs every behaviour as completed, and, when it
//! performs the behaviour that achieves the problem's goal, moves the
//! scenario's target out of its container exactly when its script says so.
//! No object or behaviour is named here: they come from the domain and its
//! scenario. The planner, the solver and the learner run for real; only the
//! world is scripted, so these tests pin labels, the run of successes, the
//! cube's moves and the checkpoints in milliseconds.

use faber_ir::ir::{Domain, Extent, Label, Medium, Scene, Shape, State, Symbol};
use faber_learn::run::{
    Checkpoint, Labels, LearnOptions, Learned, Learner, Policy, Stop, TrialRecord, Worlds, learn,
};
use faber_learn::scenario::Scenario;
use faber_world::{Arg, Backend, Call, CallOutcome, WorldError};
use std::sync::Arc;
use std::sync::atomic::{AtomicU32, Ordering};

/// Whether a pull gets the target out: from the tool held, the target's
/// place (its centre x, y) and the pull's number over the whole run.
type Script = dyn Fn(&str, (f64, f64), u32) -> bool + Send + Sync;

/// The scripted worlds: every backend shares the scenario, the script and
/// the count of pulls.
struct Scripted {
    scenario: Arc<Scenario>,
    /// The behaviour that achieves the problem's goal (the pull).
    achieves: Symbol,
    script: Arc<Script>,
    pulls: Arc<AtomicU32>,
}

/// One scripted backend.
struct ScriptedBackend {
    scenario: Arc<Scenario>,
    achieves: Symbol,
    script: Arc<Script>,
    pulls: Arc<AtomicU32>,
    state: Option<State>,
    target: (f64, f64),
    tool: Option<Symbol>,
}

/// The behaviour that achieves the goal of `d`'s first problem: the last
/// behaviour of the action that adds the goal's first atom.
fn achieving_behaviour(d: &Domain) -> Symbol {
    let goal = d.problems[0].goal[0].atom.key().expect("a goal atom").0;
    let action = d
        .actions
        .iter()
        .find(|a| {
            a.add
                .iter()
                .any(|e| e.key().is_some_and(|(f, _)| f == goal))
        })
        .expect("an action achieves the goal");
    action
        .does
        .last()
        .expect("the action does something")
        .behaviour
}

/// What a camera would see of `scene`: each box and tube as the extent of
/// its solids, each tool part as its own (named as the compiler names
/// parts).
fn boxes(d: &Domain, scene: &Scene) -> Vec<(Symbol, Extent)> {
    let solids = d.solids(scene);
    let extent = |corners: &[[f64; 2]]| Extent {
        xmin: corners.iter().map(|c| c[0]).fold(f64::INFINITY, f64::min),
        ymin: corners.iter().map(|c| c[1]).fold(f64::INFINITY, f64::min),
        xmax: corners
            .iter()
            .map(|c| c[0])
            .fold(f64::NEG_INFINITY, f64::max),
        ymax: corners
            .iter()
            .map(|c| c[1])
            .fold(f64::NEG_INFINITY, f64::max),
    };
    let mut out = vec![];
    for (i, p) in scene.placements.iter().enumerate() {
        let of: Vec<&faber_ir::ir::Solid> = solids.iter().filter(|s| s.placement == i).collect();
        if p.shape == Shape::Tool {
            let Some(tool) = d.tools.iter().find(|t| t.name == p.object) else {
                continue;
            };
            for (part, s) in tool.parts.iter().zip(&of) {
                out.push((part.object, extent(&s.corners())));
            }
        } else {
            let corners: Vec<[f64; 2]> = of.iter().flat_map(|s| s.corners()).collect();
            if !corners.is_empty() {
                out.push((p.object, extent(&corners)));
            }
        }
    }
    out
}

impl Backend for ScriptedBackend {
    fn reset(&mut self, scene: &Scene, _seed: u64) -> Result<(), WorldError> {
        let target = self.scenario.target().expect("a target");
        self.target = scene
            .placements
            .iter()
            .find(|p| p.object == target)
            .map_or((0.0, 0.0), |p| (p.position[0], p.position[1]));
        self.state = Some(State {
            name: scene.name,
            extents: boxes(self.scenario.domain(), scene),
        });
        Ok(())
    }
    fn observe(&mut self) -> Result<State, WorldError> {
        self.state.clone().ok_or(WorldError::NotReset)
    }
    fn perform(&mut self, call: &Call) -> Result<CallOutcome, WorldError> {
        let d = self.scenario.domain();
        let held = call.args.iter().find_map(|a| match a {
            Arg::Object(o) if d.tools.iter().any(|t| t.name == *o) => Some(*o),
            _ => None,
        });
        self.tool = self.tool.or(held);
        if call.behaviour == self.achieves {
            let n = self.pulls.fetch_add(1, Ordering::SeqCst);
            let tool = self.tool.map(|t| d.name(t)).unwrap_or_default();
            let (target, container) = (self.scenario.target(), self.scenario.container());
            if (self.script)(tool, self.target, n)
                && let Some(state) = &mut self.state
                && let Some(c) = state.extents.iter().find(|(o, _)| Some(*o) == container)
            {
                let below = c.1.ymin;
                if let Some((_, e)) = state.extents.iter_mut().find(|(o, _)| Some(*o) == target) {
                    // Out of the container's front end, toward the robot.
                    let shift = e.ymax - below + 0.01;
                    e.ymin -= shift;
                    e.ymax -= shift;
                }
            }
        }
        Ok(CallOutcome::Completed)
    }
    fn behaviours(&self) -> Vec<String> {
        let d = self.scenario.domain();
        d.behaviours
            .iter()
            .map(|b| d.name(b.name).to_string())
            .collect()
    }
}

impl Worlds for Scripted {
    fn backend(&self, _: Medium) -> Box<dyn Backend + Send> {
        Box::new(ScriptedBackend {
            scenario: self.scenario.clone(),
            achieves: self.achieves,
            script: self.script.clone(),
            pulls: self.pulls.clone(),
            state: None,
            target: (0.0, 0.0),
            tool: None,
        })
    }
    fn name(&self, medium: Medium) -> String {
        match medium {
            Medium::Sim => "scripted".into(),
            Medium::Real => "scripted-real".into(),
        }
    }
}

/// The domain's learning task's scenario.
fn scenario(d: &Domain) -> Scenario {
    Scenario::of_task(d.clone(), 0, None).expect("the task's scenario")
}

fn tube_pull() -> Domain {
    faber_tests::compile_shipped("domains/tube_pull/tube_pull.fab")
}

fn scripted(
    d: &Domain,
    script: impl Fn(&str, (f64, f64), u32) -> bool + Send + Sync + 'static,
) -> Scripted {
    Scripted {
        scenario: Arc::new(scenario(d)),
        achieves: achieving_behaviour(d),
        script: Arc::new(script),
        pulls: Arc::new(AtomicU32::new(0)),
    }
}

fn run(d: &Domain, w: &Scripted, policy: Policy) -> (Learned, Vec<Checkpoint>) {
    let mut checkpoints = vec![];
    let options = LearnOptions {
        seed: Some(3),
        policy,
        ..LearnOptions::default()
    };
    let learned = learn(
        scenario(d),
        w,
        &options,
        &mut |c| checkpoints.push(c.clone()),
        &mut |_| {},
    )
    .expect("learns");
    (learned, checkpoints)
}

#[test]
fn when_every_pull_works_each_medium_ends_after_its_run_of_successes() {
    let d = tube_pull();
    let w = scripted(&d, |_, _, _| true);
    let (learned, checkpoints) = run(&d, &w, Policy::default());
    // The task: 4 successes in a row end a medium; sim, then real. A trial
    // whose offered tools the solver cannot place beside the tube's walls
    // (with its clearance) runs nothing and ends the run of successes.
    assert_eq!(learned.media.len(), 2);
    assert!(
        learned.media.iter().all(|(_, n, done)| *done && *n >= 4),
        "{:?}",
        learned.media
    );
    let n = learned.trials.len();
    assert_eq!(
        n,
        learned
            .media
            .iter()
            .map(|(_, k, _)| *k as usize)
            .sum::<usize>()
    );
    let tried: Vec<&TrialRecord> = learned
        .trials
        .iter()
        .filter(|t| t.outcome.tool.is_some())
        .collect();
    assert!(
        tried.iter().all(|t| t.label == Some(Label::Positive)),
        "every pull works"
    );
    assert!(
        learned
            .trials
            .iter()
            .all(|t| t.outcome.tool.is_some() || t.label.is_none()),
        "a trial with no tool is no example"
    );
    for (m, k, _) in &learned.media {
        let last: Vec<&TrialRecord> = learned.trials.iter().filter(|t| t.medium == *m).collect();
        assert_eq!(last.len(), *k as usize);
        assert!(
            last[last.len() - 4..]
                .iter()
                .all(|t| t.label == Some(Label::Positive)),
            "{m:?} ends on 4 successes"
        );
        // Five repeats a trial in sim, one in the real medium.
        let want = if *m == Medium::Sim { 5 } else { 1 };
        assert!(
            last.iter()
                .filter(|t| t.outcome.tool.is_some())
                .all(|t| t.outcome.repeats.len() == want)
        );
    }
    assert_eq!(learned.trials[0].trial, 2, "the demonstration is trial 1");
    let first_real = learned
        .trials
        .iter()
        .find(|t| t.medium == Medium::Real)
        .expect("a real trial");
    assert_eq!(first_real.world, "scripted-real");
    // After each success the cube moves (under `cover`, to a place with no
    // positive yet while there is one).
    let places: Vec<&str> = learned.trials.iter().map(|t| t.place.as_str()).collect();
    for (pair, t) in places.windows(2).zip(&learned.trials) {
        if t.label == Some(Label::Positive) {
            assert_ne!(pair[0], pair[1], "{places:?}");
        }
    }
    let first_four: std::collections::BTreeSet<&str> = places[..3].iter().copied().collect();
    assert_eq!(
        first_four.len(),
        3,
        "cover visits a new place each time: {places:?}"
    );
    // A checkpoint after every trial, each holding the trials so far.
    assert_eq!(checkpoints.len(), n);
    for (k, c) in checkpoints.iter().enumerate() {
        assert_eq!(c.trials.len(), k + 1);
        assert_eq!(c.seed, 3);
        assert_eq!(c.trials[..], learned.trials[..=k]);
    }
}

#[test]
fn a_failure_is_a_negative_that_keeps_the_cube_where_it_is() {
    let mut d = tube_pull();
    // A budget of 8 trials a medium (the domain's is 30).
    d.learning[0].trials = 8;
    // Pulls fail whenever the cube is in a left place (x < 0).
    let w = scripted(&d, |_, (x, _), _| x > 0.0);
    let (learned, _) = run(&d, &w, Policy::default());
    let t = &learned.trials;
    let places = scenario(&d);
    let x_of = |name: &str| {
        let place = places.places()[places.place_named(name).expect("a place")];
        place.x
    };
    let mut saw_failure = false;
    for (k, r) in t.iter().enumerate() {
        let left = x_of(&r.place) < 0.0;
        let ran = r.outcome.tool.is_some();
        if ran && left {
            assert_eq!(r.label, Some(Label::Negative), "trial {}", r.trial);
            assert_eq!(r.success, 0.0);
            saw_failure = true;
            // After a failure the cube stays.
            if let Some(next) = t.get(k + 1)
                && next.medium == r.medium
            {
                assert_eq!(next.place, r.place, "trial {}", next.trial);
            }
        }
        if ran && !left {
            assert_eq!(r.label, Some(Label::Positive), "trial {}", r.trial);
        }
    }
    assert!(
        saw_failure,
        "the run met a left place: {:?}",
        t.iter().map(|r| &r.place).collect::<Vec<_>>()
    );
    // The cube never leaves a left place, so sim spends its whole budget
    // without four successes in a row.
    assert_eq!(learned.media[0], (Medium::Sim, 8, false));
    // A negative specialises hg.
    assert!(!t.iter().all(|r| r.hg_change.is_empty()));
}

#[test]
fn partial_success_is_no_example_under_clear_labels_and_a_negative_under_majority() {
    let d = tube_pull();
    // Two pulls in every five succeed: each five-repeat trial is 40 %.
    let script = |_: &str, _: (f64, f64), n: u32| n % 5 < 2;
    for (labels, want) in [
        (Labels::Clear, None),
        (Labels::Majority, Some(Label::Negative)),
    ] {
        let w = scripted(&d, script);
        let policy = Policy {
            labels,
            ..Policy::default()
        };
        let mut learner = Learner::new(
            scenario(&d),
            &LearnOptions {
                seed: Some(3),
                policy,
                ..LearnOptions::default()
            },
        )
        .expect("sets up");
        assert_eq!(learner.next_trial(), Some((2, Medium::Sim)));
        let place = learner.place();
        let r = learner.step(&w).expect("steps").expect("a trial").clone();
        assert_eq!(r.trial, 2);
        assert_eq!(r.outcome.repeats.len(), 5);
        assert!((r.success - 0.4).abs() < 1e-12, "{}", r.success);
        assert_eq!(r.label, want, "{labels:?}");
        // Not a success: the cube stays for the next trial.
        assert_eq!(learner.place(), place);
        assert_eq!(learner.next_trial(), Some((3, Medium::Sim)));
        assert_eq!(learner.checkpoint().trials, vec![r]);
    }
}

/// Worlds that must never be asked for: a replay needs none.
struct NoWorlds;

impl Worlds for NoWorlds {
    fn backend(&self, _: Medium) -> Box<dyn Backend + Send> {
        panic!("a replayed trial must not build a world")
    }
    fn name(&self, medium: Medium) -> String {
        match medium {
            Medium::Sim => "scripted".into(),
            Medium::Real => "scripted-real".into(),
        }
    }
}

#[test]
fn a_resume_replays_its_checkpoint_without_a_world_to_the_same_end() {
    let mut d = tube_pull();
    d.learning[0].trials = 8;
    let w = scripted(&d, |_, (x, y), _| x > 0.0 || y > 0.7);
    let (first, checkpoints) = run(&d, &w, Policy::default());
    let last = checkpoints.last().expect("a checkpoint");
    let options = LearnOptions {
        seed: Some(3),
        resume: Some(last),
        ..LearnOptions::default()
    };
    let again =
        learn(scenario(&d), &NoWorlds, &options, &mut |_| {}, &mut |_| {}).expect("replays");
    assert_eq!(again.trials.len(), first.trials.len());
    for (a, b) in again.trials.iter().zip(&first.trials) {
        assert_eq!(a, b, "trial {}", b.trial);
    }
    assert_eq!(again.media, first.media);
    assert_eq!(again.hypothesis.hs, first.hypothesis.hs);
    assert_eq!(again.hypothesis.hg, first.hypothesis.hg);
}

#[test]
fn a_hand_edited_checkpoint_is_refused_with_the_reason() {
    let mut d = tube_pull();
    d.learning[0].trials = 8;
    let w = scripted(&d, |_, (x, y), _| x > 0.0 || y > 0.7);
    let (first, checkpoints) = run(&d, &w, Policy::default());
    let last = checkpoints.last().expect("a checkpoint");
    let resumed = |c: &Checkpoint| {
        let options = LearnOptions {
            seed: Some(3),
            resume: Some(c),
            ..LearnOptions::default()
        };
        match learn(scenario(&d), &NoWorlds, &options, &mut |_| {}, &mut |_| {}) {
            Ok(_) => Ok(()),
            Err(faber_learn::run::RunError::Resume(m)) => Err(m),
            Err(e) => panic!("not a resume error: {e}"),
        }
    };
    assert_eq!(resumed(last), Ok(()), "the checkpoint as written replays");
    // A positive trial's label flipped: its repeats say otherwise.
    let positive = first
        .trials
        .iter()
        .position(|t| t.label == Some(Label::Positive))
        .expect("a positive trial");
    let mut flipped = last.clone();
    flipped.trials[positive].label = Some(Label::Negative);
    let e = resumed(&flipped).expect_err("refused");
    assert!(
        e.contains(&format!(
            "trial {} does not replay",
            first.trials[positive].trial
        )) && e.contains("label: recorded negative, its repeats give positive"),
        "{e}"
    );
    // A tool the trial did not offer.
    let mut other_tool = last.clone();
    other_tool.trials[positive].outcome.tool = Some("no_such_hook".into());
    let e = resumed(&other_tool).expect_err("refused");
    assert!(
        e.contains("used `no_such_hook`, which the trial did not offer"),
        "{e}"
    );
    // An object the domain lacks, and an extent that is no box.
    let mut renamed = last.clone();
    if let Some(st) = renamed.trials[positive].outcome.state.as_mut() {
        st[0].0 = "ghost".into();
    }
    let e = resumed(&renamed).expect_err("refused");
    assert!(e.contains("names `ghost`, which the domain lacks"), "{e}");
    let mut inverted = last.clone();
    if let Some(st) = inverted.trials[positive].outcome.state.as_mut() {
        st[0].1 = [1.0, 0.0, 0.0, 1.0];
    }
    let e = resumed(&inverted).expect_err("refused");
    assert!(e.contains("is not a box"), "{e}");
}

#[test]
fn a_stop_written_as_text_by_an_earlier_build_reads_as_its_cause() {
    let text = r#"{"seed":1,"success":false,"stop":"step 2: MissedGrasp","pose":null}"#;
    let r: faber_learn::run::Repeat = serde_json::from_str(text).expect("reads");
    assert_eq!(
        r.stop,
        Some(Stop::Failed {
            step: 2,
            cause: faber_world::Failure::MissedGrasp
        })
    );
    assert_eq!(
        r.stop.as_ref().map(ToString::to_string).as_deref(),
        Some("step 2: missed grasp: the fingers did not both close on the tool")
    );
    let wall = r#"{"seed":1,"success":false,"stop":"step 3: Collision { with: \"tube left wall\" }","pose":null}"#;
    let r: faber_learn::run::Repeat = serde_json::from_str(wall).expect("reads");
    assert!(
        matches!(&r.stop, Some(Stop::Failed { step: 3, cause: faber_world::Failure::Collision { with } }) if with == "tube left wall"),
        "{:?}",
        r.stop
    );
    let pose = r#"{"seed":1,"success":false,"stop":"step 2: no pose makes hg true","pose":null}"#;
    let r: faber_learn::run::Repeat = serde_json::from_str(pose).expect("reads");
    assert_eq!(r.stop, Some(Stop::NoPose { step: 2 }));
    // Today's form is tagged, and reads back.
    let typed = serde_json::to_string(&r).expect("writes");
    assert!(
        typed.contains(r#""stop":{"stop":"no_pose","step":2}"#),
        "{typed}"
    );
    let back: faber_learn::run::Repeat = serde_json::from_str(&typed).expect("reads");
    assert_eq!(back, r);
}
