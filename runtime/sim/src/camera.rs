//! The overhead camera: its pinhole model (world point ↔ pixel), rendering
//! by ray casting with parry, seeded pixel noise, and drawing extents on a
//! view.
//!
//! The camera of a scene ([`Camera`]) is a pinhole at `position` looking
//! straight down (−z). Its horizontal field of view is `fov` degrees; pixels
//! are square and the principal point is the image centre. Image columns
//! grow along world +x and rows along world −y, so the top row shows the far
//! side of the table (largest y).
//!
//! Pixel coordinates are continuous: the image spans `[0, width] × [0,
//! height]` and the centre of the pixel in column `i`, row `j` is
//! `(i + 0.5, j + 0.5)`.
//!
//! Rendering casts one ray per pixel centre; the nearest hit gives the
//! pixel its item's shade (a flat albedo on a 0 black .. 1 white scale), no
//! hit gives the background. Gaussian noise (the camera's [`Noise`](faber_ir::ir::Noise)) is then
//! added to every pixel, from a seeded generator, and the result clamped to
//! [0, 1] and stored as 8 bits: the same seed gives the same image.

use faber_ir::ir::{Camera, Domain, Extent, Symbol};
use faber_ir::roles::{Role, roles};
use image::{GrayImage, Luma, Rgb, RgbImage};
use rapier3d::math::{Pose, Vec3};
use rapier3d::parry::query::Ray;
use rapier3d::parry::shape::SharedShape;

/// The shades (albedos, 0 black .. 1 white) the simulator gives each kind
/// of object, and the floor's seen around the table.
pub mod shades {
    /// The floor around the table (what a ray that hits nothing sees).
    pub const BACKGROUND: f32 = 0.0;
    /// The table top.
    pub const TABLE: f32 = 0.4;
    /// The tube's walls.
    pub const TUBE: f32 = 0.65;
    /// A cube.
    pub const CUBE: f32 = 0.92;
    /// A tool.
    pub const TOOL: f32 = 0.15;
    /// Anything else.
    pub const OTHER: f32 = 0.35;

    use faber_ir::roles::Role;

    /// The shade an object of `role` is rendered in.
    pub fn of(role: Role) -> f32 {
        match role {
            Role::Table => TABLE,
            Role::Tube => TUBE,
            Role::Cube => CUBE,
            Role::Tool => TOOL,
            Role::Other => OTHER,
        }
    }
}

/// The pinhole model of a [`Camera`].
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CameraModel {
    /// The optical centre (metres).
    pub centre: [f64; 3],
    /// The focal length in pixels.
    pub focal: f64,
    /// Image width and height in pixels.
    pub size: [f64; 2],
}

impl CameraModel {
    /// The model of a camera, or `None` when its resolution is empty or its
    /// field of view is not strictly between 0 and 180 degrees.
    pub fn new(camera: &Camera) -> Option<CameraModel> {
        let [w, h] = camera.resolution;
        let fov = camera.fov;
        if w == 0 || h == 0 || !(fov > 0.0 && fov < 180.0) {
            return None;
        }
        let w = f64::from(w);
        Some(CameraModel {
            centre: camera.position,
            focal: w / 2.0 / (fov.to_radians() / 2.0).tan(),
            size: [w, f64::from(h)],
        })
    }

    /// The pixel a world point projects to (continuous coordinates). A point
    /// at or above the camera has no image; its coordinates are not finite.
    pub fn project(&self, p: [f64; 3]) -> [f64; 2] {
        let d = self.centre[2] - p[2];
        [
            self.size[0] / 2.0 + self.focal * (p[0] - self.centre[0]) / d,
            self.size[1] / 2.0 - self.focal * (p[1] - self.centre[1]) / d,
        ]
    }

    /// The point `(x, y)` of the plane at height `z` seen at a pixel.
    pub fn unproject(&self, pixel: [f64; 2], z: f64) -> [f64; 2] {
        let d = self.centre[2] - z;
        [
            self.centre[0] + (pixel[0] - self.size[0] / 2.0) * d / self.focal,
            self.centre[1] - (pixel[1] - self.size[1] / 2.0) * d / self.focal,
        ]
    }

    /// The direction of the ray through a pixel (not normalised: its z is −1).
    pub fn ray_dir(&self, pixel: [f64; 2]) -> [f64; 3] {
        [
            (pixel[0] - self.size[0] / 2.0) / self.focal,
            -(pixel[1] - self.size[1] / 2.0) / self.focal,
            -1.0,
        ]
    }

    /// How many pixels one metre spans on the plane at height `z`.
    pub fn pixels_per_metre(&self, z: f64) -> f64 {
        self.focal / (self.centre[2] - z)
    }
}

/// The pixel a world point projects to; see [`CameraModel::project`]. A
/// camera without a model (empty resolution, bad field of view) gives NaN.
pub fn project(camera: &Camera, p: [f64; 3]) -> [f64; 2] {
    CameraModel::new(camera).map_or([f64::NAN; 2], |m| m.project(p))
}

