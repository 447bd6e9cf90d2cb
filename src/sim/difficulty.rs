//! How hard an environment is to cross, from its geometry alone: the shortest path the
//! robot's footprint can take from the start area to the goal, against the straight line,
//! the narrowest passage on it, and how the path's length spreads over the blocks' per-trial
//! jitter (`hexevo envs difficulty`, `envs show`, the studio's world editor).
//!
//! Why a geometric measure: whether an environment is "hard" for the GA was only ever read
//! off its runs, which mixes the layout with the controller and the seed. The replication
//! study picks a layout by a rule stated before any run ("the first `envs generate` seed whose
//! shortest path is >= 1.5x the straight line"), which needs a number that depends on the
//! blocks and nothing else.
//!
//! **What is measured, as the model collides it** (docs/model.md, "Collisions"): the
//! footprint is a disc of radius r = sqrt(`robot.footprint_radius_sq`) centred on the robot,
//! whatever its heading (the robot turns in place), so no heading enters the search. A centre
//! `p` is free when `r <= p.x <= size - r`, the same for y, and its distance to every block
//! (closed square) is `>= r`: exactly [`crate::sim::World::collides`]'s test, touching being
//! free. The path starts at the start area's **centre** (`robot.start`, or the environment's
//! own `start`) and ends as soon as the centre is within `goal_radius` of the goal (`<=`,
//! the goal test), so the straight line is `|start - goal| - goal_radius`.
//!
//! **The search** is exact on a slightly larger obstacle: each block's configuration-space
//! obstacle (the square grown by r, with round corners) is replaced by its circumscribed
//! polygon, every quarter circle by [`ARC_SEGMENTS`] tangent edges, whose vertices lie
//! `delta = r (1 / cos(45 / ARC_SEGMENTS degrees) - 1)` = 0.026 units outside the round corner
//! ([`Geometry::resolution`]). A* runs on the polygons' vertices (the reduced visibility
//! graph: an edge is kept only where its line is tangent to the polygon at both ends, as every
//! edge of a shortest path is), each edge tested segment-against-square for a distance `>=
//! r` to every block. Hence:
//! - every path it returns is free for the real footprint (distance `>= r` everywhere, inside
//!   the walls), so its length is at least the true shortest length `L(r)`;
//! - its length is at most the shortest length among the polygons, so at most `L(r + delta)`:
//!   where the route is the same, the excess is at most `delta` times the route's total turn in
//!   radians (0.026 units per radian; under 0.2 units for any route turning less than 7
//!   radians);
//! - a passage the footprint clears by less than `2 delta` (0.05 units) may be missed, and a
//!   world whose only passages are that tight reads "no path".
//!
//! The last leg ends on the goal circle at the point nearest the leg's first vertex (where
//! no block or wall reaches into the goal circle this is exact), or on a wall or polygon edge
//! inside the circle where one cuts it.
//!
//! **Narrowest clearance.** A shortest path hugs every block it turns around, so the literal
//! "distance from the footprint to the nearest block along the path" is 0 at each turn and
//! says nothing. What is reported instead is the room of the narrowest passage the path goes
//! through: at points every [`CLEARANCE_STEP`] units along each leg of the path (and at its
//! vertices), the free chord through the point *across* the leg (perpendicular to it) in
//! configuration space, i.e. how far the centre could move sideways in the passage; the
//! clearance is half the smallest such chord: the distance the footprint keeps from the
//! blocks or walls on both sides when it goes through that passage centred. In a gap between
//! two blocks it is (gap - 2r) / 2; in the open colony, (size - 2r) / 2. This is a sampled
//! minimum, not a bound.
//!
//! **Jitter.** Draw k places the blocks as trial k of `hexevo evaluate --seed S` does
//! ([`TrialKey::fresh`]`(S, k)`, [`Purpose::Jitter`], [`Environment::place_blocks`]), so
//! the spread is over the very layouts fresh trials use. Everything here is sequential f64
//! arithmetic with the crate's own sin/cos ([`sin_cos_deg`]): the same numbers on every
//! machine and thread count.

use std::cmp::Ordering;
use std::collections::BinaryHeap;

use glam::DVec2;
use serde::Serialize;

