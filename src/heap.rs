//! The process's allocator and what it says about itself. With the `jemalloc` feature (on by
//! default) jemalloc is the global allocator and, through its unprefixed `malloc` symbols, the
//! allocator of the C/C++ libraries loaded into the process too (the Vulkan loader, the driver,
//! the validation layers). Unlike glibc's per-thread arenas, whose heaps keep their high-water
//! mark when another thread frees into them (the soak saw RSS ratchet by 88 MiB in steps while
//! the live heap stayed level), jemalloc returns unused dirty pages to the system after a
//! decay time, so RSS follows the live heap; and it counts the live heap, which is what a leak
//! check has to judge (see DESIGN-NOTES, "Soak memory").
#![deny(unsafe_code)]

#[cfg(feature = "jemalloc")]
#[global_allocator]
static GLOBAL: stats_alloc::StatsAlloc<tikv_jemallocator::Jemalloc> = stats_alloc::StatsAlloc::new(tikv_jemallocator::Jemalloc);

/// The allocator's counters, in bytes.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, serde::Serialize)]
pub struct HeapStats {
    /// Bytes in live allocations (what the program holds).
    pub allocated: u64,
    /// Bytes in physically resident pages the allocator maps (live, its metadata, and dirty
    /// pages not yet returned).
    pub resident: u64,
    /// Bytes in live allocations made by Rust code (the global allocator's own count): the
    /// engine's heap without the driver's and the layers' C/C++ allocations, which call
    /// jemalloc's malloc directly.
    pub rust_live: u64,
}

/// The counters now, or `None` when the allocator does not keep them (built without jemalloc).
pub fn stats() -> Option<HeapStats> {
    #[cfg(feature = "jemalloc")]
    {
        use tikv_jemalloc_ctl::{epoch, stats};
        // The counters are a snapshot refreshed by advancing the epoch.
        epoch::advance().ok()?;
        let r = GLOBAL.stats();
        // A realloc adds its growth to bytes_allocated (its shrinking to bytes_deallocated) as
        // well as to bytes_reallocated: the live bytes are the first two's difference.
        let rust_live = r.bytes_allocated.saturating_sub(r.bytes_deallocated) as u64;
        Some(HeapStats { allocated: stats::allocated::read().ok()? as u64, resident: stats::resident::read().ok()? as u64, rust_live })
    }
    #[cfg(not(feature = "jemalloc"))]
    None
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The live-byte counter sees an allocation come and go (the soak's leak check rests on it).
    #[cfg(feature = "jemalloc")]
    #[test]
    fn counts_live_bytes() {
        let before = stats().expect("jemalloc keeps counters").allocated;
        // 256 MiB against a 64 MiB margin: the counter is process-wide and other tests run
        // beside this one.
        let big = std::hint::black_box(vec![0u8; 256 << 20]);
        let during = stats().unwrap().allocated;
        assert!(during >= before + (192 << 20), "256 MiB allocated: {before} -> {during}");
        let rust_during = stats().unwrap().rust_live;
        drop(big);
        let after = stats().unwrap();
        assert!(after.allocated + (192 << 20) <= during, "256 MiB freed: {during} -> {}", after.allocated);
        // Rust's own count sees the Vec too, and never more than the process's live bytes.
        assert!(rust_during >= (256 << 20) && after.rust_live + (192 << 20) <= rust_during, "Rust live bytes: {rust_during} -> {}", after.rust_live);
        assert!(after.rust_live <= after.allocated + (64 << 20), "{after:?}");
    }
}
