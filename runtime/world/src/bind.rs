//! Grounding a hypothesis clause for the solver: the bindings of its
//! variables, from the ground concept atom and the observed state.
//!
//! The head binds its variables to the atom's objects (`tool_pose(Handle,
//! Box)` with `tool_pose(hook_n3_handle, cube)`). The body's other
//! variables are bound literal by literal, repeating until nothing
//! changes: a structural literal by a domain fact that matches
//! (`attached(Handle, Hook)` binds `Hook`), a spatial literal that mentions
//! none of the tool's parts by the first objects or enumeration values of
//! its parameters' sorts that make it true in the state (`in_tube(Box,
//! Tube)` binds `Tube`). Literals about the tool's parts are the solver's to
//! make true, so they bind nothing.
//!
//! A structural literal may match several facts: `attached(Handle, Hook)`
//! of a tool with two hooks. [`groundings`] then branches, one grounding
//! per consistent choice of facts (up to [`MAX_GROUNDINGS`]), so that the
//! solver can try the clause with each hook; [`bindings`] is the first of
//! them. Spatial literals bind greedily (the first values that hold): a
//! grounding whose context leads nowhere is not searched further.

use faber_ir::ir::{Clause, Domain, PredKind, SortId, State, Symbol, Term};
use faber_solve::ground::conjuncts;
use faber_solve::holds_at;

/// The bindings of `clause`'s variables by source name, for
/// [`faber_solve::spatial_literals`]: the head's from `atom`'s arguments,
/// the body's as the module documentation says. `parts` are the objects of
/// the tool being placed.
pub fn bindings(
    domain: &Domain,
    clause: &Clause,
    atom: &Term,
    state: &State,
    parts: &[Symbol],
) -> Vec<(String, String)> {
    groundings(domain, clause, atom, state, parts)
        .into_iter()
        .next()
        .unwrap_or_default()
}

/// One grounding: (variable, object or value) by source name.
pub type Grounding = Vec<(String, String)>;

/// The most groundings [`groundings`] gives for one clause.
pub const MAX_GROUNDINGS: usize = 16;

/// Every binding of `clause`'s variables, as [`bindings`] makes one, with
/// each structural literal tried at every fact it matches (in the domain's
/// order, so the first grounding is [`bindings`]'); distinct, at most
/// [`MAX_GROUNDINGS`], never empty.
pub fn groundings(
    domain: &Domain,
    clause: &Clause,
    atom: &Term,
    state: &State,
    parts: &[Symbol],
) -> Vec<Grounding> {
    let mut vars: Vec<Option<Symbol>> = vec![None; clause.var_names.len()];
    if let (Term::Compound(_, pattern), Term::Compound(_, objects)) = (&clause.head, atom) {
        for (p, o) in pattern.iter().zip(objects) {
            if let (Term::Var(v), Term::Atom(s)) = (p, o)
                && let Some(slot) = vars.get_mut(*v as usize)
            {
                *slot = Some(*s);
            }
        }
    }
    let body: Vec<&Term> = clause
        .body
        .iter()
        .flat_map(|g| conjuncts(domain, g))
        .collect();
    let mut done: Vec<Vec<Option<Symbol>>> = vec![];
    let mut todo = vec![vars];
    while let Some(mut vars) = todo.pop() {
        if done.len() >= MAX_GROUNDINGS {
            break;
        }
        let ways = loop {
            match body
                .iter()
                .find_map(|lit| bind_one(domain, lit, state, parts, &vars))
            {
                Some(mut ways) if ways.len() == 1 => {
                    for (v, s) in ways.remove(0) {
                        vars[v as usize] = Some(s);
                    }
                }
                other => break other.unwrap_or_default(),
            }
        };
        if ways.is_empty() {
            if !done.contains(&vars) {
                done.push(vars);
            }
            continue;
        }
        // Depth first, the first way first.
        for values in ways.into_iter().rev() {
            let mut next = vars.clone();
            for (v, s) in values {
                next[v as usize] = Some(s);
            }
            todo.push(next);
        }
    }
    // A grounding whose ground structural literals are not facts (a hook
    // on the wrong side) is no grounding of the clause; when every one
    // fails, the first stands, so that the solver still says what holds.
    if done.len() > 1 {
        let fits = |vars: &Vec<Option<Symbol>>| {
            body.iter()
                .all(|lit| structure_holds(domain, lit, vars) != Some(false))
        };
        if done.iter().any(fits) {
            done.retain(fits);
        }
    }
    done.iter()
        .map(|vars| {
            vars.iter()
                .enumerate()
                .filter_map(|(v, s)| {
                    let name = domain.name(*clause.var_names.get(v)?);
                    Some((name.to_string(), domain.name((*s)?).to_string()))
                })
                .collect()
        })
        .collect()
}

