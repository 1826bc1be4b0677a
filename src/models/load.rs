//! Reading a model file into one mesh: every mesh of the file (an OBJ's objects and groups, a
//! glTF scene's nodes with their transforms) in one indexed triangle list, checked against
//! the limits, repaired where it can be (degenerate triangles dropped, missing or broken
//! normals computed, broken texture coordinates zeroed) and refused where it cannot, with the
//! file and what was wrong named. The mesh is then fitted to the unit cube every shape fills:
//! its largest side 1, centred in x and z, standing on the cube's floor (y = −0.5), so the
//! object's scale is its size in world units and it stands where it is placed.

use std::path::{Path, PathBuf};
use std::sync::OnceLock;

use glam::{DVec3, Mat4, Vec3};
use gltf::accessor::{DataType as T, Dimensions as D};

/// The largest model file read, in bytes.
pub const MAX_MODEL_BYTES: u64 = 1 << 30;
/// The most vertices a model may have.
pub const MAX_VERTICES: usize = 1 << 23;
/// The most triangles a model may have.
pub const MAX_TRIANGLES: usize = 1 << 23;

/// Why a model file could not be loaded. Every message names the file.
#[derive(Debug, thiserror::Error)]
pub enum ModelError {
    /// The file could not be read.
    #[error("{}: cannot read the model: {source}", path.display())]
    Read {
        /// The model file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// The file is not a model this build reads, or what it holds cannot be drawn.
    #[error("{}: {message}", path.display())]
    Invalid {
        /// The model file.
        path: PathBuf,
        /// What was wrong.
        message: String,
    },
}

/// The texture files a model's own material names (an OBJ's `map_Kd`, `map_Ks`, `map_Bump`;
/// a glTF's base colour and normal textures), absolute.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ModelMaps {
    /// The diffuse (base colour) image.
    pub diffuse: Option<PathBuf>,
    /// The specular image.
    pub specular: Option<PathBuf>,
    /// The tangent-space normal map.
    pub normal: Option<PathBuf>,
    /// The diffuse colour where no image gives it (an OBJ's `Kd`, a glTF's base colour
    /// factor), linear RGB.
    pub diffuse_colour: Option<[f32; 3]>,
    /// The specular colour where no image gives it (an OBJ's `Ks`), linear RGB.
    pub specular_colour: Option<[f32; 3]>,
}

impl ModelMaps {
    /// Whether the file's materials name anything: an image or a colour.
    #[must_use]
    pub fn any(&self) -> bool {
        *self != Self::default()
    }
}

/// `c` where it is a colour (finite, not negative).
fn colour(c: [f32; 3]) -> Option<[f32; 3]> {
    c.iter().all(|x| x.is_finite() && *x >= 0.0).then_some(c)
}

/// A model's mesh, fitted to the unit cube: indexed triangles, counter-clockwise seen from
/// the side their normals face.
#[derive(Debug)]
pub struct ModelMesh {
    /// Model-space positions.
    pub positions: Vec<[f32; 3]>,
    /// Unit normals, one per position.
    pub normals: Vec<[f32; 3]>,
    /// Texture coordinates, one per position (v down the image, as every map here).
    pub uvs: Vec<[f32; 2]>,
    /// Three per triangle.
    pub indices: Vec<u32>,
    /// The largest extent of the file's own mesh, in its units (what scale 1 stands for).
    pub size: f32,
    /// Its half extents in the unit cube (the largest is 0.5).
    pub half_extents: [f32; 3],
    /// The images its own material names.
    pub maps: ModelMaps,
    /// What was repaired, in words (shown with the object).
    pub repairs: Vec<String>,
    /// Whether it is closed and wound outwards (every edge shared by two triangles that run
    /// it in opposite directions, enclosing a positive volume): then only its front faces can
    /// be seen from outside, and it is drawn culled as a box is.
    pub closed: bool,
    pub(super) tangents: OnceLock<Vec<[f32; 4]>>,
    pub(super) bvh: OnceLock<super::Bvh>,
}

impl ModelMesh {
    /// How many triangles.
    #[must_use]
    pub fn triangles(&self) -> usize {
        self.indices.len() / 3
    }

