//! The simulated backend: [`Sim`] implements [`faber_world::Backend`] on a
//! [`SimScene`], with the behaviours of `std::gripper` and `tube_pull`.
//!
//! The behaviours, each a joint trajectory run by the motors in the physics
//! (nothing is scripted to succeed: contacts decide what moves):
//! - `grasp(o)`: look at the scene, open the fingers, come down over the
//!   handle where the camera sees it, 0.1 m from its front end as its
//!   definition measures it, close; the tool is held only when both
//!   fingers touch it, else the grasp missed. It is then held by a fixed
//!   joint to the hand (as Gazebo's grasp plugin does: the default, a
//!   simplification the README states), or with [`GripModel::Friction`]
//!   by the pads' friction at the URDF's effort ([`crate::grip`]: it can
//!   slip and turn in the hand under a load the friction does not hold,
//!   and the grip is lost when the pads touch nothing of it). Then lift to
//!   the carrying height. The robot believes the tool where it saw it,
//!   against the tool point where the fingers closed.
//! - `place_tool(t, pose)` and `move_held(o, pose)`: the in-hand view
//!   first (carry the tool to the nearest place where the camera sees it
//!   clear of the rest, [`crate::look`], look, and believe what is seen:
//!   a grasp that shifted or turned the tool is corrected here), then carry
//!   it over its target at the carrying height, turn it to the target's
//!   yaw, correct for the arm's sag by its encoders and the pose seen in
//!   the hand, and lower it onto the table at the target. With the weld:
//!   one correction, and a tool pressed into a fixed obstacle deeper than
//!   [`JAM_DEPTH`], or resting on one so that the lowering cannot finish,
//!   fails as `Jammed` (a hook that brushes a wall slides past it). With
//!   the friction grip: up to [`CORRECTIONS`] corrections relative to
//!   where the arm was told to go, and a guarded lowering on the wrist's
//!   load: a change of [`TOUCHDOWN`] near the table is the tool landing
//!   (the arm stops there), and above the table a tool
//!   pressed on what it meets harder than [`PRESSED`], or into a fixed
//!   obstacle deeper than [`JAM_DEPTH`], fails as `Jammed` against what it
//!   touches. A tool the camera does not find fails as `NotSeen`.
//! - `pull_back(t, d)`: draw the held tool toward the robot (−y) by `d`
//!   metres along the table.
//! - `open_hand(o)`: open the fingers, let go, lift the hand.
//!
//! Targets carry actuator noise (seeded, Gaussian, [`Options::noise`]).
//! The behaviours act on what the robot perceives (the camera's views, the
//! arm's encoders, the fingers' contacts); the world's true poses are read
//! only to render the camera's view, for the true state of tests and
//! tables, and when perception is off ([`Options::perceive`]: a robot with
//! perfect sight). A test (`sim-tests`' `acting`) checks which functions
//! read them.

use crate::arm::{down_at, iso, planar_iso, pose};
use crate::camera::Rng;
use crate::world::axis_yaw;
use crate::world::{BuildError, Kind, SimScene};
use faber_ir::ir::{Domain, Extent, Scene, State, Symbol};
use faber_world::{
    Arg, Backend, Call, CallOutcome, Failure, ParamKind, Pose as Target, Primitive, WorldError,
};
use nalgebra::{Isometry3, Translation3, UnitQuaternion, Vector3};
use rapier3d::prelude::*;

/// The simulator's motion primitives, which a domain's behaviours bind to
/// by name (`docs/backends.md` lists them, and a test checks that it
/// does).
pub const PRIMITIVES: [Primitive; 8] = {
    use ParamKind::{Number, Object, Pose};
    [
        Primitive {
            name: "grasp",
            params: &[("o", Object)],
            meaning: "open the hand, reach o's handle from above and close the fingers on it",
        },
        Primitive {
            name: "open_hand",
            params: &[("o", Object)],
            meaning: "open the fingers, let o go where it is and lift the hand clear",
        },
        Primitive {
            name: "move_held",
            params: &[("o", Object), ("target", Pose)],
            meaning: "carry the held o over the target pose and lower it until it rests there (as place_tool)",
        },
        Primitive {
            name: "place_tool",
            params: &[("t", Object), ("target", Pose)],
            meaning: "carry the held tool over the solved pose (its handle's centre and yaw) and lower it onto the table there",
        },
        Primitive {
            name: "pull_back",
            params: &[("t", Object), ("distance", Number)],
            meaning: "move the held tool straight toward the robot (-y) by distance metres, 0 to 1, at its height",
        },
        Primitive {
            name: "push_forward",
            params: &[("t", Object), ("distance", Number)],
            meaning: "move the held tool straight away from the robot (+y) by distance metres, 0 to 1, at its height",
        },
        Primitive {
            name: "slide",
            params: &[("t", Object), ("dx", Number), ("dy", Number)],
            meaning: "move the held tool in a straight line by (dx, dy) metres in the table plane (x to the robot's right, y away from it), each within 1 m",
        },
        Primitive {
            name: "lift",
            params: &[("t", Object), ("height", Number)],
            meaning: "raise the held tool straight up by height metres, 0 to 0.5",
        },
    ]
};

/// How many views `observe` takes at most when a view misses the tube or
/// the cube.
pub const LOOKS: usize = 3;

/// How many of the nearest clear places the in-hand view considers (it
/// skips those the arm's kinematics do not reach).
pub const LOOK_PLACES: usize = 200;
/// How many transit moves the in-hand view tries for each of its
/// [`IN_HAND_LOOKS`] looks.
pub const LOOK_TRIES: usize = 3;
/// How many looks the in-hand view makes before the held tool counts as
/// not seen, each from a place at least [`LOOK_APART`] from the last.
pub const IN_HAND_LOOKS: usize = 2;
/// See [`IN_HAND_LOOKS`] (metres).
pub const LOOK_APART: f64 = 0.06;
/// How far from where the robot believes its held tool is the camera
/// looks for it (metres).
pub const HELD_SEARCH: f64 = 0.05;
/// The tool point's height over the table when carrying (metres).
pub const CARRY: f64 = 0.16;
/// How far `slide` raises the held tool before it moves (metres): a tool
/// dragged sideways on the table, held near one end, is turned in the
/// hand by the friction at its far end.
pub const SLIDE_HOVER: f64 = 0.02;
/// The fingertips' height over a handle's bottom when grasping.
pub const TIP_CLEARANCE: f64 = 0.004;
/// How far the fingertips reach past the tool point (metres).
pub const TIP_BELOW_TCP: f64 = 0.01;
/// Where the hand takes a handle: this far from its front end (metres).
pub const GRASP_FROM_FRONT: f64 = 0.10;
/// The tool point's speed for moves in free space (m/s).
pub const SPEED: f64 = 0.25;
/// The tool point's speed near objects: down to a grasp, down to a
/// placement, pulling (m/s).
pub const SLOW: f64 = 0.08;