/// The ways to bind the unbound variables of `lit`, each a list of
/// (variable, value); `None` when it binds none. A structural literal
/// gives one way per fact it matches, a spatial one the first values that
/// hold.
fn bind_one(
    domain: &Domain,
    lit: &Term,
    state: &State,
    parts: &[Symbol],
    vars: &[Option<Symbol>],
) -> Option<Vec<Vec<(u32, Symbol)>>> {
    let Term::Compound(f, args) = lit else {
        return None;
    };
    let free = free_vars(args, vars);
    if free.is_empty() {
        return None;
    }
    let pred = domain.predicate(domain.name(*f), args.len())?;
    let def = domain.pred(pred);
    let found = match def.kind {
        PredKind::Structural => from_facts(domain, *f, args, vars),
        PredKind::Spatial if !mentions(args, vars, parts) => from_state(
            domain,
            Spatial {
                pred: *f,
                args,
                sorts: &def.args,
            },
            &free,
            state,
            parts,
            vars,
        )
        .map(|v| vec![v]),
        _ => None,
    };
    found.filter(|ways| !ways.is_empty())
}

/// Whether a structural literal with every argument bound is one of the
/// domain's facts; `None` for any other literal.
fn structure_holds(domain: &Domain, lit: &Term, vars: &[Option<Symbol>]) -> Option<bool> {
    let Term::Compound(f, args) = lit else {
        return None;
    };
    let pred = domain.predicate(domain.name(*f), args.len())?;
    if domain.pred(pred).kind != PredKind::Structural || !free_vars(args, vars).is_empty() {
        return None;
    }
    Some(from_facts(domain, *f, args, vars).is_some_and(|ways| !ways.is_empty()))
}

/// The literal's variables that are not bound yet, each once, in order.
fn free_vars(args: &[Term], vars: &[Option<Symbol>]) -> Vec<u32> {
    let mut free = vec![];
    for a in args {
        if let Term::Var(v) = a
            && vars.get(*v as usize).is_some_and(Option::is_none)
            && !free.contains(v)
        {
            free.push(*v);
        }
    }
    free
}

/// True when a bound argument is one of the tool's parts.
fn mentions(args: &[Term], vars: &[Option<Symbol>], parts: &[Symbol]) -> bool {
    args.iter()
        .any(|a| value(a, vars).is_some_and(|s| parts.contains(&s)))
}

/// The object an argument stands for, if bound.
fn value(arg: &Term, vars: &[Option<Symbol>]) -> Option<Symbol> {
    match arg {
        Term::Atom(s) => Some(*s),
        Term::Var(v) => vars.get(*v as usize).copied().flatten(),
        _ => None,
    }
}