    /// The three vertex indices of triangle `t`.
    #[must_use]
    pub fn triangle(&self, t: usize) -> [usize; 3] {
        let i = &self.indices[3 * t..3 * t + 3];
        [i[0] as usize, i[1] as usize, i[2] as usize]
    }
}

/// What one file holds before it is checked and fitted.
#[derive(Default)]
struct Raw {
    positions: Vec<[f32; 3]>,
    /// Per position; all zero where the file gives none.
    normals: Vec<[f32; 3]>,
    uvs: Vec<[f32; 2]>,
    indices: Vec<u32>,
    maps: ModelMaps,
    notes: Vec<String>,
}

impl Raw {
    /// Appends one mesh's vertices (moved by `m`) and its indices (into its own vertices).
    fn append(
        &mut self,
        positions: &[[f32; 3]],
        normals: Option<&[[f32; 3]]>,
        uvs: Option<&[[f32; 2]]>,
        indices: &[u32],
        m: Mat4,
    ) -> Result<(), String> {
        let first = self.positions.len();
        if first + positions.len() > MAX_VERTICES {
            return Err(format!(
                "it has more than {MAX_VERTICES} vertices, the most a model may have"
            ));
        }
        if (self.indices.len() + indices.len()) / 3 > MAX_TRIANGLES {
            return Err(format!(
                "it has more than {MAX_TRIANGLES} triangles, the most a model may have"
            ));
        }
        if let Some(&bad) = indices.iter().find(|&&i| i as usize >= positions.len()) {
            return Err(format!(
                "a triangle names vertex {bad}, but its mesh has {} vertices",
                positions.len()
            ));
        }
        let normal_m = glam::Mat3::from_mat4(m).inverse().transpose();
        self.positions.extend(
            positions
                .iter()
                .map(|&p| m.transform_point3(Vec3::from(p)).to_array()),
        );
        match normals.filter(|n| n.len() == positions.len()) {
            Some(n) => self
                .normals
                .extend(n.iter().map(|&n| (normal_m * Vec3::from(n)).to_array())),
            None => self
                .normals
                .extend(std::iter::repeat_n([0.0; 3], positions.len())),
        }
        match uvs.filter(|t| t.len() == positions.len()) {
            Some(t) => self.uvs.extend_from_slice(t),
            None => self
                .uvs
                .extend(std::iter::repeat_n([0.0; 2], positions.len())),
        }
        let flipped = m.determinant() < 0.0;
        for tri in indices.chunks_exact(3) {
            let [a, b, c] = [tri[0], tri[1], tri[2]].map(|i| i + first as u32);
            // A mirroring transform turns the winding: turn it back.
            self.indices
                .extend(if flipped { [a, c, b] } else { [a, b, c] });
        }
        Ok(())
    }
}

/// Reads a model from its bytes: GLB by its magic, glTF JSON and OBJ text by `path`'s
/// extension (`path` also names it in messages and is where relative files are found).
pub fn parse(bytes: &[u8], path: &Path) -> Result<ModelMesh, ModelError> {
    let invalid = |message: String| ModelError::Invalid {
        path: path.to_owned(),
        message,
    };
    let ext = path
        .extension()
        .map(|e| e.to_string_lossy().to_lowercase())
        .unwrap_or_default();
    let raw = if bytes.starts_with(b"glTF") || ext == "gltf" || ext == "glb" {
        gltf_raw(bytes, path).map_err(invalid)?
    } else if ext == "obj" {
        obj_raw(bytes, path).map_err(invalid)?
    } else {
        return Err(invalid(
            "not a model this build reads: Wavefront OBJ (.obj) or glTF 2.0 (.gltf, .glb)"
                .to_owned(),
        ));
    };
    finish(raw).map_err(invalid)
}

