//! The ground planning task: facts, operators and bitset states.
//!
//! Produced by [`crate::ground()`] from an [`faber_compiler::ir::Domain`] and
//! one of its problems. Only *fluent* facts (atoms some action adds or
//! deletes, and that are reachable) and *derived* facts (reachable atoms of
//! predicates defined by rules) get an index; static facts were checked
//! during grounding and are gone. A state is a bitset over fact indices,
//! `words` `u64`s long. Operators name their schema by index and their
//! objects by symbol, as the [`Step`]s of a plan do.
//!
//! Derived facts are never set by operators: [`Task::derive`] computes
//! them from the fluent facts of a state with the ground [`Axiom`]s, layer
//! by layer (a negative condition only reads facts of lower layers, or
//! fluents), as Fast Downward's axiom evaluator does. [`Task::apply`] and
//! the initial state include them, so a state is always complete.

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
    /// True when an effect is a fact some axiom reads: only then can
    /// applying it change the derived facts.
    pub derives: bool,
    /// Conditional effects left after grounding (most are split into
    /// operators of their own: see [`crate::ground()`]); each fires when its
    /// condition holds in the state the operator is applied in.
    pub effects: Vec<Effect>,
}

/// A ground conditional effect of an [`Operator`].
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Effect {
    /// Facts that must hold for it to fire (sorted).
    pub pre: Vec<u32>,
    /// Facts that must not hold for it to fire (sorted).
    pub pre_neg: Vec<u32>,
    /// Facts it makes true.
    pub add: Vec<u32>,
    /// Facts it makes false (an add of the operator or of another fired
    /// effect wins).
    pub del: Vec<u32>,
}

/// The layer of the relaxation-only axioms that stand for conditional
/// effects in the heuristics (`pre` the operator's and the effect's
/// conditions, `head` one fact it adds): [`Task::derive`] never fires them.
pub const RELAXED_EFFECT: u32 = u32::MAX;

impl Operator {
    /// The plan step this operator takes.
    pub fn step(&self) -> Step {
        Step {
            schema: self.schema,
            args: self.args.clone(),
        }
    }
}

/// A ground rule: `head` holds when every `pre` fact holds and no
/// `pre_neg` fact does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Axiom {
    /// The derived fact.
    pub head: u32,
    /// Facts that must hold (sorted, no duplicates).
    pub pre: Vec<u32>,
    /// Facts that must not hold (fluents, or derived facts of lower layers).
    pub pre_neg: Vec<u32>,
    /// The stratum of the head's predicate.
    pub layer: u32,
}

/// Working space of [`Task::derive`], kept by the caller so that deriving
/// a state allocates nothing.
#[derive(Debug, Clone, Default)]
pub struct DeriveScratch {
    /// Per axiom: its unsatisfied positive conditions, `u32::MAX` when a
    /// negative condition fails.
    unsat: Vec<u32>,
    /// Derived facts set and not yet propagated.
    queue: Vec<u32>,
    /// Conditional effects that fire, while applying an operator.
    fired: Vec<u32>,
}