/// The point of the plane at height `z_plane` seen at a pixel; see
/// [`CameraModel::unproject`]. A camera without a model gives NaN.
pub fn unproject(camera: &Camera, pixel: [f64; 2], z_plane: f64) -> [f64; 2] {
    CameraModel::new(camera).map_or([f64::NAN; 2], |m| m.unproject(pixel, z_plane))
}

/// Something the camera sees: a shape where it stands, and its shade.
#[derive(Clone)]
pub struct Renderable {
    /// The shape.
    pub shape: SharedShape,
    /// Where it stands.
    pub pose: Pose,
    /// Its albedo (0 black .. 1 white).
    pub shade: f32,
}

/// A small seeded generator: splitmix64 seeds xoshiro256**, Box–Muller makes
/// normal deviates. Deterministic on every platform.
#[derive(Debug, Clone)]
pub struct Rng {
    s: [u64; 4],
    spare: Option<f64>,
}

impl Rng {
    /// A generator seeded from one number.
    pub fn new(seed: u64) -> Rng {
        let mut x = seed;
        let mut next = || {
            x = x.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = x;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            z ^ (z >> 31)
        };
        Rng {
            s: [next(), next(), next(), next()],
            spare: None,
        }
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let s = &mut self.s;
        let out = s[1].wrapping_mul(5).rotate_left(7).wrapping_mul(9);
        let t = s[1] << 17;
        s[2] ^= s[0];
        s[3] ^= s[1];
        s[1] ^= s[2];
        s[0] ^= s[3];
        s[2] ^= t;
        s[3] = s[3].rotate_left(45);
        out
    }

    /// A uniform deviate in (0, 1].
    pub fn uniform(&mut self) -> f64 {
        ((self.next_u64() >> 11) as f64 + 1.0) / (1u64 << 53) as f64
    }

    /// A standard normal deviate.
    pub fn normal(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let (u, v) = (self.uniform(), self.uniform());
        let r = (-2.0 * u.ln()).sqrt();
        let (s, c) = (std::f64::consts::TAU * v).sin_cos();
        self.spare = Some(r * s);
        r * c
    }
}

/// Renders what the camera sees of `items` over `background`, then adds the
/// camera's noise drawn from `seed`. A camera without a model (empty
/// resolution, bad field of view) gives an image of its resolution filled
/// with the background.
pub fn render(camera: &Camera, items: &[Renderable], background: f32, seed: u64) -> GrayImage {
    let [w, h] = camera.resolution;
    let mut shade = vec![background; w as usize * h as usize];
    if let Some(model) = CameraModel::new(camera) {
        cast(&model, items, &mut shade, [w as usize, h as usize]);
    }
    let mut rng = Rng::new(seed);
    let noise = camera.noise.filter(|n| n.std_dev > 0.0 || n.mean != 0.0);
    let pixels = shade
        .iter()
        .map(|&s| {
            let v = match noise {
                Some(n) => f64::from(s) + n.mean + n.std_dev * rng.normal(),
                None => f64::from(s),
            };
            (v.clamp(0.0, 1.0) * 255.0).round() as u8
        })
        .collect::<Vec<u8>>();
    GrayImage::from_raw(w, h, pixels).unwrap_or_else(|| GrayImage::new(w, h))
}

/// Casts the rays of every pixel an item may cover (its box's projection),
/// keeping the nearest hit's shade.
fn cast(model: &CameraModel, items: &[Renderable], shade: &mut [f32], [w, h]: [usize; 2]) {
    let mut depth = vec![f32::INFINITY; w * h];
    let origin = Vec3::new(
        model.centre[0] as f32,
        model.centre[1] as f32,
        model.centre[2] as f32,
    );
    for item in items {
        let aabb = item.shape.compute_aabb(&item.pose);
        let (lo, hi) = (aabb.mins, aabb.maxs);
        let (mut c0, mut r0, mut c1, mut r1) = (0usize, 0usize, w, h);
        if f64::from(hi.z) < model.centre[2] - 1e-6 {
            let (mut umin, mut vmin) = (f64::INFINITY, f64::INFINITY);
            let (mut umax, mut vmax) = (f64::NEG_INFINITY, f64::NEG_INFINITY);
            for x in [lo.x, hi.x] {
                for y in [lo.y, hi.y] {
                    for z in [lo.z, hi.z] {
                        let [u, v] = model.project([f64::from(x), f64::from(y), f64::from(z)]);
                        umin = umin.min(u);
                        umax = umax.max(u);
                        vmin = vmin.min(v);
                        vmax = vmax.max(v);
                    }
                }
            }
            let clip = |a: f64, n: usize| a.clamp(0.0, n as f64) as usize;
            c0 = clip((umin - 1.0).floor(), w);
            c1 = clip((umax + 1.0).ceil(), w);
            r0 = clip((vmin - 1.0).floor(), h);
            r1 = clip((vmax + 1.0).ceil(), h);
        }
        for r in r0..r1 {
            for c in c0..c1 {
                let d = model.ray_dir([c as f64 + 0.5, r as f64 + 0.5]);
                let ray = Ray::new(origin, Vec3::new(d[0] as f32, d[1] as f32, -1.0));
                let i = r * w + c;
                if let Some(t) = item.shape.cast_ray(&item.pose, &ray, depth[i], true)
                    && t < depth[i]
                {
                    depth[i] = t;
                    shade[i] = item.shade;
                }
            }
        }
    }
}