fn obj_raw(bytes: &[u8], path: &Path) -> Result<Raw, String> {
    let dir = path.parent().map(Path::to_owned).unwrap_or_default();
    let options = tobj::LoadOptions {
        single_index: true,
        triangulate: true,
        ignore_points: true,
        ignore_lines: true,
    };
    let (models, materials) =
        tobj::load_obj_buf(&mut std::io::Cursor::new(bytes), &options, |mtl| {
            let file = std::fs::read(dir.join(mtl)).map_err(|_| tobj::LoadError::OpenFileFailed)?;
            tobj::load_mtl_buf(&mut std::io::Cursor::new(file))
        })
        .map_err(|e| format!("not a Wavefront OBJ this build reads: {e}"))?;
    let mut raw = Raw::default();
    if let Err(e) = &materials {
        raw.notes
            .push(format!("its material library was not read ({e})"));
    }
    let materials = materials.unwrap_or_default();
    for model in &models {
        let m = &model.mesh;
        let positions: Vec<[f32; 3]> = m
            .positions
            .chunks_exact(3)
            .map(|p| [p[0], p[1], p[2]])
            .collect();
        let normals: Vec<[f32; 3]> = m
            .normals
            .chunks_exact(3)
            .map(|n| [n[0], n[1], n[2]])
            .collect();
        // OBJ's v grows up the image; here it grows down.
        let uvs: Vec<[f32; 2]> = m
            .texcoords
            .chunks_exact(2)
            .map(|t| [t[0], 1.0 - t[1]])
            .collect();
        raw.append(
            &positions,
            Some(&normals),
            Some(&uvs),
            &m.indices[..m.indices.len() / 3 * 3],
            Mat4::IDENTITY,
        )?;
        if let Some(material) = m.material_id.and_then(|i| materials.get(i)) {
            let file = |t: &Option<String>| t.as_deref().map(|t| dir.join(t.trim()));
            let maps = &mut raw.maps;
            maps.diffuse = maps
                .diffuse
                .take()
                .or_else(|| file(&material.diffuse_texture));
            maps.specular = maps
                .specular
                .take()
                .or_else(|| file(&material.specular_texture));
            maps.normal = maps
                .normal
                .take()
                .or_else(|| file(&material.normal_texture));
            maps.diffuse_colour = maps.diffuse_colour.or(material.diffuse.and_then(colour));
            maps.specular_colour = maps.specular_colour.or(material.specular.and_then(colour));
        }
    }
    Ok(raw)
}

/// The bytes of a glTF buffer: the GLB's own chunk, a file beside it, or a base64 data URI.
fn buffer_bytes(
    buffer: &gltf::Buffer<'_>,
    blob: Option<&[u8]>,
    dir: &Path,
) -> Result<Vec<u8>, String> {
    let data = match buffer.source() {
        gltf::buffer::Source::Bin => blob
            .ok_or("its buffer 0 is the GLB's binary chunk, which the file lacks")?
            .to_vec(),
        gltf::buffer::Source::Uri(uri) => {
            if let Some(rest) = uri.strip_prefix("data:") {
                let (_, data) = rest
                    .split_once(";base64,")
                    .ok_or("a buffer's data URI is not base64")?;
                base64(data).ok_or("a buffer's data URI is not valid base64")?
            } else {
                let file = dir.join(uri);
                std::fs::read(&file)
                    .map_err(|e| format!("cannot read its buffer {}: {e}", file.display()))?
            }
        }
    };
    if data.len() < buffer.length() {
        return Err(format!(
            "its buffer {} holds {} bytes of the {} it declares (the file is truncated)",
            buffer.index(),
            data.len(),
            buffer.length()
        ));
    }
    Ok(data)
}

/// Standard base64 (padding optional).
fn base64(text: &str) -> Option<Vec<u8>> {
    let mut out = Vec::with_capacity(text.len() * 3 / 4);
    let (mut acc, mut bits) = (0_u32, 0);
    for c in text.bytes().filter(|&c| c != b'=') {
        let v = match c {
            b'A'..=b'Z' => c - b'A',
            b'a'..=b'z' => c - b'a' + 26,
            b'0'..=b'9' => c - b'0' + 52,
            b'+' => 62,
            b'/' => 63,
            _ => return None,
        };
        acc = (acc << 6) | u32::from(v);
        bits += 6;
        if bits >= 8 {
            bits -= 8;
            out.push((acc >> bits) as u8);
        }
    }
    Some(out)
}

