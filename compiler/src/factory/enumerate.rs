//! [`enumerate_grasps`]: the grasp vectors the rules allow, and the grasp edges between them.
//!
//! As HPP's factory, every grasp vector (no handle held twice) is a state when the
//! [`RuleSet`] allows it, whether or not it is reachable through allowed vectors; a grasp
//! edge joins two kept vectors that differ by one grasp. The search starts from the
//! all-empty vector, `free`, which is kept only when the rules allow it (a graph where the
//! robot always holds something has no `free`, as HPP's). Breadth-first, in two phases so
//! that the common case keeps its order: first from `free` and every kept vector, for
//! every gripper holding nothing (in gripper order) and every handle nobody holds (in
//! handle order), the vector with that grasp added is judged; allowed vectors are kept
//! (once) and the edge recorded (from a kept vector), refused ones are recorded with their
//! verdict (the statistics of what the rules removed, `free` included when refused). Then
//! the search goes on through the refused vectors, in discovery order, for allowed vectors
//! beyond them (an assembly sequence whose states all name every gripper: `"^$"` for the
//! empty ones): those are kept and expanded as well. Kept vectors are thus in order of
//! their number of grasps (fewest first) when every one is one grasp from another kept
//! vector or from `free`.

use std::collections::HashMap;

use super::{FactoryError, RuleSet, Verdict, NO_HANDLE};

/// A grasp edge: vector `to` is vector `from` plus `gripper` holding `handle`.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct GraspEdge {
    /// Index of the smaller vector in [`GraspEnumeration`].
    pub from: u32,
    /// Index of the larger vector.
    pub to: u32,
    /// The gripper that grasps.
    pub gripper: u16,
    /// The handle it grasps.
    pub handle: u16,
}

/// The kept grasp vectors, the grasp edges between them and the refused vectors.
#[derive(Clone, Debug)]
pub struct GraspEnumeration {
    grippers: usize,
    vectors: Vec<u16>,
    verdicts: Vec<Verdict>,
    /// Grasp edges, in discovery order.
    pub edges: Vec<GraspEdge>,
    refused_vectors: Vec<u16>,
    refused_verdicts: Vec<Verdict>,
}

impl GraspEnumeration {
    /// Number of kept vectors (never 0: [`enumerate_grasps`] refuses rules that keep none).
    pub fn len(&self) -> usize {
        self.verdicts.len()
    }

    /// Whether no vector is kept.
    pub fn is_empty(&self) -> bool {
        self.verdicts.is_empty()
    }

    /// Number of grippers (the length of a vector).
    pub fn gripper_count(&self) -> usize {
        self.grippers
    }

    /// Kept vector `i`.
    #[inline]
    pub fn vector(&self, i: usize) -> &[u16] {
        &self.vectors[i * self.grippers..(i + 1) * self.grippers]
    }

    /// The verdict that kept vector `i`.
    pub fn verdict(&self, i: usize) -> Verdict {
        self.verdicts[i]
    }

    /// Refused vectors with their verdicts, in discovery order.
    pub fn refused(&self) -> impl Iterator<Item = (&[u16], Verdict)> {
        self.refused_verdicts.iter().enumerate().map(|(i, v)| {
            (
                &self.refused_vectors[i * self.grippers..(i + 1) * self.grippers],
                *v,
            )
        })
    }

    /// Number of refused vectors.
    pub fn refused_count(&self) -> usize {
        self.refused_verdicts.len()
    }

    /// The index of the kept vector `vector`, if it is kept (a linear search).
    pub fn position(&self, vector: &[u16]) -> Option<usize> {
        (0..self.len()).find(|&i| self.vector(i) == vector)
    }
}

/// Enumerates the grasp vectors of `handles` handles and `grippers` grippers allowed by
/// `rules`, searching from `free` (see the module doc).
pub fn enumerate_grasps(
    grippers: usize,
    handles: usize,
    rules: &RuleSet,
) -> Result<GraspEnumeration, FactoryError> {
    let free = vec![NO_HANDLE; grippers];
    let free_verdict = rules.judge(&free);
    let free_kept = free_verdict.allowed();
    let mut out = GraspEnumeration {
        grippers,
        vectors: Vec::new(),
        verdicts: Vec::new(),
        edges: Vec::new(),
        refused_vectors: Vec::new(),
        refused_verdicts: Vec::new(),
    };
    // Vector -> Some(kept index) / None (refused).
    let mut seen: HashMap<Box<[u16]>, Option<u32>> = HashMap::new();
    if free_kept {
        out.vectors.extend_from_slice(&free);
        out.verdicts.push(free_verdict);
        let _ = seen.insert(free.clone().into_boxed_slice(), Some(0));
    } else {
        out.refused_vectors.extend_from_slice(&free);
        out.refused_verdicts.push(free_verdict);
        let _ = seen.insert(free.clone().into_boxed_slice(), None);
    }
    // A refused `free` is expanded first, in phase 1 (its neighbours count in the
    // statistics as those of a kept vector would).
    let mut expand_free = !free_kept;
    let mut held = vec![false; handles];
    let mut next = vec![NO_HANDLE; grippers];
    let mut cursor = 0usize;
    // Phase 2: refused vectors to search beyond (their own list, so that the statistics
    // count only the vectors one grasp from a kept one); a refused `free`, first of them,
    // was expanded already.
    let mut beyond: Vec<u16> = Vec::new();
    let mut beyond_cursor = usize::from(!free_kept);
    let mut phase_one = true;
    loop {
        let from_kept = !expand_free && cursor < out.verdicts.len();
        if expand_free {
            next.copy_from_slice(&free);
            expand_free = false;
        } else if !from_kept {
            if phase_one {
                beyond.extend_from_slice(&out.refused_vectors);
                phase_one = false;
            }
            if beyond_cursor * grippers >= beyond.len() {
                break;
            }
            next.copy_from_slice(&beyond[beyond_cursor * grippers..(beyond_cursor + 1) * grippers]);
            beyond_cursor += 1;
        } else {
            next.copy_from_slice(out.vector(cursor));
        }
        held.fill(false);
        for &h in &next {
            if h != NO_HANDLE {
                held[h as usize] = true;
            }
        }
        for g in 0..grippers {
            if next[g] != NO_HANDLE {
                continue;
            }
            for (h, &taken) in held.iter().enumerate().take(handles) {
                if taken {
                    continue;
                }
                next[g] = h as u16;
                let to = match seen.get(next.as_slice()) {
                    Some(known) => *known,
                    None => {
                        let verdict = rules.judge(&next);
                        let index = if verdict.allowed() {
                            let index = out.verdicts.len() as u32;
                            out.vectors.extend_from_slice(&next);
                            out.verdicts.push(verdict);
                            Some(index)
                        } else {
                            if phase_one {
                                out.refused_vectors.extend_from_slice(&next);
                                out.refused_verdicts.push(verdict);
                            } else {
                                beyond.extend_from_slice(&next);
                            }
                            None
                        };
                        let _ = seen.insert(next.clone().into_boxed_slice(), index);
                        index
                    }
                };
                if let (true, Some(to)) = (from_kept, to) {
                    out.edges.push(GraspEdge {
                        from: cursor as u32,
                        to,
                        gripper: g as u16,
                        handle: h as u16,
                    });
                }
            }
            next[g] = NO_HANDLE;
        }
        if from_kept {
            cursor += 1;
        }
    }
    if out.is_empty() {
        return Err(FactoryError::EveryVectorRefused);
    }
    Ok(out)
}
