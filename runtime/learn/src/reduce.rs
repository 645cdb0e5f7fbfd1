//! The most general clause specialised against a negative example:
//! negative-based reduction (Muggleton & Feng 1990, as in Golem; the
//! paper's §4.3).
//!
//! hg covers a failure it should not. hs does not cover it (it was false
//! somewhere in the failure's state), so some of hs's literals, added to
//! hg, rule it out. Reduction looks for few of them:
//!
//! 1. hg's literals are read in hs's variables (the head by position, the
//!    rest by name), so that a literal taken from hs shares hg's variables.
//! 2. A literal may only be added with its **link** to the head: the
//!    fewest hs literals that connect one of its variables, through shared
//!    variables, to the head's or hg's (`narrower(Hook, Handle)` needs no
//!    link, `in_tube_side(Hook, Tube, right)` needs `attached(Handle, Hook)`
//!    to say which hook, and `in_tube(Hook, Tube)` would do for the tube).
//! 3. **Greedy step:** of the literals that, with their links, make hg stop
//!    covering the negative (the engine decides, in the example's state),
//!    the one needing the fewest literals is added, ties broken by hs's
//!    order.
//! 4. When no single literal does it, Golem's step: the shortest prefix of
//!    hs (with links) that does it is found, its last literal is kept with
//!    its link, and the search starts again from the clause so grown.
//! 5. When even all of hs with hg does not rule it out, hg is returned
//!    unchanged and [`Reduced::excluded`] says so.
//!
//! The added literals go after hg's own, in hs's order (so each finds its
//! link's variables bound when the engine runs the clause).

use crate::{Background, LearnError, clause};
use faber_ir::ir::{Clause, Example, Term};
use std::collections::HashMap;

/// What a reduction did.
#[derive(Debug, Clone, PartialEq)]
pub struct Reduced {
    /// The specialised clause (hg unchanged when nothing excluded the
    /// example).
    pub clause: Clause,
    /// True when the clause does not cover the negative example.
    pub excluded: bool,
    /// The literals added to hg, in the clause's variables.
    pub added: Vec<Term>,
}

/// hg read in hs's variables: head by position, others by name, the rest
/// fresh past hs's.
pub fn align(bg: &Background, hg: &Clause, hs: &Clause) -> (Vec<Term>, Vec<faber_ir::ir::Symbol>) {
    let mut map: HashMap<u32, u32> = HashMap::new();
    if let (Term::Compound(_, xs), Term::Compound(_, ys)) = (&hg.head, &hs.head) {
        for (x, y) in xs.iter().zip(ys) {
            if let (Term::Var(x), Term::Var(y)) = (x, y) {
                map.entry(*x).or_insert(*y);
            }
        }
    }
    let anon = bg.domain().symbols.get("_");
    let ns = hs.var_count() as u32;
    let mut names: Vec<_> = (0..ns as usize)
        .map(|v| {
            hs.var_names
                .get(v)
                .copied()
                .unwrap_or_else(|| bg.var_name("X", &[]))
        })
        .collect();
    let mut next = ns;
    for x in 0..hg.var_count() as u32 {
        if map.contains_key(&x) {
            continue;
        }
        let name = hg.var_names.get(x as usize).copied();
        let taken: Vec<u32> = map.values().copied().collect();
        let by_name = name.filter(|n| Some(*n) != anon).and_then(|n| {
            (0..ns).find(|y| hs.var_names.get(*y as usize) == Some(&n) && !taken.contains(y))
        });
        match by_name {
            Some(y) => {
                map.insert(x, y);
            }
            None => {
                map.insert(x, next);
                names.push(name.unwrap_or_else(|| bg.var_name("X", &names)));
                next += 1;
            }
        }
    }
    let lits = clause::literals(bg, &hg.body)
        .iter()
        .map(|l| clause::map_vars(l, &mut |v| Term::Var(map.get(&v).copied().unwrap_or(v))))
        .collect();
    (lits, names)
}

/// The cheapest link of each hs literal: the hs literals (indices) it needs
/// to reach the head's or `known` variables, itself included; `None` for
/// literals with no variable or none that can be reached.
fn links(lits: &[Term], known: &[u32]) -> Vec<Option<Vec<usize>>> {
    let mut reach: HashMap<u32, Vec<usize>> = known.iter().map(|v| (*v, Vec::new())).collect();
    let vars: Vec<Vec<u32>> = lits.iter().map(clause::vars_of).collect();
    let mut changed = true;
    while changed {
        changed = false;
        for (i, vs) in vars.iter().enumerate() {
            let Some(best) = vs
                .iter()
                .filter_map(|v| reach.get(v))
                .min_by_key(|c| c.len())
                .cloned()
            else {
                continue;
            };
            let mut chain = best;
            if !chain.contains(&i) {
                chain.push(i);
            }
            for v in vs {
                let better = reach.get(v).is_none_or(|c| c.len() > chain.len());
                if better {
                    reach.insert(*v, chain.clone());
                    changed = true;
                }
            }
        }
    }
    vars.iter()
        .enumerate()
        .map(|(i, vs)| {
            let best = vs
                .iter()
                .filter_map(|v| reach.get(v))
                .min_by_key(|c| c.len())?;
            let mut chain = best.clone();
            if !chain.contains(&i) {
                chain.push(i);
            }
            chain.sort_unstable();
            Some(chain)
        })
        .collect()
}

