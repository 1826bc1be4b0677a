//! Render pipelines, cached by what they depend on.
//!
//! A [`PipelineKey`] is the scene's [`ShaderKey`] plus the target's colour format and sample
//! count. The first frame of a key composes its WGSL, creates the module and pipeline under a
//! validation error scope (so a broken shader is an error value, not a crash), and caches it;
//! every later frame of the same key reuses it. The light-cube pipeline depends only on the
//! target.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use eframe::egui_wgpu::wgpu;

use super::target::DEPTH_FORMAT;
use crate::render::error::RenderError;
use crate::render::shaders::compose::{
    Composed, ShaderKey, ShaderSources, SourceFile, override_constants,
};
use crate::render::shaders::gpu_types::{ContainerInstance, CubeInstance, Tangent, Vertex};

/// Everything a lighting pipeline depends on.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub struct PipelineKey {
    /// What the shader contains.
    pub shader: ShaderKey,
    /// The colour target's format.
    pub format: wgpu::TextureFormat,
    /// Samples per pixel.
    pub samples: u32,
    /// Adds to the target (one light re-shaded onto the others, see `reshade`): blending
    /// one + one, depth tested against the frame's (greater or equal), not written.
    pub additive: bool,
}

/// A lighting pipeline (two-sided and back-face culled, one shader) and the layout of the
/// material bind groups it draws with.
#[derive(Debug)]
pub struct LightingPipeline {
    /// Both faces drawn: containers the eye is in or near, as the classic program draws all.
    pub pipeline: wgpu::RenderPipeline,
    /// Back faces culled: containers seen from outside (see `draw_order`).
    pub culled: wgpu::RenderPipeline,
    /// Group 1, one material: the textures it samples, their sampler, its block (binding 4).
    pub material_layout: wgpu::BindGroupLayout,
    /// Which maps it samples as textures, in `MapSlot::ALL`'s order (see
    /// [`MAP_BINDINGS`]); a normal map's draws bind the mesh's tangents too (vertex buffer 2).
    pub textures: [bool; 4],
    /// How long composing and creating it took.
    pub build_time: Duration,
}

/// The pipeline cache and the layouts all pipelines share.
#[derive(Debug)]
pub struct Pipelines {
    /// Group 0: globals (binding 0) and one draw's lights (binding 1, dynamic offset).
    pub frame_layout: wgpu::BindGroupLayout,
    lighting: HashMap<PipelineKey, Arc<LightingPipeline>>,
    cubes: HashMap<(wgpu::TextureFormat, u32, bool), Arc<wgpu::RenderPipeline>>,
    /// The shader files pipelines are built from (replaceable for hot reload).
    pub sources: Arc<ShaderSources>,
}

const VERTEX_ATTRIBUTES: [wgpu::VertexAttribute; 3] =
    wgpu::vertex_attr_array![0 => Float32x3, 1 => Float32x3, 2 => Float32x2];
const CONTAINER_ATTRIBUTES: [wgpu::VertexAttribute; 7] = wgpu::vertex_attr_array![
    3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4,
    7 => Float32x4, 8 => Float32x4, 9 => Float32x4
];
/// The tangent frame, in vertex buffer 2 (normal-mapped materials only).
const TANGENT_ATTRIBUTE: [wgpu::VertexAttribute; 1] = wgpu::vertex_attr_array![10 => Float32x4];
/// The bindings of group 1 that hold the maps, in `MapSlot::ALL`'s order (diffuse, specular,
/// emission, normal); 3 is their sampler, 4 the material's block.
pub const MAP_BINDINGS: [u32; 4] = [0, 1, 2, 5];
const CUBE_POSITION_ATTRIBUTE: [wgpu::VertexAttribute; 1] =
    wgpu::vertex_attr_array![0 => Float32x3];
const CUBE_ATTRIBUTES: [wgpu::VertexAttribute; 5] = wgpu::vertex_attr_array![
    3 => Float32x4, 4 => Float32x4, 5 => Float32x4, 6 => Float32x4, 7 => Float32x4
];

fn uniform_entry(
    binding: u32,
    visibility: wgpu::ShaderStages,
    has_dynamic_offset: bool,
) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset,
            min_binding_size: None,
        },
        count: None,
    }
}

