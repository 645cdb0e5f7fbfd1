//! Heuristic forward search over a ground [`Task`]: GBFS and A*.
//!
//! States live in one flat arena of `u64` words and are deduplicated by an
//! open-addressing hash table over arena slices, so a node costs its state
//! plus a few words. Tie-breaking is deterministic: GBFS orders by `h`, then
//! helpful actions first (h_FF), then first generated; A* by `f`, then `h`,
//! then last generated. GBFS tests for the goal when a state is generated,
//! A* when it is expanded (so its plans are optimal with an admissible
//! heuristic). A* reopens a state reached again more cheaply.
//!
//! The search ends with a plan ([`Outcome::Solved`], operator indices),
//! with [`Outcome::Unsolvable`] when the reachable space (less proven dead
//! ends) is exhausted, or with [`Outcome::Limit`] naming the limit that was
//! hit: these are different answers and are reported differently.

use crate::heuristic::{Kind, Relaxed};
use crate::lmcut::LmCut;
use crate::step::Step;
use crate::task::{DeriveScratch, Task, facts_of};
use std::cmp::Reverse;
use std::collections::BinaryHeap;
use std::time::{Duration, Instant};

/// The search algorithm.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Algorithm {
    /// Greedy best-first search (fast, plans not optimal).
    Gbfs,
    /// A* (optimal with an admissible heuristic: h_max or LM-cut).
    Astar,
}

/// The heuristic.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Heuristic {
    /// h_FF (relaxed plan length).
    Ff,
    /// h_add.
    Add,
    /// h_max (admissible).
    Max,
    /// LM-cut (admissible).
    LmCut,
    /// 0 everywhere (uninformed; admissible).
    Blind,
}

impl Heuristic {
    /// True when A* with it returns optimal plans.
    pub fn admissible(self) -> bool {
        matches!(self, Heuristic::Max | Heuristic::LmCut | Heuristic::Blind)
    }

    /// Its short name (`ff`, `add`, `max`, `lmcut`, `blind`).
    pub fn name(self) -> &'static str {
        match self {
            Heuristic::Ff => "ff",
            Heuristic::Add => "add",
            Heuristic::Max => "max",
            Heuristic::LmCut => "lmcut",
            Heuristic::Blind => "blind",
        }
    }
}

/// Resource limits of one search.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Limits {
    /// Wall-clock time for the search.
    pub time: Option<Duration>,
    /// Node expansions.
    pub expansions: Option<u64>,
    /// Memory for states and open lists, in bytes (an estimate).
    pub memory: Option<u64>,
}

/// Which limit ended a search.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// The time limit.
    Time(Duration),
    /// The expansion limit.
    Expansions(u64),
    /// The memory limit, in bytes.
    Memory(u64),
}

/// Which limit, and that it ended the search: `expansion limit of 10
/// reached before a plan was found`.
impl std::fmt::Display for Limit {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Limit::Time(d) => write!(f, "time limit of {:.1} s", d.as_secs_f64()),
            Limit::Expansions(n) => write!(f, "expansion limit of {n}"),
            Limit::Memory(b) => write!(f, "memory limit of {} MiB", b / (1 << 20)),
        }?;
        f.write_str(" reached before a plan was found")
    }
}

/// How planning ended. The search answers with operator indices into
/// [`Task::ops`] (`Outcome<Vec<u32>>`); [`crate::plan`] with [`Step`]s.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Outcome<P = Vec<Step>> {
    /// A plan.
    Solved(P),
    /// No plan exists (the search space is exhausted, or grounding showed
    /// it); why, in words.
    Unsolvable(String),
    /// A limit was hit; whether a plan exists is unknown.
    Limit(Limit),
}

impl<P> Outcome<P> {
    /// The plan, when there is one.
    pub fn plan(&self) -> Option<&P> {
        match self {
            Outcome::Solved(p) => Some(p),
            _ => None,
        }
    }

    /// The same outcome with the plan mapped.
    pub fn map<Q>(self, f: impl FnOnce(P) -> Q) -> Outcome<Q> {
        match self {
            Outcome::Solved(p) => Outcome::Solved(f(p)),
            Outcome::Unsolvable(why) => Outcome::Unsolvable(why),
            Outcome::Limit(l) => Outcome::Limit(l),
        }
    }

