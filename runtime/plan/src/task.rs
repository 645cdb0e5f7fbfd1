//! The ground planning task: facts, operators and bitset states.
//!
//! Produced by [`crate::ground`] from an [`faber_compiler::ir::Domain`] and
//! one of its problems. Only *fluent* facts (atoms some action adds or
//! deletes, and that are reachable) get an index; static facts were checked
//! during grounding and are gone. A state is a bitset over fact indices,
//! `words` `u64`s long. Operators name their schema by index and their
//! objects by symbol, as the [`Step`]s of a plan do.

use crate::step::Step;
use faber_compiler::ir::Symbol;

/// A ground operator: an action schema with its parameters bound.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Operator {
    /// Index of the action schema in [`faber_compiler::ir::Domain::actions`].
    pub schema: usize,
    /// The objects bound to the schema's parameters.
    pub args: Vec<Symbol>,
    /// Fluent facts that must hold (sorted, no duplicates).
    pub pre: Vec<u32>,
    /// Fluent facts that must not hold.
    pub pre_neg: Vec<u32>,
    /// Facts made true.
    pub add: Vec<u32>,
    /// Facts made false (none of them also in `add`).
    pub del: Vec<u32>,
}

impl Operator {
    /// The plan step this operator takes.
    pub fn step(&self) -> Step {
        Step {
            schema: self.schema,
            args: self.args.clone(),
        }
    }
}

/// A ground STRIPS task with unit action costs.
#[derive(Debug, Clone, Default)]
pub struct Task {
    /// Display names of fluent facts (`on(a, b)`).
    pub facts: Vec<String>,
    /// Operators, in a deterministic order (schema, then argument order).
    pub ops: Vec<Operator>,
    /// The initial state.
    pub init: Vec<u64>,
    /// Facts the goal needs true.
    pub goal: Vec<u32>,
    /// Facts the goal needs false.
    pub goal_neg: Vec<u32>,
    /// Length of a state in words.
    pub words: usize,
    /// Set when grounding already shows that no plan exists, with the reason.
    pub unsolvable: Option<String>,
}

/// True when fact `f` holds in `state`.
#[inline]
pub fn has(state: &[u64], f: u32) -> bool {
    state[(f >> 6) as usize] >> (f & 63) & 1 == 1
}

/// Makes fact `f` true.
#[inline]
pub fn set(state: &mut [u64], f: u32) {
    state[(f >> 6) as usize] |= 1 << (f & 63);
}

/// Makes fact `f` false.
#[inline]
pub fn clear(state: &mut [u64], f: u32) {
    state[(f >> 6) as usize] &= !(1 << (f & 63));
}

/// The facts true in a state, in increasing order.
pub fn facts_of(state: &[u64]) -> impl Iterator<Item = u32> + '_ {
    state.iter().enumerate().flat_map(|(w, &bits)| {
        let mut b = bits;
        std::iter::from_fn(move || {
            if b == 0 {
                return None;
            }
            let t = b.trailing_zeros();
            b &= b - 1;
            Some((w as u32) * 64 + t)
        })
    })
}

impl Task {
    /// True when the operator applies in the state.
    #[inline]
    pub fn applicable(&self, op: &Operator, state: &[u64]) -> bool {
        op.pre.iter().all(|&f| has(state, f)) && !op.pre_neg.iter().any(|&f| has(state, f))
    }

    /// Applies an operator (delete, then add) in place.
    #[inline]
    pub fn apply(&self, op: &Operator, state: &mut [u64]) {
        for &f in &op.del {
            clear(state, f);
        }
        for &f in &op.add {
            set(state, f);
        }
    }

    /// True when the state satisfies the goal.
    pub fn is_goal(&self, state: &[u64]) -> bool {
        self.goal.iter().all(|&f| has(state, f)) && !self.goal_neg.iter().any(|&f| has(state, f))
    }

    /// The steps of a plan of operator indices (as the search returns it).
    pub fn steps(&self, ops: &[u32]) -> Vec<Step> {
        ops.iter().map(|&o| self.ops[o as usize].step()).collect()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn bitset_helpers_agree() {
        let mut s = vec![0u64; 2];
        set(&mut s, 3);
        set(&mut s, 70);
        assert!(has(&s, 3) && has(&s, 70) && !has(&s, 4));
        assert_eq!(facts_of(&s).collect::<Vec<_>>(), vec![3, 70]);
        clear(&mut s, 3);
        assert_eq!(facts_of(&s).collect::<Vec<_>>(), vec![70]);
    }
}
