//! The backend interface and the executive: what the planning and learning
//! layers see of a world, simulated or real, and how a plan runs in it.
//!
//! ```text
//! faber_ir::ir::Step ─execute──▶ does: b(…, solve lit) ──bind──▶ faber_solve ──▶ Pose
//!                                      │                                         │
//!                                      └──────────── Call ──▶ Backend::perform ◀─┘
//!                                                                 │
//!                                                Trace ◀── CallOutcome
//! ```
//!
//! [`Backend`] is the one interface a world implements: reset to a compiled
//! scene with a seed, observe a primitive state, perform one ground
//! behaviour call. [`execute`] runs a plan's steps through it, turning each
//! `solve` argument into a pose with the concept's hypothesis ([`bind`]
//! grounds the hypothesis' clauses). Architecture invariant: the crate is
//! pure — no physics, no IO, no printing; the simulator is its own crate
//! and only implements [`Backend`].

pub mod backend;
pub mod bind;
pub mod codes;
pub mod execute;
pub mod primitive;
pub mod text;
pub mod yaw;

pub use backend::{
    Arg, Backend, Call, CallOutcome, Failure, Pose, WorldError, Worlds, check_behaviours,
};
pub use execute::{
    CallTrace, Halt, Options, SolvedPose, StepTrace, Stop, Trace, clearance_for, execute, pose_for,
    scene_of, unsolvable,
};
pub use primitive::{ParamKind, Primitive, Unbound, unbound};
pub use text::Shown;