/// A cuboid of these half sizes centred at `centre`, turned `yaw` radians
/// about the vertical.
pub fn cuboid(centre: [f64; 3], half: [f64; 3], yaw: f64, shade: f32) -> Renderable {
    Renderable {
        shape: SharedShape::cuboid(half[0] as f32, half[1] as f32, half[2] as f32),
        pose: Pose::new(
            Vec3::new(centre[0] as f32, centre[1] as f32, centre[2] as f32),
            Vec3::new(0.0, 0.0, yaw as f32),
        ),
        shade,
    }
}

/// The renderables of a scene's solids ([`Domain::solids`]), each with the
/// object it belongs to (a tool's part names its part object) and the shade
/// of its kind ([`shades`]).
pub fn renderables_from_solids(
    domain: &Domain,
    scene: &faber_ir::ir::Scene,
) -> Vec<(Symbol, Renderable)> {
    let roles = roles(domain, scene);
    let mut part_counter: Vec<usize> = vec![0; scene.placements.len()];
    let mut out = vec![];
    for s in domain.solids(scene) {
        let Some(p) = scene.placements.get(s.placement) else {
            continue;
        };
        let role = roles.get(s.placement).copied().unwrap_or(Role::Other);
        let mut object = p.object;
        if role == Role::Tool {
            let k = part_counter[s.placement];
            part_counter[s.placement] += 1;
            if let Some(part) = domain
                .tools
                .iter()
                .find(|t| t.name == p.object)
                .and_then(|t| t.parts.get(k))
            {
                object = part.object;
            }
        }
        let yaw = (-s.axis[0]).atan2(s.axis[1]);
        out.push((object, cuboid(s.centre, s.half, yaw, shades::of(role))));
    }
    out
}

/// The colours [`draw_extents`] cycles through.
pub const PALETTE: [[u8; 3]; 8] = [
    [230, 25, 75],
    [60, 180, 75],
    [255, 225, 25],
    [0, 130, 200],
    [245, 130, 48],
    [145, 30, 180],
    [70, 240, 240],
    [240, 50, 230],
];

/// The view in colour with each extent's rectangle drawn on it, projected
/// from the plane at the height given with it (the object's top).
pub fn draw_extents(
    image: &GrayImage,
    camera: &Camera,
    extents: &[(String, Extent, f64)],
) -> RgbImage {
    let mut out = RgbImage::from_fn(image.width(), image.height(), |x, y| {
        let Luma([v]) = *image.get_pixel(x, y);
        Rgb([v, v, v])
    });
    let Some(model) = CameraModel::new(camera) else {
        return out;
    };
    for (k, (_, e, z)) in extents.iter().enumerate() {
        let colour = Rgb(PALETTE[k % PALETTE.len()]);
        let a = model.project([e.xmin, e.ymax, *z]);
        let b = model.project([e.xmax, e.ymin, *z]);
        let (x0, y0, x1, y1) = (
            a[0].min(b[0]),
            a[1].min(b[1]),
            a[0].max(b[0]),
            a[1].max(b[1]),
        );
        let corners = [(x0, y0), (x1, y0), (x1, y1), (x0, y1)];
        for i in 0..4 {
            let (p, q) = (corners[i], corners[(i + 1) % 4]);
            line(&mut out, p, q, colour);
        }
    }
    out
}

/// Draws a straight line of one-pixel dots (clipped to the image).
fn line(img: &mut RgbImage, p: (f64, f64), q: (f64, f64), colour: Rgb<u8>) {
    if !(p.0.is_finite() && p.1.is_finite() && q.0.is_finite() && q.1.is_finite()) {
        return;
    }
    let n = ((q.0 - p.0).abs().max((q.1 - p.1).abs()).ceil() as usize).clamp(1, 1 << 14);
    for i in 0..=n {
        let t = i as f64 / n as f64;
        let (x, y) = (p.0 + t * (q.0 - p.0), p.1 + t * (q.1 - p.1));
        if x >= 0.0 && y >= 0.0 && x < f64::from(img.width()) && y < f64::from(img.height()) {
            img.put_pixel(x as u32, y as u32, colour);
        }
    }
}
