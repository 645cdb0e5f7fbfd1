//! The spatial constraint solver (the paper's section 4.2, algorithm 3): a
//! pose for a tool that makes ground spatial literals true.
//!
//! At a fixed yaw every part's extent is affine in the tool's (x, y), so
//! every spatial literal is a set of half-planes in (x, y) ([`linear`]).
//! For each candidate yaw the hg literals are added first, then the hs
//! literals in a seeded shuffled order; a literal that leaves no pose is
//! dropped and named with the earlier literals it conflicts with. A literal
//! that mentions no part of the tool is only checked against the observed
//! state. The pose is the point furthest from the kept constraints'
//! boundaries, up to a margin ([`lp::centre`], good_lp with microlp).
//! Then no part may sit inside an obstacle ([`obstacles`]; a part is its
//! bar, an oriented box, there, while the literals read its axis-aligned
//! extent): the point is checked, and for each collision a separating
//! half-plane (the part on the side of the obstacle it penetrates least,
//! along the obstacle's axes or the bar's) is added and the point solved
//! again; a yaw where no side is feasible is rejected. Of the yaws that
//! remain, the one keeping the most literals wins, then the larger slack.
//!
//! Pure: no IO, no physics.

pub mod ground;
pub mod linear;
pub mod lp;
pub mod obstacles;
pub mod pose;
pub mod rng;

pub use ground::spatial_literals;
pub use linear::{Reason, holds_at, literal_text};
pub use obstacles::Obstacle;

use faber_ir::ir::{CONTACT_TOLERANCE, Domain, Extent, State, Symbol, Term, ToolDef};
use linear::Linear;
use lp::{Centre, Half, centre};
use pose::{Affine, PlacedPart, placed_parts};

/// What to solve: the tool, the literals and the world they are read in.
#[derive(Debug, Clone)]
pub struct Problem<'a> {
    /// The compiled domain (its spatial definitions and names).
    pub domain: &'a Domain,
    /// The tool to place.
    pub tool: &'a ToolDef,
    /// The observed extents of the other objects.
    pub state: &'a State,
    /// Ground spatial literals that must hold (the hypothesis' hg).
    pub hg: Vec<Term>,
    /// Ground spatial literals to satisfy where possible (its hs).
    pub hs: Vec<Term>,
    /// Boxes no part may be inside.
    pub obstacles: Vec<Obstacle>,
}

/// How to solve.
#[derive(Debug, Clone, PartialEq)]
pub struct Options {
    /// Candidate yaws (degrees), tried in order.
    pub yaws: Vec<f64>,
    /// The distance to keep from every constraint boundary where the
    /// region is wide enough (metres); a narrower region is solved at its
    /// centre.
    pub margin: f64,
    /// The seed of the hs literals' order.
    pub seed: u64,
    /// How far every part keeps from a fixed obstacle (a tube's wall),
    /// metres: [`CLEARANCE_PER_NOISE`] times the backend's actuator noise
    /// (the executive sets it from the backend), so that the arm's error
    /// does not put a part placed beside a wall into it.
    pub clearance: f64,
}

/// How many standard deviations of the actuator's noise a part keeps from
/// a fixed obstacle: the arm's error puts a part placed so into a wall
/// about once in 700 placements (a normal beyond three sigmas, one side).
pub const CLEARANCE_PER_NOISE: f64 = 3.0;

/// The default [`Options::clearance`]: [`CLEARANCE_PER_NOISE`] times the
/// simulator's default actuator noise (1 mm).
pub const CLEARANCE: f64 = 0.003;

impl Default for Options {
    fn default() -> Options {
        Options {
            yaws: vec![0.0, 90.0, 180.0, 270.0],
            margin: 0.02,
            seed: 0,
            clearance: CLEARANCE,
        }
    }
}

