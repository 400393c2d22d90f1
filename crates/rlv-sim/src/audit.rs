//! Every gain condition of Theorems 1–4 for a scenario, with the scenario's bounds.

use cascade_core::audit::Audit;
use sm_filters::{audit_theorem3, StageGains};
use sm_observers::{audit_theorem1, FtsmdoGains};
use st_control::audit_theorem2;

use crate::scenario::{ControllerSpec, FilterSpec, ObserverSpec, Scenario};

/// The audits that apply to the scenario's blocks (none for blocks without a theorem).
pub fn audit(s: &Scenario) -> Vec<Audit> {
    let b = &s.bounds;
    let mut out = Vec::new();
    if let ObserverSpec::Ftsmdo { attitude, rate } = &s.observer {
        let g = |l: &crate::scenario::FtsmdoLoopSpec| FtsmdoGains {
            alpha: l.alpha,
            k1: l.k1,
            k2: l.k2,
            p: l.p,
            q: l.q,
        };
        out.push(audit_theorem1("Ω", &g(attitude), b.d_omega_radps));
        out.push(audit_theorem1("w", &g(rate), b.d_w_radps2));
    }
    if let ControllerSpec::SuperTwisting {
        outer_reaching,
        inner_reaching,
        ..
    } = &s.controller
    {
        out.push(audit_theorem2("Ω", outer_reaching, b.b_omega));
        if let FilterSpec::IntegralSliding { stage1, stage2, .. } = &s.filter {
            let g = |st: &crate::scenario::StageSpec| StageGains {
                kappa: st.kappa,
                sigma: st.sigma,
                mu: st.mu_s,
            };
            out.push(audit_theorem3(
                "1",
                &g(stage1),
                b.rate_command_rate_radps2,
                b.filter_error_radps,
            ));
            out.push(audit_theorem3(
                "2",
                &g(stage2),
                b.psi_rate_radps2,
                b.filter_error_radps,
            ));
        }
        out.push(audit_theorem2("w", inner_reaching, b.b_w));
    }
    out
}
