//! Grounding: action schemas × objects → a [`Task`] of reachable operators.
//!
//! 1. Objects are the problem's (and the domain's, and the values of
//!    enumerated sorts); a parameter ranges over the objects whose sort is
//!    its sort or below it.
//! 2. A predicate no action adds or deletes is *static*: its atoms are the
//!    initial atoms (problem `init` plus ground facts among the domain's
//!    clauses), and conditions on it are decided during grounding, then
//!    folded away.
//! 3. A predicate declared derived and defined by clauses is an *axiom*
//!    predicate (PDDL's derived predicates): each clause, its body turned
//!    into a disjunction of conjunctions of literals, is a schema whose one
//!    effect is its head. Its predicates get strata (a negative condition
//!    reads a lower stratum only; rules that cannot be stratified are an
//!    error), and its ground instances become the task's [`Axiom`]s,
//!    evaluated in every state ([`Task::derive`]).
//! 4. Reachability: a relaxed fixpoint (delete effects and negative fluent
//!    conditions ignored) over the lifted schemas. Bindings come from joining
//!    the positive preconditions against the atoms reached so far, most bound
//!    literal first; a parameter no precondition binds is enumerated over its
//!    sort. Only operators whose preconditions are reachable survive, and
//!    only reachable fluent atoms get a fact index. Rules take part like
//!    actions (their negative conditions ignored too), so that exactly the
//!    derived atoms that can hold get an index.
//!
//! [`ground`] runs these steps as one function each (objects, schemas,
//! rules, strata, initial atoms, sort membership, join order, reachability,
//! the task, the goal). Everything is ordered by indices of the input, so the task is the
//! same for the same input. Operators keep their objects as the domain's
//! symbols, so a plan is a list of [`crate::Step`]s.

use crate::task::{Axiom, DeriveScratch, Effect, Operator, RELAXED_EFFECT, Task};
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
    /// False for a rule's variable numbers that occur nowhere (never bound).
    used: Vec<bool>,
    /// An action's conditional effects, each a schema over the action's
    /// parameters (bound first) and its own `forall` variables after them,
    /// whose positive preconditions are the condition's.
    when: Vec<Schema>,
    /// How many parameters are bound before the join (the action's, for
    /// a conditional effect; none otherwise).
    prebound: usize,
}

impl Schema {
    /// A schema over parameters of these sorts with no conditions and no
    /// effects yet: `used[i]` false for a variable number that occurs
    /// nowhere, and the first `prebound` parameters bound before the join.
    fn new(params: Vec<SortId>, used: Vec<bool>, prebound: usize) -> Schema {
        Schema {
            params,
            pos: vec![],
            neg_static: vec![],
            neg_fluent: vec![],
            eq: vec![],
            add: vec![],
            del: vec![],
            order: vec![],
            free: vec![],
            used,
            when: vec![],
            prebound,
        }
    }
}

struct Grounder<'a> {
    d: &'a Domain,
    /// Display names of constants (objects, enum values, numbers).
    consts: Vec<String>,
    /// The symbol of each constant that is an atom (numbers and strings have none).
    syms: Vec<Option<Symbol>>,
    const_index: HashMap<String, u32>,
    /// `in_sort[s][c]`.
    in_sort: Vec<Vec<bool>>,
    /// Objects of each sort, in order.
    of_sort: Vec<Vec<u32>>,
    preds: Vec<(Symbol, usize)>,
    pred_index: HashMap<(Symbol, usize), u32>,
    is_static: Vec<bool>,
    /// True for the predicates defined by rules (axiom predicates).
    is_derived: Vec<bool>,
    /// Reached atoms per predicate.
    tuples: Vec<Vec<Vec<u32>>>,
    reached: HashSet<Key>,
}

fn functor(t: &Term) -> Option<(Symbol, &[Term])> {
    match t {
        Term::Atom(a) => Some((*a, &[])),
        Term::Compound(f, args) => Some((*f, args)),
        _ => None,
    }
}

