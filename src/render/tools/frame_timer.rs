//! Times frames without waiting for them: two timestamps around a frame's GPU work, read
//! back on a later frame once the GPU is done (the editor's overlay, the smoke run).
//!
//! [`FrameTimer::begin`] is submitted before the frame's work and [`FrameTimer::end`] after
//! it, each as an empty compute pass that writes one timestamp, so the span covers every pass
//! of the frame on the queue, however the renderer splits it. One frame is timed at a time:
//! while a reading is on its way, frames go untimed. Where the device has no timestamp
//! queries the reading is the wall time from the frame's submission to the queue's report
//! that the work is done.

use std::sync::atomic::{AtomicU8, Ordering};
use std::sync::{Arc, Mutex};
use std::time::{Duration, Instant};

use eframe::egui_wgpu::wgpu;

/// One frame's measured cost.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FrameTime {
    /// Between the two timestamps (None without timestamp queries).
    pub gpu: Option<Duration>,
    /// From the submission of the frame to the queue's report that it is done.
    pub wall: Duration,
}

impl FrameTime {
    /// The best measure there is: the GPU time where known, else the wall time.
    #[must_use]
    pub fn scene(&self) -> Duration {
        self.gpu.unwrap_or(self.wall)
    }
}

/// Two timestamp queries and the buffers that bring them back.
#[derive(Debug)]
pub(crate) struct Stamps {
    pub set: wgpu::QuerySet,
    resolve: wgpu::Buffer,
    pub read: wgpu::Buffer,
    pub period_ns: f64,
}

impl Stamps {
    /// The queries, or None when the device has no timestamp queries.
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Option<Self> {
        if !device.features().contains(wgpu::Features::TIMESTAMP_QUERY) {
            return None;
        }
        let buffer = |label, usage| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: 16,
                usage,
                mapped_at_creation: false,
            })
        };
        Some(Self {
            set: device.create_query_set(&wgpu::QuerySetDescriptor {
                label: Some("lightlab timestamps"),
                ty: wgpu::QueryType::Timestamp,
                count: 2,
            }),
            resolve: buffer(
                "lightlab timestamp resolve",
                wgpu::BufferUsages::QUERY_RESOLVE | wgpu::BufferUsages::COPY_SRC,
            ),
            read: buffer(
                "lightlab timestamp read",
                wgpu::BufferUsages::COPY_DST | wgpu::BufferUsages::MAP_READ,
            ),
            period_ns: f64::from(queue.get_timestamp_period()),
        })
    }

    /// Copies both timestamps into the mappable buffer.
    pub fn resolve(&self, encoder: &mut wgpu::CommandEncoder) {
        encoder.resolve_query_set(&self.set, 0..2, &self.resolve, 0);
        encoder.copy_buffer_to_buffer(&self.resolve, 0, &self.read, 0, 16);
    }
}

struct Pending {
    submitted: Instant,
    done: Arc<Mutex<Option<Instant>>>,
    /// 0 while the timestamps are on their way, 1 when mapped, 2 when the mapping failed.
    mapped: Arc<AtomicU8>,
}

/// A timer of whole frames that never blocks.
pub struct FrameTimer {
    device: wgpu::Device,
    queue: wgpu::Queue,
    stamps: Option<Stamps>,
    pending: Option<Pending>,
    /// The frame being timed: when its work began to be submitted.
    timing: Option<Instant>,
}

impl std::fmt::Debug for FrameTimer {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FrameTimer")
            .field("timestamps", &self.stamps.is_some())
            .field("pending", &self.pending.is_some())
            .finish_non_exhaustive()
    }
}

impl FrameTimer {
    /// A timer on `device` (timestamps where it has the feature).
    #[must_use]
    pub fn new(device: &wgpu::Device, queue: &wgpu::Queue) -> Self {
        let stamps = Stamps::new(device, queue);
        Self {
            device: device.clone(),
            queue: queue.clone(),
            stamps,
            pending: None,
            timing: None,
        }
    }

    /// Whether readings are GPU timestamps (else wall times).
    #[must_use]
    pub fn has_timestamps(&self) -> bool {
        self.stamps.is_some()
    }

    /// Whether a reading is on its way.
    #[must_use]
    pub fn pending(&self) -> bool {
        self.pending.is_some()
    }

    fn stamp_pass(&self, index: u32, resolve: bool) {
        let mut encoder = self
            .device
            .create_command_encoder(&wgpu::CommandEncoderDescriptor {
                label: Some("lightlab frame timestamp"),
            });
        if let Some(s) = &self.stamps {
            drop(encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("lightlab frame timestamp"),
                timestamp_writes: Some(wgpu::ComputePassTimestampWrites {
                    query_set: &s.set,
                    beginning_of_pass_write_index: Some(index),
                    end_of_pass_write_index: None,
                }),
            }));
            if resolve {
                s.resolve(&mut encoder);
            }
        }
        self.queue.submit([encoder.finish()]);
    }

    /// Call before submitting a frame's work: starts timing it unless a reading is pending.
    pub fn begin(&mut self) {
        if self.pending.is_some() {
            self.timing = None;
            return;
        }
        self.timing = Some(Instant::now());
        if self.stamps.is_some() {
            self.stamp_pass(0, false);
        }
    }

    /// Call after submitting the frame's work.
    pub fn end(&mut self) {
        let Some(submitted) = self.timing.take() else {
            return;
        };
        if self.stamps.is_some() {
            self.stamp_pass(1, true);
        }
        let done = Arc::new(Mutex::new(None));
        let flag = Arc::clone(&done);
        self.queue.on_submitted_work_done(move || {
            if let Ok(mut d) = flag.lock() {
                *d = Some(Instant::now());
            }
        });
        let mapped = Arc::new(AtomicU8::new(u8::from(self.stamps.is_none())));
        if let Some(s) = &self.stamps {
            let m = Arc::clone(&mapped);
            s.read.slice(..).map_async(wgpu::MapMode::Read, move |r| {
                m.store(if r.is_ok() { 1 } else { 2 }, Ordering::Release);
            });
        }
        self.pending = Some(Pending {
            submitted,
            done,
            mapped,
        });
    }

    /// Checks (without waiting) whether the timed frame is done; returns its time once.
    pub fn poll(&mut self) -> Option<FrameTime> {
        let pending = self.pending.as_ref()?;
        let _ = self.device.poll(wgpu::PollType::Poll);
        let done = (*pending.done.lock().ok()?)?;
        let mapped = pending.mapped.load(Ordering::Acquire);
        if mapped == 0 {
            return None;
        }
        let wall = done.saturating_duration_since(pending.submitted);
        let gpu = self.stamps.as_ref().filter(|_| mapped == 1).and_then(|s| {
            let ticks = s.read.get_mapped_range(..).ok().map(|bytes| {
                let t: &[u64] = bytemuck::cast_slice(&bytes);
                t[1].saturating_sub(t[0])
            });
            s.read.unmap();
            ticks.map(|t| Duration::from_nanos((t as f64 * s.period_ns) as u64))
        });
        self.pending = None;
        Some(FrameTime { gpu, wall })
    }
}