/// The glTF document in `bytes` and its buffers' bytes (files found beside `path`).
fn gltf_document(bytes: &[u8], path: &Path) -> Result<(gltf::Gltf, Vec<Vec<u8>>), String> {
    let dir = path.parent().map(Path::to_owned).unwrap_or_default();
    let not_gltf = |e: gltf::Error| format!("not a glTF 2.0 this build reads: {e}");
    // The crate's own validation indexes a primitive's POSITION accessor before it checks
    // that there is one: checked here first.
    let unchecked = gltf::Gltf::from_slice_without_validation(bytes).map_err(not_gltf)?;
    let json = unchecked.document.as_json();
    for (m, mesh) in json.meshes.iter().enumerate() {
        for p in &mesh.primitives {
            if let Some(bad) = p
                .attributes
                .values()
                .find(|a| a.value() >= json.accessors.len())
            {
                return Err(format!(
                    "its mesh {m} names accessor {}, but it has {}",
                    bad.value(),
                    json.accessors.len()
                ));
            }
        }
    }
    let file = gltf::Gltf::from_slice(bytes).map_err(not_gltf)?;
    let buffers = file
        .document
        .buffers()
        .map(|b| buffer_bytes(&b, file.blob.as_deref(), &dir))
        .collect::<Result<Vec<_>, _>>()?;
    Ok((file, buffers))
}

/// The encoded bytes (PNG or JPEG) of image `index` of the glTF or GLB file `bytes` read
/// from `path`: in one of its buffers, a data URI, or a file beside it.
pub fn gltf_image(bytes: &[u8], path: &Path, index: usize) -> Result<Vec<u8>, String> {
    let (file, buffers) = gltf_document(bytes, path)?;
    let count = file.document.images().len();
    let image = file
        .document
        .images()
        .nth(index)
        .ok_or_else(|| format!("it has no image {index} (it has {count})"))?;
    match image.source() {
        gltf::image::Source::View { view, .. } => {
            let data = &buffers[view.buffer().index()];
            let range = view.offset()..view.offset().saturating_add(view.length());
            data.get(range)
                .map(<[u8]>::to_vec)
                .ok_or_else(|| format!("its image {index} reaches past its buffer"))
        }
        gltf::image::Source::Uri { uri, .. } => {
            if let Some(rest) = uri.strip_prefix("data:") {
                let (_, data) = rest
                    .split_once(";base64,")
                    .ok_or_else(|| format!("its image {index}'s data URI is not base64"))?;
                base64(data)
                    .ok_or_else(|| format!("its image {index}'s data URI is not valid base64"))
            } else {
                let file = path.parent().unwrap_or(Path::new("")).join(uri);
                std::fs::read(&file)
                    .map_err(|e| format!("cannot read its image {}: {e}", file.display()))
            }
        }
    }
}

fn gltf_raw(bytes: &[u8], path: &Path) -> Result<Raw, String> {
    let dir = path.parent().map(Path::to_owned).unwrap_or_default();
    let (file, buffers) = gltf_document(bytes, path)?;
    let mut raw = Raw::default();
    // The default scene's nodes (or the first scene's), each with its parents' transforms.
    let scene = file
        .document
        .default_scene()
        .or_else(|| file.document.scenes().next());
    let mut stack: Vec<(gltf::Node<'_>, Mat4)> = match scene {
        Some(s) => s.nodes().map(|n| (n, Mat4::IDENTITY)).collect(),
        None => Vec::new(),
    };
    let mut visited = 0_usize;
    while let Some((node, parent)) = stack.pop() {
        visited += 1;
        if visited > file.document.nodes().len() {
            return Err("its nodes form a loop".to_owned());
        }
        let m = parent * Mat4::from_cols_array_2d(&node.transform().matrix());
        stack.extend(node.children().map(|c| (c, m)));
        let Some(mesh) = node.mesh() else { continue };
        for primitive in mesh.primitives() {
            gltf_primitive(&mut raw, &primitive, &buffers, m, (path, &dir))?;
        }
    }
    Ok(raw)
}

