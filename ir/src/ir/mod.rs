//! The compiled domain: what the checker produces and the runtime consumes.
//!
//! Names are interned [`Symbol`]s; sorts, predicates and objects are indices
//! into tables of the [`Domain`]. Every table entry keeps the span it came
//! from (for runtime errors that point back at source). The whole value is
//! serialisable; [`FORMAT_VERSION`] changes whenever its shape does.
//!
//! Terms follow Prolog's conventions so that the engine can load them as is:
//! clause bodies are terms built from `','/2`, `';'/2`, `'->'/2`, `'\+'/1`
//! and `!`; lists are `'[|]'(H, T)` ending in the atom `[]` (SWI-Prolog 7's
//! list functor). Variables are numbered per clause (or per action schema,
//! where variable `i` is parameter `i`). A chain of binary compounds (`1 +
//! 1 + …`, a list) is as deep as it is long; its JSON is flat (format 5,
//! see [`Term`]).
//!
//! The types live in submodules by concern and are all re-exported here, so
//! `ir::Domain`, `ir::Term` and `ir::Extent` are the paths to use.

mod domain;
mod invariants;
mod learn;
mod logic;
mod names;
mod plan;
mod spatial;
mod tools;
mod world;

pub use domain::*;
pub use learn::*;
pub use logic::*;
pub use names::*;
pub use plan::*;
pub use spatial::*;
pub use tools::*;
pub use world::*;
