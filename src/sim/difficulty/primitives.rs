//! Segment, disc and ray tests against blocks and their grown squares.

use glam::DVec2;

use crate::sim::geom::Block;

/// The squared distance between segment `a -> b` and block `k` (0 if they meet): for two
/// disjoint convex polygons it is reached at a vertex of one of them.
pub(super) fn segment_box_dist_sq(a: DVec2, b: DVec2, k: &Block) -> f64 {
    if k.touches_segment(a, b - a) {
        return 0.0;
    }
    let corners = [
        k.min,
        k.max,
        DVec2::new(k.min.x, k.max.y),
        DVec2::new(k.max.x, k.min.y),
    ];
    corners
        .iter()
        .map(|&c| (nearest_on_segment(c, a, b) - c).length_squared())
        .fold(k.dist_sq(a).min(k.dist_sq(b)), f64::min)
}

/// The point of segment `a -> b` nearest `p`.
pub(super) fn nearest_on_segment(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    let d = b - a;
    let l = d.length_squared();
    if l == 0.0 {
        return a;
    }
    a + d * ((p - a).dot(d) / l).clamp(0.0, 1.0)
}

/// The part of segment `a -> b` inside the closed disc, if any.
pub(super) fn clip_to_disc(a: DVec2, b: DVec2, c: DVec2, radius: f64) -> Option<(DVec2, DVec2)> {
    let d = b - a;
    let m = a - c;
    let qa = d.length_squared();
    if qa == 0.0 {
        return None;
    }
    let qb = m.dot(d);
    let qc = m.length_squared() - radius * radius;
    let disc = qb * qb - qa * qc;
    if disc < 0.0 {
        return None;
    }
    let s = disc.sqrt();
    let (t0, t1) = (((-qb - s) / qa).max(0.0), ((-qb + s) / qa).min(1.0));
    (t0 <= t1).then(|| (a + d * t0, a + d * t1))
}

/// The first `t` in `[0, limit)` at which `p + t d` comes closer than `r` to block `b`
/// (enters its grown, round-cornered square), else `limit`.
pub(super) fn ray_into_grown(p: DVec2, d: DVec2, b: &Block, r: f64, limit: f64) -> f64 {
    // Quick reject: the grown square's bounding box.
    let (bmin, bmax) = (b.min - DVec2::splat(r), b.max + DVec2::splat(r));
    let mut t = ray_box(p, d, bmin, bmax);
    if t >= limit {
        return limit;
    }
    // The grown square is two rectangles and four discs.
    t = ray_box(
        p,
        d,
        DVec2::new(bmin.x, b.min.y),
        DVec2::new(bmax.x, b.max.y),
    )
    .min(ray_box(
        p,
        d,
        DVec2::new(b.min.x, bmin.y),
        DVec2::new(b.max.x, bmax.y),
    ));
    for c in [
        b.min,
        b.max,
        DVec2::new(b.min.x, b.max.y),
        DVec2::new(b.max.x, b.min.y),
    ] {
        let m = p - c;
        let qb = m.dot(d);
        let qc = m.length_squared() - r * r;
        let disc = qb * qb - qc;
        if disc > 0.0 {
            let t2 = -qb + disc.sqrt();
            if t2 > 0.0 {
                t = t.min((-qb - disc.sqrt()).max(0.0));
            }
        }
    }
    t.min(limit)
}

/// The first `t >= 0` at which `p + t d` (d a unit vector) is in the open box, else
/// infinity.
fn ray_box(p: DVec2, d: DVec2, lo: DVec2, hi: DVec2) -> f64 {
    let (mut t0, mut t1) = (0.0f64, f64::INFINITY);
    for axis in 0..2 {
        if d[axis] == 0.0 {
            if p[axis] <= lo[axis] || p[axis] >= hi[axis] {
                return f64::INFINITY;
            }
        } else {
            let (a, b) = (
                (lo[axis] - p[axis]) / d[axis],
                (hi[axis] - p[axis]) / d[axis],
            );
            t0 = t0.max(a.min(b));
            t1 = t1.min(a.max(b));
        }
    }
    if t0 < t1 {
        t0
    } else {
        f64::INFINITY
    }
}
