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

use crate::task::{Task, facts_of};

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
        let nf = task.facts.len();
        let no = task.ops.len();
        let mut pre_of = vec![Vec::new(); nf];
        let mut no_pre = Vec::new();
        for (i, o) in task.ops.iter().enumerate() {
            if o.pre.is_empty() {
                no_pre.push(i as u32);
            }
            for &f in &o.pre {
                pre_of[f as usize].push(i as u32);
            }
        }
        let (pre_of_start, pre_of_data) = csr(&pre_of);
        let adds: Vec<Vec<u32>> = task.ops.iter().map(|o| o.add.clone()).collect();
        let (add_start, add_data) = csr(&adds);
        let mut is_goal = vec![false; nf];
        for &g in &task.goal {
            is_goal[g as usize] = true;
        }
        Relaxed {
            pre_count: task.ops.iter().map(|o| o.pre.len() as u32).collect(),
            op_pre: task.ops.iter().map(|o| o.pre.clone()).collect(),
            add_start,
            add_data,
            pre_of_start,
            pre_of_data,
            no_pre,
            goal: task.goal.clone(),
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
        for i in 0..self.no_pre.len() {
            let o = self.no_pre[i] as usize;
            for j in self.add_start[o]..self.add_start[o + 1] {
                let g = self.add_data[j as usize];
                if self.cost[g as usize] > 1 {
                    self.cost[g as usize] = 1;
                    self.supp[g as usize] = o as u32;
                    self.push(g, 1);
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
                    let v = self.acc[o].saturating_add(1);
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
            if applicable {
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
        marked_ops.len() as u32
    }
}
