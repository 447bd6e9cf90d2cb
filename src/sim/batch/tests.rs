use super::lanes::{sin_cos_lanes, wrap_lanes};
use crate::sim::geom::{sin_cos_wrapped, wrap_deg};
use crate::sim::rng::{Purpose, Stream};

#[test]
fn lane_trig_and_wrap_equal_the_scalar_bits() {
    let s = Stream::new(17, Purpose::Evaluation);
    let mut hs: Vec<f64> = (0..80_000).map(|i| s.uniform(i, 0.0, 360.0)).collect();
    // Quadrant edges and the ends of the range.
    for k in 0..=8 {
        let e = 45.0 * k as f64;
        hs.extend([e, e.next_up(), e.next_down().max(0.0)]);
    }
    hs.retain(|h| (0.0..360.0).contains(h));
    for chunk in hs.chunks_exact(8) {
        let h: [f64; 8] = chunk.try_into().unwrap();
        let (sin, cos) = sin_cos_lanes(&h);
        for l in 0..8 {
            let (es, ec) = sin_cos_wrapped(h[l]);
            assert_eq!(
                (sin[l].to_bits(), cos[l].to_bits()),
                (es.to_bits(), ec.to_bits()),
                "{}",
                h[l]
            );
        }
    }
    let raw: Vec<f64> = (0..80_000)
        .map(|i| s.uniform(i, -800.0, 800.0) * if i % 5 == 0 { 1e-14 } else { 1.0 })
        .chain([-360.0, -0.0, 0.0, 360.0, 720.0, -1e-300, 359.99999999999994])
        .collect();
    for chunk in raw.chunks_exact(4) {
        let h: [f64; 4] = chunk.try_into().unwrap();
        let w = wrap_lanes(&h);
        for l in 0..4 {
            assert_eq!(w[l].to_bits(), wrap_deg(h[l]).to_bits(), "{}", h[l]);
        }
    }
}
