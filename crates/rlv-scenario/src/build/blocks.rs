//! The observer, the command filter and the controller a scenario builds, through the checked
//! constructors of the block crates.

use sm_filters::{FirstOrder, IntegralSlidingFilter, Levant};
use sm_observers::{Ftsmdo, FtsmdoLoopConfig, LinearDob};
use st_control::{
    ConventionalSmc, NdiCascade, NdiLoopDesign, SmcLoopGains, StLoop, SuperTwistingCascade,
};

use super::invalid;
use crate::blocks::{AnyController, AnyFilter, AnyObserver};
use crate::problem::InvalidScenario;
use crate::schema::{ControllerSpec, FilterSpec, ObserverSpec, Scenario};
use crate::ScenarioError;

impl Scenario {
    pub(super) fn observer(&self, file: &str) -> Result<AnyObserver, ScenarioError> {
        let bad = |source| ScenarioError::Observer {
            file: file.to_owned(),
            source,
        };
        let ftsmdo_loop = |s: &FtsmdoLoopConfig| s.build().map_err(bad);
        Ok(match &self.observer {
            ObserverSpec::None => AnyObserver::None(cascade_core::NoObserver),
            ObserverSpec::Ftsmdo { attitude, rate } => AnyObserver::Ftsmdo(Ftsmdo {
                attitude: ftsmdo_loop(attitude)?,
                rate: ftsmdo_loop(rate)?,
            }),
            ObserverSpec::Linear {
                attitude_bandwidth_radps,
                rate_bandwidth_radps,
            } => AnyObserver::Linear(
                LinearDob::new(attitude_bandwidth_radps.get(), rate_bandwidth_radps.get())
                    .map_err(bad)?,
            ),
        })
    }

    fn filter(&self, file: &str) -> Result<AnyFilter, ScenarioError> {
        let bad = |source| ScenarioError::Filter {
            file: file.to_owned(),
            source,
        };
        Ok(match self.filter {
            FilterSpec::IntegralSliding {
                stage1,
                stage2,
                scheme,
            } => AnyFilter::IntegralSliding(
                IntegralSlidingFilter::new(stage1, stage2, scheme.scheme()).map_err(bad)?,
            ),
            FilterSpec::Levant {
                lipschitz,
                substeps,
            } => AnyFilter::Levant(Levant::new(lipschitz.get(), substeps.get()).map_err(bad)?),
            FilterSpec::FirstOrder { tau_s } => {
                AnyFilter::FirstOrder(FirstOrder::new(tau_s.get()).map_err(bad)?)
            }
        })
    }

    pub(super) fn controller(&self, file: &str) -> Result<AnyController, ScenarioError> {
        let bad = |source| ScenarioError::Controller {
            file: file.to_owned(),
            source,
        };
        let filter = self.filter(file)?;
        Ok(match self.controller {
            ControllerSpec::SuperTwisting {
                outer_surface,
                outer_reaching,
                inner_surface,
                inner_reaching,
                derivative,
                algebraic_loop,
                filter_start,
            } => {
                let st_loop = |which, surface, reaching| {
                    StLoop::new(which, surface, reaching, derivative, algebraic_loop).map_err(bad)
                };
                AnyController::SuperTwisting(SuperTwistingCascade {
                    outer: st_loop("outer", outer_surface, outer_reaching)?,
                    inner: st_loop("inner", inner_surface, inner_reaching)?,
                    filter,
                    filter_start,
                })
            }
            ControllerSpec::ConventionalSmc { outer, inner } => {
                AnyController::Smc(ConventionalSmc::new(outer, inner, filter).map_err(bad)?)
            }
            ControllerSpec::DesignedSmc { .. } => {
                let (outer, inner, _) = self.designed_smc(file)?;
                AnyController::Smc(ConventionalSmc::new(outer, inner, filter).map_err(bad)?)
            }
            ControllerSpec::Ndi {
                outer,
                inner,
                use_estimate,
            } => {
                let gains = |l: NdiLoopDesign| l.gains().map_err(bad);
                AnyController::Ndi(
                    NdiCascade::new(gains(outer)?, gains(inner)?, filter, use_estimate)
                        .map_err(bad)?,
                )
            }
        })
    }

    /// The gains of a [`ControllerSpec::DesignedSmc`]: the inner loop for d̄_w, the outer for
    /// d̄_Ω plus what the inner loop leaves: with w = ψ + σ_w, the outer sliding variable obeys
    /// σ̇_Ω = … + d_Ω + G_Ω σ_w, so its bound is d̄_Ω + ‖G_Ω‖_∞ |σ_w|, with |σ_w| the inner
    /// layer bound and ‖G_Ω‖_∞ (Eq. (23)) taken at the initial α and β.
    /// Also returns the outer loop's bound d̄ (rad/s) that its ρ is sized for.
    pub fn designed_smc(
        &self,
        file: &str,
    ) -> Result<(SmcLoopGains, SmcLoopGains, f64), ScenarioError> {
        let ControllerSpec::DesignedSmc { outer, inner } = self.controller else {
            return Err(invalid(file, InvalidScenario::NotDesignedSmc));
        };
        let bad = |source| ScenarioError::Controller {
            file: file.to_owned(),
            source,
        };
        let h = self.sample_time_s.get();
        let b = &self.bounds;
        let inner = inner.gains(b.d_w_radps2.get(), h).map_err(bad)?;
        let g = rlv_dynamics::model::g_omega(
            self.initial.alpha_deg.get().to_radians(),
            self.initial.beta_deg.get().to_radians(),
        );
        let g_norm = (0..3)
            .map(|i| g.row(i).iter().map(|v| v.abs()).sum::<f64>())
            .fold(0.0, f64::max);
        let outer_bound = b.d_omega_radps.get() + g_norm * inner.layer_bound(b.d_w_radps2.get());
        let outer = outer.gains(outer_bound, h).map_err(bad)?;
        Ok((outer, inner, outer_bound))
    }
}
