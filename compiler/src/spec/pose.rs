//! Conversion of a written [`PoseSpec`] into a [`Pose`].
//!
//! Conventions: `rpy` = roll, pitch, yaw (rad) about the fixed x, y, z axes, i.e.
//! R = Rz(yaw) · Ry(pitch) · Rx(roll) (URDF); quaternions (x, y, z, w). A quaternion whose
//! norm differs from 1 by more than [`QUATERNION_NORM_TOLERANCE`] is normalised with a
//! warning; a zero (or non-finite) quaternion is an error.

use agimus_runtime::math::Pose;

use super::task_file::PoseSpec;

/// Largest accepted deviation of a quaternion norm from 1 without a warning.
pub const QUATERNION_NORM_TOLERANCE: f64 = 1e-6;

/// What is wrong with a written pose.
#[derive(Clone, Debug, PartialEq)]
pub enum PoseProblem {
    /// Both `rpy` and `quat_xyzw` are given.
    BothRotations,
    /// A non-finite number.
    NotFinite,
    /// A zero quaternion: no rotation can be made of it.
    ZeroQuaternion,
    /// A non-unit quaternion, normalised (a warning): its norm.
    NonUnit {
        /// The norm found.
        norm: f64,
    },
}

/// The quaternion (x, y, z, w) of roll, pitch, yaw about the fixed x, y, z axes.
pub fn quat_from_rpy(rpy: [f64; 3]) -> [f64; 4] {
    let (sr, cr) = (rpy[0] / 2.0).sin_cos();
    let (sp, cp) = (rpy[1] / 2.0).sin_cos();
    let (sy, cy) = (rpy[2] / 2.0).sin_cos();
    [
        sr * cp * cy - cr * sp * sy,
        cr * sp * cy + sr * cp * sy,
        cr * cp * sy - sr * sp * cy,
        cr * cp * cy + sr * sp * sy,
    ]
}

/// Converts a written pose. Returns the pose (normalised) and the problems found; the pose
/// is `None` only for errors (not for the non-unit warning).
pub fn pose_from_spec(spec: &PoseSpec) -> (Option<Pose>, Vec<PoseProblem>) {
    let xyz = spec.xyz.unwrap_or([0.0; 3]);
    if xyz.iter().any(|v| !v.is_finite()) {
        return (None, vec![PoseProblem::NotFinite]);
    }
    match (spec.rpy, spec.quat_xyzw) {
        (Some(_), Some(_)) => (None, vec![PoseProblem::BothRotations]),
        (Some(rpy), None) => {
            if rpy.iter().any(|v| !v.is_finite()) {
                return (None, vec![PoseProblem::NotFinite]);
            }
            (
                Some(Pose {
                    xyz,
                    quat_xyzw: quat_from_rpy(rpy),
                }),
                Vec::new(),
            )
        }
        (None, Some(q)) => match normalise_quaternion(q) {
            Err(p) => (None, vec![p]),
            Ok((q, None)) => (Some(Pose { xyz, quat_xyzw: q }), Vec::new()),
            Ok((q, Some(p))) => (Some(Pose { xyz, quat_xyzw: q }), vec![p]),
        },
        (None, None) => (
            Some(Pose {
                xyz,
                quat_xyzw: [0.0, 0.0, 0.0, 1.0],
            }),
            Vec::new(),
        ),
    }
}

/// A unit quaternion from `q`, with the non-unit warning if it had to be normalised.
pub fn normalise_quaternion(q: [f64; 4]) -> Result<([f64; 4], Option<PoseProblem>), PoseProblem> {
    if q.iter().any(|v| !v.is_finite()) {
        return Err(PoseProblem::NotFinite);
    }
    // Scaled by the largest component first: squaring 1e200 overflows to infinity (and
    // 1e-200 underflows to zero), which would turn the unit quaternion into zeros.
    let scale = q.iter().fold(0.0_f64, |m, v| m.max(v.abs()));
    if scale == 0.0 {
        return Err(PoseProblem::ZeroQuaternion);
    }
    let scaled = q.map(|v| v / scale);
    let norm = scale * scaled.iter().map(|v| v * v).sum::<f64>().sqrt();
    if norm < 1e-9 {
        return Err(PoseProblem::ZeroQuaternion);
    }
    let unit_norm = scaled.iter().map(|v| v * v).sum::<f64>().sqrt();
    let unit = scaled.map(|v| v / unit_norm);
    let warning =
        ((norm - 1.0).abs() > QUATERNION_NORM_TOLERANCE).then_some(PoseProblem::NonUnit { norm });
    Ok((unit, warning))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: [f64; 4], b: [f64; 4]) -> bool {
        a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
    }

    #[test]
    fn rpy_matches_hand_computed_quaternions() {
        let h = std::f64::consts::FRAC_1_SQRT_2;
        // Rotation of pi/2 about y: (0, sin(pi/4), 0, cos(pi/4)).
        assert!(close(
            quat_from_rpy([0.0, std::f64::consts::FRAC_PI_2, 0.0]),
            [0.0, h, 0.0, h]
        ));
        // Yaw of pi: (0, 0, 1, 0).
        assert!(close(
            quat_from_rpy([0.0, 0.0, std::f64::consts::PI]),
            [0.0, 0.0, 1.0, 0.0]
        ));
        // roll pi/2 then yaw pi/2 (fixed axes): q = qz * qx = (0.5, 0.5, 0.5, 0.5).
        let q = quat_from_rpy([
            std::f64::consts::FRAC_PI_2,
            0.0,
            std::f64::consts::FRAC_PI_2,
        ]);
        assert!(close(q, [0.5, 0.5, 0.5, 0.5]), "{q:?}");
    }

    #[test]
    fn non_unit_quaternions_are_normalised_with_a_warning() {
        let spec = PoseSpec {
            xyz: None,
            rpy: None,
            quat_xyzw: Some([0.0, 0.0, 0.0, 2.0]),
        };
        let (pose, problems) = pose_from_spec(&spec);
        assert_eq!(pose.unwrap().quat_xyzw, [0.0, 0.0, 0.0, 1.0]);
        assert_eq!(problems, vec![PoseProblem::NonUnit { norm: 2.0 }]);
        let zero = PoseSpec {
            quat_xyzw: Some([0.0; 4]),
            ..Default::default()
        };
        assert_eq!(
            pose_from_spec(&zero),
            (None, vec![PoseProblem::ZeroQuaternion])
        );
        let both = PoseSpec {
            rpy: Some([0.0; 3]),
            quat_xyzw: Some([0.0, 0.0, 0.0, 1.0]),
            ..Default::default()
        };
        assert_eq!(pose_from_spec(&both).1, vec![PoseProblem::BothRotations]);
    }

    #[test]
    fn huge_and_tiny_quaternions_normalise_without_overflow() {
        let (q, warning) = normalise_quaternion([0.0, 0.0, 0.0, 1e200]).unwrap();
        assert_eq!(q, [0.0, 0.0, 0.0, 1.0]);
        assert!(matches!(warning, Some(PoseProblem::NonUnit { norm }) if norm == 1e200));
        let (q, _) = normalise_quaternion([1e300, 1e300, 0.0, 0.0]).unwrap();
        let h = std::f64::consts::FRAC_1_SQRT_2;
        assert!(close(q, [h, h, 0.0, 0.0]), "{q:?}");
        // Tiny but not zero in any sense a file means: refused as zero.
        assert_eq!(
            normalise_quaternion([0.0, 0.0, 1e-200, 0.0]),
            Err(PoseProblem::ZeroQuaternion)
        );
    }
}
