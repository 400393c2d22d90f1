//! SIGINT and SIGTERM, caught so that a run or a campaign ends between samples or runs with its
//! files written, and the progress of a run on a terminal.

use std::io;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use cascade_sim::{Flow, Probe, ProbeError, Record};
use rlv_dynamics::{RlvInput, State};

use crate::console::write_flush;

/// Prints the progress of a run on a terminal; a failure to print does not stop the run.
pub(crate) struct Progress {
    pub(crate) show: bool,
    pub(crate) duration: f64,
    pub(crate) next_report: f64,
}

impl Probe<State, RlvInput> for Progress {
    fn observe(&mut self, r: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        if self.show && r.t >= self.next_report {
            let _ = write_flush(
                &mut io::stderr().lock(),
                format_args!(
                    "\r  t = {:6.2} s / {:.2} s ({:3.0} %)",
                    r.t,
                    self.duration,
                    100.0 * r.t / self.duration
                ),
            );
            self.next_report = r.t + self.duration / 50.0;
        }
        Ok(Flow::Continue)
    }
}

/// SIGINT and SIGTERM, caught: the run ends at the next sample with its files written.
#[derive(Clone, Default)]
pub(crate) struct Interrupts(Arc<AtomicUsize>);

impl Interrupts {
    /// Catches SIGINT and SIGTERM from now on (the flag holds the last signal's number).
    pub(crate) fn register() -> io::Result<Self> {
        let flag = Self::default();
        for signal in [signal_hook::consts::SIGINT, signal_hook::consts::SIGTERM] {
            signal_hook::flag::register_usize(signal, Arc::clone(&flag.0), signal as usize)?;
        }
        Ok(flag)
    }

    /// Sets the flag as a caught `signal` would (for tests).
    #[cfg(test)]
    pub(crate) fn set(&self, signal: usize) {
        self.0.store(signal, Ordering::Relaxed);
    }

    /// The signal caught, if any.
    pub(crate) fn caught(&self) -> Option<usize> {
        Some(self.0.load(Ordering::Relaxed)).filter(|&s| s != 0)
    }
}

impl Probe<State, RlvInput> for Interrupts {
    #[inline]
    fn observe(&mut self, _: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        Ok(match self.caught() {
            Some(_) => Flow::Interrupt,
            None => Flow::Continue,
        })
    }
}

/// The signal's name and the exit code for it (128 + its number).
pub(crate) fn signal_name(signal: usize) -> (&'static str, u8) {
    let name = match signal as i32 {
        signal_hook::consts::SIGINT => "SIGINT",
        signal_hook::consts::SIGTERM => "SIGTERM",
        _ => "a signal",
    };
    (name, (128 + signal).min(255) as u8)
}
