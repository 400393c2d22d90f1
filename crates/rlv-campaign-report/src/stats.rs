//! The statistics of the report: Wilson score intervals, Spearman rank correlations,
//! nearest-rank percentiles, and numbers with a fixed count of significant digits.

/// The two-sided 95 % normal quantile z₀.₉₇₅ used for the pass-rate intervals.
pub const Z95: f64 = 1.959_963_984_540_054;

/// The Wilson score interval for a binomial proportion: `passes` successes in `n` trials at
/// the normal quantile `z` (1.96 for 95 %), as (lower, upper) in [0, 1].
///
/// With p̂ = k/n: (p̂ + z²/2n ± z √(p̂(1 − p̂)/n + z²/4n²)) / (1 + z²/n) (Wilson 1927,
/// Eq. (11); Newcombe 1998, method 3). Unlike the Wald interval it stays inside [0, 1] and
/// keeps its coverage near p = 0 and p = 1. `passes` above `n` is taken as `n`; `n = 0` (no
/// information) gives (0, 1).
pub fn wilson(passes: u64, n: u64, z: f64) -> (f64, f64) {
    if n == 0 {
        return (0.0, 1.0);
    }
    let (k, n) = (passes.min(n) as f64, n as f64);
    let p = k / n;
    let z2 = z * z;
    let denom = 1.0 + z2 / n;
    let centre = (p + z2 / (2.0 * n)) / denom;
    let half = z / denom * (p * (1.0 - p) / n + z2 / (4.0 * n * n)).sqrt();
    (
        (centre - half).clamp(0.0, 1.0),
        (centre + half).clamp(0.0, 1.0),
    )
}

/// Ranks 1…n of the values, ties given the average of the ranks they span.
fn average_ranks(v: &[f64]) -> Vec<f64> {
    let mut order: Vec<usize> = (0..v.len()).collect();
    order.sort_by(|a, b| v[*a].total_cmp(&v[*b]));
    let mut ranks = vec![0.0; v.len()];
    let mut i = 0;
    while i < order.len() {
        let mut j = i;
        while j + 1 < order.len() && v[order[j + 1]] == v[order[i]] {
            j += 1;
        }
        let rank = (i + j) as f64 / 2.0 + 1.0;
        for o in &order[i..=j] {
            ranks[*o] = rank;
        }
        i = j + 1;
    }
    ranks
}

/// Spearman's rank correlation ρ of paired samples: the Pearson correlation of their ranks,
/// ties given average ranks (Spearman 1904; the tie rule of Kendall, "Rank Correlation
/// Methods", ch. 3).
///
/// `None` when the slices differ in length, hold fewer than two pairs or a non-finite value,
/// or when either sample is constant (ρ is undefined).
pub fn spearman(x: &[f64], y: &[f64]) -> Option<f64> {
    if x.len() != y.len() || x.len() < 2 || x.iter().chain(y).any(|v| !v.is_finite()) {
        return None;
    }
    let (rx, ry) = (average_ranks(x), average_ranks(y));
    let mean = (x.len() as f64 + 1.0) / 2.0;
    let (mut sxy, mut sxx, mut syy) = (0.0, 0.0, 0.0);
    for (a, b) in rx.iter().zip(&ry) {
        let (a, b) = (a - mean, b - mean);
        sxy += a * b;
        sxx += a * a;
        syy += b * b;
    }
    (sxx > 0.0 && syy > 0.0).then(|| (sxy / (sxx * syy).sqrt()).clamp(-1.0, 1.0))
}

/// The p-th percentile (0 < p ≤ 100) of values sorted ascending by the nearest-rank rule: the
/// value of rank ⌈p·n/100⌉ (1-based; rank 1 for p = 0). `None` for no values or p outside
/// [0, 100]. It is always one of the values, never an interpolation.
pub fn nearest_rank(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !(0.0..=100.0).contains(&p) {
        return None;
    }
    let rank = (p / 100.0 * sorted.len() as f64).ceil() as usize;
    sorted.get(rank.clamp(1, sorted.len()) - 1).copied()
}

/// The finite values, sorted ascending.
pub(crate) fn sorted_finite(v: impl IntoIterator<Item = f64>) -> Vec<f64> {
    let mut s: Vec<f64> = v.into_iter().filter(|x| x.is_finite()).collect();
    s.sort_by(f64::total_cmp);
    s
}

/// `v` with `digits` significant digits ("0.2553", "12.30", "1.235e7"); "—" when not finite.
pub(crate) fn sig(v: f64, digits: usize) -> String {
    if !v.is_finite() {
        return "—".into();
    }
    if v == 0.0 {
        return "0".into();
    }
    let p = digits.max(1) - 1;
    let rounded: f64 = format!("{v:.p$e}").parse().unwrap_or(v);
    let e = rounded.abs().log10().floor() as i32;
    if !(-3..6).contains(&e) {
        return format!("{v:.p$e}");
    }
    let decimals = (p as i32 - e).max(0) as usize;
    format!("{rounded:.decimals$}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn significant_digits() {
        let cases: &[(f64, usize, &str)] = &[
            (0.255_288_5, 4, "0.2553"),
            (1.0, 4, "1.000"),
            (0.0, 4, "0"),
            (-0.4, 4, "-0.4000"),
            (9.999_96, 4, "10.00"),
            (123_456.0, 3, "123000"),
            (1.234_5e7, 4, "1.234e7"),
            (2.5e-5, 2, "2.5e-5"),
            (f64::NAN, 4, "—"),
        ];
        for (v, d, want) in cases {
            assert_eq!(sig(*v, *d), *want, "{v} to {d} digits");
        }
    }

    #[test]
    fn average_ranks_share_ties() {
        assert_eq!(average_ranks(&[3.0, 1.0, 2.0, 2.0]), [4.0, 1.0, 2.5, 2.5]);
        assert_eq!(average_ranks(&[5.0, 5.0, 5.0]), [2.0, 2.0, 2.0]);
    }
}
