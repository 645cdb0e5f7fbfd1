//! PDDL interop: reading PDDL domains and problems into faber's AST, and
//! writing faber action models and problems as PDDL.
//!
//! ```text
//! PDDL text ──sexp──▶ Sexp ──read──▶ model::{Domain, Problem} ──to_ast──▶ ast::Module (faber source via print)
//!                                                     └──────lower─────▶ ir::Domain (planner input)
//! ir::Domain ──write──▶ PDDL domain + problem text
//! PDDL plan text ──plan──▶ steps (for `faber validate`)
//! ```
//!
//! Names: PDDL is case-insensitive and allows `-` in names; faber atoms are
//! `[a-z][a-zA-Z0-9_]*`. [`mangle`] lowercases and turns every other
//! character into `_` (a name that does not start with a letter gets a `p_`
//! prefix). Two PDDL names that mangle to one faber name are an error
//! (`E0805`). Export writes faber names as they are (legal PDDL), so PDDL →
//! faber → PDDL keeps meaning and plan validity, with `-` read as `_`.

use crate::codes::CodeInfo;
use crate::diag::Diagnostic;
use crate::ir;
use crate::span::FileId;

pub mod lower;
pub mod model;
pub mod plan;
pub mod read;
pub mod sexp;
pub mod to_ast;
pub mod write;

/// A PDDL name as a legal faber atom.
pub fn mangle(name: &str) -> String {
    let mut out: String = name
        .chars()
        .map(|c| {
            let c = c.to_ascii_lowercase();
            if c.is_ascii_alphanumeric() || c == '_' {
                c
            } else {
                '_'
            }
        })
        .collect();
    if !out.starts_with(|c: char| c.is_ascii_lowercase()) {
        out.insert_str(0, "p_");
    }
    out
}

/// Reads a PDDL domain and problem and lowers them to IR (one problem).
///
/// Warnings come back with the value; any error fails the whole read.
pub fn read_ir(
    domain_file: FileId,
    domain_text: &str,
    problem_file: FileId,
    problem_text: &str,
) -> Result<(ir::Domain, Vec<Diagnostic>), Vec<Diagnostic>> {
    let (d, mut warns) = read::read_domain(domain_file, domain_text)?;
    let (p, w2) = read::read_problem(problem_file, problem_text, &d)?;
    warns.extend(w2);
    Ok((lower::lower(&d, Some(&p)), warns))
}

