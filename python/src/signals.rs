//! Long calls that stay interruptible: the work runs on a thread of its own while the caller's
//! thread waits for it without the GIL, runs Python's signal handlers every [`SIGNAL_POLL`],
//! and delivers the work's messages (a campaign's progress) to Python callbacks.
//!
//! A Ctrl-C (or a handler, or a callback, that raises) sets the call's `interrupt` flag, which
//! the work watches to stop at its next whole sample, run or scenario; the exception is handed
//! back with what the work returned. A message is answered before the work goes on, so an
//! exception raised by its callback stops the work right there, not some time later.

use std::convert::Infallible;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Condvar, Mutex, PoisonError};
use std::thread::Thread;
use std::time::Duration;

use cascade_sim::{Flow, Probe, ProbeError, Record};
use pyo3::exceptions::{PyKeyboardInterrupt, PyRuntimeError};
use pyo3::prelude::*;
use rlv_dynamics::{RlvInput, State};

/// How often a waiting call lets Python's signal handlers run (a Ctrl-C is seen within it).
pub(crate) const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// The messages of a work to the caller's thread, one at a time: [`Mailbox::post`] waits until
/// the caller has dealt with it.
pub(crate) struct Mailbox<M> {
    slot: Mutex<Slot<M>>,
    answered: Condvar,
    caller: Thread,
}

/// A message posted and not yet taken, and whether one is being dealt with.
struct Slot<M> {
    message: Option<M>,
    pending: bool,
}

impl<M> Mailbox<M> {
    fn new(caller: Thread) -> Self {
        Self {
            slot: Mutex::new(Slot {
                message: None,
                pending: false,
            }),
            answered: Condvar::new(),
            caller,
        }
    }

    fn lock(&self) -> std::sync::MutexGuard<'_, Slot<M>> {
        self.slot.lock().unwrap_or_else(PoisonError::into_inner)
    }

    /// Hands `message` to the caller's thread and waits until it has been delivered (its
    /// callback returned, and any exception it raised set the interrupt flag).
    pub(crate) fn post(&self, message: M) {
        let mut slot = self.lock();
        slot.message = Some(message);
        slot.pending = true;
        self.caller.unpark();
        while slot.pending {
            slot = self
                .answered
                .wait(slot)
                .unwrap_or_else(PoisonError::into_inner);
        }
    }

    /// The message posted, if one waits.
    fn take(&self) -> Option<M> {
        self.lock().message.take()
    }

    /// Lets the work that posted the message taken go on.
    fn answer(&self) {
        self.lock().pending = false;
        self.answered.notify_all();
    }
}

/// Runs `work` on a thread of its own while the calling thread waits for it without the GIL
/// and, every [`SIGNAL_POLL`], lets Python's signal handlers run; each message `work` posts is
/// given to `deliver` on the calling thread. A handler or `deliver` that raises sets
/// `interrupt` (messages after it are not delivered). Returns what `work` returned and the
/// exception raised, if one was.
pub(crate) fn interruptible_with<T: Send, M: Send>(
    py: Python<'_>,
    interrupt: &AtomicBool,
    deliver: &mut dyn FnMut(M) -> PyResult<()>,
    work: impl FnOnce(&Mailbox<M>) -> T + Send,
) -> PyResult<(T, Option<PyErr>)> {
    let mailbox = Mailbox::new(std::thread::current());
    std::thread::scope(|s| {
        let mailbox = &mailbox;
        let worker = s.spawn(move || {
            let out = work(mailbox);
            mailbox.caller.unpark();
            out
        });
        let mut signal = None;
        while !worker.is_finished() {
            py.detach(|| std::thread::park_timeout(SIGNAL_POLL));
            if let Some(m) = mailbox.take() {
                if signal.is_none() {
                    let delivered = deliver(m).and_then(|()| py.check_signals());
                    stop_on(delivered, interrupt, &mut signal);
                }
                mailbox.answer();
            } else if signal.is_none() && !worker.is_finished() {
                stop_on(py.check_signals(), interrupt, &mut signal);
            }
        }
        let out = worker.join().map_err(|_| panicked())?;
        Ok((out, signal))
    })
}

/// Sets `interrupt` and keeps the exception when `outcome` is one.
fn stop_on(outcome: PyResult<()>, interrupt: &AtomicBool, signal: &mut Option<PyErr>) {
    if let Err(e) = outcome {
        interrupt.store(true, Ordering::Relaxed);
        *signal = Some(e);
    }
}

/// [`interruptible_with`] for a work that posts no messages.
pub(crate) fn interruptible<T: Send>(
    py: Python<'_>,
    interrupt: &AtomicBool,
    work: impl FnOnce() -> T + Send,
) -> PyResult<(T, Option<PyErr>)> {
    interruptible_with(py, interrupt, &mut |m: Infallible| match m {}, |_| work())
}

/// Runs `work`, which cannot be stopped, on a thread of its own while the calling thread waits
/// as [`interruptible`] does; an exception of a signal handler is raised at once, and the
/// thread is left to finish on its own and its result dropped (so `work` must write nothing
/// that a stopped call must not leave behind).
pub(crate) fn abandoned_on_signal<T: Send + 'static>(
    py: Python<'_>,
    work: impl FnOnce() -> T + Send + 'static,
) -> PyResult<T> {
    let caller = std::thread::current();
    let worker = std::thread::Builder::new()
        .name("rlvsim-work".to_owned())
        .spawn(move || {
            let out = work();
            caller.unpark();
            out
        })
        .map_err(|e| PyRuntimeError::new_err(format!("rlvsim: cannot start a thread: {e}")))?;
    while !worker.is_finished() {
        py.detach(|| std::thread::park_timeout(SIGNAL_POLL));
        if !worker.is_finished() {
            py.check_signals()?;
        }
    }
    worker.join().map_err(|_| panicked())
}

/// The error of a work thread that panicked.
fn panicked() -> PyErr {
    PyRuntimeError::new_err(
        "rlvsim: internal error: the work's thread panicked; please report it with the \
         scenario or campaign file",
    )
}

/// The exception a signal handler (or a callback) raised while the work ran, if it is not
/// the `KeyboardInterrupt` of Ctrl-C (which the callers turn into their own interrupted
/// result): a handler's `SystemExit` or `TimeoutError` goes to the caller as the handler meant
/// it. `Ok(true)` for a Ctrl-C.
pub(crate) fn handler_error(py: Python<'_>, signal: Option<PyErr>) -> PyResult<bool> {
    match signal {
        Some(e) if !e.is_instance_of::<PyKeyboardInterrupt>(py) => Err(e),
        Some(_) => Ok(true),
        None => Ok(false),
    }
}

/// Ends a run at the sample where `interrupt` is first seen set ([`Flow::Interrupt`]), after
/// the sample is measured and recorded.
pub(crate) struct Watch<'a>(pub(crate) &'a AtomicBool);

impl Probe<State, RlvInput> for Watch<'_> {
    #[inline]
    fn observe(&mut self, _: &Record<State, RlvInput>) -> Result<Flow, ProbeError> {
        Ok(match self.0.load(Ordering::Relaxed) {
            true => Flow::Interrupt,
            false => Flow::Continue,
        })
    }
}
