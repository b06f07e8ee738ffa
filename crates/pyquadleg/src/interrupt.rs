//! Long calls into leg-sim that Ctrl-C can stop: the work runs on a worker thread with a
//! cancel flag, and the calling thread polls Python's signal handlers every 20 ms.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::Duration;

use pyo3::prelude::*;

/// How often the calling thread runs Python's signal handlers while the work runs.
const POLL: Duration = Duration::from_millis(20);

/// Runs `work(cancel)` on a worker thread, without the GIL. If a signal handler raises
/// (Ctrl-C is `KeyboardInterrupt`), sets `cancel`, waits for `work` to notice and return,
/// and gives that exception. A panic in `work` is a `RuntimeError`.
pub fn run_interruptibly<R: Send>(
    py: Python<'_>,
    work: impl FnOnce(&AtomicBool) -> R + Send,
) -> PyResult<R> {
    run_interruptibly_reporting(py, || Ok(()), work)
}

/// [`run_interruptibly`] for work that gives `None` once cancelled (leg-sim's `…_until`
/// functions): its result, or the exception that cancelled it.
pub fn run_cancellable<R: Send>(
    py: Python<'_>,
    what: &str,
    work: impl FnOnce(&AtomicBool) -> Option<R> + Send,
) -> PyResult<R> {
    // Only a raised exception sets the flag, and it is given first: `None` is not reached.
    run_interruptibly(py, work)?
        .ok_or_else(|| pyo3::exceptions::PyKeyboardInterrupt::new_err(format!("{what} cancelled")))
}

/// [`run_interruptibly`], calling `report` (with the GIL) at every poll: a progress
/// callback. An exception it raises stops the work as Ctrl-C does, and is given.
pub fn run_interruptibly_reporting<R: Send>(
    py: Python<'_>,
    mut report: impl FnMut() -> PyResult<()>,
    work: impl FnOnce(&AtomicBool) -> R + Send,
) -> PyResult<R> {
    let cancel = AtomicBool::new(false);
    std::thread::scope(|scope| {
        let worker = scope.spawn(|| work(&cancel));
        let mut raised = None;
        while !worker.is_finished() {
            py.detach(|| std::thread::sleep(POLL));
            if raised.is_none()
                && let Err(e) = py.check_signals().and_then(|()| report())
            {
                cancel.store(true, Ordering::Relaxed);
                raised = Some(e);
            }
        }
        let result = worker
            .join()
            .map_err(|_| pyo3::exceptions::PyRuntimeError::new_err("the computation panicked"))?;
        match raised {
            Some(e) => Err(e),
            None => Ok(result),
        }
    })
}
