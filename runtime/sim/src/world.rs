//! A compiled scene as a rapier3d world: the table, the tube's walls, the
//! cubes and the tools as bodies and colliders, and the robot from its URDF
//! as a multibody with joint position motors.
//!
//! What moves: a box with a `mass` (the cube) and every tool are dynamic
//! bodies; the table, the tube and a box without a mass are fixed (the
//! paper's tube does not move; a simplification the README states). A tool
//! is one body, a compound of its parts' boxes from its `tool` definition
//! ([`faber_ir::ir::ToolDef::poses`]); its mass is its placement's `mass`,
//! else its volume at [`TOOL_DENSITY`]. Friction and restitution are each
//! object's (the scene's `default`, else the language's default), combined
//! with rapier's default rule (the average) at a contact.

use crate::kin::{Chain, DOF};
use faber_ir::ir::{Domain, Placement, Scene, Shape, Symbol};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;
use rapier3d_urdf::{UrdfLoaderOptions, UrdfMultibodyOptions, UrdfRobot};

/// The density of a tool whose placement gives no mass (kg/m³; a hard
/// plastic's).
pub const TOOL_DENSITY: f64 = 1000.0;

/// The physics step (seconds).
pub const DT: f64 = 1.0 / 240.0;

/// The physics solver's iterations per step (rapier's default is 4). Two
/// make a whole trial about 1.6 times faster (the sim bench: 7,700 against
/// 4,750 steps/s) and every physics test still passes: the grasp holds, the
/// place lands within its margins, the right hook pulls the cube out and the
/// wrong ones miss. Contacts are a little softer; `sim::Options` can set
/// another count.
pub const SOLVER_ITERATIONS: usize = 2;

/// How near two colliders must come before rapier predicts their contact
/// with the friction grip (metres; rapier's default, kept with the weld,
/// is 2 cm). A predicted contact is a plane through
/// the nearest features: at a box's edge, the plane of the edge, which a
/// hook lowered past the edge 3 mm away met and was held by (rapier
/// applied 1.75 N across the gap). At 1/240 s steps nothing here moves 2
/// mm in a step but a falling tool.
pub const PREDICTION: f64 = 0.002;

/// What an object is in the physics.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Kind {
    /// A fixed box (the table, or a box without a mass).
    Fixed,
    /// A tube: two fixed walls.
    Tube,
    /// A dynamic box (the cube).
    Box,
    /// A tool: a dynamic compound of its parts.
    Tool,
}

/// One part of a tool's body, in the body's frame.
#[derive(Debug, Clone)]
pub struct PartBox {
    /// The part's object (`hook_n3_hook`).
    pub(crate) object: Symbol,
    /// Its pose in the tool's frame.
    pub(crate) local: Pose,
    /// Its half sizes along its own x, y, z.
    pub(crate) half: [f64; 3],
}

/// A placed object's body.
#[derive(Debug, Clone)]
pub struct Body {
    /// The object.
    pub(crate) object: Symbol,
    /// Its placement's index in the scene.
    pub(crate) placement: usize,
    /// What it is.
    pub(crate) kind: Kind,
    /// Its rigid body.
    pub(crate) body: RigidBodyHandle,
    /// Its first collider (a tool's handle).
    pub(crate) collider: ColliderHandle,
    /// Its colliders, one per box of [`Body::boxes`].
    pub(crate) colliders: Vec<ColliderHandle>,
    /// Its boxes in its own frame: the box itself, the tube's two walls,
    /// a tool's parts.
    pub(crate) boxes: Vec<PartBox>,
}

