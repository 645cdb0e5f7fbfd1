//! The backend interface: a world that can be reset to a scene, observed as
//! a primitive state and asked to perform one ground behaviour call.
//!
//! A behaviour's outcome is a value, never a panic: a target out of reach, a
//! collision, a grip lost are what the learner learns from. What the
//! backend cannot do at all (a behaviour it lacks, a scene it cannot build)
//! is a [`WorldError`], found when the world is built
//! ([`check_behaviours`]), not mid-run.

use faber_ir::ir::{Domain, Scene, State, Symbol};
use faber_ir::span::Span;
use serde::{Deserialize, Serialize};
use std::fmt;

/// A solved target: where the tool's handle centre goes and its yaw.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Pose {
    /// The handle's centre, x (metres).
    pub x: f64,
    /// The handle's centre, y (metres).
    pub y: f64,
    /// The yaw (degrees), as scene placements have it.
    pub yaw: f64,
}

/// One argument of a ground behaviour call.
#[derive(Debug, Clone, PartialEq)]
pub enum Arg {
    /// An object (a tool, a part, the cube), by its symbol in the domain.
    Object(Symbol),
    /// A number (`pull_back(t, 0.35)`).
    Number(f64),
    /// A pose solved from a `solve` argument.
    Pose(Pose),
}

/// One ground behaviour call: `place_tool(hook_n3, <pose>)`.
#[derive(Debug, Clone, PartialEq)]
pub struct Call {
    /// The behaviour's name.
    pub behaviour: Symbol,
    /// Its arguments, in the declaration's order.
    pub args: Vec<Arg>,
}

/// Why a behaviour did not complete: names, not symbols, so that a
/// checkpoint or a log keeps it across builds of a domain.
#[derive(Debug, Clone, PartialEq, Eq, Serialize, Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Failure {
    /// The target is outside the arm's workspace (no inverse kinematics
    /// solution within the joint limits).
    Unreachable,
    /// The arm or the held object hit something on the way.
    Collision {
        /// What was hit, for people (`tube left wall`, `cube`).
        with: String,
    },
    /// The held tool is stuck against something fixed: pressed into it, or
    /// resting on it so that the move cannot go on (a hook lowered onto a
    /// tube's wall). A tool that only brushes past goes on.
    Jammed {
        /// What it is stuck against, for people (`the tube's wall`).
        against: String,
    },
    /// The fingers closed on nothing: a grasp that missed.
    MissedGrasp,
    /// The held object slipped out of the hand.
    LostGrip,
    /// The robot could not see what it was to act on (the camera did not
    /// find it where the behaviour looked).
    NotSeen {
        /// What was not seen, for people (`the held hook`).
        what: String,
    },
    /// The behaviour did not finish in its time.
    Timeout,
    /// The backend does not implement the behaviour, by name (only reached
    /// when [`check_behaviours`] was skipped).
    Unsupported(String),
    /// The call's arguments do not fit the behaviour (the wrong number or
    /// kind), with what the backend says.
    BadCall(String),
}

/// What one behaviour call came to.
#[derive(Debug, Clone, PartialEq)]
pub enum CallOutcome {
    /// The behaviour ran to its end.
    Completed,
    /// It stopped, and why.
    Failed(Failure),
}

/// What keeps a world from being built or observed.
#[derive(Debug, Clone, PartialEq)]
pub enum WorldError {
    /// The domain declares a behaviour the backend does not implement.
    MissingBehaviour {
        /// Its name.
        behaviour: String,
        /// Its declaration.
        span: Option<Span>,
        /// The behaviours the backend implements.
        has: Vec<String>,
    },
    /// The problem index is out of range.
    NoProblem(usize),
    /// The problem names no scene and the domain has none.
    NoScene,
    /// A plan step names an action schema the domain does not have.
    NoSchema(usize),
    /// A behaviour was asked of a world that was not reset to a scene.
    NotReset,
    /// A behaviour needs the robot, and the world has none.
    NoRobot,
    /// The backend could not do what was asked, in its words.
    Backend(String),
}

impl fmt::Display for Failure {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            Failure::Unreachable => {
                write!(f, "unreachable: no joint solution within the arm's limits")
            }
            Failure::Collision { with } => write!(f, "collision with {with}"),
            Failure::Jammed { against } => write!(f, "jammed against {against}"),
            Failure::MissedGrasp => write!(
                f,
                "missed grasp: the fingers did not both close on the tool"
            ),
            Failure::LostGrip => write!(f, "lost grip"),
            Failure::NotSeen { what } => write!(f, "not seen: the camera did not find {what}"),
            Failure::Timeout => write!(f, "timeout"),
            Failure::Unsupported(b) => write!(f, "the backend does not implement `{b}`"),
            Failure::BadCall(m) => write!(f, "bad call: {m}"),
        }
    }
}

