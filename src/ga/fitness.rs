//! The paper's fitness function (Fig. 5; docs/model.md, "Fitness").

use super::params::FitnessParams;
use crate::sim::TrialOutcome;

/// Fitness of one trial of a design with `sensors_off` sensors turned off.
///
/// Reached at step t: `50 sensors_off + 50 (T - t) + goal_bonus`, T the trial's own limit;
/// otherwise `6276 - 20 d`, d the final distance to the goal.
pub fn trial_fitness(p: &FitnessParams, sensors_off: u32, outcome: &TrialOutcome) -> f64 {
    match outcome.reached_at {
        Some(t) => {
            p.sensor_off_weight * sensors_off as f64
                + p.time_weight * (outcome.limit - t) as f64
                + p.goal_bonus
        }
        None => p.failure_constant - p.distance_weight * outcome.final_distance,
    }
}

/// The theoretical maximum: all sensors off, goal reached "at step 0".
pub fn max_fitness(p: &FitnessParams, limit: u32) -> f64 {
    p.sensor_off_weight * 12.0 + p.time_weight * limit as f64 + p.goal_bonus
}