/// The robot in the world.
#[derive(Debug, Clone)]
pub struct Robot {
    /// The arm's kinematics, its root where the scene stands it.
    pub(crate) chain: Chain,
    /// The multibody joint handle of each arm joint, root first.
    pub(crate) joints: [MultibodyJointHandle; DOF],
    /// The two fingers' joints (left, right).
    pub(crate) fingers: [MultibodyJointHandle; 2],
    /// The finger bodies' colliders (left, right).
    pub(crate) finger_colliders: [ColliderHandle; 2],
    /// The hand's body.
    pub(crate) hand: RigidBodyHandle,
    /// Every collider of the robot.
    pub(crate) colliders: Vec<(String, ColliderHandle)>,
    /// Each finger's stroke limit (metres).
    pub(crate) finger_stroke: f64,
    /// The fingers' effort limit (N), from the URDF.
    pub(crate) finger_effort: f64,
    /// The colliders that move with the arm, each with the index of the
    /// arm joint whose frame carries it (a finger's, the hand's: the last);
    /// the links before the first arm joint stand still.
    pub(crate) moving: Vec<(ColliderHandle, usize)>,
}

/// A scene built in the simulator: rapier's world, the placed bodies and
/// the robot (`faber_world` is the interface; `SimWorlds` the worlds of a
/// learning run's media).
pub struct SimScene {
    /// rapier's world.
    pub(crate) physics: PhysicsWorld,
    /// The placed objects, in scene order.
    pub(crate) bodies: Vec<Body>,
    /// The robot, when the scene has one.
    pub(crate) robot: Option<Robot>,
    /// Physics steps taken.
    pub(crate) steps: u64,
    /// Wall time spent inside rapier's steps (for the overhead figure).
    pub(crate) stepping: std::time::Duration,
    /// How the arm's joints differ from their commands.
    pub(crate) actuation: crate::arm::Actuation,
    /// The hand's grip on a tool by friction, when it holds one that way
    /// ([`crate::grip`]).
    pub(crate) grip: Option<crate::grip::Grip>,
    /// Whether grasps hold by the pads' friction ([`SimScene::hold_by_friction`])
    /// or by a weld.
    pub(crate) friction_grip: bool,
}

/// How the objects of a built world differ from their definitions.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Variation {
    /// The factor on every dynamic object's mass.
    pub mass: f64,
    /// Each tool part's length and width within ± this of its definition
    /// (metres, uniform).
    pub tool_tolerance: f64,
    /// The seed of the draws.
    pub seed: u64,
}

impl Default for Variation {
    fn default() -> Variation {
        Variation {
            mass: 1.0,
            tool_tolerance: 0.0,
            seed: 0,
        }
    }
}

/// Why a world cannot be built.
#[derive(Debug, Clone, PartialEq)]
pub enum BuildError {
    /// The robot's URDF does not parse, or is not an arm faber can drive.
    Robot(String),
    /// A placement faber cannot build (no size, an unknown tool).
    Placement(String),
}

/// The `Pose` of a planar placement.
pub fn planar(position: [f64; 3], yaw_degrees: f64) -> Pose {
    Pose::from_parts(
        Vec3::new(position[0] as f32, position[1] as f32, position[2] as f32),
        Rotation::from_rotation_z(yaw_degrees.to_radians() as f32),
    )
}

/// The yaw (degrees) of a unit axis in the plane that is +y at yaw 0.
pub fn axis_yaw(axis: [f64; 2]) -> f64 {
    (-axis[0]).atan2(axis[1]).to_degrees()
}

fn boxes(domain: &Domain, p: &Placement) -> Result<Vec<PartBox>, BuildError> {
    let name = || domain.name(p.object).to_string();
    match (p.shape, p.size) {
        (Shape::Box, Some(s)) => Ok(vec![PartBox {
            object: p.object,
            local: Pose::IDENTITY,
            half: [s[0] / 2.0, s[1] / 2.0, s[2] / 2.0],
        }]),
        (Shape::Tube { wall }, Some(s)) => {
            let x = s[0] / 2.0 - wall / 2.0;
            Ok([-x, x]
                .iter()
                .map(|&dx| PartBox {
                    object: p.object,
                    local: planar([dx, 0.0, 0.0], 0.0),
                    half: [wall / 2.0, s[1] / 2.0, s[2] / 2.0],
                })
                .collect())
        }
        (Shape::Tool, _) => {
            let tool = domain
                .tools
                .iter()
                .find(|t| t.name == p.object)
                .ok_or_else(|| BuildError::Placement(format!("`{}` is not a tool", name())))?;
            let poses = tool.poses(|a| domain.attach_frame(a));
            Ok(tool
                .parts
                .iter()
                .zip(poses)
                .map(|(part, pose)| PartBox {
                    object: part.object,
                    local: planar(
                        [pose.centre[0], pose.centre[1], pose.z],
                        axis_yaw(pose.axis),
                    ),
                    half: [
                        part.bar.width / 2.0,
                        part.bar.length / 2.0,
                        part.bar.height / 2.0,
                    ],
                })
                .collect())
        }
        _ => Err(BuildError::Placement(format!("`{}` has no size", name()))),
    }
}

