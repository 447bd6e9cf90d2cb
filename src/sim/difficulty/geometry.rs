//! The search: the configuration-space polygons of the grown blocks, A* over their
//! vertices (the reduced visibility graph), the last leg onto the goal circle, and the
//! clearance sampled along a route.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::DVec2;

use super::primitives::{clip_to_disc, nearest_on_segment, ray_into_grown, segment_box_dist_sq};
use crate::sim::env::Environment;
use crate::sim::geom::{sin_cos_deg, Block};
use crate::sim::params::{ColonyParams, RobotParams};

/// Tangent edges per quarter circle of a grown block's round corner (see the
/// [difficulty module](super)'s comment: the resolution is `r (1 / cos(45 / ARC_SEGMENTS degrees) - 1)`).
pub const ARC_SEGMENTS: usize = 16;

/// Spacing of the points along the path where the clearance is sampled, in units.
pub const CLEARANCE_STEP: f64 = 1.0;

/// The fixed geometry a search runs in: the colony's walls, the footprint, the start and
/// the goal.
#[derive(Clone, Debug, PartialEq)]
pub struct Geometry {
    size: f64,
    block_size: f64,
    r: f64,
    r_sq: f64,
    start: DVec2,
    goal: DVec2,
    pub(super) goal_radius: f64,
    /// Offsets of a grown corner's polygon vertices from the corner, in angle order, for
    /// the four corners (max x max y, min x max y, min x min y, max x min y).
    offsets: Vec<DVec2>,
    delta: f64,
}

/// A shortest footprint path found by [`Geometry::shortest_path`].
#[derive(Clone, Debug, PartialEq)]
pub struct Route {
    /// Its length in units (start area centre to the goal circle).
    pub length: f64,
    /// Its vertices: the start, the corners it turns at, the point where it reaches the goal
    /// circle.
    pub points: Vec<DVec2>,
}

impl Geometry {
    /// The geometry of `colony` and `robot`, with `env`'s own goal and start area where it
    /// gives them (as every command that reads it does).
    pub fn new(colony: &ColonyParams, robot: &RobotParams, env: &Environment) -> Self {
        let (mut colony, mut robot) = (colony.clone(), robot.clone());
        env.place_in(&mut colony, &mut robot);
        let r = robot.footprint_radius_sq.sqrt();
        let phi = 90.0 / ARC_SEGMENTS as f64;
        // A hair outside r, so the polygon's edges (tangent to this circle) keep a distance
        // >= r from the block despite rounding.
        let inner = r * (1.0 + 1e-9);
        let rho = inner / sin_cos_deg(phi * 0.5).1;
        let offsets = (0..4 * ARC_SEGMENTS)
            .map(|i| {
                let (s, c) = sin_cos_deg((i as f64 + 0.5) * phi);
                DVec2::new(c, s) * rho
            })
            .collect();
        Self {
            size: colony.size,
            block_size: colony.block_size,
            r,
            r_sq: robot.footprint_radius_sq,
            start: DVec2::from(robot.start),
            goal: DVec2::from(colony.goal),
            goal_radius: colony.goal_radius,
            offsets,
            delta: rho - r,
        }
    }

    /// The footprint's radius r.
    pub fn footprint_radius(&self) -> f64 {
        self.r
    }

    /// The start area's centre, where every path starts.
    pub fn start(&self) -> DVec2 {
        self.start
    }

    /// The goal (the UV light).
    pub fn goal(&self) -> DVec2 {
        self.goal
    }

    /// How far the search's polygons reach outside the true obstacles (`delta` of the
    /// module comment): the found length is at most the true shortest length for a
    /// footprint this much larger.
    pub fn resolution(&self) -> f64 {
        self.delta
    }

    /// The straight line from the start area's centre to the goal circle.
    pub fn straight(&self) -> f64 {
        ((self.start - self.goal).length() - self.goal_radius).max(0.0)
    }

    fn in_walls(&self, p: DVec2) -> bool {
        // World::collides's wall test, negated.
        let (r, size) = (self.r, self.size);
        !(p.x < r || p.y < r || p.x > size - r || p.y > size - r)
    }

    /// Whether the footprint centred on `p` is free: inside the walls, no block closer than r.
    pub fn free(&self, p: DVec2, blocks: &[Block]) -> bool {
        self.in_walls(p) && blocks.iter().all(|b| b.dist_sq(p) >= self.r_sq)
    }