/// A pose and the account of the literals. Literal indices count hg first,
/// then hs (`hg.len() + j` is hs literal `j`).
#[derive(Debug, Clone, PartialEq)]
pub struct Solution {
    /// The yaw (degrees).
    pub yaw: f64,
    /// The handle's centre, x (metres).
    pub x: f64,
    /// The handle's centre, y (metres).
    pub y: f64,
    /// The least distance from the pose to a kept constraint's boundary
    /// (at most the margin).
    pub slack: f64,
    /// The literals tried, in order: hg, then the shuffled hs.
    pub order: Vec<usize>,
    /// The literals kept, in the order tried.
    pub kept: Vec<usize>,
    /// The literals dropped, with why.
    pub dropped: Vec<(usize, Reason)>,
    /// The separations added to keep parts out of obstacles: `(part, obstacle)`.
    pub separated: Vec<(Symbol, String)>,
    /// Each part's extent at the pose.
    pub parts: Vec<(Symbol, Extent)>,
}

impl Solution {
    /// The account as lines of text, for people: the pose, then each literal
    /// kept or dropped with why, in the order tried.
    pub fn describe(&self, problem: &Problem) -> Vec<String> {
        let d = problem.domain;
        let text =
            |i: usize| literal(problem, i).map_or_else(|| format!("#{i}"), |t| literal_text(d, t));
        let mut out = vec![format!(
            "pose x {:.4} y {:.4} yaw {} (slack {:.4})",
            self.x, self.y, self.yaw, self.slack
        )];
        for &i in &self.order {
            if self.kept.contains(&i) {
                out.push(format!("kept {}", text(i)));
            } else if let Some((_, r)) = self.dropped.iter().find(|(j, _)| *j == i) {
                let why = match r {
                    Reason::NotSpatial => "not a ground spatial literal".to_string(),
                    Reason::NoExtent(o) => format!("no extent for {}", d.name(*o)),
                    Reason::NoCase(v) => format!("no case for {}", d.name(*v)),
                    Reason::FalseInState => {
                        "false in the observed state (mentions no part of the tool)".to_string()
                    }
                    Reason::Infeasible { with } => {
                        let with: Vec<String> = with.iter().map(|&j| text(j)).collect();
                        format!("infeasible with {}", with.join(", "))
                    }
                };
                out.push(format!("dropped {}: {why}", text(i)));
            }
        }
        for (part, obstacle) in &self.separated {
            out.push(format!("kept {} out of {obstacle}", d.name(*part)));
        }
        out
    }
}

/// Why one yaw gave no pose.
#[derive(Debug, Clone, PartialEq)]
pub enum YawFailure {
    /// An hg literal cannot be met.
    Hg {
        /// Its index.
        literal: usize,
        /// Why.
        reason: Reason,
    },
    /// The program failed on constraints it had solved before (a numerical
    /// failure of the simplex, not a geometric one).
    Unsolved,
    /// No literal kept puts the tool anywhere: every spatial literal was
    /// dropped, or none binds a part of this tool (a hypothesis about a
    /// hook, for a tool without one). A pose from nothing but the table's
    /// bounds would send the arm nowhere a person meant.
    Unplaced,
    /// A part cannot be kept out of an obstacle.
    Collision {
        /// The part's object.
        part: Symbol,
        /// The obstacle's name.
        obstacle: String,
    },
}

/// No yaw gave a pose; why, per yaw.
#[derive(Debug, Clone, PartialEq)]
pub struct Infeasible {
    /// `(yaw, failure)` for each candidate yaw.
    pub yaws: Vec<(f64, YawFailure)>,
}

/// Solves `problem`: see the module documentation.
pub fn solve(problem: &Problem, options: &Options) -> Result<Solution, Infeasible> {
    let order = literal_order(problem, options.seed);
    let mut best: Option<Solution> = None;
    let mut failures = vec![];
    for &yaw in &options.yaws {
        match solve_at(problem, (options.margin, options.clearance), yaw, &order) {
            Ok(s) => {
                let better = best.as_ref().is_none_or(|b| {
                    (s.kept.len(), s.slack) > (b.kept.len(), b.slack + lp::FEASIBILITY_EPS)
                });
                if better {
                    best = Some(s);
                }
            }
            Err(f) => failures.push((yaw, f)),
        }
    }
    best.ok_or(Infeasible { yaws: failures })
}

