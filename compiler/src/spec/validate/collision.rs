//! A body's `collision`: the mesh model of the body and of named links (links checked
//! against the body's URDF), and the decomposition parameters (resolution 8 to 512,
//! concavity in (0, 1], at least one part).

use agimus_runtime::model::BodyCollision;

use super::{Body, Checker, Code, Diagnostic, DocPath};
use crate::spec::task_file::CollisionSpec;
use crate::spec::tolerant::Tolerant;

impl Checker<'_> {
    /// The collision models written at `path` for `body`; the defaults where a value is
    /// absent or reported.
    pub(super) fn collision(
        &mut self,
        body: &Body<'_>,
        spec: &CollisionSpec,
        path: &DocPath,
    ) -> BodyCollision {
        let mut out = BodyCollision::default();
        if let Some(model) = spec.model.as_ref().and_then(Tolerant::valid) {
            out.model = *model;
        }
        if let Some(links) = &spec.links {
            for (link, model) in links.iter() {
                let Some(model) = model.valid() else {
                    continue;
                };
                let at = path.key("links").key(link);
                if self.check_link(body, link, &at, "collision model") {
                    let _ = out.links.insert(link.to_string(), *model);
                }
            }
        }
        if let Some(d) = &spec.decomposition {
            let at = path.key("decomposition");
            let range = |c: &mut Self, ok: bool, key: &str, found: String, range: &str| {
                if !ok {
                    c.report(
                        Diagnostic::error(
                            Code::InvalidValue,
                            format!("`{key}` must be {range}, found {found}"),
                        )
                        .with_label("out of range"),
                        &at.key(key),
                    );
                }
                ok
            };
            if let Some(r) = d.resolution {
                if range(
                    self,
                    (8..=512).contains(&r),
                    "resolution",
                    r.to_string(),
                    "8 to 512",
                ) {
                    out.decomposition.resolution = r;
                }
            }
            if let Some(v) = d.concavity {
                let ok = v.is_finite() && v > 0.0 && v <= 1.0;
                if range(self, ok, "concavity", v.to_string(), "in (0, 1]") {
                    out.decomposition.concavity = v;
                }
            }
            if let Some(n) = d.max_parts {
                if range(self, n >= 1, "max_parts", n.to_string(), "at least 1") {
                    out.decomposition.max_parts = n;
                }
            }
        }
        out
    }
}
