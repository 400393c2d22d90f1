//! Metrics computed inside the run at the full sample rate (decimated logs alias chattering;
//! paper notes, item 25): [`RlvMetrics`], a probe whose [`RlvMetrics::summary`] is the run's
//! [`Summary`].
//!
//! Every metric is streaming: the monitor holds a fixed set of running sums, peaks and counts,
//! sized at construction, and observing a sample neither allocates nor grows anything, so a run
//! of any length needs the same memory.

use cascade_sim::{Flow, Probe, ProbeError, Record, Stop};
use rlv_dynamics::{idx, RlvInput, State};

use crate::summary::{
    ConvergenceMetrics, DeflectionMetrics, ElasticMetrics, EntryValue, EstimateMetrics, Metric,
    MomentMetrics, Performance, SaturationMetrics, StopSummary, Summary,
};

mod convergence;
mod tracking;

pub use convergence::{ObserverLoop, BALL_FRACTION};
pub use tracking::TrackingError;

use convergence::Convergence;
use tracking::Window;

/// The reason of every metric of a run that observed no sample.
pub(crate) const NO_SAMPLES: &str = "no samples: the run stopped at its first sample";

/// The full-rate monitor: fixed running sums, peaks and counts; observing a sample does not
/// allocate, and the memory does not depend on the run's length.
pub struct RlvMetrics {
    h: f64,
    band: f64,
    estimate_from: f64,
    tracking: [TrackingError; 3],
    est: [[f64; 2]; 2],
    est_n: u64,
    moment_peak: [Window; 3],
    moment_tv: [f64; 3],
    moment_tv_after: [f64; 3],
    after_1s: u64,
    moment_early: [Window; 3],
    moment_late: [Window; 3],
    rate_early: [Window; 3],
    rate_late: [Window; 3],
    prev_u: Option<[f64; 3]>,
    eta_peak: [Window; 3],
    eta_first: [Window; 3],
    eta_last: [Window; 3],
    eta_rate_peak: [Window; 3],
    eta_rate_first: [Window; 3],
    eta_rate_last: [Window; 3],
    deflection_first: [Window; 3],
    deflection_last: [Window; 3],
    prev_deflection: Option<[f64; 3]>,
    prev_truth: Option<[cascade_core::Vec3; 2]>,
    prev_known: [cascade_core::Vec3; 2],
    /// Per loop, over the window's samples with a previous sample: Σ‖d̂_k − d_{k−1}‖²,
    /// Σ‖d_k − d_{k−1}‖², Σ‖d_k‖², Σ¼‖k_k − k_{k−1}‖².
    est_prev: [[f64; 4]; 2],
    est_prev_n: u64,
    convergence: [Convergence; 2],
    last5_from: f64,
    /// The first sample of each window ([`Windows`]).
    from: Windows,
    sat: [u64; 3],
    sat_any: u64,
    rate_limited: [u64; 3],
    alloc2: f64,
    n: u64,
    /// How the run ended, once it has ([`Probe::finish`]): `Some(None)` when it reached its
    /// last sample, `Some(Some(stop))` when it stopped early.
    end: Option<Option<StopSummary>>,
}

impl RlvMetrics {
    /// A monitor for `samples` planned samples of period `h` s, band in rad, estimates averaged
    /// from `estimate_from` s on.
    pub fn new(samples: u64, h: f64, band: f64, estimate_from: f64) -> Self {
        let w = [Window::default(); 3];
        Self {
            h,
            band,
            estimate_from,
            tracking: std::array::from_fn(|_| TrackingError::new(samples, h, band)),
            est: [[0.0; 2]; 2],
            est_n: 0,
            moment_peak: w,
            moment_tv: [0.0; 3],
            moment_tv_after: [0.0; 3],
            after_1s: 0,
            moment_early: w,
            moment_late: w,
            rate_early: w,
            rate_late: w,
            prev_u: None,
            eta_peak: w,
            eta_first: w,
            eta_last: w,
            eta_rate_peak: w,
            eta_rate_first: w,
            eta_rate_last: w,
            deflection_first: w,
            deflection_last: w,
            prev_deflection: None,
            prev_truth: None,
            prev_known: [cascade_core::Vec3::zeros(); 2],
            est_prev: [[0.0; 4]; 2],
            est_prev_n: 0,
            convergence: [ObserverLoop {
                bound: 1.0,
                gains: None,
            }; 2]
                .map(Convergence::new),
            last5_from: samples as f64 * h - 5.0,
            from: Windows::new(samples, h, estimate_from),
            sat: [0; 3],
            sat_any: 0,
            rate_limited: [0; 3],
            alloc2: 0.0,
            n: 0,
            end: None,
        }
    }