impl fmt::Display for WorldError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self {
            WorldError::MissingBehaviour { behaviour, has, .. } => write!(
                f,
                "the domain declares behaviour `{behaviour}`, which the backend does not implement (it implements {}; see docs/backends.md)",
                has.join(", ")
            ),
            WorldError::NoProblem(i) => write!(f, "the domain has no problem number {i}"),
            WorldError::NoScene => write!(f, "the problem names no scene and the domain has none"),
            WorldError::NoSchema(i) => write!(f, "the domain has no action schema number {i}"),
            WorldError::NotReset => write!(f, "the world was not reset to a scene"),
            WorldError::NoRobot => write!(f, "the scene has no robot to act with"),
            WorldError::Backend(m) => write!(f, "backend: {m}"),
        }
    }
}

impl std::error::Error for WorldError {}

/// A world the executive runs plans in: a simulator or a robot.
pub trait Backend {
    /// Rebuilds the world as `scene` places it; `seed` fixes every random
    /// draw after it (noise, contacts), so that a run repeats.
    fn reset(&mut self, scene: &Scene, seed: u64) -> Result<(), WorldError>;
    /// What the world looks like now: the extents a `state` block has, tool
    /// parts named as the compiler names them (`hook_n3_handle`).
    fn observe(&mut self) -> Result<State, WorldError>;
    /// Runs one ground behaviour call to its end or its failure.
    ///
    /// A world that cannot act at all (not reset, no robot) is an error,
    /// never an outcome: a learner learns from outcomes.
    fn perform(&mut self, call: &Call) -> Result<CallOutcome, WorldError>;
    /// The names of the behaviours this backend implements.
    fn behaviours(&self) -> Vec<String>;
    /// The true state, where the backend knows it (a simulator does, a robot
    /// does not); for tests and for measuring perception.
    fn ground_truth(&self) -> Option<State> {
        None
    }
    /// The standard deviation of where the arm puts a commanded target
    /// (metres), where the backend knows it: the solver keeps parts
    /// [`faber_solve::CLEARANCE_PER_NOISE`] times this from fixed obstacles
    /// ([`crate::clearance_for`]).
    fn actuator_noise(&self) -> Option<f64> {
        None
    }
    /// What the last [`Backend::observe`] was not sure of, in words (a
    /// handle no tool could be named for, a tool named with a low margin
    /// and left out of the state); empty when it was sure, or when the
    /// backend does not say.
    fn observation_warnings(&self) -> Vec<String> {
        vec![]
    }
    /// Whether the arm can take `tool` to `pose` (its handle's centre x, y
    /// in metres and its yaw in degrees, as the solver gives it): the hand
    /// over the tool's grip and lowered there, within the arm's joint
    /// limits, as the world stands after the last [`Backend::reset`].
    /// `None` when the backend cannot tell; the learner then tries.
    fn reachable(&self, tool: Symbol, pose: [f64; 3]) -> Option<bool> {
        let _ = (tool, pose);
        None
    }
}

/// Checks that `backend` implements every behaviour `domain` declares: the
/// first one it lacks is an error naming it at its declaration.
pub fn check_behaviours(domain: &Domain, backend: &dyn Backend) -> Result<(), WorldError> {
    let has = backend.behaviours();
    match domain
        .behaviours
        .iter()
        .find(|b| !has.iter().any(|h| h == domain.name(b.name)))
    {
        Some(b) => Err(WorldError::MissingBehaviour {
            behaviour: domain.name(b.name).to_string(),
            span: b.span,
            has: has.clone(),
        }),
        None => Ok(()),
    }
}

/// The worlds a learning run's media run in: a fresh backend per medium
/// (each repeat of a trial gets its own, possibly on another thread).
pub trait Worlds: Sync {
    /// A fresh backend for a medium.
    fn backend(&self, medium: faber_ir::ir::Medium) -> Box<dyn Backend + Send>;
    /// The name outputs give the medium's world (`sim`, `sim-gap`, …).
    fn name(&self, medium: faber_ir::ir::Medium) -> String;
}
