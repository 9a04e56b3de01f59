//! A progress bar on standard error for long commands, drawn from the library's progress
//! counter (done, total) by a thread that polls it ten times a second. Nothing is drawn when
//! standard error is not a terminal.

use backlash::Control;
use indicatif::{ProgressBar, ProgressStyle};
use std::io::IsTerminal;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::Duration;

/// The bar of one command; [`Progress::finish`] (or dropping it) clears it.
pub struct Progress {
    stop: Arc<AtomicBool>,
    thread: Option<JoinHandle<()>>,
}

impl Progress {
    /// Draws `control`'s progress as `what` while standard error is a terminal.
    pub fn start(control: &Control, what: &'static str) -> Progress {
        let stop = Arc::new(AtomicBool::new(false));
        if !std::io::stderr().is_terminal() {
            return Progress { stop, thread: None };
        }
        let (control, flag) = (control.clone(), stop.clone());
        let thread = std::thread::spawn(move || {
            let bar = ProgressBar::new(0).with_message(what);
            if let Ok(style) = ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} {elapsed}, about {eta} left")
            {
                bar.set_style(style.progress_chars("=> "));
            }
            while !flag.load(Ordering::Relaxed) {
                let (done, total) = control.progress();
                if total > 0 {
                    bar.set_length(total as u64);
                    bar.set_position(done.min(total) as u64);
                }
                std::thread::park_timeout(Duration::from_millis(100));
            }
            bar.finish_and_clear();
        });
        Progress { stop, thread: Some(thread) }
    }

    /// The bar of a command that streams its rows to `output` (None or `-`: standard
    /// output): none where those rows go to a terminal, where the bar would mix with them.
    pub fn beside_rows(control: &Control, what: &'static str, output: Option<&str>) -> Option<Progress> {
        let on_terminal = output.is_none_or(|p| p == "-") && std::io::stdout().is_terminal();
        (!on_terminal).then(|| Progress::start(control, what))
    }

    /// Stops drawing and clears the bar, before the results are written.
    pub fn finish(mut self) {
        self.end();
    }

    fn end(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(thread) = self.thread.take() {
            thread.thread().unpark();
            let _ = thread.join();
        }
    }
}

impl Drop for Progress {
    fn drop(&mut self) {
        self.end();
    }
}
