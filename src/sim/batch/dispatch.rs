//! The code paths ([`Path`]: which instruction set, detected at run time) and the kernel
//! compiled once per path: `drive` picks the `#[target_feature]` copy the caller checked is
//! available.

use super::feed::{Feed, Job};
use super::lanes::{any, Ctx, Lanes};

/// A code path of the batch evaluator: which instruction set its kernel is compiled for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Path {
    /// AVX-512 (F, DQ, VL, BW): 16 trials, two 8-lane f64 registers per value (with the
    /// previous kernel, on an Intel Xeon: 1.16x scalar at 8, 1.45x at 16, 1.17x at 32; this
    /// kernel is not measured on AVX-512); 64-bit multiplies in one instruction.
    Avx512,
    /// AVX2: 16 trials, four 4-lane f64 registers per value (measured on an AMD EPYC,
    /// Zen 3: 1.51x scalar at 8 trials, 1.71x at 16, 1.47x at 32; its 64-bit multiplies for
    /// the random draws are emulated).
    Avx2,
    /// No instruction set beyond the target's baseline (SSE2 on x86-64): 4 trials (8 ran
    /// slower).
    Portable,
}

impl Path {
    /// Every path, fastest first.
    pub const ALL: [Path; 3] = [Path::Avx512, Path::Avx2, Path::Portable];

    /// Lower-case name, as `HEXEVO_SIMD` takes it.
    pub fn name(self) -> &'static str {
        match self {
            Path::Avx512 => "avx512",
            Path::Avx2 => "avx2",
            Path::Portable => "portable",
        }
    }

    /// The path named `name` (`avx512`, `avx2`, `portable`).
    pub fn parse(name: &str) -> Option<Path> {
        Path::ALL.into_iter().find(|p| p.name() == name)
    }

    /// Trials stepped at once.
    pub fn lanes(self) -> usize {
        match self {
            Path::Avx512 | Path::Avx2 => 16,
            Path::Portable => 4,
        }
    }

    /// The width of the vector registers its kernel is compiled for: 512 (AVX-512), 256
    /// (AVX2), 128 for the portable path on x86-64 (SSE2), aarch64 (NEON) and WebAssembly
    /// with SIMD128 (the page's build), else 64 (no vector registers assumed).
    pub fn vector_bits(self) -> u32 {
        match self {
            Path::Avx512 => 512,
            Path::Avx2 => 256,
            Path::Portable
                if cfg!(any(
                    target_arch = "x86_64",
                    target_arch = "aarch64",
                    all(target_arch = "wasm32", target_feature = "simd128")
                )) =>
            {
                128
            }
            Path::Portable => 64,
        }
    }

    /// The CPU features the path needs, as `is_x86_feature_detected!` names them.
    pub fn features(self) -> &'static [&'static str] {
        match self {
            Path::Avx512 => &["avx512f", "avx512dq", "avx512vl", "avx512bw"],
            Path::Avx2 => &["avx2"],
            Path::Portable => &[],
        }
    }

    /// Whether this CPU can run the path.
    pub fn available(self) -> bool {
        match self {
            Path::Portable => true,
            #[cfg(target_arch = "x86_64")]
            Path::Avx512 => {
                is_x86_feature_detected!("avx512f")
                    && is_x86_feature_detected!("avx512dq")
                    && is_x86_feature_detected!("avx512vl")
                    && is_x86_feature_detected!("avx512bw")
            }
            #[cfg(target_arch = "x86_64")]
            Path::Avx2 => is_x86_feature_detected!("avx2"),
            #[cfg(not(target_arch = "x86_64"))]
            _ => false,
        }
    }

    /// The fastest path this CPU runs.
    pub fn best() -> Path {
        Path::ALL
            .into_iter()
            .find(|p| p.available())
            .unwrap_or(Path::Portable)
    }
}

impl std::fmt::Display for Path {
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        f.write_str(self.name())
    }
}

/// Runs the kernel compiled for `path` (which the caller checked is available).
pub(super) fn drive(ctx: &Ctx, jobs: &[Job], feed: &mut dyn Feed, path: Path) {
    match path {
        #[cfg(target_arch = "x86_64")]
        // SAFETY: callers run only paths whose CPU features `Path::available` detected.
        Path::Avx512 => unsafe { drive_avx512(ctx, jobs, feed) },
        #[cfg(target_arch = "x86_64")]
        // SAFETY: as above.
        Path::Avx2 => unsafe { drive_avx2(ctx, jobs, feed) },
        _ => drive_lanes::<4>(ctx, jobs, feed),
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx512dq,avx512vl,avx512bw")]
fn drive_avx512(ctx: &Ctx, jobs: &[Job], feed: &mut dyn Feed) {
    drive_lanes::<16>(ctx, jobs, feed)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn drive_avx2(ctx: &Ctx, jobs: &[Job], feed: &mut dyn Feed) {
    drive_lanes::<16>(ctx, jobs, feed)
}

/// The batch loop: fill every lane, step them all, hand in finished trials and refill.
#[inline(always)]
fn drive_lanes<const W: usize>(c: &Ctx, jobs: &[Job], feed: &mut dyn Feed) {
    let mut lanes = Lanes::<W>::new(c.env.blocks.len());
    for l in 0..W {
        lanes.fill(l, c, jobs, feed);
    }
    while any(&lanes.live) {
        let finished = lanes.step(c);
        if any(&finished) {
            for (l, &f) in finished.iter().enumerate() {
                if f {
                    feed.done(lanes.job[l], lanes.outcome(l, c.world));
                    lanes.fill(l, c, jobs, feed);
                }
            }
        }
    }
}
