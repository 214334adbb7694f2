//! Running a solve on the rayon pool of the caller's application.
//!
//! The applications evaluate scan batches and paired shots on the machine's cores
//! ([`crate::shooting::Shooting::scan_values`], [`crate::shooting::Shooting::pair`]). Called
//! from outside the pool, every `rayon::join` and parallel iterator of a solve is injected into
//! the pool and the caller woken afterwards (about 9 µs each on a 2-core VM); from inside, a
//! join costs about 1.5 µs (docs/performance.md). A solve therefore enters the pool once.

/// Runs `f` on a worker of the rayon pool (on the current thread if it is one already).
pub fn in_pool<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    if rayon::current_thread_index().is_some() {
        f()
    } else {
        rayon::scope(|_| f())
    }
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
}
