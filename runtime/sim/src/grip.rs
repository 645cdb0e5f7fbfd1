//! The hold of a grasp: the friction of the fingers' pads on the tool,
//! capped by what the pads' contacts press (with
//! [`crate::sim::GripModel::Friction`]; the default is a weld).
//!
//! The fingers close on the handle with the URDF's effort limit, and
//! rapier's contacts between the pads and the handle give the normal
//! forces (nothing else: the pads' contact friction is set to nought, so
//! that friction is counted once, here). What holds the tool against
//! gravity and the loads of pulling and pushing is a soft-finger friction
//! model, the usual one of grasp simulators: a constraint between the hand
//! and the tool at the pads' centre, on every axis but the squeeze
//! (which the contacts hold), whose force on each axis is capped every
//! step by the normal forces the contacts report now:
//! - along the pads (the handle's axis, up and down): μ·N;
//! - turning about the squeeze axis (the tool drooping or swinging in
//!   the pads' plane): μ·N·r, r the torsional radius of the pads' patch
//!   (≈ 0.26·√(w² + h²) for a w × h patch: within 5 % of the mean distance
//!   from its centre, uniform pressure);
//! - tilting about the handle's axis or the approach axis: N·h/2 and
//!   N·w/2, where the pressure can move to the patch's edge;
//!
//! N the sum of the two pads' normal forces, μ the friction rapier would
//! combine for a pad (1.0) and the tool (its material's), w the pad's
//! width along the handle and h the height where pad and handle overlap.
//! Under the caps the constraint is a stiff spring (static friction: the
//! tool stays where the fingers took it); once an axis's force reaches its
//! cap the tool slips, and the constraint's anchor follows it to within
//! [`ELASTIC`], so that a slipped tool stays where it slipped to. The grip is lost, a
//! contact fact, when a pad has touched nothing of the tool for
//! [`LOST_AFTER`] steps.
//!
//! A simplification the README states: the friction of the pads is this
//! model, not rapier's contact friction, which with box pads on a box
//! handle let the tool roll 7 to 10 degrees in the fingers and droop 10
//! degrees in pitch at any squeeze tried (measured, 2026-12-25).

use crate::arm::{iso, pose};
use crate::world::SimScene;
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// The pads' own friction coefficient, combined with the tool's by
/// rapier's rule (the average).
pub const PAD_FRICTION: f64 = 1.0;
/// The stiffness (1/s²) and damping (1/s) of the constraint under its
/// caps.
pub const HOLD: (f32, f32) = (100_000.0, 600.0);
/// The give a slipping tool keeps (metres, radians): the anchor follows
/// it to within this, and what it moves beyond counts as slipped.
pub const ELASTIC: (f64, f64) = (0.0005, 0.005);
/// The fraction of a cap at which the constraint's force counts as at it
/// (the tool then slips).
pub const SATURATED: f64 = 0.98;
/// How many steps a pad may touch nothing of the tool before the grip is
/// lost (1/60 s: contacts flicker for a step or two).
pub const LOST_AFTER: u32 = 4;

/// A grip on a tool.
#[derive(Debug, Clone)]
pub(crate) struct Grip {
    joint: ImpulseJointHandle,
    hand: RigidBodyHandle,
    tool: RigidBodyHandle,
    colliders: Vec<ColliderHandle>,
    pads: [ColliderHandle; 2],
    mu: f64,
    /// The pads' patch: width along the handle and overlap height
    /// (metres).
    patch: (f64, f64),
    /// Steps since each pad last touched the tool.
    untouched: [u32; 2],
    lost: bool,
    /// How far the tool has slipped since the grasp (metres, radians).
    slipped: (f64, f64),
    /// The pads' normal force last step (N).
    squeeze: f64,
    /// The caps on [`HELD_AXES`] this step (N, N·m).
    caps: [f64; 5],
}

/// What a grip has come to, for tests and the trial log.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GripState {
    /// How far the tool has slid in the pads since the grasp (metres).
    pub slid: f64,
    /// How far it has turned in them (degrees).
    pub turned: f64,
    /// The pads' summed normal force last step (newtons).
    pub squeeze: f64,
    /// Whether the pads have let the tool go.
    pub lost: bool,
}

/// The axes the constraint holds (the squeeze axis, hand y, is the
/// contacts').
const HELD_AXES: [JointAxis; 5] = [
    JointAxis::LinX,
    JointAxis::LinZ,
    JointAxis::AngX,
    JointAxis::AngY,
    JointAxis::AngZ,
];