/// Seeded noise on what the arm is asked to do.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Noise {
    /// Standard deviation of a target's position in the plane (metres).
    pub position: f64,
    /// Standard deviation of a target's yaw (degrees).
    pub yaw: f64,
}

/// How the simulation runs.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Actuator noise.
    pub noise: Noise,
    /// Observe through the camera and perception (else the true state).
    pub perceive: bool,
    /// The friction of every object instead of the scene's, where given (a
    /// world unlike the scene's: the learner's `sim-gap` stand-in for the
    /// real robot).
    pub friction: Option<f64>,
    /// The camera's pixel noise instead of the scene's, where given.
    pub camera_noise: Option<faber_ir::ir::Noise>,
    /// The physics solver's iterations per step instead of
    /// [`crate::world::SOLVER_ITERATIONS`], where given: fewer make a step
    /// cheaper and contacts softer (measured in the sim bench).
    pub solver_iterations: Option<usize>,
    /// How this world differs from the scene as a real robot's does
    /// (none in the simulator; the learner's `sim-gap` sets them).
    pub real: Realism,
    /// Look at the held tool before placing it (the in-hand view: carried
    /// to a place where the camera sees it clear of the rest) and believe
    /// where it is seen (else trust the pose seen before the grasp: tests
    /// show what the view is worth).
    pub in_hand_view: bool,
    /// How a grasp holds the tool: welded to the hand (the default, for
    /// now) or by the pads' friction ([`crate::grip`]), with the placement
    /// lowered as a guarded move on the wrist's load.
    pub grip: GripModel,
}

/// How a grasp holds the tool ([`Options::grip`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum GripModel {
    /// A fixed joint between hand and tool once both fingers touch it, as
    /// Gazebo's grasp plugin does: the tool cannot slip.
    #[default]
    Welded,
    /// The pads' friction ([`crate::grip`]): the tool can slip and turn in
    /// the hand, and the grip is lost when the pads touch nothing of it.
    Friction,
}

/// What breaks sim-to-real transfer, as settings of a world: each zero (or
/// 1, the mass factor) leaves the world as the scene says. Everything drawn
/// is drawn at each reset from the reset's seed, on a stream apart from the
/// actuator noise's.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Realism {
    /// The camera's calibration error: where it truly is against where
    /// perception believes it (dx, dy in metres, yaw in degrees about its
    /// vertical axis).
    pub camera_offset: [f64; 3],
    /// The camera's true focal length over its calibration's (1: as
    /// calibrated): perception reads the scene's camera, the image is taken
    /// with this one.
    pub camera_focal: f64,
    /// The standard deviation of each arm joint's constant offset between
    /// its encoder and its position (degrees).
    pub joint_offset: f64,
    /// Each arm joint's backlash (degrees): the joint lags the command by
    /// half of it, on the side it last moved from.
    pub backlash: f64,
    /// The delay between a command and the motion (seconds).
    pub latency: f64,
    /// The factor on every dynamic object's mass.
    pub mass: f64,
    /// Each tool part's length and width within ± this of its definition
    /// (metres, uniform).
    pub tool_tolerance: f64,
    /// The standard deviation of each object's place in the table plane
    /// against the scene's (metres; the table stays).
    pub placement_jitter: f64,
}

impl Default for Realism {
    fn default() -> Realism {
        Realism {
            camera_offset: [0.0; 3],
            camera_focal: 1.0,
            joint_offset: 0.0,
            backlash: 0.0,
            latency: 0.0,
            mass: 1.0,
            tool_tolerance: 0.0,
            placement_jitter: 0.0,
        }
    }
}

impl Default for Options {
    fn default() -> Options {
        Options {
            noise: Noise {
                position: 0.001,
                yaw: 0.25,
            },
            perceive: true,
            friction: None,
            camera_noise: None,
            solver_iterations: None,
            real: Realism::default(),
            in_hand_view: true,
            grip: GripModel::Welded,
        }
    }
}

/// A tool held by the hand.
#[derive(Debug, Clone)]
struct Held {
    object: Symbol,
    /// The weld, with [`GripModel::Welded`].
    joint: Option<ImpulseJointHandle>,
    collider: ColliderHandle,
    /// The tool's frame in the tool point's frame.
    tool_in_tcp: Isometry3<f64>,
}

/// The simulated backend.
pub struct Sim {
    domain: Domain,
    urdf: Option<String>,
    options: Options,
    world: Option<SimScene>,
    scene: Option<Scene>,
    held: Option<Held>,
    rng: Rng,
    seed: u64,
    observations: u64,
    digest: u64,
    /// The last observation's perception warnings.
    warnings: Vec<String>,
    /// The table's extent and every other object's, as the view before the
    /// last grasp found them (where the in-hand view looks: `look`).
    clutter: Option<(Extent, Vec<Extent>)>,
}

impl Sim {
    /// A backend for `domain`'s scenes; `urdf` is the text of the robot
    /// file the scenes name (read by the caller).
    pub fn new(domain: Domain, urdf: Option<String>, options: Options) -> Sim {
        Sim {
            domain,
            urdf,
            options,
            world: None,
            scene: None,
            held: None,
            rng: Rng::new(0),
            warnings: vec![],
            clutter: None,
            seed: 0,
            observations: 0,
            digest: 0xcbf2_9ce4_8422_2325,
        }
    }

    /// The world, once reset.
    pub fn world(&self) -> Option<&SimScene> {
        self.world.as_ref()
    }

    /// The world, once reset, to drive the arm directly (tests and tools;
    /// a behaviour's motions go through [`Backend::perform`]).
    pub fn world_mut(&mut self) -> Option<&mut SimScene> {
        self.world.as_mut()
    }

    /// The domain.
    pub fn domain(&self) -> &Domain {
        &self.domain
    }

    /// A digest of every body's pose after every behaviour since the reset
    /// (FNV-1a over the poses' bits): equal digests, equal trajectories.
    pub fn digest(&self) -> u64 {
        self.digest
    }

    /// Moves the held tool in the hand by (`dx`, `dy`) metres and `dyaw`
    /// degrees in its own frame, as a grasp that shifted or turned it
    /// would; what the robot believes of it stays (tests: the in-hand view
    /// must see it). An error when the hand holds nothing.
    pub fn slip(&mut self, dx: f64, dy: f64, dyaw: f64) -> Result<(), Failure> {
        let held = self
            .held
            .clone()
            .ok_or_else(|| Failure::BadCall("the hand holds nothing".into()))?;
        let (w, _, _) = self.parts()?;
        let hand = w.robot.as_ref().map(|r| r.hand).ok_or(Failure::LostGrip)?;
        let body = w.body(held.object).ok_or(Failure::LostGrip)?.body;
        if let Some(j) = held.joint {
            w.physics.impulse_joints.remove(j, true);
        }
        let moved = iso(w.physics.bodies[body].position()) * planar_iso(dx, dy, 0.0, dyaw);
        w.physics.bodies[body].set_position(pose(&moved), true);
        if held.joint.is_some() {
            let joint = weld(w, hand, body);
            if let Some(h) = self.held.as_mut() {
                h.joint = Some(joint);
            }
        } else {
            w.regrip_here();
        }
        Ok(())
    }