impl<'a> Grounder<'a> {
    fn new(d: &'a Domain) -> Grounder<'a> {
        Grounder {
            d,
            consts: Vec::new(),
            syms: Vec::new(),
            const_index: HashMap::new(),
            in_sort: Vec::new(),
            of_sort: vec![Vec::new(); d.sorts.len()],
            preds: Vec::new(),
            pred_index: HashMap::new(),
            is_static: Vec::new(),
            is_derived: Vec::new(),
            tuples: Vec::new(),
            reached: HashSet::new(),
        }
    }

    fn constant(&mut self, name: String, sym: Option<Symbol>) -> u32 {
        if let Some(&c) = self.const_index.get(&name) {
            return c;
        }
        let c = self.consts.len() as u32;
        self.const_index.insert(name.clone(), c);
        self.consts.push(name);
        self.syms.push(sym);
        c
    }

    fn atom_constant(&mut self, a: Symbol) -> u32 {
        self.constant(self.d.name(a).to_string(), Some(a))
    }

    fn const_of(&mut self, t: &Term) -> Option<u32> {
        let name = match t {
            Term::Atom(a) => return Some(self.atom_constant(*a)),
            Term::Int(i) => i.to_string(),
            Term::Float(f) => f.to_string(),
            Term::Str(s) => format!("{s:?}"),
            _ => return None,
        };
        Some(self.constant(name, None))
    }

    fn pred(&mut self, f: Symbol, n: usize) -> u32 {
        if let Some(&p) = self.pred_index.get(&(f, n)) {
            return p;
        }
        let p = self.preds.len() as u32;
        self.pred_index.insert((f, n), p);
        self.preds.push((f, n));
        self.is_static.push(true);
        self.is_derived.push(false);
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

    fn ground_atom(&mut self, t: &Term) -> Option<Key> {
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

/// A ground atom: predicate index and constant indices.
type Key = (u32, Vec<u32>);

/// Grounds one problem of a domain: the steps of the module doc, in order
/// (the order constants and predicates are first met fixes their indices,
/// and so the task's fact and operator order).
pub fn ground(d: &Domain, problem: &Problem) -> Result<Task, GroundError> {
    let mut g = Grounder::new(d);
    let typed = g.objects(problem);
    let mut schemas = g.schemas()?;
    let actions = schemas.len();
    let rules = g.rules()?;
    let layers = g.strata(&rules)?;
    schemas.extend(rules);
    g.split_negatives(&mut schemas);
    let init_atoms = g.initial_atoms(problem)?;
    g.sort_membership(&typed);
    let init_set: HashSet<Key> = init_atoms.iter().cloned().collect();
    for (p, args) in &init_atoms {
        g.add_reached(*p, args.clone());
    }
    for s in &mut schemas {
        g.join_order(s);
    }
    let ops = g.reachable(&schemas, &init_set);
    let (mut task, fact_id) = g.task(&schemas, actions, &layers, ops, &init_atoms, &init_set)?;
    g.goal(problem, &init_set, &fact_id, &mut task)?;
    Ok(task)
}

impl Grounder<'_> {
    /// The objects with their sorts: the problem's (the domain's when it
    /// names none), then the values of enumerated sorts.
    fn objects(&mut self, problem: &Problem) -> Vec<(u32, SortId)> {
        let d = self.d;
        let objects: Vec<&ir::ObjectDef> = if problem.objects.is_empty() {
            d.objects.iter().collect()
        } else {
            problem
                .objects
                .iter()
                .filter_map(|id| d.objects.get(id.0 as usize))
                .collect()
        };
        let mut typed = Vec::new();
        for o in objects {
            typed.push((self.atom_constant(o.name), o.sort));
        }
        for (i, s) in d.sorts.iter().enumerate() {
            for v in s.values.iter().flatten() {
                typed.push((self.atom_constant(*v), SortId(i as u32)));
            }
        }
        typed
    }

    /// The action schemas as patterns; a predicate some schema adds or
    /// deletes is fluent, the others static.
    fn schemas(&mut self) -> Result<Vec<Schema>, GroundError> {
        let d = self.d;
        let mut schemas = Vec::new();
        for a in &d.actions {
            schemas.push(self.schema(a)?);
        }
        for e in &d.cond_effects {
            let w = self.cond_effect(e)?;
            match schemas.get_mut(e.action) {
                Some(s) => s.when.push(w),
                None => {
                    return Err(GroundError(format!(
                        "a conditional effect of action {}, which does not exist",
                        e.action
                    )));
                }
            }
        }
        for s in &schemas {
            for p in s
                .add
                .iter()
                .chain(&s.del)
                .chain(s.when.iter().flat_map(|w| w.add.iter().chain(&w.del)))
            {
                self.is_static[p.pred as usize] = false;
            }
        }
        Ok(schemas)
    }

    /// Negative conditions on static predicates set apart, in actions,
    /// their conditional effects and rules alike (they are decided while
    /// binding).
    fn split_negatives(&self, schemas: &mut [Schema]) {
        for s in schemas {
            let (st, fl): (Vec<Pat>, Vec<Pat>) = std::mem::take(&mut s.neg_fluent)
                .into_iter()
                .partition(|p| self.is_static[p.pred as usize]);
            s.neg_static = st;
            s.neg_fluent = fl;
            self.split_negatives(&mut s.when);
        }
    }

    /// A conditional effect as a schema: the action's parameters, then
    /// its own variables; its condition as preconditions.
    fn cond_effect(&mut self, e: &ir::CondEffect) -> Result<Schema, GroundError> {
        let d = self.d;
        let Some(a) = d.actions.get(e.action) else {
            return Err(GroundError(format!(
                "a conditional effect of action {}, which does not exist",
                e.action
            )));
        };
        let what = format!("a conditional effect of action `{}`", d.name(a.name));
        let params: Vec<SortId> = a.params.iter().chain(&e.vars).map(|p| p.sort).collect();
        let n = params.len();
        let mut s = Schema::new(params, vec![true; n], a.params.len());
        for t in &e.add {
            s.add.push(self.pat(t, n, &what)?);
        }
        for t in &e.del {
            s.del.push(self.pat(t, n, &what)?);
        }
        for l in &e.cond {
            let p = self.pat(&l.atom, n, &what)?;
            if let Term::Compound(f, args) = &l.atom
                && d.name(*f) == "="
                && args.len() == 2
            {
                s.eq.push((p.args[0], p.args[1], l.positive));
            } else if l.positive {
                s.pos.push(p);
            } else {
                s.neg_fluent.push(p);
            }
        }
        Ok(s)
    }

    /// The rules of the axiom predicates (declared derived, with clauses)
    /// as schemas, one per disjunct of each clause's body, whose one add
    /// effect is the head; their predicates are marked derived (not
    /// static). An action may not change them.
    fn rules(&mut self) -> Result<Vec<Schema>, GroundError> {
        let d = self.d;
        let derived: Vec<&ir::Clause> = d
            .clauses
            .iter()
            .filter(|c| {
                functor(&c.head).is_some_and(|(f, args)| {
                    d.predicate(d.name(f), args.len())
                        .is_some_and(|p| d.pred(p).kind == ir::PredKind::Derived)
                })
            })
            .collect();
        let mut rules = Vec::new();
        for c in derived {
            for body in dnf_body(d, &c.body).map_err(|e| GroundError(self.rule_what(c, &e)))? {
                rules.push(self.rule(c, &body)?);
            }
        }
        for r in &rules {
            let h = r.add[0].pred as usize;
            if !self.is_static[h] {
                return Err(GroundError(format!(
                    "an action changes `{}`, which is defined by rules",
                    self.d.name(self.preds[h].0)
                )));
            }
        }
        for r in &rules {
            let h = r.add[0].pred as usize;
            self.is_derived[h] = true;
            self.is_static[h] = false;
        }
        Ok(rules)
    }

    fn rule_what(&self, c: &ir::Clause, why: &str) -> String {
        let head = functor(&c.head).map_or("?", |(f, _)| self.d.name(f));
        format!("a rule for `{head}`: {why}")
    }

    /// One rule: a clause's head and one conjunction of its body. A
    /// variable ranges over the sort of the first argument position it
    /// takes, in the head or in an atom of the body.
    fn rule(&mut self, c: &ir::Clause, body: &[BodyLit]) -> Result<Schema, GroundError> {
        let d = self.d;
        let n = c.var_count();
        let what = self.rule_what(c, "");
        let what = what.trim_end_matches(": ");
        let mut params = Vec::with_capacity(n);
        let used: Vec<bool> = (0..n as u32).map(|v| var_used(c, v)).collect();
        for v in 0..n as u32 {
            let atoms = std::iter::once(&c.head).chain(body.iter().filter_map(|l| match l {
                BodyLit::Atom(_, t) => Some(*t),
                BodyLit::Eq(..) => None,
            }));
            match atoms.into_iter().find_map(|t| var_sort(d, t, v)) {
                Some(s) => params.push(s),
                None if used[v as usize] => {
                    return Err(GroundError(format!(
                        "{what}: variable `{}` is in no atom of a declared predicate",
                        c.var_names.get(v as usize).map_or("_", |s| d.name(*s))
                    )));
                }
                None => params.push(SortId(0)),
            }
        }
        let mut s = Schema::new(params, used, 0);
        s.add.push(self.pat(&c.head, n, what)?);
        for l in body {
            match l {
                BodyLit::Atom(true, t) => s.pos.push(self.pat(t, n, what)?),
                BodyLit::Atom(false, t) => s.neg_fluent.push(self.pat(t, n, what)?),
                BodyLit::Eq(positive, t) => {
                    let p = self.pat(t, n, what)?;
                    s.eq.push((p.args[0], p.args[1], *positive));
                }
            }
        }
        Ok(s)
    }

    /// The stratum of each rule's head predicate: at least that of each
    /// derived predicate of a positive condition, above that of each of a
    /// negative one. No stratification exists when a predicate depends
    /// on itself through a negation: an error.
    fn strata(&self, rules: &[Schema]) -> Result<Vec<u32>, GroundError> {
        let mut layer = vec![0u32; self.preds.len()];
        let n = rules.len() as u32 + 1;
        loop {
            let mut changed = false;
            for r in rules {
                let h = r.add[0].pred as usize;
                let need = r
                    .pos
                    .iter()
                    .map(|p| (p, 0))
                    .chain(r.neg_fluent.iter().map(|p| (p, 1)))
                    .filter(|(p, _)| self.is_derived[p.pred as usize])
                    .map(|(p, k)| layer[p.pred as usize] + k)
                    .max()
                    .unwrap_or(0);
                if need > layer[h] {
                    if need > n {
                        return Err(GroundError(format!(
                            "the rules of `{}` are not stratified: it depends on itself through a negation",
                            self.d.name(self.preds[h].0)
                        )));
                    }
                    layer[h] = need;
                    changed = true;
                }
            }
            if !changed {
                break;
            }
        }
        Ok(rules
            .iter()
            .map(|r| layer[r.add[0].pred as usize])
            .collect())
    }

    fn schema(&mut self, a: &ir::ActionSchema) -> Result<Schema, GroundError> {
        let d = self.d;
        let what = format!("action `{}`", d.name(a.name));
        let n = a.params.len();
        let mut s = Schema::new(a.params.iter().map(|p| p.sort).collect(), vec![true; n], 0);
        for t in &a.add {
            s.add.push(self.pat(t, n, &what)?);
        }
        for t in &a.del {
            s.del.push(self.pat(t, n, &what)?);
        }
        for l in &a.pre {
            if let Term::Compound(f, args) = &l.atom
                && d.name(*f) == "="
                && args.len() == 2
            {
                let p = self.pat(&l.atom, n, &what)?;
                s.eq.push((p.args[0], p.args[1], l.positive));
                continue;
            }
            let p = self.pat(&l.atom, n, &what)?;
            if l.positive {
                s.pos.push(p);
            } else {
                s.neg_fluent.push(p);
            }
        }
        Ok(s)
    }

    /// The initial atoms: the problem's, then ground facts among the clauses.
    fn initial_atoms(&mut self, problem: &Problem) -> Result<Vec<Key>, GroundError> {
        let d = self.d;
        let mut init_atoms = Vec::new();
        for t in &problem.init {
            match self.ground_atom(t) {
                Some(a) if self.is_derived[a.0 as usize] => {
                    return Err(GroundError(format!(
                        "initial atom `{}` is of a predicate defined by rules; its rules decide it",
                        self.fact_name(a.0, &a.1)
                    )));
                }
                Some(a) => init_atoms.push(a),
                None => return Err(GroundError(format!("initial atom `{t:?}` is not ground"))),
            }
        }
        for c in &d.clauses {
            if c.is_fact()
                && let Some(a) = self.ground_atom(&c.head)
                && !self.is_derived[a.0 as usize]
            {
                init_atoms.push(a);
            }
        }
        Ok(init_atoms)
    }

    /// Sort membership, subsorts included: which constants each sort has
    /// (once every constant is known).
    fn sort_membership(&mut self, typed: &[(u32, SortId)]) {
        let below = self.d.subsort_matrix();
        self.in_sort = vec![vec![false; self.consts.len()]; self.d.sorts.len()];
        for &(c, s) in typed {
            for (sup, &is_below) in below[s.0 as usize].iter().enumerate() {
                if is_below && !self.in_sort[sup][c as usize] {
                    self.in_sort[sup][c as usize] = true;
                    self.of_sort[sup].push(c);
                }
            }
        }
    }

    /// The join order of a schema's positive preconditions: most bound
    /// first, static before fluent, fewer atoms first; and the parameters
    /// none of them binds.
    fn join_order(&self, s: &mut Schema) {
        let mut when = std::mem::take(&mut s.when);
        for w in &mut when {
            self.join_order(w);
        }
        s.when = when;
        let mut bound: Vec<bool> = (0..s.params.len()).map(|i| i < s.prebound).collect();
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
                    self.is_static[p.pred as usize],
                    std::cmp::Reverse(self.tuples[p.pred as usize].len()),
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
            .filter(|v| !bound[*v as usize] && s.used[*v as usize])
            .collect();
    }

    /// The relaxed reachability fixpoint: every (schema, binding) whose
    /// positive preconditions are reachable, adding its add effects until
    /// nothing new is reached.
    fn reachable(&mut self, schemas: &[Schema], init: &HashSet<Key>) -> Vec<(usize, Vec<u32>)> {
        let mut ops: HashSet<(usize, Vec<u32>)> = HashSet::new();
        // Operators with conditional effects, whose conditions may be
        // reached later than the operator: tried again every round.
        let mut with_when: Vec<(usize, Vec<u32>)> = Vec::new();
        loop {
            let mut changed = false;
            for (si, s) in schemas.iter().enumerate() {
                let mut found: Vec<Vec<u32>> = Vec::new();
                let mut binding = vec![UNBOUND; s.params.len()];
                enumerate(self, init, s, 0, &mut binding, &mut found);
                for b in found {
                    if ops.contains(&(si, b.clone())) {
                        continue;
                    }
                    for p in &s.add {
                        let args: Vec<u32> = p.args.iter().map(|&a| resolve(a, &b)).collect();
                        changed |= self.add_reached(p.pred, args);
                    }
                    if !s.when.is_empty() {
                        with_when.push((si, b.clone()));
                    }
                    ops.insert((si, b));
                }
            }
            for (si, b) in &with_when {
                for w in &schemas[*si].when {
                    for wb in self.instances(init, w, b) {
                        for p in &w.add {
                            let args: Vec<u32> = p.args.iter().map(|&a| resolve(a, &wb)).collect();
                            changed |= self.add_reached(p.pred, args);
                        }
                    }
                }
            }
            if !changed {
                break;
            }
        }
        let mut ops: Vec<(usize, Vec<u32>)> = ops.into_iter().collect();
        ops.sort();
        ops
    }

    /// The task: fluent and derived fact indices ordered by (predicate,
    /// arguments), the reachable operators (in `ops`' order; schemas from
    /// `actions` on are rules, whose instances are axioms in `layers`) and
    /// the initial state, derived facts included; with the fact index of
    /// every fluent or derived atom, for the goal.
    fn task(
        &self,
        schemas: &[Schema],
        actions: usize,
        layers: &[u32],
        ops: Vec<(usize, Vec<u32>)>,
        init_atoms: &[Key],
        init_set: &HashSet<Key>,
    ) -> Result<(Task, HashMap<Key, u32>), GroundError> {
        let mut fluent: Vec<Key> = self
            .reached
            .iter()
            .filter(|(p, _)| !self.is_static[*p as usize])
            .cloned()
            .collect();
        fluent.sort();
        let fact_id: HashMap<Key, u32> = fluent
            .iter()
            .enumerate()
            .map(|(i, k)| (k.clone(), i as u32))
            .collect();
        let words = fluent.len().div_ceil(64).max(1);
        let mut task = Task {
            facts: fluent.iter().map(|(p, a)| self.fact_name(*p, a)).collect(),
            words,
            init: vec![0; words],
            ..Task::default()
        };
        for k in init_atoms {
            if let Some(&f) = fact_id.get(k) {
                crate::task::set(&mut task.init, f);
            }
        }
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
        // Static conditions were checked while grounding: per schema, once.
        let fluent_pres: Vec<Vec<Pat>> = schemas
            .iter()
            .map(|s| {
                s.pos
                    .iter()
                    .filter(|p| !self.is_static[p.pred as usize])
                    .cloned()
                    .collect()
            })
            .collect();
        for (si, b) in ops {
            let s = &schemas[si];
            let fluent_pre = &fluent_pres[si];
            let add = ids(&s.add, &b);
            if si >= actions {
                if let Some(&head) = add.first() {
                    task.axioms.push(Axiom {
                        head,
                        pre: ids(fluent_pre, &b),
                        pre_neg: ids(&s.neg_fluent, &b),
                        layer: layers[si - actions],
                    });
                }
                continue;
            }
            let del: Vec<u32> = ids(&s.del, &b)
                .into_iter()
                .filter(|f| add.binary_search(f).is_err())
                .collect();
            let op = Operator {
                schema: si,
                args: self.binding_symbols(si, &b)?,
                pre: ids(fluent_pre, &b),
                pre_neg: ids(&s.neg_fluent, &b),
                add,
                del,
                derives: false,
                effects: vec![],
            };
            if s.when.is_empty() {
                task.ops.push(op);
                continue;
            }
            let mut effects = Vec::new();
            for w in &s.when {
                let pos: Vec<Pat> = w
                    .pos
                    .iter()
                    .filter(|p| !self.is_static[p.pred as usize])
                    .cloned()
                    .collect();
                for wb in self.instances(init_set, w, &b) {
                    effects.push(Effect {
                        pre: ids(&pos, &wb),
                        pre_neg: ids(&w.neg_fluent, &wb),
                        add: ids(&w.add, &wb),
                        del: ids(&w.del, &wb),
                    });
                }
            }
            split_effects(op, effects, &mut task.ops, &mut task.axioms);
        }
        self.axioms(&mut task, &fluent);
        Ok((task, fact_id))
    }

    /// The axioms in layer order, the derived facts and which axioms each
    /// fact is a condition of; then the initial state's derived facts.
    fn axioms(&self, task: &mut Task, facts: &[Key]) {
        if !task.axioms.iter().any(|a| a.layer != RELAXED_EFFECT) {
            task.pre_axioms = vec![Vec::new(); facts.len()];
            return;
        }
        task.axioms.sort_by_key(|a| a.layer);
        task.derived = facts
            .iter()
            .enumerate()
            .filter(|(_, (p, _))| self.is_derived[*p as usize])
            .map(|(i, _)| i as u32)
            .collect();
        task.pre_axioms = vec![Vec::new(); facts.len()];
        let mut read = vec![false; facts.len()];
        for (i, a) in task.axioms.iter().enumerate() {
            if a.layer == RELAXED_EFFECT {
                continue;
            }
            for &f in &a.pre {
                task.pre_axioms[f as usize].push(i as u32);
            }
            for &f in a.pre.iter().chain(&a.pre_neg) {
                read[f as usize] = true;
            }
        }
        for o in &mut task.ops {
            o.derives = o
                .add
                .iter()
                .chain(&o.del)
                .chain(o.effects.iter().flat_map(|e| e.add.iter().chain(&e.del)))
                .any(|&f| read[f as usize]);
        }
        let mut init = std::mem::take(&mut task.init);
        task.derive(&mut init, &mut DeriveScratch::default());
        task.init = init;
    }

    /// The bindings of a conditional effect's schema `w` that extend the
    /// action's binding `b`: its condition's positive atoms reached, its
    /// static negative ones false, its equalities true.
    fn instances(&self, init: &HashSet<Key>, w: &Schema, b: &[u32]) -> Vec<Vec<u32>> {
        let mut binding = b.to_vec();
        binding.resize(w.params.len(), UNBOUND);
        let mut found = Vec::new();
        enumerate(self, init, w, 0, &mut binding, &mut found);
        found
    }

    /// The objects of a binding. A parameter is only ever bound to a
    /// constant of its sort, and those are all atoms.
    fn binding_symbols(&self, schema: usize, b: &[u32]) -> Result<Vec<Symbol>, GroundError> {
        b.iter()
            .map(|&c| self.syms[c as usize])
            .collect::<Option<Vec<Symbol>>>()
            .ok_or_else(|| {
                GroundError(format!(
                    "action `{}`: a parameter is bound to a number or string",
                    self.d.name(self.d.actions[schema].name)
                ))
            })
    }

    /// The goal: fluent literals as fact indices; a literal decided by
    /// the initial state alone (static, or unreachable) either vanishes or
    /// makes the task unsolvable, with the reason.
    fn goal(
        &mut self,
        problem: &Problem,
        init: &HashSet<Key>,
        fact_id: &HashMap<Key, u32>,
        task: &mut Task,
    ) -> Result<(), GroundError> {
        let d = self.d;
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
            let Some(key) = self.ground_atom(&l.atom) else {
                return Err(GroundError(format!("goal `{:?}` is not ground", l.atom)));
            };
            let name = self.fact_name(key.0, &key.1);
            let stat = self.is_static[key.0 as usize];
            match (l.positive, stat, fact_id.get(&key)) {
                (true, true, _) if !init.contains(&key) => {
                    task.unsolvable = Some(format!(
                        "goal `{name}` is false and no action makes it true"
                    ));
                }
                (false, true, _) if init.contains(&key) => {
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
        Ok(())
    }
}

/// At most this many operators are made of one ground operator with
/// conditional effects; past it the effects stay conditional.
const MAX_VARIANTS: usize = 256;

/// Adds a ground operator with conditional effects to `ops`. Effects are
/// first simplified against the operator's precondition (a condition it
/// implies is dropped, one it contradicts drops the effect, an empty one
/// makes the effect unconditional). The rest are compiled away when few:
/// one operator per way the conditions can go (an effect fires, or fails
/// at its first false literal), each a plain STRIPS operator whose
/// precondition says which; the cases exclude each other, so a state has
/// exactly one of them applicable. Past [`MAX_VARIANTS`] the operator
/// keeps its effects, and each added fact gets a relaxation-only axiom
/// (layer [`RELAXED_EFFECT`]) from the operator's and the effect's
/// conditions, so that the heuristics see it.
fn split_effects(
    mut op: Operator,
    effects: Vec<Effect>,
    ops: &mut Vec<Operator>,
    axioms: &mut Vec<Axiom>,
) {
    let mut kept: Vec<Effect> = Vec::new();
    for mut e in effects {
        if e.pre.iter().any(|f| op.pre_neg.contains(f))
            || e.pre_neg.iter().any(|f| op.pre.contains(f))
            || e.pre.iter().any(|f| e.pre_neg.contains(f))
            || (e.add.is_empty() && e.del.is_empty())
        {
            continue;
        }
        e.pre.retain(|f| !op.pre.contains(f));
        e.pre_neg.retain(|f| !op.pre_neg.contains(f));
        if e.pre.is_empty() && e.pre_neg.is_empty() {
            op.add.extend(&e.add);
            op.del.extend(&e.del);
        } else if !kept.contains(&e) {
            kept.push(e);
        }
    }
    let cases: usize = kept
        .iter()
        .map(|e| e.pre.len() + e.pre_neg.len() + 1)
        .try_fold(1usize, |acc, n| acc.checked_mul(n))
        .unwrap_or(usize::MAX);
    if kept.is_empty() || cases > MAX_VARIANTS {
        for e in &kept {
            let mut pre: Vec<u32> = op.pre.iter().chain(&e.pre).copied().collect();
            pre.sort_unstable();
            pre.dedup();
            for &f in &e.add {
                axioms.push(Axiom {
                    head: f,
                    pre: pre.clone(),
                    pre_neg: vec![],
                    layer: RELAXED_EFFECT,
                });
            }
        }
        op.effects = kept;
        ops.push(finish_op(op));
        return;
    }
    let mut cur = vec![op];
    for e in &kept {
        let lits: Vec<(u32, bool)> = e
            .pre
            .iter()
            .map(|&f| (f, true))
            .chain(e.pre_neg.iter().map(|&f| (f, false)))
            .collect();
        let mut next = Vec::with_capacity(cur.len() * (lits.len() + 1));
        for v in &cur {
            // The effect fires.
            let mut fired = v.clone();
            fired.pre.extend(&e.pre);
            fired.pre_neg.extend(&e.pre_neg);
            fired.add.extend(&e.add);
            fired.del.extend(&e.del);
            if consistent(&fired) {
                next.push(fired);
            }
            // It fails at literal `j`, the ones before it holding.
            for j in 0..lits.len() {
                let mut failed = v.clone();
                for &(f, positive) in &lits[..j] {
                    if positive {
                        failed.pre.push(f);
                    } else {
                        failed.pre_neg.push(f);
                    }
                }
                let (f, positive) = lits[j];
                if positive {
                    failed.pre_neg.push(f);
                } else {
                    failed.pre.push(f);
                }
                if consistent(&failed) {
                    next.push(failed);
                }
            }
        }
        cur = next;
    }
    ops.extend(cur.into_iter().map(finish_op));
}

/// True when no fact is both needed and excluded.
fn consistent(op: &Operator) -> bool {
    !op.pre.iter().any(|f| op.pre_neg.contains(f))
}

/// Sorted, duplicate-free conditions and effects; a delete that is also
/// an add is no delete.
fn finish_op(mut op: Operator) -> Operator {
    for v in [&mut op.pre, &mut op.pre_neg, &mut op.add, &mut op.del] {
        v.sort_unstable();
        v.dedup();
    }
    let add = &op.add;
    op.del.retain(|f| add.binary_search(f).is_err());
    op
}

fn enumerate(
    g: &Grounder,
    init: &HashSet<Key>,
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
    init: &HashSet<Key>,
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

/// A literal of a rule body: an atom (positive or negated), or an
/// equality (`=`/2 as an atom; false for `\=`).
#[derive(Debug, Clone)]
enum BodyLit<'t> {
    Atom(bool, &'t Term),
    Eq(bool, &'t Term),
}

/// A rule body as a disjunction of conjunctions of literals: `,`, `;`,
/// `not`/`\+` of an atom, `=`, `\=` and `true`, over declared predicates.
/// The DNF of a clause body: the product of its goals' DNFs.
fn dnf_body<'t>(d: &Domain, goals: &'t [Term]) -> Result<Vec<Vec<BodyLit<'t>>>, String> {
    let mut out = vec![vec![]];
    for g in goals {
        let b = dnf(d, g)?;
        let mut next = Vec::with_capacity(out.len() * b.len());
        for x in &out {
            for y in &b {
                next.push(x.iter().chain(y).cloned().collect());
            }
        }
        out = next;
    }
    Ok(out)
}

fn dnf<'t>(d: &Domain, t: &'t Term) -> Result<Vec<Vec<BodyLit<'t>>>, String> {
    let Some((f, args)) = functor(t) else {
        return Err(format!("`{t:?}` is not a condition"));
    };
    Ok(match (d.name(f), args.len()) {
        ("true", 0) => vec![vec![]],
        (",", 2) => {
            let (a, b) = (dnf(d, &args[0])?, dnf(d, &args[1])?);
            let mut out = Vec::with_capacity(a.len() * b.len());
            for x in &a {
                for y in &b {
                    out.push(x.iter().chain(y).cloned().collect());
                }
            }
            out
        }
        (";", 2) => {
            let mut a = dnf(d, &args[0])?;
            a.extend(dnf(d, &args[1])?);
            a
        }
        ("\\+" | "not", 1) => match dnf(d, &args[0])?.as_slice() {
            [one] if one.len() == 1 => vec![vec![match one[0].clone() {
                BodyLit::Atom(p, a) => BodyLit::Atom(!p, a),
                BodyLit::Eq(p, a) => BodyLit::Eq(!p, a),
            }]],
            _ => return Err("`not` applies to one atom only here".into()),
        },
        ("=", 2) => vec![vec![BodyLit::Eq(true, t)]],
        ("\\=", 2) => vec![vec![BodyLit::Eq(false, t)]],
        (name, n) if d.predicate(name, n).is_some() => vec![vec![BodyLit::Atom(true, t)]],
        (name, n) => {
            return Err(format!(
                "`{name}/{n}` is not a declared predicate, and the planner cannot evaluate it"
            ));
        }
    })
}

/// True when variable `v` occurs in the clause.
fn var_used(c: &ir::Clause, v: u32) -> bool {
    fn occurs(t: &Term, v: u32) -> bool {
        match t {
            Term::Var(i) => *i == v,
            Term::Compound(_, a) => a.iter().any(|x| occurs(x, v)),
            _ => false,
        }
    }
    occurs(&c.head, v) || c.body.iter().any(|g| occurs(g, v))
}

/// The declared sort of the position variable `v` takes in atom `t`.
fn var_sort(d: &Domain, t: &Term, v: u32) -> Option<SortId> {
    let (f, args) = functor(t)?;
    let k = args
        .iter()
        .position(|a| matches!(a, Term::Var(i) if *i == v))?;
    let p = d.predicate(d.name(f), args.len())?;
    d.pred(p).args.get(k).copied()
}
