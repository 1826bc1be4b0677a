//! A whole reference frame: ray-cast the scene's objects (boxes, planes, spheres) and light
//! cubes from the camera, shade in f64.
//!
//! Each pixel is n×n rays through the sub-pixel centres ((i + 0.5)/n), the GPU's pixel centre
//! for n = 1. Each ray filters textures over its own share of the pixel (1/n of it across),
//! so as n grows the frame converges to the exact box-filtered picture; at n = 1 the
//! footprint is the pixel, as for the GPU's fragment. A ray's parameter t is the view-space depth (the ray direction has unit length
//! along the camera's front), so the near and far planes clip exactly as the rasteriser's
//! depth range does. Containers are not culled: where the eye is inside one (or closer than
//! the near plane to its front face), its far side is what the ray sees, as on the GPU. Light
//! cubes are culled like the GPU's: a ray only meets one through a front face, so from inside
//! a light's cube the scene shows. Rows are
//! shaded in parallel (rayon).

use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};

use glam::{DVec2, DVec3, DVec4};

use rayon::prelude::*;

use super::Materials;
use super::shading::{Fragment, shade};
use super::tonemap;
use crate::lights::{Lights, SpecularParams, specular_params};
use crate::raycast::{BoxKind, Hit, SceneBox, scene_boxes};
use crate::scene::{Output, Scene};

/// What a reference frame needs besides the scene.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct FrameOptions {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Rays per pixel along each axis (n×n in all), >= 1.
    pub samples: u32,
}

/// The hit id of the background; a container face is 1 + 6·index + face, light cubes follow.
pub const BACKGROUND_ID: u32 = 0;

/// A rendered reference frame.
#[derive(Clone, Debug)]
pub struct ReferenceFrame {
    /// Width in pixels.
    pub width: u32,
    /// Height in pixels.
    pub height: u32,
    /// Mean shaded colour per pixel, each sample guarded and clamped to [0, MAX_OUTPUT]:
    /// what a float target receives.
    pub radiance: Vec<DVec3>,
    /// Mean of each sample's colour clamped to [0, 1], in linear light: what an 8-bit target
    /// receives before encoding.
    pub display: Vec<DVec3>,
    /// The hit id of the ray through the pixel centre.
    pub ids: Vec<u32>,
    /// True where the pixel is on or next to a silhouette or face boundary: its sub-samples,
    /// or the centres of its 8 neighbours, see another face.
    pub edge: Vec<bool>,
    /// How pixels become stored values: at Clamp and 0 EV `display` encoded, otherwise the
    /// output pass ([`tonemap::output`]) on `radiance`.
    pub output: Output,
}

impl ReferenceFrame {
    /// Pixel `i` as the target stores it, in [0, 1] unquantised (a byte is this × 255).
    #[must_use]
    pub fn stored(&self, i: usize) -> DVec3 {
        stored(&self.output, self.radiance[i], self.display[i])
    }

    /// The frame as 8-bit RGBA, rounded to nearest.
    #[must_use]
    pub fn to_rgba8(&self) -> image::RgbaImage {
        image::RgbaImage::from_fn(self.width, self.height, |x, y| {
            let c = self.stored((y * self.width + x) as usize) * 255.0;
            let b = |v: f64| v.round() as u8;
            image::Rgba([b(c.x), b(c.y), b(c.z), 255])
        })
    }

    /// The frame as 16-bit RGBA, rounded to nearest (the transformed picture, finer).
    #[must_use]
    pub fn to_rgba16(&self) -> image::ImageBuffer<image::Rgba<u16>, Vec<u16>> {
        image::ImageBuffer::from_fn(self.width, self.height, |x, y| {
            let c = self.stored((y * self.width + x) as usize) * 65535.0;
            let b = |v: f64| v.round() as u16;
            image::Rgba([b(c.x), b(c.y), b(c.z), u16::MAX])
        })
    }
}

/// A pixel as the target stores it, from its mean radiance and its mean clamped colour.
fn stored(output: &Output, radiance: DVec3, display: DVec3) -> DVec3 {
    if output.is_linear() {
        tonemap::output(radiance, output)
    } else {
        tonemap::encode(display.clamp(DVec3::ZERO, DVec3::ONE), output.encoding)
    }
}

/// The ray generator of a camera for a frame size.
struct Rays {
    eye: DVec3,
    front: DVec3,
    right: DVec3,
    up: DVec3,
    tan_half_y: f64,
    aspect: f64,
    width: f64,
    height: f64,
}

