//! Handle masks: the `mask` of a YAML handle and the `handle_masks` of an object, which
//! replace the mask of any of its handles, YAML or SRDF (HPP's `handle.setMask`, e.g. a
//! sphere held with its rotation about x free). Flags are `0`/`1` or `false`/`true`, in the
//! order (x, y, z, rx, ry, rz); `true` = constrained by the grasp.

use super::{closest_names, Body, Checker, Code, Diagnostic, DocPath};
use crate::ir::HandleIr;
use crate::spec::task_file::MaskFlag;
use crate::spec::tolerant::NamedMap;

impl Checker<'_> {
    /// The mask written at `path`, `None` (reported) when a flag is not 0, 1, true or false,
    /// or when no coordinate is constrained.
    pub(super) fn mask(&mut self, flags: &[MaskFlag; 6], path: &DocPath) -> Option<[bool; 6]> {
        let mut mask = [true; 6];
        let mut ok = true;
        for (i, f) in flags.iter().enumerate() {
            match f.value() {
                Some(v) => mask[i] = v,
                None => {
                    let shown = match f {
                        MaskFlag::Int(n) => n.to_string(),
                        MaskFlag::Bool(b) => b.to_string(),
                    };
                    self.report(
                        Diagnostic::error(
                            Code::InvalidValue,
                            format!("mask entries are 0, 1, false or true, found {shown}"),
                        )
                        .with_label("not a flag"),
                        &path.index(i),
                    );
                    ok = false;
                }
            }
        }
        if ok && !mask.iter().any(|&m| m) {
            self.report(
                Diagnostic::error(
                    Code::InvalidValue,
                    "a mask of zeros constrains nothing: the gripper would hold nothing",
                )
                .with_label("every entry 0")
                .with_help(
                    "keep at least one of x y z rx ry rz (1); all six hold the object rigidly",
                ),
                path,
            );
            ok = false;
        }
        ok.then_some(mask)
    }

    /// Replaces the masks of the handles `masks` names (local names) in `handles`.
    pub(super) fn apply_handle_masks(
        &mut self,
        body: &Body<'_>,
        masks: Option<&NamedMap<[MaskFlag; 6]>>,
        handles: &mut [HandleIr],
    ) {
        let Some(masks) = masks else {
            return;
        };
        let prefix = format!("{}/", body.name);
        for (name, flags) in masks.iter() {
            let path = body.path.key("handle_masks").key(name);
            let qualified = format!("{prefix}{name}");
            let Some(mask) = self.mask(flags, &path) else {
                continue;
            };
            match handles.iter_mut().find(|h| h.name == qualified) {
                Some(h) => h.mask = mask,
                None => {
                    let known: Vec<&str> = handles
                        .iter()
                        .map(|h| h.name.strip_prefix(&prefix).unwrap_or(&h.name))
                        .collect();
                    self.report_key(
                        Diagnostic::error(
                            Code::UnknownHandle,
                            format!("object `{}` has no handle `{name}`", body.name),
                        )
                        .with_label("unknown handle")
                        .with_suggestions(closest_names(name, known)),
                        &path,
                    );
                }
            }
        }
    }
}
