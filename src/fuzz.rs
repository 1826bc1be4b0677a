//! A mutation fuzzer for what users feed lightlab: preset text and image bytes.
//!
//! It runs on stable Rust (cargo fuzz needs nightly): inputs from a seed corpus (the shipped
//! presets and images) are mutated (byte flips, splices, RON-aware token swaps such as `NaN`,
//! `inf`, huge numbers, deleted or duplicated lines), run through the same entry points the
//! editor uses ([`crate::scene::preset::parse`], [`crate::texels::decode`] and the mip chain),
//! and any panic is caught and kept. As a stand-in for coverage, each outcome is reduced to a
//! signature (the error's kind and the fields it names); an input with a new signature joins
//! the corpus. `tests/fuzz.rs` runs a bounded number of cases in `cargo test`;
//! `cargo run --release --features tools --example fuzz -- --minutes 10` runs for longer.

use std::collections::HashSet;
use std::panic::{AssertUnwindSafe, catch_unwind};
use std::path::Path;
use std::time::{Duration, Instant};

/// The largest input the mutator produces.
pub const MAX_INPUT: usize = 256 * 1024;

/// A small, fast, deterministic generator (xorshift64*).
#[derive(Clone, Debug)]
pub struct Rng(u64);

impl Rng {
    /// A generator from a seed (0 is replaced by a constant).
    #[must_use]
    pub fn new(seed: u64) -> Self {
        Self(seed.max(1) ^ 0x9E37_79B9_7F4A_7C15)
    }

    /// The next 64 random bits.
    pub fn next_u64(&mut self) -> u64 {
        let mut x = self.0;
        x ^= x >> 12;
        x ^= x << 25;
        x ^= x >> 27;
        self.0 = x;
        x.wrapping_mul(0x2545_F491_4F6C_DD1D)
    }

    /// A number in `0..n` (n > 0).
    pub fn below(&mut self, n: usize) -> usize {
        (self.next_u64() % n.max(1) as u64) as usize
    }
}

/// What is fuzzed.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Target {
    /// Preset text → validated scene.
    Preset,
    /// Image bytes → decoded texels → mip chain.
    Image,
    /// Wavefront OBJ text → a model's mesh → its tangents and ray test.
    Obj,
    /// GLB bytes (or glTF JSON) → a model's mesh → its tangents and ray test.
    Glb,
}

impl Target {
    /// Whether its inputs are text (mutated mostly with its own characters and tokens).
    const fn text(self) -> bool {
        matches!(self, Self::Preset | Self::Obj)
    }
}

/// Tokens a RON-aware mutation drops in place of a number or word.
const TOKENS: &[&str] = &[
    "NaN",
    "inf",
    "-inf",
    "-1.0",
    "0.0",
    "1e39",
    "-1e39",
    "1e-45",
    "340282350000000000000000000000000000000.0",
    "99999999999999999999",
    "-0",
    "()",
    "[]",
    "Some(",
    ")",
    "(",
    "\"",
    "\\",
    "None",
    "true",
    "Builtin(Nope)",
    "File(\"\")",
    "Flat((1, 2))",
    "version: 99",
    "version: 0",
    "#![enable(unwrap_newtypes)]",
    "r#\"",
    "/*",
];

