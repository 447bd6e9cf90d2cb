//! Closed axis-aligned squares and the few exact tests the simulation needs.

use glam::DVec2;

/// An axis-aligned block as placed in one trial (a closed square).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Block {
    /// Centre.
    pub center: DVec2,
    /// Minimum corner.
    pub min: DVec2,
    /// Maximum corner.
    pub max: DVec2,
}

impl Block {
    /// The square of side `size` centred on `center`.
    #[inline]
    pub fn new(center: DVec2, size: f64) -> Self {
        let h = DVec2::splat(size * 0.5);
        Self {
            center,
            min: center - h,
            max: center + h,
        }
    }

    /// Squared distance from `p` to the closed square (0 inside or on the boundary).
    #[inline]
    pub fn dist_sq(&self, p: DVec2) -> f64 {
        let d = (self.min - p).max(p - self.max).max(DVec2::ZERO);
        d.length_squared()
    }

    /// Whether the closed segment `a -> a + d` touches the closed square (slab method).
    #[inline]
    pub fn touches_segment(&self, a: DVec2, d: DVec2) -> bool {
        let (mut t0, mut t1) = (0.0f64, 1.0f64);
        for axis in 0..2 {
            let (o, v, lo, hi) = (a[axis], d[axis], self.min[axis], self.max[axis]);
            if v == 0.0 {
                if o < lo || o > hi {
                    return false;
                }
            } else {
                let inv = 1.0 / v;
                let (mut ta, mut tb) = ((lo - o) * inv, (hi - o) * inv);
                if ta > tb {
                    std::mem::swap(&mut ta, &mut tb);
                }
                t0 = t0.max(ta);
                t1 = t1.min(tb);
                if t0 > t1 {
                    return false;
                }
            }
        }
        true
    }
}

/// Rotates robot-frame vector `v` by the heading given as `(cos, sin)`.
#[inline]
pub fn rotate(h: DVec2, v: DVec2) -> DVec2 {
    DVec2::new(h.x * v.x - h.y * v.y, h.y * v.x + h.x * v.y)
}

/// Distance between two closed axis-aligned rectangles given by corners (0 if they meet).
pub fn rect_rect_dist_sq(amin: DVec2, amax: DVec2, bmin: DVec2, bmax: DVec2) -> f64 {
    let d = (amin - bmax).max(bmin - amax).max(DVec2::ZERO);
    d.length_squared()
}

/// Wraps a heading into `[0, 360)` (docs/model.md, "Colony and coordinates"; `rem_euclid` can return 360).
#[inline]
pub fn wrap_deg(h: f64) -> f64 {
    // Fast paths for the common one-step cases, bit-identical to `rem_euclid` there:
    // h - 360 is exact on [360, 720) (Sterbenz), and rem_euclid itself adds 360 on [-360, 0).
    if (0.0..360.0).contains(&h) {
        return h;
    }
    let h = if (360.0..720.0).contains(&h) {
        h - 360.0
    } else if (-360.0..0.0).contains(&h) {
        h + 360.0
    } else {
        h.rem_euclid(360.0)
    };
    if h >= 360.0 {
        0.0
    } else {
        h
    }
}

/// `(sin, cos)` of an angle in degrees, in pure Rust so results are the same on every
/// platform (libm's may differ between C libraries), exact at multiples of 90 degrees, and
/// about 3x cheaper than `f64::sin_cos`.
///
/// The angle is wrapped into `[0, 360)` and reduced exactly to `r` in `[-45, 45]` around the
/// nearest quadrant (each subtraction is exact by Sterbenz's lemma); fdlibm's kernels then
/// evaluate sin and cos of `r` in radians (error below 1 ulp on `|x| <= pi/4`).
#[inline]
pub fn sin_cos_deg(deg: f64) -> (f64, f64) {
    sin_cos_wrapped(wrap_deg(deg))
}

/// [`sin_cos_deg`] of an angle already wrapped into `[0, 360)`.
#[inline(always)]
pub fn sin_cos_wrapped(h: f64) -> (f64, f64) {
    let (q, sin, cos) = sin_cos_reduced(h);
    match q & 3 {
        0 => (sin, cos),
        1 => (cos, -sin),
        2 => (-sin, -cos),
        _ => (-cos, sin),
    }
}

/// The quadrant `q` of `h` in `[0, 360)` and `(sin, cos)` of the remainder `r` in
/// `[-45, 45]`: the branch-free part of [`sin_cos_wrapped`], which the batch evaluator
/// (`crate::sim::batch`) runs in SIMD lanes, mapping the quadrant with selects.
#[inline(always)]
pub(crate) fn sin_cos_reduced(h: f64) -> (i32, f64, f64) {
    // h >= 0, so truncation rounds to the nearest quadrant (one instruction, where
    // `f64::round` is a libm call on baseline x86-64). For h in [0, 360), or NaN, v is in
    // [0.5, 4.5) or NaN: the clamp into [0, 8] changes no such v and takes NaN to 0, as
    // `v as i32` does, so q is `v as i32`; the unchecked conversion then vectorizes, where
    // the saturating `as` is one scalar conversion per lane.
    let v = h * (1.0 / 90.0) + 0.5;
    let v = if v > 0.0 { v } else { 0.0 };
    let v = if v < 8.0 { v } else { 8.0 };
    // SAFETY: v is in [0, 8] (not NaN), so its truncation fits an i32.
    let q = unsafe { v.to_int_unchecked::<i32>() };
    let x = (h - 90.0 * q as f64) * (std::f64::consts::PI / 180.0);
    let z = x * x;
    const S: [f64; 6] = [
        -1.666_666_666_666_663_2e-1,
        8.333_333_333_322_49e-3,
        -1.984_126_982_985_795e-4,
        2.755_731_370_707_006_8e-6,
        -2.505_076_025_340_686_3e-8,
        1.589_690_995_211_55e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_66e-2,
        -1.388_888_888_887_411e-3,
        2.480_158_728_947_673e-5,
        -2.755_731_435_139_066_3e-7,
        2.087_572_321_298_175e-9,
        -1.135_964_755_778_819_5e-11,
    ];
    // Estrin's scheme: a shallower dependency chain than Horner's for the same polynomial.
    let z2 = z * z;
    let z4 = z2 * z2;
    let ps = (S[0] + z * S[1]) + z2 * (S[2] + z * S[3]) + z4 * (S[4] + z * S[5]);
    let pc = (C[0] + z * C[1]) + z2 * (C[2] + z * C[3]) + z4 * (C[4] + z * C[5]);
    let sin = x + x * z * ps;
    // fdlibm's cos kernel: 1 - (hz - (z^2 pc)) keeps the error below 1 ulp.
    let hz = 0.5 * z;
    let w = 1.0 - hz;
    let cos = w + (((1.0 - w) - hz) + z2 * pc);
    (q, sin, cos)
}

