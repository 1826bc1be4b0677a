//! Generates lightlab's own container textures into `assets/`:
//!
//! - `container_diffuse.png` (512×512): vertical wooden planks in a brushed steel frame with
//!   bolts;
//! - `container_specular.png` (500×500, the same layout): black wood, grey-to-white steel with
//!   scratches and darker worn patches, bright bolt heads;
//! - `container_emission.png` (512×512): green circuit traces over the wood, black elsewhere;
//! - `brick_color.png` and `brick_normal.png` (512×512, tiling): red bricks in running bond
//!   with grey mortar, and their tangent-space normal map (OpenGL convention: green points up
//!   the image) from one height field, so relief and colour line up.
//!
//! Everything is procedural (hashed value noise), so the images are reproducible:
//! `cargo run --features tools --example make_textures`. The layout is described in normalised coordinates
//! (0..1 across the image), which is why the 500×500 specular map lines up with the 512×512
//! diffuse map when both are sampled with the same uv.

use std::path::Path;

use image::{Rgb, RgbImage};

/// Width of the steel frame, as a fraction of the side.
const FRAME: f64 = 0.085;
/// Number of planks inside the frame.
const PLANKS: f64 = 5.0;

fn hash(x: i64, y: i64, seed: u64) -> f64 {
    let mut h = (x as u64).wrapping_mul(0x9E37_79B9_7F4A_7C15)
        ^ (y as u64).wrapping_mul(0xC2B2_AE3D_27D4_EB4F)
        ^ seed.wrapping_mul(0x1656_67B1_9E37_79F9);
    h ^= h >> 33;
    h = h.wrapping_mul(0xFF51_AFD7_ED55_8CCD);
    h ^= h >> 33;
    (h >> 11) as f64 / (1_u64 << 53) as f64
}

fn smooth(t: f64) -> f64 {
    t * t * (3.0 - 2.0 * t)
}

/// Value noise in 0..1 at (x, y), one unit per lattice cell.
fn noise(x: f64, y: f64, seed: u64) -> f64 {
    let (x0, y0) = (x.floor(), y.floor());
    let (tx, ty) = (smooth(x - x0), smooth(y - y0));
    let (ix, iy) = (x0 as i64, y0 as i64);
    let a = hash(ix, iy, seed);
    let b = hash(ix + 1, iy, seed);
    let c = hash(ix, iy + 1, seed);
    let d = hash(ix + 1, iy + 1, seed);
    let top = a + (b - a) * tx;
    let bottom = c + (d - c) * tx;
    top + (bottom - top) * ty
}

/// Four octaves of value noise, in 0..1.
fn fbm(x: f64, y: f64, seed: u64) -> f64 {
    let mut sum = 0.0;
    let mut amp = 0.5;
    let mut freq = 1.0;
    for octave in 0..4 {
        sum += amp * noise(x * freq, y * freq, seed + octave);
        amp *= 0.5;
        freq *= 2.0;
    }
    sum / 0.9375
}

fn mix(a: [f64; 3], b: [f64; 3], t: f64) -> [f64; 3] {
    [0, 1, 2].map(|i| a[i] + (b[i] - a[i]) * t)
}

/// What lies at a point of the container's face.
enum Region {
    /// Steel frame; `edge` is 0 at a bevel and 1 in the middle of the bar.
    Steel { edge: f64, along: f64 },
    /// A bolt head; `r` is the distance from its centre over its radius.
    Bolt { r: f64 },
    /// Wood; `plank` is the plank index, `x` the position across it (0..1), `y` along it.
    Wood { plank: i64, x: f64, y: f64 },
}