    /// Physics steps taken since the reset.
    pub fn steps(&self) -> u64 {
        self.world.as_ref().map_or(0, |w| w.steps)
    }

    fn mix(&mut self) {
        let Some(w) = &self.world else { return };
        let mut h = self.digest;
        for (_, b) in w.physics.bodies.iter() {
            let p = b.position();
            for v in [
                p.translation.x,
                p.translation.y,
                p.translation.z,
                p.rotation.x,
                p.rotation.y,
                p.rotation.z,
                p.rotation.w,
            ] {
                for byte in v.to_bits().to_le_bytes() {
                    h ^= u64::from(byte);
                    h = h.wrapping_mul(0x0100_0000_01b3);
                }
            }
        }
        self.digest = h;
    }

    /// The true extents: each object's (each tool part's) box in the
    /// table plane at its body's pose now.
    pub fn true_state(&mut self) -> Option<State> {
        let name = self.domain.symbols.intern("true_state");
        let w = self.world.as_ref()?;
        Some(true_extents(w, name))
    }

    /// The camera's view now: the scene's objects (the robot is not drawn:
    /// a simplification the README states) ray-cast at their bodies' poses,
    /// with the camera's pixel noise drawn from the reset's seed and the
    /// number of views taken since. None without a camera.
    pub fn view(&mut self) -> Option<image::GrayImage> {
        let w = self.world.as_ref()?;
        let scene = self.scene.as_ref()?;
        let mut camera = scene.camera.clone()?;
        // A focal length off its calibration by a factor: the same image
        // size, the field of view narrower (factor above 1) or wider.
        let f = self.options.real.camera_focal;
        if f > 0.0 && (f - 1.0).abs() > 1e-12 {
            let half = (camera.fov / 2.0).to_radians();
            camera.fov = 2.0 * (half.tan() / f).atan().to_degrees();
        }
        let camera = &camera;
        let roles = faber_ir::roles::roles(&self.domain, scene);
        // A camera off its calibration by (dx, dy, yaw) sees the world as
        // the calibrated camera would see it moved by the inverse.
        let [dx, dy, dyaw] = self.options.real.camera_offset;
        let c = Vector3::new(camera.position[0], camera.position[1], 0.0);
        let off = Isometry3::from_parts(
            Translation3::from(c + Vector3::new(dx, dy, 0.0)),
            UnitQuaternion::from_axis_angle(&Vector3::z_axis(), dyaw.to_radians()),
        ) * Translation3::from(-c);
        let seen_from = off.inverse();
        let mut items = vec![];
        for b in &w.bodies {
            let at = seen_from * iso(w.physics.bodies[b.body].position());
            let role = roles
                .get(b.placement)
                .copied()
                .unwrap_or(faber_ir::roles::Role::Other);
            for part in &b.boxes {
                items.push(crate::camera::Renderable {
                    shape: SharedShape::cuboid(
                        part.half[0] as f32,
                        part.half[1] as f32,
                        part.half[2] as f32,
                    ),
                    pose: pose(&(at * iso(&part.local))),
                    shade: crate::camera::shades::of(role),
                });
            }
        }
        self.observations += 1;
        let seed = self
            .seed
            .wrapping_mul(0x100_0000_01b3)
            .wrapping_add(self.observations);
        Some(crate::camera::render(
            camera,
            &items,
            crate::camera::shades::BACKGROUND,
            seed,
        ))
    }

    /// The camera's view now and what perception makes of it.
    pub fn perceive_view(
        &mut self,
    ) -> Result<Option<(image::GrayImage, crate::perceive::Perceived)>, WorldError> {
        let Some(image) = self.view() else {
            return Ok(None);
        };
        let scene = self.scene.as_ref().ok_or(WorldError::NotReset)?;
        let camera = scene
            .camera
            .as_ref()
            .ok_or_else(|| WorldError::Backend("the scene has no camera".into()))?;
        let p = crate::perceive::perceive(&image, camera, &self.domain, scene)
            .map_err(|e| WorldError::Backend(format!("perception: {e:?}")))?;
        Ok(Some((image, p)))
    }

    /// The object a behaviour argument names.
    fn object(&self, call: &Call, i: usize) -> Result<Symbol, Failure> {
        match call.args.get(i) {
            Some(Arg::Object(s)) => Ok(*s),
            _ => Err(Failure::BadCall(format!(
                "argument {} of `{}` must be an object",
                i + 1,
                self.domain.name(call.behaviour)
            ))),
        }
    }

    fn noisy(&mut self, x: f64, y: f64, yaw: f64) -> (f64, f64, f64) {
        let n = self.options.noise;
        (
            x + n.position * self.rng.normal(),
            y + n.position * self.rng.normal(),
            yaw + n.yaw * self.rng.normal(),
        )
    }

    /// The world and the domain, apart, and the held tool's collider.
    fn parts(&mut self) -> Result<(&mut SimScene, &Domain, Option<ColliderHandle>), Failure> {
        let held = self.held.as_ref().map(|h| h.collider);
        let w = self
            .world
            .as_mut()
            .ok_or_else(|| Failure::BadCall("the world was not reset".into()))?;
        Ok((w, &self.domain, held))
    }

    /// The handle of `object`'s definition (its bar as the domain gives
    /// it: the robot knows a tool's nominal size, not the one it was made
    /// to), or `None` when `object` is not a tool.
    fn handle_bar(&self, object: Symbol) -> Option<faber_ir::ir::Bar> {
        self.domain
            .tools
            .iter()
            .find(|t| t.name == object)
            .and_then(|t| t.parts.first())
            .map(|p| p.bar)
    }