impl SimScene {
    /// Takes a grip on the tool whose body is `tool` (colliders
    /// `colliders`) where it lies in the fingers now, the pads' overlap
    /// with the handle `height` metres. False when the robot has no hand.
    pub(crate) fn take_grip(
        &mut self,
        tool: RigidBodyHandle,
        colliders: &[ColliderHandle],
        height: f64,
    ) -> bool {
        self.release_grip();
        let Some(r) = &self.robot else { return false };
        let (hand, pads) = (r.hand, r.finger_colliders);
        let c = &self.physics.colliders;
        let (Some(left), Some(right)) = (c.get(pads[0]), c.get(pads[1])) else {
            return false;
        };
        let tool_mu = colliders
            .first()
            .and_then(|h| c.get(*h))
            .map_or(0.5, |c| f64::from(c.friction()));
        let width = left
            .shape()
            .as_cuboid()
            .map_or(0.02, |b| 2.0 * f64::from(b.half_extents.x));
        let reach = left
            .shape()
            .as_cuboid()
            .map_or(0.06, |b| 2.0 * f64::from(b.half_extents.z));
        let centre = (iso(left.position()).translation.vector
            + iso(right.position()).translation.vector)
            / 2.0;
        let hand_at = iso(self.physics.bodies[hand].position());
        let tool_at = iso(self.physics.bodies[tool].position());
        let at = Isometry3::from_parts(Translation3::from(centre), hand_at.rotation);
        let mut joint = GenericJointBuilder::new(JointAxesMask::empty())
            .local_frame1(pose(&(hand_at.inverse() * at)))
            .local_frame2(pose(&(tool_at.inverse() * at)));
        for axis in HELD_AXES {
            joint = joint
                .motor_model(axis, MotorModel::AccelerationBased)
                .motor_position(axis, 0.0, HOLD.0, HOLD.1)
                .motor_max_force(axis, 0.0);
        }
        let joint = self
            .physics
            .impulse_joints
            .insert(hand, tool, joint.build(), true);
        self.grip = Some(Grip {
            joint,
            hand,
            tool,
            colliders: colliders.to_vec(),
            pads,
            mu: (PAD_FRICTION + tool_mu) / 2.0,
            patch: (width, height.min(reach)),
            untouched: [0; 2],
            lost: false,
            slipped: (0.0, 0.0),
            squeeze: 0.0,
            caps: [0.0; 5],
        });
        self.update_grip();
        true
    }

    /// Lets the tool go (the fingers are the caller's to open).
    pub(crate) fn release_grip(&mut self) {
        if let Some(g) = self.grip.take() {
            self.physics.impulse_joints.remove(g.joint, true);
        }
    }

    /// The grip now: None when the hand holds nothing.
    pub fn grip(&self) -> Option<GripState> {
        self.grip.as_ref().map(|g| GripState {
            slid: g.slipped.0,
            turned: g.slipped.1.to_degrees(),
            squeeze: g.squeeze,
            lost: g.lost,
        })
    }

    /// What the held tool's load presses on the hand now, as a wrist
    /// force-torque sensor would read it: the force (N) along and the
    /// torque (N·m) about the pads' axes (x along the handle, y the
    /// squeeze, z the approach), from the grip's own forces last step
    /// (the squeeze axis's force is the contacts', read as nought). None
    /// when the hand holds nothing.
    pub(crate) fn wrist_load(&self) -> Option<[f64; 6]> {
        let g = self.grip.as_ref()?;
        let j = self.physics.impulse_joints.get(g.joint)?;
        let f = |axis: JointAxis| {
            j.data
                .motor(axis)
                .map_or(0.0, |m| f64::from(m.impulse) / crate::world::DT)
        };
        Some([
            f(JointAxis::LinX),
            0.0,
            f(JointAxis::LinZ),
            f(JointAxis::AngX),
            f(JointAxis::AngY),
            f(JointAxis::AngZ),
        ])
    }

    /// Whether the pads have let the held tool go.
    pub(crate) fn grip_lost(&self) -> bool {
        self.grip.as_ref().is_some_and(|g| g.lost)
    }

