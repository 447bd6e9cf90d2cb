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
//! arithmetic with the crate's own sin/cos ([`sin_cos_deg`](super::geom::sin_cos_deg)): the
//! same numbers on every machine and thread count.

use serde::Serialize;

use super::env::Environment;
use super::params::{ColonyParams, RobotParams};
use super::rng::{Purpose, Stream};
use super::trial::TrialKey;

/// Jittered draws `hexevo envs difficulty` takes by default.
pub const DEFAULT_DRAWS: u32 = 30;

/// The most jittered draws one call takes.
pub const MAX_DRAWS: u32 = 10_000;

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

mod geometry;
mod primitives;
#[cfg(test)]
mod tests;

pub use geometry::{Geometry, Route, ARC_SEGMENTS, CLEARANCE_STEP};
