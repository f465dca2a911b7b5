//! SIGINT and SIGTERM: a run stops cleanly at the next step and says so.
//!
//! [`install`] replaces the default action (die at once, leaving an empty series and no
//! summary) by a handler that only records the signal. Everything that loops polls
//! [`received`]: the engine's observer stops the simulation after the current step (the series
//! is flushed and a summary marked incomplete is written), an external code's session (every
//! process it started) is ended, and `verify` writes the verify.json of what finished. The process then exits with
//! 128 + the signal number (130 for SIGINT, 143 for SIGTERM), as a shell expects. A second
//! signal while the first is being handled exits at once, with the same code.

use std::sync::atomic::{AtomicI32, Ordering};

static SIGNAL: AtomicI32 = AtomicI32::new(0);

extern "C" fn on_signal(signal: libc::c_int) {
    // Async-signal-safe: an atomic swap, and _exit on the second signal.
    if SIGNAL.swap(signal, Ordering::SeqCst) != 0 {
        unsafe { libc::_exit(128 + signal) };
    }
}

/// Installs the handler for SIGINT and SIGTERM.
pub fn install() {
    for signal in [libc::SIGINT, libc::SIGTERM] {
        unsafe {
            let mut action: libc::sigaction = std::mem::zeroed();
            action.sa_sigaction = on_signal as extern "C" fn(libc::c_int) as libc::sighandler_t;
            action.sa_flags = libc::SA_RESTART;
            libc::sigemptyset(&mut action.sa_mask);
            libc::sigaction(signal, &action, std::ptr::null_mut());
        }
    }
}

/// The signal received, if any.
pub fn received() -> Option<i32> {
    match SIGNAL.load(Ordering::SeqCst) {
        0 => None,
        s => Some(s),
    }
}

/// The signal's name: SIGINT, SIGTERM, or its number.
pub fn name(signal: i32) -> String {
    match signal {
        libc::SIGINT => "SIGINT".into(),
        libc::SIGTERM => "SIGTERM".into(),
        s => format!("signal {s}"),
    }
}

/// The exit code after a signal: 128 + its number.
pub fn exit_code(signal: i32) -> u8 {
    (128 + signal).clamp(0, 255) as u8
}