    /// Where the robot believes tool `object`'s frame is: as the camera
    /// sees it (perception on and a camera in the scene), else as the world
    /// tells it (the true pose: perception off is a robot with perfect
    /// sight, as `observe` then gives the true state). `held`: the tool is
    /// in the hand, believed at that pose (the camera reads it on the plane
    /// of its handle's top there, and takes the handle seen nearest it);
    /// `None`: it rests on the table, seen in a view of the whole scene,
    /// whose table and other objects are kept as the in-hand view's clutter.
    fn locate(
        &mut self,
        object: Symbol,
        held: Option<&Isometry3<f64>>,
    ) -> Result<Isometry3<f64>, Failure> {
        let bar = self.handle_bar(object).ok_or_else(|| {
            Failure::BadCall(format!("`{}` is not a tool", self.domain.name(object)))
        })?;
        let unseen = Failure::NotSeen {
            what: format!(
                "{} `{}`",
                if held.is_some() {
                    "the held tool"
                } else {
                    "the tool"
                },
                self.domain.name(object)
            ),
        };
        let has_camera = self.scene.as_ref().is_some_and(|s| s.camera.is_some());
        if !self.options.perceive || !has_camera {
            let w = self
                .world
                .as_ref()
                .ok_or_else(|| Failure::BadCall("the world was not reset".into()))?;
            let body = w.body(object).ok_or(unseen)?;
            return Ok(iso(w.physics.bodies[body.body].position()));
        }
        let Some(image) = self.view() else {
            return Err(unseen);
        };
        let Some((scene, camera)) = self
            .scene
            .as_ref()
            .and_then(|s| Some((s, s.camera.as_ref()?)))
        else {
            return Err(unseen);
        };
        let seen = match held {
            None => {
                let p = crate::perceive::perceive(&image, camera, &self.domain, scene).ok();
                let ds = p.map(|p| p.detections).unwrap_or_default();
                use crate::perceive::Class;
                let table = ds.iter().find(|d| d.class == Class::Table);
                self.clutter = table.map(|t| {
                    let others = ds
                        .iter()
                        .filter(|d| d.class != Class::Table && d.object != object)
                        .map(|d| d.extent)
                        .collect();
                    (t.extent, others)
                });
                ds.iter()
                    .find(|d| d.object == object && d.class == Class::Tool)
                    .and_then(|d| d.pose)
            }
            Some(at) => {
                let top = at.translation.z + bar.height / 2.0;
                let near = [at.translation.x, at.translation.y];
                crate::perceive::locate_tool(
                    &image,
                    camera,
                    &self.domain,
                    scene,
                    (object, Some(top)),
                    (near, HELD_SEARCH),
                )
                .ok()
                .flatten()
            }
        };
        let p = seen.ok_or(unseen)?;
        // A bare handle looks the same both ways round: its frame is taken
        // the way nearest where it is expected (as held, or as the scene
        // lays it), so that "its front end" stays the same end.
        let mut yaw = p.yaw;
        let bare = self
            .domain
            .tools
            .iter()
            .any(|t| t.name == object && t.parts.len() == 1);
        let expected = match held {
            Some(at) => {
                let a = at.rotation * Vector3::y();
                Some(axis_yaw([a.x, a.y]))
            }
            None => scene
                .placements
                .iter()
                .find(|q| q.object == object)
                .map(|q| q.yaw),
        };
        if let (true, Some(e)) = (bare, expected)
            && ((yaw - e + 540.0).rem_euclid(360.0) - 180.0).abs() > 90.0
        {
            yaw += 180.0;
        }
        Ok(planar_iso(p.x, p.y, p.top - bar.height / 2.0, yaw))
    }

    /// The in-hand view: the held tool carried, at its height and yaw, to
    /// the nearest place where the camera sees it clear of everything the
    /// grasp's view found ([`crate::look`]), looked at there, and believed
    /// where it is seen from then on. Perception off, the world tells its
    /// pose.
    fn look_in_hand(&mut self, object: Symbol) -> Result<(), Failure> {
        let held = self.held(object)?;
        let bar = self.handle_bar(object).ok_or(Failure::LostGrip)?;
        let camera = self
            .scene
            .as_ref()
            .and_then(|s| s.camera.as_ref())
            .map(|c| c.position);
        let perceive = self.options.perceive;
        let clutter = self.clutter.clone();
        let w = self
            .world
            .as_ref()
            .ok_or_else(|| Failure::BadCall("the world was not reset".into()))?;
        let believed = w.tcp().ok_or(Failure::LostGrip)? * held.tool_in_tcp;
        // The clear places at a clearance (none with perception off, or
        // without the grasp's view of the table).
        let corners = crate::look::footprint(&self.domain, object);
        let top = believed.translation.z + bar.height / 2.0;
        let clear = |clearance: f64| match (perceive, camera, clutter.as_ref()) {
            (true, Some(camera), Some((table, clutter))) => crate::look::clear_places(
                &corners,
                &believed,
                (camera, top),
                (table, clutter),
                clearance,
            ),
            _ => vec![],
        };
        let [first, rest @ ..] = crate::look::clearances();
        let places = clear(first);
        if !places.is_empty() {
            return self
                .look_from(object, &held, &believed, &places)
                .unwrap_or_else(|| self.see_held(object, &held));
        }
        // Nowhere clear by the full clearance: look where it is, and if the
        // tool is not found there, from the nearest places clear by less.
        self.see_held(object, &held).or_else(|e| {
            rest.into_iter()
                .map(clear)
                .find(|p| !p.is_empty())
                .and_then(|p| self.look_from(object, &held, &believed, &p))
                .unwrap_or(Err(e))
        })
    }

    /// The in-hand view from `places` (nearest first): the first the arm's
    /// kinematics reach and a transit gets to, and if the tool is not
    /// found there, the next such place [`LOOK_APART`] away, up to
    /// [`IN_HAND_LOOKS`] looks. `None` when no place was reached.
    fn look_from(
        &mut self,
        object: Symbol,
        held: &Held,
        believed: &Isometry3<f64>,
        places: &[[f64; 2]],
    ) -> Option<Result<(), Failure>> {
        let (mut tries, mut looks) = (0, 0);
        let mut looked_from: Option<[f64; 2]> = None;
        let mut unseen = None;
        for p in places.iter().take(LOOK_PLACES) {
            if looked_from.is_some_and(|q| (p[0] - q[0]).hypot(p[1] - q[1]) < LOOK_APART) {
                continue;
            }
            let Ok((w, d, held_c)) = self.parts() else {
                break;
            };
            let mut at = *believed;
            at.translation.x = p[0];
            at.translation.y = p[1];
            let t = at * held.tool_in_tcp.inverse();
            let target = crate::kin::Target {
                position: t.translation.vector,
                rotation: t.rotation,
            };
            if w.arm_solution(&target).is_none() {
                continue;
            }
            tries += 1;
            let Ok(path) = w.plan_transit(&target, held_c).map(|t| t.path) else {
                if tries >= LOOK_TRIES * IN_HAND_LOOKS {
                    break;
                }
                continue;
            };
            // Short of the place (the arm sagging far out under the tool),
            // with the friction grip the look is made from where the arm
            // is.
            match w.follow(&path, SPEED, &mut arm_free(d, held_c)) {
                Ok(()) => {}
                Err(Failure::Timeout) if w.friction_grip => {}
                Err(f) => return Some(Err(f)),
            }
            w.settle(&path, 0.0005, 1.0);
            looks += 1;
            looked_from = Some(*p);
            match self.see_held(object, held) {
                Ok(()) => return Some(Ok(())),
                Err(e) => unseen = Some(Err(e)),
            }
            if looks >= IN_HAND_LOOKS {
                break;
            }
        }
        unseen
    }

    /// One look at the held tool where the arm holds it now: believed
    /// where it is seen from then on.
    fn see_held(&mut self, object: Symbol, held: &Held) -> Result<(), Failure> {
        let (w, _, _) = self.parts()?;
        let now = w.tcp().ok_or(Failure::LostGrip)?;
        let believed = now * held.tool_in_tcp;
        let seen = self.locate(object, Some(&believed))?;
        if let Some(h) = self.held.as_mut() {
            h.tool_in_tcp = now.inverse() * seen;
        }
        Ok(())
    }