fn texture_entry(binding: u32) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::FRAGMENT,
        ty: wgpu::BindingType::Texture {
            sample_type: wgpu::TextureSampleType::Float { filterable: true },
            view_dimension: wgpu::TextureViewDimension::D2,
            multisampled: false,
        },
        count: None,
    }
}

/// The depth test of every pipeline, for reversed depth (near is 1, far 0, cleared to 0):
/// greater passes, with writes.
fn depth_state() -> wgpu::DepthStencilState {
    wgpu::DepthStencilState {
        format: DEPTH_FORMAT,
        depth_write_enabled: Some(true),
        depth_compare: Some(wgpu::CompareFunction::Greater),
        stencil: wgpu::StencilState::default(),
        bias: wgpu::DepthBiasState::default(),
    }
}

/// Triangles; `cull_back` leaves out faces seen from behind. Containers the eye is outside
/// of are culled (their back faces can never show), the others drawn whole as in the classic
/// program (from inside one you see its walls); light cubes are culled, so from inside a
/// light's cube you see the scene (the reference casts rays the same way).
fn primitive(cull_back: bool) -> wgpu::PrimitiveState {
    wgpu::PrimitiveState {
        topology: wgpu::PrimitiveTopology::TriangleList,
        front_face: wgpu::FrontFace::Ccw,
        cull_mode: cull_back.then_some(wgpu::Face::Back),
        ..Default::default()
    }
}

/// A key in words, for errors: "specialised shader: sun, 4 point and 1 spot lights".
fn describe_key(key: &ShaderKey) -> String {
    format!(
        "{} shader: {}{} point and {} spot lights",
        key.mode.label(),
        if key.dir_light { "sun, " } else { "" },
        key.point_lights,
        key.spot_lights
    )
}

/// Runs `f` inside a validation error scope and turns a captured error into [`RenderError`].
pub(crate) fn checked<T>(
    device: &wgpu::Device,
    what: &str,
    f: impl FnOnce() -> T,
) -> Result<T, RenderError> {
    let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let value = f();
    match pollster::block_on(scope.pop()) {
        None => Ok(value),
        Some(e) => Err(RenderError::Shader(format!("{what}: {e}"))),
    }
}

