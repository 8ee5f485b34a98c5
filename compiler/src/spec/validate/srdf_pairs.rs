//! The `<disable_collisions>` pairs of a body's SRDF name links of its URDF: a misspelt link
//! would leave a pair checked that the author meant to skip, so it is a warning naming the
//! SRDF line and the closest links (the model builder ignores such a pair).

use super::{Body, Checker, SrdfInfo};
use crate::spec::diagnostic::{Code, Diagnostic};
use crate::spec::suggest::closest_names;

/// Warns about every link of `srdf`'s disabled pairs that `body`'s URDF does not have.
pub(super) fn check_link_names(c: &mut Checker<'_>, body: &Body<'_>, srdf: &SrdfInfo) {
    let Some(urdf) = body.urdf.as_ref() else {
        return;
    };
    for pair in &srdf.disabled_pairs {
        for link in &pair.links {
            if urdf.has_link(link) {
                continue;
            }
            let suggestions = closest_names(link, urdf.links.iter().map(String::as_str));
            c.srdf_problem(
                body,
                Diagnostic::warning(
                    Code::UnknownLink,
                    format!(
                        "<disable_collisions> of the SRDF (line {}): body `{}` has no link `{link}`; the pair `{}` / `{}` stays checked",
                        pair.line, body.name, pair.links[0], pair.links[1]
                    ),
                )
                .with_label("in this SRDF")
                .with_suggestions(suggestions),
            );
        }
    }
}