    fn grasp(&mut self, object: Symbol) -> Result<(), Failure> {
        if self.held.is_some() {
            return Err(Failure::BadCall("the hand already holds a tool".into()));
        }
        let w = self
            .world
            .as_ref()
            .ok_or_else(|| Failure::BadCall("the world was not reset".into()))?;
        let body = w
            .body(object)
            .filter(|b| b.kind == Kind::Tool)
            .ok_or_else(|| {
                Failure::BadCall(format!("`{}` is not a tool", self.domain.name(object)))
            })?
            .clone();
        let bar = self.handle_bar(object).ok_or_else(|| {
            Failure::BadCall(format!("`{}` is not a tool", self.domain.name(object)))
        })?;
        // The handle as the robot sees it, taken GRASP_FROM_FRONT from its
        // front end as its definition measures it.
        let seen = self.locate(object, None)?;
        let axis = seen.rotation * Vector3::y();
        let yaw = axis_yaw([axis.x, axis.y]);
        let at = grip_point(seen.translation.vector, axis, &bar);
        let bottom = seen.translation.z - bar.height / 2.0;
        let (x, y, yaw) = self.noisy(at.x, at.y, yaw);
        let z = bottom + TIP_CLEARANCE + TIP_BELOW_TCP;
        let above = down_at(Vector3::new(x, y, CARRY), yaw);
        let down = down_at(Vector3::new(x, y, z), yaw);
        let (w, d, held_c) = self.parts()?;
        let stroke = w.robot.as_ref().map_or(0.04, |r| r.finger_stroke);
        w.set_fingers(0.0);
        let path = w.plan_transit(&above, held_c)?.path;
        w.follow(&path, SPEED, &mut arm_free(d, held_c))?;
        let path = w.plan_path(&[down])?;
        w.follow(&path, SLOW, &mut arm_free(d, held_c))?;
        w.set_fingers(stroke);
        let fingers = w
            .robot
            .as_ref()
            .map(|r| r.finger_colliders)
            .ok_or(Failure::MissedGrasp)?;
        let mut both = false;
        for _ in 0..(1.0 / crate::world::DT) as usize {
            w.step();
            if fingers.iter().all(|f| w.touching(*f, body.collider)) {
                both = true;
                // Let the squeeze build before the joint takes over.
                w.wait(0.1);
                break;
            }
        }
        if !both || !fingers.iter().all(|f| w.touching(*f, body.collider)) {
            w.set_fingers(0.0);
            w.wait(0.3);
            return Err(Failure::MissedGrasp);
        }
        let joint = if w.friction_grip {
            if !w.take_grip(body.body, &body.colliders, bar.height) {
                return Err(Failure::MissedGrasp);
            }
            None
        } else {
            let hand = w
                .robot
                .as_ref()
                .map(|r| r.hand)
                .ok_or(Failure::MissedGrasp)?;
            Some(weld(w, hand, body.body))
        };
        // What the robot believes it holds: the tool where it was seen,
        // against the tool point where the fingers closed (encoders).
        let tcp = w.tcp().ok_or(Failure::MissedGrasp)?;
        self.held = Some(Held {
            object,
            joint,
            collider: body.collider,
            tool_in_tcp: tcp.inverse() * seen,
        });
        let (w, d, held_c) = self.parts()?;
        let up = down_at(Vector3::new(x, y, CARRY), yaw);
        let path = w.plan_path(&[up])?;
        w.follow(&path, SLOW, &mut arm_free(d, held_c))
    }

    fn held(&self, object: Symbol) -> Result<Held, Failure> {
        match &self.held {
            Some(h) if h.object == object => Ok(h.clone()),
            _ => Err(Failure::BadCall(format!(
                "the hand does not hold `{}`",
                self.domain.name(object)
            ))),
        }
    }