/// One mutation of `input`; `corpus` supplies splice material.
pub fn mutate(rng: &mut Rng, input: &[u8], corpus: &[Vec<u8>], target: Target) -> Vec<u8> {
    let mut out = input.to_vec();
    let rounds = 1 + rng.below(4);
    for _ in 0..rounds {
        let len = out.len();
        match rng.below(if target.text() { 10 } else { 7 }) {
            0 if len > 0 => {
                let i = rng.below(len);
                out[i] ^= 1 << rng.below(8);
            }
            1 if len > 0 => {
                let i = rng.below(len);
                out[i] = random_byte(rng, target);
            }
            2 if len > 0 => {
                let start = rng.below(len);
                let end = (start + 1 + rng.below(64)).min(len);
                out.drain(start..end);
            }
            3 => {
                let at = rng.below(len + 1);
                let bytes: Vec<u8> = (0..=rng.below(16))
                    .map(|_| random_byte(rng, target))
                    .collect();
                out.splice(at..at, bytes);
            }
            4 if !corpus.is_empty() => {
                let other = &corpus[rng.below(corpus.len())];
                if !other.is_empty() {
                    let start = rng.below(other.len());
                    let end = (start + 1 + rng.below(512)).min(other.len());
                    let at = rng.below(len + 1);
                    out.splice(at..at, other[start..end].iter().copied());
                }
            }
            5 if len > 0 => out.truncate(rng.below(len)),
            6 if len > 8 => {
                // Interesting integers in place of four bytes (sizes, lengths, CRCs).
                let i = rng.below(len - 4);
                let v: u32 = [0, 1, 0x7FFF_FFFF, 0xFFFF_FFFF, 100_000, 16_385][rng.below(6)];
                out[i..i + 4].copy_from_slice(&v.to_be_bytes());
            }
            7 => replace_token(rng, &mut out),
            8 => duplicate_line(rng, &mut out),
            9 if len > 0 => {
                // Deep nesting.
                let at = rng.below(len);
                let depth = 1 + rng.below(300);
                out.splice(at..at, std::iter::repeat_n(b'(', depth));
            }
            _ => {}
        }
    }
    out.truncate(MAX_INPUT);
    out
}

/// A random byte; for presets mostly one of RON's own characters, so that mutated text stays
/// text and reaches the parser's deeper paths.
fn random_byte(rng: &mut Rng, target: Target) -> u8 {
    const RON: &[u8] =
        b"()[]{},:.-+eE0123456789\"\n _abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ#!/*'";
    const OBJ: &[u8] = b"vtnf/ -.e0123456789\n#gosmtl";
    if target == Target::Preset && rng.below(8) != 0 {
        RON[rng.below(RON.len())]
    } else if target == Target::Obj && rng.below(8) != 0 {
        OBJ[rng.below(OBJ.len())]
    } else {
        rng.next_u64() as u8
    }
}

/// Replaces a number or word with a tricky token.
fn replace_token(rng: &mut Rng, out: &mut Vec<u8>) {
    if out.is_empty() {
        return;
    }
    let start = rng.below(out.len());
    let Some(begin) =
        (start..out.len()).find(|&i| out[i].is_ascii_alphanumeric() || out[i] == b'-')
    else {
        return;
    };
    let end = (begin..out.len())
        .find(|&i| !(out[i].is_ascii_alphanumeric() || matches!(out[i], b'.' | b'-' | b'_')))
        .unwrap_or(out.len());
    let token = TOKENS[rng.below(TOKENS.len())].as_bytes();
    out.splice(begin..end, token.iter().copied());
}

/// Duplicates (or deletes) a whole line, which for a preset repeats or drops a field.
fn duplicate_line(rng: &mut Rng, out: &mut Vec<u8>) {
    let lines: Vec<usize> = std::iter::once(0)
        .chain(
            out.iter()
                .enumerate()
                .filter(|&(_, &b)| b == b'\n')
                .map(|(i, _)| i + 1),
        )
        .collect();
    if lines.len() < 2 {
        return;
    }
    let i = rng.below(lines.len() - 1);
    let (a, b) = (lines[i], lines[i + 1]);
    if rng.below(2) == 0 {
        let line = out[a..b].to_vec();
        out.splice(b..b, line);
    } else {
        out.drain(a..b);
    }
}

/// Reduces an outcome to a signature: the result's kind and the fields it names, with
/// numbers and quoted parts removed, so that variations of one message count once.
fn signature(text: &str) -> String {
    let mut out = String::with_capacity(text.len());
    let mut quoted = false;
    for c in text.chars() {
        match c {
            '`' | '"' => quoted = !quoted,
            _ if quoted => {}
            '0'..='9' => {
                if !out.ends_with('#') {
                    out.push('#');
                }
            }
            _ => out.push(c),
        }
    }
    out
}

