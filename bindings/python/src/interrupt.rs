//! Long calls off the GIL: the work runs on a worker thread while the calling thread waits with
//! the GIL released, hands progress to a Python callback and checks for signals. On
//! KeyboardInterrupt it sets the work's cancel flag, waits for the worker to stop (the core
//! checks the flag often) and re-raises.

use pyo3::prelude::*;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::mpsc::{channel, RecvTimeoutError, Sender};
use std::time::Duration;

/// How often the waiting thread looks for a Ctrl-C.
const POLL: Duration = Duration::from_millis(100);

/// What the work tells the caller as it goes: done out of total, and what it is doing.
pub struct Tick {
    pub done: f64,
    pub total: f64,
    pub what: String,
}

/// The work's side: the cancel flag and where to send ticks.
pub struct Work<'a> {
    pub cancel: &'a AtomicBool,
    ticks: Sender<Tick>,
}

impl Work<'_> {
    pub fn tick(&self, done: f64, total: f64, what: &str) {
        // A closed channel means the caller is gone; the work carries on to its end.
        self.ticks
            .send(Tick {
                done,
                total,
                what: what.to_string(),
            })
            .ok();
    }

    pub fn cancelled(&self) -> bool {
        self.cancel.load(Ordering::Relaxed)
    }
}

/// Runs `work` on a worker thread; `progress(done, total, what)` is called on this thread.
pub fn run<T: Send>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Work) -> T + Send,
) -> PyResult<T> {
    let cancel = AtomicBool::new(false);
    let (tx, mut rx) = channel::<Tick>();
    std::thread::scope(|scope| {
        let handle = scope.spawn(|| {
            let w = Work {
                cancel: &cancel,
                ticks: tx,
            };
            work(&w)
        });
        loop {
            // The receiver is not Sync: it goes into the GIL-free wait and comes back out.
            let (back, got) = py.detach(move || {
                let got = rx.recv_timeout(POLL);
                (rx, got)
            });
            rx = back;
            match got {
                Ok(t) => {
                    if let Some(cb) = progress {
                        if let Err(e) = cb.call1((t.done, t.total, t.what)) {
                            return stop(py, &cancel, handle, e);
                        }
                    }
                }
                Err(RecvTimeoutError::Timeout) => {}
                Err(RecvTimeoutError::Disconnected) => break,
            }
            // After every tick too, not only when none came for a poll: a fast campaign ticks
            // more often than that, and its Ctrl-C was then heard only at the end.
            if let Err(e) = py.check_signals() {
                return stop(py, &cancel, handle, e);
            }
        }
        py.detach(|| handle.join()).map_err(|_| {
            pyo3::exceptions::PyRuntimeError::new_err(
                "the HydroWave core panicked: please report it with the call that did it",
            )
        })
    })
}

/// Asks the worker to stop, waits for it (off the GIL) and returns `e`.
fn stop<T: Send>(
    py: Python<'_>,
    cancel: &AtomicBool,
    handle: std::thread::ScopedJoinHandle<'_, T>,
    e: PyErr,
) -> PyResult<T> {
    cancel.store(true, Ordering::Relaxed);
    py.detach(|| handle.join()).ok();
    Err(e)
}
