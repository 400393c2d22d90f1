//! The dispersed values: inverse CDFs against published quantiles, bounds, Latin-hypercube
//! strata, and the seed rules (a run's values depend on (master seed, run, name) only).

use proptest::prelude::*;
use rlv_campaign::sample::{
    normal_cdf, normal_quantile, strata, unit, Distribution, Sampler, Sampling,
};

/// Standard normal quantiles to 16 significant digits, as computed by Wichura's algorithm AS 241
/// (Applied Statistics 37, 1988; relative error about 1e-16), an independent method.
const QUANTILES: &[(f64, f64)] = &[
    (0.5, 0.0),
    (0.975, 1.959_963_984_540_054),
    (0.025, -1.959_963_984_540_054),
    (0.995, 2.575_829_303_548_901),
    (0.841_344_746_068_542_9, 1.0),
    (0.999_999_999, 5.997_807_019_601_638),
    (1e-10, -6.361_340_902_404_056),
    (0.01, -2.326_347_874_040_841),
];

#[test]
fn the_normal_quantile_meets_published_values() {
    for &(p, z) in QUANTILES {
        let got = normal_quantile(p);
        let tol = 1e-13 * z.abs().max(1.0);
        assert!((got - z).abs() <= tol, "Φ⁻¹({p}) = {got}, expected {z}");
    }
    assert_eq!(normal_quantile(0.0), f64::NEG_INFINITY);
    assert_eq!(normal_quantile(1.0), f64::INFINITY);
    assert!(normal_quantile(-0.1).is_nan() && normal_quantile(f64::NAN).is_nan());
}

proptest! {
    #[test]
    fn the_quantile_inverts_the_cdf(p in 1e-300f64..1.0) {
        let x = normal_quantile(p);
        let back = normal_cdf(x);
        prop_assert!((back - p).abs() <= 1e-12 * p.max(1e-300) + 1e-15, "p {p} x {x} back {back}");
    }

    #[test]
    fn every_distribution_stays_in_its_support(u in 1e-16f64..1.0, lo in -1e3f64..1e3, w in 1e-3f64..1e3) {
        let hi = lo + w;
        let uniform = Distribution::Uniform { low: lo, high: hi }.at(u);
        prop_assert!((lo..=hi).contains(&uniform));
        let t = Distribution::TruncatedNormal { mean: lo, std: w, low: lo + 0.5 * w, high: hi }.at(u);
        prop_assert!((lo + 0.5 * w..=hi).contains(&t), "truncated {t}");
        let l = Distribution::LogUniform { low: w, high: 2.0 * w + 1.0 }.at(u);
        prop_assert!((w..=2.0 * w + 1.0).contains(&l));
        let c = Distribution::Choice(vec![1.0, 2.0, 3.0]).at(u);
        prop_assert!([1.0, 2.0, 3.0].contains(&c));
        let s = Distribution::Seed.at(u);
        prop_assert!((0.0..9_007_199_254_740_992.0).contains(&s) && s.fract() == 0.0);
    }
}

#[test]
fn unit_numbers_are_open_and_keyed_by_seed_run_and_name() {
    for run in 0..2000 {
        let u = unit(7, run, "beta0");
        assert!(u > 0.0 && u < 1.0);
    }
    assert_eq!(unit(7, 5, "beta0"), unit(7, 5, "beta0"));
    assert_ne!(
        unit(7, 5, "beta0"),
        unit(8, 5, "beta0"),
        "master seeds share a stream"
    );
    assert_ne!(
        unit(7, 5, "beta0"),
        unit(7, 5, "beta1"),
        "names share a stream"
    );
    assert_ne!(
        unit(7, 5, "beta0"),
        unit(7, 6, "beta0"),
        "runs share a number"
    );
}

