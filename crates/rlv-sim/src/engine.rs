//! The closed-loop engine: a fixed-step RK4 plant with sampled observer, controller and
//! actuation held by zero-order hold.
//!
//! Generic over [`Plant`], [`Observer`], [`Controller`] and a per-step [`Monitor`] (static
//! dispatch: the step inlines). Decimated logging goes through `&mut dyn Recorder`, called once
//! every `log_every` samples, off the per-step path.

use cascade_core::integrate::{rk4_step, rk4_step_from};
use cascade_core::{
    CascadeSample, ControlOutput, Controller, DisturbanceEstimate, Observer, Plant, Reference,
};

/// Timing of a run.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Timing {
    /// Sample period of the observer, filter, controller and allocation, s.
    pub sample_time: f64,
    /// RK4 steps of the plant per sample.
    pub substeps: u32,
    /// Duration, s.
    pub duration: f64,
    /// Record every n-th sample (1: every sample).
    pub log_every: u32,
}

impl Timing {
    /// Number of samples in the run.
    pub fn samples(&self) -> u64 {
        (self.duration / self.sample_time).round() as u64
    }
}

/// The commands Ω_d(t), Ω̇_d(t).
pub trait Commands {
    /// The reference at time t.
    fn reference(&self, t: f64) -> Reference;
}

/// Everything known at one sample, after the control and actuation have been computed.
#[derive(Debug, Clone, Copy)]
pub struct StepRecord<'a, P: Plant> {
    /// Sample index.
    pub k: u64,
    /// Plant state at the sample.
    pub x: &'a P::State,
    /// What the blocks saw.
    pub sample: &'a CascadeSample,
    /// The reference.
    pub reference: &'a Reference,
    /// The estimates used.
    pub estimate: &'a DisturbanceEstimate,
    /// The controller's output.
    pub control: &'a ControlOutput,
    /// What the plant holds over the sample.
    pub input: &'a P::Input,
    /// The lumped disturbances the plant actually experienced at the sample:
    /// Ω̇ − (G_Ω w + F_Ω) and ẇ − (G_w w + F_w u) (paper notes, item 7).
    pub true_disturbance: DisturbanceEstimate,
}

