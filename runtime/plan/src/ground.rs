//! Grounding: action schemas × objects → a [`Task`] of reachable operators.
//!
//! 1. Objects are the problem's (and the domain's, and the values of
//!    enumerated sorts); a parameter ranges over the objects whose sort is
//!    its sort or below it.
//! 2. A predicate no action adds or deletes is *static*: its atoms are the
//!    initial atoms (problem `init` plus ground facts among the domain's
//!    clauses), and conditions on it are decided during grounding, then
//!    folded away.
//! 3. Reachability: a relaxed fixpoint (delete effects and negative fluent
//!    conditions ignored) over the lifted schemas. Bindings come from joining
//!    the positive preconditions against the atoms reached so far, most bound
//!    literal first; a parameter no precondition binds is enumerated over its
//!    sort. Only operators whose preconditions are reachable survive, and
//!    only reachable fluent atoms get a fact index.
//!
//! Everything is ordered by indices of the input, so the task is the same
//! for the same input.

use crate::task::{Operator, Task};
use faber_compiler::ir::{self, Domain, Problem, SortId, Symbol, Term};
use std::collections::{HashMap, HashSet};

const UNBOUND: u32 = u32::MAX;

/// Grounding failed: the domain has something the planner cannot ground.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct GroundError(pub String);

impl std::fmt::Display for GroundError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.0)
    }
}

impl std::error::Error for GroundError {}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum Slot {
    Var(u32),
    Const(u32),
}

#[derive(Clone, Debug)]
struct Pat {
    pred: u32,
    args: Vec<Slot>,
}

#[derive(Debug)]
struct Schema {
    params: Vec<SortId>,
    pos: Vec<Pat>,
    neg_static: Vec<Pat>,
    neg_fluent: Vec<Pat>,
    eq: Vec<(Slot, Slot, bool)>,
    add: Vec<Pat>,
    del: Vec<Pat>,
    order: Vec<usize>,
    /// Parameters no positive precondition binds.
    free: Vec<u32>,
}

struct Grounder<'a> {
    d: &'a Domain,
    /// Display names of constants (objects, enum values, numbers).
    consts: Vec<String>,
    const_index: HashMap<String, u32>,
    /// `in_sort[s][c]`.
    in_sort: Vec<Vec<bool>>,
    /// Objects of each sort, in order.
    of_sort: Vec<Vec<u32>>,
    preds: Vec<(Symbol, usize)>,
    pred_index: HashMap<(Symbol, usize), u32>,
    is_static: Vec<bool>,
    /// Reached atoms per predicate.
    tuples: Vec<Vec<Vec<u32>>>,
    reached: HashSet<(u32, Vec<u32>)>,
}

fn functor(t: &Term) -> Option<(Symbol, &[Term])> {
    match t {
        Term::Atom(a) => Some((*a, &[])),
        Term::Compound(f, args) => Some((*f, args)),
        _ => None,
    }
}

impl<'a> Grounder<'a> {
    fn constant(&mut self, name: String) -> u32 {
        if let Some(&c) = self.const_index.get(&name) {
            return c;
        }
        let c = self.consts.len() as u32;
        self.const_index.insert(name.clone(), c);
        self.consts.push(name);
        c
    }

    fn const_of(&mut self, t: &Term) -> Option<u32> {
        let name = match t {
            Term::Atom(a) => self.d.name(*a).to_string(),
            Term::Int(i) => i.to_string(),
            Term::Float(f) => f.to_string(),
            Term::Str(s) => format!("{s:?}"),
            _ => return None,
        };
        Some(self.constant(name))
    }

    fn pred(&mut self, f: Symbol, n: usize) -> u32 {
        if let Some(&p) = self.pred_index.get(&(f, n)) {
            return p;
        }
        let p = self.preds.len() as u32;
        self.pred_index.insert((f, n), p);
        self.preds.push((f, n));
        self.is_static.push(true);
        self.tuples.push(Vec::new());
        p
    }

    fn pat(&mut self, t: &Term, nparams: usize, what: &str) -> Result<Pat, GroundError> {
        let Some((f, args)) = functor(t) else {
            return Err(GroundError(format!("{what}: `{t:?}` is not an atom")));
        };
        let pred = self.pred(f, args.len());
        let mut slots = Vec::with_capacity(args.len());
        for a in args {
            slots.push(match a {
                Term::Var(i) if (*i as usize) < nparams => Slot::Var(*i),
                Term::Var(i) => {
                    return Err(GroundError(format!(
                        "{what}: variable {i} is not a parameter"
                    )));
                }
                Term::Compound(..) => {
                    return Err(GroundError(format!(
                        "{what}: nested terms in `{}` cannot be grounded",
                        self.d.name(f)
                    )));
                }
                other => Slot::Const(self.const_of(other).unwrap_or(UNBOUND)),
            });
        }
        Ok(Pat { pred, args: slots })
    }