impl Pipelines {
    /// The shared layouts and an empty cache.
    #[must_use]
    pub fn new(device: &wgpu::Device) -> Self {
        let frame_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
            label: Some("lightlab frame layout"),
            entries: &[
                uniform_entry(
                    0,
                    wgpu::ShaderStages::VERTEX | wgpu::ShaderStages::FRAGMENT,
                    false,
                ),
                // Each draw's lights at its own offset (see `light_lists::group`).
                uniform_entry(1, wgpu::ShaderStages::FRAGMENT, true),
            ],
        });
        Self {
            frame_layout,
            lighting: HashMap::new(),
            cubes: HashMap::new(),
            sources: Arc::new(ShaderSources::default()),
        }
    }

    /// How many lighting pipelines are cached.
    #[must_use]
    pub fn cached(&self) -> usize {
        self.lighting.len()
    }

    /// Switches to new shader files if the lighting shader of every one of `keys` and the
    /// light cubes' shader compose and validate (naga, as wgpu would) and the first key's (the
    /// scene's) pipeline builds; otherwise keeps the old files and every cached pipeline, and
    /// returns the first error. The other keys' pipelines are built when a frame needs them:
    /// checking them costs a few milliseconds, building them all would hold the new frame
    /// back by most of a second on a software adapter.
    pub fn try_sources(
        &mut self,
        device: &wgpu::Device,
        sources: ShaderSources,
        keys: &[PipelineKey],
    ) -> Result<(), RenderError> {
        let in_context = |what: String, e: RenderError| match e {
            RenderError::ShaderSource {
                file,
                line,
                column,
                message,
                ..
            } => RenderError::ShaderSource {
                file,
                line,
                column,
                message,
                context: Some(what),
            },
            e => RenderError::Shader(format!("{e} (in the {what})")),
        };
        for key in keys {
            let composed = sources.compose(&key.shader).map_err(|e| {
                in_context(
                    describe_key(&key.shader),
                    RenderError::Shader(e.to_string()),
                )
            })?;
            check_wgsl(&composed).map_err(|e| in_context(describe_key(&key.shader), e))?;
        }
        check_wgsl(&sources.light_cube())
            .map_err(|e| in_context("light cubes' shader".to_owned(), e))?;
        let old_sources = std::mem::replace(&mut self.sources, Arc::new(sources));
        let old_cache = std::mem::take(&mut self.lighting);
        let old_cubes = std::mem::take(&mut self.cubes);
        let built = keys.first().map_or(Ok(()), |key| {
            self.lighting(device, key)
                .map(|_| ())
                .map_err(|e| in_context(describe_key(&key.shader), e))
        });
        match built {
            Ok(()) => Ok(()),
            Err(e) => {
                self.sources = old_sources;
                self.lighting = old_cache;
                self.cubes = old_cubes;
                Err(e)
            }
        }
    }

    /// The lighting pipeline of `key`, built on first use.
    pub fn lighting(
        &mut self,
        device: &wgpu::Device,
        key: &PipelineKey,
    ) -> Result<Arc<LightingPipeline>, RenderError> {
        if let Some(p) = self.lighting.get(key) {
            return Ok(Arc::clone(p));
        }
        let built = Arc::new(build_lighting(
            device,
            &self.frame_layout,
            &self.sources,
            key,
        )?);
        self.lighting.insert(*key, Arc::clone(&built));
        Ok(built)
    }

    /// The cached pipeline of `key`, if it is built.
    #[must_use]
    pub fn cached_lighting(&self, key: &PipelineKey) -> Option<Arc<LightingPipeline>> {
        self.lighting.get(key).cloned()
    }

    /// Every lighting pipeline's key in the cache.
    #[must_use]
    pub fn keys(&self) -> std::collections::HashSet<PipelineKey> {
        self.lighting.keys().copied().collect()
    }

    /// Other shader files, taken as they are (checked where they were loaded): the cache
    /// starts empty.
    pub fn replace_sources(&mut self, sources: Arc<ShaderSources>) {
        self.sources = sources;
        self.lighting.clear();
        self.cubes.clear();
    }

    /// Adds a pipeline built elsewhere (on the background worker) to the cache.
    pub fn insert_lighting(&mut self, key: PipelineKey, pipeline: Arc<LightingPipeline>) {
        self.lighting.insert(key, pipeline);
    }

    /// The light-cube pipeline for a target format and sample count.
    pub fn cubes(
        &mut self,
        device: &wgpu::Device,
        format: wgpu::TextureFormat,
        samples: u32,
        depth_write: bool,
    ) -> Result<Arc<wgpu::RenderPipeline>, RenderError> {
        if let Some(p) = self.cubes.get(&(format, samples, depth_write)) {
            return Ok(Arc::clone(p));
        }
        let pipeline = checked(device, "the light-cube shader", || {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some("lightlab light_cube.wgsl"),
                source: wgpu::ShaderSource::Wgsl(self.sources.light_cube().source.into()),
            });
            let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some("lightlab light-cube layout"),
                bind_group_layouts: &[Some(&self.frame_layout)],
                immediate_size: 0,
            });
            device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
                label: Some("lightlab light-cube pipeline"),
                layout: Some(&layout),
                vertex: wgpu::VertexState {
                    module: &module,
                    entry_point: Some("vs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    buffers: &[
                        Some(wgpu::VertexBufferLayout {
                            array_stride: size_of::<Vertex>() as u64,
                            step_mode: wgpu::VertexStepMode::Vertex,
                            attributes: &CUBE_POSITION_ATTRIBUTE,
                        }),
                        Some(wgpu::VertexBufferLayout {
                            array_stride: size_of::<CubeInstance>() as u64,
                            step_mode: wgpu::VertexStepMode::Instance,
                            attributes: &CUBE_ATTRIBUTES,
                        }),
                    ],
                },
                primitive: primitive(true),
                depth_stencil: Some(wgpu::DepthStencilState {
                    depth_write_enabled: Some(depth_write),
                    ..depth_state()
                }),
                multisample: wgpu::MultisampleState {
                    count: samples,
                    ..Default::default()
                },
                fragment: Some(wgpu::FragmentState {
                    module: &module,
                    entry_point: Some("fs_main"),
                    compilation_options: wgpu::PipelineCompilationOptions::default(),
                    targets: &[Some(wgpu::ColorTargetState {
                        format,
                        blend: None,
                        write_mask: wgpu::ColorWrites::ALL,
                    })],
                }),
                multiview_mask: None,
                cache: None,
            })
        })?;
        let pipeline = Arc::new(pipeline);
        self.cubes
            .insert((format, samples, depth_write), Arc::clone(&pipeline));
        Ok(pipeline)
    }
}

