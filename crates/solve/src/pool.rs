//! Running a solve on the rayon pool of the caller's application.
//!
//! The applications evaluate scan batches and paired shots on the machine's cores
//! ([`crate::shooting::Shooting::scan_values`], [`crate::shooting::Shooting::pair`]). Called
//! from outside the pool, every `rayon::join` and parallel iterator of a solve is injected into
//! the pool and the caller woken afterwards (about 9 µs each on a 2-core VM); from inside, a
//! join costs about 1.5 µs (docs/performance.md). A solve therefore enters the pool once.
//!
//! Inside, a worker with nothing to steal goes to sleep within microseconds, and waking it for
//! the next pair of shots costs 40–70 µs on a 2-core VM, as much as a shot
//! (docs/performance.md). So while a solve runs, one other worker stays awake: it polls the
//! pool for work ([`rayon::yield_now`]) until the solve returns, or until it has found none
//! for [`IDLE_LIMIT`]. The limit keeps a poll from holding its worker for good: a poll runs on
//! top of whatever its worker was waiting in, and two solves entered from two threads at once
//! could each wait under the other's poll.

use std::sync::atomic::{AtomicBool, Ordering};
use std::time::{Duration, Instant};

/// The poll of [`in_pool`] ends after finding no work for this long (a solve's pairs come
/// microseconds apart; a longer gap costs one wake-up, not a hang).
pub const IDLE_LIMIT: Duration = Duration::from_millis(1);

/// Runs `f` on a worker of the rayon pool (on the current thread if it is one already), with
/// one other worker kept awake for `f`'s joins while `f` runs (module docs).
pub fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        return f();
    }
    let done = AtomicBool::new(false);
    rayon::scope(|s| {
        let home = rayon::current_thread_index();
        if rayon::current_num_threads() > 1 {
            let done = &done;
            s.spawn(move |_| {
                // On `f`'s own worker (which picked it up while waiting in a join) the poll
                // would wait for `f` to return, and `f` for the poll: it returns at once.
                if rayon::current_thread_index() == home {
                    return;
                }
                let mut last = Instant::now();
                while !done.load(Ordering::Acquire) {
                    if rayon::yield_now() == Some(rayon::Yield::Executed) {
                        last = Instant::now();
                    } else if last.elapsed() > IDLE_LIMIT {
                        return;
                    } else {
                        std::hint::spin_loop();
                    }
                }
            });
        }
        let r = f();
        done.store(true, Ordering::Release);
        r
    })
}

#[cfg(test)]
mod tests {
    use super::in_pool;

    #[test]
    fn runs_on_a_worker_and_returns_its_value() {
        let (inside, v) = in_pool(|| (rayon::current_thread_index().is_some(), 42));
        assert!(inside);
        assert_eq!(v, 42);
        // Nested: stays on the same worker.
        assert_eq!(in_pool(|| in_pool(|| 7)), 7);
    }

    #[test]
    fn joins_inside_complete_and_the_poll_ends() {
        // Many joins of uneven work, repeatedly: every job is run (by the polling worker or
        // by the caller's), and each call returns (the poll stops with it).
        for _ in 0..200 {
            let sum = in_pool(|| {
                let mut total = 0u64;
                for k in 0..20u64 {
                    let (a, b) = rayon::join(|| (0..1000 * k).sum::<u64>(), || (0..10 * k).sum::<u64>());
                    total += a + b;
                }
                total
            });
            let expect: u64 = (0..20u64)
                .map(|k| (0..1000 * k).sum::<u64>() + (0..10 * k).sum::<u64>())
                .sum();
            assert_eq!(sum, expect);
        }
    }

    #[test]
    fn solves_entered_from_several_threads_at_once_all_return() {
        // Each thread's solve may run under another's poll; the idle limit ends a poll that
        // would wait for a solve waiting for it.
        let results: Vec<u64> = std::thread::scope(|t| {
            let handles: Vec<_> = (0..4u64)
                .map(|i| {
                    t.spawn(move || {
                        let mut last = 0;
                        for _ in 0..50 {
                            last = in_pool(|| {
                                let (a, b) =
                                    rayon::join(|| (0..20_000 + i).sum::<u64>(), || (0..i).sum::<u64>());
                                a + b
                            });
                        }
                        last
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap()).collect()
        });
        for (i, r) in results.into_iter().enumerate() {
            let i = i as u64;
            assert_eq!(r, (0..20_000 + i).sum::<u64>() + (0..i).sum::<u64>());
        }
    }
}
