//! Driving the arm in the physics: joint position motors, joint paths from
//! Cartesian waypoints by inverse kinematics, the fingers, contacts.
//!
//! A motion is planned whole before anything moves: every waypoint of the
//! tool point's path (spaced at most [`SPACING`]) is solved by
//! [`crate::kin::Chain::solve`], seeded with the previous solution, so an
//! unreachable target is reported before the arm starts. The joint path is
//! then streamed to the motors at the motion's speed, one interpolated
//! target per physics step, and the motion ends when the tool point has
//! settled near its last waypoint (or times out). Motors are rapier's
//! acceleration-based position motors (stiffness 10⁴, damping 400: they
//! settled 45° steps in about 0.2 s without overshoot; `../shared`'s
//! SIM-NOTES measured them), the fingers force-based (a squeeze capped at
//! [`GRIP_FORCE`] with the weld, at the URDF's effort limit with the
//! friction grip, [`crate::grip`]).

use crate::kin::{DOF, Target};
use crate::world::{Robot, SimScene};
use faber_ir::ir::Symbol;
use faber_world::Failure;
use nalgebra::{Isometry3, Quaternion, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// The largest distance between two waypoints of a path (metres).
pub const SPACING: f64 = 0.01;
/// The largest turn between two waypoints (radians).
pub const TURN: f64 = 0.05;
/// The arm motors' stiffness and damping.
pub const ARM_MOTOR: (f32, f32) = (10_000.0, 400.0);
/// The finger motors' stiffness (N/m) and damping.
pub const FINGER_MOTOR: (f32, f32) = (2000.0, 50.0);
/// The fingers' squeeze with the weld (N).
pub const GRIP_FORCE: f32 = 20.0;
/// The finger motors' stiffness (N/m) and damping with the friction grip:
/// stiff enough that a finger stalled on a handle squeezes at its effort
/// limit.
pub const FINGER_SQUEEZE: (f32, f32) = (20_000.0, 200.0);
/// How near the tool point must settle to the end of a motion (metres).
pub const SETTLED: f64 = 0.004;

/// The largest step of a joint-space path (radians).
pub const JOINT_STEP: f64 = 0.02;

/// A motion's checks (contacts, settling) run every this many steps
/// (1/60 s): contacts last longer than that.
pub const CHECK_EVERY: u64 = 4;

/// How far from the end of a motion the tool point may stay when the
/// motion has run its time (metres); further, the motion timed out.
pub const BLOCKED: f64 = 0.015;

/// The contact force above which an arm link touching an object is a
/// collision (newtons): a brush is lighter, a blow or a push heavier.
pub const TOUCH_FORCE: f64 = 5.0;

/// The depth above which an arm link touching an object is a collision
/// (metres), whatever the force.
pub const TOUCH_DEPTH: f64 = 0.001;

/// The deepest interpenetration of a contact pair's points (metres; 0
/// when none penetrates).
fn depth(p: &ContactPair) -> f64 {
    p.manifolds()
        .iter()
        .flat_map(|m| m.points.iter())
        .map(|c| -f64::from(c.dist))
        .fold(0.0, f64::max)
}

/// A rapier pose as an isometry.
pub fn iso(p: &Pose) -> Isometry3<f64> {
    let t = p.translation;
    let r = p.rotation;
    Isometry3::from_parts(
        Translation3::new(f64::from(t.x), f64::from(t.y), f64::from(t.z)),
        UnitQuaternion::new_normalize(Quaternion::new(
            f64::from(r.w),
            f64::from(r.x),
            f64::from(r.y),
            f64::from(r.z),
        )),
    )
}

/// The isometry at (`x`, `y`, `z`) turned `yaw` degrees about +z.
pub fn planar_iso(x: f64, y: f64, z: f64, yaw: f64) -> Isometry3<f64> {
    Isometry3::from_parts(
        Translation3::new(x, y, z),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians()),
    )
}

/// An isometry as a rapier pose.
pub fn pose(i: &Isometry3<f64>) -> Pose {
    let t = i.translation.vector;
    let q = i.rotation.quaternion();
    Pose::from_parts(
        Vec3::new(t.x as f32, t.y as f32, t.z as f32),
        Rotation::from_xyzw(q.i as f32, q.j as f32, q.k as f32, q.w as f32),
    )
}

