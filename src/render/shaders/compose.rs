//! Shader composition: WGSL text made for exactly what a scene uses.
//!
//! `shaders/lighting.wgsl` is a template. [`ShaderKey`] says what a scene needs (which
//! lights and how many, which maps are textures, the shading model, the debug view);
//! [`lighting_source`] keeps the template's `//#if NAME` blocks that the key needs, drops
//! the rest, and fills in `{{NAME}}` values. Three variants exist so that their cost can be
//! measured (`lightlab bench`):
//! - [`ShaderMode::Specialized`]: text composition, the default. Unused lights and maps are
//!   not in the module at all; counts are literals.
//! - [`ShaderMode::Overrides`]: one text for all scenes; counts and switches are WGSL
//!   `override` constants set at pipeline creation. Arrays have their maximum size and all
//!   maps are bound.
//! - [`ShaderMode::General`]: one pipeline for all scenes; everything is read from uniforms.

use std::collections::HashSet;

use crate::guards::wgsl_constants;
use crate::scene::{
    DebugView, MAX_POINT_LIGHTS, MAX_SPOT_LIGHTS, Map, Material, Scene, ShadingModel, SpecularGate,
};

/// The shared declarations, prepended to every shader.
pub const GLOBALS_WGSL: &str = include_str!("../../../shaders/globals.wgsl");
/// The lighting template.
pub const LIGHTING_WGSL: &str = include_str!("../../../shaders/lighting.wgsl");
/// The light-cube shader.
pub const LIGHT_CUBE_WGSL: &str = include_str!("../../../shaders/light_cube.wgsl");

/// How the lighting shader is specialised.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum ShaderMode {
    /// Text composition: only what the scene uses is in the module.
    #[default]
    Specialized,
    /// One text; counts and switches are `override` constants.
    Overrides,
    /// One pipeline; counts and switches come from uniforms.
    General,
}

impl ShaderMode {
    /// Every mode, for benchmarks and tests.
    pub const ALL: [Self; 3] = [Self::Specialized, Self::Overrides, Self::General];

    /// A short name.
    #[must_use]
    pub const fn label(self) -> &'static str {
        match self {
            Self::Specialized => "specialised",
            Self::Overrides => "overrides",
            Self::General => "general",
        }
    }
}

/// A material map as the shader sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum MapKind {
    /// A uniform colour.
    Flat,
    /// A sampled texture.
    Texture,
}

/// The emission term as the shader sees it.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum EmissionKind {
    /// No emission: no code.
    None,
    /// A uniform colour.
    Flat,
    /// A sampled texture.
    Texture,
}

/// What the fragment shader writes: the shaded colour, or one of its inputs (for the
/// precision report, which shades the GPU's very inputs in f64).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum Probe {
    /// The shaded colour (clamped to [0, MAX_OUTPUT]).
    #[default]
    Color,
    /// The eye-relative position.
    Position,
    /// The normal the lights see, not normalised (the interpolated one, tilted by the normal
    /// map where there is one); w the material's shininess.
    Normal,
    /// The diffuse texel.
    DiffuseTexel,
    /// The specular texel.
    SpecularTexel,
    /// The emission value.
    Emission,
    /// The shaded colour, unclamped (the sum of lights a re-shaded frame adds to).
    Unclamped,
}

impl Probe {
    /// The WGSL expression the fragment shader returns.
    const fn output(self) -> &'static str {
        match self {
            Self::Color => "vec4f(clamp(color, vec3f(0.0), vec3f(MAX_OUTPUT)), 1.0)",
            Self::Position => "vec4f(in.pos_rel, 1.0)",
            Self::Normal => "vec4f(normal_in, material.shininess)",
            Self::DiffuseTexel => "vec4f(diffuse_texel, 1.0)",
            Self::SpecularTexel => "vec4f(specular_texel, 1.0)",
            Self::Emission => "vec4f(emission, 1.0)",
            Self::Unclamped => "vec4f(color, 1.0)",
        }
    }
}

