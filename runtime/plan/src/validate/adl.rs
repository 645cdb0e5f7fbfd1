//! Plan validation on a PDDL domain as written: ADL by its meaning.
//!
//! The lowered IR's conditions went through the reader's normalisation
//! (helper derived predicates for `forall`, `exists`, `or`, `imply`); this
//! replay does not use it. It reads the conditions the PDDL file wrote
//! ([`model::WrittenAction`], [`model::WrittenRule`], the problem's
//! written goal) and evaluates them directly: `forall` and `exists` over
//! the objects of their type, `or`, `imply` and `not` of any condition.
//! A conditional effect fires for every binding of its `forall` variables
//! whose `when` condition holds in the state before the step; all deletes
//! apply before all adds. Derived predicates are recomputed after every
//! step from their `(:derived …)` forms, stratum by stratum (a predicate
//! read under `not`, `imply`'s antecedent or `forall` in a lower one),
//! each to its least fixpoint by naive iteration.
//!
//! Atoms are strings of mangled names (`at(p0, f1)`), so that a plan file
//! in the PDDL spelling and one in faber's both resolve.
//!
//! A failure shows the precondition (or goal conjunct) as the file writes
//! it, the action's parameters replaced by the step's objects, and says
//! why it is false ([`Why`]): the literal inside it that decides (the one
//! false in a conjunction, the consequent of an `imply` whose antecedent
//! holds, the body of a `forall` under the first binding that falsifies
//! it, the body of a negated `exists` under the binding that satisfies
//! it), where it is written and under which binding.

use super::{Failure, Why};
use faber_compiler::pddl::mangle;
use faber_compiler::pddl::model::{self, Arg, Atom, Cond, Typed};
use faber_compiler::pddl::plan::Step as Written;
use std::collections::{HashMap, HashSet};

/// Replays `plan` on the domain and problem as written; `Ok` with the
/// final state when the plan is valid (failures as [`super::validate`]'s).
pub fn validate_written(
    d: &model::Domain,
    p: &model::Problem,
    plan: &[Written],
) -> Result<HashSet<String>, Failure> {
    let w = World::new(d, p);
    let mut state: HashSet<String> = p.init.iter().map(|a| w.ground(a, &[])).collect();
    // Type guards the reader added are no PDDL atoms; they are not needed.
    w.derive(&mut state);
    for (i, st) in plan.iter().enumerate() {
        let name = mangle(&st.action);
        let Some(a) = d.actions.iter().find(|a| a.name.name == name) else {
            return Err(Failure::UnknownAction { step: i });
        };
        if a.params.len() != st.args.len() {
            return Err(Failure::Arity {
                step: i,
                expected: a.params.len(),
            });
        }
        let mut env: Vec<String> = Vec::with_capacity(a.written.vars.len());
        for (arg, param) in st.args.iter().zip(&a.params) {
            let o = mangle(arg);
            let Some(ty) = w.objects.get(&o) else {
                return Err(Failure::UnknownObject {
                    step: i,
                    object: arg.clone(),
                });
            };
            if !d.is_subtype(ty, &param.ty.name) {
                return Err(Failure::WrongSort {
                    step: i,
                    object: arg.clone(),
                    param: param.name.original.clone(),
                    sort: param.ty.original.clone(),
                });
            }
            env.push(o);
        }
        let vars = &a.written.vars;
        env.resize(vars.len(), String::new());
        if let Some(pre) = &a.written.pre {
            for c in conjuncts(pre) {
                if !w.eval(c, vars, &mut env, &state) {
                    let n = a.params.len();
                    let name = |v: usize| match env.get(v).filter(|_| v < n) {
                        Some(o) => w.spelt(o).to_string(),
                        None => vars.get(v).map_or("?", |t| &t.name.original).to_string(),
                    };
                    let precondition = show(c, vars, &name);
                    let why = w.why(c, true, vars, &mut env.clone(), &state, &mut Vec::new());
                    return Err(Failure::NotApplicable {
                        step: i,
                        precondition,
                        why,
                    });
                }
            }
        }
        let mut adds: Vec<String> = a.add.iter().map(|x| w.ground(x, &env)).collect();
        let mut dels: Vec<String> = a.del.iter().map(|x| w.ground(x, &env)).collect();
        for e in &a.written.effects {
            w.each_binding(&e.vars, vars, &mut env, &mut |w, env| {
                let on = e
                    .cond
                    .as_ref()
                    .is_none_or(|c| w.eval(c, vars, &mut env.to_vec(), &state));
                if on {
                    adds.extend(e.add.iter().map(|x| w.ground(x, env)));
                    dels.extend(e.del.iter().map(|x| w.ground(x, env)));
                }
            });
        }
        for f in &dels {
            state.remove(f);
        }
        state.extend(adds);
        w.derive(&mut state);
    }
    if let Some((goal, vars)) = &p.written_goal {
        let mut env = vec![String::new(); vars.len()];
        for c in conjuncts(goal) {
            if !w.eval(c, vars, &mut env, &state) {
                let name = |v: usize| vars.get(v).map_or("?", |t| &t.name.original).to_string();
                return Err(Failure::GoalNotReached {
                    goal: show(c, vars, &name),
                    why: w.why(c, true, vars, &mut env, &state, &mut Vec::new()),
                });
            }
        }
    }
    Ok(state)
}