fn cuboid(half: [f64; 3]) -> SharedShape {
    SharedShape::cuboid(half[0] as f32, half[1] as f32, half[2] as f32)
}

impl SimScene {
    /// Builds `scene`'s world; `urdf` is the text of the scene's robot file
    /// (read by the caller), required when the scene names a robot.
    pub fn build(
        domain: &Domain,
        scene: &Scene,
        urdf: Option<&str>,
    ) -> Result<SimScene, BuildError> {
        SimScene::build_varied(domain, scene, urdf, &Variation::default())
    }

    /// [`SimScene::build`] with the objects made as `vary` says: masses
    /// scaled, tool parts' lengths and widths within a tolerance.
    pub fn build_varied(
        domain: &Domain,
        scene: &Scene,
        urdf: Option<&str>,
        vary: &Variation,
    ) -> Result<SimScene, BuildError> {
        let mut rng = crate::camera::Rng::new(vary.seed ^ 0x544f_4c45_5241_4e43);
        let mut physics = PhysicsWorld {
            gravity: Vec3::new(0.0, 0.0, -9.81),
            ..PhysicsWorld::default()
        };
        physics.integration_parameters.dt = DT as f32;
        physics.integration_parameters.num_solver_iterations = SOLVER_ITERATIONS;
        let mut bodies = vec![];
        for (i, p) in scene.placements.iter().enumerate() {
            let mut bx = boxes(domain, p)?;
            if matches!(p.shape, Shape::Tool) && vary.tool_tolerance > 0.0 {
                for b in &mut bx {
                    for h in &mut b.half[..2] {
                        *h = (*h + vary.tool_tolerance * (2.0 * rng.uniform() - 1.0) / 2.0)
                            .max(1e-4);
                    }
                }
            }
            let dynamic = matches!(p.shape, Shape::Tool) || p.mass.is_some();
            let kind = match (p.shape, dynamic) {
                (Shape::Tube { .. }, _) => Kind::Tube,
                (Shape::Tool, _) => Kind::Tool,
                (_, true) => Kind::Box,
                (_, false) => Kind::Fixed,
            };
            let rb = if dynamic && kind != Kind::Tube {
                RigidBodyBuilder::dynamic().can_sleep(false)
            } else {
                RigidBodyBuilder::fixed()
            }
            .pose(planar(p.position, p.yaw))
            .build();
            let handle = physics.bodies.insert(rb);
            let volume: f64 = bx
                .iter()
                .map(|b| 8.0 * b.half[0] * b.half[1] * b.half[2])
                .sum();
            let mass = p.mass.unwrap_or(volume * TOOL_DENSITY) * vary.mass;
            // One collider per box on the one body (a tool's parts, the
            // tube's walls), each with its share of the mass by volume.
            let mut colliders = vec![];
            for b in &bx {
                let v = 8.0 * b.half[0] * b.half[1] * b.half[2];
                let mut cb = ColliderBuilder::new(cuboid(b.half))
                    .position(b.local)
                    .friction(p.friction as f32)
                    .restitution(p.restitution as f32)
                    .user_data(i as u128);
                if dynamic {
                    cb = cb.mass((mass * v / volume) as f32);
                }
                colliders.push(physics.colliders.insert_with_parent(
                    cb.build(),
                    handle,
                    &mut physics.bodies,
                ));
            }
            let collider = colliders[0];
            bodies.push(Body {
                object: p.object,
                placement: i,
                kind,
                body: handle,
                collider,
                colliders,
                boxes: bx,
            });
        }
        let robot = match (&scene.robot, urdf) {
            (Some(r), Some(text)) => Some(insert_robot(&mut physics, text, r.position, r.yaw)?),
            (Some(r), None) => {
                return Err(BuildError::Robot(format!(
                    "the scene's robot `{}` was not read",
                    r.path
                )));
            }
            (None, _) => None,
        };
        let mut w = SimScene {
            physics,
            bodies,
            robot,
            steps: 0,
            stepping: std::time::Duration::ZERO,
            actuation: crate::arm::Actuation::default(),
            grip: None,
            friction_grip: false,
        };
        // One step with zero time settles the multibody's bookkeeping
        // (its degrees of freedom are counted right only after it).
        if let Some(r) = &w.robot {
            let h = r.joints[0];
            if let Some((mb, _)) = w.physics.multibody_joints.get_mut(h) {
                mb.forward_kinematics(&w.physics.bodies, true);
            }
        }
        w.physics.islands = IslandManager::new();
        let _ = &mut w;
        Ok(w)
    }