    /// The same monitor with a settling dwell of `seconds` (by default a quarter of the planned
    /// run): a channel counts as settled only when it has been in the band at least that long
    /// at the end of the run ([`TrackingError::with_dwell`]).
    pub fn with_settle_dwell(mut self, seconds: f64) -> Self {
        let samples = first_sample_at(seconds, self.h);
        for t in &mut self.tracking {
            *t = t.clone().with_dwell(samples);
        }
        self
    }
}

impl RlvMetrics {
    /// The observer's loops (attitude, rate) for the convergence metrics of Theorem 1; without
    /// them the ladder's top is 1 in each loop's units and no bound is computed.
    pub fn with_observer(mut self, loops: [ObserverLoop; 2]) -> Self {
        self.convergence = loops.map(Convergence::new);
        self
    }
}

/// The first sample of each time window of the metrics, fixed when the monitor is made
/// ([`first_sample_at`]).
#[derive(Debug, Clone, Copy)]
struct Windows {
    /// The estimate window's first sample.
    estimate: u64,
    /// t = 1 s, 2 s and 5 s.
    one_s: u64,
    two_s: u64,
    five_s: u64,
    /// The last 5 s of the planned run.
    last_5s: u64,
}

/// The first sample k with k h ≥ t, to a millionth of a sample (0 for t ≤ 0 or NaN): so that a
/// last-bit change of h or t moves no sample across the boundary.
fn first_sample_at(t: f64, h: f64) -> u64 {
    let k = (t / h - 1e-6).ceil();
    if k.is_nan() || k <= 0.0 {
        0
    } else if k >= u64::MAX as f64 {
        u64::MAX
    } else {
        k as u64
    }
}

impl Windows {
    fn new(samples: u64, h: f64, estimate_from: f64) -> Self {
        let at = |t: f64| first_sample_at(t, h);
        Self {
            estimate: at(estimate_from),
            one_s: at(1.0),
            two_s: at(2.0),
            five_s: at(5.0),
            last_5s: at(samples as f64 * h - 5.0),
        }
    }
}

impl Probe<State, RlvInput> for RlvMetrics {
    /// Records how the run ended, for [`RlvMetrics::summary`].
    fn finish<E: std::error::Error + 'static>(&mut self, _samples: u64, stop: Option<&Stop<E>>) {
        self.end = Some(stop.map(StopSummary::of));
    }

    #[inline]
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        let (k, from) = (r.k, self.from);
        let e = r.sample.omega - r.reference.omega_d;
        for (channel, e) in self.tracking.iter_mut().zip(e.iter()) {
            channel.observe(*e);
        }
        if k >= from.estimate {
            self.observe_estimates(r);
        }
        self.observe_convergence(r);
        self.observe_deflections(k, &r.input.deflections);
        let u = r.control.u;
        if k >= from.one_s {
            self.after_1s += 1;
        }
        for i in 0..3 {
            self.moment_peak[i].add_peak(u[i]);
            let w = r.sample.w[i];
            if k < from.two_s {
                self.moment_early[i].add_peak(u[i]);
                self.rate_early[i].add_peak(w);
            }
            if k >= from.five_s {
                self.moment_late[i].add_peak(u[i]);
                self.rate_late[i].add_peak(w);
            }
            if let Some(p) = self.prev_u {
                let dv = (u[i] - p[i]).abs();
                self.moment_tv[i] += dv;
                if k >= from.one_s {
                    self.moment_tv_after[i] += dv;
                }
            }
            self.observe_elastic(i, k, r.x[idx::ETA + i], r.x[idx::ETA_DOT + i]);
            self.sat[i] += r.input.saturated[i] as u64;
            self.rate_limited[i] += r.input.rate_limited[i] as u64;
        }
        self.sat_any += r.input.saturated.iter().any(|s| *s) as u64;
        self.alloc2 += r.input.allocation_error.norm_squared();
        self.prev_u = Some([u[0], u[1], u[2]]);
        self.n += 1;
        Ok(Flow::Continue)
    }
}

impl RlvMetrics {
    #[inline]
    fn observe_estimates(&mut self, r: &Record<State, RlvInput>) {
        let pairs = [
            (r.estimate.d_omega, r.true_disturbance.d_omega),
            (r.estimate.d_w, r.true_disturbance.d_w),
        ];
        for (acc, (est, truth)) in self.est.iter_mut().zip(pairs) {
            acc[0] += (est - truth).norm_squared();
            acc[1] += truth.norm_squared();
        }
        self.est_n += 1;
    }

