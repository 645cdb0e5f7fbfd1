//! The tool of an experiment, chosen by structural similarity (the paper's
//! algorithm 2, after Haber 2015).
//!
//! A tool is judged by the structural literals of the two boundaries, with
//! the head's part argument (`Handle`) bound to the tool's handle (its
//! first part); every other variable (`Hook`) ranges over what the domain's
//! facts allow:
//!
//! * it **qualifies** when it satisfies all of hg's structural literals
//!   together (the *primary* properties: what every failure so far taught);
//! * its **score** is the number of hs's structural literals (the
//!   *secondary* properties: what held every time it worked) that it
//!   satisfies, each together with hg's (so `Hook` means the same part in
//!   both).
//!
//! The best tool is the qualifying one with the highest score, the first
//! in the given order on a tie. The engine decides every literal against
//! the domain's structural facts. The learner and `faber eval` then ask the
//! constraint solver which of the qualifying tools it can place, and with
//! how much room ([`crate::run::choose_tool`]): this module judges tools by
//! their structure alone.

use crate::reduce::align;
use crate::{Background, LearnError, clause};
use faber_ir::ir::{Clause, PredKind, State, Symbol, Term};

/// How a tool fares against a hypothesis.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Score {
    /// It satisfies all of hg's structural literals together.
    pub qualifies: bool,
    /// How many of hg's structural literals it satisfies, one by one.
    pub primary: usize,
    /// How many structural literals hg has.
    pub primary_of: usize,
    /// How many of hs's structural literals it satisfies (each with hg's).
    pub secondary: usize,
    /// How many structural literals hs has.
    pub secondary_of: usize,
}

/// The head position of the part the tool is judged by: the first head
/// argument whose declared sort is `part` or below it (else the first).
fn part_position(bg: &Background, head: &Term) -> usize {
    let d = bg.domain();
    let part = d.sort_named("part");
    bg.arg_sorts(head)
        .and_then(|ss| {
            ss.iter()
                .position(|s| part.is_some_and(|p| d.is_subsort(*s, p)))
        })
        .unwrap_or(0)
}

/// The structural literals of a list.
fn structural(bg: &Background, lits: &[Term]) -> Vec<Term> {
    lits.iter()
        .filter(|l| bg.kind(l) == Some(PredKind::Structural))
        .cloned()
        .collect()
}

/// Scores `tool` against hg and hs (see the module docs). A tool the domain
/// does not define scores nothing and does not qualify. `state`, when given,
/// is the state the engine runs in (structural literals do not need one).
pub fn score(
    bg: &mut Background,
    hs: &Clause,
    hg: &Clause,
    tool: Symbol,
    state: Option<&State>,
) -> Result<Score, LearnError> {
    let (hg_lits, _) = align(bg, hg, hs);
    let primary = structural(bg, &hg_lits);
    let secondary = structural(bg, &clause::literals(bg, &hs.body));
    let mut out = Score {
        qualifies: false,
        primary: 0,
        primary_of: primary.len(),
        secondary: 0,
        secondary_of: secondary.len(),
    };
    let handle = bg
        .domain()
        .tools
        .iter()
        .find(|t| t.name == tool)
        .and_then(|t| t.parts.first())
        .map(|p| p.object);
    let Some(handle) = handle else {
        return Ok(out);
    };
    let pos = part_position(bg, &hs.head);
    let Some(Term::Var(hv)) = (match &hs.head {
        Term::Compound(_, a) => a.get(pos).cloned(),
        _ => None,
    }) else {
        return Ok(out);
    };
    let bind = |t: &Term| {
        clause::map_vars(t, &mut |v| {
            if v == hv {
                Term::Atom(handle)
            } else {
                Term::Var(v)
            }
        })
    };
    let primary: Vec<Term> = primary.iter().map(bind).collect();
    let secondary: Vec<Term> = secondary.iter().map(bind).collect();
    for l in &primary {
        if bg.holds(l, state)? {
            out.primary += 1;
        }
    }
    out.qualifies = bg.holds(&clause::conjunction(bg, &primary), state)?;
    for l in &secondary {
        let mut conj = primary.clone();
        conj.push(l.clone());
        if bg.holds(&clause::conjunction(bg, &conj), state)? {
            out.secondary += 1;
        }
    }
    Ok(out)
}

/// The qualifying tools of `tools` with their scores (hs's structural
/// literals they satisfy), best first: by score, then in `tools`' order.
pub fn ranked(
    bg: &mut Background,
    hs: &Clause,
    hg: &Clause,
    tools: &[Symbol],
) -> Result<Vec<(Symbol, usize)>, LearnError> {
    let mut scored = vec![];
    for &t in tools {
        let s = score(bg, hs, hg, t, None)?;
        if s.qualifies {
            scored.push((t, s.secondary));
        }
    }
    // A stable sort keeps `tools`' order among equal scores.
    scored.sort_by_key(|s| std::cmp::Reverse(s.1));
    Ok(scored)
}

/// The best of `tools` for the hypothesis: the qualifying tool with the
/// highest score, the first in `tools`' order on a tie; `None` when none
/// qualifies.
pub fn best_tool(
    bg: &mut Background,
    hs: &Clause,
    hg: &Clause,
    tools: &[Symbol],
) -> Result<Option<Symbol>, LearnError> {
    Ok(ranked(bg, hs, hg, tools)?.first().map(|(t, _)| *t))
}
