//! Model files made in code: the seeds of the fuzzer, the tests' models and the benchmark's
//! large one. A torus (a ring standing on its edge) has every attribute a file can give:
//! positions, normals, texture coordinates, shared vertices, a seam.

use std::fmt::Write as _;

/// A torus of `around` × `across` quads (two triangles each) as Wavefront OBJ text: its ring
/// in the XY plane (standing up), radius 1, tube radius 0.35, with normals and uv.
#[must_use]
pub fn torus_obj(around: u32, across: u32) -> String {
    let (positions, normals, uvs, indices) = torus(around, across);
    let mut text = String::from("# a torus made by lightlab\no torus\n");
    for p in &positions {
        let _ = writeln!(text, "v {} {} {}", p[0], p[1], p[2]);
    }
    for n in &normals {
        let _ = writeln!(text, "vn {} {} {}", n[0], n[1], n[2]);
    }
    for t in &uvs {
        // OBJ's v grows up the image.
        let _ = writeln!(text, "vt {} {}", t[0], 1.0 - t[1]);
    }
    for tri in indices.chunks_exact(3) {
        let [a, b, c] = [tri[0] + 1, tri[1] + 1, tri[2] + 1];
        let _ = writeln!(text, "f {a}/{a}/{a} {b}/{b}/{b} {c}/{c}/{c}");
    }
    text
}

/// The same torus as a binary glTF (GLB): one mesh, one node, its buffer in the file.
#[must_use]
pub fn torus_glb(around: u32, across: u32) -> Vec<u8> {
    let (json, bin) = torus_document(around, across);
    glb(&json, bin)
}

/// The torus as a GLB whose material's base colour texture is `image` (PNG or JPEG bytes),
/// held in the file's own buffer, as most GLB files hold their textures.
#[must_use]
pub fn torus_glb_with_image(around: u32, across: u32, image: &[u8], mime: &str) -> Vec<u8> {
    let (mut json, mut bin) = torus_document(around, across);
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let offset = bin.len();
    bin.extend_from_slice(image);
    json["buffers"][0]["byteLength"] = bin.len().into();
    if let Some(views) = json["bufferViews"].as_array_mut() {
        views.push(serde_json::json!({
            "buffer": 0, "byteOffset": offset, "byteLength": image.len()
        }));
    }
    let view = json["bufferViews"].as_array().map_or(0, Vec::len) - 1;
    json["images"] = serde_json::json!([{"bufferView": view, "mimeType": mime}]);
    json["textures"] = serde_json::json!([{"source": 0}]);
    json["materials"] =
        serde_json::json!([{"pbrMetallicRoughness": {"baseColorTexture": {"index": 0}}}]);
    json["meshes"][0]["primitives"][0]["material"] = 0.into();
    glb(&json, bin)
}

/// A GLB file of `json` and its binary chunk `bin`.
fn glb(json: &serde_json::Value, mut bin: Vec<u8>) -> Vec<u8> {
    let mut json = json.to_string().into_bytes();
    while !json.len().is_multiple_of(4) {
        json.push(b' ');
    }
    while !bin.len().is_multiple_of(4) {
        bin.push(0);
    }
    let total = 12 + 8 + json.len() + 8 + bin.len();
    let mut out = Vec::with_capacity(total);
    out.extend_from_slice(b"glTF");
    out.extend(2_u32.to_le_bytes());
    out.extend((total as u32).to_le_bytes());
    out.extend((json.len() as u32).to_le_bytes());
    out.extend_from_slice(b"JSON");
    out.extend_from_slice(&json);
    out.extend((bin.len() as u32).to_le_bytes());
    out.extend_from_slice(b"BIN\0");
    out.extend_from_slice(&bin);
    out
}

/// The same torus as glTF JSON text, its buffer a base64 data URI inside it.
#[must_use]
pub fn torus_gltf_text(around: u32, across: u32) -> String {
    const DIGITS: &[u8; 64] = b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
    let (mut json, bin) = torus_document(around, across);
    let mut uri = String::from("data:application/octet-stream;base64,");
    for chunk in bin.chunks(3) {
        let b = [
            chunk[0],
            *chunk.get(1).unwrap_or(&0),
            *chunk.get(2).unwrap_or(&0),
        ];
        let n = (u32::from(b[0]) << 16) | (u32::from(b[1]) << 8) | u32::from(b[2]);
        for k in 0..=chunk.len() {
            uri.push(char::from(DIGITS[(n >> (18 - 6 * k)) as usize & 63]));
        }
    }
    json["buffers"][0]["uri"] = serde_json::Value::String(uri);
    json.to_string()
}

