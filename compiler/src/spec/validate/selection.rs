//! Which grippers, handles and contacts the graph uses, and in which order: HPP scripts
//! pass the factory explicit lists (`setGrippers`, `handlesPerObject`,
//! `contactsPerObject`, `environmentContacts`), and the order fixes HPP's state names and
//! the handle indices of the abbreviated ones. The task file says the same with the
//! top-level `grippers:` list (qualified names) and the per-body `use_handles:` /
//! `use_contacts:` lists (local names, YAML or SRDF; the name of an SRDF `<contact>` with
//! several polygons selects them all). Without a list, everything is used in declaration
//! order.

use super::{closest_names, Body, Checker, Code, Diagnostic, DocPath};
use crate::ir::GripperIr;

impl Checker<'_> {
    /// Keeps the items of `body` named in `wanted` (local names, at the body's key `key`),
    /// in that order; `items` are named `<body>/<name>` by `name`. `None` keeps them all.
    pub(super) fn select<T>(
        &mut self,
        body: &Body<'_>,
        wanted: Option<&[String]>,
        key: &str,
        what: &str,
        mut items: Vec<T>,
        name: impl Fn(&T) -> &str,
    ) -> Vec<T> {
        let Some(wanted) = wanted else {
            return items;
        };
        let prefix = format!("{}/", body.name);
        let local = |n: &str| n.strip_prefix(&prefix).unwrap_or(n).to_owned();
        let known: Vec<String> = items.iter().map(|i| local(name(i))).collect();
        let mut out = Vec::with_capacity(wanted.len());
        let mut taken: Vec<&str> = Vec::new();
        for (i, w) in wanted.iter().enumerate() {
            let path = body.path.key(key).index(i);
            if taken.contains(&w.as_str()) {
                self.report(
                    Diagnostic::error(
                        Code::DuplicateName,
                        format!("{what} `{w}` is listed twice in `{key}`"),
                    )
                    .with_label("listed twice"),
                    &path,
                );
                continue;
            }
            taken.push(w);
            match items.iter().position(|i| local(name(i)) == *w) {
                Some(k) => out.push(k),
                None => {
                    let code = if what == "handle" {
                        Code::UnknownHandle
                    } else {
                        Code::InvalidValue
                    };
                    self.report(
                        Diagnostic::error(
                            code,
                            format!("body `{}` has no {what} `{w}`", body.name),
                        )
                        .with_label(format!("unknown {what}"))
                        .with_help(format!(
                            "`{key}` names {what}s of the body (YAML or SRDF): {}",
                            known.join(", ")
                        ))
                        .with_suggestions(closest_names(w, known.iter().map(String::as_str))),
                        &path,
                    );
                }
            }
        }
        // Move the selected items out in the listed order.
        let mut slots: Vec<Option<T>> = items.drain(..).map(Some).collect();
        out.into_iter().filter_map(|k| slots[k].take()).collect()
    }

    /// Orders the grippers as the top-level `grippers:` list says (qualified names), keeping
    /// only those; `names` (every declared gripper) becomes the list.
    pub(super) fn order_grippers(
        &mut self,
        wanted: Option<&[String]>,
        grippers: Vec<GripperIr>,
        names: &mut Vec<String>,
    ) -> Vec<GripperIr> {
        let Some(wanted) = wanted else {
            return grippers;
        };
        let mut slots: Vec<Option<GripperIr>> = grippers.into_iter().map(Some).collect();
        let mut out = Vec::with_capacity(wanted.len());
        let mut listed: Vec<String> = Vec::with_capacity(wanted.len());
        for (i, w) in wanted.iter().enumerate() {
            let path = DocPath::root().key("grippers").index(i);
            if listed.contains(w) {
                self.report(
                    Diagnostic::error(
                        Code::DuplicateName,
                        format!("gripper `{w}` is listed twice"),
                    )
                    .with_label("listed twice"),
                    &path,
                );
                continue;
            }
            match slots
                .iter_mut()
                .find(|g| g.as_ref().is_some_and(|g| &g.name == w))
            {
                Some(slot) => {
                    out.extend(slot.take());
                    listed.push(w.clone());
                }
                // Declared with an error, already reported.
                None if names.contains(w) => listed.push(w.clone()),
                None => self.report(
                    Diagnostic::error(Code::UnknownGripper, format!("no gripper is named `{w}`"))
                        .with_label("unknown gripper")
                        .with_help("grippers are named `<body>/<gripper>`")
                        .with_suggestions(closest_names(w, names.iter().map(String::as_str))),
                    &path,
                ),
            }
        }
        *names = listed;
        out
    }
}
