//! A window's frames as the X server sees them: the probe the window test times the editor
//! with, from outside the program. The editor cannot time a stall it is stuck in (a frame
//! blocked in the driver, a present that waits behind a compile); the server notes each
//! frame that reaches the window (the DAMAGE extension), and this probe, in the test's
//! process, stamps each one on arrival.

use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant, SystemTime};

use x11rb::connection::Connection;
use x11rb::protocol::Event;
use x11rb::protocol::damage::{ConnectionExt as _, ReportLevel};
use x11rb::protocol::xproto::{AtomEnum, ConnectionExt as _, Window};

/// The probe's thread: it finds the window, then stamps its frames until stopped.
pub struct FrameProbe {
    stop: Arc<AtomicBool>,
    thread: std::thread::JoinHandle<Result<Vec<f64>, String>>,
}

/// Now, in seconds since the Unix epoch (the clock the editor stamps its actions with).
pub fn unix_now() -> f64 {
    SystemTime::now()
        .duration_since(SystemTime::UNIX_EPOCH)
        .map_or(0.0, |d| d.as_secs_f64())
}

impl FrameProbe {
    /// Watches the first window of `display` whose name contains `name` (waiting for it to
    /// appear for at most `wait`).
    pub fn start(display: &str, name: &str, wait: Duration) -> Self {
        let stop = Arc::new(AtomicBool::new(false));
        let stopped = Arc::clone(&stop);
        let (display, name) = (display.to_owned(), name.to_owned());
        let thread = std::thread::spawn(move || watch(&display, &name, wait, &stopped));
        Self { stop, thread }
    }

    /// Stops and returns the frames' arrival times (seconds since the epoch), or why none
    /// could be watched.
    pub fn finish(self) -> Result<Vec<f64>, String> {
        self.stop.store(true, Ordering::Relaxed);
        self.thread
            .join()
            .unwrap_or_else(|_| Err("the probe's thread panicked".to_owned()))
    }
}

fn watch(display: &str, name: &str, wait: Duration, stop: &AtomicBool) -> Result<Vec<f64>, String> {
    let (conn, screen) = x11rb::connect(Some(display)).map_err(|e| format!("{display}: {e}"))?;
    let root = conn.setup().roots[screen].root;
    let start = Instant::now();
    let window = loop {
        if let Some(w) = find(&conn, root, name) {
            break w;
        }
        if start.elapsed() > wait || stop.load(Ordering::Relaxed) {
            return Err(format!("no window named like {name:?} on {display}"));
        }
        std::thread::sleep(Duration::from_millis(20));
    };
    let err = |e: &dyn std::fmt::Display| format!("DAMAGE: {e}");
    conn.damage_query_version(1, 1)
        .map_err(|e| err(&e))?
        .reply()
        .map_err(|e| err(&e))?;
    let damage = conn.generate_id().map_err(|e| err(&e))?;
    conn.damage_create(damage, window, ReportLevel::NON_EMPTY)
        .map_err(|e| err(&e))?;
    conn.flush().map_err(|e| err(&e))?;
    let mut frames = Vec::new();
    while !stop.load(Ordering::Relaxed) {
        match conn.poll_for_event() {
            Ok(Some(Event::DamageNotify(_))) => {
                frames.push(unix_now());
                // Empty again: the next frame reports anew.
                let _ = conn.damage_subtract(damage, 0u32, 0u32);
                let _ = conn.flush();
            }
            Ok(Some(_)) => {}
            Ok(None) => std::thread::sleep(Duration::from_millis(1)),
            // The window (or the server) went away: the run is over.
            Err(_) => break,
        }
    }
    Ok(frames)
}

/// The first window under `w` whose WM_NAME contains `name`.
fn find(conn: &impl Connection, w: Window, name: &str) -> Option<Window> {
    let title = conn
        .get_property(false, w, AtomEnum::WM_NAME, AtomEnum::ANY, 0, 256)
        .ok()?
        .reply()
        .ok()
        .map(|p| String::from_utf8_lossy(&p.value).into_owned());
    if title.is_some_and(|t| t.contains(name)) {
        return Some(w);
    }
    let children = conn.query_tree(w).ok()?.reply().ok()?.children;
    children.into_iter().find_map(|c| find(conn, c, name))
}

/// The gaps between consecutive frames (milliseconds) whose later frame lies in
/// `(from, to]`: the gap spanning `from` counts as after it.
pub fn gaps_in(frames: &[f64], from: f64, to: f64) -> Vec<f64> {
    frames
        .windows(2)
        .filter(|w| w[1] > from && w[1] <= to)
        .map(|w| (w[1] - w[0]) * 1e3)
        .collect()
}

/// The median of `xs` (0 for none).
pub fn median(xs: &[f64]) -> f64 {
    let mut v = xs.to_vec();
    v.sort_by(f64::total_cmp);
    v.get(v.len() / 2).copied().unwrap_or(0.0)
}