/// What the lighting shader of a scene depends on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct ShaderKey {
    /// The specialisation mechanism.
    pub mode: ShaderMode,
    /// An enabled directional light.
    pub dir_light: bool,
    /// Enabled point lights (at most [`MAX_POINT_LIGHTS`]).
    pub point_lights: u32,
    /// Enabled spotlights (at most [`MAX_SPOT_LIGHTS`]).
    pub spot_lights: u32,
    /// The diffuse map.
    pub diffuse: MapKind,
    /// The specular map.
    pub specular: MapKind,
    /// The emission map.
    pub emission: EmissionKind,
    /// A normal map: tangent frames are interpolated and the map is sampled.
    pub normal_map: bool,
    /// Phong or Blinn-Phong.
    pub shading: ShadingModel,
    /// Classic or gated specular.
    pub gate: SpecularGate,
    /// The debug view.
    pub debug_view: DebugView,
    /// What the fragment shader writes.
    pub probe: Probe,
    /// Maps sampled with the globals' level-of-detail bias (refinement frames only: a
    /// biased sample costs lavapipe about a fifth of a frame).
    pub lod_bias: bool,
}

fn map_kind(map: &Map) -> MapKind {
    if map.is_texture() {
        MapKind::Texture
    } else {
        MapKind::Flat
    }
}

impl ShaderKey {
    /// What `scene` (sanitized) needs, in `mode`, for its first material (a draw of another
    /// material takes [`Self::with_material`]). The general mode's key is the same for every
    /// scene (one pipeline serves all); the overrides mode's key keeps the values its
    /// constants take.
    #[must_use]
    pub fn for_scene(scene: &Scene, mode: ShaderMode) -> Self {
        let key = Self {
            mode,
            dir_light: scene.active_directional_light().is_some(),
            point_lights: scene.active_point_lights().count().min(MAX_POINT_LIGHTS) as u32,
            spot_lights: scene.active_spot_lights().count().min(MAX_SPOT_LIGHTS) as u32,
            shading: scene.render.shading,
            gate: scene.render.specular_gate,
            debug_view: scene.render.debug_view,
            ..Self::general()
        };
        match mode {
            ShaderMode::Specialized => key.with_material(scene.material_of(0)),
            ShaderMode::Overrides => key,
            ShaderMode::General => Self::general(),
        }
    }

    /// This key for drawing objects of `material`: a specialised shader samples exactly its
    /// textures and reads its flat colours; the others bind every map whatever it is.
    #[must_use]
    pub fn with_material(self, m: &Material) -> Self {
        if self.mode != ShaderMode::Specialized {
            return self;
        }
        let emission = if m.emission_map.is_black() {
            EmissionKind::None
        } else if m.emission_map.is_texture() {
            EmissionKind::Texture
        } else {
            EmissionKind::Flat
        };
        Self {
            diffuse: map_kind(&m.diffuse_map),
            specular: map_kind(&m.specular_map),
            emission,
            normal_map: m.has_normal_map(),
            ..self
        }
    }

    /// The key of the general pipeline: everything on, all maps bound.
    #[must_use]
    pub const fn general() -> Self {
        Self {
            mode: ShaderMode::General,
            dir_light: true,
            point_lights: MAX_POINT_LIGHTS as u32,
            spot_lights: MAX_SPOT_LIGHTS as u32,
            diffuse: MapKind::Texture,
            specular: MapKind::Texture,
            emission: EmissionKind::Texture,
            normal_map: true,
            shading: ShadingModel::Phong,
            gate: SpecularGate::Classic,
            debug_view: DebugView::Full,
            probe: Probe::Color,
            lod_bias: false,
        }
    }

    /// The lengths of the uniform light arrays: exact counts when specialised, the maximum
    /// otherwise.
    #[must_use]
    pub const fn array_lengths(&self) -> (u32, u32) {
        match self.mode {
            ShaderMode::Specialized => (self.point_lights, self.spot_lights),
            ShaderMode::Overrides | ShaderMode::General => {
                (MAX_POINT_LIGHTS as u32, MAX_SPOT_LIGHTS as u32)
            }
        }
    }

