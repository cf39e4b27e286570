//! Work done with the GIL released, on a thread of its own, while the
//! calling thread watches for Ctrl-C.

use std::sync::mpsc;
use std::time::Duration;

use pyo3::exceptions::PyRuntimeError;
use pyo3::prelude::*;

/// How often the calling thread looks for a signal while the work runs.
const SIGNAL_POLL: Duration = Duration::from_millis(50);

/// Runs `work` without the GIL, so that other Python threads go on. When
/// Python has a signal to handle (Ctrl-C: KeyboardInterrupt), `interrupt`
/// is called (a solve raises its cancel flag and ends within a fraction of
/// a second), the work is waited for, and the signal's exception is
/// returned instead of its result. A panic in the work is a `RuntimeError`, not a crash of the
/// interpreter.
pub fn detached<T: Send>(
    py: Python<'_>,
    on_interrupt: impl Fn() + Sync,
    work: impl FnOnce() -> T + Send,
) -> PyResult<T> {
    let (result, interrupt) = py.detach(|| {
        std::thread::scope(|scope| {
            let (tx, rx) = mpsc::channel();
            let worker = scope.spawn(move || {
                // The receiver outlives the work: it waits for this send.
                let _ = tx.send(work());
            });
            let mut interrupt: Option<PyErr> = None;
            let result = loop {
                match rx.recv_timeout(SIGNAL_POLL) {
                    Ok(value) => break Some(value),
                    Err(mpsc::RecvTimeoutError::Disconnected) => break None,
                    Err(mpsc::RecvTimeoutError::Timeout) => {}
                }
                if interrupt.is_none() {
                    if let Err(e) = Python::attach(|py| py.check_signals()) {
                        on_interrupt();
                        interrupt = Some(e);
                    }
                }
            };
            let panic = worker.join().err().map(|p| panic_text(&p));
            (result.ok_or_else(|| panic.unwrap_or_default()), interrupt)
        })
    });
    if let Some(e) = interrupt {
        return Err(e);
    }
    result.map_err(|why| {
        PyRuntimeError::new_err(format!(
            "itags failed inside ({why}); this is a bug, please report it with the input"
        ))
    })
}

fn panic_text(payload: &Box<dyn std::any::Any + Send>) -> String {
    if let Some(s) = payload.downcast_ref::<&str>() {
        s.to_string()
    } else if let Some(s) = payload.downcast_ref::<String>() {
        s.clone()
    } else {
        "a panic".to_string()
    }
}