/// hg's indices in order, then hs's shuffled by `seed`.
fn literal_order(problem: &Problem, seed: u64) -> Vec<usize> {
    let n = problem.hg.len();
    let mut hs: Vec<usize> = (n..n + problem.hs.len()).collect();
    rng::shuffle(&mut hs, &mut rng::SplitMix64::new(seed));
    (0..n).chain(hs).collect()
}

/// The literal behind an index.
fn literal<'p>(problem: &'p Problem, i: usize) -> Option<&'p Term> {
    let n = problem.hg.len();
    if i < n {
        problem.hg.get(i)
    } else {
        problem.hs.get(i - n)
    }
}

/// The literals kept so far with their half-planes.
type Kept = Vec<(usize, Vec<Half>)>;

/// All half-planes of `kept` and `extra`.
fn all_halves(kept: &Kept, extra: &[Half]) -> Vec<Half> {
    kept.iter()
        .flat_map(|(_, h)| h.iter().copied())
        .chain(extra.iter().copied())
        .collect()
}

/// Algorithm 3 at one yaw.
fn solve_at(
    problem: &Problem,
    (margin, clearance): (f64, f64),
    yaw: f64,
    order: &[usize],
) -> Result<Solution, YawFailure> {
    let parts = placed_parts(problem.domain, problem.tool, yaw);
    let mut kept: Kept = vec![];
    let mut dropped = vec![];
    // The centre of `kept`'s half-planes, once a literal with any is kept:
    // the obstacle pass starts from it instead of solving the program again.
    let mut at: Option<Centre> = None;
    for &i in order {
        let Some(atom) = literal(problem, i) else {
            continue;
        };
        let reason = match linear::linearise(problem.domain, &parts, problem.state, atom) {
            Ok(Linear::Fixed(true)) => {
                kept.push((i, vec![]));
                continue;
            }
            Ok(Linear::Fixed(false)) => Reason::FalseInState,
            Ok(Linear::Halves(h)) => {
                if let Some(c) = centre(&all_halves(&kept, &h), margin) {
                    kept.push((i, h));
                    at = Some(c);
                    continue;
                }
                Reason::Infeasible {
                    with: conflict(&kept, &h, margin),
                }
            }
            Err(r) => r,
        };
        if i < problem.hg.len() && reason != Reason::NotSpatial {
            return Err(YawFailure::Hg { literal: i, reason });
        }
        dropped.push((i, reason));
    }
    let start = at.ok_or(YawFailure::Unplaced)?;
    let (c, separated) = separate(problem, &parts, &kept, (margin, clearance), start)?;
    Ok(Solution {
        yaw,
        x: c.x,
        y: c.y,
        slack: c.slack,
        order: order.to_vec(),
        kept: kept.iter().map(|(i, _)| *i).collect(),
        dropped,
        separated,
        parts: parts
            .iter()
            .map(|p| (p.object, p.extent(c.x, c.y)))
            .collect(),
    })
}

/// A minimal set of kept literals that `new` is infeasible with (a
/// deletion filter: leave each out in turn and keep it out while the rest
/// stays infeasible).
fn conflict(kept: &Kept, new: &[Half], margin: f64) -> Vec<usize> {
    let mut set: Kept = kept.clone();
    let mut k = 0;
    while k < set.len() {
        let mut without = set.clone();
        without.remove(k);
        if centre(&all_halves(&without, new), margin).is_none() {
            set = without;
        } else {
            k += 1;
        }
    }
    set.into_iter().map(|(i, _)| i).collect()
}

