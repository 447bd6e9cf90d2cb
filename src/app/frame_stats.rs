//! Frame timing for `--stats`: frame work and the intervals between frames.

// std's clock does not exist in a browser: the platform's is std's on native.
use super::platform::clock::Instant;

/// How often a throttled studio draws (`Studio::frames_throttled`: while the GA runs as
/// fast as it can, the window redraws only this often).
pub const THROTTLED_FRAME: std::time::Duration = std::time::Duration::from_millis(500);

/// Frame times and intervals of the studio's frames.
#[derive(Debug, Default)]
pub struct FrameStats {
    /// Frame times in seconds (for `--stats`).
    pub frame_times: Vec<f32>,
    frames_seen: u64,
    frame_intervals: Vec<f32>,
    last_interval: Option<f32>,
    last_frame: Option<Instant>,
}

impl FrameStats {
    /// Starts a frame: returns the seconds since the last one (0 for the first).
    pub fn tick(&mut self) -> f32 {
        let now = Instant::now();
        let dt = self
            .last_frame
            .map_or(0.0, |t| now.duration_since(t).as_secs_f32());
        self.last_interval = self.last_frame.map(|_| dt);
        self.last_frame = Some(now);
        dt
    }

    /// Records a frame time (seconds).
    pub fn record(&mut self, secs: f32) {
        self.frames_seen += 1;
        // The first frames compile shaders and build font atlases: not steady state.
        if self.frames_seen > 3 && self.frame_times.len() < 1_000_000 {
            self.frame_times.push(secs);
            if let Some(dt) = self.last_interval {
                self.frame_intervals.push(dt);
            }
        }
    }

    /// `frames: N, p50 X ms, p99 Y ms` of the recorded frame times.
    pub fn line(&self) -> String {
        let (p50, p99) = percentiles(&self.frame_times);
        let (i50, i99) = percentiles(&self.frame_intervals);
        format!(
            "frames: {}, p50 {:.1} ms, p99 {:.1} ms (frame work); interval p50 {:.1} ms, p99 {:.1} ms",
            self.frame_times.len(),
            p50,
            p99,
            i50,
            i99
        )
    }
}

/// p50 and p99 of `v` (seconds) in milliseconds.
fn percentiles(v: &[f32]) -> (f64, f64) {
    let mut v = v.to_vec();
    v.sort_by(f32::total_cmp);
    let q = |p: f64| -> f64 {
        if v.is_empty() {
            return 0.0;
        }
        let i = ((v.len() - 1) as f64 * p).round() as usize;
        v[i] as f64 * 1000.0
    };
    (q(0.5), q(0.99))
}