/// Runs one input through the target's entry points; the signature of what happened.
#[must_use]
pub fn execute(target: Target, input: &[u8]) -> String {
    match target {
        Target::Preset => {
            let Ok(text) = std::str::from_utf8(input) else {
                return "not utf-8".to_owned();
            };
            match crate::scene::preset::parse(text, Path::new("fuzz.ron")) {
                Ok(scene) => {
                    // A valid scene must also survive the renderer's preparation and a save.
                    let s = scene.sanitized();
                    let _ = crate::lights::Lights::prepare(&s);
                    let again = crate::scene::preset::to_ron(&scene);
                    match crate::scene::preset::parse(&again, Path::new("fuzz.ron")) {
                        Ok(back) if back == scene => "ok".to_owned(),
                        Ok(_) => "ROUND TRIP CHANGED THE SCENE".to_owned(),
                        Err(e) => format!("ROUND TRIP FAILED: {e}"),
                    }
                }
                Err(e) => {
                    let mut lines: Vec<String> = e.lines().iter().map(|l| signature(l)).collect();
                    lines.sort();
                    lines.dedup();
                    lines.join(" | ")
                }
            }
        }
        Target::Image => match crate::texels::decode(input, Path::new("fuzz.png")) {
            Ok(image) => {
                let (w, h) = image.dimensions();
                if u64::from(w) * u64::from(h) <= 1 << 20 {
                    let chain = crate::texels::MipChain::build(image, w % 2 == 0);
                    format!("ok, {} levels", chain.levels.len())
                } else {
                    "ok, large".to_owned()
                }
            }
            Err(e) => signature(&e.to_string()),
        },
        Target::Obj => model(input, "fuzz.obj"),
        Target::Glb => model(input, "fuzz.glb"),
    }
}

/// A model file's bytes through the loader, and a loaded mesh through what draws it: its
/// tangent frames and a ray down its middle.
fn model(input: &[u8], name: &str) -> String {
    match crate::models::parse(input, Path::new(name)) {
        Ok(mesh) => {
            let frames = mesh.tangents();
            assert!(frames.iter().flatten().all(|c| c.is_finite()));
            let all_finite = mesh
                .positions
                .iter()
                .chain(&mesh.normals)
                .flatten()
                .all(|c| c.is_finite());
            assert!(
                all_finite,
                "a loaded mesh holds a number that is not finite"
            );
            let hit =
                mesh.bvh()
                    .intersect(glam::DVec3::new(0.01, 2.0, 0.02), glam::DVec3::NEG_Y, 0.0);
            if let Some((t, tri)) = hit {
                let (n, uv) = mesh.surface(tri, glam::DVec3::new(0.01, 2.0 - t, 0.02));
                assert!(n.is_finite() && uv.is_finite());
            }
            format!("ok, {} repairs, hit {}", mesh.repairs.len(), hit.is_some())
        }
        Err(e) => signature(&e.to_string()),
    }
}

/// What a fuzzing run found.
#[derive(Clone, Debug, Default)]
pub struct FuzzReport {
    /// Inputs executed.
    pub executions: u64,
    /// Inputs kept for producing a new outcome (seeds included).
    pub corpus: usize,
    /// Distinct outcome signatures seen.
    pub outcomes: usize,
    /// Inputs that panicked (or broke an invariant), with the message.
    pub crashes: Vec<(Vec<u8>, String)>,
    /// The slowest single execution.
    pub slowest: Duration,
}

thread_local! {
    /// Whether panics on this thread are being caught and reported by a fuzz run.
    static QUIET: std::cell::Cell<bool> = const { std::cell::Cell::new(false) };
}

/// Silences the panic hook on the current thread while alive.
///
/// The process-wide hook is wrapped once (the first time a run starts): the wrapper stays
/// silent on a thread inside a fuzz run and calls the hook that was there before everywhere
/// else. Nothing swaps the hook back and forth, so runs on parallel threads (the tests) can
/// neither leave a silent hook behind nor hide another thread's panic.
struct QuietPanics {
    was: bool,
}

/// Threads in a fuzz run's mutation loop now (their panics are kept quiet).
static QUIETED: std::sync::atomic::AtomicUsize = std::sync::atomic::AtomicUsize::new(0);

/// How many threads are in a fuzz run's mutation loop now: a test of the panic hook waits
/// for them instead of guessing how long the seeds take.
#[must_use]
pub fn threads_fuzzing() -> usize {
    QUIETED.load(std::sync::atomic::Ordering::SeqCst)
}

impl QuietPanics {
    fn begin() -> Self {
        static WRAP: std::sync::Once = std::sync::Once::new();
        QUIETED.fetch_add(1, std::sync::atomic::Ordering::SeqCst);
        WRAP.call_once(|| {
            let previous = std::panic::take_hook();
            std::panic::set_hook(Box::new(move |info| {
                if !QUIET.with(std::cell::Cell::get) {
                    previous(info);
                }
            }));
        });
        Self {
            was: QUIET.with(|q| q.replace(true)),
        }
    }
}

