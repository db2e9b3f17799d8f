//! Parallel cases with one progress bar: the passages of a sweep, an envelope or the
//! paper's studies run on rayon's pool, a bar on stderr counts them, and Ctrl-C (where
//! asked for) stops them between steps, the finished ones kept.

use rayon::prelude::*;
use std::sync::Arc;
use std::sync::atomic::{AtomicBool, Ordering};

/// A count of finished cases shown as a bar, with a stop flag that Ctrl-C sets.
pub struct Progress {
    bar: indicatif::ProgressBar,
    stop: Arc<AtomicBool>,
}

impl Progress {
    /// A bar of `total` cases, shown when `show` (a terminal), in indicatif's default
    /// style or the `template` given.
    pub fn new(total: usize, show: bool, template: Option<&str>) -> Self {
        let bar = if show {
            indicatif::ProgressBar::new(total as u64)
        } else {
            indicatif::ProgressBar::hidden()
        };
        if let Some(template) = template {
            bar.set_style(
                indicatif::ProgressStyle::with_template(template)
                    .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar()),
            );
        }
        Self {
            bar,
            stop: Arc::new(AtomicBool::new(false)),
        }
    }

    /// A bar of `total` cases shown where stderr is a terminal.
    pub fn on_terminal(total: usize) -> Self {
        use std::io::IsTerminal;
        Self::new(total, std::io::stderr().is_terminal(), None)
    }

    /// Ctrl-C sets [`Self::cancelled`] instead of ending the process. A second handler
    /// cannot be installed (e.g. in tests); the cases then just run on.
    pub fn interruptible(self) -> Self {
        let stop = Arc::clone(&self.stop);
        let _ = ctrlc::set_handler(move || stop.store(true, Ordering::SeqCst));
        self
    }

    /// One more case finished.
    pub fn tick(&self) {
        self.bar.inc(1);
    }

    /// Whether Ctrl-C asked to stop.
    pub fn cancelled(&self) -> bool {
        self.stop.load(Ordering::SeqCst)
    }

    /// `run` of every item in parallel, in order, a tick after each; then the bar is
    /// cleared.
    pub fn map<T: Sync, R: Send>(&self, items: &[T], run: impl Fn(&T) -> R + Sync) -> Vec<R> {
        let out = items
            .par_iter()
            .map(|item| {
                let r = run(item);
                self.tick();
                r
            })
            .collect();
        self.finish();
        out
    }

    /// Clears the bar.
    pub fn finish(&self) {
        self.bar.finish_and_clear();
    }
}
