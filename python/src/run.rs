//! Running the library's work from Python: on the library's thread pool with the GIL released, so
//! other Python threads run meanwhile; the calling thread waits in steps of 50 ms, checking
//! Python's signals (Ctrl-C cancels the work through its `Control` and raises
//! KeyboardInterrupt) and calling the progress callback.

use crate::{FileError, InputError, SolverError, UnsupportedError};
use backlash::{Control, Error};
use pyo3::prelude::*;
use std::sync::{Arc, Condvar, Mutex};
use std::time::Duration;

/// How long the caller waits between looks at Python's signals and the progress.
const STEP: Duration = Duration::from_millis(50);
/// How long the caller looks for the answer before it sleeps.
const SPIN: Duration = Duration::from_micros(200);

/// The library's error as the exception of its kind, with its one-line message.
pub fn error(e: Error) -> PyErr {
    let text = e.to_string();
    match e {
        Error::Parameter { .. }
        | Error::Input(_)
        | Error::Field { .. }
        | Error::Toml { .. }
        | Error::Invalid { .. } => InputError::new_err(text),
        Error::Io { .. } => FileError::new_err(text),
        Error::Unsupported { .. } => UnsupportedError::new_err(text),
        Error::Cancelled => pyo3::exceptions::PyKeyboardInterrupt::new_err(text),
        _ => SolverError::new_err(text),
    }
}

/// `work` run with a control of its own; `progress(done, total)` is called every step while
/// it runs. An exception the callback raises, or a signal's, cancels the work and is raised
/// once the work has stopped.
pub fn run<T: Send + 'static>(
    py: Python<'_>,
    progress: Option<&Bound<'_, PyAny>>,
    work: impl FnOnce(&Control) -> backlash::Result<T> + Send + 'static,
) -> PyResult<T> {
    let control = Control::new();
    // The answer, and the signal that it is there.
    let answer: Arc<(Mutex<Option<backlash::Result<T>>>, Condvar)> = Arc::new((Mutex::new(None), Condvar::new()));
    let (theirs, slot) = (control.clone(), answer.clone());
    // On the library's own thread pool, whose threads wait for work: a thread started per call
    // would cost more than a short steady state.
    rayon::spawn(move || {
        // A panic (a bug, never input) is an error here, never one across the boundary.
        let result = std::panic::catch_unwind(std::panic::AssertUnwindSafe(|| work(&theirs)))
            .unwrap_or_else(|_| Err(Error::Solver("internal error (a bug in backlash: please report it)".into())));
        *slot.0.lock().unwrap_or_else(|p| p.into_inner()) = Some(result);
        slot.1.notify_all();
    });
    let mut failure: Option<PyErr> = None;
    // A short answer is taken without sleeping: waking a sleeping caller costs more than most
    // steady states take.
    let quick = py.detach(|| {
        let began = std::time::Instant::now();
        while began.elapsed() < SPIN {
            if let Some(found) = answer.0.lock().unwrap_or_else(|p| p.into_inner()).take() {
                return Some(found);
            }
            std::hint::spin_loop();
        }
        None
    });
    if let Some(result) = quick {
        return finish(progress, &control, result);
    }
    loop {
        let found = py.detach(|| {
            let slot = answer.0.lock().unwrap_or_else(|p| p.into_inner());
            let (mut slot, _) =
                answer.1.wait_timeout_while(slot, STEP, |s| s.is_none()).unwrap_or_else(|p| p.into_inner());
            slot.take()
        });
        if let Some(result) = found {
            return match failure {
                Some(e) => Err(e),
                None => finish(progress, &control, result),
            };
        }
        if failure.is_some() {
            continue;
        }
        let looked = py.check_signals().and_then(|()| match progress {
            Some(callback) => callback.call1(control.progress()).map(|_| ()),
            None => Ok(()),
        });
        if let Err(e) = looked {
            control.cancel();
            failure = Some(e);
        }
    }
}

/// The answer, after the progress callback's last call (the work's final count, so a caller
/// always sees the end, however short the work).
fn finish<T>(progress: Option<&Bound<'_, PyAny>>, control: &Control, result: backlash::Result<T>) -> PyResult<T> {
    let value = result.map_err(error)?;
    if let Some(callback) = progress {
        callback.call1(control.progress())?;
    }
    Ok(value)
}
