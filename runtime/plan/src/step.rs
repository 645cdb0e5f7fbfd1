//! Plans as values, and their one text form.
//!
//! A [`Step`] is an action schema (its index in the domain) with objects
//! (symbols of the domain's table): what the planner returns, what the
//! validator replays and what the executive runs (defined in faber-ir, so
//! that the world need not link the planner). Text appears only on output,
//! through [`step_text`], the one function that writes a step in PDDL plan
//! format, `(pick-up a)`: for plans, plan files and messages.

use faber_compiler::ir::Domain;
use faber_compiler::pddl::PddlNames;

pub use faber_compiler::ir::{Step, step_text};

/// `step` in PDDL plan format, in the domain's names or, with `names`, in
/// the spelling of the PDDL input (`pick-up`, not `pick_up`). A schema
/// index the domain does not have shows as `?`.
pub fn pddl_text(step: &Step, d: &Domain, names: Option<&PddlNames>) -> String {
    let Some(names) = names else {
        return step.text(d);
    };
    let action = d
        .actions
        .get(step.schema)
        .map_or("?", |a| names.action(d, a.name));
    step_text(action, step.args.iter().map(|&s| names.object(d, s)))
}

/// The texts of a plan's steps, as [`pddl_text`] writes them.
pub fn texts(d: &Domain, steps: &[Step], names: Option<&PddlNames>) -> Vec<String> {
    steps.iter().map(|s| pddl_text(s, d, names)).collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_step_is_written_in_parentheses_with_single_spaces() {
        assert_eq!(step_text("stack", ["a", "b"]), "(stack a b)");
        assert_eq!(step_text("noop", []), "(noop)");
    }
}
