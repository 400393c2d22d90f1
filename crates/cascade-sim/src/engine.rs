//! The closed loop as a lock-step simulation: a fixed-step RK4 plant with a sampled observer,
//! controller and actuation held by zero-order hold.

use cascade_core::integrate::{rk4_step, rk4_step_from};
use cascade_core::{
    BlockError, ControlOutput, Controller, DisturbanceEstimate, ExactSensing, Observer, Plant,
    Reference, Sensing, SharedPoint, Vec3,
};
use cascade_devices::delay::DelayLine;
use cascade_devices::sensor::MAX_DELAY_SAMPLES;

use crate::probe::{Flow, Probe, Record};
use crate::stop::{Outcome, Stage, Status, Stop, StopReason};
use crate::timing::{Devices, Timing, TimingError};

/// The commands Ω_d(t), Ω̇_d(t).
pub trait Commands {
    /// The reference at time t, s.
    fn reference(&self, t: f64) -> Reference;
}

impl<R: Commands + ?Sized> Commands for &R {
    #[inline]
    fn reference(&self, t: f64) -> Reference {
        (**self).reference(t)
    }
}

/// The record of a sample of plant `P`.
pub type Sampled<P> = Record<<P as Plant>::State, <P as Plant>::Input>;

/// The four parts of a closed loop: the plant, the observer, the controller and the commands.
/// Each may be owned or borrowed (`&P` is a plant, `&O` an observer, …).
#[derive(Debug, Clone, Copy)]
pub struct ClosedLoop<P, O, C, R> {
    /// The plant.
    pub plant: P,
    /// The disturbance observer.
    pub observer: O,
    /// The controller.
    pub controller: C,
    /// The commands Ω_d(t).
    pub commands: R,
}

/// A closed-loop simulation, advanced one sample at a time.
///
/// At sample k (t_k = k h) a step: evaluates the plant's shared point and its
/// [`CascadeSample`](cascade_core::CascadeSample) at the true state; takes the state the flight
/// computer knows from the sensing stage `S` ([`Sensing`]; by default [`ExactSensing`], the true
/// state) and the sample at it; lets the observer correct; runs the controller (or takes the
/// caller's input); actuates the input (or the controller's direct command) at the known
/// state; lets the observer predict with the input applied;
/// integrates the true plant over h with `substeps` RK4 steps, the input held; and shows the
/// [`Record`] to the probe. The plant may be owned or borrowed (`&P` is a plant too), and so may
/// the blocks and the sensing.
pub struct Simulation<
    P: SharedPoint,
    O: Observer,
    C: Controller,
    R: Commands,
    S: Sensing<P> = ExactSensing,
> {
    plant: P,
    observer: O,
    controller: C,
    commands: R,
    timing: Timing,
    hs: f64,
    n: u64,
    k: u64,
    x: P::State,
    obs: O::State,
    ctl: C::State,
    actuator: P::Actuator,
    devices: Devices,
    sensing: S,
    memory: Option<S::Memory>,
    pending: DelayLine<(Vec3, Option<Vec3>)>,
    last: Option<Sampled<P>>,
    stop: Option<Stop<P::Error>>,
}

impl<P, O, C, R> Simulation<P, O, C, R>
where
    P: SharedPoint,
    O: Observer,
    C: Controller,
    R: Commands,
{
    /// The builder of a simulation at t = 0 from `x0`: add sensors with
    /// [`SimulationBuilder::sensing`] and a computation delay with
    /// [`SimulationBuilder::devices`], then [`build`](SimulationBuilder::build) it to step it, or
    /// [`run`](SimulationBuilder::run) it whole.
    pub fn builder(
        parts: ClosedLoop<P, O, C, R>,
        timing: Timing,
        x0: P::State,
    ) -> SimulationBuilder<P, O, C, R> {
        SimulationBuilder {
            parts,
            timing,
            x0,
            devices: Devices::default(),
            sensing: ExactSensing,
        }
    }
}

