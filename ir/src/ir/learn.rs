//! Learning tasks, examples and version-space hypotheses.

use super::*;
use crate::span::Span;
use serde::{Deserialize, Serialize};

/// A medium to learn in.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Medium {
    /// The simulator.
    Sim,
    /// The real robot (or, without one, a second simulated world).
    Real,
}

/// A learning task.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct LearnTask {
    /// The concept (a derived predicate).
    pub concept: PredId,
    /// The demonstration it starts from.
    pub demo: Symbol,
    /// Media in order.
    pub media: Vec<Medium>,
    /// Trial budget per medium.
    pub trials: u32,
    /// Consecutive successes that end a medium.
    pub consecutive: u32,
    /// Repeats of each simulated trial.
    pub repeats: u32,
    /// Camera noise.
    pub camera_noise: Option<Noise>,
    /// Actuator noise.
    pub actuator_noise: Option<Noise>,
    /// Random seed, where given.
    pub seed: Option<u64>,
    /// The places the experiment moves the cube among (`places …;`), each
    /// a value with a `place_centre(P, X, Y)` fact; empty when not given
    /// (the cube stays where the demo's scene puts it).
    #[serde(default)]
    pub places: Vec<Symbol>,
    /// The tool pool (`tools …;`): every tool placed in the demo's scene
    /// when not given, in the scene's order.
    #[serde(default)]
    pub tools: Vec<Symbol>,
    /// How many tools of the pool are offered per trial (`offer N;`): the
    /// whole pool when not given; never more than the pool.
    #[serde(default)]
    pub offer: u32,
    /// The second simulated world that stands in for `real` when no robot
    /// is attached (`real { … }`, called `sim-gap` in outputs).
    #[serde(default)]
    pub gap: Gap,
    /// Definition site.
    pub span: Option<Span>,
}

/// The settings of the simulated world that stands in for the `real`
/// medium without a robot (`real { friction 0.8; camera noise …; }`):
/// what differs from the simulator's world. `None` keeps the simulator's.
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize, Deserialize)]
pub struct Gap {
    /// The friction of every surface (the scene's own when `None`).
    #[serde(default)]
    pub friction: Option<f64>,
    /// Camera noise (the task's `camera noise` when `None`).
    #[serde(default)]
    pub camera_noise: Option<Noise>,
    /// Actuator noise (the task's `actuator noise` when `None`).
    #[serde(default)]
    pub actuator_noise: Option<Noise>,
    /// The camera's calibration error (`camera offset (dx, dy, yaw)`:
    /// metres, metres, degrees): where the camera truly is against where
    /// perception believes it (the world's default when `None`).
    #[serde(default)]
    pub camera_offset: Option<[f64; 3]>,
    /// The camera's intrinsic calibration error (`camera focal F`): its
    /// true focal length over the one perception reads from the scene (1:
    /// as calibrated; the world's default when `None`).
    #[serde(default)]
    pub camera_focal: Option<f64>,
    /// The standard deviation of each arm joint's constant offset between
    /// what its encoder says and where it is (`joint offset D`, degrees).
    #[serde(default)]
    pub joint_offset: Option<f64>,
    /// Each arm joint's backlash (`backlash D`, degrees): the dead band a
    /// joint lags by when its motion turns.
    #[serde(default)]
    pub backlash: Option<f64>,
    /// The delay between a command and the motion (`latency S`, seconds).
    #[serde(default)]
    pub latency: Option<f64>,
    /// The factor on every object's mass (`mass F`).
    #[serde(default)]
    pub mass: Option<f64>,
    /// A tool part's length and width within ± this of its definition
    /// (`tool tolerance M`, metres; drawn at each reset).
    #[serde(default)]
    pub tool_tolerance: Option<f64>,
    /// The standard deviation of each object's place against the scene's
    /// (`placement jitter M`, metres, in the table plane; at each reset).
    #[serde(default)]
    pub placement_jitter: Option<f64>,
}

/// The label of an example.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Label {
    /// The action had the predicted effect.
    Positive,
    /// It did not.
    Negative,
}

