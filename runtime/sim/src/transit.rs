//! Transit moves planned around obstacles in joint space: RRT-Connect
//! (Kuffner & LaValle, 2000) with parry3d distance queries as the
//! collision check.
//!
//! A transit move (the hand to above a tool, a held tool carried over its
//! place) has a goal but no path the task prescribes; lowering and pulling
//! are straight lines and stay so (`arm.rs`). The collision model is the
//! scene as it stands when the move is planned: every collider of the arm
//! carried by its joint's frame (the fingers and a held tool with the
//! hand, at their pose relative to it now), and every placed object's
//! collider as an obstacle, which the moving shapes must keep [`MARGIN`]
//! from. The move is the straight joint line when that line is free (so a
//! move with nothing in its way is what it was without a planner); else
//! RRT-Connect joins trees grown from both ends, the path is shortcut and
//! then streamed like any joint path. Everything random is drawn from a
//! generator seeded by the scene's step count, so a trial repeats exactly
//! and the backend's noise stream is not touched.
//!
//! Simplifications, said: the obstacles do not move while the arm does
//! (true of a transit over objects at rest); a start or goal already
//! within the margin (the hand just lifted off a tool) is left to the
//! straight line and to the physics, which reports a collision if one
//! happens; the arm's own links are not checked against each other (the
//! physics disables self-contacts too).

use crate::camera::Rng;
use crate::kin::{Chain, DOF, Target};
use crate::world::SimScene;
use faber_ir::ir::Symbol;
use faber_world::Failure;
use nalgebra::Isometry3;
use rapier3d::parry::bounding_volume::BoundingVolume;
use rapier3d::prelude::*;

/// How far the arm and what it holds keep from every object on a planned
/// transit (metres).
pub const MARGIN: f64 = 0.01;

/// The joint step at which an edge of the search is checked (radians, the
/// largest joint change between two checked poses).
pub const CHECK_STEP: f64 = 0.02;

/// The largest step by which a tree grows (radians, largest joint change).
pub const EXTEND: f64 = 0.2;

/// Samples drawn before the planner gives up.
pub const ITERATIONS: usize = 4000;

/// Shortcuts tried on a path found.
pub const SHORTCUTS: usize = 80;

/// A planned transit: the joint path, and whether it leaves the straight
/// joint line (an obstacle was in the way).
#[derive(Debug, Clone, PartialEq)]
pub struct Transit {
    /// Joint poses, each at most [`crate::arm::JOINT_STEP`] from the last.
    pub path: Vec<[f64; DOF]>,
    /// The straight line was blocked: the path goes around.
    pub detour: bool,
}

/// One moving shape: the arm joint whose frame carries it, its pose in
/// that frame, the shape, and the link's name (or `held tool`).
struct Moving {
    joint: usize,
    local: Isometry3<f64>,
    shape: SharedShape,
    name: String,
}

/// The scene frozen for planning.
struct Model<'a> {
    chain: &'a Chain,
    moving: Vec<Moving>,
    obstacles: Vec<(Pose, SharedShape, Aabb, Symbol)>,
}