impl Rays {
    fn new(scene: &Scene, width: u32, height: u32) -> Self {
        let b = scene.camera.basis_f64();
        Self {
            eye: b.eye,
            front: b.front,
            right: b.right,
            up: b.up,
            tan_half_y: (f64::from(scene.camera.fov_deg).to_radians() / 2.0).tan(),
            aspect: f64::from(width) / f64::from(height),
            width: f64::from(width),
            height: f64::from(height),
        }
    }

    /// The direction through framebuffer position (x, y) (pixels, y down); unit along front.
    fn dir(&self, x: f64, y: f64) -> DVec3 {
        let ndc_x = 2.0 * x / self.width - 1.0;
        let ndc_y = 1.0 - 2.0 * y / self.height;
        self.front
            + self.right * (ndc_x * self.tan_half_y * self.aspect)
            + self.up * (ndc_y * self.tan_half_y)
    }
}

/// A box as every primary ray of a frame sees it: the eye in the box's model space (the same
/// for every ray) and a sphere around the box in world space.
struct Seen {
    eye: DVec3,
    centre: DVec3,
    radius2: f64,
}

impl Seen {
    fn of(b: &SceneBox, eye: DVec3) -> Self {
        let world_from_model = b.model_from_world.inverse();
        let centre = world_from_model.transform_point3(DVec3::ZERO);
        let radius2 = (0..8)
            .map(|k| {
                let corner = DVec3::new(
                    if k & 1 == 0 { -0.5 } else { 0.5 },
                    if k & 2 == 0 { -0.5 } else { 0.5 },
                    if k & 4 == 0 { -0.5 } else { 0.5 },
                );
                world_from_model
                    .transform_point3(corner)
                    .distance_squared(centre)
            })
            .fold(0.0, f64::max);
        Self {
            eye: b.model_from_world.transform_point3(eye),
            centre,
            // A margin well above rounding: a box is only ever skipped where no ray could
            // meet it.
            radius2: radius2 * (1.0 + 1e-6) + 1e-12,
        }
    }

    /// Whether the ray from `eye` along `d` may meet the box at a parameter below `before`:
    /// false only where it passes the sphere, or enters it after `before`.
    fn may_hit(&self, eye: DVec3, d: DVec3, before: f64) -> bool {
        let oc = self.centre - eye;
        let dd = d.length_squared();
        let along = oc.dot(d) / dd;
        let miss2 = oc.length_squared() - along * along * dd;
        if miss2 > self.radius2 {
            return false;
        }
        let enter = along - ((self.radius2 - miss2) / dd).sqrt();
        enter <= before * (1.0 + 1e-9) + 1e-9
    }
}

/// Everything shared by all rays of a frame.
struct Tracer<'a> {
    scene: &'a Scene,
    boxes: Vec<SceneBox>,
    /// Each of `boxes` as the frame's rays see it.
    seen: Vec<Seen>,
    lights: Lights,
    /// Per material, its specular parameters.
    params: Vec<SpecularParams>,
    materials: &'a Materials,
    /// Each object's material (the objects are `boxes`' first entries).
    object_materials: Vec<usize>,
    rays: Rays,
    near: f64,
    far: f64,
}