    fn place(&mut self, object: Symbol, target: Target) -> Result<(), Failure> {
        if self.options.in_hand_view {
            self.look_in_hand(object)?;
        }
        let held = self.held(object)?;
        let bar = self.handle_bar(object).ok_or(Failure::LostGrip)?;
        let (x, y, yaw) = self.noisy(target.x, target.y, target.yaw);
        let (w, d, held_c) = self.parts()?;
        let body = w.body(object).ok_or(Failure::LostGrip)?.clone();
        // Where the tool's frame goes: resting on the table at the target
        // (its handle's nominal height).
        let rest_z = bar.height / 2.0 + 0.002;
        let tool_at = |z: f64| planar_iso(x, y, z, yaw);
        let tcp_for = |tool_in_tcp: &Isometry3<f64>, z: f64| {
            let t = tool_at(z) * tool_in_tcp.inverse();
            crate::kin::Target {
                position: t.translation.vector,
                rotation: t.rotation,
            }
        };
        let lift = held.tool_in_tcp.translation.z;
        let carry = tcp_for(&held.tool_in_tcp, CARRY + lift);
        let now = w.tcp().ok_or(Failure::LostGrip)?;
        let mut up = carry;
        up.position.x = now.translation.x;
        up.position.y = now.translation.y;
        up.rotation = now.rotation;
        // Over the target first, held there until the arm has caught up,
        // then straight down: a lagging arm must not sweep the tool into
        // the tube's wall.
        let rise = w.plan_path(&[up])?;
        w.follow(&rise, SPEED, &mut arm_free(d, held_c))?;
        let over = w.plan_transit(&carry, held_c)?.path;
        w.follow(&over, SPEED, &mut arm_free(d, held_c))?;
        w.settle(&over, 0.0005, 1.0);
        // The arm sags and lags under the tool's load: correct for the
        // tool's pose error against where it should be, by the encoders and
        // the tool's pose in the hand as last seen. With the weld, once,
        // from where the arm is; with the friction grip until within
        // CORRECTED (at most CORRECTIONS times), each added to where the arm
        // was told to go (it sags from there: from where it sags to, each
        // correction would add the sag again) and held until the arm has
        // caught up.
        let friction = w.friction_grip;
        let desired = tool_at(CARRY + lift);
        let (mut shift, mut yaw_shift) = (Vector3::zeros(), 0.0);
        for _ in 0..if friction { CORRECTIONS } else { 1 } {
            let now = w.tcp().ok_or(Failure::LostGrip)?;
            let actual = now * held.tool_in_tcp;
            let err = desired.translation.vector - actual.translation.vector;
            let yaw_err = (desired.rotation * actual.rotation.inverse())
                .euler_angles()
                .2;
            if friction && err.xy().norm() < CORRECTED.0 && yaw_err.abs() < CORRECTED.1.to_radians()
            {
                break;
            }
            shift += Vector3::new(err.x, err.y, 0.0);
            yaw_shift += yaw_err;
            let from = if friction {
                carry
            } else {
                crate::kin::Target {
                    position: now.translation.vector,
                    rotation: now.rotation,
                }
            };
            let told = crate::kin::Target {
                position: from.position + shift,
                rotation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_shift)
                    * from.rotation,
            };
            let fix = w.plan_path(&[told])?;
            w.follow(&fix, SLOW, &mut arm_free(d, held_c))?;
            if friction {
                w.settle(&fix, 0.0005, 0.5);
            }
        }
        let correct = |t: crate::kin::Target| crate::kin::Target {
            position: t.position + shift,
            rotation: UnitQuaternion::from_axis_angle(&Vector3::z_axis(), yaw_shift) * t.rotation,
        };
        // Straight down onto the table. What the tool meets on the way is
        // the physics': a hook that brushes a wall slides past it; one
        // pressed into a fixed obstacle deeper than JAM_DEPTH is jammed.
        // With the weld, a lowering that cannot finish is jammed on the
        // fixed obstacle it rests on. With the friction grip it is a guarded
        // move: the wrist feels the tool's load against what it was in free
        // air; a change of TOUCHDOWN near the table is the tool landing (the
        // arm stops there); above the table the tool goes on while the
        // change stays under PRESSED (a hook brushing a wall or an edge
        // slides past it) and is jammed on what it touches when pressed
        // harder.
        let rest = correct(tcp_for(&held.tool_in_tcp, rest_z));
        let fixed = fixed_obstacles(w);
        let parts = body.colliders.clone();
        let path = w.plan_path(&[rest])?;
        let settled = (GUARD_SETTLE / crate::world::DT / crate::arm::CHECK_EVERY as f64) as usize;
        let (mut free, mut checks) = (None, 0);
        let near = |w: &SimScene| {
            w.tcp()
                .is_some_and(|t| t.translation.z - rest.position.z <= STOPPED_HIGH)
        };
        let lowered = w.follow_until(
            &path,
            SLOW,
            &mut |w: &SimScene| {
                arm_free(d, held_c)(w).or_else(|| {
                    against(w, &parts, &fixed, JAM_DEPTH).map(|o| Failure::Jammed {
                        against: o.to_string(),
                    })
                })
            },
            &mut |w: &SimScene| {
                if !friction {
                    return false;
                }
                // The load once the arm moves steadily down: its start is
                // not a touch.
                checks += 1;
                if checks <= settled {
                    free = w.wrist_load();
                    return false;
                }
                let change = load_change(free, w.wrist_load());
                if near(w) {
                    change.0 > TOUCHDOWN.0 || change.1 > TOUCHDOWN.1
                } else {
                    change.0 > PRESSED.0 || change.1 > PRESSED.1
                }
            },
        );
        let jammed = |w: &SimScene| match (friction, against(w, &parts, &fixed, 0.0)) {
            (_, Some(o)) => Failure::Jammed {
                against: o.to_string(),
            },
            (false, None) => Failure::Timeout,
            (true, None) => Failure::Jammed {
                against: touched_by(w, &parts, d).unwrap_or_else(|| "something".into()),
            },
        };
        match lowered {
            Err(Failure::Timeout) => Err(jammed(w)),
            Ok(true) if !near(w) => Err(jammed(w)),
            other => other.map(|_| ()),
        }
    }

    /// The held tool moved in a straight line by `by` (metres), slowly,
    /// stopped if the arm touches anything (the tool may push objects).
    fn straight(&mut self, object: Symbol, by: Vector3<f64>) -> Result<(), Failure> {
        self.held(object)?;
        let (w, d, held_c) = self.parts()?;
        // With the friction grip, from where the arm was told to be (its
        // sag kept as it is: from where it sags to, each move would add
        // it again and press a landed tool into the table).
        let now = if w.friction_grip {
            w.commanded_tcp()
        } else {
            w.tcp()
        }
        .ok_or(Failure::LostGrip)?;
        let end = now.translation.vector + by;
        let path = w.plan_path(&[crate::kin::Target {
            position: end,
            rotation: now.rotation,
        }])?;
        w.follow(&path, SLOW, &mut arm_free(d, held_c))
    }

    fn open(&mut self, object: Symbol) -> Result<(), Failure> {
        let held = self.held(object)?;
        let (w, _, _) = self.parts()?;
        w.set_fingers(0.0);
        if let Some(j) = held.joint {
            w.physics.impulse_joints.remove(j, true);
        }
        w.release_grip();
        w.wait(0.3);
        self.held = None;
        let (w, d, held_c) = self.parts()?;
        let now = w.tcp().ok_or(Failure::LostGrip)?;
        let mut up = now.translation.vector;
        up.z = CARRY;
        let path = w.plan_path(&[crate::kin::Target {
            position: up,
            rotation: now.rotation,
        }])?;
        w.follow(&path, SPEED, &mut arm_free(d, held_c))
    }

    fn run(&mut self, call: &Call) -> Result<(), Failure> {
        let name = self.domain.name(call.behaviour).to_string();
        let pose_arg = |i: usize| match call.args.get(i) {
            Some(Arg::Pose(p)) => Ok(*p),
            _ => Err(Failure::BadCall(format!(
                "argument {} of `{name}` must be a pose",
                i + 1
            ))),
        };
        match name.as_str() {
            "grasp" => self.grasp(self.object(call, 0)?),
            "open_hand" => self.open(self.object(call, 0)?),
            "place_tool" | "move_held" => {
                let o = self.object(call, 0)?;
                self.place(o, pose_arg(1)?)
            }
            "pull_back" | "push_forward" => {
                let o = self.object(call, 0)?;
                let d = number_arg(call, 1, &name, 0.0, 1.0)?;
                let dy = if name == "pull_back" { -d } else { d };
                self.straight(o, Vector3::new(0.0, dy, 0.0))
            }
            "slide" => {
                let o = self.object(call, 0)?;
                let dx = number_arg(call, 1, &name, -1.0, 1.0)?;
                let dy = number_arg(call, 2, &name, -1.0, 1.0)?;
                // Raised off the table first: dragged sideways on it, the
                // tool's far end would turn it in the hand.
                self.straight(o, Vector3::new(0.0, 0.0, SLIDE_HOVER))?;
                self.straight(o, Vector3::new(dx, dy, 0.0))
            }
            "lift" => {
                let o = self.object(call, 0)?;
                let h = number_arg(call, 1, &name, 0.0, 0.5)?;
                self.straight(o, Vector3::new(0.0, 0.0, h))
            }
            _ => Err(Failure::Unsupported(
                self.domain.name(call.behaviour).to_string(),
            )),
        }
    }
}

/// Where the hand takes a handle whose centre is `centre` and whose axis
/// (from its front end to its back end) is `axis`: [`GRASP_FROM_FRONT`]
/// from its front end, by the definition's length `bar`.
fn grip_point(centre: Vector3<f64>, axis: Vector3<f64>, bar: &faber_ir::ir::Bar) -> Vector3<f64> {
    centre - axis * (bar.length / 2.0 - GRASP_FROM_FRONT)
}