/// One labelled example behind a hypothesis.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Example {
    /// Positive or negative.
    pub label: Label,
    /// Trial number.
    pub trial: u32,
    /// Where it was observed.
    pub medium: Medium,
    /// The ground concept atom, e.g. `tool_pose(hook_a_handle, cube)`.
    pub atom: Term,
    /// The primitive state it was observed in.
    pub state: State,
    /// The cube's place in the trial (`place right_back`), where recorded.
    #[serde(default)]
    pub place: Option<Symbol>,
    /// The tools offered in the trial (`tools hook_w1, hook_n3`), where
    /// recorded.
    #[serde(default)]
    pub tools: Vec<Symbol>,
    /// The success rate over the trial's repeats, in 0..=1 (`success
    /// 0.8`), where recorded.
    #[serde(default)]
    pub success: Option<f64>,
    /// Why the learner could not explain this example, when it could not
    /// (`unexplained "…"`): a negative that no literal separates from the
    /// positives, so that hs and hg cover it. `faber test` reports such an
    /// example's disagreement as a marked exception, not a failure.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub unexplained: Option<String>,
}

/// A version-space hypothesis for one concept.
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct Hypothesis {
    /// The concept.
    pub concept: Symbol,
    /// Most general clause.
    pub hg: Clause,
    /// Most specific clause.
    pub hs: Clause,
    /// The examples behind them.
    pub examples: Vec<Example>,
    /// Definition site.
    pub span: Option<Span>,
}

/// Labelled examples of a concept outside any hypothesis (`examples
/// concept { … }`): a test set for whatever hypothesis of the concept is
/// loaded with it (`faber test`).
#[derive(Debug, Clone, PartialEq, Serialize, Deserialize)]
pub struct ExampleSet {
    /// The concept.
    pub concept: Symbol,
    /// The examples.
    pub examples: Vec<Example>,
    /// Definition site.
    pub span: Option<Span>,
}

impl Hypothesis {
    /// This hypothesis, compiled with the symbols `from`, with every
    /// symbol (clauses, variable names, examples and their states)
    /// interned into `to` by name: a hypothesis file compiled on its own,
    /// used with the domain it was learned for.
    pub fn translated(&self, from: &Interner, to: &mut Interner) -> Hypothesis {
        fn term(t: &Term, from: &Interner, to: &mut Interner) -> Term {
            match t {
                Term::Atom(s) => Term::Atom(to.intern(from.name(*s))),
                Term::Compound(f, a) => Term::Compound(
                    to.intern(from.name(*f)),
                    a.iter().map(|x| term(x, from, to)).collect(),
                ),
                other => other.clone(),
            }
        }
        let sym = |s: Symbol, to: &mut Interner| to.intern(from.name(s));
        let clause = |c: &Clause, to: &mut Interner| Clause {
            head: term(&c.head, from, to),
            body: c.body.iter().map(|g| term(g, from, to)).collect(),
            var_names: c
                .var_names
                .iter()
                .map(|v| to.intern(from.name(*v)))
                .collect(),
            span: None,
        };
        let hg = clause(&self.hg, to);
        let hs = clause(&self.hs, to);
        let examples = self
            .examples
            .iter()
            .map(|e| Example {
                label: e.label,
                trial: e.trial,
                medium: e.medium,
                atom: term(&e.atom, from, to),
                state: State {
                    name: sym(e.state.name, to),
                    extents: e
                        .state
                        .extents
                        .iter()
                        .map(|(o, x)| (sym(*o, to), *x))
                        .collect(),
                },
                place: e.place.map(|p| sym(p, to)),
                tools: e.tools.iter().map(|t| sym(*t, to)).collect(),
                success: e.success,
                unexplained: e.unexplained.clone(),
            })
            .collect();
        Hypothesis {
            concept: sym(self.concept, to),
            hg,
            hs,
            examples,
            span: None,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn an_example_and_a_task_without_the_notes_and_design_still_load() {
        let example = r#"{"label": "positive", "trial": 1, "medium": "real",
            "atom": {"Atom": 3}, "state": {"name": 4, "extents": []}}"#;
        let e: Example = serde_json::from_str(example).expect("an old example");
        assert_eq!((e.place, e.tools.len(), e.success), (None, 0, None));
        assert_eq!(e.unexplained, None);
        let task = r#"{"concept": 0, "demo": 1, "media": ["sim", "real"], "trials": 30,
            "consecutive": 4, "repeats": 5, "camera_noise": null, "actuator_noise": null,
            "seed": 1, "span": null}"#;
        let t: LearnTask = serde_json::from_str(task).expect("an old task");
        assert_eq!((t.places.len(), t.tools.len(), t.offer), (0, 0, 0));
        assert_eq!(t.gap, Gap::default());
    }
}
