//! [`ReplayRecorder`]: what the report's 3-D replay shows — the collision geometry of every
//! body (primitives as parameters, meshes reduced by vertex clustering) and the world
//! placements `X_WL` of the links that carry it, sampled from the executed motion and from
//! every plan (the planned configurations through the model's forward kinematics).
//!
//! Encoding (read by `report/replay.js`): positions as little-endian `i16`, `p = origin +
//! range · k / 32767`; orientations as the (x, y, z) of the unit quaternion with `w ≥ 0`,
//! `i16` over `[-1, 1]` (`w` is recovered). Six `i16` per link per sample, samples every
//! [`REPLAY_PERIOD_S`] of simulated time, base64 in a JSON document. Links fixed in the
//! world are not sampled: their shapes carry their world placement. Units: m, s.

use std::fmt::Write;
use std::sync::Arc;

use crate::geometry::{load_mesh, load_mesh_bytes, TriangleMesh};
use crate::math::Se3;
use crate::model::{
    configuration, forward_kinematics, update_frame_placements, Data, GeometryShape, Model,
};
use crate::planner::Plan;

/// Simulated time between two replay samples (s): 25 Hz.
pub const REPLAY_PERIOD_S: f64 = 0.04;

/// Cells of the clustering grid along a mesh's largest extent (before coarsening).
const MESH_GRID: usize = 48;

/// What a body is, for its colour.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum BodyRole {
    /// A robot (it has a gripper).
    Robot,
    /// A manipulated object.
    Object,
    /// The environment.
    Environment,
}

/// One shape of the scene, encoded.
struct ShapeEntry {
    /// Index of its link in the sampled links, or `None` when fixed in the world.
    link: Option<usize>,
    /// `X_LG` (or `X_WG` when fixed).
    placement: Se3,
    /// JSON of the kind and parameters.
    json: String,
    role: BodyRole,
}

/// One plan's sampled link placements.
struct PlannedMotion {
    attempt: usize,
    /// Run time at which the plan's execution started (s); `None` until it starts.
    t0: Option<f64>,
    samples: usize,
    data: Vec<i16>,
}

/// Collects the replay's scene and motions during a run (see the module docs).
pub struct ReplayRecorder {
    model: Arc<Model>,
    data: Data,
    /// Frame indices of the sampled links.
    links: Vec<usize>,
    shapes: Vec<ShapeEntry>,
    notes: Vec<String>,
    origin: [f64; 3],
    range: f64,
    next_t: f64,
    executed_t0: Option<f64>,
    executed_samples: usize,
    executed: Vec<i16>,
    plans: Vec<PlannedMotion>,
    scratch_q: Vec<f64>,
}

impl ReplayRecorder {
    /// The scene of `model`; `role(body_index)` colours the bodies. A mesh that cannot be
    /// read is left out of the view and named in [`ReplayRecorder::notes`].
    pub fn new(model: Arc<Model>, role: impl Fn(usize) -> BodyRole) -> ReplayRecorder {
        let data = Data::new(&model);
        let mut links: Vec<usize> = Vec::new();
        let mut shapes = Vec::new();
        let mut notes = Vec::new();
        let mut lo = [f64::INFINITY; 3];
        let mut hi = [f64::NEG_INFINITY; 3];
        let mut scratch = Data::new(&model);
        forward_kinematics(&model, &mut scratch, model.neutral().as_slice());
        update_frame_placements(&model, &mut scratch);
        for g in model.collision_geometries() {
            let f = g.frame.index();
            let frame = &model.frames()[f];
            let json = match shape_json(&g.shape) {
                Ok(j) => j,
                Err(e) => {
                    notes.push(format!("`{}` is not shown: {e}", g.name));
                    continue;
                }
            };
            let p = (scratch.frame_placements[f] * g.placement).translation;
            for k in 0..3 {
                lo[k] = lo[k].min(p[k]);
                hi[k] = hi[k].max(p[k]);
            }
            let (link, placement) = match frame.parent_joint {
                Some(_) => {
                    let i = match links.iter().position(|&l| l == f) {
                        Some(i) => i,
                        None => {
                            links.push(f);
                            links.len() - 1
                        }
                    };
                    (Some(i), g.placement)
                }
                None => (None, frame.placement * g.placement),
            };
            shapes.push(ShapeEntry {
                link,
                placement,
                json,
                role: role(frame.body.index()),
            });
        }
        if !lo[0].is_finite() {
            lo = [0.0; 3];
            hi = [0.0; 3];
        }
        let origin = [
            (lo[0] + hi[0]) / 2.0,
            (lo[1] + hi[1]) / 2.0,
            (lo[2] + hi[2]) / 2.0,
        ];
        // Room for the bodies to move: the scene's extent plus 2 m each way.
        let half = (0..3).map(|k| (hi[k] - lo[k]) / 2.0).fold(0.0, f64::max);
        let nq = model.nq();
        ReplayRecorder {
            model,
            data,
            links,
            shapes,
            notes,
            origin,
            range: half + 2.0,
            next_t: 0.0,
            executed_t0: None,
            executed_samples: 0,
            executed: Vec::new(),
            plans: Vec::new(),
            scratch_q: vec![0.0; nq],
        }
    }

