//! Grounding a hypothesis clause for the solver: the bindings of its
//! variables, from the ground concept atom and the observed state.
//!
//! The head binds its variables to the atom's objects (`tool_pose(Handle,
//! Box)` with `tool_pose(hook_n3_handle, cube)`). The body's other
//! variables are bound greedily, repeating until nothing changes: a
//! structural literal by the first of the domain's facts that matches
//! (`attached(Handle, Hook)` binds `Hook`), a spatial literal that mentions
//! none of the tool's parts by the first objects or enumeration values of
//! its parameters' sorts that make it true in the state (`in_tube(Box,
//! Tube)` binds `Tube`). Literals about the tool's parts are the solver's to
//! make true, so they bind nothing. Greedy, not a search: a clause whose
//! first match leads nowhere is the logic engine's business, not this one.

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
    while body
        .iter()
        .any(|lit| bind_one(domain, lit, state, parts, &mut vars))
    {}
    vars.iter()
        .enumerate()
        .filter_map(|(v, s)| {
            let name = domain.name(*clause.var_names.get(v)?);
            Some((name.to_string(), domain.name((*s)?).to_string()))
        })
        .collect()
}

/// Binds the unbound variables of one literal where it can; true when it
/// bound any.
fn bind_one(
    domain: &Domain,
    lit: &Term,
    state: &State,
    parts: &[Symbol],
    vars: &mut [Option<Symbol>],
) -> bool {
    let Term::Compound(f, args) = lit else {
        return false;
    };
    let free = free_vars(args, vars);
    if free.is_empty() {
        return false;
    }
    let Some(pred) = domain.predicate(domain.name(*f), args.len()) else {
        return false;
    };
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
        ),
        _ => None,
    };
    match found {
        Some(values) => {
            for (v, s) in values {
                vars[v as usize] = Some(s);
            }
            true
        }
        None => false,
    }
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

/// The bindings of the first fact of `f` that matches `args`.
fn from_facts(
    domain: &Domain,
    f: Symbol,
    args: &[Term],
    vars: &[Option<Symbol>],
) -> Option<Vec<(u32, Symbol)>> {
    domain.clauses.iter().find_map(|c| {
        let Term::Compound(g, fact) = &c.head else {
            return None;
        };
        let is_fact = c.is_fact();
        if *g != f || fact.len() != args.len() || !is_fact {
            return None;
        }
        let mut out: Vec<(u32, Symbol)> = vec![];
        for (a, x) in args.iter().zip(fact) {
            let Term::Atom(x) = x else { return None };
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
    })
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
