//! Progress on standard error for the commands that take more than a
//! second (`learn`, `eval`, `sim`, `demo`): one switch, `-q`/`--quiet`,
//! silences it. Results, warnings and errors are not progress and are
//! always printed.

use std::sync::atomic::{AtomicBool, Ordering};

static QUIET: AtomicBool = AtomicBool::new(false);

/// Silences progress from now on (`faber -q …`).
pub fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Whether progress is shown.
pub fn shown() -> bool {
    !QUIET.load(Ordering::Relaxed)
}

/// `eprint!` for progress: nothing under `-q`.
macro_rules! progress {
    ($($t:tt)*) => {
        if $crate::progress::shown() {
            eprint!($($t)*);
        }
    };
}

/// `eprintln!` for progress: nothing under `-q`.
macro_rules! progressln {
    ($($t:tt)*) => {
        if $crate::progress::shown() {
            eprintln!($($t)*);
        }
    };
}

pub(crate) use {progress, progressln};