impl<P, O, C, R, S> Simulation<P, O, C, R, S>
where
    P: SharedPoint,
    O: Observer,
    C: Controller,
    R: Commands,
    S: Sensing<P>,
{
    /// The simulation the builder describes (see [`SimulationBuilder::build`]).
    fn start(b: SimulationBuilder<P, O, C, R, S>) -> Result<Self, Stop<P::Error>> {
        let SimulationBuilder {
            parts,
            timing,
            x0,
            devices,
            sensing,
        } = b;
        let ClosedLoop {
            plant,
            observer,
            controller,
            commands,
        } = parts;
        let h = timing.sample_time;
        let at0 = |stage, reason| Stop {
            t: 0.0,
            k: 0,
            stage,
            reason,
        };
        timing
            .check()
            .map_err(|e| at0(Stage::Sample, StopReason::Timing(e)))?;
        if devices.computation_delay > MAX_DELAY_SAMPLES {
            return Err(at0(
                Stage::Sample,
                StopReason::Timing(TimingError::ComputationDelay(devices.computation_delay)),
            ));
        }
        let truth = plant
            .sample(0.0, &x0)
            .map_err(|e| at0(Stage::Sample, StopReason::Plant(e)))?;
        // The blocks start from the first measurement, taken with a copy of the sensors'
        // memory: the run's own first sample reads the sensors again from their start.
        let memory = (!sensing.is_exact()).then(|| sensing.start(h));
        let first = match &memory {
            None => truth,
            Some(m) => plant
                .sample(0.0, &sensing.measure(&plant, &mut m.clone(), 0.0, &x0))
                .map_err(|e| at0(Stage::Measurement, StopReason::Plant(e)))?,
        };
        let obs = observer.init(&first);
        let d0 = observer.correct(&mut obs.clone(), &first, h);
        let ctl = controller
            .init(&first, &commands.reference(0.0), &d0)
            .map_err(|e| at0(Stage::Control, StopReason::Control(e)))?;
        Ok(Self {
            hs: h / timing.substeps.max(1) as f64,
            n: timing.samples(),
            plant,
            observer,
            controller,
            commands,
            timing,
            k: 0,
            x: x0,
            obs,
            ctl,
            actuator: P::Actuator::default(),
            devices,
            sensing,
            memory,
            pending: DelayLine::new(devices.computation_delay as usize),
            last: None,
            stop: None,
        })
    }

    /// Steps until the run's end or an early stop.
    pub fn run_to_end(&mut self, probe: &mut impl Probe<P::State, P::Input>) -> Status {
        self.run_to_sample(self.n, probe)
    }

    /// Steps until the time reaches `t` (the first sample k with k h ≥ t, within half a
    /// sample), the run's end, or an early stop.
    pub fn run_until(&mut self, t: f64, probe: &mut impl Probe<P::State, P::Input>) -> Status {
        let k = (t / self.timing.sample_time).round();
        let k = if k.is_nan() || k < 0.0 { 0 } else { k as u64 };
        self.run_to_sample(k.min(self.n), probe)
    }

    fn run_to_sample(&mut self, k: u64, probe: &mut impl Probe<P::State, P::Input>) -> Status {
        let mut status = self.status();
        while self.k < k && status == Status::Running {
            status = self.step_observed(probe);
        }
        status
    }

    /// One sample with the built-in controller and no probe.
    pub fn step(&mut self) -> Status {
        self.step_observed(&mut ())
    }

    /// One sample with the built-in controller, shown to `probe`.
    #[inline]
    pub fn step_observed(&mut self, probe: &mut impl Probe<P::State, P::Input>) -> Status {
        self.advance(probe, None)
    }

    /// One sample with the input `u` supplied by the caller instead of the controller (for
    /// software in the loop, or a controller of one's own). `u` goes through the computation
    /// delay like a controller's output ([`Devices`]); the observer still corrects, and predicts
    /// with the input applied (`u` itself without a delay); the controller's state does not
    /// advance.
    pub fn step_with_input(
        &mut self,
        u: &Vec3,
        probe: &mut impl Probe<P::State, P::Input>,
    ) -> Status {
        self.advance(probe, Some(u))
    }

    #[inline]
    fn advance(
        &mut self,
        probe: &mut impl Probe<P::State, P::Input>,
        external: Option<&Vec3>,
    ) -> Status {
        let status = self.status();
        if status != Status::Running {
            return status;
        }
        if self.k == 0 {
            probe.start(&self.timing);
        }
        let status = match self.sample_once(probe, external) {
            Ok(()) => self.status(),
            Err(stop) => {
                self.stop = Some(stop);
                Status::Stopped
            }
        };
        if status != Status::Running {
            probe.finish(self.k, self.stop.as_ref());
        }
        status
    }

    /// Where the simulation is: running, finished, or stopped early.
    pub fn status(&self) -> Status {
        if self.stop.is_some() {
            Status::Stopped
        } else if self.k >= self.n {
            Status::Finished
        } else {
            Status::Running
        }
    }

    /// The sample that the next step computes (the number of samples done).
    pub fn sample_index(&self) -> u64 {
        self.k
    }

    /// The time of the current state, s: k h.
    pub fn time(&self) -> f64 {
        self.k as f64 * self.timing.sample_time
    }

    /// The plant state at [`Simulation::time`]. After a stop in the plant, the controller or a
    /// failing probe, the state of the sample where it stopped; after a probe ended the run
    /// ([`StopReason::Requested`], [`StopReason::Interrupted`]), the state after that sample.
    pub fn state(&self) -> &P::State {
        &self.x
    }

    /// The record of the last sample computed, if any (when a probe failed on a sample, that
    /// sample's record: everything but its integration was computed).
    pub fn last(&self) -> Option<&Sampled<P>> {
        self.last.as_ref()
    }

    /// Why the run stopped early, if it did.
    pub fn stop(&self) -> Option<&Stop<P::Error>> {
        self.stop.as_ref()
    }

    /// The timing.
    pub fn timing(&self) -> &Timing {
        &self.timing
    }

    /// The plant.
    pub fn plant(&self) -> &P {
        &self.plant
    }

    /// The commands Ω_d(t) (for a caller that gives the input itself and needs the
    /// reference at [`Simulation::time`]).
    pub fn commands(&self) -> &R {
        &self.commands
    }

    /// The computation delay between the blocks and the plant.
    pub fn devices(&self) -> &Devices {
        &self.devices
    }

    /// The sensing stage between the plant and the blocks.
    pub fn sensing(&self) -> &S {
        &self.sensing
    }

    /// The samples done, the state and the stop, consuming the simulation.
    pub fn into_outcome(self) -> Outcome<P::State, P::Error> {
        Outcome {
            samples: self.k,
            final_state: self.x,
            stop: self.stop,
        }
    }

    /// One sample from (t_k, x_k) to x_{k+1}; on success k advances.
    #[inline]
    fn sample_once(
        &mut self,
        probe: &mut impl Probe<P::State, P::Input>,
        external: Option<&Vec3>,
    ) -> Result<(), Stop<P::Error>> {
        let (k, h, hs) = (self.k, self.timing.sample_time, self.hs);
        let t = k as f64 * h;
        let stop = |stage, reason| Stop {
            t,
            k,
            stage,
            reason,
        };
        let (plant, x) = (&self.plant, &self.x);
        // The state-only quantities shared by the sample, the actuation and the first stage,
        // and the sample itself, borrowed in place rather than moved out of their `Result`s.
        let at = plant.point(t, x);
        let at = match at {
            Ok(ref p) => p,
            Err(e) => return Err(stop(Stage::Sample, StopReason::Plant(e))),
        };
        let y = plant.sample_at(t, x, at);
        let y = match y {
            Ok(ref y) => y,
            Err(e) => return Err(stop(Stage::Sample, StopReason::Plant(e))),
        };
        // What the flight computer knows: the measured state, the point and the sample there
        // (the true ones themselves when the sensing is exact).
        let (known, known_point, known_sample);
        let (xm, atm, seen) = match &mut self.memory {
            None => (x, at, y),
            Some(m) => {
                known = self.sensing.measure(plant, m, t, x);
                known_point = match plant.point(t, &known) {
                    Ok(p) => p,
                    Err(e) => return Err(stop(Stage::Measurement, StopReason::Plant(e))),
                };
                known_sample = match plant.sample_at(t, &known, &known_point) {
                    Ok(s) => s,
                    Err(e) => return Err(stop(Stage::Measurement, StopReason::Plant(e))),
                };
                (&known, &known_point, &known_sample)
            }
        };
        let reference = self.commands.reference(t);
        let estimate = self.observer.correct(&mut self.obs, seen, h);
        let control = match external {
            None => self
                .controller
                .step(&mut self.ctl, seen, &reference, &estimate, h),
            Some(u) => Ok(ControlOutput {
                u: *u,
                rate_command: Vec3::zeros(),
                rate_reference: Vec3::zeros(),
                rate_reference_dot: Vec3::zeros(),
                direct: None,
            }),
        };
        let control = match control {
            Ok(ref c) => c,
            Err(e) => return Err(stop(Stage::Control, StopReason::Control(e))),
        };
        let refused = || {
            let hint =
                "return the input u instead (for the RLV, deflections need surface actuation)";
            stop(
                Stage::Actuation,
                StopReason::Control(BlockError::DirectInput { t, hint }),
            )
        };
        // A direct command's u is what it amounts to here (the record's command): the plant
        // says, on a copy of the actuation's memory.
        let control = match control.direct {
            None => *control,
            Some(d) => {
                let mut scratch = self.actuator.clone();
                match plant.actuate_direct_at(t, xm, atm, &d, &mut scratch) {
                    Some(Ok((_, u))) => ControlOutput { u, ..*control },
                    Some(Err(e)) => return Err(stop(Stage::Actuation, StopReason::Plant(e))),
                    None => return Err(refused()),
                }
            }
        };
        // The command the plant holds now: this sample's, or one of the computation delay ago.
        let (u, direct) = self.pending.push((control.u, control.direct));
        let (held, applied) = match direct {
            None => (plant.actuate_at(t, xm, atm, &u, &mut self.actuator), u),
            Some(d) => match plant.actuate_direct_at(t, xm, atm, &d, &mut self.actuator) {
                Some(Ok((input, applied))) => (Ok(input), applied),
                Some(Err(e)) => (Err(e), u),
                None => return Err(refused()),
            },
        };
        let held = match held {
            Ok(ref i) => i,
            Err(e) => return Err(stop(Stage::Actuation, StopReason::Plant(e))),
        };
        self.observer.predict(&mut self.obs, seen, &applied, h);
        // Each integration step holds what the plant's actuators give for it.
        let first_input = plant.step_input(held, &mut self.actuator, hs);
        let first_stage = plant.derivative_at(t, x, at, &first_input);
        let first_stage = match first_stage {
            Ok(ref k1) => k1,
            Err(e) => return Err(stop(Stage::Integration, StopReason::Plant(e))),
        };
        let mut f = |tt: f64, xx: &P::State| plant.derivative(tt, xx, &first_input);
        let mut next = match rk4_step_from(&mut f, t, x, *first_stage, hs) {
            Ok((xn, _)) => xn,
            Err(e) => return Err(stop(Stage::Integration, StopReason::Plant(e))),
        };
        for j in 1..self.timing.substeps.max(1) {
            let input = plant.step_input(held, &mut self.actuator, hs);
            let mut f = |tt: f64, xx: &P::State| plant.derivative(tt, xx, &input);
            match rk4_step(&mut f, t + j as f64 * hs, &next, hs) {
                Ok((xn, _)) => next = xn,
                Err(e) => return Err(stop(Stage::Integration, StopReason::Plant(e))),
            }
        }
        let (omega_dot, w_dot) = plant.cascade_part(first_stage);
        let rec = self.last.insert(Record {
            k,
            t,
            x: *x,
            sample: *y,
            measured: *xm,
            seen: *seen,
            reference,
            estimate,
            control,
            applied,
            input: first_input,
            true_disturbance: DisturbanceEstimate {
                d_omega: omega_dot - y.terms.attitude_drift(&y.w),
                d_w: w_dot - y.terms.rate_drift(&y.w, &applied),
            },
        });
        let flow = probe
            .observe(rec)
            .map_err(|e| stop(Stage::Recording, StopReason::Probe(e)))?;
        // The sample is complete: the state moves on even when a probe ends the run here.
        self.x = next;
        self.k = k + 1;
        match flow {
            Flow::Continue => Ok(()),
            Flow::Stop => Err(stop(Stage::Recording, StopReason::Requested)),
            Flow::Interrupt => Err(stop(Stage::Recording, StopReason::Interrupted)),
        }
    }
}

