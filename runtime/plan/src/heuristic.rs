//! Delete-relaxation heuristics: h_max, h_add and h_FF.
//!
//! One generalised Dijkstra over facts (a bucket queue, since costs are
//! integers): an operator fires when its last precondition is popped, with
//! cost 1 plus the sum (h_add, and h_FF's best supporters) or the maximum
//! (h_max) of its preconditions' costs. The exploration stops once every
//! goal fact has been popped. h_FF then extracts a relaxed plan from the
//! h_add best supporters and counts its operators; those of its operators
//! that apply in the state are the *helpful actions* (preferred operators).
//! Negative conditions are ignored (the relaxation drops them).
//!
//! Axioms take part as operators of cost 0, as Fast Downward relaxes them.
//! A derived fact `f` that some condition or goal needs false gets a
//! relaxed fact "not f" of its own (true where `f` is false in the state),
//! reached by a *negated axiom* of cost 0 once every rule of `f` is
//! falsified: a rule whose only way to be false is one negative condition
//! `not q` needs `q`; a rule with a positive condition, or with several
//! negative ones, is taken as falsified for free (relaxing further); a rule
//! with no condition at all makes "not f" unreachable. This is how a
//! derived `blocked` (no transition of a process enabled) costs the steps
//! that block each transition, where dropping the negation would make it
//! free. Negative conditions on fluents are still dropped. Strata make the
//! induction go through: every literal true in a state a plan reaches is
//! relaxed-reachable within as many steps, so h_max stays admissible and a
//! dead end found is one. Axioms count in no relaxed plan and are never
//! helpful.

use crate::task::{Task, facts_of, has};

/// A negated axiom: the facts it needs, and the "not f" fact it reaches.
type NegatedAxiom = (Vec<u32>, u32);

/// The derived facts some condition or goal needs false, each with the
/// index of its relaxed "not f" fact (after the task's facts), and the
/// negated axioms `(pre, not f)` that reach those (see the module doc).
fn negated_axioms(task: &Task) -> (Vec<(u32, u32)>, Vec<NegatedAxiom>) {
    let mut is_derived = vec![false; task.facts.len()];
    for &f in &task.derived {
        is_derived[f as usize] = true;
    }
    let mut needed: Vec<u32> = task
        .ops
        .iter()
        .flat_map(|o| &o.pre_neg)
        .chain(task.axioms.iter().flat_map(|a| &a.pre_neg))
        .chain(&task.goal_neg)
        .copied()
        .filter(|&f| is_derived[f as usize])
        .collect();
    needed.sort_unstable();
    needed.dedup();
    let nf = task.facts.len() as u32;
    let negated: Vec<(u32, u32)> = needed
        .iter()
        .enumerate()
        .map(|(i, &f)| (f, nf + i as u32))
        .collect();
    // The rules of each needed fact, in one pass over the axioms.
    let mut rules: Vec<Vec<&crate::task::Axiom>> = vec![Vec::new(); needed.len()];
    for a in &task.axioms {
        if let Ok(i) = needed.binary_search(&a.head) {
            rules[i].push(a);
        }
    }
    let mut out = Vec::new();
    for (&(_, n), rules) in negated.iter().zip(&rules) {
        let mut pre = Vec::new();
        let mut possible = true;
        for a in rules {
            match (a.pre.as_slice(), a.pre_neg.as_slice()) {
                ([], []) => possible = false,
                ([], [q]) => pre.push(*q),
                _ => {}
            }
        }
        if possible {
            pre.sort_unstable();
            pre.dedup();
            out.push((pre, n));
        }
    }
    (negated, out)
}

/// Which relaxation heuristic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// h_max: admissible, weak.
    Max,
    /// h_add: sum of fact costs, not admissible.
    Add,
    /// h_FF: length of a relaxed plan, not admissible.
    Ff,
}

const INF: u32 = u32::MAX;

/// Lists of lists as offsets and one flat array (compressed sparse rows).
fn csr(lists: &[Vec<u32>]) -> (Vec<u32>, Vec<u32>) {
    let mut start = Vec::with_capacity(lists.len() + 1);
    let mut data = Vec::new();
    start.push(0);
    for l in lists {
        data.extend_from_slice(l);
        start.push(data.len() as u32);
    }
    (start, data)
}