impl<'a> Model<'a> {
    /// The model of `w` now; `held` is the held tool's collider (its body's
    /// colliders move with the hand, and are no obstacle).
    fn new(w: &'a SimScene, held: Option<ColliderHandle>) -> Option<Model<'a>> {
        let r = w.robot.as_ref()?;
        let (frames, _) = r.chain.frames(&w.arm_q());
        let at = |c: ColliderHandle| {
            w.physics
                .colliders
                .get(c)
                .map(|c| crate::arm::iso(c.position()))
        };
        let mut moving = vec![];
        for (c, joint) in &r.moving {
            let (Some(pose), Some(col)) = (at(*c), w.physics.colliders.get(*c)) else {
                continue;
            };
            let name = r
                .colliders
                .iter()
                .find(|(_, h)| h == c)
                .map_or_else(String::new, |(n, _)| n.clone());
            moving.push(Moving {
                joint: *joint,
                local: frames[*joint].inverse() * pose,
                shape: col.shared_shape().clone(),
                name,
            });
        }
        let held_body = held.and_then(|h| w.bodies.iter().find(|b| b.collider == h));
        if let Some(b) = held_body {
            for c in &b.colliders {
                if let (Some(pose), Some(col)) = (at(*c), w.physics.colliders.get(*c)) {
                    moving.push(Moving {
                        joint: DOF - 1,
                        local: frames[DOF - 1].inverse() * pose,
                        shape: col.shared_shape().clone(),
                        name: "held tool".into(),
                    });
                }
            }
        }
        let mut obstacles = vec![];
        for b in &w.bodies {
            if held_body.is_some_and(|h| h.body == b.body) {
                continue;
            }
            for c in &b.colliders {
                if let Some(col) = w.physics.colliders.get(*c) {
                    let pose = *col.position();
                    let aabb = col.shape().compute_aabb(&pose).loosened(MARGIN as f32);
                    obstacles.push((pose, col.shared_shape().clone(), aabb, b.object));
                }
            }
        }
        Some(Model {
            chain: &r.chain,
            moving,
            obstacles,
        })
    }

    /// The first moving shape within [`MARGIN`] of an obstacle at `q`: its
    /// name and the object.
    fn hit(&self, q: &[f64; DOF]) -> Option<(String, Symbol)> {
        let (frames, _) = self.chain.frames(q);
        for m in &self.moving {
            let pose = crate::arm::pose(&(frames[m.joint] * m.local));
            let aabb = m.shape.compute_aabb(&pose);
            for (op, os, oa, object) in &self.obstacles {
                if !aabb.intersects(oa) {
                    continue;
                }
                let near =
                    rapier3d::parry::query::distance(&pose, m.shape.as_ref(), op, os.as_ref())
                        .map_or(true, |d| f64::from(d.distance) < MARGIN);
                if near {
                    return Some((m.name.clone(), *object));
                }
            }
        }
        None
    }

    /// The first hit on the straight joint line from `a` to `b` (checked
    /// every [`CHECK_STEP`], `a` itself not checked).
    fn edge_hit(&self, a: &[f64; DOF], b: &[f64; DOF]) -> Option<(String, Symbol)> {
        let n = (crate::kin::dist(a, b) / CHECK_STEP).ceil().max(1.0) as usize;
        (1..=n).find_map(|k| self.hit(&lerp(a, b, k as f64 / n as f64)))
    }
}

fn lerp(a: &[f64; DOF], b: &[f64; DOF], s: f64) -> [f64; DOF] {
    let mut q = [0.0; DOF];
    for i in 0..DOF {
        q[i] = a[i] + (b[i] - a[i]) * s;
    }
    q
}

/// `from` stepped toward `to` by at most [`EXTEND`] (largest joint change).
fn toward(from: &[f64; DOF], to: &[f64; DOF]) -> [f64; DOF] {
    let d = crate::kin::dist(from, to);
    if d <= EXTEND {
        *to
    } else {
        lerp(from, to, EXTEND / d)
    }
}

/// A tree of joint poses, each with its parent's index.
struct Tree {
    nodes: Vec<[f64; DOF]>,
    parents: Vec<usize>,
}

impl Tree {
    fn new(root: [f64; DOF]) -> Tree {
        Tree {
            nodes: vec![root],
            parents: vec![0],
        }
    }

    fn nearest(&self, q: &[f64; DOF]) -> usize {
        let sq = |a: &[f64; DOF]| a.iter().zip(q).map(|(x, y)| (x - y) * (x - y)).sum::<f64>();
        let mut best = (0, f64::INFINITY);
        for (i, n) in self.nodes.iter().enumerate() {
            let d = sq(n);
            if d < best.1 {
                best = (i, d);
            }
        }
        best.0
    }