impl Tracer<'_> {
    fn trace(&self, d: DVec3) -> Option<Hit> {
        let mut best: Option<Hit> = None;
        for (box_index, (b, seen)) in self.boxes.iter().zip(&self.seen).enumerate() {
            if !seen.may_hit(self.rays.eye, d, best.map_or(self.far, |h| h.t)) {
                continue;
            }
            let o = seen.eye;
            let dm = b.model_from_world.transform_vector3(d);
            let culled = matches!(b.kind, BoxKind::LightCube(_));
            if let Some((t, face)) = crate::shapes::intersect(&b.shape, o, dm, self.near, culled)
                && t <= self.far
                && best.is_none_or(|h| t < h.t)
            {
                best = Some(Hit { t, box_index, face });
            }
        }
        best
    }

    /// Whether `hit` is on a model (its face is a triangle).
    fn on_model(&self, hit: &Hit) -> bool {
        matches!(
            self.boxes[hit.box_index].shape,
            crate::scene::Shape::Model { .. }
        )
    }

    /// The depth of a model's hit (0 for anything else: only a model can hide part of
    /// itself behind itself, the other shapes are convex or flat).
    fn model_depth(&self, hit: Option<Hit>) -> f64 {
        hit.filter(|h| self.on_model(h)).map_or(0.0, |h| h.t)
    }

    /// What a pixel sees, for telling edges from interiors: a face of a box, or a whole
    /// other shape (a model's triangles are one surface).
    fn id(&self, hit: Option<Hit>) -> u32 {
        hit.map_or(BACKGROUND_ID, |h| {
            let face = if self.on_model(&h) { 0 } else { h.face };
            1 + (h.box_index * 6 + face) as u32
        })
    }

    /// The uv where the ray `d` meets the plane tangent to `hit`'s surface at the hit point
    /// `p_model` (for footprints).
    fn uv_on_face(&self, hit: &Hit, p_model: DVec3, d: DVec3) -> Option<DVec2> {
        let b = &self.boxes[hit.box_index];
        let o = b.model_from_world.transform_point3(self.rays.eye);
        let dm = b.model_from_world.transform_vector3(d);
        crate::shapes::uv_on_tangent_plane(&b.shape, hit.face, p_model, o, dm)
    }

    /// The colour seen along the ray through (x, y), whose footprint (for texture filtering)
    /// is a square `side` pixels wide around it: the sub-pixel's share of the pixel.
    fn sample(&self, x: f64, y: f64, side: f64) -> (DVec3, u32) {
        let d = self.rays.dir(x, y);
        let hit = self.trace(d);
        let id = self.id(hit);
        let Some(hit) = hit else {
            return (DVec3::from(self.scene.background.map(f64::from)), id);
        };
        let b = &self.boxes[hit.box_index];
        if let BoxKind::LightCube(color) = b.kind {
            return (color, id);
        }
        let o = b.model_from_world.transform_point3(self.rays.eye);
        let dm = b.model_from_world.transform_vector3(d);
        let p_model = o + dm * hit.t;
        let (model_normal, uv) = crate::shapes::surface(&b.shape, hit.face, p_model);
        let footprint = |dx: f64, dy: f64| {
            let a = self.uv_on_face(&hit, p_model, self.rays.dir(x - dx, y - dy));
            let b = self.uv_on_face(&hit, p_model, self.rays.dir(x + dx, y + dy));
            match (a, b) {
                (Some(a), Some(b)) => b - a,
                _ => DVec2::splat(1.0e6),
            }
        };
        let half = side / 2.0;
        let (duv_dx, duv_dy) = (footprint(half, 0.0), footprint(0.0, half));
        let n4 = b.normal_from_model * DVec4::from((model_normal, 0.0));
        let m = self
            .object_materials
            .get(hit.box_index)
            .copied()
            .unwrap_or(0);
        let material = self.materials.get(m);
        let normal = match &material.normal {
            None => n4.truncate(),
            Some((map, strength, y_sign)) => {
                let t = crate::shapes::tangent(&b.shape, hit.face, p_model);
                let t_world = b.world_from_model.transform_vector3(t.truncate());
                let mirror = crate::render::shaders::gpu_types::mirror_sign(&b.world_from_model);
                crate::reference::shading::perturbed_normal(
                    crate::guards::safe_normalize(n4.truncate(), DVec3::Z),
                    DVec4::from((t_world, t.w * f64::from(mirror))),
                    &crate::reference::shading::NormalTexel {
                        texel: map.sample(uv, duv_dx, duv_dy),
                        strength: *strength,
                        y_sign: *y_sign,
                    },
                )
            }
        };
        let fragment = Fragment {
            normal,
            position: self.rays.eye + d * hit.t,
            view_pos: self.rays.eye,
            diffuse_texel: material.diffuse.sample(uv, duv_dx, duv_dy),
            specular_texel: material.specular.sample(uv, duv_dx, duv_dy),
            emission: material
                .emission
                .as_ref()
                .map_or(DVec3::ZERO, |e| e.sample(uv, duv_dx, duv_dy)),
        };
        (
            shade(
                &self.lights,
                &fragment,
                &self.params[m.min(self.params.len() - 1)],
                self.scene.render.debug_view,
            ),
            id,
        )
    }
}

/// Renders the reference frame of `scene` with its loaded `materials`; `progress` is called
/// once per finished row (from any thread).
#[must_use]
pub fn render_frame(
    scene: &Scene,
    materials: &Materials,
    options: FrameOptions,
    progress: &(dyn Fn(usize) + Sync),
) -> ReferenceFrame {
    let never = AtomicBool::new(false);
    let frame = render_frame_until(scene, materials, options, progress, &never);
    frame.unwrap_or_else(|| unreachable!("nothing stops a frame whose flag is never set"))
}