    /// Whether the directional light's slot exists in the light buffer.
    #[must_use]
    pub const fn has_dir_slot(&self) -> bool {
        match self.mode {
            ShaderMode::Specialized => self.dir_light,
            ShaderMode::Overrides | ShaderMode::General => true,
        }
    }

    /// Which maps are bound as textures, in [`crate::scene::MapSlot::ALL`]'s order
    /// (diffuse, specular, emission, normal).
    #[must_use]
    pub fn textures(&self) -> [bool; 4] {
        [
            self.diffuse == MapKind::Texture,
            self.specular == MapKind::Texture,
            self.emission == EmissionKind::Texture,
            self.normal_map,
        ]
    }
}

/// The index of a debug view in the shader's `switch`.
#[must_use]
pub const fn debug_view_index(view: DebugView) -> u32 {
    match view {
        DebugView::Full => 0,
        DebugView::Ambient => 1,
        DebugView::Diffuse => 2,
        DebugView::Specular => 3,
        DebugView::Attenuation => 4,
        DebugView::SpotIntensity => 5,
        DebugView::Normals => 6,
    }
}

/// A template problem: unbalanced `//#if`/`//#endif` or an unfilled `{{NAME}}`.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
#[error("shader template, line {line}: {message}")]
pub struct TemplateError {
    /// 1-based line.
    pub line: usize,
    /// What is wrong.
    pub message: String,
}

/// A run of template lines that a key keeps in its shader, or leaves out of it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Segment {
    /// Whether these lines are in the shader.
    pub kept: bool,
    /// The lines (values filled in when kept), each ending in a newline.
    pub text: String,
    /// The template line of the first of them (1-based).
    pub first_line: usize,
    /// How many lines.
    pub lines: usize,
    /// For left-out lines, the `//#if` condition that left them out ("SPOT_LIGHTS",
    /// "!GENERAL").
    pub condition: Option<String>,
}

/// Keeps the `//#if` blocks whose condition holds and fills in `{{NAME}}` values.
///
/// `//#if NAME` holds when `flags` contains NAME, `//#if !NAME` when it does not; `//#else`
/// and `//#endif` close them; blocks nest.
pub fn preprocess<S: std::hash::BuildHasher>(
    template: &str,
    flags: &HashSet<&str, S>,
    values: &[(&str, String)],
) -> Result<String, TemplateError> {
    Ok(segments(template, flags, values)?
        .into_iter()
        .filter(|s| s.kept)
        .map(|s| s.text)
        .collect())
}

/// The template in runs of kept and left-out lines (directive lines are in neither), in
/// order: the kept runs together are [`preprocess`]'s text.
pub fn segments<S: std::hash::BuildHasher>(
    template: &str,
    flags: &HashSet<&str, S>,
    values: &[(&str, String)],
) -> Result<Vec<Segment>, TemplateError> {
    let mut out: Vec<Segment> = Vec::new();
    // Each open block: (its condition held, its condition as written, flipped by else).
    let mut stack: Vec<(bool, String)> = Vec::new();
    for (i, line) in template.lines().enumerate() {
        let err = |message: &str| TemplateError {
            line: i + 1,
            message: message.to_owned(),
        };
        let trimmed = line.trim();
        if let Some(cond) = trimmed.strip_prefix("//#if ") {
            let cond = cond.trim();
            let holds = match cond.strip_prefix('!') {
                Some(name) => !flags.contains(name),
                None => flags.contains(cond),
            };
            stack.push((holds, cond.to_owned()));
            continue;
        }
        if trimmed == "//#else" {
            let top = stack
                .last_mut()
                .ok_or_else(|| err("//#else without //#if"))?;
            top.0 = !top.0;
            top.1 = match top.1.strip_prefix('!') {
                Some(name) => name.to_owned(),
                None => format!("!{}", top.1),
            };
            continue;
        }
        if trimmed == "//#endif" {
            stack.pop().ok_or_else(|| err("//#endif without //#if"))?;
            continue;
        }
        // The outermost block that does not hold is the reason a line is left out.
        let condition = stack
            .iter()
            .find(|(holds, _)| !holds)
            .map(|(_, c)| c.clone());
        let text = if condition.is_none() {
            fill(line, values).map_err(|rest| err(&format!("unfilled placeholder in {rest:?}")))?
        } else {
            line.to_owned()
        };
        match out.last_mut() {
            Some(last) if last.condition == condition && last.first_line + last.lines == i + 1 => {
                last.text.push_str(&text);
                last.text.push('\n');
                last.lines += 1;
            }
            _ => out.push(Segment {
                kept: condition.is_none(),
                text: text + "\n",
                first_line: i + 1,
                lines: 1,
                condition,
            }),
        }
    }
    if stack.is_empty() {
        Ok(out)
    } else {
        Err(TemplateError {
            line: template.lines().count(),
            message: "//#if without //#endif".to_owned(),
        })
    }
}