    /// The geometries left out of the view, and why.
    pub fn notes(&self) -> &[String] {
        &self.notes
    }

    /// Records the executed configuration `q` at run time `t_s` (kept every
    /// [`REPLAY_PERIOD_S`]).
    pub fn on_tick(&mut self, t_s: f64, q: &[f64]) {
        if q.len() != self.model.nq() || t_s + 1e-9 < self.next_t {
            return;
        }
        let t0 = *self.executed_t0.get_or_insert(t_s);
        self.executed_samples += 1;
        self.next_t = t0 + self.executed_samples as f64 * REPLAY_PERIOD_S;
        let mut out = std::mem::take(&mut self.executed);
        self.sample(q, &mut out);
        self.executed = out;
    }

    /// Samples a new plan's configurations through forward kinematics.
    pub fn on_plan(&mut self, plan: &Plan, attempt: usize) {
        if plan.nq != self.model.nq() {
            return;
        }
        let mut data = Vec::new();
        let samples = (plan.duration_s / REPLAY_PERIOD_S).floor() as usize + 1;
        let mut q = std::mem::take(&mut self.scratch_q);
        for k in 0..samples {
            let t = k as f64 * REPLAY_PERIOD_S;
            if plan_configuration(&self.model, plan, t, &mut q) {
                self.sample(&q, &mut data);
            }
        }
        self.scratch_q = q;
        let samples = data.len() / (6 * self.links.len()).max(1);
        self.plans.push(PlannedMotion {
            attempt,
            t0: None,
            samples,
            data,
        });
    }

    /// The latest plan's execution starts at run time `t_s`.
    pub fn on_segment_start(&mut self, t_s: f64) {
        if let Some(p) = self.plans.last_mut() {
            p.t0.get_or_insert(t_s);
        }
    }

    fn sample(&mut self, q: &[f64], out: &mut Vec<i16>) {
        forward_kinematics(&self.model, &mut self.data, q);
        update_frame_placements(&self.model, &mut self.data);
        for &f in &self.links {
            let x = &self.data.frame_placements[f];
            for k in 0..3 {
                out.push(quantise((x.translation[k] - self.origin[k]) / self.range));
            }
            let mut quat = x.quaternion_xyzw();
            if quat[3] < 0.0 {
                quat = quat.map(|c| -c);
            }
            for c in &quat[..3] {
                out.push(quantise(*c));
            }
        }
    }