/// How the arm's joints differ from their commands, as a real arm's do:
/// each joint's constant offset between its encoder and its position, its
/// backlash, and the latency between a command and the motion (all zero in
/// the simulator; the `real` medium's world sets them, `sim::Realism`).
#[derive(Debug, Clone, Default)]
pub(crate) struct Actuation {
    /// Each joint's position less its encoder's reading (radians).
    pub(crate) offsets: [f64; DOF],
    /// Each joint's dead band (radians).
    pub(crate) backlash: f64,
    /// Steps between a command and the motors' taking it.
    pub(crate) latency_steps: u64,
    pending: std::collections::VecDeque<(u64, [f64; DOF])>,
    last: Option<[f64; DOF]>,
    side: [f64; DOF],
}

impl SimScene {
    fn robot_ref(&self) -> Result<&Robot, Failure> {
        self.robot
            .as_ref()
            .ok_or_else(|| Failure::BadCall("the scene has no robot".into()))
    }

    /// The arm's joint values now, as its encoders read them (each joint's
    /// position less its offset, [`Actuation`]).
    pub(crate) fn arm_q(&self) -> [f64; DOF] {
        let mut q = [0.0; DOF];
        if let Some(r) = &self.robot {
            for (v, h) in q.iter_mut().zip(&r.joints) {
                if let Some((mb, id)) = self.physics.multibody_joints.get(*h)
                    && let Some(link) = mb.link(id)
                {
                    *v = f64::from(link.joint().coords()[3]);
                }
            }
        }
        for (v, o) in q.iter_mut().zip(&self.actuation.offsets) {
            *v -= o;
        }
        q
    }

    /// The tool point's pose now (by the kinematics from the joint values).
    pub(crate) fn tcp(&self) -> Option<Isometry3<f64>> {
        self.robot.as_ref().map(|r| r.chain.tcp(&self.arm_q()))
    }

    /// Commands the arm to joint values `q` (as its encoders read them):
    /// the motors' targets are `q` plus each joint's offset, less half its
    /// backlash on the side it last moved from, applied after the
    /// actuation's latency ([`Actuation`]).
    pub(crate) fn set_arm_targets(&mut self, q: &[f64; DOF]) {
        let a = &mut self.actuation;
        if let Some(last) = a.last {
            for i in 0..DOF {
                if q[i] > last[i] + 1e-9 {
                    a.side[i] = 1.0;
                } else if q[i] < last[i] - 1e-9 {
                    a.side[i] = -1.0;
                }
            }
        }
        a.last = Some(*q);
        let mut t = *q;
        for ((v, o), side) in t.iter_mut().zip(&a.offsets).zip(&a.side) {
            *v += o - side * a.backlash / 2.0;
        }
        if a.latency_steps == 0 {
            self.motor_targets(&t);
        } else {
            let due = self.steps + a.latency_steps;
            a.pending.push_back((due, t));
        }
    }

    /// Applies the commands whose latency has passed (each step).
    pub(crate) fn apply_due_targets(&mut self) {
        let mut due = None;
        while let Some((at, _)) = self.actuation.pending.front() {
            if *at > self.steps {
                break;
            }
            due = self.actuation.pending.pop_front().map(|(_, t)| t);
        }
        if let Some(t) = due {
            self.motor_targets(&t);
        }
    }

    /// Sets the arm motors' targets (joint positions, offsets included);
    /// each motor's force is capped at its joint's URDF effort limit.
    fn motor_targets(&mut self, q: &[f64; DOF]) {
        let Some(r) = &self.robot else { return };
        for ((h, v), j) in r.joints.iter().zip(q).zip(&r.chain.joints) {
            if let Some((mb, id)) = self.physics.multibody_joints.get_mut(*h)
                && let Some(link) = mb.link_mut(id)
            {
                let d = &mut link.joint.data;
                d.set_motor_model(JointAxis::AngX, MotorModel::AccelerationBased);
                d.set_motor_position(JointAxis::AngX, *v as f32, ARM_MOTOR.0, ARM_MOTOR.1);
                if j.effort > 0.0 {
                    d.set_motor_max_force(JointAxis::AngX, j.effort as f32);
                }
            }
        }
    }

    /// Drives the fingers toward `closing` (0 open … the stroke closed).
    pub(crate) fn set_fingers(&mut self, closing: f64) {
        let Some(r) = &self.robot else { return };
        let (motor, effort) = if self.friction_grip {
            (FINGER_SQUEEZE, r.finger_effort as f32)
        } else {
            (FINGER_MOTOR, GRIP_FORCE)
        };
        for h in r.fingers {
            if let Some((mb, id)) = self.physics.multibody_joints.get_mut(h)
                && let Some(link) = mb.link_mut(id)
            {
                let d = &mut link.joint.data;
                d.set_motor_model(JointAxis::LinX, MotorModel::ForceBased);
                d.set_motor_position(JointAxis::LinX, closing as f32, motor.0, motor.1);
                d.set_motor_max_force(JointAxis::LinX, effort);
            }
        }
    }

