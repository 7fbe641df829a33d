//! Counting heap allocations, for the per-step figures of `quadsim bench`: the `quadsim` binary
//! installs [`CountingAllocator`] as its global allocator (one relaxed atomic add and one
//! thread-local add per allocation).

use std::alloc::{GlobalAlloc, Layout, System};
use std::cell::Cell;
use std::sync::atomic::{AtomicU64, Ordering};

static ALLOCATIONS: AtomicU64 = AtomicU64::new(0);

thread_local! {
    // Const-initialised and without a destructor: reading it never allocates.
    static THREAD_ALLOCATIONS: Cell<u64> = const { Cell::new(0) };
}

fn counted() {
    ALLOCATIONS.fetch_add(1, Ordering::Relaxed);
    // A thread being torn down has no slot any more: its allocation counts only globally.
    let _ = THREAD_ALLOCATIONS.try_with(|n| n.set(n.get() + 1));
}

/// The system allocator, counting allocations and reallocations.
#[derive(Debug, Default, Clone, Copy)]
pub struct CountingAllocator;

// SAFETY: every call is forwarded unchanged to the system allocator.
unsafe impl GlobalAlloc for CountingAllocator {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        counted();
        // SAFETY: the caller's contract is the system allocator's.
        unsafe { System.alloc(layout) }
    }

    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        // SAFETY: as above.
        unsafe { System.dealloc(ptr, layout) }
    }

    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        counted();
        // SAFETY: as above.
        unsafe { System.alloc_zeroed(layout) }
    }

    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        counted();
        // SAFETY: as above.
        unsafe { System.realloc(ptr, layout, new_size) }
    }
}

impl CountingAllocator {
    /// Allocations and reallocations counted so far (0 unless it is the global allocator).
    pub fn allocations() -> u64 {
        ALLOCATIONS.load(Ordering::Relaxed)
    }

    /// Allocations and reallocations counted so far on the calling thread: what a loop on this
    /// thread allocated, whatever other threads (a test harness, a logger) do meanwhile.
    pub fn allocations_on_this_thread() -> u64 {
        THREAD_ALLOCATIONS.try_with(Cell::get).unwrap_or(0)
    }
}

/// Allocations so far, when [`CountingAllocator`] is the global allocator (`None` otherwise:
/// the count did not move across a test allocation).
pub(crate) fn count() -> Option<u64> {
    let before = CountingAllocator::allocations_on_this_thread();
    drop(std::hint::black_box(Box::new(0u64)));
    let after = CountingAllocator::allocations_on_this_thread();
    (after > before).then_some(after)
}