fn region(u: f64, v: f64) -> Region {
    // Bolts sit in the middle of the frame bars, at the corners and halfway along.
    let mid = FRAME / 2.0;
    let stops = [mid, 0.5, 1.0 - mid];
    for &bx in &stops {
        for &by in &stops {
            let on_frame = bx != 0.5 || by != 0.5;
            let r = ((u - bx).powi(2) + (v - by).powi(2)).sqrt() / 0.022;
            if on_frame && r < 1.0 {
                return Region::Bolt { r };
            }
        }
    }
    let d = u.min(v).min(1.0 - u).min(1.0 - v);
    if d < FRAME {
        let edge = (d / FRAME * 2.0 - 1.0).abs();
        let horizontal = !(FRAME..=1.0 - FRAME).contains(&v);
        return Region::Steel {
            edge: 1.0 - edge,
            along: if horizontal { u } else { v },
        };
    }
    let inner = (u - FRAME) / (1.0 - 2.0 * FRAME) * PLANKS;
    Region::Wood {
        plank: inner.floor() as i64,
        x: inner.fract(),
        y: (v - FRAME) / (1.0 - 2.0 * FRAME),
    }
}

/// Wear of the steel in 0..1 (1: a bright scratch), and a darker worn patch factor.
fn steel_wear(u: f64, v: f64) -> (f64, f64) {
    let scratch_line = noise(u * 9.0, v * 70.0, 7) * noise(u * 70.0, v * 9.0, 8);
    let scratch = ((scratch_line - 0.45) * 4.0).clamp(0.0, 1.0);
    let patch = ((fbm(u * 6.0, v * 6.0, 9) - 0.55) * 3.0).clamp(0.0, 1.0);
    (scratch, patch)
}

fn diffuse(u: f64, v: f64) -> [f64; 3] {
    match region(u, v) {
        Region::Bolt { r } => {
            let light = 1.0 - r * r;
            mix([0.22, 0.23, 0.25], [0.62, 0.64, 0.66], light)
        }
        Region::Steel { edge, along } => {
            let brushed = noise(along * 110.0, (u + v) * 6.0, 3);
            let bevel = smooth(edge.clamp(0.0, 0.35) / 0.35);
            let (scratch, patch) = steel_wear(u, v);
            let base = mix([0.24, 0.25, 0.27], [0.46, 0.48, 0.51], bevel);
            let base = mix(base, [0.30, 0.24, 0.18], patch * 0.6);
            let base = base.map(|c| c * (0.92 + 0.12 * brushed));
            mix(base, [0.62, 0.63, 0.64], scratch * 0.5)
        }
        Region::Wood { plank, x, y } => {
            let tone = 0.85 + 0.25 * hash(plank, 0, 11);
            let warp = fbm(x * 2.0 + plank as f64 * 3.1, y * 1.5, 12) * 2.2;
            let grain =
                (((x * 2.5 + warp) * std::f64::consts::TAU * 2.0).sin() * 0.5 + 0.5).powf(1.6);
            let fibre = noise(x * 12.0, y * 3.0 + plank as f64 * 17.0, 13);
            let light = [0.62, 0.42, 0.22];
            let dark = [0.38, 0.23, 0.11];
            let mut c = mix(light, dark, grain * 0.7 + fibre * 0.2);
            // A soft dark gap between planks.
            let gap = (x.min(1.0 - x) / 0.035).clamp(0.0, 1.0);
            c = mix([0.12, 0.07, 0.04], c, smooth(gap));
            c.map(|ch| ch * tone)
        }
    }
}

fn specular(u: f64, v: f64) -> [f64; 3] {
    match region(u, v) {
        Region::Bolt { r } => [0.95 - 0.3 * r * r; 3],
        Region::Steel { edge, .. } => {
            let bevel = smooth(edge.clamp(0.0, 0.35) / 0.35);
            let (scratch, patch) = steel_wear(u, v);
            let level = 0.45 + 0.3 * bevel + 0.25 * scratch - 0.35 * patch;
            [level.clamp(0.05, 1.0); 3]
        }
        Region::Wood { .. } => [0.0; 3],
    }
}