/// `line` with each `{{NAME}}` replaced by its value in `values`; Err(the line from the
/// first placeholder without a value on).
fn fill<'a>(line: &'a str, values: &[(&str, String)]) -> Result<String, &'a str> {
    let mut out = String::with_capacity(line.len());
    let mut rest = line;
    while let Some(start) = rest.as_bytes().windows(2).position(|w| w == b"{{") {
        out.push_str(&rest[..start]);
        let placeholder = &rest[start..];
        let value = placeholder[2..].split_once("}}").and_then(|(name, _)| {
            values
                .iter()
                .find(|(n, _)| *n == name)
                .map(|(_, v)| (v, name.len()))
        });
        let Some((value, len)) = value else {
            return Err(placeholder);
        };
        out.push_str(value);
        rest = &placeholder[len + 4..];
    }
    out.push_str(rest);
    Ok(out)
}

/// Why a block is left out, in words: the condition it needs does not hold for the scene.
#[must_use]
pub fn reason(condition: &str) -> String {
    let (negated, name) = match condition.strip_prefix('!') {
        Some(n) => (true, n),
        None => (false, condition),
    };
    // (flag, what it means when on, when off)
    let words = match name {
        "DIR_LIGHT" => ("the scene has a sun", "no sun"),
        "POINT_LIGHTS" => ("the scene has point lights", "no point lights"),
        "SPOT_LIGHTS" => ("the scene has spotlights", "no spotlights"),
        "ATTENUATED" => (
            "the scene has point lights or spotlights",
            "no point lights or spotlights",
        ),
        "DIFFUSE_TEXTURE" => ("the diffuse map is a texture", "the diffuse map is flat"),
        "SPECULAR_TEXTURE" => ("the specular map is a texture", "the specular map is flat"),
        "EMISSION" => ("the scene has emission", "no emission"),
        "EMISSION_TEXTURE" => ("the emission map is a texture", "no emission texture"),
        "NORMAL_MAP" => ("the material has a normal map", "no normal map"),
        "ANY_TEXTURE" => ("a map is a texture", "every map is flat"),
        "GENERAL" => (
            "this is the general shader",
            "specialised: counts and switches are literals",
        ),
        "OVERRIDES" => ("override constants are used", "no override constants"),
        "LOD_BIAS" => (
            "the maps are sampled with a level-of-detail bias (refinement)",
            "no level-of-detail bias",
        ),
        other => return format!("{condition} does not hold ({other})"),
    };
    if negated { words.0 } else { words.1 }.to_owned()
}

/// A WGSL float literal for a guard constant.
fn wgsl_float(x: f64) -> String {
    let s = format!("{x:e}");
    // `1e-6` is a valid WGSL float literal; `65504e0` too.
    s
}

