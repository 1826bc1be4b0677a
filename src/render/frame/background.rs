//! The background builder as a renderer uses it (the builder: `device::background`).

use std::sync::Arc;

use super::Renderer;
use crate::render::device::pipeline::PipelineKey;
use crate::render::device::target::RenderTarget;
use crate::render::device::warmer::Warmer;
use crate::render::shaders::compose::ShaderKey;

impl Renderer {
    /// Builds pipelines on a worker thread from now on; `wake` is called when one is ready.
    pub fn build_in_background(&mut self, wake: Option<Arc<dyn Fn() + Send + Sync>>) {
        self.background_builds = true;
        self.res.textures().set_wake(wake.clone());
        self.res.background().wake = wake;
    }

    /// Whether builds (or warmed pipelines) finished since the last call (the frame on
    /// screen may have been drawn with the general shader: draw it again).
    pub fn take_background_ready(&mut self) -> bool {
        self.res.collect_background();
        let warmed = self.res.warmer().as_ref().map_or(0, Warmer::take_finished);
        std::mem::take(&mut self.res.background().ready) + warmed > 0
    }

    /// Whether no build is queued or running, and nothing is being made ready to draw.
    #[must_use]
    pub fn background_idle(&self) -> bool {
        self.res.collect_background();
        self.res.background().queued.is_empty()
            && self.res.warmer().as_ref().is_none_or(Warmer::idle)
    }

    /// Pipelines built in the background so far.
    #[must_use]
    pub fn background_built(&self) -> usize {
        self.res.background().built
    }

    /// Queues the general pipelines a viewport into `target` falls back on (its sample count
    /// and MSAA 1, opaque and additive, both outputs), so the first structural edit, gesture
    /// or change of output already has them.
    pub fn prewarm_general(&mut self, target: &RenderTarget) {
        if !self.background_builds {
            return;
        }
        for (samples, srgb) in [
            (target.samples, false),
            (target.samples, true),
            (1, false),
            (1, true),
        ] {
            // Where a warmer works the viewport's stand-in is single-sampled only.
            if samples != 1 && self.res.warms() {
                continue;
            }
            for additive in [false, true] {
                let key = PipelineKey {
                    shader: ShaderKey {
                        probe: self.probe,
                        ..ShaderKey::general()
                    },
                    format: target.format(srgb),
                    samples,
                    additive,
                };
                // A key that fails here is built (and reported) by the frame that needs it.
                let _ = self.res.lighting_or_queue(&key, None);
            }
        }
    }
}
