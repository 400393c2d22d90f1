//! The min and max of every channel at every sample, per column of a figure's time axis.
//!
//! A figure drawn from them shows every sample's extent: the loop's ≈65 Hz limit cycle is a
//! band, not the false low-frequency wave a decimated log draws.

use rlv_output::{TrajectoryRow, COLUMNS};

use crate::error::ReproduceError;

/// Columns of a figure's time axis over the planned duration of a run: the recorder keeps the
/// min and max of every channel over the samples of each (with 1 ms samples over 40 s, 20
/// samples a column), so that a figure drawn from them shows every sample's extent and the
/// ≈65 Hz limit cycle of the loop is a band, not the false low-frequency wave a 10 ms log
/// draws (its Nyquist frequency is 50 Hz).
pub const ENVELOPE_BINS: usize = 2000;

/// A channel computed from a trajectory row.
pub type RowChannel = fn(&TrajectoryRow) -> f64;

/// Channels computed from a trajectory row besides its columns, by name: the tracking errors
/// of Fig. 2, rad (the envelope of a difference is not the difference of the envelopes).
pub const DERIVED: [(&str, RowChannel); 3] = [
    ("alpha_error_rad", |r| r.alpha_rad - r.alpha_cmd_rad),
    ("beta_error_rad", |r| r.beta_rad - r.beta_cmd_rad),
    ("mu_error_rad", |r| r.mu_rad - r.mu_cmd_rad),
];

/// The min and max of a fixed set of channels at every sample, per column of a time axis
/// divided into equal numbers of planned samples: O(columns) memory, whatever the run's length.
#[derive(Debug, Clone)]
pub struct Envelopes {
    names: Vec<&'static str>,
    planned_samples: u64,
    count: Vec<u32>,
    /// First and last sample time in each column, s.
    t: Vec<(f64, f64)>,
    /// Per column, per channel (column-major: `[bin * names.len() + channel]`).
    lo: Vec<f64>,
    hi: Vec<f64>,
}

/// One channel's envelope, per column: where no sample fell in a column (a run that stopped
/// early), its time and bounds are NaN.
#[derive(Debug, Clone, PartialEq)]
pub struct Envelope {
    /// Middle of the column's first and last sample times, s.
    pub t: Vec<f64>,
    pub min: Vec<f64>,
    pub max: Vec<f64>,
    /// Samples in each column.
    pub count: Vec<u32>,
}

impl Envelopes {
    /// Empty envelopes of `names` over `planned_samples` samples in `bins` columns (fewer when
    /// the run has fewer samples, so that every column of a finished run holds one).
    pub fn new(names: Vec<&'static str>, planned_samples: u64, bins: usize) -> Self {
        let planned = planned_samples.max(1);
        let bins = bins.clamp(1, usize::try_from(planned).unwrap_or(usize::MAX));
        let n = names.len();
        Self {
            names,
            planned_samples: planned,
            count: vec![0; bins],
            t: vec![(f64::NAN, f64::NAN); bins],
            lo: vec![f64::INFINITY; bins * n],
            hi: vec![f64::NEG_INFINITY; bins * n],
        }
    }

    /// The envelopes of the trajectory columns and [`DERIVED`] for a run of this timing.
    pub fn of_run(planned_samples: u64) -> Self {
        let names = COLUMNS
            .iter()
            .copied()
            .chain(DERIVED.iter().map(|(n, _)| *n))
            .collect();
        Self::new(names, planned_samples, ENVELOPE_BINS)
    }

    /// Number of columns.
    pub fn bins(&self) -> usize {
        self.count.len()
    }

    /// Planned samples per column.
    pub fn samples_per_bin(&self) -> f64 {
        self.planned_samples as f64 / self.bins() as f64
    }

