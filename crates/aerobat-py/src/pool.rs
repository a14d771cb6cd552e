//! The thread pool of the parallel entry points (`evaluate_batch`, `advance_batch`, campaign
//! shards), one per process: a process forked from one that already ran them (a
//! `ProcessPoolExecutor` or a Dask worker with the fork start method) inherits the pool but none
//! of its threads, so a pool is built anew whenever the process id changes, and the inherited
//! one is leaked rather than joined (its threads do not exist in the child). The pool size is
//! rayon's default: `RAYON_NUM_THREADS`, else one thread per core.

use std::sync::{Arc, Mutex};

use rayon::ThreadPool;

static POOL: Mutex<Option<(u32, Arc<ThreadPool>)>> = Mutex::new(None);

/// Runs `f` on this process's pool.
pub(crate) fn install<R: Send>(f: impl FnOnce() -> R + Send) -> R {
    pool().install(f)
}

fn pool() -> Arc<ThreadPool> {
    let pid = std::process::id();
    let mut slot = POOL
        .lock()
        .unwrap_or_else(std::sync::PoisonError::into_inner);
    if let Some((owner, pool)) = slot.as_ref()
        && *owner == pid
    {
        return pool.clone();
    }
    let pool = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .thread_name(|i| format!("aerobat-{i}"))
            .build()
            .expect("a thread pool can be built"),
    );
    if let Some(inherited) = slot.replace((pid, pool.clone())) {
        // Forked: dropping it would wait for threads that were not copied into this process.
        std::mem::forget(inherited);
    }
    pool
}