/// The bindings of each fact of `f` that matches `args`, in the domain's
/// order, each once.
fn from_facts(
    domain: &Domain,
    f: Symbol,
    args: &[Term],
    vars: &[Option<Symbol>],
) -> Option<Vec<Vec<(u32, Symbol)>>> {
    let mut ways: Vec<Vec<(u32, Symbol)>> = vec![];
    let matches = domain.clauses.iter().filter_map(|c| {
        let Term::Compound(g, fact) = &c.head else {
            return None;
        };
        let is_fact = c.is_fact();
        if *g != f || fact.len() != args.len() || !is_fact {
            return None;
        }
        let mut out: Vec<(u32, Symbol)> = vec![];
        for (a, x) in args.iter().zip(fact) {
            // A number matches the same number (`num_attachment(Handle, 1)`);
            // a variable binds objects and values only.
            let Term::Atom(x) = x else {
                if matches!(a, Term::Var(_)) || a != x {
                    return None;
                }
                continue;
            };
            let bound = value(a, vars).or_else(|| match a {
                Term::Var(v) => out.iter().find(|(w, _)| w == v).map(|(_, s)| *s),
                _ => None,
            });
            match (bound, a) {
                (Some(s), _) if s != *x => return None,
                (None, Term::Var(v)) => out.push((*v, *x)),
                _ => {}
            }
        }
        Some(out)
    });
    for m in matches {
        if !ways.contains(&m) {
            ways.push(m);
        }
    }
    Some(ways)
}

/// A spatial literal to bind: its predicate, its arguments and their
/// parameters' sorts.
struct Spatial<'a> {
    pred: Symbol,
    args: &'a [Term],
    sorts: &'a [SortId],
}

/// The first values of the free variables, from their parameters' sorts,
/// that make the spatial literal `lit` true in `state`.
fn from_state(
    domain: &Domain,
    lit: Spatial,
    free: &[u32],
    state: &State,
    parts: &[Symbol],
    vars: &[Option<Symbol>],
) -> Option<Vec<(u32, Symbol)>> {
    let Spatial {
        pred: f,
        args,
        sorts,
    } = lit;
    let choices: Vec<Vec<Symbol>> = free
        .iter()
        .map(|v| {
            let at = args.iter().position(|a| a == &Term::Var(*v));
            let sort = at.and_then(|i| sorts.get(i).copied());
            sort.map_or_else(Vec::new, |s| candidates(domain, s, parts))
        })
        .collect();
    let mut pick = vec![0usize; free.len()];
    loop {
        let chosen: Option<Vec<(u32, Symbol)>> = free
            .iter()
            .zip(&pick)
            .zip(&choices)
            .map(|((v, &k), c)| c.get(k).map(|s| (*v, *s)))
            .collect();
        let chosen = chosen?;
        let ground: Option<Vec<Term>> = args
            .iter()
            .map(|a| match a {
                Term::Var(v) => chosen
                    .iter()
                    .find(|(w, _)| w == v)
                    .map(|(_, s)| *s)
                    .or_else(|| value(a, vars))
                    .map(Term::Atom),
                t => Some(t.clone()),
            })
            .collect();
        if let Some(g) = ground
            && holds_at(domain, state, &[], &Term::Compound(f, g)) == Some(true)
        {
            return Some(chosen);
        }
        if !advance(&mut pick, &choices) {
            return None;
        }
    }
}

/// The next combination of choices (the last variable fastest); false after
/// the last.
fn advance(pick: &mut [usize], choices: &[Vec<Symbol>]) -> bool {
    for i in (0..pick.len()).rev() {
        pick[i] += 1;
        if pick[i] < choices[i].len() {
            return true;
        }
        pick[i] = 0;
    }
    false
}

/// The objects (not the tool's own parts) and enumeration values of `sort`
/// and its subsorts, in the domain's order.
fn candidates(domain: &Domain, sort: SortId, parts: &[Symbol]) -> Vec<Symbol> {
    let objects = domain
        .objects
        .iter()
        .filter(|o| domain.is_subsort(o.sort, sort) && !parts.contains(&o.name))
        .map(|o| o.name);
    let values = (0..domain.sorts.len())
        .filter_map(|i| {
            let id = SortId(i as u32);
            let def = domain.sort(id);
            def.values.as_ref().filter(|_| domain.is_subsort(id, sort))
        })
        .flatten()
        .copied();
    let mut out: Vec<Symbol> = vec![];
    for s in objects.chain(values) {
        if !out.contains(&s) {
            out.push(s);
        }
    }
    out
}
