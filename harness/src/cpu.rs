//! CPU time from the operating system's accounting (getrusage).

fn timeval(t: libc::timeval) -> f64 {
    t.tv_sec as f64 + t.tv_usec as f64 * 1e-6
}

fn usage(who: libc::c_int) -> f64 {
    // SAFETY: getrusage only writes into the struct we pass.
    unsafe {
        let mut u: libc::rusage = std::mem::zeroed();
        if libc::getrusage(who, &mut u) != 0 {
            return 0.0;
        }
        timeval(u.ru_utime) + timeval(u.ru_stime)
    }
}

/// User plus system CPU seconds of this process, all threads.
pub fn process_seconds() -> f64 {
    usage(libc::RUSAGE_SELF)
}

/// User plus system CPU seconds of the terminated children that were waited for.
pub fn children_seconds() -> f64 {
    usage(libc::RUSAGE_CHILDREN)
}