/// Adaptive sampling: a pixel whose estimate has not settled is shaded again with more rays.
///
/// Each pixel is first shaded with the frame's n×n rays, and with (n/2)×(n/2) (n = 1: the
/// centre ray alone). Where the two means, encoded to 8 bits as the output will be, differ
/// by at most `threshold` steps in every channel, and the pixel is not on or next to a
/// silhouette or face boundary (the frame's edge mask: its rays, or its 8 neighbours'
/// centres, see another face), the n×n mean is kept. Elsewhere (edges, texture detail the
/// first rays do not resolve, the rim of a highlight or a cone) the pixel is shaded again
/// with `samples`×`samples` rays. A test checks the result against the full frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Refine {
    /// Rays per pixel along each axis where the estimate has not settled.
    pub samples: u32,
    /// The largest difference, in 8-bit steps, between the n×n and (n/2)×(n/2) means kept.
    pub threshold: f64,
}

/// [`render_frame`], stopped early (None) once `stop` is set: each row checks it first, so
/// a cancelled frame ends within a row's time.
pub fn render_frame_until(
    scene: &Scene,
    materials: &Materials,
    options: FrameOptions,
    progress: &(dyn Fn(usize) + Sync),
    stop: &AtomicBool,
) -> Option<ReferenceFrame> {
    render_frame_refined_until(scene, materials, options, None, progress, stop).map(|r| r.frame)
}

/// An adaptively sampled frame and what its refinement did.
#[derive(Clone, Debug)]
pub struct RefinedFrame {
    /// The frame.
    pub frame: ReferenceFrame,
    /// The first pass's `display` (n×n rays everywhere): its difference to the frame's is
    /// what the refinement changed.
    pub first_pass: Vec<DVec3>,
    /// How many pixels were shaded again with more rays.
    pub refined: usize,
}

/// One pixel's shaded rays.
#[derive(Clone, Copy)]
struct PixelRays {
    radiance: DVec3,
    display: DVec3,
    /// Whether a ray saw another face than the pixel centre's.
    mixed: bool,
}

impl Tracer<'_> {
    /// Shades pixel (`px`, `py`) with n×n rays through its sub-pixel centres.
    fn pixel(&self, px: u32, py: u32, n: u32, center_id: u32) -> PixelRays {
        let (pxf, pyf) = (f64::from(px), f64::from(py));
        let mut radiance = DVec3::ZERO;
        let mut display = DVec3::ZERO;
        let mut mixed = false;
        for sy in 0..n {
            for sx in 0..n {
                let x = pxf + (f64::from(sx) + 0.5) / f64::from(n);
                let y = pyf + (f64::from(sy) + 0.5) / f64::from(n);
                let (c, id) = self.sample(x, y, 1.0 / f64::from(n));
                radiance += c;
                display += c.clamp(DVec3::ZERO, DVec3::ONE);
                mixed |= id != center_id;
            }
        }
        let count = f64::from(n * n);
        PixelRays {
            radiance: radiance / count,
            display: display / count,
            mixed,
        }
    }

    /// The largest channel difference between two pixels as stored, in 8-bit steps.
    fn steps_apart(&self, a: &PixelRays, b: &PixelRays) -> f64 {
        let out = &self.scene.render.output;
        let a = stored(out, a.radiance, a.display);
        let b = stored(out, b.radiance, b.display);
        ((a - b) * 255.0).abs().max_element()
    }
}

/// Which pixels lie on an edge: their rays saw more than one thing (`mixed`), or a
/// neighbour's centre sees another face (`ids`), or the same model at another depth (a part
/// of it hiding another).
fn edges(ids: &[u32], depths: &[f64], mixed: &[bool], w: usize, h: usize) -> Vec<bool> {
    (0..w * h)
        .map(|i| {
            let (x, y) = (i % w, i / w);
            let neighbours_differ = (y.saturating_sub(1)..=(y + 1).min(h - 1)).any(|ny| {
                (x.saturating_sub(1)..=(x + 1).min(w - 1)).any(|nx| {
                    let j = ny * w + nx;
                    ids[j] != ids[i] || (depths[j] - depths[i]).abs() > 0.05 * depths[i]
                })
            });
            mixed[i] || neighbours_differ
        })
        .collect()
}