/// Specialises `hg` with literals of `hs` until it no longer covers the
/// negative example (see the module docs). Coverage is the engine's, in the
/// example's state.
pub fn specialise(
    bg: &mut Background,
    hg: &Clause,
    hs: &Clause,
    negative: &Example,
) -> Result<Reduced, LearnError> {
    if !bg.covers(hg, &negative.atom, &negative.state)? {
        return Ok(Reduced {
            clause: hg.clone(),
            excluded: true,
            added: Vec::new(),
        });
    }
    let (base, names) = align(bg, hg, hs);
    let cands: Vec<Term> = clause::literals(bg, &hs.body)
        .into_iter()
        .filter(|l| !base.contains(l))
        .collect();
    let head = hs.head.clone();
    let make = |bg: &Background, chosen: &[usize]| {
        let mut idx = chosen.to_vec();
        idx.sort_unstable();
        idx.dedup();
        let mut lits = base.clone();
        lits.extend(idx.iter().map(|i| cands[*i].clone()));
        Clause {
            head: head.clone(),
            body: clause::body(bg, &lits),
            var_names: names.clone(),
            span: hg.span,
        }
    };
    let all: Vec<usize> = (0..cands.len()).collect();
    let full = make(bg, &all);
    if bg.covers(&full, &negative.atom, &negative.state)? {
        return Ok(Reduced {
            clause: hg.clone(),
            excluded: false,
            added: Vec::new(),
        });
    }
    let mut chosen: Vec<usize> = Vec::new();
    loop {
        let mut known = clause::vars_of(&head);
        for l in &base {
            clause::vars(l, &mut known);
        }
        for i in &chosen {
            clause::vars(&cands[*i], &mut known);
        }
        let link = links(&cands, &known);
        // Greedy: the cheapest single literal (with its link) that excludes.
        let mut best: Option<(usize, Vec<usize>)> = None;
        for (i, l) in link.iter().enumerate() {
            let Some(chain) = l else { continue };
            if chosen.contains(&i) {
                continue;
            }
            let extra: Vec<usize> = chain
                .iter()
                .copied()
                .filter(|j| !chosen.contains(j))
                .collect();
            if best.as_ref().is_some_and(|(_, b)| b.len() <= extra.len()) {
                continue;
            }
            let mut with = chosen.clone();
            with.extend(&extra);
            if !bg.covers(&make(bg, &with), &negative.atom, &negative.state)? {
                best = Some((i, extra));
            }
        }
        if let Some((_, extra)) = best {
            chosen.extend(extra);
            break;
        }
        // Golem's step: the shortest prefix that excludes; keep its last.
        let mut grown = false;
        for k in 1..=cands.len() {
            let mut with = chosen.clone();
            for (j, l) in link.iter().enumerate().take(k) {
                if let Some(chain) = l {
                    with.extend(chain);
                } else {
                    with.push(j);
                }
            }
            if !bg.covers(&make(bg, &with), &negative.atom, &negative.state)? {
                let last = k - 1;
                let mut add = link[last].clone().unwrap_or_else(|| vec![last]);
                add.retain(|j| !chosen.contains(j));
                grown = !add.is_empty();
                chosen.extend(add);
                break;
            }
        }
        if !grown {
            chosen = all.clone();
            break;
        }
        if !bg.covers(&make(bg, &chosen), &negative.atom, &negative.state)? {
            break;
        }
    }
    chosen.sort_unstable();
    chosen.dedup();
    let raw = make(bg, &chosen);
    let out = clause::canonical(bg, &raw);
    // The added literals in the output's numbering: the same positions
    // after hg's own literals.
    let out_lits = clause::literals(bg, &out.body);
    let base_len = {
        let mut b = base.clone();
        clause::dedup(&mut b);
        b.len()
    };
    let added = out_lits
        .get(base_len..)
        .map(<[Term]>::to_vec)
        .unwrap_or_default();
    let excluded = !bg.covers(&out, &negative.atom, &negative.state)?;
    Ok(Reduced {
        clause: out,
        excluded,
        added,
    })
}