    /// The body of `object`.
    pub fn body(&self, object: Symbol) -> Option<&Body> {
        self.bodies.iter().find(|b| b.object == object)
    }

    /// One physics step.
    pub fn step(&mut self) {
        self.apply_due_targets();
        self.steps += 1;
        self.update_grip();
        let t0 = std::time::Instant::now();
        self.physics.step();
        self.stepping += t0.elapsed();
        self.follow_slip();
    }

    /// From now on, grasps hold by the pads' friction ([`crate::grip`]),
    /// not by a weld: the fingers squeeze at the URDF's effort, the pads'
    /// contact friction is nought (the grip model's friction is counted
    /// once), and rapier predicts contacts within [`PREDICTION`].
    pub fn hold_by_friction(&mut self) {
        self.friction_grip = true;
        self.physics
            .integration_parameters
            .normalized_prediction_distance = PREDICTION as f32;
        let Some(r) = &self.robot else { return };
        for c in r.finger_colliders {
            if let Some(c) = self.physics.colliders.get_mut(c) {
                c.set_friction(0.0);
                c.set_friction_combine_rule(CoefficientCombineRule::Min);
            }
        }
    }

    /// The step's length (seconds) and the solver's iterations per step.
    pub fn stepping_with(&self) -> (f64, usize) {
        let p = &self.physics.integration_parameters;
        (f64::from(p.dt), p.num_solver_iterations)
    }

    /// Steps of `dt` seconds with `iterations` solver iterations from now
    /// on (the sim bench compares settings).
    pub fn set_stepping(&mut self, dt: f64, iterations: usize) {
        let p = &mut self.physics.integration_parameters;
        p.dt = dt as f32;
        p.num_solver_iterations = iterations;
    }

    /// Lets the dynamic bodies fall asleep at rest, at rapier's default
    /// thresholds (faber keeps them awake: see the README; the sim bench
    /// measures what sleeping would save).
    pub fn let_bodies_sleep(&mut self) {
        for b in &self.bodies {
            if let Some(rb) = self.physics.bodies.get_mut(b.body)
                && rb.is_dynamic()
            {
                let a = rb.activation_mut();
                a.normalized_linear_threshold =
                    rapier3d::prelude::RigidBodyActivation::default_normalized_linear_threshold();
                a.angular_threshold =
                    rapier3d::prelude::RigidBodyActivation::default_angular_threshold();
            }
        }
    }

    /// Physics steps taken, and the wall time spent inside them.
    pub fn steps_taken(&self) -> (u64, std::time::Duration) {
        (self.steps, self.stepping)
    }
}

/// The arm joints' names in the URDF, root first.
pub const ARM_JOINTS: [&str; DOF] = ["s0", "s1", "e0", "e1", "w0", "w1", "w2"];
/// The finger joints' names.
pub const FINGER_JOINTS: [&str; 2] = ["finger_left_joint", "finger_right_joint"];