    /// Adds sample `k` at time `t`, with one value per channel in the order of the names
    /// (non-finite values are left out of the bounds; a sample past the plan goes to the last
    /// column).
    pub fn add(&mut self, k: u64, t: f64, values: impl IntoIterator<Item = f64>) {
        let bins = self.bins();
        let bin = (u128::from(k) * bins as u128 / u128::from(self.planned_samples)) as usize;
        let bin = bin.min(bins - 1);
        let n = self.names.len();
        self.count[bin] += 1;
        let span = &mut self.t[bin];
        if self.count[bin] == 1 {
            span.0 = t;
        }
        span.1 = t;
        let (lo, hi) = (&mut self.lo[bin * n..][..n], &mut self.hi[bin * n..][..n]);
        for ((l, h), v) in lo.iter_mut().zip(hi.iter_mut()).zip(values) {
            if v.is_finite() {
                *l = l.min(v);
                *h = h.max(v);
            }
        }
    }

    /// One channel by name, or the error that names the channels.
    pub fn channel(&self, name: &str) -> Result<Envelope, ReproduceError> {
        let j = self.names.iter().position(|c| *c == name).ok_or_else(|| {
            ReproduceError::UnknownChannel {
                name: name.to_owned(),
                channels: self.names.clone(),
            }
        })?;
        let n = self.names.len();
        let bound = |v: &[f64], b: usize| {
            let x = v[b * n + j];
            if self.count[b] > 0 && x.is_finite() {
                x
            } else {
                f64::NAN
            }
        };
        let bins = 0..self.bins();
        Ok(Envelope {
            t: self.t.iter().map(|(a, b)| 0.5 * (a + b)).collect(),
            min: bins.clone().map(|b| bound(&self.lo, b)).collect(),
            max: bins.map(|b| bound(&self.hi, b)).collect(),
            count: self.count.clone(),
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A 65 Hz sine sampled at 1 kHz and binned into 20 ms columns is a band from −A to +A in
    /// every column, where every 10th sample of it (the 10 ms log) swings far less in many of
    /// them: the alias the envelope avoids.
    #[test]
    fn a_limit_cycle_above_the_log_nyquist_frequency_is_a_full_band() {
        let (a, f, h) = (0.3, 65.0, 1e-3);
        let (samples, bins) = (40_000u64, 2000);
        let mut env = Envelopes::new(vec!["x", "decimated"], samples, bins);
        let mut logged = 0.0;
        for k in 0..=samples {
            let t = k as f64 * h;
            let x = a * (2.0 * std::f64::consts::PI * f * t).sin();
            if k % 10 == 0 {
                logged = x;
            }
            env.add(k, t, [x, logged]);
        }
        let (x, d) = (env.channel("x").unwrap(), env.channel("decimated").unwrap());
        assert_eq!(env.samples_per_bin(), 20.0);
        assert_eq!(x.count.iter().sum::<u32>() as u64, samples + 1);
        for b in 0..bins {
            assert!(
                x.min[b] <= -0.97 * a && x.max[b] >= 0.97 * a,
                "column {b}: {x:?}"
            );
            let t = (b as f64 + 0.5) * 20.0 * h;
            assert!(
                (x.t[b] - t).abs() < 1e-3,
                "column {b} centred at {}",
                x.t[b]
            );
        }
        let narrow = (0..bins).filter(|&b| d.max[b] - d.min[b] < a).count();
        assert!(
            narrow > bins / 4,
            "{narrow} of {bins} decimated columns are narrow"
        );
    }

    /// Columns no sample reached are NaN; an unknown channel is an error naming the channels.
    #[test]
    fn empty_columns_and_unknown_channels() {
        let mut env = Envelopes::new(vec!["x"], 100, 10);
        for k in 0..35 {
            env.add(k, k as f64, [k as f64]);
        }
        let x = env.channel("x").unwrap();
        assert_eq!((x.min[0], x.max[0], x.count[0]), (0.0, 9.0, 10));
        assert_eq!((x.min[3], x.max[3], x.count[3]), (30.0, 34.0, 5));
        assert!(x.min[4].is_nan() && x.max[9].is_nan() && x.t[4].is_nan());
        let err = env.channel("y").unwrap_err().to_string();
        assert!(err.contains("`y`") && err.contains("\"x\""), "{err}");
        assert_eq!(Envelopes::new(vec!["x"], 5, 2000).bins(), 5);
    }
}