/// What [`SimulationBuilder::build`] gives: the simulation, or the stop at its first sample.
pub type BuildResult<P, O, C, R, S> = Result<Simulation<P, O, C, R, S>, Stop<<P as Plant>::Error>>;

/// A [`Simulation`] to be: its parts, timing and initial state ([`Simulation::builder`]), the
/// sensing stage (exact unless [`sensing`](Self::sensing) sets one) and the computation delay
/// (none unless [`devices`](Self::devices) sets one).
pub struct SimulationBuilder<P: SharedPoint, O, C, R, S = ExactSensing> {
    parts: ClosedLoop<P, O, C, R>,
    timing: Timing,
    x0: P::State,
    devices: Devices,
    sensing: S,
}

impl<P, O, C, R, S> SimulationBuilder<P, O, C, R, S>
where
    P: SharedPoint,
    O: Observer,
    C: Controller,
    R: Commands,
    S: Sensing<P>,
{
    /// A computation delay between the blocks and the plant ([`Devices`]).
    pub fn devices(mut self, devices: Devices) -> Self {
        self.devices = devices;
        self
    }

    /// The sensing stage between the plant and the blocks ([`Sensing`]): the observer, the
    /// controller and the actuation see the state it measures, from the first sample on.
    pub fn sensing<T: Sensing<P>>(self, sensing: T) -> SimulationBuilder<P, O, C, R, T> {
        SimulationBuilder {
            parts: self.parts,
            timing: self.timing,
            x0: self.x0,
            devices: self.devices,
            sensing,
        }
    }

    /// The simulation at t = 0, its observer and controller initialized at the first sample,
    /// ready to step. Fails (at sample 0) when the timing describes no run, the plant cannot be
    /// sampled at `x0` or the controller cannot start there.
    pub fn build(self) -> BuildResult<P, O, C, R, S> {
        Simulation::start(self)
    }

    /// Runs the whole simulation, showing every sample to `probe`: the simulation of
    /// [`build`](Self::build) stepped to its end or to an early stop. The probe is started at
    /// the first sample and finished when the run ends (also when it cannot start).
    pub fn run(self, probe: &mut impl Probe<P::State, P::Input>) -> Outcome<P::State, P::Error> {
        let x0 = self.x0;
        match self.build() {
            Ok(mut sim) => {
                sim.run_to_end(probe);
                sim.into_outcome()
            }
            Err(stop) => {
                probe.finish(0, Some(&stop));
                Outcome {
                    samples: 0,
                    final_state: x0,
                    stop: Some(stop),
                }
            }
        }
    }
}