/// Parses and validates a composed shader with naga, so an error names the line and column
/// of the shader file it comes from (wgpu's own message would count lines of the composed
/// text, which no file has).
pub fn check_wgsl(composed: &Composed) -> Result<(), RenderError> {
    use wgpu::naga;
    let located = |loc: Option<naga::SourceLocation>, message: String| {
        let (file, line, column) = loc
            .and_then(|l| {
                let (file, line) = composed.origin_of(l.line_number as usize)?;
                Some((file, line, l.line_position as usize))
            })
            .unwrap_or((SourceFile::Lighting, 0, 0));
        RenderError::ShaderSource {
            file: file.name(),
            line,
            column,
            message,
            context: None,
        }
    };
    let module = naga::front::wgsl::parse_str(&composed.source)
        .map_err(|e| located(e.location(&composed.source), e.message().to_owned()))?;
    naga::valid::Validator::new(
        naga::valid::ValidationFlags::all(),
        naga::valid::Capabilities::all(),
    )
    .validate(&module)
    .map_err(|e| {
        // The inner error and its causes: "Function [2] 'fs_main' is invalid: …".
        let mut message = e.as_inner().to_string();
        let mut cause = std::error::Error::source(e.as_inner());
        while let Some(c) = cause {
            message.push_str(": ");
            message.push_str(&c.to_string());
            cause = c.source();
        }
        located(e.location(&composed.source), message)
    })?;
    Ok(())
}

/// Composes and builds the lighting pipeline of `key` from `sources` (on any thread).
pub fn build_lighting(
    device: &wgpu::Device,
    frame_layout: &wgpu::BindGroupLayout,
    sources: &ShaderSources,
    key: &PipelineKey,
) -> Result<LightingPipeline, RenderError> {
    let start = Instant::now();
    let composed = sources
        .compose(&key.shader)
        .map_err(|e| RenderError::Shader(e.to_string()))?;
    check_wgsl(&composed)?;
    let source = composed.source;
    let textures = key.shader.textures();
    let mut entries = Vec::new();
    for (binding, present) in MAP_BINDINGS.into_iter().zip(textures) {
        if present {
            entries.push(texture_entry(binding));
        }
    }
    if textures.contains(&true) {
        entries.push(wgpu::BindGroupLayoutEntry {
            binding: 3,
            visibility: wgpu::ShaderStages::FRAGMENT,
            ty: wgpu::BindingType::Sampler(wgpu::SamplerBindingType::Filtering),
            count: None,
        });
    }
    entries.push(uniform_entry(4, wgpu::ShaderStages::FRAGMENT, false));
    let material_layout = device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
        label: Some("lightlab material layout"),
        entries: &entries,
    });
    let layouts: Vec<Option<&wgpu::BindGroupLayout>> =
        vec![Some(frame_layout), Some(&material_layout)];
    let constants = override_constants(&key.shader);
    let pipeline = checked(device, "the lighting shader", || {
        let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
            label: Some("lightlab lighting.wgsl"),
            source: wgpu::ShaderSource::Wgsl(source.into()),
        });
        let layout = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
            label: Some("lightlab lighting layout"),
            bind_group_layouts: &layouts,
            immediate_size: 0,
        });
        let options = wgpu::PipelineCompilationOptions {
            constants: &constants,
            ..Default::default()
        };
        (
            lighting_pipeline(device, &module, &layout, key, &options, false),
            lighting_pipeline(device, &module, &layout, key, &options, true),
        )
    })?;
    let (pipeline, culled) = pipeline;
    Ok(LightingPipeline {
        pipeline,
        culled,
        material_layout,
        textures,
        build_time: start.elapsed(),
    })
}

