//! The observer's finite-time convergence (Theorem 1), measured in fixed memory.

/// The ball of [`ConvergenceMetrics`](crate::summary::ConvergenceMetrics) is the smallest ladder radius at or above this fraction of
/// the RMS truth.
pub const BALL_FRACTION: f64 = 0.1;

/// Radii in the ladder of [`ConvergenceMetrics`](crate::summary::ConvergenceMetrics): d̄ down to d̄·2^(−(BALL_RADII−1)/2).
const BALL_RADII: usize = 80;

/// The last exit of ‖d̂ − d‖ from every radius of the ladder d̄·2^(−j/2), j < [`BALL_RADII`],
/// in O(1) per sample: a sample outside radius j is outside every larger j too, so the run
/// records the sample only at the largest radius it exceeds (`exits[j]`), and the last exit
/// from radius j is the latest of `exits[0..=j]`.
#[derive(Debug, Clone)]
pub(crate) struct BallLadder {
    /// d̄·2^(−j/2), j < [`BALL_RADII`], decreasing (computed once: a sample only compares).
    pub(crate) radii: [f64; BALL_RADII],
    pub(crate) exits: [Option<u64>; BALL_RADII],
}

impl BallLadder {
    pub(crate) fn new(top: f64) -> Self {
        Self {
            radii: std::array::from_fn(|j| top * (-(j as f64) / 2.0).exp2()),
            exits: [None; BALL_RADII],
        }
    }

    /// Radius j of the ladder.
    pub(crate) fn radius(&self, j: usize) -> f64 {
        self.radii[j]
    }

    /// Takes the error norm `e` of sample `k`: it leaves every radius below `e`.
    #[inline]
    pub(crate) fn observe(&mut self, k: u64, e: f64) {
        if e <= 0.0 {
            return;
        }
        // The first radius below e (the radii decrease), by bisection; a NaN is outside them all.
        let j = self.radii.partition_point(|&r| r >= e);
        if j < BALL_RADII {
            self.exits[j] = Some(k);
        }
    }

    /// The smallest radius at or above `target`, with the last sample outside it; the ladder's
    /// top when `target` exceeds it, and its smallest radius when `target` is below them all.
    pub(crate) fn ball(&self, target: f64) -> (f64, Option<u64>) {
        let j = (0..BALL_RADII)
            .take_while(|&j| self.radius(j) >= target)
            .last()
            .unwrap_or(0);
        (
            self.radius(j),
            self.exits[..=j].iter().flatten().max().copied(),
        )
    }
}

/// What the convergence metric of one observer loop needs from the scenario: the bound d̄ on
/// ‖d‖ (the ladder's top) and the FTSMDO gains (none for another observer).
#[derive(Debug, Clone, Copy)]
pub struct ObserverLoop {
    /// d̄, in the loop's units.
    pub bound: f64,
    /// The loop's gains, if the observer is an FTSMDO.
    pub gains: Option<sm_observers::FtsmdoGains>,
}

/// The streaming state of one loop's convergence metric.
#[derive(Debug, Clone)]
pub(crate) struct Convergence {
    pub(crate) spec: ObserverLoop,
    pub(crate) ladder: BallLadder,
    pub(crate) first_truth: Option<f64>,
    pub(crate) peak_truth: f64,
}

impl Convergence {
    pub(crate) fn new(spec: ObserverLoop) -> Self {
        Self {
            spec,
            ladder: BallLadder::new(spec.bound),
            first_truth: None,
            peak_truth: 0.0,
        }
    }

    #[inline]
    pub(crate) fn observe(&mut self, k: u64, error: f64, truth: f64) {
        self.ladder.observe(k, error);
        self.first_truth.get_or_insert(truth);
        self.peak_truth = self.peak_truth.max(truth);
    }
}
