//! The design inputs of the baseline controllers' loops, as configuration files write them: a
//! bandwidth and a damping for an NDI loop, a reaching margin, a bandwidth and a layer margin
//! for an SMC loop designed by its reaching condition. Each gives the loop's gains.

use crate::{ControlError, NdiLoopGains, SmcDesignSpec, SmcLoopGains};

/// One NDI-PI loop by its bandwidth and damping: K_P = 2ζω, K_I = ω²
/// ([`NdiLoopGains::from_bandwidth`]), with an optional clamp of the integral state.
///
/// Read from a configuration file (feature `serde`), each number is checked as it is read
/// (finite and > 0).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct NdiLoopDesign {
    /// ω, rad/s.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub bandwidth_radps: f64,
    /// ζ.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub damping: f64,
    /// Clamp L of each integral state (anti-windup; units of the loop's state × s); `None`: no
    /// clamp.
    #[cfg_attr(
        feature = "serde",
        serde(default, deserialize_with = "cascade_core::de::option_positive")
    )]
    pub integral_limit: Option<f64>,
}

impl NdiLoopDesign {
    /// The loop's gains: [`NdiLoopGains::from_bandwidth`] with the integral clamp (L = ∞ when
    /// there is none). Errors when ω or ζ is not finite and > 0.
    pub fn gains(&self) -> Result<NdiLoopGains, ControlError> {
        let limit = self.integral_limit.unwrap_or(f64::INFINITY);
        NdiLoopGains::from_bandwidth(self.bandwidth_radps, self.damping)
            .map(|g| g.with_integral_limit(limit))
    }
}

/// One conventional SMC loop designed by its reaching condition ([`SmcLoopGains::designed`]):
/// the reaching margin, the bandwidth and the layer margin; the disturbance bound d̄ and the
/// sample time h are the caller's ([`spec`](Self::spec)).
///
/// Read from a configuration file (feature `serde`), each number is checked as it is read
/// (finite and > 0); c ≤ 1 is [`validate`](Self::validate)'s.
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(
    feature = "serde",
    derive(serde::Serialize, serde::Deserialize),
    serde(deny_unknown_fields)
)]
pub struct SmcLoopDesign {
    /// Reaching margin η > 0 (ρ = d̄ + η), units of the loop's rate.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub eta: f64,
    /// Linear gain K = bandwidth, 1/s.
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub bandwidth_radps: f64,
    /// c in (0, 1]: the sampled layer h (K + ρ/φ) = c (smaller: thicker layer, smoother).
    #[cfg_attr(
        feature = "serde",
        serde(deserialize_with = "cascade_core::de::positive")
    )]
    pub layer_margin: f64,
}

impl SmcLoopDesign {
    /// Checks η and K finite and > 0 and c in (0, 1] (h (K + ρ/φ) ≤ 1 keeps the sampled layer
    /// from overshooting; module docs of the SMC). The conditions that need d̄ and h are
    /// [`SmcLoopGains::designed`]'s.
    pub fn validate(&self) -> Result<(), ControlError> {
        let positive = [
            ("η (eta)", self.eta),
            ("K (bandwidth)", self.bandwidth_radps),
            ("c (layer_margin)", self.layer_margin),
        ];
        for (name, value) in positive {
            if !(value.is_finite() && value > 0.0) {
                return Err(ControlError::Gain {
                    name: name.to_owned(),
                    value,
                    requirement: "must be finite and > 0",
                });
            }
        }
        if self.layer_margin <= 1.0 {
            Ok(())
        } else {
            Err(ControlError::LayerMargin {
                layer_margin: self.layer_margin,
            })
        }
    }

    /// What the design starts from for a disturbance bounded by `bound` (d̄, units of the loop's
    /// rate) at the sample time `sample_time` (h, s).
    pub fn spec(&self, bound: f64, sample_time: f64) -> SmcDesignSpec {
        SmcDesignSpec {
            bound,
            eta: self.eta,
            bandwidth: self.bandwidth_radps,
            sample_time,
            layer_margin: self.layer_margin,
        }
    }

    /// The loop's gains for the bound d̄ and the sample time h: [`SmcLoopGains::designed`] of
    /// [`spec`](Self::spec).
    pub fn gains(&self, bound: f64, sample_time: f64) -> Result<SmcLoopGains, ControlError> {
        SmcLoopGains::designed(&self.spec(bound, sample_time))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The NDI design gives K_P = 2ζω and K_I = ω², with the clamp or without one.
    #[test]
    fn an_ndi_design_gives_the_pi_gains() {
        let d = NdiLoopDesign {
            bandwidth_radps: 3.0,
            damping: 0.5,
            integral_limit: Some(0.2),
        };
        let g = d.gains().unwrap();
        assert_eq!((g.kp, g.ki, g.integral_limit), (3.0, 9.0, 0.2));
        let free = NdiLoopDesign {
            integral_limit: None,
            ..d
        };
        assert_eq!(free.gains().unwrap().integral_limit, f64::INFINITY);
    }

    /// A layer margin above 1 is refused with its own message; the spec carries d̄ and h.
    #[test]
    fn an_smc_design_refuses_a_margin_above_one() {
        let d = SmcLoopDesign {
            eta: 0.5,
            bandwidth_radps: 30.0,
            layer_margin: 2.0,
        };
        let e = d.validate().unwrap_err();
        assert_eq!(e, ControlError::LayerMargin { layer_margin: 2.0 });
        assert!(
            e.to_string()
                .starts_with("layer_margin = 2 must be at most 1"),
            "{e}"
        );
        let ok = SmcLoopDesign {
            layer_margin: 0.5,
            ..d
        };
        assert_eq!(ok.validate(), Ok(()));
        let spec = ok.spec(7.0, 1e-3);
        assert_eq!(
            (spec.bound, spec.sample_time, spec.bandwidth),
            (7.0, 1e-3, 30.0)
        );
        assert_eq!(ok.gains(7.0, 1e-3), SmcLoopGains::designed(&spec));
    }
}