    /// The replay document (JSON), `segments` being the executed segments as JSON objects.
    pub fn to_json(&self, segments: &str) -> String {
        let mut o = String::new();
        let _ = write!(
            o,
            "{{\"period\":{REPLAY_PERIOD_S},\"origin\":[{:.6},{:.6},{:.6}],\"range\":{:.6},\"links\":[",
            self.origin[0], self.origin[1], self.origin[2], self.range
        );
        for (i, &f) in self.links.iter().enumerate() {
            let _ = write!(
                o,
                "{}{}",
                if i > 0 { "," } else { "" },
                json_string(&self.model.frames()[f].name)
            );
        }
        o.push_str("],\"shapes\":[");
        for (i, s) in self.shapes.iter().enumerate() {
            let p = &s.placement;
            let q = p.quaternion_xyzw();
            let _ = write!(
                o,
                "{}{{\"link\":{},\"role\":\"{}\",\"x\":[{:.6},{:.6},{:.6},{:.6},{:.6},{:.6},{:.6}],{}}}",
                if i > 0 { "," } else { "" },
                s.link.map(|l| l as i64).unwrap_or(-1),
                match s.role {
                    BodyRole::Robot => "robot",
                    BodyRole::Object => "object",
                    BodyRole::Environment => "environment",
                },
                p.translation[0],
                p.translation[1],
                p.translation[2],
                q[0],
                q[1],
                q[2],
                q[3],
                s.json
            );
        }
        let _ = write!(
            o,
            "],\"executed\":{{\"t0\":{:.6},\"samples\":{},\"data\":\"{}\"}},\"plans\":[",
            self.executed_t0.unwrap_or(0.0),
            self.executed_samples,
            base64_i16(&self.executed)
        );
        for (i, p) in self.plans.iter().enumerate() {
            let _ = write!(
                o,
                "{}{{\"attempt\":{},\"t0\":{},\"samples\":{},\"data\":\"{}\"}}",
                if i > 0 { "," } else { "" },
                p.attempt,
                p.t0.map(|t| format!("{t:.6}"))
                    .unwrap_or_else(|| "null".into()),
                p.samples,
                base64_i16(&p.data)
            );
        }
        let _ = write!(o, "],\"segments\":{segments}}}");
        o
    }
}

/// The plan's configuration at plan time `t` (s), interpolated between its samples; false
/// when the plan has no sample.
fn plan_configuration(model: &Model, plan: &Plan, t: f64, out: &mut [f64]) -> bool {
    let Some(seg) = plan
        .segments
        .iter()
        .find(|s| t <= s.end_time_s)
        .or(plan.segments.last())
    else {
        return false;
    };
    let s = &seg.samples;
    if s.is_empty() {
        return false;
    }
    let k = s.partition_point(|p| p.t <= t);
    if k == 0 || k >= s.len() {
        let p = if k == 0 { &s[0] } else { &s[s.len() - 1] };
        out.copy_from_slice(&p.q);
        return true;
    }
    let (a, b) = (&s[k - 1], &s[k]);
    let u = if b.t > a.t {
        ((t - a.t) / (b.t - a.t)).clamp(0.0, 1.0)
    } else {
        0.0
    };
    configuration::interpolate(model, &a.q, &b.q, u, out);
    true
}

fn quantise(x: f64) -> i16 {
    (x.clamp(-1.0, 1.0) * 32767.0).round() as i16
}

/// A shape's kind and parameters as JSON members (meshes decimated and quantised).
fn shape_json(shape: &GeometryShape) -> Result<String, String> {
    Ok(match shape {
        GeometryShape::Box { half_extents: h } => {
            format!(
                "\"kind\":\"box\",\"size\":[{:.5},{:.5},{:.5}]",
                h[0], h[1], h[2]
            )
        }
        GeometryShape::Cylinder {
            radius,
            half_length,
        } => format!("\"kind\":\"cylinder\",\"size\":[{radius:.5},{half_length:.5}]"),
        GeometryShape::Sphere { radius } => format!("\"kind\":\"sphere\",\"size\":[{radius:.5}]"),
        GeometryShape::Capsule {
            radius,
            half_length,
        } => format!("\"kind\":\"capsule\",\"size\":[{radius:.5},{half_length:.5}]"),
        GeometryShape::Mesh { path, scale } => {
            let mesh = load_mesh(path, *scale).map_err(|e| e.to_string())?;
            mesh_json(&mesh)
        }
        GeometryShape::EmbeddedMesh { uri, data, scale } => {
            let mesh = load_mesh_bytes(std::path::Path::new(uri), data, *scale)
                .map_err(|e| e.to_string())?;
            mesh_json(&mesh)
        }
    })
}

