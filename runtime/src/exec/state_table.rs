//! [`StateTable`]: the states of the constraint graph as grasp vectors over the scene's
//! grippers and handles, to recognise the state the measured world is in.
//!
//! Conventions: `grasps[g]` is the handle index (in [`super::Scene::handles`]) gripper `g`
//! holds, `None` for none; gripper and handle order as in the scene (artifact order).

use super::{ExecError, Scene};
use crate::artifact::{Artifact, WaypointKind};

/// One state of the graph.
#[derive(Clone, Debug, PartialEq)]
pub struct StateEntry {
    /// State name.
    pub name: String,
    /// Grasp vector.
    pub grasps: Vec<Option<usize>>,
    /// For a waypoint state, which waypoint.
    pub waypoint: Option<WaypointKind>,
}

/// One transition of the graph: which grasp it changes.
#[derive(Clone, Debug, PartialEq)]
pub struct TransitionEntry {
    /// Transition name.
    pub name: String,
    /// The gripper whose grasp changes, scene index.
    pub gripper: Option<usize>,
    /// The handle whose grasp changes, scene index.
    pub handle: Option<usize>,
}

/// The states (and transitions) of a graph.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct StateTable {
    /// Every state, artifact order.
    pub states: Vec<StateEntry>,
    /// Every transition, artifact order.
    pub transitions: Vec<TransitionEntry>,
}

impl StateTable {
    /// The states of `artifact`, resolved against `scene`.
    pub fn from_artifact(artifact: &Artifact, scene: &Scene) -> Result<StateTable, ExecError> {
        let mut states = Vec::with_capacity(artifact.states.len());
        for s in &artifact.states {
            let mut grasps = vec![None; scene.grippers.len()];
            for (g, h) in s.grasps.iter().enumerate().take(grasps.len()) {
                if let Some(h) = h {
                    grasps[g] =
                        Some(
                            scene
                                .handle_index(h)
                                .ok_or_else(|| ExecError::UnknownFrame {
                                    frame: h.clone(),
                                    needed_by: format!("state `{}`", s.name),
                                })?,
                        );
                }
            }
            states.push(StateEntry {
                name: s.name.clone(),
                grasps,
                waypoint: s.waypoint.as_ref().map(|w| w.kind),
            });
        }
        let transitions = artifact
            .transitions
            .iter()
            .map(|t| TransitionEntry {
                name: t.name.clone(),
                gripper: t.gripper.as_deref().and_then(|g| scene.gripper_index(g)),
                handle: t.handle.as_deref().and_then(|h| scene.handle_index(h)),
            })
            .collect();
        Ok(StateTable {
            states,
            transitions,
        })
    }

    /// The (non-waypoint) state with exactly these grasps.
    pub fn recognize(&self, grasps: &[Option<usize>]) -> Option<&StateEntry> {
        self.states
            .iter()
            .find(|s| s.waypoint.is_none() && s.grasps == grasps)
    }

    /// A transition by name.
    pub fn transition(&self, name: &str) -> Option<&TransitionEntry> {
        self.transitions.iter().find(|t| t.name == name)
    }

    /// A state by name.
    pub fn get(&self, name: &str) -> Option<&StateEntry> {
        self.states.iter().find(|s| s.name == name)
    }
}
