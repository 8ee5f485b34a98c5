//! [`RuleSet`]: grasp rules and `possible_grasps`, compiled to lookup tables.
//!
//! Semantics (DESIGN §4): a rule is a list of (gripper pattern, handle pattern) pairs and a
//! verdict. Patterns are regular expressions matched against the **whole** name; a handle
//! pattern `""` matches only "holds nothing". A rule *applies* to a grasp vector when every
//! gripper selected by a pair's gripper pattern holds a handle matching that pair's handle
//! pattern (holding nothing = the empty name). The first applicable rule decides; when none
//! applies the vector is refused. No rules at all (`None`) = everything allowed.
//! Independently, a gripper with `possible_handles` may hold only those handles, and a
//! vector holding every grasp of a set that automatic pruning found infeasible is refused.
//!
//! The regular expressions are evaluated once, at compile time of the set, against every
//! (gripper, handle-or-nothing) pair; judging a vector is then `O(rules x grippers)` table
//! lookups, without allocation.

use regex::Regex;

use super::{FactoryError, NO_HANDLE};
use crate::ir::TaskIr;

/// Why a grasp vector is kept or refused.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum Verdict {
    /// No rules: everything allowed.
    AllowedNoRules,
    /// Decided by the rule of this index (its verdict is `allow`).
    Rule {
        /// Index of the rule in the task.
        rule: usize,
        /// The rule's verdict.
        allow: bool,
    },
    /// Rules exist and none applies.
    NoRuleApplies,
    /// A gripper holds a handle outside its `possible_handles`.
    NotPossible {
        /// Index of the gripper.
        gripper: u16,
        /// Index of the handle.
        handle: u16,
    },
    /// The vector holds every grasp of a set found infeasible by automatic pruning.
    Pruned {
        /// Index of the set in [`RuleSet::with_pruned`]'s list.
        set: usize,
    },
}

impl Verdict {
    /// Whether the vector is kept.
    pub fn allowed(self) -> bool {
        matches!(
            self,
            Verdict::AllowedNoRules | Verdict::Rule { allow: true, .. }
        )
    }
}

/// Compiled rules and possible grasps of a task.
#[derive(Clone, Debug)]
pub struct RuleSet {
    grippers: usize,
    /// Row stride: handles + 1 (slot 0 = holds nothing).
    stride: usize,
    /// Per rule, `accept[g * stride + slot]`.
    rules: Option<Vec<(Vec<bool>, bool)>>,
    /// `possible[g * stride + slot]`.
    possible: Vec<bool>,
    /// Grasp sets found infeasible: per set, (gripper, handle) pairs.
    pruned: Vec<Vec<(u16, u16)>>,
}

fn full_match(rule: usize, pattern: &str) -> Result<Regex, FactoryError> {
    Regex::new(&format!("^(?:{pattern})$")).map_err(|source| FactoryError::InvalidRulePattern {
        rule,
        pattern: pattern.to_owned(),
        source,
    })
}

impl RuleSet {
    /// Compiles the rules and `possible_handles` of a task.
    pub fn new(ir: &TaskIr) -> Result<Self, FactoryError> {
        let grippers = ir.grippers.len();
        let stride = ir.handles.len() + 1;
        let rules = match &ir.rules {
            None => None,
            Some(rules) => {
                let mut compiled = Vec::with_capacity(rules.len());
                for (ri, rule) in rules.iter().enumerate() {
                    let mut accept = vec![true; grippers * stride];
                    for (gp, hp) in &rule.grasps {
                        let gre = full_match(ri, gp)?;
                        let hre = full_match(ri, hp)?;
                        for (gi, gripper) in ir.grippers.iter().enumerate() {
                            if !gre.is_match(&gripper.name) {
                                continue;
                            }
                            let row = &mut accept[gi * stride..(gi + 1) * stride];
                            row[0] &= hre.is_match("");
                            for (hi, handle) in ir.handles.iter().enumerate() {
                                row[hi + 1] &= hre.is_match(&handle.name);
                            }
                        }
                    }
                    compiled.push((accept, rule.allow));
                }
                Some(compiled)
            }
        };
        let mut possible = vec![true; grippers * stride];
        for (gi, gripper) in ir.grippers.iter().enumerate() {
            if let Some(allowed) = &gripper.possible_handles {
                for name in allowed {
                    if !ir.handles.iter().any(|h| &h.name == name) {
                        return Err(FactoryError::UnknownPossibleHandle {
                            gripper: gripper.name.clone(),
                            handle: name.clone(),
                        });
                    }
                }
                for (hi, handle) in ir.handles.iter().enumerate() {
                    possible[gi * stride + hi + 1] = allowed.iter().any(|n| n == &handle.name);
                }
            }
        }
        Ok(RuleSet {
            grippers,
            stride,
            rules,
            possible,
            pruned: Vec::new(),
        })
    }

    /// Also refuses every vector that holds all the grasps of one of `sets` (gripper and
    /// handle names), e.g. the states automatic pruning found infeasible: a vector with more
    /// grasps than an infeasible one has fewer configurations still.
    pub fn with_pruned(
        mut self,
        ir: &TaskIr,
        sets: &[Vec<(String, String)>],
    ) -> Result<Self, FactoryError> {
        for set in sets {
            let mut pairs = Vec::with_capacity(set.len());
            for (gripper, handle) in set {
                let g = ir.grippers.iter().position(|x| &x.name == gripper);
                let h = ir.handles.iter().position(|x| &x.name == handle);
                match (g, h) {
                    (Some(g), Some(h)) => pairs.push((g as u16, h as u16)),
                    _ => {
                        return Err(FactoryError::UnknownPrunedGrasp {
                            gripper: gripper.clone(),
                            handle: handle.clone(),
                        })
                    }
                }
            }
            self.pruned.push(pairs);
        }
        Ok(self)
    }

    #[inline]
    fn slot(handle: u16) -> usize {
        if handle == NO_HANDLE {
            0
        } else {
            handle as usize + 1
        }
    }

    /// Judges a grasp vector (one handle index or [`NO_HANDLE`] per gripper).
    pub fn judge(&self, grasps: &[u16]) -> Verdict {
        debug_assert_eq!(grasps.len(), self.grippers);
        for (g, &h) in grasps.iter().enumerate() {
            if !self.possible[g * self.stride + Self::slot(h)] {
                return Verdict::NotPossible {
                    gripper: g as u16,
                    handle: h,
                };
            }
        }
        for (set, pairs) in self.pruned.iter().enumerate() {
            if pairs.iter().all(|&(g, h)| grasps[g as usize] == h) {
                return Verdict::Pruned { set };
            }
        }
        let Some(rules) = &self.rules else {
            return Verdict::AllowedNoRules;
        };
        for (ri, (accept, allow)) in rules.iter().enumerate() {
            let applies = grasps
                .iter()
                .enumerate()
                .all(|(g, &h)| accept[g * self.stride + Self::slot(h)]);
            if applies {
                return Verdict::Rule {
                    rule: ri,
                    allow: *allow,
                };
            }
        }
        Verdict::NoRuleApplies
    }

    /// Number of rules (`None` when the task has none).
    pub fn rule_count(&self) -> Option<usize> {
        self.rules.as_ref().map(Vec::len)
    }
}