    /// Puts the arm at `q` at once, at rest, its motors holding it there.
    pub fn teleport_arm(&mut self, q: &[f64; DOF]) {
        let Some(r) = &self.robot else { return };
        let now = self.arm_q();
        let handles = r.joints;
        let Some((mb, _)) = self.physics.multibody_joints.get_mut(handles[0]) else {
            return;
        };
        mb.forward_kinematics(&self.physics.bodies, true);
        let mut disp = vec![0.0f32; mb.ndofs()];
        for (i, h) in handles.iter().enumerate() {
            let Some((_, id)) = self.physics.multibody_joints.get(*h) else {
                continue;
            };
            let Some((mb, _)) = self.physics.multibody_joints.get(handles[0]) else {
                continue;
            };
            if let Some(link) = mb.link(id)
                && let Some(slot) = disp.get_mut(link.assembly_id())
            {
                *slot = (q[i] - now[i]) as f32;
            }
        }
        if let Some((mb, _)) = self.physics.multibody_joints.get_mut(handles[0]) {
            mb.apply_displacements(&disp);
            mb.generalized_velocity_mut().fill(0.0);
            mb.forward_kinematics(&self.physics.bodies, false);
            mb.update_rigid_bodies(&mut self.physics.bodies, true);
        }
        // At once, whatever the latency; the backlash starts centred.
        let a = &mut self.actuation;
        a.pending.clear();
        a.last = None;
        a.side = [0.0; DOF];
        let mut t = *q;
        for (v, o) in t.iter_mut().zip(&a.offsets) {
            *v += o;
        }
        self.motor_targets(&t);
    }

    /// Whether colliders `a` and `b` touch now.
    pub(crate) fn touching(&self, a: ColliderHandle, b: ColliderHandle) -> bool {
        self.physics
            .narrow_phase
            .contact_pair(a, b)
            .is_some_and(|p| p.has_any_active_contact())
    }

    /// Whether colliders `a` and `b` are in contact and press on each other:
    /// deeper than [`TOUCH_DEPTH`] or harder than [`TOUCH_FORCE`], as the
    /// physics reports the contact (a contact the solver only predicts, at
    /// no depth and no force, is not one).
    pub(crate) fn pressed(&self, a: ColliderHandle, b: ColliderHandle) -> bool {
        let Some(p) = self
            .physics
            .narrow_phase
            .contact_pair(a, b)
            .filter(|p| p.has_any_active_contact())
        else {
            return false;
        };
        let force = f64::from(p.total_impulse_magnitude()) / crate::world::DT;
        force > TOUCH_FORCE || depth(p) > TOUCH_DEPTH
    }

    /// How deep colliders `a` and `b` interpenetrate now, as the physics'
    /// contact points report it (metres; 0 when they do not).
    pub(crate) fn penetration(&self, a: ColliderHandle, b: ColliderHandle) -> f64 {
        self.physics
            .narrow_phase
            .contact_pair(a, b)
            .filter(|p| p.has_any_active_contact())
            .map_or(0.0, depth)
    }

    /// The first object the arm (its links other than the fingers) presses
    /// on ([`SimScene::pressed`]), other than `ignore` (the held tool): the
    /// link's name and the object.
    pub(crate) fn arm_contact(
        &self,
        ignore: Option<ColliderHandle>,
    ) -> Option<(String, faber_ir::ir::Symbol)> {
        let r = self.robot.as_ref()?;
        for (link, c) in &r.colliders {
            if r.finger_colliders.contains(c) {
                continue;
            }
            for b in &self.bodies {
                if Some(b.collider) != ignore && b.colliders.iter().any(|o| self.pressed(*c, *o)) {
                    return Some((link.clone(), b.object));
                }
            }
        }
        None
    }

