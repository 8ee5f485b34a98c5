//! [`Fault`]: faults injected into the simulated world, parsed from `--inject` strings.
//!
//! Conventions: lengths in metres; segment indices count the segments executed since the
//! start of the run (0-based, across re-plans), so each segment fault fires once.

use std::str::FromStr;

use super::ExecError;

/// One injectable fault.
#[derive(Clone, Copy, Debug, PartialEq)]
#[non_exhaustive]
pub enum Fault {
    /// The true placement of every gripper differs from the model by a fixed rigid offset
    /// whose translation has this norm (m) (poor calibration of the kinematic chain).
    Calibration {
        /// Norm of the translation offset (m).
        offset_m: f64,
    },
    /// Standard deviation of the marker position noise (m); the orientation noise is
    /// `sigma_m / 0.1` rad (a marker 10 cm across).
    Noise {
        /// Position standard deviation (m).
        sigma_m: f64,
    },
    /// Constant bias of the marker positions, of this norm (m), in a seeded direction.
    Bias {
        /// Norm of the bias (m).
        bias_m: f64,
    },
    /// The held object slips out of the hand halfway through this segment.
    Slip {
        /// Executed-segment index.
        segment: usize,
    },
    /// The grasp of this segment misses: the fingers close on nothing.
    MissGrasp {
        /// Executed-segment index.
        segment: usize,
    },
}

impl FromStr for Fault {
    type Err = ExecError;

    fn from_str(text: &str) -> Result<Fault, ExecError> {
        let err = |reason| ExecError::FaultSyntax {
            text: text.to_string(),
            reason,
        };
        let (kind, value) = text.split_once(':').ok_or(err("missing `:<value>`"))?;
        let length = |v: &str| -> Result<f64, ExecError> {
            let x: f64 = v.trim().parse().map_err(|_| err("value is not a number"))?;
            if !x.is_finite() || x < 0.0 {
                return Err(err("length must be finite and non-negative (m)"));
            }
            if x > 1.0 {
                return Err(err("length above 1 m is not a plausible fault"));
            }
            Ok(x)
        };
        let index = |v: &str| -> Result<usize, ExecError> {
            v.trim()
                .parse()
                .map_err(|_| err("segment index is not a non-negative integer"))
        };
        match kind.trim() {
            "calibration" => Ok(Fault::Calibration {
                offset_m: length(value)?,
            }),
            "noise" => Ok(Fault::Noise {
                sigma_m: length(value)?,
            }),
            "bias" => Ok(Fault::Bias {
                bias_m: length(value)?,
            }),
            "slip" => Ok(Fault::Slip {
                segment: index(value)?,
            }),
            "miss-grasp" => Ok(Fault::MissGrasp {
                segment: index(value)?,
            }),
            _ => Err(err("unknown fault kind")),
        }
    }
}

impl std::fmt::Display for Fault {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Fault::Calibration { offset_m } => write!(f, "calibration:{offset_m}"),
            Fault::Noise { sigma_m } => write!(f, "noise:{sigma_m}"),
            Fault::Bias { bias_m } => write!(f, "bias:{bias_m}"),
            Fault::Slip { segment } => write!(f, "slip:{segment}"),
            Fault::MissGrasp { segment } => write!(f, "miss-grasp:{segment}"),
        }
    }
}

/// The faults of one run, with accessors the world and the sensors use.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct FaultSet {
    /// The faults, in the order given.
    pub faults: Vec<Fault>,
}

impl FaultSet {
    /// Parses a list of `--inject` strings.
    pub fn parse<S: AsRef<str>>(items: &[S]) -> Result<FaultSet, ExecError> {
        let faults = items
            .iter()
            .map(|s| s.as_ref().parse())
            .collect::<Result<Vec<Fault>, ExecError>>()?;
        Ok(FaultSet { faults })
    }

    /// Calibration offset norm (m), 0 when none.
    pub fn calibration_m(&self) -> f64 {
        self.faults
            .iter()
            .map(|f| match f {
                Fault::Calibration { offset_m } => *offset_m,
                _ => 0.0,
            })
            .fold(0.0, f64::max)
    }

    /// Marker noise standard deviation (m) if overridden.
    pub fn noise_m(&self) -> Option<f64> {
        self.faults.iter().rev().find_map(|f| match f {
            Fault::Noise { sigma_m } => Some(*sigma_m),
            _ => None,
        })
    }

    /// Marker bias norm (m), 0 when none.
    pub fn bias_m(&self) -> f64 {
        self.faults
            .iter()
            .map(|f| match f {
                Fault::Bias { bias_m } => *bias_m,
                _ => 0.0,
            })
            .fold(0.0, f64::max)
    }

    /// Whether the held object slips during executed segment `segment`.
    pub fn slips_at(&self, segment: usize) -> bool {
        self.faults
            .iter()
            .any(|f| matches!(f, Fault::Slip { segment: s } if *s == segment))
    }

    /// Whether the grasp of executed segment `segment` misses.
    pub fn misses_grasp_at(&self, segment: usize) -> bool {
        self.faults
            .iter()
            .any(|f| matches!(f, Fault::MissGrasp { segment: s } if *s == segment))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn parses_every_kind_and_round_trips() {
        for text in [
            "calibration:0.02",
            "noise:0.003",
            "bias:0.005",
            "slip:4",
            "miss-grasp:2",
        ] {
            let f: Fault = text.parse().unwrap();
            assert_eq!(f.to_string(), text);
        }
        let set = FaultSet::parse(&["calibration:0.02", "slip:3"]).unwrap();
        assert_eq!(set.calibration_m(), 0.02);
        assert!(set.slips_at(3) && !set.slips_at(2));
        assert!(!set.misses_grasp_at(3));
    }

    #[test]
    fn rejects_bad_strings() {
        for text in [
            "calibration",
            "foo:1",
            "noise:-1",
            "noise:abc",
            "slip:-2",
            "bias:5",
        ] {
            assert!(text.parse::<Fault>().is_err(), "{text}");
        }
    }
}