fn emission(u: f64, v: f64) -> [f64; 3] {
    let Region::Wood { .. } = region(u, v) else {
        return [0.0; 3];
    };
    // Traces follow a coarse grid whose cells each switch a horizontal and a vertical run on.
    let cells = 14.0;
    let (cx, cy) = ((u * cells).floor() as i64, (v * cells).floor() as i64);
    let (fx, fy) = ((u * cells).fract(), (v * cells).fract());
    let width = 0.09;
    let horizontal = hash(cx, cy, 21) > 0.55 && (fy - 0.5).abs() < width;
    let vertical = hash(cx, cy, 22) > 0.6 && (fx - 0.5).abs() < width;
    let pad = hash(cx, cy, 23) > 0.7 && ((fx - 0.5).powi(2) + (fy - 0.5).powi(2)).sqrt() < 0.2;
    if horizontal || vertical || pad {
        let pulse = 0.7 + 0.3 * noise(u * 8.0, v * 8.0, 24);
        [0.05 * pulse, 0.95 * pulse, 0.35 * pulse]
    } else {
        [0.0; 3]
    }
}

/// Rows of bricks, and bricks per row, in the tiling image.
const BRICK_ROWS: f64 = 8.0;
const BRICKS_PER_ROW: f64 = 3.0;
/// Half the mortar joint, and the width of a brick's rounded edge, in uv.
const MORTAR: f64 = 0.006;
const BEVEL: f64 = 0.014;
/// How far a brick's face stands out of the mortar, in uv.
const RELIEF: f64 = 0.009;

/// Value noise that repeats every `period` lattice cells (the bricks' images tile).
fn tiling_noise(x: f64, y: f64, period: i64, seed: u64) -> f64 {
    let (x0, y0) = (x.floor(), y.floor());
    let (tx, ty) = (smooth(x - x0), smooth(y - y0));
    let wrap = |i: f64| (i as i64).rem_euclid(period);
    let (ix, iy, jx, jy) = (wrap(x0), wrap(y0), wrap(x0 + 1.0), wrap(y0 + 1.0));
    let a = hash(ix, iy, seed);
    let b = hash(jx, iy, seed);
    let c = hash(ix, jy, seed);
    let d = hash(jx, jy, seed);
    let top = a + (b - a) * tx;
    top + (c + (d - c) * tx - top) * ty
}

/// Four octaves of tiling noise over the unit square, `cells` cells at the first, in 0..1.
fn tiling_fbm(u: f64, v: f64, cells: i64, seed: u64) -> f64 {
    let mut sum = 0.0;
    let mut amp = 0.5;
    let mut period = cells;
    for octave in 0..4 {
        let f = period as f64;
        sum += amp * tiling_noise(u * f, v * f, period, seed + octave);
        amp *= 0.5;
        period *= 2;
    }
    sum / 0.9375
}

/// Which brick a point of the wall is on, and how far (in uv) it is from that brick's edge
/// (negative in the mortar).
fn brick_at(u: f64, v: f64) -> ((i64, i64), f64) {
    let row_f = v.rem_euclid(1.0) * BRICK_ROWS;
    let row = row_f.floor();
    let shift = if row as i64 % 2 == 1 { 0.5 } else { 0.0 };
    let col_f = (u.rem_euclid(1.0) * BRICKS_PER_ROW + shift).rem_euclid(BRICKS_PER_ROW);
    let col = col_f.floor();
    let (x, y) = (col_f - col, row_f - row);
    let dx = x.min(1.0 - x) / BRICKS_PER_ROW;
    let dy = y.min(1.0 - y) / BRICK_ROWS;
    ((col as i64, row as i64), dx.min(dy) - MORTAR)
}

