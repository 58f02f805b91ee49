//! The worker threads of a command: a rayon pool, each worker pinned to a CPU of its own
//! when the pool takes every CPU the process may run on.
//!
//! Why pin: Linux may wake a thread on the CPU of the thread that wakes it, and spreads the
//! two only when its load balancer next runs. On the 2-vCPU machine of `BENCHMARKS.md`, 23 of
//! 32 unpinned 2-thread runs of the default scene drew some of their first frames at
//! one-thread speed (3.1 ms a frame instead of 1.8; up to 15 of the first 20); pinned, 2 of
//! 32 had one such frame. A pool smaller than the CPUs it may use is left to the scheduler:
//! pinning it would crowd every such process, and every `zpipe` run side by side, onto the
//! first CPUs.

use core_affinity::CoreId;
use rayon::{ThreadPool, ThreadPoolBuildError, ThreadPoolBuilder};

/// A pool of `threads` workers, pinned one to a CPU if they are as many as the CPUs this
/// process may run on.
///
/// # Errors
/// When rayon cannot start the threads.
pub fn build(threads: usize) -> Result<ThreadPool, ThreadPoolBuildError> {
    let builder = ThreadPoolBuilder::new().num_threads(threads);
    match pinned_cpus(threads, core_affinity::get_core_ids().unwrap_or_default()) {
        // A refused pin leaves the worker where the scheduler put it: the image is the
        // same, only the first frames may be slower, so it is not an error.
        Some(cpus) => builder.start_handler(move |worker| {
            let _pinned = core_affinity::set_for_current(cpus[worker]);
        }),
        None => builder,
    }
    .build()
}

/// The CPU of each of `threads` workers, if they are as many as the `allowed` CPUs.
fn pinned_cpus(threads: usize, allowed: Vec<CoreId>) -> Option<Vec<CoreId>> {
    (threads == allowed.len()).then_some(allowed)
}

#[cfg(test)]
mod tests {
    use rayon::prelude::*;

    use super::*;

    fn cpus(ids: &[usize]) -> Vec<CoreId> {
        ids.iter().map(|&id| CoreId { id }).collect()
    }

    #[test]
    fn a_pool_of_every_allowed_cpu_gets_one_each_in_order() {
        let pinned = pinned_cpus(3, cpus(&[0, 2, 5])).expect("as many workers as CPUs");
        assert_eq!(pinned.iter().map(|c| c.id).collect::<Vec<_>>(), [0, 2, 5]);
    }

    #[test]
    fn a_smaller_or_larger_pool_is_left_to_the_scheduler() {
        assert!(pinned_cpus(1, cpus(&[0, 1])).is_none());
        assert!(pinned_cpus(4, cpus(&[0, 1])).is_none());
        assert!(pinned_cpus(2, Vec::new()).is_none(), "no CPU list (an unsupported platform)");
    }

    #[test]
    fn the_pool_runs_work_on_as_many_threads_as_asked() {
        let threads = std::thread::available_parallelism().map_or(1, usize::from);
        let pool = build(threads).expect("a pool");
        assert_eq!(pool.current_num_threads(), threads);
        assert_eq!(pool.install(|| (0..1000u64).into_par_iter().sum::<u64>()), 499_500);
    }
}
