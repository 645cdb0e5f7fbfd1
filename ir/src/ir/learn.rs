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
    /// Definition site.
    pub span: Option<Span>,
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
