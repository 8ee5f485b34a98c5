//! [`PlannerSettings`]: budgets and tolerances of the manipulation planner.
//!
//! Conventions: distances are configuration-space distances (the weighted norm of
//! `q1 ⊖ q0`, rad and m mixed as in HPP), durations are wall-clock [`Duration`]s, velocity
//! limits in rad/s or m/s, acceleration limits in rad/s² or m/s².

use std::time::Duration;

use crate::artifact::PlannerDef;
use crate::stop::StopFlag;

/// The share of the budgets the search walks a state sequence for when the goal leaves
/// the objects' poses free and the task sets no share.
pub const AUTO_SEQUENCE_WALK: f64 = 0.5;

/// Settings of [`super::plan`] and of the layers it drives.
#[derive(Clone, Debug, PartialEq)]
pub struct PlannerSettings {
    /// Manipulation-RRT iterations before giving up (one iteration extends every connected
    /// component once).
    pub max_iterations: usize,
    /// Wall-clock budget of the roadmap search; planning ends with diagnostics when it is
    /// spent.
    pub time_budget: Duration,
    /// Attempts at sampling goal configurations when the goal is a state plus object poses.
    pub goal_sample_attempts: usize,
    /// Goal configurations kept (each becomes a connected component of the roadmap).
    pub goal_samples: usize,
    /// A valid prefix shorter than this (configuration-space distance) does not make a node.
    pub min_extension: f64,
    /// Nearest nodes of each other component tried when connecting a new node.
    pub connect_neighbours: usize,
    /// Random-shortcut iterations.
    pub shortcut_iterations: usize,
    /// Wall-clock budget of the random shortcut.
    pub shortcut_time_budget: Duration,
    /// Largest step (configuration-space distance) between two samples of the time
    /// parameterisation grid.
    pub timing_grid_step: f64,
    /// Velocity limit used for joints whose model gives none (rad/s or m/s).
    pub default_velocity_limit: f64,
    /// Acceleration limit of every joint (rad/s² or m/s²); URDF gives none.
    pub acceleration_limit: f64,
    /// Fraction (0, 1] of the model's velocity limits the plan may use.
    pub velocity_scale: f64,
    /// Error threshold of every projection (norm of the stacked constraint error; m and rad
    /// mixed, HPP's `errorThreshold`).
    pub error_threshold: f64,
    /// Newton iterations of one projection.
    pub projection_iterations: usize,
    /// Step of the progressive path projection (configuration-space distance).
    pub path_projection_step: f64,
    /// Clearance (m) under which a moving pair stops continuous collision checking.
    pub collision_tolerance_m: f64,
    /// Penetration (m) tolerated between a placed object and its support.
    pub contact_penetration_m: f64,
    /// Largest configuration-space distance by which a start configuration that satisfies
    /// the constraints of no state (a named posture slightly off balance, a box a hair above
    /// its table) may be projected onto the nearest state; 0 refuses any settling.
    pub settle_distance: f64,
    /// Largest deviation (m or rad per coordinate) of a partial goal's given coordinates when
    /// they admit no exact projection ([`super::Goal::Partial`]); 0 keeps them exact.
    pub goal_tolerance: f64,
    /// Probability that an extension takes a transition bringing its tree one graph state
    /// closer to the other end of the problem (shortest state sequences), instead of M-RRT's
    /// draw by weight (0: plain M-RRT, as HPP).
    pub state_guidance: f64,
    /// Share (0 to 1) of the budgets the search first spends walking the start's tree along a
    /// shortest state sequence (depth first) before M-RRT goes on from the roadmap it leaves: at
    /// most that share of [`PlannerSettings::max_iterations`] extensions, within that share of
    /// [`PlannerSettings::time_budget`]; 0: M-RRT alone. `None`: [`AUTO_SEQUENCE_WALK`] for a goal
    /// that leaves the objects' poses free ([`super::Goal::Partial::frees_objects`]), else 0.
    pub sequence_walk: Option<f64>,
    /// Threads (each with its own planning context) the search's extensions are spread
    /// over. The plan does not depend on it: only the time it takes does.
    pub search_threads: usize,
    /// A request to stop: the search and the shortcut end at their next iteration when it
    /// is raised (the search with [`super::StopReason::Stopped`]).
    pub stop: StopFlag,
}

impl Default for PlannerSettings {
    fn default() -> Self {
        PlannerSettings {
            max_iterations: 5000,
            time_budget: Duration::from_secs(60),
            goal_sample_attempts: 200,
            goal_samples: 4,
            min_extension: 1e-3,
            connect_neighbours: 2,
            shortcut_iterations: 50,
            shortcut_time_budget: Duration::from_secs(5),
            timing_grid_step: 0.05,
            default_velocity_limit: 1.0,
            acceleration_limit: 2.0,
            velocity_scale: 1.0,
            error_threshold: 1e-4,
            projection_iterations: 40,
            path_projection_step: 0.02,
            collision_tolerance_m: 1e-4,
            contact_penetration_m: 1e-3,
            settle_distance: 0.1,
            goal_tolerance: 0.02,
            state_guidance: 0.0,
            sequence_walk: None,
            search_threads: std::thread::available_parallelism().map_or(1, |n| n.get().min(4)),
            stop: StopFlag::default(),
        }
    }
}

impl PlannerSettings {
    /// The share of the budgets the search walks a state sequence for on `goal`
    /// ([`PlannerSettings::sequence_walk`]), in [0, 1].
    pub fn walk_share(&self, goal: &super::Goal) -> f64 {
        let auto = match goal {
            super::Goal::Partial {
                frees_objects: true,
                ..
            } => AUTO_SEQUENCE_WALK,
            _ => 0.0,
        };
        self.sequence_walk.unwrap_or(auto).clamp(0.0, 1.0)
    }

    /// The defaults, with what the task set in its artifact ([`PlannerDef`]) in their place.
    pub fn for_artifact(def: &PlannerDef) -> PlannerSettings {
        let mut s = PlannerSettings::default();
        if let Some(v) = def.error_threshold {
            s.error_threshold = v;
        }
        if let Some(v) = def.max_projection_iterations {
            s.projection_iterations = v;
        }
        if let Some(v) = def.max_iterations {
            s.max_iterations = v;
        }
        if let Some(v) = def.path_projection_step {
            s.path_projection_step = v;
        }
        if let Some(v) = def.state_guidance {
            s.state_guidance = v;
        }
        if def.sequence_walk.is_some() {
            s.sequence_walk = def.sequence_walk;
        }
        s
    }
}

#[cfg(test)]
mod tests {
    use super::{PlannerDef, PlannerSettings};

    #[test]
    fn an_artifact_setting_replaces_the_default_and_only_it() {
        let def = PlannerDef {
            error_threshold: Some(1e-3),
            max_projection_iterations: Some(20),
            ..PlannerDef::default()
        };
        let s = PlannerSettings::for_artifact(&def);
        assert_eq!(s.error_threshold, 1e-3);
        assert_eq!(s.projection_iterations, 20);
        let d = PlannerSettings::default();
        assert_eq!(s.max_iterations, d.max_iterations);
        assert_eq!(s.path_projection_step, d.path_projection_step);
        let unset = PlannerSettings::for_artifact(&PlannerDef::default());
        assert_eq!(
            unset,
            PlannerSettings {
                stop: unset.stop.clone(),
                ..d
            }
        );
    }
}