/// The `//#if` flags `key` turns on.
#[must_use]
pub fn flags(key: &ShaderKey) -> HashSet<&'static str> {
    let (point_len, spot_len) = key.array_lengths();
    let [diffuse_tex, specular_tex, emission_tex, normal_tex] = key.textures();
    [
        ("DIR_LIGHT", key.has_dir_slot()),
        ("POINT_LIGHTS", point_len > 0),
        ("SPOT_LIGHTS", spot_len > 0),
        ("ATTENUATED", point_len > 0 || spot_len > 0),
        ("DIFFUSE_TEXTURE", diffuse_tex),
        ("SPECULAR_TEXTURE", specular_tex),
        ("EMISSION", key.emission != EmissionKind::None),
        ("EMISSION_TEXTURE", emission_tex),
        ("NORMAL_MAP", normal_tex),
        (
            "ANY_TEXTURE",
            diffuse_tex || specular_tex || emission_tex || normal_tex,
        ),
        ("GENERAL", key.mode != ShaderMode::Specialized),
        ("OVERRIDES", key.mode == ShaderMode::Overrides),
        ("LOD_BIAS", key.lod_bias),
    ]
    .into_iter()
    .filter_map(|(name, on)| on.then_some(name))
    .collect()
}

/// Keys that between them keep every block of the template at least once and leave every
/// block out at least once: the general shader, the overrides shader, and specialisations
/// with everything, with nothing, and with flat maps, flat emission and only spotlights. A
/// new template must build them all before it replaces the old one (hot reload), so a
/// mistake in a block the current scene does not use is found at once, not later.
#[must_use]
pub fn coverage_keys() -> Vec<ShaderKey> {
    let everything = ShaderKey {
        mode: ShaderMode::Specialized,
        point_lights: 4,
        spot_lights: 1,
        lod_bias: true,
        ..ShaderKey::general()
    };
    let nothing = ShaderKey {
        dir_light: false,
        point_lights: 0,
        spot_lights: 0,
        diffuse: MapKind::Flat,
        specular: MapKind::Flat,
        emission: EmissionKind::None,
        normal_map: false,
        lod_bias: false,
        ..everything
    };
    let flat = ShaderKey {
        spot_lights: 2,
        emission: EmissionKind::Flat,
        shading: ShadingModel::BlinnPhong,
        gate: SpecularGate::FacingLight,
        debug_view: DebugView::Attenuation,
        ..nothing
    };
    let overrides = ShaderKey {
        mode: ShaderMode::Overrides,
        ..everything
    };
    vec![ShaderKey::general(), overrides, everything, nothing, flat]
}

/// The WGSL of the lighting shader for `key`, from `template` (normally [`LIGHTING_WGSL`]).
pub fn lighting_source_from(template: &str, key: &ShaderKey) -> Result<String, TemplateError> {
    compose(template, key).map(|c| c.source)
}

/// Which file a line of a composed shader comes from.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum SourceFile {
    /// `shaders/globals.wgsl`, prepended to every shader.
    Globals,
    /// The lighting template, `shaders/lighting.wgsl`.
    Lighting,
    /// The light cubes' shader, `shaders/light_cube.wgsl`.
    LightCube,
}

impl SourceFile {
    /// Every file a renderer's scene pass compiles, in `shaders/`.
    pub const ALL: [Self; 3] = [Self::Globals, Self::Lighting, Self::LightCube];

    /// The file's name in `shaders/`.
    #[must_use]
    pub const fn name(self) -> &'static str {
        match self {
            Self::Globals => "globals.wgsl",
            Self::Lighting => "lighting.wgsl",
            Self::LightCube => "light_cube.wgsl",
        }
    }
}

/// The shader files a renderer compiles: the embedded ones, or the last good hot reload.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct ShaderSources {
    /// `globals.wgsl`, prepended to both shaders.
    pub globals: String,
    /// The lighting template.
    pub lighting: String,
    /// The light cubes' shader.
    pub light_cube: String,
}

impl Default for ShaderSources {
    fn default() -> Self {
        Self {
            globals: GLOBALS_WGSL.to_owned(),
            lighting: LIGHTING_WGSL.to_owned(),
            light_cube: LIGHT_CUBE_WGSL.to_owned(),
        }
    }
}