    /// Whether the footprint can slide from `a` to `b` in a straight line without
    /// overlapping a block (the walls are the caller's: both ends inside them suffice).
    fn clear(&self, a: DVec2, b: DVec2, blocks: &[Block]) -> bool {
        let lo = a.min(b) - DVec2::splat(self.r);
        let hi = a.max(b) + DVec2::splat(self.r);
        blocks.iter().all(|k| {
            k.max.x <= lo.x
                || k.max.y <= lo.y
                || k.min.x >= hi.x
                || k.min.y >= hi.y
                || segment_box_dist_sq(a, b, k) >= self.r_sq
        })
    }

    /// The shortest path of the footprint from the start area's centre to the goal circle
    /// among `blocks` (module comment: free for the real footprint, at most `L(r + delta)`
    /// long), or `None` when there is none (or the start itself collides).
    pub fn shortest_path(&self, blocks: &[Block]) -> Option<Route> {
        if !self.free(self.start, blocks) {
            return None;
        }
        let nodes = self.nodes(blocks);
        let pieces = self.goal_pieces(blocks);
        let n = nodes.len();
        let goal_id = n;
        let mut g = vec![f64::INFINITY; n];
        let mut parent = vec![usize::MAX; n];
        let mut done = vec![false; n];
        let mut best_goal = (f64::INFINITY, usize::MAX, DVec2::ZERO);
        let mut heap = BinaryHeap::new();
        g[0] = 0.0;
        heap.push(Entry(self.to_goal(nodes[0].p), 0));
        while let Some(Entry(_, u)) = heap.pop() {
            if u == goal_id {
                break;
            }
            if done[u] {
                continue;
            }
            done[u] = true;
            let pu = nodes[u].p;
            let gu = g[u];
            for q in self.goal_candidates(pu, &pieces) {
                let cost = gu + (q - pu).length();
                if cost < best_goal.0 && (q == pu || self.clear(pu, q, blocks)) {
                    best_goal = (cost, u, q);
                    heap.push(Entry(cost, goal_id));
                }
            }
            for v in 0..n {
                if done[v] {
                    continue;
                }
                let pv = nodes[v].p;
                let d = gu + (pv - pu).length();
                if d >= g[v]
                    || !nodes[u].tangent(pv)
                    || !nodes[v].tangent(pu)
                    || !self.clear(pu, pv, blocks)
                {
                    continue;
                }
                g[v] = d;
                parent[v] = u;
                heap.push(Entry(d + self.to_goal(pv), v));
            }
        }
        let (length, last, end) = best_goal;
        if last == usize::MAX {
            return None;
        }
        let mut points = vec![end];
        let mut u = last;
        while u != usize::MAX {
            if points.last() != Some(&nodes[u].p) {
                points.push(nodes[u].p);
            }
            u = parent[u];
        }
        points.reverse();
        Some(Route { length, points })
    }

    /// A* heuristic: the straight distance to the goal circle (consistent).
    fn to_goal(&self, p: DVec2) -> f64 {
        ((p - self.goal).length() - self.goal_radius).max(0.0)
    }

    /// The search's vertices: the start (index 0), then every vertex of every grown
    /// block's polygon that is free.
    fn nodes(&self, blocks: &[Block]) -> Vec<Node> {
        let k = self.offsets.len();
        let mut out = vec![Node {
            p: self.start,
            prev: self.start,
            next: self.start,
            corner: false,
        }];
        for b in blocks {
            let corners = [
                b.max,
                DVec2::new(b.min.x, b.max.y),
                b.min,
                DVec2::new(b.max.x, b.min.y),
            ];
            let vertex = |i: usize| corners[i / ARC_SEGMENTS] + self.offsets[i];
            for i in 0..k {
                let p = vertex(i);
                if self.free(p, blocks) {
                    out.push(Node {
                        p,
                        prev: vertex((i + k - 1) % k),
                        next: vertex((i + 1) % k),
                        corner: true,
                    });
                }
            }
        }
        out
    }

