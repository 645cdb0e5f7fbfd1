//! Plans as values, and their one text form.
//!
//! A [`Step`] is an action schema (its index in the domain) with objects
//! (symbols of the domain's table): what the planner returns, what the
//! validator replays and, later, what the executive runs. Text appears only
//! on output, through [`step_text`], the one function that writes a step in
//! PDDL plan format, `(pick-up a)`: for plans, plan files and messages.

use faber_compiler::ir::{Domain, Symbol};
use faber_compiler::pddl::PddlNames;

/// One step of a plan.
#[derive(Debug, Clone, PartialEq, Eq, Hash)]
pub struct Step {
    /// Index of the action schema in [`Domain::actions`].
    pub schema: usize,
    /// The objects bound to the schema's parameters.
    pub args: Vec<Symbol>,
}

impl Step {
    /// The step in PDDL plan format, in the domain's names or, with
    /// `names`, in the spelling of the PDDL input (`pick-up`, not
    /// `pick_up`). A schema index the domain does not have shows as `?`.
    pub fn text(&self, d: &Domain, names: Option<&PddlNames>) -> String {
        let action = match (d.actions.get(self.schema), names) {
            (None, _) => "?",
            (Some(a), Some(n)) => n.action(d, a.name),
            (Some(a), None) => d.name(a.name),
        };
        let args = self.args.iter().map(|&s| match names {
            Some(n) => n.object(d, s),
            None => d.name(s),
        });
        step_text(action, args)
    }
}

/// The texts of a plan's steps, as [`Step::text`] writes them.
pub fn texts(d: &Domain, steps: &[Step], names: Option<&PddlNames>) -> Vec<String> {
    steps.iter().map(|s| s.text(d, names)).collect()
}

/// A step in PDDL plan format: `(action obj …)`.
pub fn step_text<'a>(action: &str, args: impl IntoIterator<Item = &'a str>) -> String {
    let mut s = format!("({action}");
    for a in args {
        s.push(' ');
        s.push_str(a);
    }
    s.push(')');
    s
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
