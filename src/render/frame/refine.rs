//! Idle refinement as a renderer draws it: each jittered sample through the scene pass, folded
//! into the mean by the accumulation pass (`passes::accumulate`), the mean through the output
//! pass.

use eframe::egui_wgpu::wgpu;

use super::Renderer;
use crate::render::device::target::{RenderTarget, TargetKind};
use crate::render::device::warmer::{output_key, pot};
use crate::render::error::RenderError;
use crate::render::passes::accumulate::{Params, Refinement, jitter, jitter_transform};
use crate::render::passes::fullscreen_pass;
use crate::render::passes::scene::{self as scene_pass, FrameInfo, Shape};
use crate::render::visibility::View;
use crate::scene::{Output, Scene};

impl Renderer {
    /// Draws refinement sample `k` (0-based, below n²) of `scene` on an n×n grid, folds it
    /// into the mean of samples 0..k and, with `show`, writes the mean's picture into
    /// `target` (a display target of the same size); submits.
    pub fn refine(
        &mut self,
        scene: &Scene,
        target: &RenderTarget,
        (k, n): (u32, u32),
        show: bool,
    ) -> Result<FrameInfo, RenderError> {
        if target.kind != TargetKind::Display {
            return Err(RenderError::WrongTarget(
                "refinement writes a display target".into(),
            ));
        }
        let s = scene.sanitized();
        self.missing.clear();
        self.pot = pot(target);
        if show {
            self.output_ready(&s, (TargetKind::Float, 1))?;
        }
        let (w, h) = (target.width, target.height);
        if !self.refinement.as_ref().is_some_and(|r| r.fits(w, h)) {
            self.refinement = Some(Refinement::new(&self.res, w, h));
        }
        let srgb = s.render.output.is_srgb();
        let aspect = f64::from(w) / f64::from(h);
        let tile = jitter_transform(jitter(k, n), w, h);
        self.lod_bias = -(n.max(1) as f32).log2();
        let plan = self.prepare(
            &s,
            Shape {
                format: TargetKind::Half.format(srgb),
                samples: 1,
                additive: false,
            },
            &View::new(&s, aspect, tile),
        );
        self.lod_bias = 0.0;
        let plan = plan?;
        let Some(r) = &self.refinement else {
            return Err(RenderError::NoFrame);
        };
        let params = Params {
            weight: 1.0 / (k + 1) as f32,
            clamp01: u32::from(!s.render.output.is_linear()),
            pad: [0.0; 2],
        };
        self.res
            .queue
            .write_buffer(&r.params, 0, bytemuck::bytes_of(&params));
        let mut encoder = self
            .res
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("lightlab refinement"),
            });
        let mut pass = scene_pass::begin(&mut encoder, &r.frame, srgb, s.background, None);
        scene_pass::record(&mut pass, &plan, &self.frame, &self.res.vertices, true);
        drop(pass);
        let into = (k % 2) as usize;
        fullscreen_pass(
            &mut encoder,
            "lightlab accumulate pass",
            &r.means[into].view,
            (&r.pipeline, &r.groups[into]),
            None,
        );
        if show {
            r.outputs[into].encode(
                &self.res,
                &mut encoder,
                target,
                &s.render.output,
                self.linear.clip_overlay,
            );
            self.drawn
                .insert(output_key(&s.render.output, TargetKind::Float, self.pot));
        }
        self.res.queue.submit([encoder.finish()]);
        Ok(plan.info)
    }

    /// The mean of the refinement samples drawn so far, RGBA f32 (the light before the
    /// output pass; clamped per sample at Clamp and 0 EV), after sample `k`.
    pub fn refined_light(&self, k: u32) -> Result<Vec<[f32; 4]>, RenderError> {
        let r = self.refinement.as_ref().ok_or(RenderError::NoFrame)?;
        r.means[(k % 2) as usize].read_f32(&self.res.device, &self.res.queue)
    }

    /// Draws the picture of the refinement mean after sample `k` through the output pass of
    /// `out` into `target` (a float target: the picture a 16-bit PNG holds) and submits.
    pub fn refined_picture_into(
        &self,
        k: u32,
        target: &RenderTarget,
        out: &Output,
    ) -> Result<(), RenderError> {
        let r = self.refinement.as_ref().ok_or(RenderError::NoFrame)?;
        r.outputs[(k % 2) as usize].draw(&self.res, target, out);
        Ok(())
    }
}