fn insert_robot(
    physics: &mut PhysicsWorld,
    text: &str,
    position: [f64; 3],
    yaw: f64,
) -> Result<Robot, BuildError> {
    let bad = |m: String| BuildError::Robot(m);
    let options = UrdfLoaderOptions {
        make_roots_fixed: true,
        shift: planar(position, yaw),
        rigid_body_blueprint: RigidBodyBuilder::dynamic().can_sleep(false),
        collider_blueprint: ColliderBuilder::default().density(0.0).friction(1.0),
        ..UrdfLoaderOptions::default()
    };
    let (loaded, urdf) = UrdfRobot::from_str(text, options, std::path::Path::new("."))
        .map_err(|e| bad(format!("not valid URDF: {e}")))?;
    let base = Isometry3::from_parts(
        Translation3::new(position[0], position[1], position[2]),
        UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw.to_radians()),
    );
    let chain = Chain::from_urdf(&urdf, "hand", base).map_err(bad)?;
    let link_names: Vec<String> = loaded
        .links
        .iter()
        .map(|l| urdf.links[l.urdf_link_index].name.clone())
        .collect();
    let joint_names: Vec<String> = loaded
        .joints
        .iter()
        .map(|j| urdf.joints[j.urdf_joint_index].name.clone())
        .collect();
    let handles = loaded.insert_using_multibody_joints(
        &mut physics.bodies,
        &mut physics.colliders,
        &mut physics.multibody_joints,
        UrdfMultibodyOptions::DISABLE_SELF_CONTACTS,
    );
    let joint = |name: &str| -> Result<MultibodyJointHandle, BuildError> {
        joint_names
            .iter()
            .position(|n| n == name)
            .and_then(|i| handles.joints[i].joint)
            .ok_or_else(|| bad(format!("the robot has no joint `{name}`")))
    };
    let link = |name: &str| -> Result<usize, BuildError> {
        link_names
            .iter()
            .position(|n| n == name)
            .ok_or_else(|| bad(format!("the robot has no link `{name}`")))
    };
    let mut joints = [joint(ARM_JOINTS[0])?; DOF];
    for (j, name) in joints.iter_mut().zip(ARM_JOINTS) {
        *j = joint(name)?;
    }
    let fingers = [joint(FINGER_JOINTS[0])?, joint(FINGER_JOINTS[1])?];
    let first_collider = |i: usize| -> Result<ColliderHandle, BuildError> {
        handles.links[i]
            .colliders
            .first()
            .map(|c| c.handle)
            .ok_or_else(|| bad(format!("link `{}` has no collision shape", link_names[i])))
    };
    let finger_colliders = [
        first_collider(link("finger_left")?)?,
        first_collider(link("finger_right")?)?,
    ];
    let hand = handles.links[link("hand")?].body;
    let colliders = handles
        .links
        .iter()
        .zip(&link_names)
        .flat_map(|(l, n)| l.colliders.iter().map(move |c| (n.clone(), c.handle)))
        .collect();
    // Which arm joint carries each link: up through fixed and finger joints
    // to the first arm joint on the way to the root.
    let carried_by = |link: &str| -> Option<usize> {
        let mut name = link.to_string();
        for _ in 0..=urdf.joints.len() {
            let j = urdf.joints.iter().find(|j| j.child.link == name)?;
            if let Some(i) = chain.joints.iter().position(|r| r.name == j.name) {
                return Some(i);
            }
            name = j.parent.link.clone();
        }
        None
    };
    let moving = handles
        .links
        .iter()
        .zip(&link_names)
        .filter_map(|(l, n)| carried_by(n).map(|i| (l, i)))
        .flat_map(|(l, i)| l.colliders.iter().map(move |c| (c.handle, i)))
        .collect();
    let finger_stroke = urdf
        .joints
        .iter()
        .find(|j| j.name == FINGER_JOINTS[0])
        .map_or(0.04, |j| j.limit.upper);
    let finger_effort = urdf
        .joints
        .iter()
        .find(|j| j.name == FINGER_JOINTS[0])
        .map_or(20.0, |j| j.limit.effort);
    Ok(Robot {
        chain,
        joints,
        fingers,
        finger_colliders,
        hand,
        colliders,
        finger_stroke,
        finger_effort,
        moving,
    })
}