/// Precomputed structure and scratch space for relaxed exploration.
#[derive(Debug, Clone)]
pub struct Relaxed {
    /// Relaxed operators `0..ops` are the task's operators, the rest its
    /// axioms and negated axioms.
    ops: usize,
    /// `(f, n)`: relaxed fact `n` is "derived fact `f` is false".
    negated: Vec<(u32, u32)>,
    /// Cost of each relaxed operator: 1, or 0 for an axiom.
    op_cost: Vec<u32>,
    pre_count: Vec<u32>,
    op_pre: Vec<Vec<u32>>,
    /// Add effects of operator `o`: `add_data[add_start[o]..add_start[o + 1]]`.
    add_start: Vec<u32>,
    add_data: Vec<u32>,
    /// Operators with fact `f` as precondition: `pre_of_data[pre_of_start[f]..pre_of_start[f + 1]]`.
    pre_of_start: Vec<u32>,
    pre_of_data: Vec<u32>,
    no_pre: Vec<u32>,
    goal: Vec<u32>,
    is_goal: Vec<bool>,
    cost: Vec<u32>,
    unsat: Vec<u32>,
    acc: Vec<u32>,
    supp: Vec<u32>,
    buckets: Vec<Vec<u32>>,
    marked: Vec<bool>,
    fact_seen: Vec<bool>,
    helpful: Vec<u32>,
}

impl Relaxed {
    /// Builds the structure for a task.
    pub fn new(task: &Task) -> Relaxed {
        let (negated, neg_axioms) = negated_axioms(task);
        let nf = task.facts.len() + negated.len();
        // `negated` is sorted by derived fact.
        let neg_of = |f: &u32| {
            negated
                .binary_search_by_key(f, |&(g, _)| g)
                .ok()
                .map(|i| negated[i].1)
        };
        let with_negated = |pre: &[u32], pre_neg: &[u32]| -> Vec<u32> {
            let mut v = pre.to_vec();
            v.extend(pre_neg.iter().filter_map(neg_of));
            v
        };
        let pres: Vec<Vec<u32>> = task
            .ops
            .iter()
            .map(|o| with_negated(&o.pre, &o.pre_neg))
            .chain(task.axioms.iter().map(|a| with_negated(&a.pre, &a.pre_neg)))
            .chain(neg_axioms.iter().map(|(pre, _)| pre.clone()))
            .collect();
        let no = pres.len();
        let mut pre_of = vec![Vec::new(); nf];
        let mut no_pre = Vec::new();
        for (i, pre) in pres.iter().enumerate() {
            if pre.is_empty() {
                no_pre.push(i as u32);
            }
            for &f in pre {
                pre_of[f as usize].push(i as u32);
            }
        }
        let (pre_of_start, pre_of_data) = csr(&pre_of);
        let adds: Vec<Vec<u32>> = task
            .ops
            .iter()
            .map(|o| o.add.clone())
            .chain(task.axioms.iter().map(|a| vec![a.head]))
            .chain(neg_axioms.iter().map(|(_, head)| vec![*head]))
            .collect();
        let (add_start, add_data) = csr(&adds);
        let goal: Vec<u32> = task
            .goal
            .iter()
            .copied()
            .chain(task.goal_neg.iter().filter_map(neg_of))
            .collect();
        let mut is_goal = vec![false; nf];
        for &g in &goal {
            is_goal[g as usize] = true;
        }
        Relaxed {
            ops: task.ops.len(),
            negated,
            op_cost: (0..no).map(|i| u32::from(i < task.ops.len())).collect(),
            pre_count: pres.iter().map(|p| p.len() as u32).collect(),
            op_pre: pres,
            add_start,
            add_data,
            pre_of_start,
            pre_of_data,
            no_pre,
            goal,
            is_goal,
            cost: vec![INF; nf],
            unsat: vec![0; no],
            acc: vec![0; no],
            supp: vec![u32::MAX; nf],
            buckets: Vec::new(),
            marked: vec![false; no],
            fact_seen: vec![false; nf],
            helpful: Vec::new(),
        }
    }

    /// The helpful actions of the last h_FF evaluation, in increasing order.
    pub fn helpful(&self) -> &[u32] {
        &self.helpful
    }

    fn push(&mut self, f: u32, c: u32) {
        let c = c as usize;
        if self.buckets.len() <= c {
            self.buckets.resize_with(c + 1, Vec::new);
        }
        self.buckets[c].push(f);
    }