/// [`render_frame_until`] with adaptive sampling ([`Refine`]; None: n×n rays everywhere).
/// `progress` counts the rows of the first pass, then those of the refinement.
pub fn render_frame_refined_until(
    scene: &Scene,
    materials: &Materials,
    options: FrameOptions,
    refine: Option<Refine>,
    progress: &(dyn Fn(usize) + Sync),
    stop: &AtomicBool,
) -> Option<RefinedFrame> {
    let FrameOptions {
        width,
        height,
        samples,
    } = options;
    let scene = &scene.sanitized();
    let n = samples.max(1);
    let refine = refine.filter(|r| r.samples > n);
    let boxes = scene_boxes(scene);
    let rays = Rays::new(scene, width, height);
    let tracer = Tracer {
        scene,
        seen: boxes.iter().map(|b| Seen::of(b, rays.eye)).collect(),
        boxes,
        lights: Lights::prepare(scene),
        params: materials
            .list
            .iter()
            .map(|m| specular_params(scene, m.shininess))
            .collect(),
        materials,
        object_materials: scene.object_materials(),
        rays,
        near: f64::from(scene.camera.near),
        far: f64::from(scene.camera.far),
    };
    let done = AtomicUsize::new(0);
    // First pass: every pixel at n×n; with refinement, whether it settled.
    let rows: Vec<Vec<(PixelRays, u32, bool, f64)>> = (0..height)
        .into_par_iter()
        .map(|py| {
            if stop.load(Ordering::Relaxed) {
                return Vec::new();
            }
            let row = (0..width)
                .map(|px| {
                    let (pxf, pyf) = (f64::from(px), f64::from(py));
                    let centre = tracer.trace(tracer.rays.dir(pxf + 0.5, pyf + 0.5));
                    let center_id = tracer.id(centre);
                    let p = tracer.pixel(px, py, n, center_id);
                    let settled = refine.is_some_and(|r| {
                        let coarser = tracer.pixel(px, py, (n / 2).max(1), center_id);
                        tracer.steps_apart(&p, &coarser) <= r.threshold
                    });
                    (p, center_id, settled, tracer.model_depth(centre))
                })
                .collect();
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
            row
        })
        .collect();
    if stop.load(Ordering::Relaxed) {
        return None;
    }
    let mut pixels: Vec<(PixelRays, u32, bool, f64)> = rows.into_iter().flatten().collect();
    let (w, h) = (width as usize, height as usize);
    let ids: Vec<u32> = pixels.iter().map(|p| p.1).collect();
    let depths: Vec<f64> = pixels.iter().map(|p| p.3).collect();
    let mixed: Vec<bool> = pixels.iter().map(|p| p.0.mixed).collect();
    let edge = edges(&ids, &depths, &mixed, w, h);
    let first_pass = pixels.iter().map(|p| p.0.display).collect();
    let redo: Vec<bool> = (0..w * h)
        .map(|i| refine.is_some() && (edge[i] || !pixels[i].2))
        .collect();
    let refined = redo.iter().filter(|&&r| r).count();
    // Second pass: the pixels that did not settle, or lie on an edge, with more rays.
    if let Some(r) = refine {
        pixels.par_chunks_mut(w).enumerate().for_each(|(py, row)| {
            if stop.load(Ordering::Relaxed) {
                return;
            }
            for (px, p) in row.iter_mut().enumerate() {
                if redo[py * w + px] {
                    p.0 = tracer.pixel(px as u32, py as u32, r.samples, p.1);
                }
            }
            progress(done.fetch_add(1, Ordering::Relaxed) + 1);
        });
        if stop.load(Ordering::Relaxed) {
            return None;
        }
    }
    let frame = ReferenceFrame {
        width,
        height,
        radiance: pixels.iter().map(|p| p.0.radiance).collect(),
        display: pixels.iter().map(|p| p.0.display).collect(),
        ids,
        edge,
        output: scene.render.output,
    };
    Some(RefinedFrame {
        frame,
        first_pass,
        refined,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn slab_test_enters_through_the_facing_side() {
        for culled in [false, true] {
            let (t, face) =
                crate::raycast::intersect_box(DVec3::new(0.0, 0.0, 3.0), DVec3::NEG_Z, 0.1, culled)
                    .expect("hit");
            assert!((t - 2.5).abs() < 1e-12);
            assert_eq!(face, 5); // +Z
            assert!(
                crate::raycast::intersect_box(DVec3::new(2.0, 0.0, 3.0), DVec3::NEG_Z, 0.1, culled)
                    .is_none()
            );
        }
    }

    #[test]
    fn from_inside_the_far_side_is_seen() {
        let (t, face) =
            crate::raycast::intersect_box(DVec3::ZERO, DVec3::X, 0.1, false).expect("hit");
        assert!((t - 0.5).abs() < 1e-12);
        assert_eq!(face, 1); // +X, seen from inside
        // A culled box (a light cube) is not seen from inside.
        assert!(crate::raycast::intersect_box(DVec3::ZERO, DVec3::X, 0.1, true).is_none());
    }
}
