//! The LM-cut heuristic (Helmert & Domshlak 2009): admissible, and what the
//! strongest optimal planners use.
//!
//! Repeat until h_max of the goal is 0: compute h_max under the current
//! operator costs, remembering each operator's *supporter* (a precondition
//! of maximal h_max); the *goal zone* is what reaches the goal backwards
//! through zero-cost operators via supporters; the *cut* is every operator
//! whose supporter is reachable from the state without entering the goal
//! zone and that has an effect inside it. Add the cut's cheapest cost to
//! h and subtract it from every operator of the cut. Two artificial facts
//! make this uniform: `TRUE` (the precondition of operators without one)
//! and `GOAL` (added by an artificial zero-cost operator needing the goal).
//!
//! Axioms are operators of cost 0 here (negative conditions dropped, as
//! for every operator): a zero-cost operator never enters a cut (its
//! supporter lies in the goal zone), so the cuts stay landmarks of the
//! real operators and h stays admissible.

use crate::task::{Task, facts_of};

const INF: u32 = u32::MAX;

/// LM-cut's precomputed structure and scratch space.
#[derive(Debug, Clone)]
pub struct LmCut {
    nf: usize,
    op_pre: Vec<Vec<u32>>,
    op_eff: Vec<Vec<u32>>,
    base: Vec<u32>,
    pre_of: Vec<Vec<u32>>,
    achievers: Vec<Vec<u32>>,
    cost: Vec<u32>,
    hmax: Vec<u32>,
    unsat: Vec<u32>,
    reached_op: Vec<bool>,
    supp: Vec<u32>,
    goal_zone: Vec<bool>,
    fwd: Vec<bool>,
    in_cut: Vec<bool>,
    buckets: Vec<Vec<u32>>,
}

impl LmCut {
    /// Builds the structure for a task.
    pub fn new(task: &Task) -> LmCut {
        let nf = task.facts.len();
        let t = nf as u32;
        let goal = t + 1;
        let n_ops = task.ops.len() + task.axioms.len() + 1;
        let mut op_pre: Vec<Vec<u32>> = Vec::with_capacity(n_ops);
        let mut op_eff: Vec<Vec<u32>> = Vec::with_capacity(n_ops);
        let mut base = Vec::with_capacity(n_ops);
        for o in &task.ops {
            op_pre.push(if o.pre.is_empty() {
                vec![t]
            } else {
                o.pre.clone()
            });
            op_eff.push(o.add.clone());
            base.push(1);
        }
        for a in &task.axioms {
            op_pre.push(if a.pre.is_empty() {
                vec![t]
            } else {
                a.pre.clone()
            });
            op_eff.push(vec![a.head]);
            base.push(0);
        }
        op_pre.push(if task.goal.is_empty() {
            vec![t]
        } else {
            task.goal.clone()
        });
        op_eff.push(vec![goal]);
        base.push(0);
        let n = nf + 2;
        let mut pre_of = vec![Vec::new(); n];
        let mut achievers = vec![Vec::new(); n];
        for (i, (p, e)) in op_pre.iter().zip(&op_eff).enumerate() {
            for &f in p {
                pre_of[f as usize].push(i as u32);
            }
            for &f in e {
                achievers[f as usize].push(i as u32);
            }
        }
        let no = op_pre.len();
        LmCut {
            nf,
            op_pre,
            op_eff,
            base,
            pre_of,
            achievers,
            cost: vec![0; no],
            hmax: vec![INF; n],
            unsat: vec![0; no],
            reached_op: vec![false; no],
            supp: vec![0; no],
            goal_zone: vec![false; n],
            fwd: vec![false; n],
            in_cut: vec![false; no],
            buckets: Vec::new(),
        }
    }

    fn push(&mut self, f: u32, c: u32) {
        let c = c as usize;
        if self.buckets.len() <= c {
            self.buckets.resize_with(c + 1, Vec::new);
        }
        self.buckets[c].push(f);
    }