fn gltf_primitive(
    raw: &mut Raw,
    primitive: &gltf::Primitive<'_>,
    buffers: &[Vec<u8>],
    m: Mat4,
    (path, dir): (&Path, &Path),
) -> Result<(), String> {
    if primitive.mode() != gltf::mesh::Mode::Triangles {
        raw.notes.push(format!(
            "a primitive of {:?} was left out (only triangles are drawn)",
            primitive.mode()
        ));
        return Ok(());
    }
    let attribute = |semantic: gltf::Semantic| primitive.get(&semantic);
    if let Some(a) = attribute(gltf::Semantic::Positions) {
        check_accessor(&a, "POSITION", D::Vec3, &[T::F32], buffers)?;
    }
    if let Some(a) = attribute(gltf::Semantic::Normals) {
        check_accessor(&a, "NORMAL", D::Vec3, &[T::F32], buffers)?;
    }
    if let Some(a) = attribute(gltf::Semantic::TexCoords(0)) {
        check_accessor(&a, "TEXCOORD_0", D::Vec2, &[T::F32, T::U8, T::U16], buffers)?;
    }
    if let Some(a) = primitive.indices() {
        check_accessor(&a, "indices", D::Scalar, &[T::U8, T::U16, T::U32], buffers)?;
    }
    let reader = primitive.reader(|b| buffers.get(b.index()).map(Vec::as_slice));
    let Some(positions) = reader.read_positions() else {
        raw.notes
            .push("a primitive without positions was left out".to_owned());
        return Ok(());
    };
    let positions: Vec<[f32; 3]> = positions.collect();
    if positions.len() > MAX_VERTICES {
        return Err(format!(
            "it has more than {MAX_VERTICES} vertices, the most a model may have"
        ));
    }
    let normals: Option<Vec<[f32; 3]>> = reader.read_normals().map(Iterator::collect);
    let uvs: Option<Vec<[f32; 2]>> = reader.read_tex_coords(0).map(|t| t.into_f32().collect());
    let indices: Vec<u32> = match reader.read_indices() {
        Some(i) => i.into_u32().collect(),
        None => (0..positions.len() as u32).collect(),
    };
    let whole = indices.len() / 3 * 3;
    raw.append(
        &positions,
        normals.as_deref(),
        uvs.as_deref(),
        &indices[..whole],
        m,
    )?;
    let material = primitive.material();
    // A file beside the model, or an image inside it (`model.glb#image0`).
    let image_file = |texture: gltf::Texture<'_>| match texture.source().source() {
        gltf::image::Source::Uri { uri, .. } if !uri.starts_with("data:") => dir.join(uri),
        _ => super::embedded_image_path(path, texture.source().index()),
    };
    let maps = &mut raw.maps;
    if maps.diffuse.is_none() {
        maps.diffuse = material
            .pbr_metallic_roughness()
            .base_color_texture()
            .map(|t| image_file(t.texture()));
    }
    if maps.normal.is_none() {
        maps.normal = material.normal_texture().map(|t| image_file(t.texture()));
    }
    // A material the file gives (the default material has no index): its base colour.
    if maps.diffuse_colour.is_none() && material.index().is_some() {
        let [r, g, b, _] = material.pbr_metallic_roughness().base_color_factor();
        maps.diffuse_colour = colour([r, g, b]);
    }
    Ok(())
}