    /// Plans the joint path through `waypoints` from the arm's pose now:
    /// every waypoint solved, or the first unreachable one is the failure.
    pub(crate) fn plan_path(&self, waypoints: &[Target]) -> Result<Vec<[f64; DOF]>, Failure> {
        let r = self.robot_ref()?;
        let mut seed = self.arm_q();
        let mut from = r.chain.tcp(&seed);
        let mut out = vec![];
        for t in waypoints {
            let d = (t.position - from.translation.vector).norm();
            let a = (t.rotation * from.rotation.inverse()).angle();
            let n = ((d / SPACING).max(a / TURN).ceil() as usize).max(1);
            let start = from;
            for k in 1..=n {
                let s = k as f64 / n as f64;
                let target = Target {
                    position: start.translation.vector.lerp(&t.position, s),
                    rotation: start.rotation.slerp(&t.rotation, s),
                };
                // On the way, 3 mm and 1 degree do; the waypoint itself is
                // solved to the chain's tolerances.
                let q = if k == n {
                    r.chain.solve(&target, &seed)
                } else {
                    r.chain.solve_loose(&target, &seed, 0.003, 0.0175)
                }
                .ok_or(Failure::Unreachable)?;
                // A jump in joint space between close waypoints would swing
                // the arm through the scene: no such path.
                if crate::kin::dist(&q, &seed) > 0.6 && !out.is_empty() {
                    return Err(Failure::Unreachable);
                }
                out.push(q);
                seed = q;
            }
            from = Isometry3::from_parts(Translation3::from(t.position), t.rotation);
        }
        Ok(out)
    }

    /// A joint-space path to `target` (a move in free space): the target
    /// solved from the arm's pose now, then the joints interpolated, each
    /// step at most [`JOINT_STEP`] (streamed like a Cartesian path's
    /// waypoints: at the tool point's speed of 0.25 m/s, 0.5 rad/s).
    pub(crate) fn plan_joint(&self, target: &Target) -> Result<Vec<[f64; DOF]>, Failure> {
        let r = self.robot_ref()?;
        let from = self.arm_q();
        let to = r.chain.solve(target, &from).ok_or(Failure::Unreachable)?;
        let n = ((crate::kin::dist(&from, &to) / JOINT_STEP).ceil() as usize).max(1);
        Ok((1..=n)
            .map(|k| {
                let s = k as f64 / n as f64;
                let mut q = [0.0; DOF];
                for i in 0..DOF {
                    q[i] = from[i] + (to[i] - from[i]) * s;
                }
                q
            })
            .collect())
    }

    /// Streams a joint path to the motors at `speed` (metres per second of
    /// the tool point, about [`SPACING`] per waypoint), steps the physics,
    /// and waits for the tool point to settle. `during` is called after every
    /// step and may stop the motion with a failure.
    pub(crate) fn follow(
        &mut self,
        path: &[[f64; DOF]],
        speed: f64,
        during: &mut dyn FnMut(&SimScene) -> Option<Failure>,
    ) -> Result<(), Failure> {
        self.follow_until(path, speed, during, &mut |_| false)
            .map(|_| ())
    }

    /// [`SimScene::follow`], stopped early, and well, when `done` says so
    /// (a guarded move: checked with `during`): true when it stopped so.
    pub(crate) fn follow_until(
        &mut self,
        path: &[[f64; DOF]],
        speed: f64,
        during: &mut dyn FnMut(&SimScene) -> Option<Failure>,
        done: &mut dyn FnMut(&SimScene) -> bool,
    ) -> Result<bool, Failure> {
        let Some(&last) = path.last() else {
            return Ok(false);
        };
        let per = ((SPACING / speed) / crate::world::DT).ceil().max(1.0) as usize;
        // No joint faster than its URDF velocity limit: a waypoint whose
        // joint change would need more is streamed over more steps.
        let limits: Vec<f64> = self
            .robot_ref()?
            .chain
            .joints
            .iter()
            .map(|j| j.velocity)
            .collect();
        let mut prev = self.arm_q();
        for q in path {
            let need = q
                .iter()
                .zip(&prev)
                .zip(&limits)
                .filter(|(_, v)| **v > 0.0)
                .map(|((a, b), v)| (a - b).abs() / (v * crate::world::DT))
                .fold(0.0, f64::max)
                .ceil() as usize;
            let per = per.max(need);
            for k in 1..=per {
                let s = k as f64 / per as f64;
                let mut t = [0.0; DOF];
                for i in 0..DOF {
                    t[i] = prev[i] + (q[i] - prev[i]) * s;
                }
                self.set_arm_targets(&t);
                self.step();
                if self.steps.is_multiple_of(CHECK_EVERY) {
                    if let Some(f) = during(self) {
                        return Err(f);
                    }
                    if done(self) {
                        self.stop_here();
                        return Ok(true);
                    }
                }
            }
            prev = *q;
        }
        let goal = self.robot_ref()?.chain.tcp(&last).translation.vector;
        for _ in 0..(0.75 / crate::world::DT) as usize {
            self.step();
            if !self.steps.is_multiple_of(CHECK_EVERY) {
                continue;
            }
            if let Some(f) = during(self) {
                return Err(f);
            }
            if done(self) {
                self.stop_here();
                return Ok(true);
            }
            let now = self.tcp().map(|t| t.translation.vector).unwrap_or(goal);
            if (now - goal).norm() < SETTLED {
                return Ok(false);
            }
        }
        // Pressed against what it rests on, or sagging under a load, the
        // hand may stay a little off its goal; far off, it is blocked.
        let now = self.tcp().map(|t| t.translation.vector).unwrap_or(goal);
        if (now - goal).norm() < BLOCKED {
            Ok(false)
        } else {
            Err(Failure::Timeout)
        }
    }

