//! Memory stays flat over many lifecycles that leave FMU states open, for every FMU: the
//! states go with `fmi2FreeInstance` (FMI 2.0: it frees everything the FMU allocated).
//! Measured exactly by a counting global allocator, so this binary holds this one test.

mod support;

use std::alloc::{GlobalAlloc, Layout, System};
use std::sync::atomic::{AtomicIsize, Ordering};

use support::*;

/// The system allocator, counting the bytes live.
struct Counting;

static LIVE_BYTES: AtomicIsize = AtomicIsize::new(0);

// SAFETY: every call is forwarded to the system allocator unchanged.
unsafe impl GlobalAlloc for Counting {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        LIVE_BYTES.fetch_add(layout.size() as isize, Ordering::Relaxed);
        unsafe { System.alloc(layout) }
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        LIVE_BYTES.fetch_sub(layout.size() as isize, Ordering::Relaxed);
        unsafe { System.dealloc(ptr, layout) }
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        LIVE_BYTES.fetch_add(
            new_size as isize - layout.size() as isize,
            Ordering::Relaxed,
        );
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

#[global_allocator]
static ALLOCATOR: Counting = Counting;

/// Instantiate, initialize, three steps, a state from `fmi2GetFMUstate` and one from
/// `fmi2DeSerializeFMUstate`, both left open, `fmi2FreeInstance`.
fn lifecycle(target: Target) {
    let f = Fmu::new(target);
    f.initialize();
    for k in 0..3 {
        assert_eq!(f.drive(k, target.step), [FMI2_OK; 3]);
    }
    let s = f.get_state();
    let (st, _open) = f.deserialize(&f.serialize(s));
    assert_eq!(st, FMI2_OK);
}

#[test]
fn lifecycles_with_states_left_open_do_not_leak() {
    const CYCLES: isize = 200;
    for target in every_fmu() {
        // Warm-up: process-wide storage allocated once (the registry of live instances).
        lifecycle(target);
        lifecycle(target);
        let before = LIVE_BYTES.load(Ordering::Relaxed);
        for _ in 0..CYCLES {
            lifecycle(target);
        }
        let grown = LIVE_BYTES.load(Ordering::Relaxed) - before;
        // The leak this guards against was 1.5-12 KB per cycle (300 KB-2.4 MB here).
        assert!(
            grown <= 0,
            "{}: {grown} bytes more live after {CYCLES} lifecycles ({} per cycle)",
            target.identifier,
            grown / CYCLES
        );
    }
}