impl Drop for QuietPanics {
    fn drop(&mut self) {
        QUIETED.fetch_sub(1, std::sync::atomic::Ordering::SeqCst);
        QUIET.with(|q| q.set(self.was));
    }
}

/// Fuzzes `target` from `seeds` for `cases` executions or until `deadline`, whichever comes
/// first.
#[must_use]
pub fn run(
    target: Target,
    seeds: &[Vec<u8>],
    seed: u64,
    cases: u64,
    deadline: Option<Instant>,
) -> FuzzReport {
    let mut rng = Rng::new(seed);
    let mut corpus: Vec<Vec<u8>> = seeds.to_vec();
    let mut seen: HashSet<String> = HashSet::new();
    let mut report = FuzzReport::default();
    let check = |input: &[u8], report: &mut FuzzReport| -> Option<String> {
        let start = Instant::now();
        let outcome = catch_unwind(AssertUnwindSafe(|| execute(target, input)));
        report.slowest = report.slowest.max(start.elapsed());
        report.executions += 1;
        match outcome {
            Ok(sig) if sig.starts_with("ROUND TRIP") => {
                report.crashes.push((input.to_vec(), sig.clone()));
                Some(sig)
            }
            Ok(sig) => Some(sig),
            Err(panic) => {
                let message = panic
                    .downcast_ref::<String>()
                    .cloned()
                    .or_else(|| panic.downcast_ref::<&str>().map(|s| (*s).to_owned()))
                    .unwrap_or_else(|| "panic".to_owned());
                report
                    .crashes
                    .push((input.to_vec(), format!("panic: {message}")));
                None
            }
        }
    };
    for s in seeds {
        if let Some(sig) = check(s, &mut report) {
            seen.insert(sig);
        }
    }
    // Panics are caught and reported; keep the hook from printing each one, on this thread
    // only (other threads, other tests, still report theirs).
    let _quiet = QuietPanics::begin();
    while report.executions < cases && deadline.is_none_or(|d| Instant::now() < d) {
        if corpus.is_empty() {
            break;
        }
        let parent = corpus[rng.below(corpus.len())].clone();
        let child = mutate(&mut rng, &parent, &corpus, target);
        if let Some(sig) = check(&child, &mut report)
            && seen.insert(sig)
            && corpus.len() < 4096
        {
            corpus.push(child);
        }
    }
    report.corpus = corpus.len();
    report.outcomes = seen.len();
    report
}

/// The seed corpus of a target: the shipped presets, or the shipped images plus small images
/// of every colour type (1×1, odd sizes, grey, grey+alpha, 16-bit, palette, JPEG).
#[must_use]
pub fn seeds(target: Target) -> Vec<Vec<u8>> {
    match target {
        Target::Preset => crate::scene::preset::BUILTIN_PRESETS
            .iter()
            .map(|p| p.text.as_bytes().to_vec())
            .chain(std::iter::once(b"(version: 1)".to_vec()))
            .collect(),
        Target::Image => {
            let mut out: Vec<Vec<u8>> = crate::scene::BuiltinTexture::ALL
                .iter()
                .map(|&b| crate::texels::builtin_png(b).to_vec())
                .collect();
            out.extend(
                crate::texels::sample_images()
                    .into_iter()
                    .map(|(_, bytes)| bytes),
            );
            out
        }
        Target::Obj => vec![
            crate::models::samples::torus_obj(6, 4).into_bytes(),
            b"v 0 0 0\nv 1 0 0\nv 0 1 0\nvn 0 0 1\nvt 0 0\nf 1/1/1 2/1/1 3/1/1\nf -1 -2 -3\n"
                .to_vec(),
            b"o a\nv 0 0 0\nv 1 0 0\nv 1 1 0\nv 0 1 0\nusemtl x\nf 1 2 3 4\ng b\nf 4 3 2\n"
                .to_vec(),
        ],
        Target::Glb => vec![
            crate::models::samples::torus_glb(6, 4),
            crate::models::samples::torus_gltf_text(4, 3).into_bytes(),
        ],
    }
}