/// The pose of the kept literals (`start`, their centre), with separating
/// half-planes added until no part overlaps an obstacle.
fn separate(
    problem: &Problem,
    parts: &[PlacedPart],
    kept: &Kept,
    (margin, clearance): (f64, f64),
    start: Centre,
) -> Result<(Centre, Vec<(Symbol, String)>), YawFailure> {
    let mut extra: Vec<Half> = vec![];
    let mut separated = vec![];
    let mut c = start;
    for _ in 0..=parts.len() * problem.obstacles.len() {
        let hit = parts.iter().find_map(|p| {
            problem
                .obstacles
                .iter()
                .find(|o| obstacles::part_too_near(p, (c.x, c.y), o, clearance))
                .map(|o| (p, o))
        });
        let Some((part, obstacle)) = hit else {
            return Ok((c, separated));
        };
        let gap = if obstacle.fixed {
            clearance
        } else {
            -CONTACT_TOLERANCE
        };
        let mut sides = separations(part, &obstacle.extent, c, gap);
        sides.sort_by(|a, b| a.0.total_cmp(&b.0));
        let mut moved = None;
        for (_, h) in sides {
            extra.push(h);
            moved = centre(&all_halves(kept, &extra), margin);
            if moved.is_some() {
                break;
            }
            extra.pop();
        }
        let Some(next) = moved else {
            return Err(YawFailure::Collision {
                part: part.object,
                obstacle: obstacle.name.clone(),
            });
        };
        c = next;
        separated.push((part.object, obstacle.name.clone()));
    }
    Err(YawFailure::Unsolved)
}

/// `f ≤ k` as a half-plane.
fn at_most(f: Affine, k: f64) -> Half {
    Half { a: f.a, b: f.b - k }
}

/// `f ≥ k` as a half-plane.
fn at_least(f: Affine, k: f64) -> Half {
    Half {
        a: [-f.a[0], -f.a[1]],
        b: k - f.b,
    }
}

/// The ways to keep `part` out of `o`, each with how far the part would
/// move from `c`: its extent left of, right of, in front of or behind `o`
/// (touching within the contact tolerance is allowed) and, for a turned
/// bar, the bar on either side of `o` along its own two axes (the
/// separating axes of [`obstacles::part_gap`]).
fn separations(part: &PlacedPart, o: &Extent, c: Centre, gap: f64) -> Vec<(f64, Half)> {
    let mut sides = extent_separations(part, o, c, gap).to_vec();
    if !part.is_axis_aligned() {
        let oc = [(o.xmin + o.xmax) / 2.0, (o.ymin + o.ymax) / 2.0];
        let oh = [(o.xmax - o.xmin) / 2.0, (o.ymax - o.ymin) / 2.0];
        for n in obstacles::own_axes(part) {
            let reach = part.radius(n) + oh[0] * n[0].abs() + oh[1] * n[1].abs() + gap;
            // The bar's centre minus o's along n, as a function of (x, y).
            let d = Affine {
                a: n,
                b: (part.offset[0] - oc[0]) * n[0] + (part.offset[1] - oc[1]) * n[1],
            };
            let now = d.a[0] * c.x + d.a[1] * c.y + d.b;
            sides.push((reach + now, at_most(d, -reach)));
            sides.push((reach - now, at_least(d, reach)));
        }
    }
    sides
}

/// The four ways to keep `part`'s extent out of `o` (left, right, in front,
/// behind).
fn extent_separations(part: &PlacedPart, o: &Extent, c: Centre, gap: f64) -> [(f64, Half); 4] {
    use faber_ir::ir::Attr;
    let e = part.extent(c.x, c.y);
    let tol = -gap;
    [
        (
            e.xmax - o.xmin,
            at_most(part.attr(Attr::Xmax), o.xmin + tol),
        ),
        (
            o.xmax - e.xmin,
            at_least(part.attr(Attr::Xmin), o.xmax - tol),
        ),
        (
            e.ymax - o.ymin,
            at_most(part.attr(Attr::Ymax), o.ymin + tol),
        ),
        (
            o.ymax - e.ymin,
            at_least(part.attr(Attr::Ymin), o.ymax - tol),
        ),
    ]
}