/// The diagnostic codes of PDDL import (`E08xx`).
pub const CODES: &[CodeInfo] = &[
    CodeInfo {
        code: "E0801",
        title: "unbalanced parentheses in a PDDL file",
        explanation: "A PDDL file is a sequence of s-expressions; every `(` needs its `)`.\n\n\
Example:\n\n    (define (domain bw)\n      (:predicates (clear ?x))\n\n\
The `(define` list is never closed. The error points at the `(` that was left open, or at a \
`)` that closes nothing.\n\nFix: add or remove the parenthesis. An editor that matches parentheses \
helps; `;` starts a comment to the end of the line, so a parenthesis after `;` does not count.",
    },
    CodeInfo {
        code: "E0802",
        title: "PDDL construct outside the fragment faber reads",
        explanation: "faber reads STRIPS PDDL with `:typing`, `:negative-preconditions` and \
`:equality`, plus domain constants. Union types (`either`), disjunctions (`or`, `imply`), \
quantifiers (`forall`, `exists`), conditional effects (`when`), numeric fluents (`:functions`, \
`increase`), axioms (`:derived`) and durative actions are reported here rather than dropped, \
because dropping them would change which plans are valid.\n\nExample:\n\n    \
(:predicates (at ?x - (either truck plane) ?l - location))\n\n\
Fix: introduce a common supertype (`(:types truck plane - vehicle)` and `?x - vehicle`), or \
compile the construct away with a PDDL normaliser before importing.",
    },
    CodeInfo {
        code: "E0803",
        title: "unknown name in a PDDL file",
        explanation: "A predicate, type, object, constant or variable is used but never declared.\n\n\
Example:\n\n    (:action pick :parameters (?x)\n      :precondition (clear ?y) …)\n\n\
`?y` is not a parameter of `pick`. Likewise a predicate must appear in `(:predicates …)`, a type \
in `(:types …)`, a constant used in an action in the domain's `(:constants …)`, and an object \
used in `:init` or `:goal` in the problem's `(:objects …)` or the domain's constants.\n\n\
Fix: declare the name, or correct its spelling (PDDL names are case-insensitive).",
    },
    CodeInfo {
        code: "E0804",
        title: "wrong number of arguments in a PDDL atom",
        explanation: "An atom has a different number of arguments than its predicate was declared with.\n\n\
Example:\n\n    (:predicates (on ?x ?y))\n    … :precondition (on ?x) …\n\n\
Fix: give the atom as many arguments as the declaration in `(:predicates …)` has, or correct the \
declaration. Equality `(= a b)` always takes two.",
    },
    CodeInfo {
        code: "E0805",
        title: "duplicate PDDL name, or two names that become one faber name",
        explanation: "Each type, constant, object, predicate, action and parameter name must be \
declared once. faber names are lowercase atoms in which `-` becomes `_`, so `drive-truck` and \
`drive_truck` would be the same faber name and cannot both be declared.\n\nExample:\n\n    \
(:objects truck-1 truck_1)\n\nFix: rename one of the two in the PDDL file.",
    },
    CodeInfo {
        code: "E0806",
        title: "malformed PDDL",
        explanation: "The file is balanced but not shaped like a PDDL domain or problem: a section \
faber does not know, a missing name, a `-` with no type after it, a variable where a name was \
expected, or a problem without `(:goal …)`.\n\nExample:\n\n    (define (problem p) (:domain bw)\n      \
(:objects a b) (:init (clear a)))\n\nThe problem has no goal. Fix: follow the PDDL grammar: \
`(define (domain NAME) (:requirements …) (:types …) (:constants …) (:predicates …) (:action …)*)` \
and `(define (problem NAME) (:domain NAME) (:objects …) (:init …) (:goal …))`.",
    },
    CodeInfo {
        code: "E0807",
        title: "malformed plan file",
        explanation: "A plan file holds one ground action per line in PDDL plan format, as Fast \
Downward, pyperplan and VAL write them: `(pick-up a)`, optionally numbered (`0: (pick-up a)`, \
`1.000: (pick-up a) [1.000]`); `;` starts a comment.\n\nExample:\n\n    (pick-up a\n    (stack a b)\n\n\
The first step is never closed. Fix: write each step as one parenthesised action with its \
objects.",
    },
    CodeInfo {
        code: "E0808",
        title: "plan step names an unknown action or object",
        explanation: "A step of the plan being validated does not name an action schema of the \
domain, gives it the wrong number of arguments, or names an object that does not exist or does \
not have the parameter's sort.\n\nExample: `(fly plane1 city-a)` against a domain whose `fly` \
takes three arguments.\n\nFix: check that the plan was made for this domain and problem; names \
are compared case-insensitively, with `-` read as `_`.",
    },
    CodeInfo {
        code: "E0809",
        title: "plan step is not applicable",
        explanation: "Validation replays the plan from the initial state. This step's action has a \
precondition that does not hold in the state reached by the steps before it; the message names \
the first such precondition, ground.\n\nExample: in blocks world, `(stack a b)` right after \
`(pick-up b)`: `holding(a)` does not hold.\n\nFix: the plan is wrong for this problem (or was made \
for a different initial state). Re-plan with `faber plan`, or insert the missing steps.",
    },
    CodeInfo {
        code: "E0810",
        title: "plan does not reach the goal",
        explanation: "Every step of the plan applied, but in the final state some goal literal is \
false; the message names the first one.\n\nExample: a blocks-world plan that builds the tower but \
stops with the last block still held.\n\nFix: complete the plan, or check that it was made for \
this problem's goal.",
    },
    CodeInfo {
        code: "W0801",
        title: "PDDL requirement not implemented",
        explanation: "The domain declares a requirement (for example `:adl` or `:action-costs`) \
that faber does not implement. The domain is still read: many domains declare more than they \
use. A construct that actually needs the requirement is an `E0802` error where it occurs.\n\n\
Fix: none needed if the domain only uses STRIPS; otherwise remove the construct.",
    },
    CodeInfo {
        code: "W0802",
        title: "problem names a different domain",
        explanation: "The problem's `(:domain NAME)` differs from the name of the domain file it \
was read with.\n\nExample: `(:domain logistics)` read with `(define (domain logistics-strips) …)`.\n\n\
The problem is still read against the given domain. Fix: pass the right domain file, or correct \
the name.",
    },
    CodeInfo {
        code: "W0803",
        title: "`:metric` is ignored",
        explanation: "faber's planner minimises the number of actions (unit costs). A problem's \
`(:metric …)` is read and ignored.\n\nExample: `(:metric minimize (total-cost))` gives a warning; \
the plan found is shortest in steps, not in cost.\n\nFix: none for STRIPS problems; for cost-sensitive planning \
use a planner that supports action costs.",
    },
];

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn mangle_gives_legal_faber_atoms() {
        assert_eq!(mangle("drive-truck"), "drive_truck");
        assert_eq!(mangle("Truck1"), "truck1");
        assert_eq!(mangle("1st"), "p_1st");
        assert_eq!(mangle("a.b"), "a_b");
    }

    #[test]
    fn every_code_has_an_example_and_a_fix() {
        for c in CODES {
            assert!(c.code.len() == 5 && c.code[1..3] == *"08", "{}", c.code);
            assert!(c.explanation.contains("Fix"), "{} has no fix", c.code);
            assert!(
                c.explanation.contains("xample"),
                "{} has no example",
                c.code
            );
        }
    }
}