    /// The convergence ladders, every sample; then, in the window, the estimate paired with
    /// the truth one sample earlier.
    #[inline]
    fn observe_convergence(&mut self, r: &Record<State, RlvInput>) {
        let truth = [r.true_disturbance.d_omega, r.true_disturbance.d_w];
        let est = [r.estimate.d_omega, r.estimate.d_w];
        for i in 0..2 {
            let e = (est[i] - truth[i]).norm();
            self.convergence[i].observe(r.k, e, truth[i].norm());
        }
        let w = &r.sample.w;
        let held = self
            .prev_u
            .map_or(r.control.u, |u| cascade_core::Vec3::new(u[0], u[1], u[2]));
        let attitude = r.sample.terms.attitude_drift(w);
        let known = [attitude, r.sample.terms.rate_drift(w, &held)];
        if let (Some(prev), true) = (self.prev_truth, r.k >= self.from.estimate) {
            for (i, acc) in self.est_prev.iter_mut().enumerate() {
                acc[0] += (est[i] - prev[i]).norm_squared();
                acc[1] += (truth[i] - prev[i]).norm_squared();
                acc[2] += truth[i].norm_squared();
                acc[3] += 0.25 * (known[i] - self.prev_known[i]).norm_squared();
            }
            self.est_prev_n += 1;
        }
        self.prev_truth = Some(truth);
        self.prev_known = [attitude, r.sample.terms.rate_drift(w, &r.control.u)];
    }

    #[inline]
    fn observe_deflections(&mut self, k: u64, d: &rlv_aero::Deflections) {
        let now = [d.aileron, d.flap, d.tail];
        if let Some(prev) = self.prev_deflection {
            for i in 0..3 {
                let rate = (now[i] - prev[i]) / self.h;
                if k < self.from.five_s {
                    self.deflection_first[i].add(rate);
                }
                if k >= self.from.last_5s {
                    self.deflection_last[i].add(rate);
                }
            }
        }
        self.prev_deflection = Some(now);
    }

    #[inline]
    fn observe_elastic(&mut self, i: usize, k: u64, eta: f64, eta_dot: f64) {
        self.eta_peak[i].add_peak(eta);
        self.eta_rate_peak[i].add_peak(eta_dot);
        if k < self.from.five_s {
            self.eta_first[i].add_peak(eta);
            self.eta_rate_first[i].add_peak(eta_dot);
        }
        if k >= self.from.last_5s {
            self.eta_last[i].add_peak(eta);
            self.eta_rate_last[i].add_peak(eta_dot);
        }
    }
}

impl RlvMetrics {
    /// The summary of the run. Once the run has ended (the engine finished this probe), the
    /// whole run's: `completed` when it reached its last sample, and the stop when it did not.
    /// Before that, the summary of the samples measured so far, of a run that is still going:
    /// not completed, no settle times, the residuals over the part of the planned run's last
    /// quarter it has reached, and the messages of the unavailable metrics speak of it as
    /// stopped at the time it has reached.
    pub fn summary(&self, scenario: &str) -> Summary {
        match &self.end {
            Some(stop) => self.summarize(scenario, stop.clone(), stop.is_none()),
            None => self.summarize(scenario, None, false),
        }
    }

