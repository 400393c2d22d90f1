//! SIGINT and SIGTERM, caught so that a run or a campaign ends between samples or runs with its
//! files written, and the progress of a run on a terminal.

use std::io;
use std::sync::atomic::{AtomicUsize, Ordering};
use std::sync::Arc;

use rlv_campaign::Halt;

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

/// SIGINT and SIGTERM, caught: the run ends at the next sample with its files written. A
/// campaign asks how many came ([`Interrupts::halt`]): after one it stops its runs and writes
/// what is done; after a second it also skips the kept trajectories not yet written.
#[derive(Clone, Default)]
pub(crate) struct Interrupts {
    /// The last signal's number (0: none).
    last: Arc<AtomicUsize>,
    /// How many came (where they can be counted: on Unix).
    count: Arc<AtomicUsize>,
}

impl Interrupts {
    /// Catches SIGINT and SIGTERM from now on: a thread of its own receives them (the signal
    /// handler only wakes it), so that each is counted.
    #[cfg(unix)]
    pub(crate) fn register() -> io::Result<Self> {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let flag = Self::default();
        let mut signals = signal_hook::iterator::Signals::new([SIGINT, SIGTERM])?;
        let (last, count) = (Arc::clone(&flag.last), Arc::clone(&flag.count));
        std::thread::Builder::new()
            .name("signals".into())
            .spawn(move || {
                for signal in signals.forever() {
                    last.store(signal as usize, Ordering::SeqCst);
                    count.fetch_add(1, Ordering::SeqCst);
                }
            })?;
        Ok(flag)
    }

    /// Catches SIGINT and SIGTERM from now on (without signal-hook's iterator, off Unix: the
    /// last is kept, and any counts as the first).
    #[cfg(not(unix))]
    pub(crate) fn register() -> io::Result<Self> {
        use signal_hook::consts::{SIGINT, SIGTERM};
        let flag = Self::default();
        for signal in [SIGINT, SIGTERM] {
            signal_hook::flag::register_usize(signal, Arc::clone(&flag.last), signal as usize)?;
        }
        Ok(flag)
    }

    /// Counts a signal as a caught one would be (for tests).
    #[cfg(test)]
    pub(crate) fn set(&self, signal: usize) {
        self.last.store(signal, Ordering::SeqCst);
        self.count.fetch_add(1, Ordering::SeqCst);
    }

    /// The signal caught last, if any.
    pub(crate) fn caught(&self) -> Option<usize> {
        Some(self.last.load(Ordering::SeqCst)).filter(|&s| s != 0)
    }

    /// What a campaign does now: go on, stop (one signal), stop at once (two or more).
    pub(crate) fn halt(&self) -> Halt {
        match self.count.load(Ordering::SeqCst) {
            0 if self.caught().is_none() => Halt::No,
            0 | 1 => Halt::Soon,
            _ => Halt::Now,
        }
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