    fn ground_atom(&mut self, t: &Term) -> Option<(u32, Vec<u32>)> {
        let (f, args) = functor(t)?;
        let pred = self.pred(f, args.len());
        let mut out = Vec::with_capacity(args.len());
        for a in args {
            out.push(self.const_of(a)?);
        }
        Some((pred, out))
    }

    fn add_reached(&mut self, pred: u32, args: Vec<u32>) -> bool {
        if self.reached.insert((pred, args.clone())) {
            self.tuples[pred as usize].push(args);
            true
        } else {
            false
        }
    }

    fn fact_name(&self, pred: u32, args: &[u32]) -> String {
        let (f, _) = self.preds[pred as usize];
        let name = self.d.name(f);
        if args.is_empty() {
            return name.to_string();
        }
        let args: Vec<&str> = args
            .iter()
            .map(|&c| self.consts[c as usize].as_str())
            .collect();
        format!("{name}({})", args.join(", "))
    }
}

fn resolve(slot: Slot, binding: &[u32]) -> u32 {
    match slot {
        Slot::Var(v) => binding[v as usize],
        Slot::Const(c) => c,
    }
}

/// Grounds one problem of a domain.
pub fn ground(d: &Domain, problem: &Problem) -> Result<Task, GroundError> {
    let mut g = Grounder {
        d,
        consts: Vec::new(),
        const_index: HashMap::new(),
        in_sort: Vec::new(),
        of_sort: vec![Vec::new(); d.sorts.len()],
        preds: Vec::new(),
        pred_index: HashMap::new(),
        is_static: Vec::new(),
        tuples: Vec::new(),
        reached: HashSet::new(),
    };
    // Objects with their sorts.
    let mut typed: Vec<(u32, SortId)> = Vec::new();
    let objects: Vec<&ir::ObjectDef> = if problem.objects.is_empty() {
        d.objects.iter().collect()
    } else {
        problem
            .objects
            .iter()
            .filter_map(|id| d.objects.get(id.0 as usize))
            .collect()
    };
    for o in objects {
        let c = g.constant(d.name(o.name).to_string());
        typed.push((c, o.sort));
    }
    for (i, s) in d.sorts.iter().enumerate() {
        for v in s.values.iter().flatten() {
            let c = g.constant(d.name(*v).to_string());
            typed.push((c, SortId(i as u32)));
        }
    }
    // Sort membership, subsorts included.
    let nsorts = d.sorts.len();
    let mut below = vec![vec![false; nsorts]; nsorts];
    for (sub, row) in below.iter_mut().enumerate() {
        for (sup, cell) in row.iter_mut().enumerate() {
            *cell = d.is_subsort(SortId(sub as u32), SortId(sup as u32));
        }
    }
    // Schemas.
    let mut schemas = Vec::new();
    for a in &d.actions {
        let what = format!("action `{}`", d.name(a.name));
        let n = a.params.len();
        let mut s = Schema {
            params: a.params.iter().map(|p| p.sort).collect(),
            pos: vec![],
            neg_static: vec![],
            neg_fluent: vec![],
            eq: vec![],
            add: vec![],
            del: vec![],
            order: vec![],
            free: vec![],
        };
        for t in &a.add {
            s.add.push(g.pat(t, n, &what)?);
        }
        for t in &a.del {
            s.del.push(g.pat(t, n, &what)?);
        }
        for l in &a.pre {
            if let Term::Compound(f, args) = &l.atom
                && d.name(*f) == "="
                && args.len() == 2
            {
                let p = g.pat(&l.atom, n, &what)?;
                s.eq.push((p.args[0], p.args[1], l.positive));
                continue;
            }
            let p = g.pat(&l.atom, n, &what)?;
            if l.positive {
                s.pos.push(p);
            } else {
                s.neg_fluent.push(p);
            }
        }
        schemas.push(s);
    }
    for s in &schemas {
        for p in s.add.iter().chain(&s.del) {
            g.is_static[p.pred as usize] = false;
        }
    }
    for s in &mut schemas {
        let (st, fl): (Vec<Pat>, Vec<Pat>) = std::mem::take(&mut s.neg_fluent)
            .into_iter()
            .partition(|p| g.is_static[p.pred as usize]);
        s.neg_static = st;
        s.neg_fluent = fl;
    }
    // Initial atoms: the problem's, then ground facts among the clauses.
    let mut init_atoms: Vec<(u32, Vec<u32>)> = Vec::new();
    for t in &problem.init {
        match g.ground_atom(t) {
            Some(a) => init_atoms.push(a),
            None => return Err(GroundError(format!("initial atom `{t:?}` is not ground"))),
        }
    }
    for c in &d.clauses {
        if matches!(&c.body, Term::Atom(a) if d.name(*a) == "true")
            && let Some(a) = g.ground_atom(&c.head)
        {
            init_atoms.push(a);
        }
    }
    let nconst = g.consts.len();
    g.in_sort = vec![vec![false; nconst]; nsorts];
    for &(c, s) in &typed {
        for (sup, &is_below) in below[s.0 as usize].iter().enumerate() {
            if is_below && !g.in_sort[sup][c as usize] {
                g.in_sort[sup][c as usize] = true;
                g.of_sort[sup].push(c);
            }
        }
    }
    let init_set: HashSet<(u32, Vec<u32>)> = init_atoms.iter().cloned().collect();
    for (p, args) in &init_atoms {
        g.add_reached(*p, args.clone());
    }
    // Join order: most bound first, static before fluent, smaller first.
    for s in &mut schemas {
        let mut bound = vec![false; s.params.len()];
        let mut left: Vec<usize> = (0..s.pos.len()).collect();
        while !left.is_empty() {
            let score = |i: &usize| {
                let p = &s.pos[*i];
                let nb = p
                    .args
                    .iter()
                    .filter(|a| match a {
                        Slot::Var(v) => bound[*v as usize],
                        Slot::Const(_) => true,
                    })
                    .count();
                let unbound = p.args.len() - nb;
                (
                    unbound == 0,
                    nb,
                    g.is_static[p.pred as usize],
                    std::cmp::Reverse(g.tuples[p.pred as usize].len()),
                )
            };
            let (k, _) = left
                .iter()
                .enumerate()
                .max_by_key(|(_, i)| score(i))
                .unwrap_or((0, &0));
            let i = left.remove(k);
            for a in &s.pos[i].args {
                if let Slot::Var(v) = a {
                    bound[*v as usize] = true;
                }
            }
            s.order.push(i);
        }
        s.free = (0..s.params.len() as u32)
            .filter(|v| !bound[*v as usize])
            .collect();
    }
    // Relaxed reachability fixpoint.
    let mut ops: HashSet<(usize, Vec<u32>)> = HashSet::new();
    loop {
        let mut changed = false;
        for (si, s) in schemas.iter().enumerate() {
            let mut found: Vec<Vec<u32>> = Vec::new();
            let mut binding = vec![UNBOUND; s.params.len()];
            enumerate(&g, &init_set, s, 0, &mut binding, &mut found);
            for b in found {
                if ops.contains(&(si, b.clone())) {
                    continue;
                }
                for p in &s.add {
                    let args: Vec<u32> = p.args.iter().map(|&a| resolve(a, &b)).collect();
                    changed |= g.add_reached(p.pred, args);
                }
                ops.insert((si, b));
            }
        }
        if !changed {
            break;
        }
    }
    // Fluent fact indices, ordered by (predicate, arguments).
    let mut fluent: Vec<(u32, Vec<u32>)> = g
        .reached
        .iter()
        .filter(|(p, _)| !g.is_static[*p as usize])
        .cloned()
        .collect();
    fluent.sort();
    let fact_id: HashMap<(u32, Vec<u32>), u32> = fluent
        .iter()
        .enumerate()
        .map(|(i, k)| (k.clone(), i as u32))
        .collect();
    let words = fluent.len().div_ceil(64).max(1);
    let mut task = Task {
        facts: fluent.iter().map(|(p, a)| g.fact_name(*p, a)).collect(),
        words,
        init: vec![0; words],
        schema_names: d
            .actions
            .iter()
            .map(|a| d.name(a.name).to_string())
            .collect(),
        ..Task::default()
    };
    for k in &init_atoms {
        if let Some(&f) = fact_id.get(k) {
            crate::task::set(&mut task.init, f);
        }
    }
    let mut ops: Vec<(usize, Vec<u32>)> = ops.into_iter().collect();
    ops.sort();
    let ids = |pats: &[Pat], b: &[u32]| -> Vec<u32> {
        let mut v: Vec<u32> = pats
            .iter()
            .filter_map(|p| {
                let args: Vec<u32> = p.args.iter().map(|&a| resolve(a, b)).collect();
                fact_id.get(&(p.pred, args)).copied()
            })
            .collect();
        v.sort_unstable();
        v.dedup();
        v
    };
    for (si, b) in ops {
        let s = &schemas[si];
        let pre = ids(
            &s.pos
                .iter()
                .filter(|p| !g.is_static[p.pred as usize])
                .cloned()
                .collect::<Vec<_>>(),
            &b,
        );
        let add = ids(&s.add, &b);
        let del: Vec<u32> = ids(&s.del, &b)
            .into_iter()
            .filter(|f| add.binary_search(f).is_err())
            .collect();
        let args: Vec<String> = b.iter().map(|&c| g.consts[c as usize].clone()).collect();
        let name = format!("{}({})", d.name(d.actions[si].name), args.join(", "));
        task.ops.push(Operator {
            name,
            schema: si,
            args,
            pre,
            pre_neg: ids(&s.neg_fluent, &b),
            add,
            del,
        });
    }
    // Goal.
    for l in &problem.goal {
        let Some((f, args)) = functor(&l.atom) else {
            return Err(GroundError(format!("goal `{:?}` is not an atom", l.atom)));
        };
        if d.name(f) == "=" && args.len() == 2 {
            let same = args[0] == args[1];
            if same != l.positive {
                task.unsolvable = Some("the goal contains a false equality".into());
            }
            continue;
        }
        let Some(key) = g.ground_atom(&l.atom) else {
            return Err(GroundError(format!("goal `{:?}` is not ground", l.atom)));
        };
        let name = g.fact_name(key.0, &key.1);
        let stat = g.is_static[key.0 as usize];
        match (l.positive, stat, fact_id.get(&key)) {
            (true, true, _) if !init_set.contains(&key) => {
                task.unsolvable = Some(format!(
                    "goal `{name}` is false and no action makes it true"
                ));
            }
            (false, true, _) if init_set.contains(&key) => {
                task.unsolvable = Some(format!(
                    "goal `not {name}` is false and no action deletes it"
                ));
            }
            (true, false, None) => {
                task.unsolvable = Some(format!(
                    "goal `{name}` is unreachable from the initial state"
                ));
            }
            (true, false, Some(&f)) => task.goal.push(f),
            (false, false, Some(&f)) => task.goal_neg.push(f),
            _ => {}
        }
    }
    task.goal.sort_unstable();
    task.goal.dedup();
    task.goal_neg.sort_unstable();
    task.goal_neg.dedup();
    Ok(task)
}