/// Called at every sample, with static dispatch (metrics at the full rate).
pub trait Monitor<P: Plant> {
    /// Observes one sample.
    fn observe(&mut self, rec: &StepRecord<'_, P>);
}

/// A monitor that does nothing.
impl<P: Plant> Monitor<P> for () {
    #[inline]
    fn observe(&mut self, _rec: &StepRecord<'_, P>) {}
}

/// A decimated log sink. `record` returns `Ok(true)` to continue, `Ok(false)` to stop the run
/// early (not an error), and `Err` when the sink failed (the run stops and reports it).
pub trait Recorder<P: Plant> {
    /// Receives one decimated sample.
    fn record(&mut self, rec: &StepRecord<'_, P>) -> Result<bool, String>;
}

/// A recorder that keeps nothing.
pub struct NoRecorder;

impl<P: Plant> Recorder<P> for NoRecorder {
    fn record(&mut self, _rec: &StepRecord<'_, P>) -> Result<bool, String> {
        Ok(true)
    }
}

/// Where in the sample a run stopped.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Stage {
    /// Sampling the plant (state outside the model's domain).
    Sample,
    /// Computing the control law.
    Control,
    /// Allocating the input.
    Actuation,
    /// Integrating the plant.
    Integration,
    /// Writing the log.
    Recording,
}

/// Why a run stopped before its end.
#[derive(Debug, thiserror::Error)]
#[error("run stopped at t = {t:.4} s (sample {k}, during {stage:?}): {message}")]
pub struct Stop {
    /// Time of the last sample started, s.
    pub t: f64,
    /// Its index.
    pub k: u64,
    /// Where.
    pub stage: Stage,
    /// Why.
    pub message: String,
}

/// What a run produced.
#[derive(Debug)]
pub struct Outcome<S> {
    /// Samples completed.
    pub samples: u64,
    /// The final plant state (at the end, or at the last valid sample).
    pub final_state: S,
    /// Why the run stopped early, if it did. Everything logged up to then is kept.
    pub stop: Option<Stop>,
}

/// The closed loop.
pub struct ClosedLoop<'a, P, O, C, R> {
    /// Plant.
    pub plant: &'a P,
    /// Observer.
    pub observer: &'a O,
    /// Controller.
    pub controller: &'a C,
    /// Commands.
    pub commands: &'a R,
    /// Timing.
    pub timing: Timing,
}

impl<P, O, C, R> ClosedLoop<'_, P, O, C, R>
where
    P: Plant,
    O: Observer,
    C: Controller,
    R: Commands,
{
    /// Runs from `x0`, calling `monitor` at every sample and `recorder` every `log_every`.
    pub fn run(
        &self,
        x0: P::State,
        monitor: &mut impl Monitor<P>,
        recorder: &mut dyn Recorder<P>,
    ) -> Outcome<P::State> {
        let (h, n) = (self.timing.sample_time, self.timing.samples());
        let hs = h / self.timing.substeps.max(1) as f64;
        let log_every = self.timing.log_every.max(1) as u64;
        let mut x = x0;
        let stop = |k: u64, stage: Stage, message: String| Stop {
            t: k as f64 * h,
            k,
            stage,
            message,
        };
        let first = match self.plant.sample(0.0, &x) {
            Ok(y) => y,
            Err(e) => return self.stopped(x, 0, stop(0, Stage::Sample, e.to_string())),
        };
        let mut obs = self.observer.init(&first);
        let d0 = self.observer.correct(&mut obs.clone(), &first, h);
        let mut ctl = match self
            .controller
            .init(&first, &self.commands.reference(0.0), &d0)
        {
            Ok(s) => s,
            Err(e) => return self.stopped(x, 0, stop(0, Stage::Control, e.to_string())),
        };
        let mut input: Option<P::Input> = None;
        for k in 0..n {
            let t = k as f64 * h;
            // The state-only quantities shared by the sample, the actuation and the first stage.
            // Borrowed in place, not moved out of the `Result`s: no copy of either.
            let at = self.plant.point(t, &x);
            let at = match &at {
                Ok(p) => p,
                Err(e) => return self.stopped(x, k, stop(k, Stage::Sample, e.to_string())),
            };
            let y = self.plant.sample_at(t, &x, at);
            let y = match &y {
                Ok(y) => y,
                Err(e) => return self.stopped(x, k, stop(k, Stage::Sample, e.to_string())),
            };
            let reference = self.commands.reference(t);
            let estimate = self.observer.correct(&mut obs, y, h);
            let control = self.controller.step(&mut ctl, y, &reference, &estimate, h);
            let control = match &control {
                Ok(c) => c,
                Err(e) => return self.stopped(x, k, stop(k, Stage::Control, e.to_string())),
            };
            self.observer.predict(&mut obs, y, &control.u, h);
            let held = match self.plant.actuate_at(t, &x, at, &control.u, input.as_ref()) {
                Ok(i) => &*input.insert(i),
                Err(e) => return self.stopped(x, k, stop(k, Stage::Actuation, e.to_string())),
            };
            let mut f = |tt: f64, xx: &P::State| self.plant.derivative(tt, xx, held);
            let first_stage = self.plant.derivative_at(t, &x, at, held);
            let first_stage = match &first_stage {
                Ok(k1) => k1,
                Err(e) => return self.stopped(x, k, stop(k, Stage::Integration, e.to_string())),
            };
            let mut next = match rk4_step_from(&mut f, t, &x, *first_stage, hs) {
                Ok((xn, _)) => xn,
                Err(e) => return self.stopped(x, k, stop(k, Stage::Integration, e.to_string())),
            };
            for j in 1..self.timing.substeps.max(1) {
                match rk4_step(&mut f, t + j as f64 * hs, &next, hs) {
                    Ok((xn, _)) => next = xn,
                    Err(e) => {
                        return self.stopped(x, k, stop(k, Stage::Integration, e.to_string()))
                    }
                }
            }
            let (omega_dot, w_dot) = self.plant.cascade_part(first_stage);
            let true_disturbance = DisturbanceEstimate {
                d_omega: omega_dot - y.terms.attitude_drift(&y.w),
                d_w: w_dot - y.terms.rate_drift(&y.w, &control.u),
            };
            let rec = StepRecord {
                k,
                x: &x,
                sample: y,
                reference: &reference,
                estimate: &estimate,
                control,
                input: held,
                true_disturbance,
            };
            monitor.observe(&rec);
            if k % log_every == 0 {
                match recorder.record(&rec) {
                    Ok(true) => {}
                    Ok(false) => {
                        return Outcome {
                            samples: k + 1,
                            final_state: next,
                            stop: None,
                        }
                    }
                    Err(e) => return self.stopped(x, k, stop(k, Stage::Recording, e)),
                }
            }
            x = next;
        }
        Outcome {
            samples: n,
            final_state: x,
            stop: None,
        }
    }

    fn stopped(&self, x: P::State, k: u64, s: Stop) -> Outcome<P::State> {
        Outcome {
            samples: k,
            final_state: x,
            stop: Some(s),
        }
    }
}