/// The conjuncts of a top-level `and`, each reported on its own.
fn conjuncts(c: &Cond) -> Vec<&Cond> {
    match c {
        Cond::And(cs) => cs.iter().flat_map(conjuncts).collect(),
        c => vec![c],
    }
}

/// A condition in PDDL syntax; `name(i)` shows variable `i` (its name,
/// or the object bound to it). A quantifier lists its variables `vars`
/// by name and type (`?p - passenger`).
fn show(c: &Cond, vars: &[Typed], name: &dyn Fn(usize) -> String) -> String {
    let many = |op: &str, cs: &[Cond]| {
        let parts: Vec<String> = cs.iter().map(|c| show(c, vars, name)).collect();
        format!("({op} {})", parts.join(" "))
    };
    let quant = |op: &str, vs: &[usize], c: &Cond| {
        let vs: Vec<String> = vs
            .iter()
            .filter_map(|&v| vars.get(v))
            .map(|t| format!("{} - {}", t.name.original, t.ty.original))
            .collect();
        format!("({op} ({}) {})", vs.join(" "), show(c, vars, name))
    };
    match c {
        Cond::Lit(l) => {
            let atom = show_atom(&l.atom, name);
            if l.positive {
                atom
            } else {
                format!("(not {atom})")
            }
        }
        Cond::And(cs) => many("and", cs),
        Cond::Or(cs) => many("or", cs),
        Cond::Not(c) => format!("(not {})", show(c, vars, name)),
        Cond::Imply(a, b) => format!("(imply {} {})", show(a, vars, name), show(b, vars, name)),
        Cond::Exists(vs, c) => quant("exists", vs, c),
        Cond::Forall(vs, c) => quant("forall", vs, c),
    }
}

/// An atom in PDDL syntax, `name` showing its variables.
fn show_atom(a: &Atom, name: &dyn Fn(usize) -> String) -> String {
    let mut out = format!("({}", a.pred.original);
    for x in &a.args {
        out.push(' ');
        match x {
            Arg::Param(i, _) => out.push_str(&name(*i)),
            Arg::Const(n) => out.push_str(&n.original),
        }
    }
    out.push(')');
    out
}

