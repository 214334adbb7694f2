//! A residual that remembers what it computed.

use std::collections::HashMap;

/// The residual r(x, p) with a cache of every value it returned, keyed by the bits of (x, p),
/// and the last error it returned. A point evaluated during a trace (every corrected branch
/// point is) is looked up afterwards without another evaluation, and a repeated evaluation at
/// the same point (both halves of [`super::follow_both_ways`] start at the same point) costs
/// nothing. The cache is exact: it assumes r is a deterministic function of (x, p).
///
/// ```
/// use solve::continuation::Probe;
/// let mut calls = 0;
/// let mut probe = Probe::new(|x: f64, p: f64| {
///     calls += 1;
///     if x < 0.0 { Err("x < 0") } else { Ok(x - p) }
/// });
/// assert_eq!(probe.eval(1.0, 0.5), Ok(0.5));
/// assert_eq!(probe.eval(1.0, 0.5), Ok(0.5));
/// assert_eq!(probe.eval(-1.0, 0.0), Err("x < 0"));
/// assert_eq!((probe.len(), probe.calls(), probe.last_error()), (1, 2, Some(&"x < 0")));
/// ```
#[derive(Debug, Clone)]
pub struct Probe<F, E> {
    f: F,
    cache: HashMap<(u64, u64), f64>,
    calls: usize,
    last_error: Option<E>,
}

impl<F: FnMut(f64, f64) -> Result<f64, E>, E: Clone> Probe<F, E> {
    /// A probe of `f` with an empty cache.
    pub fn new(f: F) -> Self {
        Probe {
            f,
            cache: HashMap::new(),
            calls: 0,
            last_error: None,
        }
    }

    /// r(x, p): the cached value if (x, p) was evaluated before with success, else a call
    /// of `f` (its value cached, or its error kept as [`Probe::last_error`] and returned).
    /// Non-finite values are cached and returned as they are.
    ///
    /// # Errors
    /// The error `f` returns at (x, p) (errors are not cached: `f` is called again).
    pub fn eval(&mut self, x: f64, p: f64) -> Result<f64, E> {
        let key = (x.to_bits(), p.to_bits());
        if let Some(v) = self.cache.get(&key) {
            return Ok(*v);
        }
        self.calls += 1;
        match (self.f)(x, p) {
            Ok(v) => {
                self.cache.insert(key, v);
                Ok(v)
            }
            Err(e) => {
                self.last_error = Some(e.clone());
                Err(e)
            }
        }
    }
}

impl<F, E> Probe<F, E> {
    /// The cached value at exactly (x, p), if r was evaluated there with success.
    pub fn cached(&self, x: f64, p: f64) -> Option<f64> {
        self.cache.get(&(x.to_bits(), p.to_bits())).copied()
    }

    /// Distinct points evaluated with success (the size of the cache).
    pub fn len(&self) -> usize {
        self.cache.len()
    }

    /// True when no point was evaluated with success.
    pub fn is_empty(&self) -> bool {
        self.cache.is_empty()
    }

    /// Calls of `f` (cache misses, failed ones included).
    pub fn calls(&self) -> usize {
        self.calls
    }

    /// The last error `f` returned, if any.
    pub fn last_error(&self) -> Option<&E> {
        self.last_error.as_ref()
    }

    /// The last error `f` returned, if any, clearing it.
    pub fn take_last_error(&mut self) -> Option<E> {
        self.last_error.take()
    }
}
