//! The arm's kinematics, independent of the physics: forward kinematics of
//! the URDF chain from the root to the hand, and inverse kinematics by
//! damped least squares within the joint limits.
//!
//! The chain is read from the URDF (`urdf_rs::Robot`): every joint on the
//! path from the root link to the hand link, revolute ones as degrees of
//! freedom (about their `axis`), fixed ones as constant transforms. The tool
//! point (TCP) sits [`TCP_OFFSET`] along the hand's z axis, between the
//! fingertips. The inverse kinematics is the textbook damped least squares
//! step Δq = Jᵀ(JJᵀ + λ²I)⁻¹e on the analytic Jacobian of the revolute
//! joints, each step clamped and the joints clamped to their limits, from
//! the current joint values first and then from fixed seeds. A target it
//! cannot reach within the tolerances is `None`: the caller reports it as
//! unreachable.

use nalgebra::{Isometry3, Matrix6, Rotation3, SMatrix, Translation3, UnitQuaternion, Vector3};

/// The tool point's distance along the hand's z axis (metres).
pub const TCP_OFFSET: f64 = 0.10;

/// The number of arm joints.
pub const DOF: usize = 7;

/// One revolute joint of the chain.
#[derive(Debug, Clone)]
pub struct Revolute {
    /// Its URDF name.
    pub name: String,
    /// The constant transform before it (fixed joints folded in).
    pub before: Isometry3<f64>,
    /// Its axis in its own frame.
    pub axis: Vector3<f64>,
    /// Its lower limit (radians).
    pub lower: f64,
    /// Its upper limit (radians).
    pub upper: f64,
    /// Its velocity limit (rad/s), from the URDF's `<limit velocity>`.
    pub velocity: f64,
    /// Its effort limit (N m), from the URDF's `<limit effort>`.
    pub effort: f64,
}

/// The arm from its root to the tool point.
#[derive(Debug, Clone)]
pub struct Chain {
    /// Where the root link stands in the world.
    pub base: Isometry3<f64>,
    /// The revolute joints, root first.
    pub joints: Vec<Revolute>,
    /// From the last joint's frame to the tool point.
    pub tip: Isometry3<f64>,
}

/// A target for the tool point.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Target {
    /// Where the tool point goes (world, metres).
    pub position: Vector3<f64>,
    /// The hand's orientation (world).
    pub rotation: UnitQuaternion<f64>,
}

/// How close a solution must come.
pub const POSITION_TOLERANCE: f64 = 5e-4;
/// How close the hand's orientation must come (radians).
pub const ANGLE_TOLERANCE: f64 = 0.005;

fn iso(p: &urdf_rs::Pose) -> Isometry3<f64> {
    let r = Rotation3::from_euler_angles(p.rpy[0], p.rpy[1], p.rpy[2]);
    Isometry3::from_parts(
        Translation3::new(p.xyz[0], p.xyz[1], p.xyz[2]),
        UnitQuaternion::from_rotation_matrix(&r),
    )
}

impl Chain {
    /// The chain of `robot` from its root link to `hand`, with the root at
    /// `base`. An error names what is missing: no path to the hand, or not
    /// [`DOF`] revolute joints on it.
    pub fn from_urdf(
        robot: &urdf_rs::Robot,
        hand: &str,
        base: Isometry3<f64>,
    ) -> Result<Chain, String> {
        // Walk up from the hand to the root.
        let mut path = vec![];
        let mut link = hand.to_string();
        if !robot.links.iter().any(|l| l.name == link) {
            return Err(format!("the robot has no link `{hand}`"));
        }
        while let Some(j) = robot.joints.iter().find(|j| j.child.link == link) {
            path.push(j);
            link = j.parent.link.clone();
            if path.len() > robot.joints.len() {
                return Err("the robot's joints form a cycle".into());
            }
        }
        path.reverse();
        let mut joints = vec![];
        let mut pending = Isometry3::identity();
        for j in path {
            pending *= iso(&j.origin);
            match j.joint_type {
                urdf_rs::JointType::Fixed => {}
                urdf_rs::JointType::Revolute => {
                    let a = Vector3::new(j.axis.xyz[0], j.axis.xyz[1], j.axis.xyz[2]);
                    if a.norm() < 1e-9 {
                        return Err(format!("joint `{}` has a zero axis", j.name));
                    }
                    joints.push(Revolute {
                        name: j.name.clone(),
                        before: pending,
                        axis: a.normalize(),
                        lower: j.limit.lower,
                        upper: j.limit.upper,
                        velocity: j.limit.velocity,
                        effort: j.limit.effort,
                    });
                    pending = Isometry3::identity();
                }
                _ => {
                    return Err(format!(
                        "joint `{}` on the way to the hand is neither revolute nor fixed",
                        j.name
                    ));
                }
            }
        }
        if joints.len() != DOF {
            return Err(format!(
                "the arm has {} revolute joints from its root to `{hand}`; faber's arm has {DOF}",
                joints.len()
            ));
        }
        let tip = pending * Translation3::new(0.0, 0.0, TCP_OFFSET);
        Ok(Chain { base, joints, tip })
    }