/// The objects and the derived predicates' rules, by stratum.
struct World<'d> {
    d: &'d model::Domain,
    /// Each object's and constant's type, by mangled name.
    objects: HashMap<String, String>,
    /// Objects in declaration order with their types.
    ordered: Vec<(String, String)>,
    /// Each object's and constant's spelling in the file, by mangled name.
    spelling: HashMap<String, String>,
    /// The derived predicates' names.
    derived: HashSet<String>,
    /// The written rules grouped by stratum, lowest first.
    strata: Vec<Vec<&'d model::WrittenRule>>,
}

impl<'d> World<'d> {
    fn new(d: &'d model::Domain, p: &model::Problem) -> World<'d> {
        let ordered: Vec<(String, String)> = d
            .constants
            .iter()
            .chain(&p.objects)
            .map(|o| (o.name.name.clone(), o.ty.name.clone()))
            .collect();
        let objects = ordered.iter().cloned().collect();
        let spelling = d
            .constants
            .iter()
            .chain(&p.objects)
            .map(|o| (o.name.name.clone(), o.name.original.clone()))
            .collect();
        let derived: HashSet<String> = d
            .written_rules
            .iter()
            .map(|r| r.head.name.clone())
            .collect();
        // Strata: a head at least as high as a derived predicate it reads
        // positively, above one it reads negatively (bounded).
        let mut level: HashMap<&str, usize> = HashMap::new();
        let bound = d.written_rules.len() + 1;
        let mut changed = true;
        while changed {
            changed = false;
            for r in &d.written_rules {
                let mut reads = Vec::new();
                uses(&r.body, true, &mut reads);
                let need = reads
                    .iter()
                    .filter(|(p, _)| derived.contains(*p))
                    .map(|(p, pos)| level.get(p).copied().unwrap_or(0) + usize::from(!pos))
                    .max()
                    .unwrap_or(0)
                    .min(bound);
                let cur = level.entry(r.head.name.as_str()).or_insert(0);
                if need > *cur {
                    *cur = need;
                    changed = true;
                }
            }
        }
        let top = level.values().copied().max().unwrap_or(0);
        let mut strata = vec![Vec::new(); top + 1];
        for r in &d.written_rules {
            strata[level.get(r.head.name.as_str()).copied().unwrap_or(0)].push(r);
        }
        World {
            d,
            objects,
            ordered,
            spelling,
            derived,
            strata,
        }
    }

    /// An object as the file spells it (`o` is its mangled name).
    fn spelt<'a>(&'a self, o: &'a str) -> &'a str {
        self.spelling.get(o).map_or(o, String::as_str)
    }

    /// Why `c` is not `want` under `env` (the caller knows it is not): the
    /// literal that decides it, ground, with the binding of the variables
    /// quantified on the way to it (`bound`, indices into `vars`). `None`
    /// where no one literal decides (a conjunction that should be false,
    /// a disjunction that should be true, a quantifier with no witness).
    fn why(
        &self,
        c: &Cond,
        want: bool,
        vars: &[Typed],
        env: &mut Vec<String>,
        state: &HashSet<String>,
        bound: &mut Vec<usize>,
    ) -> Option<Why> {
        match c {
            Cond::Lit(l) => {
                let name = |v: usize| env.get(v).map_or("?", |o| self.spelt(o)).to_string();
                let atom = show_atom(&l.atom, &name);
                let holds = self.eval(
                    &Cond::Lit(model::Lit {
                        positive: true,
                        ..l.clone()
                    }),
                    vars,
                    &mut env.clone(),
                    state,
                );
                let mut text =
                    format!("`{atom}` {}", if holds { "holds" } else { "does not hold" });
                let binding: Vec<String> = bound
                    .iter()
                    .filter_map(|&v| Some((vars.get(v)?, env.get(v)?)))
                    .map(|(t, o)| format!("`{}` = `{}`", t.name.original, self.spelt(o)))
                    .collect();
                if !binding.is_empty() {
                    text.push_str(&format!(", with {}", binding.join(", ")));
                }
                Some(Why { at: l.span, text })
            }
            Cond::Not(x) => self.why(x, !want, vars, env, state, bound),
            Cond::And(cs) if want => {
                let x = cs
                    .iter()
                    .find(|x| !self.eval(x, vars, &mut env.clone(), state))?;
                self.why(x, true, vars, env, state, bound)
            }
            Cond::Or(cs) if !want => {
                let x = cs
                    .iter()
                    .find(|x| self.eval(x, vars, &mut env.clone(), state))?;
                self.why(x, false, vars, env, state, bound)
            }
            Cond::And(_) | Cond::Or(_) => None,
            Cond::Imply(a, b) => {
                // False: the antecedent holds and the consequent does not;
                // true when it should not be: either one decides.
                if want || self.eval(b, vars, &mut env.clone(), state) {
                    self.why(b, want, vars, env, state, bound)
                } else {
                    self.why(a, true, vars, env, state, bound)
                }
            }
            Cond::Forall(vs, x) if want => {
                if !self.find(vs, x, false, vars, env, state) {
                    return None;
                }
                bound.extend(vs);
                self.why(x, true, vars, env, state, bound)
            }
            Cond::Exists(vs, x) if !want => {
                if !self.find(vs, x, true, vars, env, state) {
                    return None;
                }
                bound.extend(vs);
                self.why(x, false, vars, env, state, bound)
            }
            Cond::Forall(..) | Cond::Exists(..) => None,
        }
    }

    /// Binds `vs` in `env` to the first objects of their types under
    /// which `c` is `value`; false (and `env` as it was) when none do.
    fn find(
        &self,
        vs: &[usize],
        c: &Cond,
        value: bool,
        vars: &[Typed],
        env: &mut Vec<String>,
        state: &HashSet<String>,
    ) -> bool {
        let Some((&v, rest)) = vs.split_first() else {
            return self.eval(c, vars, &mut env.clone(), state) == value;
        };
        if env.len() <= v {
            env.resize(v + 1, String::new());
        }
        let before = env[v].clone();
        let ty = vars.get(v).map_or("object", |t| t.ty.name.as_str());
        for o in self.of_type(ty) {
            env[v] = o.to_string();
            if self.find(rest, c, value, vars, env, state) {
                return true;
            }
        }
        env[v] = before;
        false
    }

    /// An atom with its variables bound by `env`, as a state key.
    fn ground(&self, a: &Atom, env: &[String]) -> String {
        if a.args.is_empty() {
            return a.pred.name.clone();
        }
        let args: Vec<&str> = a
            .args
            .iter()
            .map(|x| match x {
                Arg::Param(i, _) => env.get(*i).map_or("?", String::as_str),
                Arg::Const(n) => n.name.as_str(),
            })
            .collect();
        format!("{}({})", a.pred.name, args.join(", "))
    }

    /// The objects of a type (subtypes included).
    fn of_type(&self, ty: &str) -> Vec<&str> {
        self.ordered
            .iter()
            .filter(|(_, t)| self.d.is_subtype(t, ty))
            .map(|(o, _)| o.as_str())
            .collect()
    }

    /// Calls `f` once per binding of `vs` (indices into `vars`) to objects
    /// of their types, with `env` holding it.
    fn each_binding(
        &self,
        vs: &[usize],
        vars: &[Typed],
        env: &mut Vec<String>,
        f: &mut dyn FnMut(&World, &[String]),
    ) {
        let Some((&v, rest)) = vs.split_first() else {
            f(self, env);
            return;
        };
        let ty = vars.get(v).map_or("object", |t| t.ty.name.as_str());
        for o in self.of_type(ty) {
            env[v] = o.to_string();
            self.each_binding(rest, vars, env, f);
        }
    }

    /// Whether the condition holds in `state` with `env` binding its free
    /// variables (quantified ones are bound in `env` while inside).
    fn eval(
        &self,
        c: &Cond,
        vars: &[Typed],
        env: &mut Vec<String>,
        state: &HashSet<String>,
    ) -> bool {
        match c {
            Cond::Lit(l) => {
                let v = if l.atom.pred.name == "=" {
                    let side = |a: &Arg| match a {
                        Arg::Param(i, _) => env.get(*i).cloned().unwrap_or_default(),
                        Arg::Const(n) => n.name.clone(),
                    };
                    l.atom.args.len() == 2 && side(&l.atom.args[0]) == side(&l.atom.args[1])
                } else {
                    state.contains(&self.ground(&l.atom, env))
                };
                v == l.positive
            }
            Cond::And(cs) => cs.iter().all(|c| self.eval(c, vars, env, state)),
            Cond::Or(cs) => cs.iter().any(|c| self.eval(c, vars, env, state)),
            Cond::Not(c) => !self.eval(c, vars, env, state),
            Cond::Imply(a, b) => !self.eval(a, vars, env, state) || self.eval(b, vars, env, state),
            Cond::Exists(vs, c) => self.quantified(vs, c, vars, env, state, false),
            Cond::Forall(vs, c) => self.quantified(vs, c, vars, env, state, true),
        }
    }

    /// `forall` (`all`) or `exists` of `vs` over their types' objects.
    fn quantified(
        &self,
        vs: &[usize],
        c: &Cond,
        vars: &[Typed],
        env: &mut Vec<String>,
        state: &HashSet<String>,
        all: bool,
    ) -> bool {
        let Some((&v, rest)) = vs.split_first() else {
            return self.eval(c, vars, env, state);
        };
        if env.len() <= v {
            env.resize(v + 1, String::new());
        }
        let ty = vars.get(v).map_or("object", |t| t.ty.name.as_str());
        for o in self.of_type(ty) {
            env[v] = o.to_string();
            if self.quantified(rest, c, vars, env, state, all) != all {
                return !all;
            }
        }
        all
    }

    /// Drops the derived atoms of a state and derives them anew from the
    /// written rules, stratum by stratum, each to its fixpoint.
    fn derive(&self, state: &mut HashSet<String>) {
        if self.derived.is_empty() {
            return;
        }
        state.retain(|a| {
            let pred = a.split('(').next().unwrap_or(a);
            !self.derived.contains(pred)
        });
        for stratum in &self.strata {
            loop {
                let mut new = Vec::new();
                for r in stratum {
                    let head = Atom {
                        pred: r.head.clone(),
                        args: (0..r.arity).map(|i| Arg::Param(i, r.head.span)).collect(),
                        span: r.head.span,
                    };
                    let heads: Vec<usize> = (0..r.arity).collect();
                    let mut env = vec![String::new(); r.vars.len()];
                    let snapshot: &HashSet<String> = state;
                    self.each_binding(&heads, &r.vars, &mut env, &mut |w, env| {
                        let key = w.ground(&head, env);
                        if !snapshot.contains(&key)
                            && w.eval(&r.body, &r.vars, &mut env.to_vec(), snapshot)
                        {
                            new.push(key);
                        }
                    });
                }
                if new.is_empty() {
                    break;
                }
                state.extend(new);
            }
        }
    }
}

/// The predicates a condition reads, each with whether it is read only
/// positively there (`not`, `imply`'s antecedent and `forall` count as
/// negative, as the normalisation into rules makes them).
fn uses<'c>(c: &'c Cond, positive: bool, out: &mut Vec<(&'c str, bool)>) {
    match c {
        Cond::Lit(l) => out.push((l.atom.pred.name.as_str(), positive && l.positive)),
        Cond::And(cs) | Cond::Or(cs) => cs.iter().for_each(|c| uses(c, positive, out)),
        Cond::Not(c) => uses(c, !positive, out),
        Cond::Imply(a, b) => {
            uses(a, !positive, out);
            uses(b, positive, out);
        }
        Cond::Exists(_, c) => uses(c, positive, out),
        Cond::Forall(_, c) => uses(c, false, out),
    }
}
