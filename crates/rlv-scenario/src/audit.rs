//! Every gain condition of Theorems 1–4 for a scenario, with the scenario's bounds.

use cascade_core::audit::Audit;
use sm_filters::audit_theorem3;
use sm_observers::audit_theorem1;
use st_control::{audit_theorem2, LoopKind};

use crate::{ControllerSpec, FilterSpec, ObserverSpec, Scenario};

/// The audits that apply to the scenario's blocks (none for blocks without a theorem).
pub fn audit(s: &Scenario) -> Vec<Audit> {
    let b = &s.bounds;
    let mut out = Vec::new();
    if let ObserverSpec::Ftsmdo { attitude, rate } = &s.observer {
        out.push(audit_theorem1(
            "Ω",
            &attitude.gains(),
            b.d_omega_radps.get(),
        ));
        out.push(audit_theorem1("w", &rate.gains(), b.d_w_radps2.get()));
    }
    // A designed SMC that cannot be built has no gains to audit; `build` reports why.
    let smc = match &s.controller {
        ControllerSpec::ConventionalSmc { outer, inner } => {
            Some((*outer, *inner, b.d_omega_radps.get()))
        }
        ControllerSpec::DesignedSmc { .. } => s.designed_smc("scenario").ok(),
        _ => None,
    };
    if let Some((outer, inner, outer_bound)) = smc {
        // The reaching condition of each loop: the inner one at d̄_w, the outer one at the bound
        // its ρ must cover (d̄_Ω, and for a designed SMC also what the inner loop leaves).
        let h = s.sample_time_s.get();
        let mut o = outer.audit(outer_bound, h);
        o.theorem = format!("{} — outer loop", o.theorem);
        let mut i = inner.audit(b.d_w_radps2.get(), h);
        i.theorem = format!("{} — inner loop", i.theorem);
        out.extend([o, i]);
    }
    if let ControllerSpec::SuperTwisting {
        outer_reaching,
        inner_reaching,
        ..
    } = &s.controller
    {
        out.push(audit_theorem2(
            LoopKind::Outer,
            outer_reaching,
            b.b_omega.get(),
        ));
        if let FilterSpec::IntegralSliding { stage1, stage2, .. } = &s.filter {
            out.push(audit_theorem3(
                "1",
                stage1,
                b.rate_command_rate_radps2.get(),
                b.filter_error_radps.get(),
            ));
            out.push(audit_theorem3(
                "2",
                stage2,
                b.psi_rate_radps2.get(),
                b.filter_error_radps.get(),
            ));
        }
        out.push(audit_theorem2(LoopKind::Inner, inner_reaching, b.b_w.get()));
    }
    out
}