/// Refuses an accessor the reader would misread: not of the kind its attribute needs,
/// sparse, empty, or reaching past its buffer view or its view past the buffer.
fn check_accessor(
    a: &gltf::Accessor<'_>,
    what: &str,
    dimensions: gltf::accessor::Dimensions,
    types: &[gltf::accessor::DataType],
    buffers: &[Vec<u8>],
) -> Result<(), String> {
    let name = format!("its accessor {} ({what})", a.index());
    if a.dimensions() != dimensions || !types.contains(&a.data_type()) {
        return Err(format!(
            "{name} holds {:?} of {:?}, not {dimensions:?} of {types:?}",
            a.dimensions(),
            a.data_type()
        ));
    }
    if a.sparse().is_some() {
        return Err(format!("{name} is sparse, which this build does not read"));
    }
    let Some(view) = a.view() else {
        return Err(format!("{name} has no buffer view"));
    };
    let size = a.size();
    let stride = view.stride().unwrap_or(size);
    let end = a
        .count()
        .checked_sub(1)
        .and_then(|n| n.checked_mul(stride))
        .and_then(|n| n.checked_add(a.offset()))
        .and_then(|n| n.checked_add(size));
    let Some(end) = end else {
        return Err(format!(
            "{name} holds no elements, or more than can be addressed"
        ));
    };
    let buffer = buffers.get(view.buffer().index()).map_or(0, Vec::len);
    let view_end = view.offset().checked_add(view.length());
    if stride < size || end > view.length() || view_end.is_none_or(|e| e > buffer) {
        return Err(format!(
            "{name} reaches past the bytes its buffer holds (the file is truncated or broken)"
        ));
    }
    Ok(())
}

/// Checks, repairs and fits what a file holds.
fn finish(mut raw: Raw) -> Result<ModelMesh, String> {
    if let Some(i) = raw
        .positions
        .iter()
        .position(|p| p.iter().any(|c| !c.is_finite() || c.abs() > 1.0e30))
    {
        return Err(format!(
            "vertex {i} is at {:?}: not a finite position",
            raw.positions[i]
        ));
    }
    let p = |i: u32| Vec3::from(raw.positions[i as usize]).as_dvec3();
    // Degenerate triangles (a corner twice, or no area) draw nothing: dropped.
    let before = raw.indices.len() / 3;
    let mut kept = Vec::with_capacity(raw.indices.len());
    for tri in raw.indices.chunks_exact(3) {
        let (a, b, c) = (p(tri[0]), p(tri[1]), p(tri[2]));
        let area2 = (b - a).cross(c - a).length();
        let scale = (b - a).length().max((c - a).length()).max((c - b).length());
        if area2 > scale * scale * 1.0e-12 {
            kept.extend_from_slice(tri);
        }
    }
    raw.indices = kept;
    let dropped = before - raw.indices.len() / 3;
    if raw.indices.is_empty() {
        return Err(if before == 0 {
            "it holds no triangles".to_owned()
        } else {
            format!("all of its {before} triangles are degenerate (no area)")
        });
    }
    if dropped > 0 {
        raw.notes.push(format!(
            "{dropped} degenerate triangles (no area) were left out"
        ));
    }
    repair_normals(&mut raw);
    let broken_uv = raw
        .uvs
        .iter()
        .filter(|t| t.iter().any(|c| !c.is_finite()))
        .count();
    if broken_uv > 0 {
        for t in &mut raw.uvs {
            if t.iter().any(|c| !c.is_finite()) {
                *t = [0.0; 2];
            }
        }
        raw.notes.push(format!(
            "{broken_uv} texture coordinates that were not numbers became 0"
        ));
    }
    // Only the vertices triangles use count for the fit.
    let mut used = vec![false; raw.positions.len()];
    for &i in &raw.indices {
        used[i as usize] = true;
    }
    let (mut lo, mut hi) = (DVec3::splat(f64::INFINITY), DVec3::splat(f64::NEG_INFINITY));
    for (q, _) in raw.positions.iter().zip(&used).filter(|(_, u)| **u) {
        let q = Vec3::from(*q).as_dvec3();
        lo = lo.min(q);
        hi = hi.max(q);
    }
    let size = (hi - lo).max_element();
    let centre = DVec3::new(f64::midpoint(lo.x, hi.x), lo.y, f64::midpoint(lo.z, hi.z));
    let positions: Vec<[f32; 3]> = raw
        .positions
        .iter()
        .map(|q| {
            let f = (Vec3::from(*q).as_dvec3() - centre) / size - DVec3::new(0.0, 0.5, 0.0);
            f.as_vec3().to_array()
        })
        .collect();
    let half = ((hi - lo) / size / 2.0).as_vec3().to_array();
    let closed = closed_outwards(&positions, &raw.indices);
    Ok(ModelMesh {
        closed,
        positions,
        normals: raw.normals,
        uvs: raw.uvs,
        indices: raw.indices,
        size: size as f32,
        half_extents: half,
        maps: raw.maps,
        repairs: raw.notes,
        tangents: OnceLock::new(),
        bvh: OnceLock::new(),
    })
}

