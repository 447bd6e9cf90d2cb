//! Polyline simplification in pixel space (paths of hundreds of steps drawn as few
//! segments where they run straight).

use glam::Vec2;

/// Indices of the points kept when simplifying a pixel-space polyline: a run of points is
/// replaced by one segment while every skipped point lies within `tol` pixels of it (runs are
/// capped in length so per-vertex colour gradients stay accurate). `tol <= 0` keeps all.
pub fn simplify_polyline(pts: &[Vec2], tol: f32, keep: &mut Vec<usize>) {
    keep.clear();
    let n = pts.len();
    if n == 0 {
        return;
    }
    keep.push(0);
    if tol <= 0.0 || n <= 2 {
        keep.extend(1..n);
        return;
    }
    const MAX_RUN: usize = 24;
    const MAX_LEN: f32 = 48.0;
    let mut anchor = 0;
    let mut j = 1;
    while j < n {
        // Try to extend the run anchor..=j+1.
        let next = j + 1;
        let ok = next < n && next - anchor <= MAX_RUN && {
            let a = pts[anchor];
            let d = pts[next] - a;
            let len = d.length();
            len <= MAX_LEN
                && len > 1e-6
                && (anchor + 1..next).all(|k| {
                    let r = pts[k] - a;
                    let t = r.dot(d) / (len * len);
                    (0.0..=1.0).contains(&t) && (r.perp_dot(d) / len).abs() <= tol
                })
        };
        if ok {
            j = next;
        } else {
            keep.push(j);
            anchor = j;
            j += 1;
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn simplification_merges_straight_runs_only() {
        let mut keep = Vec::new();
        let line: Vec<Vec2> = (0..10).map(|i| Vec2::new(i as f32, 0.0)).collect();
        simplify_polyline(&line, 0.2, &mut keep);
        assert_eq!(keep, vec![0, 9]);
        simplify_polyline(&line, 0.0, &mut keep);
        assert_eq!(keep.len(), 10);
        // A right-angle corner is kept.
        let corner = vec![
            Vec2::new(0.0, 0.0),
            Vec2::new(5.0, 0.0),
            Vec2::new(10.0, 0.0),
            Vec2::new(10.0, 5.0),
            Vec2::new(10.0, 10.0),
        ];
        simplify_polyline(&corner, 0.2, &mut keep);
        assert_eq!(keep, vec![0, 2, 4]);
        // Back-tracking is not merged away.
        let back = vec![Vec2::ZERO, Vec2::new(10.0, 0.0), Vec2::new(5.0, 0.0)];
        simplify_polyline(&back, 0.2, &mut keep);
        assert_eq!(keep, vec![0, 1, 2]);
    }
}