    /// The heuristic value of a state; `None` for a dead end (some goal
    /// fact is unreachable even relaxed).
    pub fn eval(&mut self, state: &[u64], kind: Kind) -> Option<u32> {
        self.cost.fill(INF);
        self.acc.fill(0);
        self.unsat.copy_from_slice(&self.pre_count);
        for b in &mut self.buckets {
            b.clear();
        }
        self.helpful.clear();
        let mut pending = 0usize;
        for f in facts_of(state) {
            self.cost[f as usize] = 0;
            self.push(f, 0);
            pending += 1;
        }
        for i in 0..self.negated.len() {
            let (f, n) = self.negated[i];
            if !has(state, f) {
                self.cost[n as usize] = 0;
                self.push(n, 0);
                pending += 1;
            }
        }
        for i in 0..self.no_pre.len() {
            let o = self.no_pre[i] as usize;
            let v = self.op_cost[o];
            for j in self.add_start[o]..self.add_start[o + 1] {
                let g = self.add_data[j as usize];
                if self.cost[g as usize] > v {
                    self.cost[g as usize] = v;
                    self.supp[g as usize] = o as u32;
                    self.push(g, v);
                    pending += 1;
                }
            }
        }
        let mut goals_left = self.goal.len();
        let max = kind == Kind::Max;
        let mut c = 0usize;
        while pending > 0 && goals_left > 0 {
            if c >= self.buckets.len() {
                break;
            }
            let Some(f) = self.buckets[c].pop() else {
                c += 1;
                continue;
            };
            pending -= 1;
            let f = f as usize;
            if self.cost[f] as usize != c {
                continue;
            }
            if self.is_goal[f] {
                goals_left -= 1;
                if goals_left == 0 {
                    break;
                }
            }
            let fc = c as u32;
            let (a, b) = (
                self.pre_of_start[f] as usize,
                self.pre_of_start[f + 1] as usize,
            );
            for k in a..b {
                let o = self.pre_of_data[k] as usize;
                let acc = &mut self.acc[o];
                *acc = if max {
                    (*acc).max(fc)
                } else {
                    acc.saturating_add(fc)
                };
                let unsat = &mut self.unsat[o];
                *unsat -= 1;
                if *unsat == 0 {
                    let v = self.acc[o].saturating_add(self.op_cost[o]);
                    let (x, y) = (self.add_start[o] as usize, self.add_start[o + 1] as usize);
                    for j in x..y {
                        let g = self.add_data[j] as usize;
                        if v < self.cost[g] {
                            self.cost[g] = v;
                            self.supp[g] = o as u32;
                            self.push(g as u32, v);
                            pending += 1;
                        }
                    }
                }
            }
        }
        let mut h = 0u32;
        for &g in &self.goal {
            let cg = self.cost[g as usize];
            if cg == INF {
                return None;
            }
            h = match kind {
                Kind::Max => h.max(cg),
                Kind::Add | Kind::Ff => h.saturating_add(cg),
            };
        }
        if kind == Kind::Ff {
            h = self.relaxed_plan();
        }
        Some(h)
    }

    fn relaxed_plan(&mut self) -> u32 {
        let mut stack: Vec<u32> = Vec::new();
        let mut marked_ops: Vec<u32> = Vec::new();
        let mut seen_facts: Vec<u32> = Vec::new();
        for &g in &self.goal {
            if self.cost[g as usize] > 0 && !self.fact_seen[g as usize] {
                self.fact_seen[g as usize] = true;
                seen_facts.push(g);
                stack.push(g);
            }
        }
        while let Some(f) = stack.pop() {
            let o = self.supp[f as usize];
            if o == u32::MAX || self.marked[o as usize] {
                continue;
            }
            self.marked[o as usize] = true;
            marked_ops.push(o);
            let mut applicable = true;
            for k in 0..self.op_pre[o as usize].len() {
                let p = self.op_pre[o as usize][k];
                if self.cost[p as usize] > 0 {
                    applicable = false;
                    if !self.fact_seen[p as usize] {
                        self.fact_seen[p as usize] = true;
                        seen_facts.push(p);
                        stack.push(p);
                    }
                }
            }
            if applicable && (o as usize) < self.ops {
                self.helpful.push(o);
            }
        }
        for &o in &marked_ops {
            self.marked[o as usize] = false;
        }
        for &f in &seen_facts {
            self.fact_seen[f as usize] = false;
        }
        self.helpful.sort_unstable();
        marked_ops
            .iter()
            .filter(|&&o| (o as usize) < self.ops)
            .count() as u32
    }
}