    /// The path from the root to node `i`.
    fn path_to(&self, mut i: usize) -> Vec<[f64; DOF]> {
        let mut out = vec![self.nodes[i]];
        while i != 0 {
            i = self.parents[i];
            out.push(self.nodes[i]);
        }
        out.reverse();
        out
    }
}

/// RRT-Connect from `a` to `b`: the path (both ends included), or `None`
/// after [`ITERATIONS`] samples.
fn connect(model: &Model, a: [f64; DOF], b: [f64; DOF], rng: &mut Rng) -> Option<Vec<[f64; DOF]>> {
    let limits: Vec<(f64, f64)> = model
        .chain
        .joints
        .iter()
        .map(|j| (j.lower, j.upper))
        .collect();
    let mut trees = (Tree::new(a), Tree::new(b));
    let mut swapped = false;
    for _ in 0..ITERATIONS {
        let mut sample = [0.0; DOF];
        for (v, (lo, hi)) in sample.iter_mut().zip(&limits) {
            *v = lo + (hi - lo) * rng.uniform();
        }
        let Some(i) = extend_free(&mut trees.0, model, &sample) else {
            std::mem::swap(&mut trees.0, &mut trees.1);
            swapped = !swapped;
            continue;
        };
        let target = trees.0.nodes[i];
        // Connect: the other tree grows toward the new node until it
        // reaches it or is blocked.
        let mut reached = None;
        loop {
            match extend_free(&mut trees.1, model, &target) {
                Some(j) if trees.1.nodes[j] == target => {
                    reached = Some(j);
                    break;
                }
                Some(_) => {}
                None => break,
            }
        }
        if let Some(j) = reached {
            let mut first = trees.0.path_to(i);
            let mut second = trees.1.path_to(j);
            second.reverse();
            first.extend(second.into_iter().skip(1));
            if swapped {
                first.reverse();
            }
            return Some(first);
        }
        std::mem::swap(&mut trees.0, &mut trees.1);
        swapped = !swapped;
    }
    None
}

/// [`Tree::extend`], the step's edge free of hits.
fn extend_free(tree: &mut Tree, model: &Model, q: &[f64; DOF]) -> Option<usize> {
    let near = tree.nearest(q);
    let new = toward(&tree.nodes[near], q);
    if model.edge_hit(&tree.nodes[near], &new).is_some() {
        return None;
    }
    tree.nodes.push(new);
    tree.parents.push(near);
    Some(tree.nodes.len() - 1)
}

/// Shortens `path` by joining random pairs of its poses whose straight
/// line is free.
fn shortcut(model: &Model, mut path: Vec<[f64; DOF]>, rng: &mut Rng) -> Vec<[f64; DOF]> {
    for _ in 0..SHORTCUTS {
        if path.len() < 3 {
            break;
        }
        let n = path.len();
        let i = (rng.uniform() * (n - 2) as f64) as usize % (n - 2);
        let j = i + 2 + (rng.uniform() * (n - i - 2) as f64) as usize % (n - i - 2);
        if model.edge_hit(&path[i], &path[j]).is_none() {
            path.drain(i + 1..j);
        }
    }
    path
}

/// `path`'s poses joined by steps of at most [`crate::arm::JOINT_STEP`],
/// its first pose left out (the arm is there).
fn densify(path: &[[f64; DOF]]) -> Vec<[f64; DOF]> {
    let mut out = vec![];
    for w in path.windows(2) {
        let n = (crate::kin::dist(&w[0], &w[1]) / crate::arm::JOINT_STEP)
            .ceil()
            .max(1.0) as usize;
        out.extend((1..=n).map(|k| lerp(&w[0], &w[1], k as f64 / n as f64)));
    }
    out
}

impl SimScene {
    /// A transit move of the tool point to `target` from the arm's pose
    /// now, around the objects in its way (see the module); `held` is the
    /// held tool's collider. Unreachable when the target has no joint
    /// solution or no free path is found.
    pub fn plan_transit(
        &self,
        target: &Target,
        held: Option<ColliderHandle>,
    ) -> Result<Transit, Failure> {
        let r = self
            .robot
            .as_ref()
            .ok_or_else(|| Failure::BadCall("the scene has no robot".into()))?;
        let from = self.arm_q();
        let to = r.chain.solve(target, &from).ok_or(Failure::Unreachable)?;
        let straight = Transit {
            path: densify(&[from, to]),
            detour: false,
        };
        let Some(model) = Model::new(self, held) else {
            return Ok(straight);
        };
        if model.hit(&from).is_some() || model.hit(&to).is_some() {
            return Ok(straight);
        }
        if model.edge_hit(&from, &to).is_none() {
            return Ok(straight);
        }
        let mut rng = Rng::new(self.steps ^ 0x5452_414e_5349_5421);
        let path = connect(&model, from, to, &mut rng).ok_or(Failure::Unreachable)?;
        let path = shortcut(&model, path, &mut rng);
        Ok(Transit {
            path: densify(&path),
            detour: true,
        })
    }

    /// What the straight joint line from the arm's pose now to `target`
    /// first comes within [`MARGIN`] of: the moving link's name and the
    /// object (`None` when the line is free, or the target unreachable).
    pub fn straight_transit_hits(
        &self,
        target: &Target,
        held: Option<ColliderHandle>,
    ) -> Option<(String, Symbol)> {
        let r = self.robot.as_ref()?;
        let from = self.arm_q();
        let to = r.chain.solve(target, &from)?;
        Model::new(self, held)?.edge_hit(&from, &to)
    }

    /// Moves the tool point to `target` through free space, `planned` (the
    /// transit planner's path) or along the straight joint line, at the
    /// transit speed; a link that presses on an object stops the motion
    /// with a collision. For tests and tools that drive the arm directly.
    pub fn move_in_free_space(
        &mut self,
        target: &Target,
        planned: bool,
    ) -> Result<Transit, Failure> {
        let t = if planned {
            self.plan_transit(target, None)?
        } else {
            Transit {
                path: self.plan_joint(target)?,
                detour: false,
            }
        };
        // In free space the fingers touch nothing either.
        self.follow(&t.path, crate::sim::SPEED, &mut |w: &SimScene| {
            let r = w.robot.as_ref()?;
            r.colliders.iter().find_map(|(link, c)| {
                w.bodies
                    .iter()
                    .find(|b| b.colliders.iter().any(|o| w.pressed(*c, *o)))
                    .map(|b| Failure::Collision {
                        with: format!("object #{} (the arm's {link})", b.object.0),
                    })
            })
        })?;
        Ok(t)
    }
}
