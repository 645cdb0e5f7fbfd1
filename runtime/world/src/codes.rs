//! The backends' registry of diagnostic codes (`W11xx`: a domain's
//! behaviours against the primitives of the backend that runs them, see
//! [`crate::primitive`]), in the one format of [`CodeInfo`] (see
//! `faber_compiler::codes`; `faber explain` chains this table after the
//! driver's). `faber check` reports them against the simulator's
//! primitives; the examples are run by `runtime/sim-tests/tests/codes.rs`
//! (which has the simulator's table).

pub use faber_ir::CodeInfo;

/// The backend's codes (sorted by code).
pub const BACKEND: &[CodeInfo] = &[CodeInfo {
    code: "W1101",
    title: "behaviour the simulator cannot run",
    explanation: r#"A `behaviour` binds by its name to one of the simulator's motion
primitives (grasp, open_hand, move_held, place_tool, pull_back,
push_forward, slide, lift: see docs/backends.md), with arguments of the
same kinds (objects, numbers, a pose). This one names no primitive, or
takes other arguments, so `faber sim`, `learn` and `eval` refuse to run
an action that does it. The message lists what the simulator has.

Erroneous example:

    module drag;
    behaviour drag_back(t: object, distance: number);

Corrected example:

    module drag;
    behaviour pull_back(t: object, distance: number);

Rename the behaviour to the primitive it means, or give it the
primitive's arguments."#,
}];