impl ShaderSources {
    /// The text of `file`.
    #[must_use]
    pub fn get(&self, file: SourceFile) -> &str {
        match file {
            SourceFile::Globals => &self.globals,
            SourceFile::Lighting => &self.lighting,
            SourceFile::LightCube => &self.light_cube,
        }
    }

    /// The text of `file`, to replace.
    pub fn get_mut(&mut self, file: SourceFile) -> &mut String {
        match file {
            SourceFile::Globals => &mut self.globals,
            SourceFile::Lighting => &mut self.lighting,
            SourceFile::LightCube => &mut self.light_cube,
        }
    }

    /// The lighting shader of `key`.
    pub fn compose(&self, key: &ShaderKey) -> Result<Composed, TemplateError> {
        compose_with(&self.globals, &self.lighting, key)
    }

    /// The light cubes' shader (no template: nothing is left out).
    #[must_use]
    pub fn light_cube(&self) -> Composed {
        let mut origin = globals_origin(&self.globals);
        origin.extend((1..=self.light_cube.lines().count()).map(|l| (SourceFile::LightCube, l)));
        Composed {
            source: format!("{}\n{}", self.globals, self.light_cube),
            segments: Vec::new(),
            origin,
        }
    }
}

/// The origins of the globals' lines and the blank line after them.
fn globals_origin(globals: &str) -> Vec<(SourceFile, usize)> {
    // `format!("{globals}\n…")`: a file ending in a newline gives one blank line more.
    let lines = format!("{globals}\n").lines().count();
    (1..=lines).map(|l| (SourceFile::Globals, l)).collect()
}

/// A lighting shader composed for a key: its WGSL, the template's runs of kept and left-out
/// lines, and where each line of the WGSL comes from (so a compiler's line is the file's).
#[derive(Clone, Debug)]
pub struct Composed {
    /// The WGSL.
    pub source: String,
    /// The template's lines, kept and left out.
    pub segments: Vec<Segment>,
    /// For each line of `source` (0-based), its file and 1-based line there.
    pub origin: Vec<(SourceFile, usize)>,
}

impl Composed {
    /// Where line `line` (1-based) of the composed WGSL comes from.
    #[must_use]
    pub fn origin_of(&self, line: usize) -> Option<(SourceFile, usize)> {
        self.origin.get(line.checked_sub(1)?).copied()
    }
}

/// The lighting shader of `key` from `template` and the embedded globals, with its segments
/// and line origins.
pub fn compose(template: &str, key: &ShaderKey) -> Result<Composed, TemplateError> {
    compose_with(GLOBALS_WGSL, template, key)
}

/// The lighting shader of `key` from `globals` and `template`.
pub fn compose_with(
    globals: &str,
    template: &str,
    key: &ShaderKey,
) -> Result<Composed, TemplateError> {
    let (point_len, spot_len) = key.array_lengths();
    let flags = flags(key);

    let bool_lit = |b: bool| if b { "true" } else { "false" }.to_owned();
    let switches: [(&str, String, String, String); 6] = [
        (
            "HAS_DIR",
            bool_lit(key.dir_light),
            "HAS_DIR".into(),
            "(lights.counts.z != 0u)".into(),
        ),
        (
            "POINT_COUNT",
            format!("{}u", key.point_lights),
            "POINT_COUNT".into(),
            "lights.counts.x".into(),
        ),
        (
            "SPOT_COUNT",
            format!("{}u", key.spot_lights),
            "SPOT_COUNT".into(),
            "lights.counts.y".into(),
        ),
        (
            "BLINN",
            bool_lit(key.shading == ShadingModel::BlinnPhong),
            "BLINN".into(),
            "((globals.flags & FLAG_BLINN) != 0u)".into(),
        ),
        (
            "GATED",
            bool_lit(key.gate == SpecularGate::FacingLight),
            "GATED".into(),
            "((globals.flags & FLAG_GATED) != 0u)".into(),
        ),
        (
            "DEBUG_VIEW",
            format!("{}u", debug_view_index(key.debug_view)),
            "DEBUG_VIEW".into(),
            "globals.debug_view".into(),
        ),
    ];
    let mut values: Vec<(&str, String)> = switches
        .into_iter()
        .map(|(name, literal, constant, uniform)| {
            let v = match key.mode {
                ShaderMode::Specialized => literal,
                ShaderMode::Overrides => constant,
                ShaderMode::General => uniform,
            };
            (name, v)
        })
        .collect();
    values.push(("OUTPUT", key.probe.output().to_owned()));
    values.push(("POINT_ARRAY_LEN", point_len.to_string()));
    values.push(("SPOT_ARRAY_LEN", spot_len.to_string()));
    for (name, x) in wgsl_constants() {
        values.push((name, wgsl_float(x)));
    }
    let segments = segments(template, &flags, &values)?;
    let mut source = format!("{globals}\n");
    let mut origin = globals_origin(globals);
    for s in segments.iter().filter(|s| s.kept) {
        source.push_str(&s.text);
        origin.extend((s.first_line..s.first_line + s.lines).map(|l| (SourceFile::Lighting, l)));
    }
    Ok(Composed {
        source,
        segments,
        origin,
    })
}