/// Whether the triangles enclose a volume, wound outwards: corners at equal positions are one
/// (a seam of the texture splits vertices, not the surface), every directed edge appears
/// once and its reverse once, and the signed volume is positive.
fn closed_outwards(positions: &[[f32; 3]], indices: &[u32]) -> bool {
    let mut ids: std::collections::HashMap<[u32; 3], u32> = std::collections::HashMap::new();
    let welded: Vec<u32> = positions
        .iter()
        .map(|p| {
            let key = p.map(|c| (c + 0.0).to_bits());
            let next = ids.len() as u32;
            *ids.entry(key).or_insert(next)
        })
        .collect();
    let mut edges: std::collections::HashMap<(u32, u32), i32> =
        std::collections::HashMap::with_capacity(indices.len());
    let mut volume = 0.0_f64;
    for tri in indices.chunks_exact(3) {
        let w = [tri[0], tri[1], tri[2]].map(|i| welded[i as usize]);
        for k in 0..3 {
            let (a, b) = (w[k], w[(k + 1) % 3]);
            if a == b {
                return false;
            }
            // +1 for a→b, −1 for b→a: a closed, consistent surface leaves every edge at 0,
            // each direction once.
            let (key, sign) = if a < b { ((a, b), 1) } else { ((b, a), -1) };
            let e = edges.entry(key).or_insert(0);
            // Bits: 1 forward seen, 2 backward seen; a second of either breaks it.
            let bit = if sign > 0 { 1 } else { 2 };
            if *e & bit != 0 {
                return false;
            }
            *e |= bit;
        }
        let p = [tri[0], tri[1], tri[2]].map(|i| Vec3::from(positions[i as usize]).as_dvec3());
        volume += p[0].dot(p[1].cross(p[2]));
    }
    volume > 0.0 && edges.values().all(|&e| e == 3)
}

/// Normals the file lacks or gives broken (zero, not finite) become the area-weighted mean
/// of the faces around their vertex; the rest are made unit length.
fn repair_normals(raw: &mut Raw) {
    let broken = |n: &[f32; 3]| {
        let v = Vec3::from(*n);
        !v.is_finite() || v.length_squared() < 1.0e-12
    };
    let missing = raw.normals.iter().filter(|n| broken(n)).count();
    if missing > 0 {
        let mut sum = vec![DVec3::ZERO; raw.positions.len()];
        for tri in raw.indices.chunks_exact(3) {
            let q = |i: u32| Vec3::from(raw.positions[i as usize]).as_dvec3();
            let face = (q(tri[1]) - q(tri[0])).cross(q(tri[2]) - q(tri[0]));
            for &i in tri {
                sum[i as usize] += face;
            }
        }
        for (n, s) in raw.normals.iter_mut().zip(&sum) {
            if broken(n) {
                *n = s.normalize_or(DVec3::Y).as_vec3().to_array();
            }
        }
        if missing < raw.normals.len() {
            raw.notes.push(format!(
                "{missing} normals that were missing or zero were computed"
            ));
        }
    }
    for n in &mut raw.normals {
        *n = Vec3::from(*n).normalize_or(Vec3::Y).to_array();
    }
}

#[cfg(test)]
pub(super) mod tests {
    use super::*;

    /// A unit cube's OBJ text, 8 corners, 12 triangles, no normals, one uv per corner.
    pub const CUBE_OBJ: &str = "\
o cube
v -1 -1 -1\nv 1 -1 -1\nv 1 1 -1\nv -1 1 -1\nv -1 -1 1\nv 1 -1 1\nv 1 1 1\nv -1 1 1
vt 0 0\nvt 1 0\nvt 1 1\nvt 0 1
f 1/1 4/4 3/3 2/2\nf 5/1 6/2 7/3 8/4\nf 1/1 5/1 8/4 4/4
f 2/2 3/3 7/3 6/2\nf 4/4 8/4 7/3 3/3\nf 1/1 2/2 6/2 5/1
";