    /// Each joint's frame (after its rotation) and the tool point, in the world.
    pub fn frames(&self, q: &[f64; DOF]) -> ([Isometry3<f64>; DOF], Isometry3<f64>) {
        let mut t = self.base;
        let mut out = [Isometry3::identity(); DOF];
        for (i, j) in self.joints.iter().enumerate() {
            t = t
                * j.before
                * UnitQuaternion::from_axis_angle(&nalgebra::Unit::new_unchecked(j.axis), q[i]);
            out[i] = t;
        }
        (out, t * self.tip)
    }

    /// The tool point's pose for joint values `q`.
    pub fn tcp(&self, q: &[f64; DOF]) -> Isometry3<f64> {
        self.frames(q).1
    }

    /// The joint values closest to `target` from `seed`, within the
    /// limits, if within the tolerances.
    pub fn solve_from(&self, target: &Target, seed: &[f64; DOF]) -> Option<[f64; DOF]> {
        self.solve_within(target, seed, POSITION_TOLERANCE, ANGLE_TOLERANCE)
    }

    /// [`Chain::solve_from`] within the given tolerances (metres, radians).
    pub fn solve_within(
        &self,
        target: &Target,
        seed: &[f64; DOF],
        position_tolerance: f64,
        angle_tolerance: f64,
    ) -> Option<[f64; DOF]> {
        let mut q = *seed;
        for (v, j) in q.iter_mut().zip(&self.joints) {
            *v = v.clamp(j.lower, j.upper);
        }
        let lambda2 = 0.05f64 * 0.05;
        for _ in 0..300 {
            let (frames, tcp) = self.frames(&q);
            let p = tcp.translation.vector;
            let ep = target.position - p;
            let er = (target.rotation * tcp.rotation.inverse()).scaled_axis();
            if ep.norm() < POSITION_TOLERANCE * 0.2 && er.norm() < ANGLE_TOLERANCE * 0.2 {
                return Some(q);
            }
            let mut jac = SMatrix::<f64, 6, DOF>::zeros();
            for (i, (f, j)) in frames.iter().zip(&self.joints).enumerate() {
                let z = f.rotation * j.axis;
                let o = f.translation.vector;
                let v = z.cross(&(p - o));
                jac.fixed_view_mut::<3, 1>(0, i).copy_from(&v);
                jac.fixed_view_mut::<3, 1>(3, i).copy_from(&z);
            }
            let mut e = nalgebra::Vector6::zeros();
            e.fixed_rows_mut::<3>(0).copy_from(&ep);
            // Weight the orientation error so that 1 rad counts as 0.2 m.
            e.fixed_rows_mut::<3>(3).copy_from(&(er * 0.2));
            let mut jw = jac;
            for c in 0..DOF {
                for r in 3..6 {
                    jw[(r, c)] *= 0.2;
                }
            }
            let jjt: Matrix6<f64> = jw * jw.transpose() + Matrix6::identity() * lambda2;
            let inv = jjt.try_inverse()?;
            let dq = jw.transpose() * (inv * e);
            let max = dq.amax();
            let scale = if max > 0.3 { 0.3 / max } else { 1.0 };
            for (i, j) in self.joints.iter().enumerate() {
                q[i] = (q[i] + dq[i] * scale).clamp(j.lower, j.upper);
            }
        }
        let tcp = self.tcp(&q);
        let ep = (target.position - tcp.translation.vector).norm();
        let er = (target.rotation * tcp.rotation.inverse()).angle();
        (ep < position_tolerance && er < angle_tolerance).then_some(q)
    }

    /// A solution from `seed`, else from fixed seeds; the one nearest
    /// `seed` in joint space.
    pub fn solve(&self, target: &Target, seed: &[f64; DOF]) -> Option<[f64; DOF]> {
        self.solve_loose(target, seed, POSITION_TOLERANCE, ANGLE_TOLERANCE)
    }

    /// [`Chain::solve`] within the given tolerances: the waypoints on the way
    /// to a target need not be as exact as the target.
    pub fn solve_loose(
        &self,
        target: &Target,
        seed: &[f64; DOF],
        position_tolerance: f64,
        angle_tolerance: f64,
    ) -> Option<[f64; DOF]> {
        let (p, a) = (position_tolerance, angle_tolerance);
        if let Some(q) = self.solve_within(target, seed, p, a) {
            return Some(q);
        }
        const SEEDS: [[f64; DOF]; 4] = [
            [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0],
            [0.0, -0.3, 0.0, 1.5, 0.0, 0.4, 0.0],
            [0.5, -0.6, -0.5, 1.2, 0.5, 1.0, 0.0],
            [-0.5, -0.6, 0.5, 1.2, -0.5, 1.0, 0.0],
        ];
        SEEDS
            .iter()
            .filter_map(|s| self.solve_within(target, s, p, a))
            .min_by(|a, b| dist(a, seed).total_cmp(&dist(b, seed)))
    }

    /// The hand pointing straight down, its fingers closing across a
    /// handle whose axis has yaw `yaw` (degrees): the hand's x along the
    /// handle, y across it, z down.
    pub fn down(yaw: f64) -> UnitQuaternion<f64> {
        let (s, c) = yaw.to_radians().sin_cos();
        let x = Vector3::new(-s, c, 0.0);
        let y = Vector3::new(c, s, 0.0);
        let z = Vector3::new(0.0, 0.0, -1.0);
        let m = nalgebra::Matrix3::from_columns(&[x, y, z]);
        UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m))
    }
}

/// The largest joint difference.
pub fn dist(a: &[f64; DOF], b: &[f64; DOF]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}