use super::env::Environment;
use super::geom::{sin_cos_deg, Block};
use super::params::{ColonyParams, RobotParams};
use super::rng::{Purpose, Stream};
use super::trial::TrialKey;

/// Tangent edges per quarter circle of a grown block's round corner (see the module
/// comment: the resolution is `r (1 / cos(45 / ARC_SEGMENTS degrees) - 1)`).
pub const ARC_SEGMENTS: usize = 16;

/// Jittered draws `hexevo envs difficulty` takes by default.
pub const DEFAULT_DRAWS: u32 = 30;

/// The most jittered draws one call takes.
pub const MAX_DRAWS: u32 = 10_000;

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
    goal_radius: f64,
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

/// The squared distance between segment `a -> b` and block `k` (0 if they meet): for two
/// disjoint convex polygons it is reached at a vertex of one of them.
fn segment_box_dist_sq(a: DVec2, b: DVec2, k: &Block) -> f64 {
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
fn nearest_on_segment(p: DVec2, a: DVec2, b: DVec2) -> DVec2 {
    let d = b - a;
    let l = d.length_squared();
    if l == 0.0 {
        return a;
    }
    a + d * ((p - a).dot(d) / l).clamp(0.0, 1.0)
}

/// The part of segment `a -> b` inside the closed disc, if any.
fn clip_to_disc(a: DVec2, b: DVec2, c: DVec2, radius: f64) -> Option<(DVec2, DVec2)> {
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
fn ray_into_grown(p: DVec2, d: DVec2, b: &Block, r: f64, limit: f64) -> f64 {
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

/// The spread of the shortest path's length over jittered draws of the blocks.
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct JitterSpread {
    /// The seed of the draws: draw k places the blocks of fresh trial k of `evaluate --seed`.
    pub seed: u64,
    /// How many draws.
    pub draws: u32,
    /// Each draw's shortest path length (`None`: no path).
    pub lengths: Vec<Option<f64>>,
    /// The shortest of them, over the draws with a path.
    pub min: Option<f64>,
    /// Their median (the mean of the middle two for an even count).
    pub median: Option<f64>,
    /// The longest of them.
    pub max: Option<f64>,
    /// Draws with no path at all.
    pub no_path: u32,
}

/// An environment's difficulty: `hexevo envs difficulty`'s numbers (docs in the module
/// comment; the README's CLI section lists the JSON fields).
#[derive(Clone, Debug, PartialEq, Serialize)]
pub struct Difficulty {
    /// The environment's name.
    pub name: String,
    /// Its block count.
    pub blocks: usize,
    /// The start area's centre, where the path starts.
    pub start: [f64; 2],
    /// The goal.
    pub goal: [f64; 2],
    /// The goal radius: the path ends on this circle.
    pub goal_radius: f64,
    /// The footprint disc's radius.
    pub footprint_radius: f64,
    /// The straight line from the start area's centre to the goal circle, units.
    pub straight: f64,
    /// The shortest footprint path over the nominal blocks, units (`None`: no path).
    pub path: Option<f64>,
    /// `path / straight` (1 where the start is already in the goal circle).
    pub detour: Option<f64>,
    /// The narrowest clearance along the path, units.
    pub clearance: Option<f64>,
    /// The path's vertices: the start, its turns, its end on the goal circle.
    pub waypoints: Vec<[f64; 2]>,
    /// The search's resolution (polygons reach this far outside the round corners).
    pub resolution: f64,
    /// The spread over jittered draws (`None` when no draws were asked for).
    pub jitter: Option<JitterSpread>,
}

impl Difficulty {
    /// The difficulty of `env` in the world of `colony` and `robot` (the environment's own
    /// goal and start where it gives them), with `draws` jittered draws keyed by `seed`
    /// (0 draws: the nominal blocks only, as the studio's editor shows).
    pub fn of(
        env: &Environment,
        colony: &ColonyParams,
        robot: &RobotParams,
        draws: u32,
        seed: u64,
    ) -> Self {
        let geo = Geometry::new(colony, robot, env);
        let blocks = env.nominal_blocks(colony);
        let route = geo.shortest_path(&blocks);
        let straight = geo.straight();
        let jitter = (draws > 0).then(|| {
            let mut placed = Vec::with_capacity(env.blocks.len());
            let lengths: Vec<Option<f64>> = (0..draws)
                .map(|k| {
                    let key = TrialKey::fresh(seed, k as u64);
                    env.place_blocks(colony, key.stream(Purpose::Jitter), &mut placed);
                    geo.shortest_path(&placed).map(|r| r.length)
                })
                .collect();
            spread(seed, lengths)
        });
        Self {
            name: env.name.clone(),
            blocks: env.blocks.len(),
            start: geo.start().into(),
            goal: geo.goal().into(),
            goal_radius: geo.goal_radius,
            footprint_radius: geo.footprint_radius(),
            straight,
            path: route.as_ref().map(|r| r.length),
            detour: route.as_ref().map(|r| detour(r.length, straight)),
            clearance: route.as_ref().map(|r| geo.clearance(r, &blocks)),
            waypoints: route
                .map(|r| r.points.iter().map(|&p| p.into()).collect())
                .unwrap_or_default(),
            resolution: geo.resolution(),
            jitter,
        }
    }

    /// The nominal lines (path, detour ratio, clearance): what the studio's editor shows,
    /// as `(quantity, value with units)`.
    pub fn nominal_lines(&self) -> Vec<(String, String)> {
        let none = || "none: the footprint cannot reach the goal".to_string();
        vec![
            (
                "shortest path".into(),
                self.path.map_or_else(none, |p| {
                    format!(
                        "{p:.1} units (footprint disc r = {:.2}, nominal blocks)",
                        self.footprint_radius
                    )
                }),
            ),
            (
                "detour ratio".into(),
                self.detour
                    .map_or("-".into(), |d| format!("{d:.3} (path / straight line)")),
            ),
            (
                "narrowest clearance".into(),
                self.clearance.map_or("-".into(), |c| {
                    format!("{c:.1} units (footprint to blocks or walls, centred in the tightest passage)")
                }),
            ),
        ]
    }

    /// Every line of `hexevo envs difficulty`'s table, as `(quantity, value with units)`.
    pub fn lines(&self) -> Vec<(String, String)> {
        let mut out = vec![
            (
                "start".into(),
                format!(
                    "({:.1}, {:.1}), the start area's centre",
                    self.start[0], self.start[1]
                ),
            ),
            (
                "goal".into(),
                format!(
                    "({:.1}, {:.1}), reached within {:.1} units",
                    self.goal[0], self.goal[1], self.goal_radius
                ),
            ),
            (
                "straight line".into(),
                format!("{:.1} units (start to the goal circle)", self.straight),
            ),
        ];
        out.extend(self.nominal_lines());
        if let Some(j) = &self.jitter {
            let f = |v: Option<f64>| v.map_or("-".into(), |v| format!("{v:.1}"));
            out.push((
                "jittered path".into(),
                format!(
                    "min {} / median {} / max {} units over {} draws (seed {}), {} without a path",
                    f(j.min),
                    f(j.median),
                    f(j.max),
                    j.draws,
                    j.seed,
                    j.no_path
                ),
            ));
        }
        out.push((
            "resolution".into(),
            format!(
                "lengths exact for a footprint up to {:.3} units larger",
                self.resolution
            ),
        ));
        out
    }

    /// [`Difficulty::lines`] as aligned text, one line each, every line starting with
    /// `prefix` (`"# "` in `envs show`, so its output stays a TOML file).
    pub fn table(&self, prefix: &str) -> String {
        let lines = self.lines();
        let w = lines.iter().map(|(k, _)| k.len()).max().unwrap_or(0);
        lines
            .iter()
            .map(|(k, v)| format!("{prefix}{k:<w$}  {v}\n"))
            .collect()
    }
}

fn detour(path: f64, straight: f64) -> f64 {
    if straight > 0.0 {
        path / straight
    } else {
        1.0
    }
}

fn spread(seed: u64, lengths: Vec<Option<f64>>) -> JitterSpread {
    let mut ok: Vec<f64> = lengths.iter().flatten().copied().collect();
    ok.sort_by(f64::total_cmp);
    let median = match ok.len() {
        0 => None,
        n if n % 2 == 1 => Some(ok[n / 2]),
        n => Some(0.5 * (ok[n / 2 - 1] + ok[n / 2])),
    };
    JitterSpread {
        seed,
        draws: lengths.len() as u32,
        no_path: lengths.iter().filter(|l| l.is_none()).count() as u32,
        min: ok.first().copied(),
        median,
        max: ok.last().copied(),
        lengths,
    }
}

/// What [`first_seed_with_detour`] found: the seed, its environment and its difficulty.
#[derive(Clone, Debug, PartialEq)]
pub struct DetourSeed {
    /// The first seed that meets the rule.
    pub seed: u64,
    /// `envs generate --seed SEED`'s environment.
    pub env: Environment,
    /// Its difficulty (with the asked-for jittered draws).
    pub difficulty: Difficulty,
}

/// The study plan's layout rule: the first seed in `from .. from + tries` whose `envs
/// generate` environment (`blocks` blocks, named `name` or `random-<seed>`) has a nominal
/// shortest footprint path `>= min_detour` times the straight line (a layout with no path
/// does not qualify). Its difficulty is
/// computed with `draws` jittered draws keyed by `jitter_seed`. `Err` says why none
/// qualifies (naming the largest detour seen) or why a layout could not be generated.
#[allow(clippy::too_many_arguments)]
pub fn first_seed_with_detour(
    colony: &ColonyParams,
    robot: &RobotParams,
    blocks: usize,
    name: Option<&str>,
    from: u64,
    tries: u64,
    min_detour: f64,
    draws: u32,
    jitter_seed: u64,
) -> Result<DetourSeed, String> {
    let mut best: Option<(u64, f64)> = None;
    for seed in (0..tries).map_while(|i| from.checked_add(i)) {
        let name = name.map_or_else(|| format!("random-{seed}"), str::to_string);
        let env = Environment::generate(
            &name,
            blocks,
            colony,
            robot,
            Stream::new(seed, Purpose::Environment),
        )?;
        let nominal = Difficulty::of(&env, colony, robot, 0, jitter_seed);
        // A layout with no path at all does not qualify: the goal must be reachable.
        let Some(ratio) = nominal.detour else {
            continue;
        };
        if ratio >= min_detour {
            let difficulty = if draws > 0 {
                Difficulty::of(&env, colony, robot, draws, jitter_seed)
            } else {
                nominal
            };
            return Ok(DetourSeed {
                seed,
                env,
                difficulty,
            });
        }
        if best.is_none_or(|(_, b)| ratio > b) {
            best = Some((seed, ratio));
        }
    }
    let last = from.saturating_add(tries.max(1) - 1);
    Err(match best {
        Some((s, b)) => format!(
            "no seed in {from}..={last} has a footprint path >= {min_detour} x the straight line (the largest: seed {s}, {b:.3} x)"
        ),
        None => format!("no seed in {from}..={last} has a footprint path to the goal"),
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::experiment::ExperimentConfig;

    fn world(blocks: Vec<[f64; 2]>) -> (ColonyParams, RobotParams, Environment) {
        let cfg = ExperimentConfig::shipped();
        (cfg.colony, cfg.robot, Environment::new("test", blocks))
    }

    #[test]
    fn the_open_colony_is_the_straight_line() {
        let (c, r, env) = world(vec![]);
        let d = Difficulty::of(&env, &c, &r, 5, 1);
        let straight = (DVec2::from(r.start) - DVec2::from(c.goal)).length() - c.goal_radius;
        assert_eq!(d.straight, straight);
        let path = d.path.unwrap();
        assert!(
            path >= straight && path <= straight + 1e-9,
            "{path} vs {straight}"
        );
        assert_eq!(d.waypoints.len(), 2);
        // The passage is the colony between the top and bottom walls.
        let want = (300.0 - 2.0 * 450f64.sqrt()) / 2.0;
        assert!((d.clearance.unwrap() - want).abs() < 1e-9, "{d:?}");
        let j = d.jitter.unwrap();
        assert_eq!((j.min, j.max, j.no_path), (Some(path), Some(path), 0));
    }

    /// A wall of blocks across the colony at x = 150 with one gap: the footprint must go
    /// through the gap, around the gap's corner (grown by r: a quarter circle of radius r
    /// round the block's corner), and the length has a closed form.
    #[test]
    fn a_wall_with_one_gap_goes_through_the_gap() {
        // Blocks at x = 150 cover x in [135, 165], y in [0, 210]; the gap is y in [210, 300].
        let blocks: Vec<[f64; 2]> = (0..7).map(|i| [150.0, 15.0 + 30.0 * i as f64]).collect();
        let (c, r, env) = world(blocks);
        let geo = Geometry::new(&c, &r, &env);
        let placed = env.nominal_blocks(&c);
        let route = geo.shortest_path(&placed).expect("a path through the gap");
        // Exact: a tangent from the start to the circle of radius rr round the corner
        // (135, 210), its arc down to the bottom of that circle, 30 units along the grown
        // block's bottom side y = 210 + rr, the arc of the circle round (165, 210) and a
        // tangent towards the goal. Angles are atan2(y, x) with y pointing down.
        let rr = 450f64.sqrt();
        // The start and the goal as the configuration has them (on one line, y = 150).
        let s = DVec2::from(r.start);
        let g = DVec2::from(c.goal);
        assert_eq!(
            s.y, g.y,
            "the closed form below assumes start and goal level"
        );
        let (c1, c2) = (DVec2::new(135.0, 210.0), DVec2::new(165.0, 210.0));
        let tangent = |p: DVec2, c: DVec2| ((p - c).length_squared() - rr * rr).sqrt();
        let touch = |p: DVec2, c: DVec2| {
            let to = (p - c).y.atan2((p - c).x);
            (to, (rr / (p - c).length()).acos())
        };
        let tau = std::f64::consts::TAU;
        let down = std::f64::consts::FRAC_PI_2;
        let (to_s, off_s) = touch(s, c1);
        let a1 = (to_s - off_s - down).rem_euclid(tau);
        let (to_g, off_g) = touch(g, c2);
        let a2 = (down - to_g - off_g).rem_euclid(tau);
        assert!(a1 < 1.0 && a2 < 1.0, "{a1} {a2}");
        let (t1, t2) = (tangent(s, c1), tangent(g, c2));
        // The path to the goal point, less the goal radius (the last leg points at it).
        let exact = t1 + rr * a1 + 30.0 + rr * a2 + t2 - c.goal_radius;
        let bound = geo.resolution() * (a1 + a2) + 1e-9;
        assert!(
            route.length >= exact - 1e-9 && route.length <= exact + bound,
            "{} vs exact {exact} (+{bound})",
            route.length
        );
        assert!(
            route.points.iter().all(|p| geo.free(*p, &placed)),
            "{route:?}"
        );
        // It goes through the gap: some vertex below the wall's end.
        assert!(route.points.iter().any(|p| p.y > 210.0 + rr));
        // The clearance is the gap: from the wall's end (y = 210) to the bottom wall.
        let want = (90.0 - 2.0 * rr) / 2.0;
        let got = geo.clearance(&route, &placed);
        assert!((got - want).abs() < 0.05, "{got} vs {want}");
    }

    #[test]
    fn a_closed_wall_has_no_path_and_a_gap_just_wide_enough_has_one() {
        let closed: Vec<[f64; 2]> = (0..10).map(|i| [150.0, 15.0 + 30.0 * i as f64]).collect();
        let (c, r, env) = world(closed.clone());
        let d = Difficulty::of(&env, &c, &r, 3, 7);
        assert_eq!((d.path, d.detour, d.clearance), (None, None, None));
        assert!(d.waypoints.is_empty());
        assert_eq!(d.jitter.unwrap().no_path, 3, "jitter of 10 keeps it shut");
        // A gap of 2r + 0.2 between two blocks (wider than 2 (r + delta)) lets it through;
        // 2r - 0.2 does not.
        let rr = 450f64.sqrt();
        for (gap, open) in [(2.0 * rr + 0.2, true), (2.0 * rr - 0.2, false)] {
            let mut blocks: Vec<[f64; 2]> = closed.clone();
            blocks.retain(|b| b[1] < 150.0);
            // Blocks above end at y = 150; one below starts at 150 + gap.
            let y0 = 150.0 + gap + 15.0;
            let mut y = y0;
            while y - 15.0 < 300.0 {
                blocks.push([150.0, y.min(285.0)]);
                y += 30.0;
            }
            let (c, r, env) = world(blocks);
            let d = Difficulty::of(&env, &c, &r, 0, 0);
            assert_eq!(d.path.is_some(), open, "gap {gap}: {d:?}");
            if open {
                assert!((d.clearance.unwrap() - 0.1).abs() < 0.01, "{d:?}");
            }
        }
    }

    #[test]
    fn the_start_in_a_block_or_the_goal_circle() {
        let (c, r, env) = world(vec![[45.0, 150.0]]);
        let d = Difficulty::of(&env, &c, &r, 0, 0);
        assert_eq!(d.path, None);
        let (c, r, mut env) = world(vec![]);
        env.start = Some([270.0, 150.0]);
        let d = Difficulty::of(&env, &c, &r, 0, 0);
        assert_eq!((d.straight, d.path, d.detour), (0.0, Some(0.0), Some(1.0)));
    }

    #[test]
    fn paths_are_free_and_results_repeat() {
        let cfg = ExperimentConfig::shipped();
        for name in [
            "central-mountain",
            "double-ridge",
            "random-two",
            "single-left-ridge",
        ] {
            let env = crate::experiment::load_environment(name, &cfg).unwrap();
            let a = Difficulty::of(&env, &cfg.colony, &cfg.robot, 6, 1000003);
            let b = Difficulty::of(&env, &cfg.colony, &cfg.robot, 6, 1000003);
            assert_eq!(format!("{a:?}"), format!("{b:?}"), "{name}");
            let geo = Geometry::new(&cfg.colony, &cfg.robot, &env);
            let blocks = env.nominal_blocks(&cfg.colony);
            let path = a.path.expect(name);
            assert!(path >= a.straight, "{name}");
            // Every leg is free for the real footprint, densely sampled.
            for w in a.waypoints.windows(2) {
                let (p, q) = (DVec2::from(w[0]), DVec2::from(w[1]));
                for i in 0..=200 {
                    let x = p + (q - p) * (i as f64 / 200.0);
                    assert!(geo.free(x, &blocks), "{name}: {x} collides");
                }
            }
            let sum: f64 = a
                .waypoints
                .windows(2)
                .map(|w| (DVec2::from(w[1]) - DVec2::from(w[0])).length())
                .sum();
            assert!((sum - path).abs() < 1e-9, "{name}: {sum} vs {path}");
            let end = DVec2::from(*a.waypoints.last().unwrap());
            assert!((end - geo.goal()).length() <= 15.0 + 1e-9);
        }
    }

    #[test]
    fn jitter_draws_are_the_fresh_trials_blocks() {
        let cfg = ExperimentConfig::shipped();
        let env = crate::experiment::load_environment("random-two", &cfg).unwrap();
        let d = Difficulty::of(&env, &cfg.colony, &cfg.robot, 4, 99);
        let world = cfg.world();
        let geo = Geometry::new(&cfg.colony, &cfg.robot, &env);
        let j = d.jitter.unwrap();
        for k in 0..4u64 {
            let mut blocks = Vec::new();
            crate::sim::trial::place_blocks(
                &world,
                &env,
                &TrialKey::fresh(99, k),
                true,
                &mut blocks,
            );
            assert_eq!(
                j.lengths[k as usize],
                geo.shortest_path(&blocks).map(|r| r.length)
            );
        }
    }

    #[test]
    fn the_first_seed_meets_the_rule_and_none_before_it_does() {
        let cfg = ExperimentConfig::shipped();
        let (c, r) = (&cfg.colony, &cfg.robot);
        let found = first_seed_with_detour(c, r, 8, None, 1, 200, 1.3, 0, 5).unwrap();
        assert!(found.difficulty.detour.unwrap() >= 1.3);
        assert_eq!(found.env.name, format!("random-{}", found.seed));
        for s in 1..found.seed {
            let e =
                Environment::generate("x", 8, c, r, Stream::new(s, Purpose::Environment)).unwrap();
            let d = Difficulty::of(&e, c, r, 0, 5);
            assert!(d.detour.unwrap() < 1.3, "seed {s}");
        }
        let e = first_seed_with_detour(c, r, 8, None, 1, 3, 50.0, 0, 5).unwrap_err();
        assert!(e.starts_with("no seed in 1..=3"), "{e}");
    }
}
