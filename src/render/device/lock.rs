//! The device's shared lock: what every room's caches lock with, in a place of its own so
//! that nothing needs to import the caches' owner to lock them.

use std::sync::{Mutex, MutexGuard};

/// A lock that a panic elsewhere did not make unusable (the caches stay consistent: every
/// change to them is a single insert or removal).
pub(crate) fn lock<T>(m: &Mutex<T>) -> MutexGuard<'_, T> {
    m.lock().unwrap_or_else(std::sync::PoisonError::into_inner)
}