    /// The summary with the run's end given.
    fn summarize(&self, scenario: &str, stop: Option<StopSummary>, completed: bool) -> Summary {
        let n = self.n.max(1) as f64;
        let mut summary = Summary {
            scenario: scenario.to_owned(),
            completed,
            stop,
            samples: self.n,
            simulated_time_s: self.n as f64 * self.h,
            settle_band_deg: self.band.to_degrees(),
            settle_dwell_s: self.tracking[0].dwell() as f64 * self.h,
            channels: ["alpha", "beta", "mu"]
                .iter()
                .zip(&self.tracking)
                .map(|(name, c)| c.finish(name, completed, f64::to_degrees))
                .collect(),
            d_omega_estimate: self.estimate(0),
            d_w_estimate: self.estimate(1),
            moments: (0..3).map(|i| self.moment(i)).collect(),
            elastic: (0..3).map(|i| self.elastic(i)).collect(),
            deflections: (0..3).map(|i| self.deflection(i)).collect(),
            observer_convergence: Vec::new(),
            rate_peak_first_2s_radps: self.rate_early.map(|w| self.peak(w, "the first 2 s")),
            rate_peak_after_5s_radps: self.rate_late.map(|w| self.peak(w, "t ≥ 5 s")),
            saturation: SaturationMetrics {
                fraction: self.sat.map(|s| self.over_run(|| s as f64 / n)),
                fraction_any: self.over_run(|| self.sat_any as f64 / n),
                time_s: self.sat_any as f64 * self.h,
                fraction_rate_limited: self.rate_limited.map(|s| self.over_run(|| s as f64 / n)),
                rms_allocation_error_nm: self.over_run(|| (self.alloc2 / n).sqrt()),
            },
            non_finite: Vec::new(),
            performance: Performance {
                steps: self.n,
                ..Performance::default()
            },
            domain: rlv_scenario::domain::DomainReport::default(),
        };
        summary.observer_convergence = (0..2)
            .map(|i| {
                let e = [&summary.d_omega_estimate, &summary.d_w_estimate][i];
                self.convergence(i, &e.rms_truth, completed)
            })
            .collect();
        summary.non_finite = summary
            .entries()
            .into_iter()
            .filter(|e| matches!(e.value, EntryValue::NonFinite(_)))
            .map(|e| e.location)
            .collect();
        summary
    }

    /// Where the run ended, for the reasons.
    fn ended(&self) -> String {
        format!("the run ended at t = {} s", self.n as f64 * self.h)
    }

    /// A metric over every sample of the run.
    fn over_run(&self, value: impl FnOnce() -> f64) -> Metric {
        Metric::when(self.n > 0, value, || NO_SAMPLES.into())
    }

    /// The peak of a window, unavailable with the window's name when it holds no sample.
    fn peak(&self, w: Window, window: &str) -> Metric {
        Metric::when(
            w.n > 0,
            || w.peak,
            || match self.n {
                0 => NO_SAMPLES.into(),
                _ => format!("no samples in {window}: {}", self.ended()),
            },
        )
    }

    fn estimate(&self, k: usize) -> EstimateMetrics {
        let [err_prev, step, truth_prev, defect] = self.est_prev[k];
        let n_prev = self.est_prev_n.max(1) as f64;
        let no_pair = || {
            if self.n == 0 {
                return NO_SAMPLES.to_owned();
            }
            format!(
                "no pair of consecutive samples from estimate_from_s = {} s on: {}",
                self.estimate_from,
                self.ended()
            )
        };
        let paired = self.est_prev_n > 0;
        EstimateMetrics {
            relative_previous_sample: match (paired, truth_prev > 0.0) {
                (false, _) => Metric::Unavailable(no_pair()),
                (true, false) => Metric::Unavailable(
                    "undefined: the true disturbance is zero over the window".into(),
                ),
                (true, true) => Metric::of((err_prev / truth_prev).sqrt()),
            },
            rms_truth_step: Metric::when(paired, || (step / n_prev).sqrt(), no_pair),
            rms_euler_defect: Metric::when(paired, || (defect / n_prev).sqrt(), no_pair),
            ..self.estimate_same_sample(k)
        }
    }

    /// The estimate against the truth of the same sample.
    fn estimate_same_sample(&self, k: usize) -> EstimateMetrics {
        let [err, truth] = self.est[k];
        let n = self.est_n.max(1) as f64;
        let none = || {
            format!(
                "no samples from estimate_from_s = {} s on: {}",
                self.estimate_from,
                self.ended()
            )
        };
        let available = self.est_n > 0;
        EstimateMetrics {
            rms_error: Metric::when(available, || (err / n).sqrt(), none),
            rms_truth: Metric::when(available, || (truth / n).sqrt(), none),
            relative: match (available, truth > 0.0) {
                (false, _) => Metric::Unavailable(none()),
                (true, false) => Metric::Unavailable(
                    "undefined: the true disturbance is zero over the window".into(),
                ),
                (true, true) => Metric::of((err / truth).sqrt()),
            },
            relative_previous_sample: Metric::default(),
            rms_truth_step: Metric::default(),
            rms_euler_defect: Metric::default(),
        }
    }