/// A ground task with unit action costs: STRIPS operators (a few with
/// conditional effects) and axioms.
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
    /// Ground rules of derived predicates, sorted by layer.
    pub axioms: Vec<Axiom>,
    /// The derived facts (cleared, then recomputed, in every state).
    pub derived: Vec<u32>,
    /// For each fact, the axioms with it among their `pre` (empty when
    /// there are no axioms).
    pub pre_axioms: Vec<Vec<u32>>,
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

    /// Applies an operator (delete, then add) in place, then recomputes
    /// the derived facts (with `scratch`, reused across calls).
    #[inline]
    pub fn apply(&self, op: &Operator, state: &mut [u64], scratch: &mut DeriveScratch) {
        if !op.effects.is_empty() {
            // Conditions read the state before the step; deletes go first.
            scratch.fired.clear();
            for (i, e) in op.effects.iter().enumerate() {
                if e.pre.iter().all(|&f| has(state, f)) && !e.pre_neg.iter().any(|&f| has(state, f))
                {
                    scratch.fired.push(i as u32);
                }
            }
            for &i in &scratch.fired {
                for &f in &op.effects[i as usize].del {
                    clear(state, f);
                }
            }
        }
        for &f in &op.del {
            clear(state, f);
        }
        for &f in &op.add {
            set(state, f);
        }
        for &i in &scratch.fired {
            for &f in &op.effects[i as usize].add {
                set(state, f);
            }
        }
        scratch.fired.clear();
        if op.derives {
            self.derive(state, scratch);
        }
    }

    /// Recomputes the derived facts of a state from its other facts: the
    /// least fixpoint of each layer's axioms in turn, by counting each
    /// axiom's unsatisfied positive conditions (so each axiom fires once).
    /// `scratch` is working space only: one per search, not one per state.
    pub fn derive(&self, state: &mut [u64], scratch: &mut DeriveScratch) {
        if self.axioms.is_empty() {
            return;
        }
        for &f in &self.derived {
            clear(state, f);
        }
        // Every entry of a layer is written (counted) before it is read.
        let DeriveScratch { unsat, queue, .. } = scratch;
        unsat.resize(self.axioms.len(), 0);
        queue.clear();
        let mut start = 0;
        while start < self.axioms.len() {
            let layer = self.axioms[start].layer;
            if layer == RELAXED_EFFECT {
                break;
            }
            let end = start
                + self.axioms[start..]
                    .iter()
                    .take_while(|a| a.layer == layer)
                    .count();
            // Count first, then fire: a head set while counting would be
            // counted as true by later axioms and decremented again.
            for (i, a) in self.axioms.iter().enumerate().take(end).skip(start) {
                unsat[i] = if a.pre_neg.iter().any(|&f| has(state, f)) {
                    u32::MAX
                } else {
                    a.pre.iter().filter(|&&f| !has(state, f)).count() as u32
                };
            }
            for (i, a) in self.axioms.iter().enumerate().take(end).skip(start) {
                if unsat[i] == 0 && !has(state, a.head) {
                    set(state, a.head);
                    queue.push(a.head);
                }
            }
            while let Some(f) = queue.pop() {
                for &i in &self.pre_axioms[f as usize] {
                    let i = i as usize;
                    if i < start || i >= end || unsat[i] == u32::MAX || unsat[i] == 0 {
                        continue;
                    }
                    unsat[i] -= 1;
                    let h = self.axioms[i].head;
                    if unsat[i] == 0 && !has(state, h) {
                        set(state, h);
                        queue.push(h);
                    }
                }
            }
            start = end;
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
    fn derive_computes_a_transitive_closure_and_a_negation_on_a_lower_layer() {
        // facts: 0 e(a,b), 1 e(b,c), 2 r(a,b), 3 r(b,c), 4 r(a,c), 5 q (= not r(a,c))
        let ax = |head, pre: &[u32], pre_neg: &[u32], layer| Axiom {
            head,
            pre: pre.to_vec(),
            pre_neg: pre_neg.to_vec(),
            layer,
        };
        // The rule reading derived facts comes first, so that counting
        // cannot see facts fired while counting.
        let axioms = vec![
            ax(4, &[2, 3], &[], 0),
            ax(2, &[0], &[], 0),
            ax(3, &[1], &[], 0),
            ax(5, &[], &[4], 1),
        ];
        let mut pre_axioms = vec![Vec::new(); 6];
        for (i, a) in axioms.iter().enumerate() {
            for &f in &a.pre {
                pre_axioms[f as usize].push(i as u32);
            }
        }
        let task = Task {
            facts: vec![String::new(); 6],
            words: 1,
            axioms,
            derived: vec![2, 3, 4, 5],
            pre_axioms,
            ..Task::default()
        };
        let mut s = vec![0u64];
        set(&mut s, 0);
        set(&mut s, 1);
        set(&mut s, 5);
        task.derive(&mut s, &mut DeriveScratch::default());
        assert_eq!(facts_of(&s).collect::<Vec<_>>(), vec![0, 1, 2, 3, 4]);
        clear(&mut s, 1);
        task.derive(&mut s, &mut DeriveScratch::default());
        assert_eq!(facts_of(&s).collect::<Vec<_>>(), vec![0, 2, 5]);
    }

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
