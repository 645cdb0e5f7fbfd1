//! The world's values in words, for people: a call, a call's outcome and
//! a halt, each shown with the domain's names (a [`crate::Failure`] names
//! its objects itself and is a `Display` of its own)
//! (`value.shown(&domain)` is a [`std::fmt::Display`]). The commands and
//! the learner's logs print these; nothing here prints.

use crate::backend::{Arg, Call, CallOutcome};
use crate::execute::Halt;
use faber_ir::ir::{Domain, Term};
use std::fmt;

/// A value shown with a domain's names (see [`Shown::shown`]).
pub struct Named<'a, T: ?Sized> {
    domain: &'a Domain,
    value: &'a T,
}

/// Values that are shown with a domain's names.
pub trait Shown {
    /// `self` in words, with `domain`'s names.
    fn shown<'a>(&'a self, domain: &'a Domain) -> Named<'a, Self> {
        Named {
            domain,
            value: self,
        }
    }
}

impl Shown for Call {}
impl Shown for CallOutcome {}
impl Shown for Halt {}

/// A metre figure: four decimals.
fn metres(v: f64) -> String {
    format!("{v:.4}")
}

impl fmt::Display for Named<'_, Call> {
    /// `place_tool(hook_n3, pose(0.0150, 0.5620, 0))`.
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = self.domain;
        let args: Vec<String> = self
            .value
            .args
            .iter()
            .map(|a| match a {
                Arg::Object(s) => d.name(*s).to_string(),
                Arg::Number(x) => format!("{x}"),
                Arg::Pose(p) => format!("pose({}, {}, {})", metres(p.x), metres(p.y), p.yaw),
            })
            .collect();
        write!(f, "{}({})", d.name(self.value.behaviour), args.join(", "))
    }
}

impl fmt::Display for Named<'_, CallOutcome> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.value {
            CallOutcome::Completed => write!(f, "completed"),
            CallOutcome::Failed(x) => write!(f, "failed: {x}"),
        }
    }
}

impl fmt::Display for Named<'_, Halt> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let d = self.domain;
        let t = |t: &Term| faber_solve::literal_text(d, t);
        match self.value {
            Halt::Failed(x) => write!(f, "{x}"),
            Halt::NoPose {
                literal,
                infeasible,
            } => {
                let why: Vec<String> = infeasible
                    .yaws
                    .iter()
                    .map(|(yaw, y)| match y {
                        faber_solve::YawFailure::Hg { literal, .. } => {
                            format!("yaw {yaw}: hg literal {literal} cannot hold")
                        }
                        faber_solve::YawFailure::Unsolved => format!("yaw {yaw}: the LP failed"),
                        faber_solve::YawFailure::Unplaced => {
                            format!("yaw {yaw}: no literal kept says where the tool goes")
                        }
                        faber_solve::YawFailure::Collision { part, obstacle } => {
                            format!("yaw {yaw}: {} cannot keep out of {obstacle}", d.name(*part))
                        }
                    })
                    .collect();
                write!(f, "no pose makes {} true ({})", t(literal), why.join("; "))
            }
            Halt::NoHypothesis(c) => write!(f, "no hypothesis for `{}` to solve with", d.name(*c)),
            Halt::NoTool(term) => write!(f, "no tool to place in {}", t(term)),
            Halt::BadArgument(term) => write!(f, "cannot ground the argument {}", t(term)),
            Halt::Observe(e) => write!(f, "cannot observe the world: {e}"),
        }
    }
}