#[cfg(test)]
mod tests {
    #[test]
    fn sin_cos_deg_is_accurate_and_exact_at_quadrants() {
        assert_eq!(super::sin_cos_deg(0.0), (0.0, 1.0));
        assert_eq!(super::sin_cos_deg(90.0), (1.0, 0.0));
        assert_eq!(super::sin_cos_deg(180.0), (0.0, -1.0));
        assert_eq!(super::sin_cos_deg(270.0), (-1.0, 0.0));
        assert_eq!(super::sin_cos_deg(-90.0), (-1.0, 0.0));
        let s = crate::sim::rng::Stream::new(5, crate::sim::rng::Purpose::Evaluation);
        for i in 0..100_000 {
            let d = s.uniform(i, -400.0, 800.0);
            let (sn, cs) = super::sin_cos_deg(d);
            // libm's own degrees-to-radians rounding on [0, 2 pi) is up to 4.4e-16.
            let (sr, cr) = super::wrap_deg(d).to_radians().sin_cos();
            assert!(
                (sn - sr).abs() < 1e-15 && (cs - cr).abs() < 1e-15,
                "{d}: {sn} {sr} {cs} {cr}"
            );
        }
    }

    use super::*;

    #[test]
    fn the_clamped_quadrant_is_the_saturating_conversion() {
        // sin_cos_reduced's unchecked conversion equals `as i32` on its whole domain.
        let s = crate::sim::rng::Stream::new(4, crate::sim::rng::Purpose::Evaluation);
        let edges = (0..=4).flat_map(|k| {
            let e = 90.0 * k as f64 - 45.0;
            [e, e.next_up(), e.next_down()]
        });
        let hs = (0..200_000).map(|i| s.uniform(i, 0.0, 360.0));
        for h in hs.chain(edges).chain([0.0, 360f64.next_down(), f64::NAN]) {
            if !(h.is_nan() || (0.0..360.0).contains(&h)) {
                continue;
            }
            assert_eq!(sin_cos_reduced(h).0, (h * (1.0 / 90.0) + 0.5) as i32, "{h}");
        }
    }

    #[test]
    fn fast_wrap_equals_rem_euclid() {
        let s = crate::sim::rng::Stream::new(3, crate::sim::rng::Purpose::Evaluation);
        for i in 0..200_000 {
            let h = s.uniform(i, -800.0, 800.0) * if i % 7 == 0 { 1e-13 } else { 1.0 };
            let slow = {
                let r = h.rem_euclid(360.0);
                if r >= 360.0 {
                    0.0
                } else {
                    r
                }
            };
            assert_eq!(wrap_deg(h).to_bits(), slow.to_bits(), "{h}");
        }
    }

    #[test]
    fn wrap_keeps_headings_in_range() {
        for h in [-1e-15, -0.0, 0.0, 359.999, 360.0, 720.5, -360.0, -725.0] {
            let w = wrap_deg(h);
            assert!((0.0..360.0).contains(&w), "{h} -> {w}");
        }
        assert_eq!(wrap_deg(-90.0), 270.0);
        assert_eq!(wrap_deg(-1e-15), 0.0);
    }

    #[test]
    fn block_distance_and_segments_are_closed() {
        let b = Block::new(DVec2::new(100.0, 100.0), 30.0);
        assert_eq!(b.dist_sq(DVec2::new(100.0, 100.0)), 0.0);
        assert_eq!(b.dist_sq(DVec2::new(120.0, 100.0)), 25.0);
        assert_eq!(b.dist_sq(DVec2::new(118.0, 119.0)), 9.0 + 16.0);
        // Touching the edge counts.
        assert!(b.touches_segment(DVec2::new(60.0, 115.0), DVec2::new(80.0, 0.0)));
        assert!(b.touches_segment(DVec2::new(90.0, 60.0), DVec2::new(0.0, 25.0)));
        assert!(!b.touches_segment(DVec2::new(90.0, 60.0), DVec2::new(0.0, 24.9)));
        assert!(!b.touches_segment(DVec2::new(60.0, 115.1), DVec2::new(80.0, 0.0)));
        // Diagonal through a corner.
        assert!(b.touches_segment(DVec2::new(75.0, 75.0), DVec2::new(10.0, 10.0)));
        assert!(!b.touches_segment(DVec2::new(75.0, 75.0), DVec2::new(9.9, 9.9)));
    }
}