    /// The pieces of walls and polygon edges inside the goal circle (a last leg may end on
    /// one where it cuts the circle).
    fn goal_pieces(&self, blocks: &[Block]) -> Vec<(DVec2, DVec2)> {
        let (lo, hi) = (self.r, self.size - self.r);
        let mut segs = vec![
            (DVec2::new(lo, lo), DVec2::new(hi, lo)),
            (DVec2::new(hi, lo), DVec2::new(hi, hi)),
            (DVec2::new(hi, hi), DVec2::new(lo, hi)),
            (DVec2::new(lo, hi), DVec2::new(lo, lo)),
        ];
        let reach = self.goal_radius + self.block_size + 2.0 * (self.r + self.delta);
        for b in blocks {
            if (b.center - self.goal).length() > reach {
                continue;
            }
            let corners = [
                b.max,
                DVec2::new(b.min.x, b.max.y),
                b.min,
                DVec2::new(b.max.x, b.min.y),
            ];
            let k = self.offsets.len();
            let vertex = |i: usize| corners[(i % k) / ARC_SEGMENTS] + self.offsets[i % k];
            segs.extend((0..k).map(|i| (vertex(i), vertex(i + 1))));
        }
        segs.into_iter()
            .filter_map(|(a, b)| clip_to_disc(a, b, self.goal, self.goal_radius))
            .collect()
    }

    /// Where a last leg from `p` may end: `p` itself inside the goal circle, else the
    /// circle's point nearest `p`, and the point nearest `p` of each piece inside the circle;
    /// only points inside the walls.
    fn goal_candidates(&self, p: DVec2, pieces: &[(DVec2, DVec2)]) -> Vec<DVec2> {
        let d = p - self.goal;
        let len = d.length();
        let mut out = Vec::with_capacity(1 + pieces.len());
        if len <= self.goal_radius {
            out.push(p);
            return out;
        }
        out.push(self.goal + d * (self.goal_radius / len));
        out.extend(pieces.iter().map(|&(a, b)| nearest_on_segment(p, a, b)));
        out.retain(|&q| self.in_walls(q));
        out
    }

    /// The narrowest clearance along `route` (module comment): half the shortest free chord
    /// across the route (perpendicular to its leg) through any sampled point of it, in units.
    pub fn clearance(&self, route: &Route, blocks: &[Block]) -> f64 {
        let mut best = f64::INFINITY;
        for w in route.points.windows(2) {
            let (a, b) = (w[0], w[1]);
            let len = (b - a).length();
            if len == 0.0 {
                continue;
            }
            let across = (b - a).perp() / len;
            let steps = (len / CLEARANCE_STEP).ceil().max(1.0) as usize;
            for i in 0..=steps {
                let p = a + (b - a) * (i as f64 / steps as f64);
                best = best.min(self.run_out(p, across, blocks) + self.run_out(p, -across, blocks));
            }
        }
        0.5 * best
    }

    /// How far the centre can move from `p` along unit vector `d` before the footprint
    /// overlaps a block or crosses a wall.
    fn run_out(&self, p: DVec2, d: DVec2, blocks: &[Block]) -> f64 {
        let (lo, hi) = (self.r, self.size - self.r);
        let mut t = f64::INFINITY;
        for axis in 0..2 {
            if d[axis] > 0.0 {
                t = t.min((hi - p[axis]) / d[axis]);
            } else if d[axis] < 0.0 {
                t = t.min((lo - p[axis]) / d[axis]);
            }
        }
        for b in blocks {
            t = t.min(ray_into_grown(p, d, b, self.r, t));
        }
        t.max(0.0)
    }
}

/// A vertex of the search: a point, and (for a polygon's vertex) its two neighbours on the
/// polygon, for the tangency test.
#[derive(Clone, Copy, Debug)]
struct Node {
    p: DVec2,
    prev: DVec2,
    next: DVec2,
    corner: bool,
}

impl Node {
    /// Whether the line from this vertex to `q` is tangent to its polygon here (both
    /// neighbours on one side): only such edges can be part of a shortest path.
    #[inline]
    fn tangent(&self, q: DVec2) -> bool {
        if !self.corner {
            return true;
        }
        let d = q - self.p;
        d.perp_dot(self.prev - self.p) * d.perp_dot(self.next - self.p) >= 0.0
    }
}

/// A heap entry: an estimate and a vertex; the smallest estimate first, ties to the lower
/// index (so the search is the same on every run).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Entry(f64, usize);

impl Eq for Entry {}

impl Ord for Entry {
    fn cmp(&self, o: &Self) -> Ordering {
        o.0.total_cmp(&self.0).then(o.1.cmp(&self.1))
    }
}

impl PartialOrd for Entry {
    fn partial_cmp(&self, o: &Self) -> Option<Ordering> {
        Some(self.cmp(o))
    }
}