/// Argument `i` of `call` (behaviour `name`): a finite number from `lo` to
/// `hi` (metres).
fn number_arg(call: &Call, i: usize, name: &str, lo: f64, hi: f64) -> Result<f64, Failure> {
    match call.args.get(i) {
        Some(Arg::Number(v)) if v.is_finite() && *v >= lo && *v <= hi => Ok(*v),
        _ => Err(Failure::BadCall(format!(
            "argument {} of `{name}` must be a number from {lo} to {hi} m",
            i + 1
        ))),
    }
}

/// How much the load on the wrist may change while a held tool is lowered
/// near the table before the tool counts as having landed: a force along
/// the approach axis (N) and a torque about the pads' axes (N·m). The
/// tool's weight is about 1 N; the pads slip at about 0.5 N·m
/// ([`crate::grip`]).
pub const TOUCHDOWN: (f64, f64) = (0.5, 0.1);

/// How far above its resting height a lowered tool may be and still count
/// as near the table (metres): a landing there ends the lowering; higher,
/// what the tool meets is something else (a tube's wall is 8 cm high).
pub const STOPPED_HIGH: f64 = 0.015;

/// How many times a placement corrects the held tool's pose over its
/// target before lowering it, and how near is near enough (metres,
/// degrees).
pub const CORRECTIONS: usize = 3;
/// See [`CORRECTIONS`].
pub const CORRECTED: (f64, f64) = (0.0015, 0.5);

/// How long a lowering moves before its wrist load is the one a touch is
/// felt against (seconds): the arm's start is not a touch.
pub const GUARD_SETTLE: f64 = 0.1;

/// How hard a held tool lowered above the table may press on what it
/// meets and go on down (N along the approach axis, N·m about the pads'
/// axes): under the pads' slip (about 0.5 N·m, [`crate::grip`]) at a lever
/// of 0.3 m.
pub const PRESSED: (f64, f64) = (1.5, 0.3);

/// How much the wrist's load `now` differs from `free` (free air): the
/// force along the approach axis (N) and the largest torque (N·m).
fn load_change(free: Option<[f64; 6]>, now: Option<[f64; 6]>) -> (f64, f64) {
    let (Some(a), Some(b)) = (free, now) else {
        return (0.0, 0.0);
    };
    let torque = (3..6).map(|i| (b[i] - a[i]).abs()).fold(0.0, f64::max);
    ((b[2] - a[2]).abs(), torque)
}

/// The object one of `parts` touches (the cube, a tool lying on the
/// table), for a trial's log.
fn touched_by(w: &SimScene, parts: &[ColliderHandle], domain: &Domain) -> Option<String> {
    w.bodies
        .iter()
        .filter(|b| matches!(b.kind, Kind::Box | Kind::Tool))
        .filter(|b| !b.colliders.iter().any(|c| parts.contains(c)))
        .find(|b| {
            b.colliders
                .iter()
                .any(|o| parts.iter().any(|p| w.touching(*p, *o)))
        })
        .map(|b| format!("`{}`", domain.name(b.object)))
}

/// Holds `tool` rigidly to `hand` where it is now (the simulator's grasp:
/// a fixed joint, as Gazebo's grasp plugin does; the physics' own state,
/// not anything the robot knows).
fn weld(w: &mut SimScene, hand: RigidBodyHandle, tool: RigidBodyHandle) -> ImpulseJointHandle {
    let hand_pose = iso(w.physics.bodies[hand].position());
    let tool_now = iso(w.physics.bodies[tool].position());
    let frame1 = pose(&(hand_pose.inverse() * tool_now));
    let joint = FixedJointBuilder::new()
        .local_frame1(frame1)
        .local_frame2(Pose::IDENTITY)
        .build();
    w.physics.impulse_joints.insert(hand, tool, joint, true)
}

/// How deep a held tool may press into a fixed obstacle before it counts
/// as jammed there (metres): the contact solver keeps a resting contact
/// within a millimetre.
pub const JAM_DEPTH: f64 = 0.002;

/// The colliders a tool can jam against, each with what to call it: the
/// walls of tubes and boxes without mass above the table.
fn fixed_obstacles(w: &SimScene) -> Vec<(ColliderHandle, &'static str)> {
    w.bodies
        .iter()
        .filter_map(|b| match b.kind {
            Kind::Tube => Some((b, "the tube's wall")),
            Kind::Fixed
                if iso(w.physics.bodies[b.body].position()).translation.z
                    + b.boxes.iter().map(|x| x.half[2]).fold(0.0, f64::max)
                    > 1e-3 =>
            {
                Some((b, "a fixed box"))
            }
            _ => None,
        })
        .flat_map(|(b, what)| b.colliders.iter().map(move |c| (*c, what)))
        .collect()
}

/// The first fixed obstacle one of `parts` touches, pressed in deeper than
/// `depth` (0: any contact).
fn against(
    w: &SimScene,
    parts: &[ColliderHandle],
    fixed: &[(ColliderHandle, &'static str)],
    depth: f64,
) -> Option<&'static str> {
    fixed.iter().find_map(|(o, what)| {
        parts
            .iter()
            .any(|p| {
                if depth > 0.0 {
                    w.penetration(*p, *o) > depth
                } else {
                    w.touching(*p, *o)
                }
            })
            .then_some(*what)
    })
}

/// A check, after every step of a motion, that stops it when the arm
/// (other than its fingers) presses on an object other than the held one
/// ([`SimScene::arm_contact`]), or when the pads have let the held tool go
/// (`LostGrip`, a contact fact: [`crate::grip`]).
fn arm_free<'a>(
    domain: &'a Domain,
    held: Option<ColliderHandle>,
) -> impl FnMut(&SimScene) -> Option<Failure> + 'a {
    move |w: &SimScene| {
        if held.is_some() && w.grip_lost() {
            return Some(Failure::LostGrip);
        }
        w.arm_contact(held).map(|(link, o)| Failure::Collision {
            with: format!("{} (the arm's {link})", domain.name(o)),
        })
    }
}

/// Each object's extent at its body's pose.
pub fn true_extents(w: &SimScene, name: Symbol) -> State {
    let mut extents: Vec<(Symbol, Extent)> = vec![];
    for b in &w.bodies {
        let at = iso(w.physics.bodies[b.body].position());
        let mut add = |object: Symbol, e: Extent| {
            if let Some((_, old)) = extents.iter_mut().find(|(o, _)| *o == object) {
                old.xmin = old.xmin.min(e.xmin);
                old.ymin = old.ymin.min(e.ymin);
                old.xmax = old.xmax.max(e.xmax);
                old.ymax = old.ymax.max(e.ymax);
            } else {
                extents.push((object, e));
            }
        };
        for part in &b.boxes {
            let p = at * iso(&part.local);
            let mut e = Extent {
                xmin: f64::INFINITY,
                ymin: f64::INFINITY,
                xmax: f64::NEG_INFINITY,
                ymax: f64::NEG_INFINITY,
            };
            for sx in [-1.0, 1.0] {
                for sy in [-1.0, 1.0] {
                    for sz in [-1.0, 1.0] {
                        let c = p * nalgebra::Point3::new(
                            sx * part.half[0],
                            sy * part.half[1],
                            sz * part.half[2],
                        );
                        e.xmin = e.xmin.min(c.x);
                        e.ymin = e.ymin.min(c.y);
                        e.xmax = e.xmax.max(c.x);
                        e.ymax = e.ymax.max(c.y);
                    }
                }
            }
            add(part.object, e);
        }
    }
    State { name, extents }
}