    /// Why there is no plan, in words (`no plan exists: …`, or the limit
    /// hit); `None` when solved.
    pub fn reason(&self) -> Option<String> {
        match self {
            Outcome::Solved(_) => None,
            Outcome::Unsolvable(why) => Some(format!("no plan exists: {why}")),
            Outcome::Limit(l) => Some(l.to_string()),
        }
    }
}

/// What the search did.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub struct Stats {
    /// States expanded.
    pub expanded: u64,
    /// Successor states generated (duplicates included).
    pub generated: u64,
    /// Heuristic evaluations.
    pub evaluated: u64,
    /// States reopened by A*.
    pub reopened: u64,
    /// States the heuristic proved dead ends.
    pub dead_ends: u64,
    /// Distinct states stored.
    pub states: u64,
    /// h of the initial state (`None` for a dead end).
    pub initial_h: Option<u32>,
    /// Search time (grounding excluded), in microseconds.
    pub micros: u64,
}

enum Eval {
    Relaxed(Relaxed, Kind),
    LmCut(LmCut),
    Blind,
}

impl Eval {
    fn new(task: &Task, h: Heuristic) -> Eval {
        match h {
            Heuristic::Ff => Eval::Relaxed(Relaxed::new(task), Kind::Ff),
            Heuristic::Add => Eval::Relaxed(Relaxed::new(task), Kind::Add),
            Heuristic::Max => Eval::Relaxed(Relaxed::new(task), Kind::Max),
            Heuristic::LmCut => Eval::LmCut(LmCut::new(task)),
            Heuristic::Blind => Eval::Blind,
        }
    }

    fn eval(&mut self, state: &[u64]) -> Option<u32> {
        match self {
            Eval::Relaxed(r, k) => r.eval(state, *k),
            Eval::LmCut(l) => l.eval(state),
            Eval::Blind => Some(0),
        }
    }

    fn helpful(&self) -> &[u32] {
        match self {
            Eval::Relaxed(r, Kind::Ff) => r.helpful(),
            _ => &[],
        }
    }
}

/// Computes a state's applicable operators quickly: each operator is filed
/// under one of its preconditions (the one shared by fewest operators).
struct Successors {
    by_fact: Vec<Vec<u32>>,
    always: Vec<u32>,
}

impl Successors {
    fn new(task: &Task) -> Successors {
        let mut count = vec![0u32; task.facts.len()];
        for o in &task.ops {
            for &f in &o.pre {
                count[f as usize] += 1;
            }
        }
        let mut by_fact = vec![Vec::new(); task.facts.len()];
        let mut always = Vec::new();
        for (i, o) in task.ops.iter().enumerate() {
            match o.pre.iter().min_by_key(|&&f| (count[f as usize], f)) {
                Some(&f) => by_fact[f as usize].push(i as u32),
                None => always.push(i as u32),
            }
        }
        Successors { by_fact, always }
    }

    fn applicable(&self, task: &Task, state: &[u64], out: &mut Vec<u32>) {
        out.clear();
        for &o in &self.always {
            if task.applicable(&task.ops[o as usize], state) {
                out.push(o);
            }
        }
        for f in facts_of(state) {
            for &o in &self.by_fact[f as usize] {
                if task.applicable(&task.ops[o as usize], state) {
                    out.push(o);
                }
            }
        }
        out.sort_unstable();
    }
}

/// States in one arena, deduplicated by an open-addressing table.
struct StateStore {
    words: usize,
    data: Vec<u64>,
    table: Vec<u32>,
    len: usize,
}

fn hash(s: &[u64]) -> u64 {
    let mut h: u64 = 0xcbf2_9ce4_8422_2325;
    for &w in s {
        h = (h.rotate_left(5) ^ w).wrapping_mul(0x517c_c1b7_2722_0a95);
    }
    h ^ (h >> 29)
}

impl StateStore {
    fn new(words: usize) -> StateStore {
        StateStore {
            words,
            data: Vec::new(),
            table: vec![u32::MAX; 1024],
            len: 0,
        }
    }

    fn get(&self, id: u32) -> &[u64] {
        let i = id as usize * self.words;
        &self.data[i..i + self.words]
    }

