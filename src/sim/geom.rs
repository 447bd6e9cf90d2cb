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

/// Distance between two closed axis-aligned rectangles given by corners (0 if they meet).
pub fn rect_rect_dist_sq(amin: DVec2, amax: DVec2, bmin: DVec2, bmax: DVec2) -> f64 {
    let d = (amin - bmax).max(bmin - amax).max(DVec2::ZERO);
    d.length_squared()
}

/// Wraps a heading into `[0, 360)` (SPEC section 1: `rem_euclid` can return 360).
#[inline]
pub fn wrap_deg(h: f64) -> f64 {
    let h = h.rem_euclid(360.0);
    if h >= 360.0 {
        0.0
    } else {
        h
    }
}

#[cfg(test)]
mod tests {
    use super::*;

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