    /// Moves the grip's anchor to where the tool is in the hand now (a
    /// test's slip, made by hand).
    pub(crate) fn regrip_here(&mut self) {
        let Some(g) = &self.grip else { return };
        let (joint, hand, tool) = (g.joint, g.hand, g.tool);
        let hand_at = iso(self.physics.bodies[hand].position());
        let tool_at = iso(self.physics.bodies[tool].position());
        if let Some(j) = self.physics.impulse_joints.get_mut(joint, true) {
            let at = hand_at * iso(&j.data.local_frame1);
            j.data.set_local_frame2(pose(&(tool_at.inverse() * at)));
        }
    }

    /// Before a step: the caps from the pads' contacts as the last step
    /// left them, and whether the grip is lost.
    pub(crate) fn update_grip(&mut self) {
        let Some(g) = &self.grip else { return };
        if g.lost {
            return;
        }
        let narrow = &self.physics.narrow_phase;
        let mut force = [0.0; 2];
        for (f, pad) in force.iter_mut().zip(g.pads) {
            for c in &g.colliders {
                if let Some(p) = narrow.contact_pair(pad, *c)
                    && p.has_any_active_contact()
                {
                    *f += f64::from(p.total_impulse_magnitude()) / crate::world::DT;
                }
            }
        }
        let touching = force.map(|f| f > 0.0);
        let Some(g) = self.grip.as_mut() else { return };
        for (u, t) in g.untouched.iter_mut().zip(touching) {
            *u = if t { 0 } else { *u + 1 };
        }
        g.lost = g.untouched.iter().any(|u| *u > LOST_AFTER);
        let n = if g.lost { 0.0 } else { force[0] + force[1] };
        g.squeeze = n;
        let (w, h) = g.patch;
        let torsion = 0.26 * (w * w + h * h).sqrt();
        let caps = [
            (JointAxis::LinX, g.mu * n),
            (JointAxis::LinZ, g.mu * n),
            (JointAxis::AngX, n * h / 2.0),
            (JointAxis::AngY, g.mu * n * torsion),
            (JointAxis::AngZ, n * w / 2.0),
        ];
        g.caps = caps.map(|(_, c)| c);
        let joint = g.joint;
        if let Some(j) = self.physics.impulse_joints.get_mut(joint, false) {
            for (axis, cap) in caps {
                j.data.set_motor_max_force(axis, cap as f32);
            }
        }
    }

    /// After a step: a tool moved in the pads beyond the spring's give has
    /// slipped, and the anchor follows it there.
    pub(crate) fn follow_slip(&mut self) {
        let Some(g) = &self.grip else { return };
        let (joint, hand, tool, caps) = (g.joint, g.hand, g.tool, g.caps);
        let hand_at = iso(self.physics.bodies[hand].position());
        let tool_at = iso(self.physics.bodies[tool].position());
        let Some(j) = self.physics.impulse_joints.get_mut(joint, false) else {
            return;
        };
        // Static friction holds until a cap is reached: only then can the
        // tool slip (a spring's give under its caps is not a slip).
        let saturated = HELD_AXES.iter().zip(caps).any(|(axis, cap)| {
            j.data
                .motor(*axis)
                .is_some_and(|m| f64::from(m.impulse).abs() / crate::world::DT >= SATURATED * cap)
        });
        if !saturated {
            return;
        }
        let anchor = hand_at * iso(&j.data.local_frame1);
        let held = tool_at * iso(&j.data.local_frame2);
        // The tool's frame at the pads against the anchor, in the anchor's
        // axes (x along the handle, y the squeeze, z the approach).
        let off = anchor.inverse() * held;
        let along = Vector3::new(off.translation.x, 0.0, off.translation.z);
        let turn = off.rotation.scaled_axis();
        let (lin, ang) = ELASTIC;
        let slid = (along.norm() - lin).max(0.0);
        let turned = (turn.norm() - ang).max(0.0);
        if slid == 0.0 && turned == 0.0 {
            return;
        }
        let keep = |v: Vector3<f64>, bound: f64| {
            let n = v.norm();
            if n > bound { v * (bound / n) } else { v }
        };
        let kept_along = keep(along, lin);
        let kept = Isometry3::from_parts(
            Translation3::new(kept_along.x, off.translation.y, kept_along.z),
            UnitQuaternion::from_scaled_axis(keep(turn, ang)),
        );
        // The pads' centre stays in the hand; the point of the tool under
        // it is now the one `kept` from it.
        j.data
            .set_local_frame2(pose(&(tool_at.inverse() * anchor * kept)));
        if let Some(g) = self.grip.as_mut() {
            g.slipped.0 += slid;
            g.slipped.1 += turned;
        }
    }
}