impl Backend for Sim {
    fn reset(&mut self, scene: &Scene, seed: u64) -> Result<(), WorldError> {
        let mut scene = scene.clone();
        if let Some(f) = self.options.friction {
            for p in &mut scene.placements {
                p.friction = f;
            }
        }
        if let (Some(n), Some(c)) = (self.options.camera_noise, scene.camera.as_mut()) {
            c.noise = Some(n);
        }
        // The real world's differences, drawn from the reset's seed on a
        // stream of their own: the objects placed where the scene says
        // within a jitter (the table stays), the tools made within their
        // tolerance, the masses off, the arm's joints offset.
        let real = self.options.real;
        let mut draw = Rng::new(seed ^ 0x5245_414c_574f_524c);
        let mut placed = scene.clone();
        if real.placement_jitter > 0.0 {
            let roles = faber_ir::roles::roles(&self.domain, &scene);
            for (p, role) in placed.placements.iter_mut().zip(roles) {
                if role != faber_ir::roles::Role::Table {
                    p.position[0] += real.placement_jitter * draw.normal();
                    p.position[1] += real.placement_jitter * draw.normal();
                }
            }
        }
        let vary = crate::world::Variation {
            mass: real.mass,
            tool_tolerance: real.tool_tolerance,
            seed: draw.next_u64(),
        };
        let scene = &scene;
        let mut world = SimScene::build_varied(&self.domain, &placed, self.urdf.as_deref(), &vary)
            .map_err(|e| {
                WorldError::Backend(match e {
                    BuildError::Robot(m) => format!("robot: {m}"),
                    BuildError::Placement(m) => m,
                })
            })?;
        if self.options.grip == GripModel::Friction {
            world.hold_by_friction();
        }
        if let Some(n) = self.options.solver_iterations {
            world.physics.integration_parameters.num_solver_iterations = n.max(1);
        }
        let mut offsets = [0.0; crate::kin::DOF];
        if real.joint_offset > 0.0 {
            for o in &mut offsets {
                *o = (real.joint_offset * draw.normal()).to_radians();
            }
        }
        world.set_joint_errors(offsets, real.backlash.to_radians(), real.latency);
        self.rng = Rng::new(seed);
        self.seed = seed;
        self.observations = 0;
        self.held = None;
        self.clutter = None;
        self.digest = 0xcbf2_9ce4_8422_2325;
        if let Some(r) = &world.robot {
            // Start at rest over the middle of the bench, the hand down.
            let home = down_at(Vector3::new(0.0, 0.2, CARRY), 0.0);
            let seed_q = [0.0, -0.55, 0.0, 0.75, 0.0, 1.26, 0.0];
            let q = r.chain.solve(&home, &seed_q).ok_or_else(|| {
                WorldError::Backend("the robot cannot reach its home pose over the bench".into())
            })?;
            world.teleport_arm(&q);
            world.set_fingers(0.0);
        }
        // Let the objects settle on the table.
        world.wait(0.25);
        self.world = Some(world);
        self.scene = Some(scene.clone());
        self.mix();
        Ok(())
    }

    fn observe(&mut self) -> Result<State, WorldError> {
        self.warnings.clear();
        if self.options.perceive {
            // A robot that misses the tube or the cube in a view looks
            // again (a fresh image, fresh noise), up to LOOKS views.
            let needed: Vec<Symbol> = match &self.scene {
                Some(scene) => faber_ir::roles::roles(&self.domain, scene)
                    .iter()
                    .zip(&scene.placements)
                    .filter(|(r, _)| {
                        matches!(r, faber_ir::roles::Role::Tube | faber_ir::roles::Role::Cube)
                    })
                    .map(|(_, p)| p.object)
                    .collect(),
                None => vec![],
            };
            let mut last = None;
            for _ in 0..LOOKS {
                let Some((_, p)) = self.perceive_view()? else {
                    break;
                };
                let complete = needed
                    .iter()
                    .all(|o| p.state.extents.iter().any(|(x, _)| x == o));
                last = Some(p.state);
                self.warnings = p.warnings;
                if complete {
                    break;
                }
            }
            if let Some(state) = last {
                return Ok(state);
            }
        }
        let name = self.domain.symbols.intern("observed");
        let w = self.world.as_ref().ok_or(WorldError::NotReset)?;
        Ok(true_extents(w, name))
    }

    fn perform(&mut self, call: &Call) -> Result<CallOutcome, WorldError> {
        let Some(w) = &self.world else {
            return Err(WorldError::NotReset);
        };
        if w.tcp().is_none() {
            return Err(WorldError::NoRobot);
        }
        let out = match self.run(call) {
            Ok(()) => CallOutcome::Completed,
            Err(f) => CallOutcome::Failed(f),
        };
        self.mix();
        Ok(out)
    }

    fn behaviours(&self) -> Vec<String> {
        PRIMITIVES.iter().map(|p| p.name.to_string()).collect()
    }

    fn ground_truth(&self) -> Option<State> {
        let w = self.world.as_ref()?;
        let name = self.scene.as_ref()?.name;
        Some(true_extents(w, name))
    }

    fn observation_warnings(&self) -> Vec<String> {
        self.warnings.clone()
    }

    fn actuator_noise(&self) -> Option<f64> {
        Some(self.options.noise.position)
    }

    /// By the arm's kinematics from where it stands: the hand pointing
    /// down over the grip (GRASP_FROM_FRONT from the handle's front end at
    /// that yaw), at the carrying height and lowered to a handle on the
    /// table. What a plan's moves do after the placement is not asked.
    fn reachable(&self, tool: Symbol, pose: [f64; 3]) -> Option<bool> {
        let w = self.world.as_ref()?;
        let robot = w.robot.as_ref()?;
        let bar = self.handle_bar(tool)?;
        let [x, y, yaw] = pose;
        let axis = planar_iso(0.0, 0.0, 0.0, yaw).rotation * Vector3::y();
        let grip = grip_point(Vector3::new(x, y, 0.0), axis, &bar);
        let seed = w.arm_q();
        Some([CARRY, TIP_CLEARANCE + TIP_BELOW_TCP].iter().all(|&z| {
            robot
                .chain
                .solve(&down_at(Vector3::new(grip.x, grip.y, z), yaw), &seed)
                .is_some()
        }))
    }
}
