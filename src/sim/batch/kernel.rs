//! The kernel: one step of every lane, bit for bit [`TrialRun::step`] in each.

// Lane loops index by lane on purpose (`for l in 0..W` over several arrays is what the
// vectorizer turns into one instruction per operation), and combine comparisons with the
// non-short-circuit `&` / `|` (a `&&` or `Range::contains` is a branch per lane).
#![allow(clippy::needless_range_loop, clippy::manual_range_contains)]

use glam::DVec2;

use super::lanes::{sin_cos_lanes, wrap_lanes, Ctx, Lanes, FEELER_BITS, LIGHT_BITS};
use crate::sim::geom::Block;
use crate::sim::sensor::{DEFAULT_RULE, SLOT_COUNT};
#[cfg(doc)]
use crate::sim::trial::TrialRun;

impl<const W: usize> Lanes<W> {
    /// One step of every lane ([`TrialRun::step`]); returns which live lanes finished.
    ///
    /// One function on purpose, the one exception to the crate's ~120-line rule: its phases
    /// (near blocks, feelers, light cones, rule, gait draw, move, slides, goal) share a dozen
    /// lane arrays, and split into helpers (issue 18) the kernel stayed bit-identical but
    /// compiled to different vector code, which moved the per-phase profile the README's
    /// Speed section measures. The phases are marked by the comments below.
    #[inline(always)]
    pub(super) fn step(&mut self, c: &Ctx) -> [bool; W] {
        for l in 0..W {
            self.t[l] += 1;
        }
        let t = self.t;
        let (px, py, hx, hy) = (self.px, self.py, self.fx, self.fy);

        // The blocks within reach of this step, per lane (TrialRun's near list).
        let mut near = [0u64; W];
        for (b, (bx, by)) in self.cx.iter().zip(&self.cy).enumerate() {
            let bit = 1u64 << b;
            let mut m = [0u64; W];
            for l in 0..W {
                let (dx, dy) = (bx[l] - px[l], by[l] - py[l]);
                m[l] = if dx * dx + dy * dy <= c.near_sq {
                    bit
                } else {
                    0
                };
            }
            // A block near no lane (often) skips the merge; the test also keeps the
            // block loop scalar, so that the lane loop is the one that vectorizes.
            if m.iter().fold(0, |a, &b| a | b) == 0 {
                continue;
            }
            for l in 0..W {
                near[l] |= m[l];
            }
        }
        for l in 0..W {
            near[l] = if self.live[l] { near[l] } else { 0 };
        }
        self.near = near;
        let mut on_any = 0;
        for l in 0..W {
            on_any |= self.on[l];
        }

        // The feelers (Rig::geometric, tactile arm): each active slot's segment and its
        // wall test in every lane, then the near blocks lane by lane.
        let mut ax = [[0.0; W]; 4];
        let mut ay = [[0.0; W]; 4];
        let mut fdx = [[0.0; W]; 4];
        let mut fdy = [[0.0; W]; 4];
        let mut feel = [0u64; W];
        for s in 0..4 {
            if on_any & (1 << s) == 0 {
                continue;
            }
            let (mx, my) = (c.mount_x[s], c.mount_y[s]);
            for l in 0..W {
                let (vx, vy) = (self.dir_x[s][l], self.dir_y[s][l]);
                let (a_x, a_y) = (
                    px[l] + (hx[l] * mx - hy[l] * my),
                    py[l] + (hy[l] * mx + hx[l] * my),
                );
                let (d_x, d_y) = (
                    (hx[l] * vx - hy[l] * vy) * c.feeler_length,
                    (hy[l] * vx + hx[l] * vy) * c.feeler_length,
                );
                let (b_x, b_y) = (a_x + d_x, a_y + d_y);
                // `a.min(b) <= 0` is `a <= 0 | b <= 0` for every input, NaN included (min
                // returns the other operand of a NaN); likewise for max: no min/max needed.
                let wall = (a_x <= 0.0)
                    | (b_x <= 0.0)
                    | (a_y <= 0.0)
                    | (b_y <= 0.0)
                    | (a_x >= c.size)
                    | (b_x >= c.size)
                    | (a_y >= c.size)
                    | (b_y >= c.size);
                feel[l] |= if wall { 1 << s } else { 0 };
                (ax[s][l], ay[s][l], fdx[s][l], fdy[s][l]) = (a_x, a_y, d_x, d_y);
            }
        }
        // Lanes with a near block and a feeler, as bits (W <= 64).
        let mut todo = 0u64;
        for l in 0..W {
            let open = (near[l] != 0) & (self.on[l] & FEELER_BITS != 0);
            todo |= if open { 1 << l } else { 0 };
        }
        while todo != 0 {
            let l = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            let on = self.on[l] & FEELER_BITS;
            let wall = feel[l] & on;
            // Only the slots below the lowest wall hit can still change the decision (the
            // lowest detecting slot wins); with noisy readings every active slot counts.
            let below = if c.noisy || wall == 0 {
                FEELER_BITS
            } else {
                (wall & wall.wrapping_neg()) - 1
            };
            let mut need = on & below & !wall;
            let mut m = near[l];
            while (m != 0) & (need != 0) {
                let b = m.trailing_zeros() as usize;
                m &= m - 1;
                let blk = Block::new(DVec2::new(self.cx[b][l], self.cy[b][l]), c.block_size);
                let mut n = need;
                while n != 0 {
                    let s = n.trailing_zeros() as usize;
                    n &= n - 1;
                    let a = DVec2::new(ax[s][l], ay[s][l]);
                    // Rig::geometric: the centre-distance check, then the slab test.
                    if (blk.center - a).length_squared() <= c.feeler_reach_sq
                        && blk.touches_segment(a, DVec2::new(fdx[s][l], fdy[s][l]))
                    {
                        feel[l] |= 1 << s;
                        need &= if c.noisy { !(1 << s) } else { (1 << s) - 1 };
                    }
                }
            }
        }
        for l in 0..W {
            feel[l] &= self.on[l];
        }

        // The light cones (Rig::light_detects) in every lane, for the slots some lane whose
        // feelers read nothing still needs (all active ones with noisy readings).
        let mut light_need = 0;
        for l in 0..W {
            let open = c.noisy | (feel[l] == 0);
            light_need |= if open { self.on[l] } else { 0 };
        }
        let mut seen = [0u64; W];
        if light_need & LIGHT_BITS != 0 {
            // Rig::frame: each light in the robot frame.
            let (mut irx, mut iry, mut uvx, mut uvy) = ([0.0; W], [0.0; W], [0.0; W], [0.0; W]);
            for l in 0..W {
                let (dx, dy) = (c.ir[0] - px[l], c.ir[1] - py[l]);
                irx[l] = hx[l] * dx + hy[l] * dy;
                iry[l] = hx[l] * dy - hy[l] * dx;
                let (dx, dy) = (c.goal[0] - px[l], c.goal[1] - py[l]);
                uvx[l] = hx[l] * dx + hy[l] * dy;
                uvy[l] = hx[l] * dy - hy[l] * dx;
            }
            for slot in 4..SLOT_COUNT {
                if light_need & (1 << slot) == 0 {
                    continue;
                }
                let (mx, my) = (c.mount_x[slot], c.mount_y[slot]);
                let (sx, sy) = if slot < 8 { (&irx, &iry) } else { (&uvx, &uvy) };
                for l in 0..W {
                    let (vx, vy) = (sx[l] - mx, sy[l] - my);
                    let dsq = vx * vx + vy * vy;
                    let dot = vx * self.dir_x[slot][l] + vy * self.dir_y[slot][l];
                    // `!(a > b)`, not `a <= b`: the scalar test's early return, NaN included.
                    #[allow(clippy::neg_cmp_op_on_partial_ord)]
                    let in_range = !(dsq > self.range_sq[slot][l]);
                    let g =
                        in_range & (dot >= 0.0) & (dot * dot >= dsq * self.cos_half_sq[slot][l]);
                    seen[l] |= if g { 1 << slot } else { 0 };
                }
            }
        }

        // Decide (Rig::decide): the lowest active slot that reads true, or the default
        // rule; with noisy readings, draw `slot` of this step's stream decides each
        // (Rig::read), slot by slot as far as the scalar loop goes.
        let (mut base_s, mut base_dtheta) = ([0.0; W], [0.0; W]);
        for l in 0..W {
            let on = self.on[l];
            let geometric = feel[l] | (seen[l] & on);
            let rule = if !c.noisy {
                if geometric != 0 {
                    geometric.trailing_zeros() as usize
                } else {
                    DEFAULT_RULE as usize
                }
            } else if !self.live[l] {
                DEFAULT_RULE as usize
            } else {
                let noise = self.sensor_noise[l].child(t[l]);
                let mut rule = DEFAULT_RULE as usize;
                let mut m = on;
                while m != 0 {
                    let slot = m.trailing_zeros() as usize;
                    m &= m - 1;
                    let u = noise.unit(slot as u64);
                    let g = geometric >> slot & 1 != 0;
                    let read = if slot < 4 {
                        u < if g { c.tactile_hit } else { c.tactile_false }
                    } else {
                        g & (u >= c.light_miss)
                    };
                    if read {
                        rule = slot;
                        break;
                    }
                }
                rule
            };
            base_s[l] = self.rule_s[l][rule];
            base_dtheta[l] = self.rule_dtheta[l][rule];
        }

        // Move (World::step_from), every lane alike: the gait with its noise, the new
        // heading and the mid-step direction, the full step and its wall test.
        let (mut hraw, mut mraw, mut sv) = ([0.0; W], [0.0; W], [0.0; W]);
        for l in 0..W {
            let (u1, u2) = self.gait_noise[l].unit_pair(t[l]);
            let s = base_s[l] + c.noise_s * (2.0 * u1 - 1.0);
            let dtheta = base_dtheta[l] + c.noise_deg * (2.0 * u2 - 1.0);
            sv[l] = s;
            hraw[l] = self.heading[l] + dtheta;
            mraw[l] = self.heading[l] + dtheta * 0.5;
        }
        let heading = wrap_lanes(&hraw);
        let mid = wrap_lanes(&mraw);
        let (hs, hc) = sin_cos_lanes(&heading);
        let (ms, mc) = sin_cos_lanes(&mid);
        let (mut dx, mut dy) = ([0.0; W], [0.0; W]);
        let (mut nx, mut ny) = ([0.0; W], [0.0; W]);
        let mut todo = 0u64;
        for l in 0..W {
            dx[l] = sv[l] * mc[l];
            dy[l] = sv[l] * ms[l];
            nx[l] = px[l] + dx[l];
            ny[l] = py[l] + dy[l];
            let wall =
                (nx[l] < c.r) | (ny[l] < c.r) | (nx[l] > c.size_minus_r) | (ny[l] > c.size_minus_r);
            let open = self.live[l] & (wall | (near[l] != 0));
            todo |= if open { 1 << l } else { 0 };
        }
        // The block collisions and the slides, lane by lane where a wall or a block is near.
        while todo != 0 {
            let l = todo.trailing_zeros() as usize;
            todo &= todo - 1;
            if !self.collides(c, l, nx[l], ny[l]) {
                continue;
            }
            let (x, y) = (px[l], py[l]);
            let (xs, ys) = (nx[l], ny[l]);
            let (first, second) = if dx[l].abs() >= dy[l].abs() {
                ((xs, y), (x, ys))
            } else {
                ((x, ys), (xs, y))
            };
            (nx[l], ny[l]) = if !self.collides(c, l, first.0, first.1) {
                first
            } else if !self.collides(c, l, second.0, second.1) {
                second
            } else {
                (x, y)
            };
        }

        let mut finished = [false; W];
        for l in 0..W {
            self.px[l] = nx[l];
            self.py[l] = ny[l];
            self.heading[l] = heading[l];
            self.fx[l] = hc[l];
            self.fy[l] = hs[l];
            let (gx, gy) = (nx[l] - c.goal[0], ny[l] - c.goal[1]);
            let reached = gx * gx + gy * gy <= c.goal_radius_sq;
            self.reached[l] = reached;
            finished[l] = self.live[l] & (reached | (t[l] >= self.limit[l]));
        }
        finished
    }
}