    /// The id of the state, and whether it is new.
    fn insert(&mut self, s: &[u64]) -> (u32, bool) {
        if (self.len + 1) * 2 > self.table.len() {
            self.grow();
        }
        let mask = self.table.len() - 1;
        let mut i = hash(s) as usize & mask;
        loop {
            let slot = self.table[i];
            if slot == u32::MAX {
                let id = self.len as u32;
                self.data.extend_from_slice(s);
                self.table[i] = id;
                self.len += 1;
                return (id, true);
            }
            if self.get(slot) == s {
                return (slot, false);
            }
            i = (i + 1) & mask;
        }
    }

    fn grow(&mut self) {
        let n = self.table.len() * 2;
        let mut table = vec![u32::MAX; n];
        for id in 0..self.len as u32 {
            let mut i = hash(self.get(id)) as usize & (n - 1);
            while table[i] != u32::MAX {
                i = (i + 1) & (n - 1);
            }
            table[i] = id;
        }
        self.table = table;
    }

    fn bytes(&self) -> u64 {
        (self.data.capacity() * 8 + self.table.len() * 4) as u64
    }
}

#[derive(Clone, Copy)]
struct Node {
    parent: u32,
    op: u32,
    g: u32,
    h: u32,
    closed: bool,
}

/// Searches for a plan.
pub fn search(
    task: &Task,
    algo: Algorithm,
    h: Heuristic,
    limits: Limits,
) -> (Outcome<Vec<u32>>, Stats) {
    let start = Instant::now();
    let mut stats = Stats::default();
    let out = run(task, algo, h, limits, start, &mut stats);
    stats.micros = start.elapsed().as_micros() as u64;
    (out, stats)
}

fn extract(nodes: &[Node], mut id: u32) -> Vec<u32> {
    let mut plan = Vec::new();
    while nodes[id as usize].parent != u32::MAX {
        plan.push(nodes[id as usize].op);
        id = nodes[id as usize].parent;
    }
    plan.reverse();
    plan
}

