//! Heap accounting for the engine's memory figures: a global allocator that counts the bytes
//! in use and their peak. The `dembench` binary installs it; a library user who does not gets
//! `None` from [`peak_bytes_since_reset`].
//!
//! The engine allocates only when a neighbour list is rebuilt, so the counters cost two atomic
//! additions per allocation there and nothing in the step.

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering::Relaxed};

static IN_USE: AtomicUsize = AtomicUsize::new(0);
static PEAK: AtomicUsize = AtomicUsize::new(0);
static INSTALLED: AtomicBool = AtomicBool::new(false);

/// The system allocator, counted.
pub struct Counting;

fn grow(n: usize) {
    let now = IN_USE.fetch_add(n, Relaxed) + n;
    PEAK.fetch_max(now, Relaxed);
}

// SAFETY: every call is forwarded to the system allocator unchanged; the counters only observe.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc(layout) };
        if !p.is_null() {
            grow(layout.size());
        }
        p
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        let p = unsafe { System.alloc_zeroed(layout) };
        if !p.is_null() {
            grow(layout.size());
        }
        p
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        unsafe { System.dealloc(ptr, layout) };
        IN_USE.fetch_sub(layout.size(), Relaxed);
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        let p = unsafe { System.realloc(ptr, layout, new_size) };
        if !p.is_null() {
            IN_USE.fetch_sub(layout.size(), Relaxed);
            grow(new_size);
        }
        p
    }
}

impl Counting {
    /// Marks the allocator as the one in use; call once from `main`.
    pub fn install(&self) {
        INSTALLED.store(true, Relaxed);
    }
}

/// Starts a new peak from the bytes in use now; returns them.
pub fn reset_peak() -> usize {
    let now = IN_USE.load(Relaxed);
    PEAK.store(now, Relaxed);
    now
}

/// The largest heap in use since [`reset_peak`] [bytes], or `None` without the allocator.
pub fn peak_bytes_since_reset() -> Option<usize> {
    INSTALLED.load(Relaxed).then(|| PEAK.load(Relaxed))
}

/// The heap in use now [bytes], or `None` without the allocator.
pub fn in_use_bytes() -> Option<usize> {
    INSTALLED.load(Relaxed).then(|| IN_USE.load(Relaxed))
}