/// ChaCha8 is specified bit for bit: these numbers are the same on every platform and in every
/// later version; a change of the key, stream or word layout would move them (and every
/// campaign's values).
#[test]
fn unit_numbers_are_pinned() {
    let got: Vec<f64> = (0..3).map(|r| unit(2026, r, "beta0_deg")).collect();
    let pinned = [PIN0, PIN1, PIN2];
    assert_eq!(got, pinned, "{got:?}");
}

const PIN0: f64 = 0.539_168_337_434_505_5;
const PIN1: f64 = 0.015_310_865_970_156_795;
const PIN2: f64 = 0.051_063_633_358_481_8;

#[test]
fn sample_moments_of_the_distributions() {
    // 20,000 draws: the sample mean within 4 standard errors, the variance within 5 %.
    let n = 20_000u64;
    let cases: [(Distribution, f64, f64); 3] = [
        (
            Distribution::Uniform {
                low: 2.0,
                high: 5.0,
            },
            3.5,
            0.75,
        ),
        (
            Distribution::Normal {
                mean: -1.0,
                std: 0.3,
            },
            -1.0,
            0.09,
        ),
        // Truncated at ±1σ: variance 1 − 2φ(1)/(Φ(1) − Φ(−1)) = 0.290_901_4.
        (
            Distribution::TruncatedNormal {
                mean: 0.0,
                std: 1.0,
                low: -1.0,
                high: 1.0,
            },
            0.0,
            0.290_901_4,
        ),
    ];
    for (d, mean, var) in cases {
        let xs: Vec<f64> = (0..n).map(|r| d.at(unit(1, r, "moments"))).collect();
        let m = xs.iter().sum::<f64>() / n as f64;
        let v = xs.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1) as f64;
        assert!(
            (m - mean).abs() < 4.0 * (var / n as f64).sqrt(),
            "{d}: mean {m}"
        );
        assert!(
            (v / var - 1.0).abs() < 0.05,
            "{d}: variance {v}, expected {var}"
        );
    }
}

#[test]
fn latin_hypercube_uses_each_stratum_once_and_a_prefix_is_the_same_design() {
    let n = 97;
    let names = vec!["a".to_owned(), "b".to_owned()];
    let s = Sampler::new(3, &names, Sampling::LatinHypercube, n);
    for k in 0..2 {
        let mut seen = vec![false; n as usize];
        for run in 0..u64::from(n) {
            let u = s.unit(k, run);
            let cell = (u * f64::from(n)) as usize;
            assert!(!seen[cell], "stratum {cell} drawn twice");
            seen[cell] = true;
        }
    }
    let mut p = strata(3, "a", n);
    p.sort_unstable();
    assert_eq!(p, (0..n).collect::<Vec<_>>());
    assert_ne!(
        strata(3, "a", n),
        strata(3, "b", n),
        "dispersions share a permutation"
    );
    // Plain sampling: the value of a run does not depend on the planned count.
    let a = Sampler::new(3, &names, Sampling::Plain, 10);
    let b = Sampler::new(3, &names, Sampling::Plain, 10_000);
    assert_eq!(a.unit(1, 7), b.unit(1, 7));
}

#[test]
fn bad_distributions_are_refused_with_the_fix() {
    const CASES: &[(&str, &str)] = &[
        ("Uniform(low: 2.0, high: 1.0)", "must be below `high`"),
        (
            "Normal(mean: 0.0, std: 0.0)",
            "`std` is 0: it must be above 0",
        ),
        ("LogUniform(low: 0.0, high: 1.0)", "0 < low < high"),
        ("Choice([])", "at least two different values"),
        ("Choice([2.0, 2.0])", "at least two different values"),
        (
            "TruncatedNormal(mean: 0.0, std: 1.0, low: 40.0, high: 41.0)",
            "holds no probability",
        ),
        ("Uniform(low: 0.0)", "high"),
        ("Beta(a: 1.0)", "Beta"),
    ];
    for (text, fragment) in CASES {
        let e = ron::from_str::<Distribution>(text).unwrap_err().to_string();
        assert!(e.contains(fragment), "{text}: {e}");
    }
}