    /// Loop `i`'s convergence into the ball set by the RMS truth, counted only if the run
    /// `completed` (as the settling times).
    fn convergence(&self, i: usize, rms_truth: &Metric, completed: bool) -> ConvergenceMetrics {
        let c = &self.convergence[i];
        if self.n == 0 {
            let none = || Metric::Unavailable(NO_SAMPLES.into());
            return ConvergenceMetrics {
                ball_radius: none(),
                entry_time_s: none(),
                bound_s: none(),
                alpha: none(),
                peak_truth: none(),
            };
        }
        let no_gains = || "the observer is not an FTSMDO".to_owned();
        let gains = c.spec.gains;
        let bound = match (gains, c.first_truth) {
            (Some(g), Some(d0)) => Metric::of(sm_observers::settling_time_bound(
                &g,
                &cascade_core::Vec3::new(self.h * d0, 0.0, 0.0),
            )),
            (Some(_), None) => Metric::Unavailable(NO_SAMPLES.into()),
            (None, _) => Metric::Unavailable(no_gains()),
        };
        let alpha = gains.map_or_else(|| Metric::Unavailable(no_gains()), |g| Metric::of(g.alpha));
        let Some(rms) = rms_truth.value().filter(|r| *r > 0.0) else {
            let why = rms_truth
                .reason()
                .unwrap_or_else(|| "the true disturbance is zero over the window".into());
            return ConvergenceMetrics {
                ball_radius: Metric::Unavailable(format!("no ball: {why}")),
                entry_time_s: Metric::Unavailable(format!("no ball: {why}")),
                bound_s: bound,
                alpha,
                peak_truth: self.over_run(|| c.peak_truth),
            };
        };
        let (radius, last_exit) = c.ladder.ball(BALL_FRACTION * rms);
        let end = self.n as f64 * self.h;
        let entry_time_s = match (last_exit, completed) {
            (_, false) => {
                Metric::Unavailable(format!("not established: the run stopped at t = {end} s"))
            }
            (Some(k), true) if k + 1 >= self.n => {
                Metric::Unavailable("outside the ball at the end of the run".into())
            }
            (Some(k), true) => Metric::of((k + 1) as f64 * self.h),
            (None, true) => Metric::of(0.0),
        };
        ConvergenceMetrics {
            ball_radius: Metric::of(radius),
            entry_time_s,
            bound_s: bound,
            alpha,
            peak_truth: self.over_run(|| c.peak_truth),
        }
    }

    fn deflection(&self, i: usize) -> DeflectionMetrics {
        let last5 = format!(
            "the last 5 s of the planned run (from t = {} s)",
            self.last5_from
        );
        let (first, last) = (self.deflection_first[i], self.deflection_last[i]);
        let rms = |w: Window, window: &str| {
            Metric::when(
                w.n > 0,
                || w.rms(),
                || match self.n {
                    0 => NO_SAMPLES.into(),
                    _ => format!("no deflection rate in {window}: {}", self.ended()),
                },
            )
        };
        DeflectionMetrics {
            name: ["delta_a", "delta_f", "delta_t"][i].into(),
            rms_rate_first_5s_radps: rms(first, "the first 5 s"),
            rms_rate_last_5s_radps: rms(last, &last5),
            peak_rate_first_5s_radps: self.peak(first, "the first 5 s"),
            peak_rate_last_5s_radps: self.peak(last, &last5),
        }
    }

    fn moment(&self, i: usize) -> MomentMetrics {
        let n = self.n.max(1) as f64;
        let after_1s = (n * self.h - 1.0).max(self.h);
        MomentMetrics {
            peak_nm: self.peak(self.moment_peak[i], "the run"),
            total_variation_nm: self.over_run(|| self.moment_tv[i]),
            variation_rate_after_1s_nmps: Metric::when(
                self.after_1s > 0,
                || self.moment_tv_after[i] / after_1s,
                || match self.n {
                    0 => NO_SAMPLES.into(),
                    _ => format!("no samples from t = 1 s on: {}", self.ended()),
                },
            ),
            peak_first_2s_nm: self.peak(self.moment_early[i], "the first 2 s"),
            peak_after_5s_nm: self.peak(self.moment_late[i], "t ≥ 5 s"),
        }
    }

    fn elastic(&self, i: usize) -> ElasticMetrics {
        let last5 = format!(
            "the last 5 s of the planned run (from t = {} s)",
            self.last5_from
        );
        ElasticMetrics {
            peak: self.peak(self.eta_peak[i], "the run"),
            peak_first_5s: self.peak(self.eta_first[i], "the first 5 s"),
            peak_last_5s: self.peak(self.eta_last[i], &last5),
            peak_rate_per_s: self.peak(self.eta_rate_peak[i], "the run"),
            rate_peak_first_5s: self.peak(self.eta_rate_first[i], "the first 5 s"),
            rate_peak_last_5s: self.peak(self.eta_rate_last[i], &last5),
        }
    }
}