/// The torus's glTF document (its buffer without a place yet) and the buffer's bytes.
fn torus_document(around: u32, across: u32) -> (serde_json::Value, Vec<u8>) {
    let (positions, normals, uvs, indices) = torus(around, across);
    let mut bin: Vec<u8> = Vec::new();
    for p in &positions {
        bin.extend(p.iter().flat_map(|c| c.to_le_bytes()));
    }
    for n in &normals {
        bin.extend(n.iter().flat_map(|c| c.to_le_bytes()));
    }
    for t in &uvs {
        bin.extend(t.iter().flat_map(|c| c.to_le_bytes()));
    }
    bin.extend(indices.iter().flat_map(|i| i.to_le_bytes()));
    let n = positions.len();
    let (lo, hi) = positions
        .iter()
        .fold(([f32::MAX; 3], [f32::MIN; 3]), |(lo, hi), p| {
            (
                [lo[0].min(p[0]), lo[1].min(p[1]), lo[2].min(p[2])],
                [hi[0].max(p[0]), hi[1].max(p[1]), hi[2].max(p[2])],
            )
        });
    let views = [
        (0, n * 12),
        (n * 12, n * 12),
        (n * 24, n * 8),
        (n * 32, indices.len() * 4),
    ];
    let json = serde_json::json!({
        "asset": {"version": "2.0", "generator": "lightlab"},
        "scene": 0,
        "scenes": [{"nodes": [0]}],
        "nodes": [{"mesh": 0}],
        "meshes": [{"primitives": [{
            "attributes": {"POSITION": 0, "NORMAL": 1, "TEXCOORD_0": 2},
            "indices": 3
        }]}],
        "buffers": [{"byteLength": bin.len()}],
        "bufferViews": views.iter().map(|(o, l)| serde_json::json!({
            "buffer": 0, "byteOffset": o, "byteLength": l
        })).collect::<Vec<_>>(),
        "accessors": [
            {"bufferView": 0, "componentType": 5126, "count": n, "type": "VEC3",
             "min": lo, "max": hi},
            {"bufferView": 1, "componentType": 5126, "count": n, "type": "VEC3"},
            {"bufferView": 2, "componentType": 5126, "count": n, "type": "VEC2"},
            {"bufferView": 3, "componentType": 5125, "count": indices.len(), "type": "SCALAR"}
        ]
    });
    (json, bin)
}

type Torus = (Vec<[f32; 3]>, Vec<[f32; 3]>, Vec<[f32; 2]>, Vec<u32>);

fn torus(around: u32, across: u32) -> Torus {
    let (around, across) = (around.max(3), across.max(3));
    let (big, small) = (1.0_f64, 0.35_f64);
    let mut positions = Vec::new();
    let mut normals = Vec::new();
    let mut uvs = Vec::new();
    for i in 0..=around {
        let u = f64::from(i) / f64::from(around);
        // The seam's vertices at exactly the first ones' places (a closed surface).
        let a = f64::from(i % around) / f64::from(around) * std::f64::consts::TAU;
        for j in 0..=across {
            let v = f64::from(j) / f64::from(across);
            let b = f64::from(j % across) / f64::from(across) * std::f64::consts::TAU;
            let centre = glam::DVec3::new(a.cos(), a.sin(), 0.0);
            let n = centre * b.cos() + glam::DVec3::Z * b.sin();
            positions.push((centre * big + n * small).as_vec3().to_array());
            normals.push(n.as_vec3().to_array());
            uvs.push([(u * 4.0) as f32, v as f32]);
        }
    }
    let row = across + 1;
    let mut indices = Vec::new();
    for i in 0..around {
        for j in 0..across {
            let (a, b) = (i * row + j, (i + 1) * row + j);
            indices.extend([a, b, b + 1, a, b + 1, a + 1]);
        }
    }
    (positions, normals, uvs, indices)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_torus_reads_the_same_from_obj_and_glb() {
        let path = std::path::Path::new;
        let obj = crate::models::parse(torus_obj(24, 12).as_bytes(), path("t.obj")).expect("obj");
        let glb = crate::models::parse(&torus_glb(24, 12), path("t.glb")).expect("glb");
        let text =
            crate::models::parse(torus_gltf_text(24, 12).as_bytes(), path("t.gltf")).expect("gltf");
        assert_eq!(text.positions, glb.positions);
        assert_eq!(obj.triangles(), 24 * 12 * 2);
        assert_eq!(glb.triangles(), obj.triangles());
        assert!(
            obj.repairs.is_empty() && glb.repairs.is_empty(),
            "{:?}",
            obj.repairs
        );
        assert_eq!(obj.half_extents, glb.half_extents);
        // Standing on its edge: as tall as it is wide, its depth the tube's.
        let [x, y, z] = glb.half_extents;
        assert!((x - 0.5).abs() < 1e-3 && (y - 0.5).abs() < 1e-3, "{x} {y}");
        assert!((z - 0.5 * 0.35 / 1.35).abs() < 1e-3, "{z}");
        // The same vertices (in another order: an OBJ's are numbered as its faces name
        // them), v the same way up.
        let sum = |m: &crate::models::ModelMesh| {
            let p: glam::Vec3 = m.positions.iter().map(|p| glam::Vec3::from(*p)).sum();
            let t: glam::Vec2 = m.uvs.iter().map(|t| glam::Vec2::from(*t)).sum();
            (p / m.positions.len() as f32, t / m.uvs.len() as f32)
        };
        let ((pa, ta), (pb, tb)) = (sum(&obj), sum(&glb));
        assert!(
            pa.abs_diff_eq(pb, 1e-4) && ta.abs_diff_eq(tb, 1e-4),
            "{pa} {pb} {ta} {tb}"
        );
    }
}