/// The WGSL of the lighting shader for `key`, from the embedded template.
pub fn lighting_source(key: &ShaderKey) -> Result<String, TemplateError> {
    lighting_source_from(LIGHTING_WGSL, key)
}

/// The WGSL of the light-cube shader.
#[must_use]
pub fn light_cube_source() -> String {
    ShaderSources::default().light_cube().source
}

/// The `override` constants of a key in overrides mode (empty otherwise).
#[must_use]
pub fn override_constants(key: &ShaderKey) -> Vec<(&'static str, f64)> {
    if key.mode != ShaderMode::Overrides {
        return Vec::new();
    }
    let b = |x: bool| if x { 1.0 } else { 0.0 };
    vec![
        ("HAS_DIR", b(key.dir_light)),
        ("POINT_COUNT", f64::from(key.point_lights)),
        ("SPOT_COUNT", f64::from(key.spot_lights)),
        ("BLINN", b(key.shading == ShadingModel::BlinnPhong)),
        ("GATED", b(key.gate == SpecularGate::FacingLight)),
        ("DEBUG_VIEW", f64::from(debug_view_index(key.debug_view))),
    ]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn blocks_nest_and_else_flips() {
        let t = "a\n//#if X\nb\n//#if !Y\nc\n//#else\nd\n//#endif\n//#endif\ne {{V}}\n";
        let flags: HashSet<&str> = ["X"].into_iter().collect();
        let out = preprocess(t, &flags, &[("V", "1".into())]).expect("ok");
        assert_eq!(out, "a\nb\nc\ne 1\n");
        let out = preprocess(t, &HashSet::new(), &[("V", "1".into())]).expect("ok");
        assert_eq!(out, "a\ne 1\n");
    }

    #[test]
    fn coverage_keys_keep_and_drop_every_block_of_the_template() {
        let keys = coverage_keys();
        let sets: Vec<HashSet<&str>> = keys.iter().map(flags).collect();
        let names: HashSet<&str> = LIGHTING_WGSL
            .lines()
            .filter_map(|l| l.trim().strip_prefix("//#if "))
            .map(|c| c.trim().trim_start_matches('!'))
            .collect();
        assert!(names.len() >= 8, "{names:?}");
        for name in names {
            assert!(sets.iter().any(|s| s.contains(name)), "{name} never on");
            assert!(sets.iter().any(|s| !s.contains(name)), "{name} never off");
        }
    }

    #[test]
    fn template_errors_are_reported() {
        let e = preprocess("//#if X\n", &HashSet::new(), &[]).expect_err("open block");
        assert!(e.message.contains("without //#endif"));
        let e = preprocess("x {{Y}}\n", &HashSet::new(), &[]).expect_err("unfilled");
        assert_eq!(e.line, 1);
    }
}