    /// Where the tool point was last told to go (the kinematics of the
    /// last command, as the encoders count), or where it is when nothing
    /// was commanded since the reset. A move relative to it keeps the arm's
    /// sag as it is; relative to where the sagging arm is, each move would
    /// add the sag again.
    pub(crate) fn commanded_tcp(&self) -> Option<Isometry3<f64>> {
        match (&self.robot, self.actuation.last) {
            (Some(r), Some(q)) => Some(r.chain.tcp(&q)),
            _ => self.tcp(),
        }
    }

    /// Stops the arm where its encoders say it is (a guarded move that
    /// felt what it was feeling for): the motors' targets, streamed ahead
    /// of the arm, would otherwise go on pressing it toward them.
    fn stop_here(&mut self) {
        let q = self.arm_q();
        self.set_arm_targets(&q);
    }

    /// Holds the arm at the end of `path` until the tool point is within
    /// `tolerance` of it in the table plane, or `seconds` have passed.
    pub(crate) fn settle(&mut self, path: &[[f64; DOF]], tolerance: f64, seconds: f64) {
        let (Some(last), Some(r)) = (path.last(), self.robot.as_ref()) else {
            return;
        };
        let goal = r.chain.tcp(last).translation.vector;
        for _ in 0..(seconds / crate::world::DT) as usize {
            self.step();
            let now = self.tcp().map_or(goal, |t| t.translation.vector);
            if (now.xy() - goal.xy()).norm() < tolerance {
                return;
            }
        }
    }

    /// Steps the physics for `seconds` with the motors holding.
    pub(crate) fn wait(&mut self, seconds: f64) {
        for _ in 0..(seconds / crate::world::DT).ceil() as usize {
            self.step();
        }
    }
}

/// A target for the tool point at `p` with the hand down across a handle
/// of yaw `yaw` (degrees).
pub fn down_at(p: Vector3<f64>, yaw: f64) -> Target {
    Target {
        position: p,
        rotation: crate::kin::Chain::down(yaw),
    }
}

/// What tests and tools read of the arm, and the real medium's joint
/// errors (`sim::Realism`), set at each reset.
impl SimScene {
    /// Where the tool point is now (by the kinematics from the joint
    /// values).
    pub fn tool_point(&self) -> Option<Isometry3<f64>> {
        self.tcp()
    }

    /// Where the tool point truly is now: the kinematics of the joints'
    /// positions, offsets included (what [`SimScene::tool_point`], from the
    /// encoders, is off by).
    pub fn true_tool_point(&self) -> Option<Isometry3<f64>> {
        let r = self.robot.as_ref()?;
        let mut q = self.arm_q();
        for (v, o) in q.iter_mut().zip(&self.actuation.offsets) {
            *v += o;
        }
        Some(r.chain.tcp(&q))
    }

    /// Sets how the arm's joints differ from their commands: each joint's
    /// offset between its position and its encoder (radians), the backlash
    /// (radians) and the latency of commands (seconds). The arm is moved at
    /// once to where its encoders now read what they read before.
    pub fn set_joint_errors(&mut self, offsets: [f64; DOF], backlash: f64, latency: f64) {
        let believed = self.arm_q();
        let a = &mut self.actuation;
        a.backlash = backlash;
        a.latency_steps = (latency / crate::world::DT).round() as u64;
        a.offsets = offsets;
        if self.robot.is_some() {
            self.teleport_arm(&believed);
        }
    }

    /// The arm's joint values as its encoders read them.
    pub fn arm_joints(&self) -> [f64; DOF] {
        self.arm_q()
    }

    /// The mass of `object`'s body (kg).
    pub fn mass_of(&self, object: Symbol) -> Option<f64> {
        let b = self.bodies.iter().find(|b| b.object == object)?;
        Some(f64::from(self.physics.bodies.get(b.body)?.mass()))
    }

    /// The arm's joint values for `target`, solved from its pose now.
    pub fn arm_solution(&self, target: &Target) -> Option<[f64; DOF]> {
        let r = self.robot.as_ref()?;
        r.chain.solve(target, &self.arm_q())
    }
}
