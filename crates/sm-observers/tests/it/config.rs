//! A loop as a configuration file writes it ([`FtsmdoLoopConfig`]): it builds the loop of its
//! parts, and checks what the loop's constructor checks.

use sm_observers::{Discretization, FtsmdoGains, FtsmdoLoop, FtsmdoLoopConfig, ObserverError};

fn paper(smoothing_tau_s: Option<f64>) -> FtsmdoLoopConfig {
    let g = FtsmdoGains::PAPER;
    FtsmdoLoopConfig {
        alpha: g.alpha,
        k1: g.k1,
        k2: g.k2,
        p: g.p,
        q: g.q,
        discretization: Discretization::Implicit,
        smoothing_tau_s,
    }
}

#[test]
fn a_configuration_builds_the_loop_of_its_parts() {
    for tau in [None, Some(0.01)] {
        let c = paper(tau);
        assert_eq!(c.gains(), FtsmdoGains::PAPER);
        assert_eq!(c.validate(), Ok(()));
        let built = c.build().unwrap();
        let direct = FtsmdoLoop::new(FtsmdoGains::PAPER, Discretization::Implicit, tau).unwrap();
        assert_eq!(built, direct);
    }
}

#[test]
fn a_configuration_refuses_what_the_loop_refuses() {
    let swapped = FtsmdoLoopConfig {
        p: 1.0,
        ..paper(None)
    };
    let e = swapped.validate().unwrap_err();
    assert!(matches!(e, ObserverError::Gain { name: "p", .. }), "{e}");
    assert_eq!(swapped.build().unwrap_err(), e);
    let e = paper(Some(-1.0)).validate().unwrap_err();
    assert!(
        matches!(
            e,
            ObserverError::Gain {
                name: "smoothing time constant",
                ..
            }
        ),
        "{e}"
    );
}