/// A mesh reduced by vertex clustering (vertices merged per grid cell, collapsed
/// triangles dropped; the grid coarsened until the vertices fit 16-bit indices), its
/// vertices quantised over its bounding box.
fn mesh_json(mesh: &TriangleMesh) -> String {
    let (vertices, triangles) = cluster(mesh);
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for v in &vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    if vertices.is_empty() {
        lo = [0.0; 3];
        hi = [0.0; 3];
    }
    let centre = [0, 1, 2].map(|k| (lo[k] + hi[k]) / 2.0);
    let half = [0, 1, 2].map(|k| ((hi[k] - lo[k]) / 2.0).max(1e-9));
    let mut q = Vec::with_capacity(3 * vertices.len());
    for v in &vertices {
        for k in 0..3 {
            q.push(quantise((v[k] - centre[k]) / half[k]));
        }
    }
    let indices: Vec<i16> = triangles
        .iter()
        .flatten()
        .map(|&i| i as u16 as i16)
        .collect();
    format!(
        "\"kind\":\"mesh\",\"centre\":[{:.6},{:.6},{:.6}],\"half\":[{:.6},{:.6},{:.6}],\"vertices\":\"{}\",\"triangles\":\"{}\"",
        centre[0],
        centre[1],
        centre[2],
        half[0],
        half[1],
        half[2],
        base64_i16(&q),
        base64_i16(&indices)
    )
}

type Clustered = (Vec<[f64; 3]>, Vec<[u32; 3]>);

fn cluster(mesh: &TriangleMesh) -> Clustered {
    let mut lo = [f64::INFINITY; 3];
    let mut hi = [f64::NEG_INFINITY; 3];
    for v in &mesh.vertices {
        for k in 0..3 {
            lo[k] = lo[k].min(v[k]);
            hi[k] = hi[k].max(v[k]);
        }
    }
    let extent = (0..3).map(|k| hi[k] - lo[k]).fold(0.0, f64::max);
    if mesh.vertices.is_empty() || extent <= 0.0 {
        return (Vec::new(), Vec::new());
    }
    let mut cells = MESH_GRID;
    loop {
        let h = extent / cells as f64;
        let mut index = std::collections::HashMap::new();
        let mut sums: Vec<([f64; 3], usize)> = Vec::new();
        let map: Vec<u32> = mesh
            .vertices
            .iter()
            .map(|v| {
                let key = [0, 1, 2].map(|k| ((v[k] - lo[k]) / h).floor() as i64);
                let i = *index.entry(key).or_insert_with(|| {
                    sums.push(([0.0; 3], 0));
                    sums.len() - 1
                });
                for (s, x) in sums[i].0.iter_mut().zip(v) {
                    *s += x;
                }
                sums[i].1 += 1;
                i as u32
            })
            .collect();
        if sums.len() > u16::MAX as usize && cells > 4 {
            cells /= 2;
            continue;
        }
        let vertices = sums.iter().map(|(s, n)| s.map(|c| c / *n as f64)).collect();
        let mut seen = std::collections::HashSet::new();
        let triangles = mesh
            .triangles
            .iter()
            .map(|t| t.map(|i| map[i as usize]))
            .filter(|t| t[0] != t[1] && t[1] != t[2] && t[0] != t[2])
            .filter(|t| {
                let mut key = *t;
                key.sort_unstable();
                seen.insert(key)
            })
            .collect();
        return (vertices, triangles);
    }
}

/// A JSON string literal.
pub(super) fn json_string(s: &str) -> String {
    serde_json::to_string(s).unwrap_or_else(|_| "\"\"".into())
}

/// Little-endian `i16` values, base64 (standard alphabet, padded).
fn base64_i16(values: &[i16]) -> String {
    let bytes: Vec<u8> = values.iter().flat_map(|v| v.to_le_bytes()).collect();
    crate::artifact::base64::encode(&bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn i16_values_are_little_endian_base64() {
        assert_eq!(base64_i16(&[1, -1]), "AQD//w==");
    }

    #[test]
    fn clustering_merges_close_vertices_and_drops_collapsed_triangles() {
        // Two triangles sharing an edge, plus a sliver whose vertices fall in one cell.
        let mesh = TriangleMesh {
            vertices: vec![
                [0.0, 0.0, 0.0],
                [1.0, 0.0, 0.0],
                [0.0, 1.0, 0.0],
                [1.0, 1.0, 0.0],
                [0.5, 0.5, 0.0],
                [0.5001, 0.5, 0.0],
                [0.5, 0.5001, 0.0],
            ],
            triangles: vec![[0, 1, 2], [1, 3, 2], [4, 5, 6]],
        };
        let (v, t) = cluster(&mesh);
        assert_eq!(v.len(), 5);
        assert_eq!(t.len(), 2);
    }

    #[test]
    fn quantisation_saturates() {
        assert_eq!(quantise(2.0), 32767);
        assert_eq!(quantise(-1.0), -32767);
        assert_eq!(quantise(0.0), 0);
    }
}