fn enumerate(
    g: &Grounder,
    init: &HashSet<(u32, Vec<u32>)>,
    s: &Schema,
    depth: usize,
    binding: &mut Vec<u32>,
    out: &mut Vec<Vec<u32>>,
) {
    if depth == s.order.len() {
        bind_free(g, init, s, 0, binding, out);
        return;
    }
    let pat = &s.pos[s.order[depth]];
    let mut newly: Vec<u32> = Vec::with_capacity(pat.args.len());
    'tuples: for t in &g.tuples[pat.pred as usize] {
        for v in newly.drain(..) {
            binding[v as usize] = UNBOUND;
        }
        for (slot, &c) in pat.args.iter().zip(t) {
            match *slot {
                Slot::Const(k) => {
                    if k != c {
                        continue 'tuples;
                    }
                }
                Slot::Var(v) => {
                    let b = binding[v as usize];
                    if b == UNBOUND {
                        if !g.in_sort[s.params[v as usize].0 as usize][c as usize] {
                            continue 'tuples;
                        }
                        binding[v as usize] = c;
                        newly.push(v);
                    } else if b != c {
                        continue 'tuples;
                    }
                }
            }
        }
        enumerate(g, init, s, depth + 1, binding, out);
    }
    for v in newly.drain(..) {
        binding[v as usize] = UNBOUND;
    }
}

fn bind_free(
    g: &Grounder,
    init: &HashSet<(u32, Vec<u32>)>,
    s: &Schema,
    k: usize,
    binding: &mut Vec<u32>,
    out: &mut Vec<Vec<u32>>,
) {
    if k == s.free.len() {
        for &(a, b, positive) in &s.eq {
            if (resolve(a, binding) == resolve(b, binding)) != positive {
                return;
            }
        }
        for p in &s.neg_static {
            let args: Vec<u32> = p.args.iter().map(|&a| resolve(a, binding)).collect();
            if init.contains(&(p.pred, args)) {
                return;
            }
        }
        out.push(binding.clone());
        return;
    }
    let v = s.free[k] as usize;
    for &c in &g.of_sort[s.params[v].0 as usize] {
        binding[v] = c;
        bind_free(g, init, s, k + 1, binding, out);
    }
    binding[v] = UNBOUND;
}
