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

/// What the operating system accounted to one child process when it ended.
#[derive(Clone, Copy, Debug)]
pub struct ChildUsage {
    pub status: std::process::ExitStatus,
    /// User plus system CPU seconds of the child (and of its children it waited for).
    pub cpu_seconds: f64,
}

/// The peak resident set of a running process since its last `exec` (`VmHWM` in
/// `/proc/<pid>/status`) [bytes]; `None` once it has ended or where /proc has no such line.
///
/// Not `wait4`'s `ru_maxrss`: Linux folds into it the memory of the parent at the moment of
/// the spawn, so every child of a large harness would look as large as the harness.
pub fn peak_rss_bytes(pid: u32) -> Option<u64> {
    let status = std::fs::read_to_string(format!("/proc/{pid}/status")).ok()?;
    let line = status.lines().find_map(|l| l.strip_prefix("VmHWM:"))?;
    let kb: u64 = line.trim().trim_end_matches("kB").trim().parse().ok()?;
    Some(kb * 1024)
}

/// The live processes (zombies left out) of the session `sid`: a code's whole tree, whatever
/// process groups it makes (mpirun puts each rank in one of its own).
pub fn session_processes(sid: u32) -> Vec<u32> {
    let Ok(dir) = std::fs::read_dir("/proc") else {
        return Vec::new();
    };
    dir.filter_map(|e| e.ok()?.file_name().to_str()?.parse::<u32>().ok())
        .filter(|&pid| {
            // After the command: state, ppid, pgrp, session.
            let Ok(stat) = std::fs::read_to_string(format!("/proc/{pid}/stat")) else {
                return false;
            };
            let Some((_, rest)) = stat.rsplit_once(')') else {
                return false;
            };
            let fields: Vec<&str> = rest.split_whitespace().take(4).collect();
            fields.len() == 4 && fields[0] != "Z" && fields[3].parse() == Ok(sid)
        })
        .collect()
}

/// The peak resident set of every process of the session `sid` but `except` (an MPI run's
/// ranks, without their launcher): `(pid, bytes)` of each one alive now.
pub fn session_peak_rss(sid: u32, except: u32) -> Vec<(u32, u64)> {
    session_processes(sid)
        .into_iter()
        .filter(|&pid| pid != except)
        .filter_map(|pid| Some((pid, peak_rss_bytes(pid)?)))
        .collect()
}

/// Reaps the child `pid` if it has ended (`wait4` with `WNOHANG`): `Ok(None)` while it runs.
pub fn try_wait_child(pid: u32) -> std::io::Result<Option<ChildUsage>> {
    use std::os::unix::process::ExitStatusExt;
    // SAFETY: wait4 only writes into the status and the struct we pass.
    unsafe {
        let mut status: libc::c_int = 0;
        let mut u: libc::rusage = std::mem::zeroed();
        match libc::wait4(pid as libc::pid_t, &mut status, libc::WNOHANG, &mut u) {
            0 => Ok(None),
            -1 => Err(std::io::Error::last_os_error()),
            _ => Ok(Some(ChildUsage {
                status: std::process::ExitStatus::from_raw(status),
                cpu_seconds: timeval(u.ru_utime) + timeval(u.ru_stime),
            })),
        }
    }
}
