//! The yaw a tool was seen at: what the executive places a tool at when a
//! hypothesis has shown how its tool lies.
//!
//! A positive example's state holds the extents of the tool's parts where
//! they lay when the concept held (the teacher's placement, or where an
//! experiment's solver put them). Of the candidate yaws, the one at which
//! the tool's definition ([`faber_solve::pose::placed_parts`]) gives each
//! part the size and the offset from the handle that the state shows is
//! the yaw it was seen at. A bar alone cannot tell 0 from 180 degrees (nor
//! 90 from 270): the earlier candidate is taken. A hypothesis with no such
//! example (written by hand, without examples) takes the domain's
//! demonstrations' yaws ([`demo_yaws`]): the teacher's.

use faber_ir::ir::{Domain, Example, Extent, Hypothesis, Label, State, Term, ToolDef};
use faber_solve::pose::placed_parts;

/// How far (metres, summed over a part's size and offset) the seen parts
/// may be from the definition's at a yaw for the yaw to count as seen:
/// perception's error is millimetres, a wrong yaw's decimetres.
pub const YAW_MATCH: f64 = 0.02;

/// The distinct yaws of `hypothesis`'s positive examples, in example order,
/// each from `candidates` ([`seen_yaw`]); empty when no positive shows its
/// tool.
pub fn example_yaws(d: &Domain, hypothesis: &Hypothesis, candidates: &[f64]) -> Vec<f64> {
    distinct(
        hypothesis
            .examples
            .iter()
            .filter(|e| e.label == Label::Positive)
            .filter_map(|e| seen_yaw(d, e, candidates)),
    )
}

/// The yaws a tool is placed at by `hypothesis` among `candidates`: its
/// positive examples' ([`example_yaws`]), or when none shows its tool the
/// domain's demonstrations' ([`demo_yaws`]); empty when neither does.
pub fn seen_yaws(d: &Domain, hypothesis: &Hypothesis, candidates: &[f64]) -> Vec<f64> {
    let seen = example_yaws(d, hypothesis, candidates);
    if seen.is_empty() {
        demo_yaws(d, candidates)
    } else {
        seen
    }
}

/// The distinct yaws of `d`'s demonstrations (the tool of each one's action
/// in its state), in the domain's order.
pub fn demo_yaws(d: &Domain, candidates: &[f64]) -> Vec<f64> {
    distinct(
        d.demos
            .iter()
            .filter_map(|demo| yaw_in(d, &demo.action, &demo.state, candidates)),
    )
}

/// `yaws` each once, in order.
fn distinct(yaws: impl Iterator<Item = f64>) -> Vec<f64> {
    let mut out: Vec<f64> = vec![];
    for y in yaws {
        if !out.contains(&y) {
            out.push(y);
        }
    }
    out
}

/// The candidate yaw at which the example's tool (the tool of the first of
/// its atom's objects that is a tool's part) matches its parts' extents in
/// the example's state within [`YAW_MATCH`] per part; `None` when the state
/// lacks a part or no candidate matches.
pub fn seen_yaw(d: &Domain, example: &Example, candidates: &[f64]) -> Option<f64> {
    yaw_in(d, &example.atom, &example.state, candidates)
}

/// [`seen_yaw`] of the tool that `atom` names (the tool itself or one of
/// its parts, its first such argument) in `state`.
fn yaw_in(d: &Domain, atom: &Term, state: &State, candidates: &[f64]) -> Option<f64> {
    let Term::Compound(_, args) = atom else {
        return None;
    };
    let tool: &ToolDef = args.iter().find_map(|a| match a {
        Term::Atom(s) => d
            .tools
            .iter()
            .find(|t| t.name == *s || t.parts.iter().any(|p| p.object == *s)),
        _ => None,
    })?;
    let seen: Vec<Extent> = tool
        .parts
        .iter()
        .map(|p| {
            state
                .extents
                .iter()
                .find(|(o, _)| *o == p.object)
                .map(|(_, e)| *e)
        })
        .collect::<Option<_>>()?;
    let centre = |e: &Extent| [(e.xmin + e.xmax) / 2.0, (e.ymin + e.ymax) / 2.0];
    let handle = centre(seen.first()?);
    let mismatch = |yaw: f64| -> f64 {
        placed_parts(d, tool, yaw)
            .iter()
            .zip(&seen)
            .map(|(p, e)| {
                let c = centre(e);
                let off = [c[0] - handle[0], c[1] - handle[1]];
                let size = [e.xmax - e.xmin, e.ymax - e.ymin];
                (off[0] - p.offset[0]).abs()
                    + (off[1] - p.offset[1]).abs()
                    + (size[0] - 2.0 * p.half[0]).abs()
                    + (size[1] - 2.0 * p.half[1]).abs()
            })
            .fold(0.0, f64::max)
    };
    let (yaw, err) = candidates.iter().map(|&y| (y, mismatch(y))).fold(
        None,
        |best: Option<(f64, f64)>, (y, m)| match best {
            Some((_, b)) if b <= m => best,
            _ => Some((y, m)),
        },
    )?;
    (err <= YAW_MATCH).then_some(yaw)
}
