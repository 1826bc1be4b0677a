//! The Shader window: the WGSL the current scene runs, composed from the template.
//!
//! It shows the lighting shader for the scene as the renderer composes it now (from the
//! template in use, so a hot-reloaded file shows at once): the kept code as it compiles, and
//! each run of template lines the scene leaves out folded, greyed, with the reason ("no
//! spotlights"). Above the code: the pipeline key in words and the shader's size against the
//! general shader's. It follows every edit; composing is cached by (key, template), so an
//! idle editor does no work here.

use crate::render::shaders::compose::{
    self, Composed, EmissionKind, MapKind, ShaderKey, ShaderMode, ShaderSources, TemplateError,
};

/// The last composition the window showed, and how it shows long lines.
#[derive(Debug)]
pub struct ShaderView {
    cached: Option<Cached>,
    /// Long lines wrap at the window's edge (default); off, they run on and the code
    /// scrolls sideways, its scroll bars always shown.
    pub wrap: bool,
    /// Whether the code's font has its glyphs in egui's atlas.
    font_primed: bool,
}

impl Default for ShaderView {
    fn default() -> Self {
        Self {
            cached: None,
            wrap: true,
            font_primed: false,
        }
    }
}

#[derive(Debug)]
struct Cached {
    key: ShaderKey,
    sources: ShaderSources,
    shown: Result<Shown, TemplateError>,
}

#[derive(Debug)]
struct Shown {
    composed: Composed,
    globals_lines: usize,
    general_bytes: usize,
    general_lines: usize,
}

impl ShaderView {
    /// Once, early: lays out every printable ASCII character in the code's font, so that
    /// opening the window does not rasterise a font's glyphs in the frame it first shows
    /// (at 1930×800 on lavapipe that frame took twice a steady one).
    pub fn prime_font(&mut self, ui: &egui::Ui) {
        if std::mem::replace(&mut self.font_primed, true) {
            return;
        }
        let ascii: String = (' '..='~').collect();
        let font = egui::TextStyle::Monospace.resolve(ui.style());
        let _ = ui
            .painter()
            .layout_no_wrap(ascii, font, ui.visuals().text_color());
    }
}

/// What the pipeline key says, in words.
#[must_use]
pub fn describe(key: &ShaderKey) -> Vec<String> {
    let map = |name: &str, m: MapKind| match m {
        MapKind::Flat => format!("{name} flat"),
        MapKind::Texture => format!("{name} texture"),
    };
    vec![
        format!("{} shader", key.mode.label()),
        if key.dir_light { "sun" } else { "no sun" }.to_owned(),
        format!("{} point", key.point_lights),
        format!("{} spot", key.spot_lights),
        map("diffuse", key.diffuse),
        map("specular", key.specular),
        match key.emission {
            EmissionKind::None => "no emission".to_owned(),
            EmissionKind::Flat => "emission flat".to_owned(),
            EmissionKind::Texture => "emission texture".to_owned(),
        },
        format!("{:?}", key.shading),
        format!("{:?} specular", key.gate),
        format!("{:?} view", key.debug_view),
    ]
}

impl ShaderView {
    /// The composition for `key` from `sources`, cached.
    fn shown(&mut self, key: ShaderKey, sources: &ShaderSources) -> &Result<Shown, TemplateError> {
        let fresh = self
            .cached
            .as_ref()
            .is_some_and(|c| c.key == key && &c.sources == sources);
        if !fresh {
            let shown = sources.compose(&key).and_then(|composed| {
                let general = sources.compose(&ShaderKey::general())?.source;
                Ok(Shown {
                    composed,
                    globals_lines: sources.globals.lines().count(),
                    general_lines: general.lines().count(),
                    general_bytes: general.len(),
                })
            });
            self.cached = Some(Cached {
                key,
                sources: sources.clone(),
                shown,
            });
        }
        &self.cached.as_ref().expect("just filled").shown
    }

    /// The tool's tab: `key` is the scene's key, `target` its format and samples.
    pub fn ui(&mut self, ui: &mut egui::Ui, key: ShaderKey, sources: &ShaderSources, target: &str) {
        let words = describe(&key);
        let mut wrap = self.wrap;
        let shown = self.shown(key, sources);
        ui.label(format!("Pipeline key: {}", words.join(" · ")));
        ui.label(format!("Target: {target}"));
        ui.checkbox(&mut wrap, "Wrap long lines")
            .on_hover_text("Off: lines run on, and the code scrolls sideways");
        match shown {
            Err(e) => {
                ui.colored_label(egui::Color32::from_rgb(240, 90, 80), e.to_string());
            }
            Ok(s) => code_ui(ui, s, key.mode, wrap),
        }
        self.wrap = wrap;
    }
}

fn code_ui(ui: &mut egui::Ui, s: &Shown, mode: ShaderMode, wrap: bool) {
    let lines = s.composed.source.lines().count();
    let bytes = s.composed.source.len();
    let left_out: usize = s
        .composed
        .segments
        .iter()
        .filter(|g| !g.kept)
        .map(|g| g.lines)
        .sum();
    ui.label(format!(
        "{lines} lines, {:.1} KiB; the general shader: {} lines, {:.1} KiB ({:.0}% of it). \
         {left_out} template lines left out.",
        bytes as f64 / 1024.0,
        s.general_lines,
        s.general_bytes as f64 / 1024.0,
        100.0 * bytes as f64 / s.general_bytes.max(1) as f64,
    ));
    if mode != ShaderMode::Specialized {
        ui.label("Counts and switches are read at run time in this mode, not literals.");
    }
    ui.separator();
    // A code line: wrapped at the window's edge, or running on (then the bars always show,
    // so the way sideways can be seen).
    let line = |text: egui::RichText| {
        if wrap {
            egui::Label::new(text).wrap()
        } else {
            egui::Label::new(text).extend()
        }
    };
    let bars = if wrap {
        egui::scroll_area::ScrollBarVisibility::VisibleWhenNeeded
    } else {
        egui::scroll_area::ScrollBarVisibility::AlwaysVisible
    };
    egui::ScrollArea::new([!wrap, true])
        .auto_shrink([false, false])
        .scroll_bar_visibility(bars)
        .show(ui, |ui| {
            ui.label(
                egui::RichText::new(format!(
                    "// globals.wgsl ({} lines, prepended)",
                    s.globals_lines
                ))
                .monospace()
                .weak(),
            );
            for (i, seg) in s.composed.segments.iter().enumerate() {
                let text = seg.text.trim_end_matches('\n');
                if seg.kept {
                    ui.add(line(egui::RichText::new(text).monospace()));
                } else {
                    let why = seg
                        .condition
                        .as_deref()
                        .map_or_else(String::new, compose::reason);
                    let last = seg.first_line + seg.lines - 1;
                    let title = if seg.lines == 1 {
                        format!("… 1 line left out (lighting.wgsl {last}): {why}")
                    } else {
                        format!(
                            "… {} lines left out (lighting.wgsl {}-{last}): {why}",
                            seg.lines, seg.first_line
                        )
                    };
                    egui::CollapsingHeader::new(egui::RichText::new(title).weak().italics())
                        .id_salt(("left out", i, seg.first_line))
                        .default_open(false)
                        .show(ui, |ui| {
                            ui.add(line(egui::RichText::new(text).monospace().weak()));
                        });
                }
            }
        });
}
