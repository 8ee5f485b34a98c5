//! [`CompileSummary`]: the counts the CLI prints (text via `Display`, JSON via serde).

use std::fmt;

use serde::Serialize;

use crate::controllers::ControllerSet;
use crate::factory::{Graph, Verdict};
use crate::ir::TaskIr;

/// What one rule did.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct RuleSummary {
    /// Index of the rule in the task file.
    pub rule: usize,
    /// Its verdict.
    pub allow: bool,
    /// Grasp vectors it decided (first applicable rule).
    pub decided: usize,
    /// Grasp vectors it removed (`decided` when `allow` is false, else 0).
    pub removed: usize,
}

/// Counts of a compilation.
#[derive(Clone, Debug, PartialEq, Eq, Serialize)]
pub struct CompileSummary {
    /// Task name.
    pub task: String,
    /// Grasp states.
    pub grasp_states: usize,
    /// Waypoint states.
    pub waypoint_states: usize,
    /// All states.
    pub states: usize,
    /// Transitions (including sub-transitions and level-set transitions).
    pub transitions: usize,
    /// Controllers.
    pub controllers: usize,
    /// Numerical constraints.
    pub constraints: usize,
    /// Distinct grasp vectors examined.
    pub vectors_considered: usize,
    /// Per rule (empty without rules).
    pub rules: Vec<RuleSummary>,
    /// Vectors refused because no rule applied.
    pub refused_no_rule_applies: usize,
    /// Vectors refused by `possible_grasps`.
    pub refused_possible_grasps: usize,
    /// Vectors refused by automatic pruning (`--prune auto`).
    #[serde(skip_serializing_if = "is_zero")]
    pub refused_pruned: usize,
}

impl CompileSummary {
    /// Counts a compiled graph.
    pub fn new(task: &TaskIr, graph: &Graph, controllers: &ControllerSet) -> Self {
        let mut rules: Vec<RuleSummary> = task
            .rules
            .iter()
            .flatten()
            .enumerate()
            .map(|(i, r)| RuleSummary {
                rule: i,
                allow: r.allow,
                decided: 0,
                removed: 0,
            })
            .collect();
        let mut no_rule = 0;
        let mut possible = 0;
        let mut pruned = 0;
        let kept = (0..graph.grasps.len()).map(|i| graph.grasps.verdict(i));
        let refused = graph.grasps.refused().map(|(_, v)| v);
        for verdict in kept.chain(refused) {
            match verdict {
                Verdict::Rule { rule, allow } => {
                    rules[rule].decided += 1;
                    if !allow {
                        rules[rule].removed += 1;
                    }
                }
                Verdict::NoRuleApplies => no_rule += 1,
                Verdict::NotPossible { .. } => possible += 1,
                Verdict::Pruned { .. } => pruned += 1,
                Verdict::AllowedNoRules => {}
            }
        }
        CompileSummary {
            task: task.name.clone(),
            grasp_states: graph.grasp_state_count(),
            waypoint_states: graph.waypoint_state_count(),
            states: graph.states.len(),
            transitions: graph.transitions.len(),
            controllers: controllers.len(),
            constraints: graph.constraints.len(),
            vectors_considered: graph.grasps.len() + graph.grasps.refused_count(),
            rules,
            refused_no_rule_applies: no_rule,
            refused_possible_grasps: possible,
            refused_pruned: pruned,
        }
    }
}

fn is_zero(n: &usize) -> bool {
    *n == 0
}

impl fmt::Display for CompileSummary {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        writeln!(f, "task `{}`", self.task)?;
        writeln!(
            f,
            "  states:       {} ({} grasp states, {} waypoint states)",
            self.states, self.grasp_states, self.waypoint_states
        )?;
        writeln!(f, "  transitions:  {}", self.transitions)?;
        writeln!(f, "  controllers:  {}", self.controllers)?;
        writeln!(f, "  constraints:  {}", self.constraints)?;
        writeln!(
            f,
            "  grasp vectors: {} examined, {} kept",
            self.vectors_considered, self.grasp_states
        )?;
        for r in &self.rules {
            writeln!(
                f,
                "  rule {} ({}): decided {}, removed {}",
                r.rule,
                if r.allow { "allow" } else { "refuse" },
                r.decided,
                r.removed
            )?;
        }
        if self.refused_no_rule_applies > 0 {
            writeln!(
                f,
                "  no rule applies: removed {}",
                self.refused_no_rule_applies
            )?;
        }
        if self.refused_possible_grasps > 0 {
            writeln!(
                f,
                "  outside possible_grasps: removed {}",
                self.refused_possible_grasps
            )?;
        }
        if self.refused_pruned > 0 {
            writeln!(
                f,
                "  found infeasible by --prune auto: removed {}",
                self.refused_pruned
            )?;
        }
        Ok(())
    }
}