/// The wall's height in uv units: mortar at 0, each brick's face at about [`RELIEF`], with
/// rounded edges, a pitted face and a grainy joint.
fn brick_height(u: f64, v: f64) -> f64 {
    let ((col, row), d) = brick_at(u, v);
    let grain = tiling_fbm(u, v, 64, 31);
    if d <= 0.0 {
        return RELIEF * 0.15 * grain;
    }
    let edge = smooth((d / BEVEL).clamp(0.0, 1.0));
    let face = tiling_fbm(u, v, 16, 32 + (col * 8 + row) as u64 % 5);
    let pits = ((tiling_fbm(u, v, 32, 33) - 0.62) * 6.0).clamp(0.0, 1.0);
    RELIEF * (edge * (0.85 + 0.25 * face) - 0.25 * pits * edge)
}

fn brick_color(u: f64, v: f64) -> [f64; 3] {
    let ((col, row), d) = brick_at(u, v);
    let speckle = tiling_noise(u * 256.0, v * 256.0, 256, 41);
    if d <= 0.0 {
        let m = 0.48 + 0.12 * tiling_fbm(u, v, 64, 42) + 0.05 * speckle;
        return [m, m * 0.97, m * 0.92];
    }
    let id = (col * 17 + row * 5) % (BRICKS_PER_ROW as i64 * BRICK_ROWS as i64);
    let tone = hash(id, 0, 43);
    let mut c = mix([0.42, 0.13, 0.07], [0.66, 0.27, 0.15], tone);
    if hash(id, 1, 44) > 0.85 {
        // A brick burnt darker in the kiln.
        c = mix(c, [0.22, 0.09, 0.06], 0.6);
    }
    let blotch = tiling_fbm(u, v, 8, 45);
    let edge = smooth((d / BEVEL).clamp(0.0, 1.0));
    let shade = (0.8 + 0.35 * blotch + 0.08 * speckle) * (0.85 + 0.15 * edge);
    c.map(|x| x * shade)
}

/// The tangent-space normal of the brick wall's height field, encoded as a texel colour:
/// x right, y up the image (v grows down it), z out of the wall.
fn brick_normal(u: f64, v: f64) -> [f64; 3] {
    let e = 0.25 / 512.0;
    let dh_du = (brick_height(u + e, v) - brick_height(u - e, v)) / (2.0 * e);
    let dh_dv = (brick_height(u, v + e) - brick_height(u, v - e)) / (2.0 * e);
    // z = h(u, v) seen from outside; "up" is −v, so the normal's y is +∂h/∂v.
    let n = [-dh_du, dh_dv, 1.0];
    let len = (n[0] * n[0] + n[1] * n[1] + n[2] * n[2]).sqrt();
    n.map(|c| c / len * 0.5 + 0.5)
}

/// Renders `f` at `side`×`side` with 4×4 supersampling per pixel.
fn render(side: u32, f: impl Fn(f64, f64) -> [f64; 3]) -> RgbImage {
    const N: u32 = 4;
    RgbImage::from_fn(side, side, |x, y| {
        let mut sum = [0.0; 3];
        for sy in 0..N {
            for sx in 0..N {
                let u = (f64::from(x) + (f64::from(sx) + 0.5) / f64::from(N)) / f64::from(side);
                let v = (f64::from(y) + (f64::from(sy) + 0.5) / f64::from(N)) / f64::from(side);
                let c = f(u, v);
                for i in 0..3 {
                    sum[i] += c[i];
                }
            }
        }
        let n = f64::from(N * N);
        Rgb(sum.map(|s| ((s / n).clamp(0.0, 1.0) * 255.0).round() as u8))
    })
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let dir = Path::new(env!("CARGO_MANIFEST_DIR")).join("assets");
    std::fs::create_dir_all(&dir)?;
    render(512, diffuse).save(dir.join("container_diffuse.png"))?;
    render(500, specular).save(dir.join("container_specular.png"))?;
    render(512, emission).save(dir.join("container_emission.png"))?;
    render(512, brick_color).save(dir.join("brick_color.png"))?;
    render(512, brick_normal).save(dir.join("brick_normal.png"))?;
    println!("wrote {}", dir.display());
    Ok(())
}