/// One lighting pipeline of `key`'s shader `module`: both faces drawn or back faces culled.
fn lighting_pipeline(
    device: &wgpu::Device,
    module: &wgpu::ShaderModule,
    layout: &wgpu::PipelineLayout,
    key: &PipelineKey,
    options: &wgpu::PipelineCompilationOptions<'_>,
    cull_back: bool,
) -> wgpu::RenderPipeline {
    let add = wgpu::BlendComponent {
        src_factor: wgpu::BlendFactor::One,
        dst_factor: wgpu::BlendFactor::One,
        operation: wgpu::BlendOperation::Add,
    };
    let targets = [Some(wgpu::ColorTargetState {
        format: key.format,
        blend: key.additive.then_some(wgpu::BlendState {
            color: add,
            alpha: add,
        }),
        write_mask: wgpu::ColorWrites::ALL,
    })];
    let mut buffers = vec![
        Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<Vertex>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &VERTEX_ATTRIBUTES,
        }),
        Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<ContainerInstance>() as u64,
            step_mode: wgpu::VertexStepMode::Instance,
            attributes: &CONTAINER_ATTRIBUTES,
        }),
    ];
    if key.shader.normal_map {
        buffers.push(Some(wgpu::VertexBufferLayout {
            array_stride: size_of::<Tangent>() as u64,
            step_mode: wgpu::VertexStepMode::Vertex,
            attributes: &TANGENT_ATTRIBUTE,
        }));
    }
    device.create_render_pipeline(&wgpu::RenderPipelineDescriptor {
        label: Some(if cull_back {
            "lightlab lighting pipeline (back faces culled)"
        } else {
            "lightlab lighting pipeline"
        }),
        layout: Some(layout),
        vertex: wgpu::VertexState {
            module,
            entry_point: Some("vs_main"),
            compilation_options: options.clone(),
            buffers: &buffers,
        },
        primitive: primitive(cull_back),
        depth_stencil: Some(if key.additive {
            wgpu::DepthStencilState {
                depth_write_enabled: Some(false),
                depth_compare: Some(wgpu::CompareFunction::GreaterEqual),
                ..depth_state()
            }
        } else {
            depth_state()
        }),
        multisample: wgpu::MultisampleState {
            count: key.samples,
            ..Default::default()
        },
        fragment: Some(wgpu::FragmentState {
            module,
            entry_point: Some("fs_main"),
            compilation_options: options.clone(),
            targets: &targets,
        }),
        multiview_mask: None,
        cache: None,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::render::shaders::compose::{LIGHTING_WGSL, MapKind, compose, coverage_keys};

    /// The template with `bad` put in after the line `after` (1-based), and the new line's number.
    fn broken_after(marker: &str, bad: &str) -> (String, usize) {
        let mut lines: Vec<&str> = LIGHTING_WGSL.lines().collect();
        let at = lines
            .iter()
            .position(|l| l.contains(marker))
            .expect("marker in the template");
        lines.insert(at + 1, bad);
        (lines.join("\n") + "\n", at + 2)
    }

    #[test]
    fn a_compile_error_names_the_template_line_and_column() {
        let (template, line) = broken_after("spot_max = max(spot_max", "        let = 3;");
        let everything = coverage_keys()[2];
        let composed = compose(&template, &everything).expect("composes");
        let e = check_wgsl(&composed).expect_err("broken");
        let RenderError::ShaderSource {
            file,
            line: l,
            column,
            ..
        } = &e
        else {
            panic!("{e}");
        };
        assert_eq!((*file, *l), ("lighting.wgsl", line), "{e}");
        assert!(*column >= 9, "{e}");
    }

    #[test]
    fn a_block_the_key_leaves_out_is_not_compiled() {
        let (template, _) = broken_after("spot_max = max(spot_max", "        let = 3;");
        let no_spots = ShaderKey {
            spot_lights: 0,
            diffuse: MapKind::Texture,
            ..coverage_keys()[2]
        };
        let composed = compose(&template, &no_spots).expect("composes");
        assert!(check_wgsl(&composed).is_ok(), "the spot block is left out");
        for key in coverage_keys() {
            check_wgsl(&compose(LIGHTING_WGSL, &key).expect("composes")).expect("valid");
        }
    }
}
