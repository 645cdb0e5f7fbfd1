//! Sorts that flow through built-in goals: `X = tube` gives `X` the sort
//! of `tube`, `X = Y` makes the two variables one for sorts, and `X is E`
//! and the arithmetic comparisons make their variables numbers. So
//! `p(X) :- X = tube.` with `p(x: cube)` is the sort error it looks like
//! (E0204), as `p(tube).` is (E0206).

use super::clauses::VarUses;
use super::{Checker, Const, INTEGER, NUMBER};
use crate::ast::{Term, TermKind};
use crate::ir::SortId;

/// Functors whose arguments are evaluated as arithmetic.
const ARITH: &[&str] = &[
    "+", "-", "*", "/", "//", "mod", "rem", "div", "min", "max", "abs", "sign", "sqrt", "**", "^",
    "sin", "cos", "tan", "atan2", "atan", "exp", "log", "float", "integer", "truncate", "round",
    "floor", "ceiling",
];

/// Comparisons that evaluate both sides.
const COMPARE: &[&str] = &["<", ">", "=<", ">=", "=:=", "=\\="];

impl Checker<'_> {
    /// Records the sorts a built-in goal gives its variables.
    pub(super) fn builtin_flow(&self, name: &str, args: &[Term], uses: &mut VarUses) {
        let [l, r] = args else { return };
        match name {
            "=" => {
                self.equal(l, r, uses);
                self.equal(r, l, uses);
            }
            "is" => {
                if let TermKind::Var(v) = &l.kind {
                    uses.uses.push((v.clone(), NUMBER, l.span));
                }
                numeric_vars(r, uses);
            }
            _ if COMPARE.contains(&name) => {
                numeric_vars(l, uses);
                numeric_vars(r, uses);
            }
            _ => {}
        }
    }

    /// `var = other`: the variable takes the sort of a constant, or is the
    /// same variable as another.
    fn equal(&self, var: &Term, other: &Term, uses: &mut VarUses) {
        let TermKind::Var(v) = &var.kind else { return };
        let sort = match &other.kind {
            TermKind::Var(w) => {
                uses.same.push((v.clone(), w.clone()));
                None
            }
            TermKind::Atom(a) => self.sort_of_atom(a),
            TermKind::Int(_) => Some(INTEGER),
            TermKind::Float(_) => Some(NUMBER),
            _ => None,
        };
        if let Some(s) = sort {
            uses.uses.push((v.clone(), s, other.span));
        }
    }

    /// The sort of an object, or of a value listed by one enumerated sort.
    fn sort_of_atom(&self, name: &str) -> Option<SortId> {
        match self.constant(name) {
            Const::Object(o) => Some(self.domain.objects[o.0 as usize].sort),
            Const::Enum => match self.enum_values[name].as_slice() {
                [s] => Some(*s),
                _ => None,
            },
            Const::Unknown => None,
        }
    }
}

/// The variables of an arithmetic expression are numbers.
fn numeric_vars(t: &Term, uses: &mut VarUses) {
    // in order, without recursion: an expression may be a chain of any
    // length
    let mut stack = vec![t];
    while let Some(t) = stack.pop() {
        match &t.kind {
            TermKind::Var(v) => uses.uses.push((v.clone(), NUMBER, t.span)),
            TermKind::Compound { functor, args } if ARITH.contains(&functor.as_str()) => {
                stack.extend(args.iter().rev());
            }
            _ => {}
        }
    }
}

/// The representative of each variable made equal to others by `X = Y`
/// (the first of its class in the order of the equalities).
pub(super) fn representatives(
    same: &[(String, String)],
) -> std::collections::HashMap<String, String> {
    let mut rep: std::collections::HashMap<String, String> = std::collections::HashMap::new();
    fn find(rep: &std::collections::HashMap<String, String>, v: &str) -> String {
        let mut cur = v.to_string();
        while let Some(next) = rep.get(&cur) {
            if *next == cur {
                break;
            }
            cur = next.clone();
        }
        cur
    }
    for (a, b) in same {
        let (ra, rb) = (find(&rep, a), find(&rep, b));
        if ra != rb {
            rep.insert(rb, ra);
        }
    }
    let keys: Vec<String> = rep.keys().cloned().collect();
    keys.into_iter()
        .map(|k| {
            let r = find(&rep, &k);
            (k, r)
        })
        .collect()
}