fn run(
    task: &Task,
    algo: Algorithm,
    heuristic: Heuristic,
    limits: Limits,
    start: Instant,
    stats: &mut Stats,
) -> Outcome<Vec<u32>> {
    if let Some(why) = &task.unsolvable {
        return Outcome::Unsolvable(why.clone());
    }
    let mut eval = Eval::new(task, heuristic);
    let succ = Successors::new(task);
    let mut store = StateStore::new(task.words);
    let mut nodes: Vec<Node> = Vec::new();
    // (primary, secondary, tie, node): smallest first.
    let mut open: BinaryHeap<Reverse<(u32, u32, u64, u32)>> = BinaryHeap::new();
    let mut counter: u64 = 0;
    let (root, _) = store.insert(&task.init);
    stats.evaluated += 1;
    let Some(h0) = eval.eval(&task.init) else {
        stats.initial_h = None;
        stats.states = 1;
        return Outcome::Unsolvable("the goal is unreachable even ignoring delete effects".into());
    };
    stats.initial_h = Some(h0);
    // Helpful actions of each evaluated node (h_FF in GBFS), stored when the
    // node is evaluated: node `i`'s are `help_data[help_start[i]..help_start[i + 1]]`.
    let keep_helpful = algo == Algorithm::Gbfs && heuristic == Heuristic::Ff;
    let mut help_start: Vec<u32> = vec![0];
    let mut help_data: Vec<u32> = Vec::new();
    if keep_helpful {
        help_data.extend_from_slice(eval.helpful());
        help_start.push(help_data.len() as u32);
    }
    nodes.push(Node {
        parent: u32::MAX,
        op: u32::MAX,
        g: 0,
        h: h0,
        closed: false,
    });
    if algo == Algorithm::Gbfs && task.is_goal(&task.init) {
        stats.states = 1;
        return Outcome::Solved(Vec::new());
    }
    open.push(Reverse((h0, 0, 0, root)));
    // GBFS with h_FF keeps a second open list of states reached by helpful
    // actions and alternates between the two, boosting the preferred one
    // whenever h improves (as Fast Downward's boosted dual queue).
    let dual = algo == Algorithm::Gbfs && heuristic == Heuristic::Ff;
    let mut preferred: BinaryHeap<Reverse<(u32, u32, u64, u32)>> = BinaryHeap::new();
    let mut prio = [0i64; 2];
    let mut best_h = h0;
    let mut applicable = Vec::new();
    let mut next = vec![0u64; task.words];
    let mut derive = DeriveScratch::default();
    let mut cur = vec![0u64; task.words];
    loop {
        let use_pref = dual && !preferred.is_empty() && (open.is_empty() || prio[1] <= prio[0]);
        let popped = if use_pref {
            prio[1] += 1;
            preferred.pop()
        } else {
            prio[0] += 1;
            open.pop()
        };
        let Some(Reverse((_, _, _, id))) = popped else {
            break;
        };
        let node = nodes[id as usize];
        if algo == Algorithm::Gbfs && node.closed {
            continue;
        }
        if algo == Algorithm::Astar && node.closed {
            continue;
        }
        nodes[id as usize].closed = true;
        cur.copy_from_slice(store.get(id));
        if algo == Algorithm::Astar && task.is_goal(&cur) {
            stats.states = store.len as u64;
            return Outcome::Solved(extract(&nodes, id));
        }
        if let Some(n) = limits.expansions
            && stats.expanded >= n
        {
            stats.states = store.len as u64;
            return Outcome::Limit(Limit::Expansions(n));
        }
        stats.expanded += 1;
        if stats.expanded.is_multiple_of(64) {
            if let Some(t) = limits.time
                && start.elapsed() > t
            {
                stats.states = store.len as u64;
                return Outcome::Limit(Limit::Time(t));
            }
            if let Some(m) = limits.memory {
                let used = store.bytes()
                    + (nodes.capacity() * std::mem::size_of::<Node>()) as u64
                    + ((open.capacity() + preferred.capacity()) * 24) as u64
                    + ((help_start.capacity() + help_data.capacity()) * 4) as u64;
                if used > m {
                    stats.states = store.len as u64;
                    return Outcome::Limit(Limit::Memory(m));
                }
            }
        }
        let helpful: Vec<u32> = if keep_helpful {
            let (a, b) = (
                help_start[id as usize] as usize,
                help_start[id as usize + 1] as usize,
            );
            help_data[a..b].to_vec()
        } else {
            Vec::new()
        };
        succ.applicable(task, &cur, &mut applicable);
        for &o in &applicable {
            stats.generated += 1;
            next.copy_from_slice(&cur);
            task.apply(&task.ops[o as usize], &mut next, &mut derive);
            let g = node.g + 1;
            let (sid, new) = store.insert(&next);
            if !new {
                if algo == Algorithm::Astar {
                    let n = &mut nodes[sid as usize];
                    if g < n.g && n.h != u32::MAX {
                        if n.closed {
                            stats.reopened += 1;
                        }
                        n.g = g;
                        n.parent = id;
                        n.op = o;
                        n.closed = false;
                        counter += 1;
                        open.push(Reverse((g + n.h, n.h, u64::MAX - counter, sid)));
                    }
                }
                continue;
            }
            stats.evaluated += 1;
            let hv = eval.eval(&next);
            if keep_helpful {
                if hv.is_some() {
                    help_data.extend_from_slice(eval.helpful());
                }
                help_start.push(help_data.len() as u32);
            }
            let hval = hv.unwrap_or(u32::MAX);
            nodes.push(Node {
                parent: id,
                op: o,
                g,
                h: hval,
                closed: hv.is_none(),
            });
            let Some(hv) = hv else {
                stats.dead_ends += 1;
                continue;
            };
            if algo == Algorithm::Gbfs && task.is_goal(&next) {
                stats.states = store.len as u64;
                return Outcome::Solved(extract(&nodes, sid));
            }
            counter += 1;
            match algo {
                Algorithm::Gbfs => {
                    let is_pref = helpful.binary_search(&o).is_ok();
                    open.push(Reverse((hv, u32::from(!is_pref), counter, sid)));
                    if dual && is_pref {
                        preferred.push(Reverse((hv, 0, counter, sid)));
                    }
                    if hv < best_h {
                        best_h = hv;
                        if dual {
                            prio[1] -= 1000;
                        }
                    }
                }
                Algorithm::Astar => {
                    open.push(Reverse((g + hv, hv, u64::MAX - counter, sid)));
                }
            }
        }
    }
    stats.states = store.len as u64;
    Outcome::Unsolvable("every reachable state was explored and none satisfies the goal".into())
}