    fn compute_hmax(&mut self, state: &[u64]) {
        self.hmax.fill(INF);
        self.reached_op.fill(false);
        for (u, p) in self.unsat.iter_mut().zip(&self.op_pre) {
            *u = p.len() as u32;
        }
        for b in &mut self.buckets {
            b.clear();
        }
        let t = self.nf as u32;
        self.hmax[t as usize] = 0;
        self.push(t, 0);
        for f in facts_of(state) {
            self.hmax[f as usize] = 0;
            self.push(f, 0);
        }
        // No early exit at the goal: the cut must see every operator with a
        // finite h_max, or it is not a landmark (and h not admissible).
        let mut c = 0usize;
        while c < self.buckets.len() {
            let Some(f) = self.buckets[c].pop() else {
                c += 1;
                continue;
            };
            if self.hmax[f as usize] as usize != c {
                continue;
            }
            for k in 0..self.pre_of[f as usize].len() {
                let o = self.pre_of[f as usize][k] as usize;
                self.unsat[o] -= 1;
                if self.unsat[o] == 0 {
                    self.reached_op[o] = true;
                    self.supp[o] = f;
                    let v = c as u32 + self.cost[o];
                    for j in 0..self.op_eff[o].len() {
                        let e = self.op_eff[o][j];
                        if v < self.hmax[e as usize] {
                            self.hmax[e as usize] = v;
                            self.push(e, v);
                        }
                    }
                }
            }
        }
    }

    /// The heuristic value of a state; `None` for a dead end.
    pub fn eval(&mut self, state: &[u64]) -> Option<u32> {
        self.cost.copy_from_slice(&self.base);
        let goal = self.nf + 1;
        let mut h = 0u32;
        let mut stack: Vec<u32> = Vec::new();
        let mut cut: Vec<u32> = Vec::new();
        loop {
            self.compute_hmax(state);
            match self.hmax[goal] {
                INF => return None,
                0 => return Some(h),
                _ => {}
            }
            // Goal zone.
            self.goal_zone.fill(false);
            self.goal_zone[goal] = true;
            stack.clear();
            stack.push(goal as u32);
            while let Some(f) = stack.pop() {
                for k in 0..self.achievers[f as usize].len() {
                    let o = self.achievers[f as usize][k] as usize;
                    if self.reached_op[o] && self.cost[o] == 0 {
                        let s = self.supp[o] as usize;
                        if !self.goal_zone[s] {
                            self.goal_zone[s] = true;
                            stack.push(s as u32);
                        }
                    }
                }
            }
            // Forward from the state, stopping at the goal zone.
            self.fwd.fill(false);
            stack.clear();
            let t = self.nf as u32;
            self.fwd[t as usize] = true;
            stack.push(t);
            for f in facts_of(state) {
                self.fwd[f as usize] = true;
                stack.push(f);
            }
            cut.clear();
            while let Some(f) = stack.pop() {
                for k in 0..self.pre_of[f as usize].len() {
                    let o = self.pre_of[f as usize][k] as usize;
                    if !self.reached_op[o] || self.supp[o] != f {
                        continue;
                    }
                    for j in 0..self.op_eff[o].len() {
                        let e = self.op_eff[o][j] as usize;
                        if self.goal_zone[e] {
                            if !self.in_cut[o] {
                                self.in_cut[o] = true;
                                cut.push(o as u32);
                            }
                        } else if !self.fwd[e] {
                            self.fwd[e] = true;
                            stack.push(e as u32);
                        }
                    }
                }
            }
            let m = cut
                .iter()
                .map(|&o| self.cost[o as usize])
                .min()
                .unwrap_or(0);
            for &o in &cut {
                self.in_cut[o as usize] = false;
                self.cost[o as usize] -= m;
            }
            if m == 0 {
                // Cannot happen with a correct cut; stop rather than loop.
                return Some(h.max(self.hmax[goal]));
            }
            h += m;
        }
    }
}