    #[test]
    fn an_obj_is_fitted_to_the_unit_cube_standing_on_its_floor() {
        let mesh = parse(CUBE_OBJ.as_bytes(), Path::new("/m/cube.obj")).expect("a cube");
        assert_eq!(mesh.triangles(), 12);
        assert_eq!(mesh.size, 2.0);
        assert_eq!(mesh.half_extents, [0.5; 3]);
        let lowest = mesh
            .positions
            .iter()
            .map(|p| p[1])
            .fold(f32::INFINITY, f32::min);
        assert_eq!(lowest, -0.5);
        // Normals were computed, every one unit length and pointing out of the cube.
        for (p, n) in mesh.positions.iter().zip(&mesh.normals) {
            let (p, n) = (Vec3::from(*p), Vec3::from(*n));
            assert!((n.length() - 1.0).abs() < 1e-5);
            assert!(n.dot(p) > 0.0, "{p} {n}");
        }
        // OBJ's v is flipped to grow down the image.
        assert!(mesh.uvs.contains(&[0.0, 1.0]));
        // Closed and wound outwards (its uv seams split vertices, not the surface).
        assert!(mesh.closed);
        // Turned inside out, or with a face missing, it is not.
        let inverted = CUBE_OBJ.replace("f 1/1 4/4 3/3 2/2", "f 1/1 2/2 3/3 4/4");
        let open = CUBE_OBJ.replace("f 1/1 4/4 3/3 2/2\n", "");
        for text in [inverted, open] {
            let m = parse(text.as_bytes(), Path::new("/m/cube.obj")).expect("a mesh");
            assert!(!m.closed, "{text}");
        }
    }

    #[test]
    fn bad_files_are_refused_naming_the_file_and_what_was_wrong() {
        let cases: [(&str, &[u8], &str); 6] = [
            ("empty.obj", b"", "no triangles"),
            (
                "index.obj",
                b"v 0 0 0\nv 1 0 0\nv 0 1 0\nf 1 2 9\n",
                "out of bounds",
            ),
            (
                "nan.obj",
                b"v 0 0 0\nv NaN 0 0\nv 0 1 0\nf 1 2 3\n",
                "not a finite position",
            ),
            (
                "flat.obj",
                b"v 0 0 0\nv 1 0 0\nv 2 0 0\nf 1 2 3\n",
                "degenerate",
            ),
            ("short.glb", b"glTF\x02\x00\x00\x00\xff\x00\x00\x00", "glTF"),
            ("model.stl", b"solid x", "not a model this build reads"),
        ];
        for (name, bytes, says) in cases {
            let path = Path::new("/models").join(name);
            let e = parse(bytes, &path).expect_err(name).to_string();
            assert!(e.starts_with(&format!("/models/{name}: ")), "{e}");
            assert!(e.contains(says), "{name}: {e}");
        }
    }

    #[test]
    fn degenerate_triangles_and_broken_uvs_are_repaired_and_said() {
        let text =
            "v 0 0 0\nv 1 0 0\nv 0 1 0\nv 2 0 0\nvt 0 0\nvt inf 0\nf 1/1 2/2 3/1\nf 1/1 2/1 4/1\n";
        let mesh = parse(text.as_bytes(), Path::new("/m/x.obj")).expect("one triangle");
        assert_eq!(mesh.triangles(), 1);
        let said = mesh.repairs.join("; ");
        assert!(said.contains("1 degenerate"), "{said}");
        assert!(said.contains("not numbers"), "{said}");
        assert!(mesh.uvs.iter().flatten().all(|c| c.is_finite()));
    }

    #[test]
    fn base64_decodes_a_data_uri() {
        assert_eq!(base64("aGVsbG8=").as_deref(), Some(&b"hello"[..]));
        assert_eq!(base64("aGVsbG8").as_deref(), Some(&b"hello"[..]));
        assert!(base64("a*b").is_none());
    }
}
