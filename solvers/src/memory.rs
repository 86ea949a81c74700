//! The allocator's policy in timed runs: freed memory stays with the process.
//!
//! With its default policy glibc gives freed memory back to the kernel: the free space at the
//! top of the heap once it exceeds the trim threshold (128 KiB, raised on the fly to twice the
//! largest mapped block freed so far), and every block above the mmap threshold (128 KiB to
//! 32 MiB, likewise) as soon as it is freed. A solve that allocates more than that then works on
//! pages the kernel must map and zero again: on the wbc-qp corpus a cold active-set-dual solve
//! (a new solver, set up and solved, as the benchmarks time it) took 81 page faults, and 18 % of
//! its time was in the kernel (`perf stat -e page-faults` and `perf record` over `corpus_solve
//! --solvers active-set-dual --repeat 21`; dr-ipm, whose buffers are smaller, took none). A
//! real-time controller never returns memory to the kernel in its loop (the usual recipe on
//! Linux sets these two thresholds, or disables trimming, at start), and a benchmark that lets
//! the allocator decide measures the kernel's page zeroing instead of the method.
//!
//! [`hold_freed_memory`] sets the trim threshold to 1 GiB and the mmap threshold to 32 MiB (the
//! most glibc takes): freed memory below those stays in the heap for the next solve. The suite's
//! programs call it first thing, and the peers harness sets the same two thresholds in its
//! Python processes (`peers/hqpbench_peers/allocator.py`), so every solver, built-in or peer, is
//! timed under one policy. `HQPBENCH_ALLOCATOR=default` in the environment keeps glibc's
//! defaults, to measure the difference (`held`, or nothing, holds the memory).

use std::sync::OnceLock;

/// The trim threshold [`hold_freed_memory`] sets (bytes).
pub const TRIM_THRESHOLD: i32 = 1 << 30;
/// The mmap threshold [`hold_freed_memory`] sets (bytes): glibc's largest on 64-bit targets.
pub const MMAP_THRESHOLD: i32 = 32 << 20;

/// What [`hold_freed_memory`] did.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum AllocatorPolicy {
    /// glibc's thresholds were set: freed memory stays with the process.
    Held,
    /// `HQPBENCH_ALLOCATOR=default`: glibc's own policy.
    GlibcDefault,
    /// Not glibc (or glibc refused the setting): the allocator's own policy.
    Unchanged,
}

impl AllocatorPolicy {
    /// One phrase for a report header.
    pub fn describe(self) -> &'static str {
        match self {
            AllocatorPolicy::Held => {
                "freed memory held by the process (glibc trim threshold 1 GiB, mmap threshold 32 MiB)"
            }
            AllocatorPolicy::GlibcDefault => "glibc's default allocator policy (HQPBENCH_ALLOCATOR=default)",
            AllocatorPolicy::Unchanged => "the allocator's own policy",
        }
    }
}

static POLICY: OnceLock<AllocatorPolicy> = OnceLock::new();

/// Sets the allocator's policy of this process (see the module doc) once and says which holds;
/// later calls return the first call's answer.
pub fn hold_freed_memory() -> AllocatorPolicy {
    *POLICY.get_or_init(|| {
        if std::env::var("HQPBENCH_ALLOCATOR").is_ok_and(|v| v == "default") {
            return if cfg!(all(target_os = "linux", target_env = "gnu")) {
                AllocatorPolicy::GlibcDefault
            } else {
                AllocatorPolicy::Unchanged
            };
        }
        set_thresholds()
    })
}

/// The policy [`hold_freed_memory`] set, or `None` before it is called.
pub fn policy() -> Option<AllocatorPolicy> {
    POLICY.get().copied()
}

/// A complaint about `HQPBENCH_ALLOCATOR` when it is set to something other than `default` or
/// `held` (which [`hold_freed_memory`] treats as unset: the memory is held), for a program to
/// print.
pub fn environment_warning() -> Option<String> {
    match std::env::var("HQPBENCH_ALLOCATOR") {
        Ok(v) if v != "default" && v != "held" => Some(format!(
            "HQPBENCH_ALLOCATOR={v:?} is neither `default` nor `held`: freed memory is held"
        )),
        _ => None,
    }
}

#[cfg(all(target_os = "linux", target_env = "gnu"))]
fn set_thresholds() -> AllocatorPolicy {
    // glibc's malloc.h: M_TRIM_THRESHOLD and M_MMAP_THRESHOLD.
    const M_TRIM_THRESHOLD: i32 = -1;
    const M_MMAP_THRESHOLD: i32 = -3;
    extern "C" {
        fn mallopt(param: i32, value: i32) -> i32;
    }
    // SAFETY: mallopt takes two integers and changes only glibc's thresholds; it returns 1 when
    // it took the value and 0 when it did not.
    let ok = unsafe {
        mallopt(M_TRIM_THRESHOLD, TRIM_THRESHOLD) == 1
            && mallopt(M_MMAP_THRESHOLD, MMAP_THRESHOLD) == 1
    };
    if ok {
        AllocatorPolicy::Held
    } else {
        AllocatorPolicy::Unchanged
    }
}

#[cfg(not(all(target_os = "linux", target_env = "gnu")))]
fn set_thresholds() -> AllocatorPolicy {
    AllocatorPolicy::Unchanged
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_policy_is_set_once_and_reported() {
        let first = hold_freed_memory();
        assert_eq!(policy(), Some(first));
        assert_eq!(hold_freed_memory(), first);
        if cfg!(all(target_os = "linux", target_env = "gnu"))
            && std::env::var("HQPBENCH_ALLOCATOR").is_err()
        {
            assert_eq!(first, AllocatorPolicy::Held);
        }
        // Memory still allocates and frees under the policy.
        let v = vec![1.0f64; 1 << 20];
        assert_eq!(v.iter().sum::<f64>(), (1 << 20) as f64);
    }
}
