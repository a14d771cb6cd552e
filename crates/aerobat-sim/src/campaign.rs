//! Monte Carlo campaigns: N runs, each built by the caller from a generator seeded with a
//! deterministic function of (master seed, run index), executed in parallel on a rayon pool of
//! the requested size and returned in index order — so the results are identical for the same
//! seed whatever the thread count — with the aggregate statistics over the runs.
//!
//! The caller's closure draws its perturbations (mass, inertia, rotor constants, initial errors,
//! wind, noise seed, …, see [`crate::random`]) from the generator it is handed, builds the plant,
//! controller and simulation, and runs it; the campaign knows nothing about what is perturbed.
//!
//! Percentiles use the nearest-rank definition: for n sorted values v₁ ≤ … ≤ vₙ, the p-th
//! percentile (0 < p ≤ 100) is v_⌈p·n/100⌉.

use std::sync::atomic::{AtomicUsize, Ordering};

use rand::SeedableRng;
use rand_xoshiro::Xoshiro256PlusPlus;
use rayon::prelude::*;

use crate::error::SimError;
use crate::simulation::RunReport;

/// A progress callback, `(runs done, runs total)`, called from the worker threads after every run.
pub type Progress<'a> = &'a (dyn Fn(usize, usize) + Sync);

/// The seed of run `index`: the `index`-th output of a SplitMix64 stream started at
/// `master_seed` (distinct, well-mixed seeds for consecutive indices).
///
/// # Example
/// ```
/// use aerobat_sim::campaign::run_seed;
/// assert_eq!(run_seed(42, 3), run_seed(42, 3));
/// assert_ne!(run_seed(42, 3), run_seed(42, 4));
/// ```
#[must_use]
pub fn run_seed(master_seed: u64, index: usize) -> u64 {
    const GOLDEN_GAMMA: u64 = 0x9E37_79B9_7F4A_7C15;
    let mut z = master_seed.wrapping_add(GOLDEN_GAMMA.wrapping_mul(index as u64 + 1));
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The generator handed to run `index`: `Xoshiro256PlusPlus::seed_from_u64(run_seed(…))`.
/// Call it to redraw the perturbations of one run outside the campaign.
///
/// # Example
/// ```
/// use rand::Rng;
/// let mut a = aerobat_sim::campaign::run_rng(7, 0);
/// let mut b = aerobat_sim::campaign::run_rng(7, 0);
/// assert_eq!(a.next_u64(), b.next_u64());
/// ```
#[must_use]
pub fn run_rng(master_seed: u64, index: usize) -> Xoshiro256PlusPlus {
    Xoshiro256PlusPlus::seed_from_u64(run_seed(master_seed, index))
}

/// A campaign of `runs` seeded runs on `threads` threads (0 = rayon's default, one per core).
///
/// # Example
/// ```
/// use aerobat_sim::Campaign;
/// use aerobat_sim::random::uniform01;
/// let c = Campaign::new(100, 1);
/// let one = c.with_threads(1).map(|_, rng| uniform01(rng), None)?;
/// let two = c.with_threads(2).map(|_, rng| uniform01(rng), None)?;
/// assert_eq!(one, two);
/// # Ok::<(), aerobat_sim::SimError>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Campaign {
    /// Number of runs.
    pub runs: usize,
    /// Master seed.
    pub master_seed: u64,
    /// Worker threads (0 = rayon's default).
    pub threads: usize,
}

impl Campaign {
    /// `runs` runs from `master_seed` on rayon's default number of threads.
    #[must_use]
    pub fn new(runs: usize, master_seed: u64) -> Self {
        Self {
            runs,
            master_seed,
            threads: 0,
        }
    }

    /// Sets the number of worker threads (0 = rayon's default).
    #[must_use]
    pub fn with_threads(mut self, threads: usize) -> Self {
        self.threads = threads;
        self
    }

    /// Calls `run(index, rng)` for every index with the run's own generator ([`run_rng`]) and
    /// returns the results in index order.
    pub fn map<T, F>(&self, run: F, progress: Option<Progress<'_>>) -> Result<Vec<T>, SimError>
    where
        T: Send,
        F: Fn(usize, &mut Xoshiro256PlusPlus) -> T + Sync,
    {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build()
            .map_err(|e| SimError::ThreadPool {
                message: e.to_string(),
            })?;
        let done = AtomicUsize::new(0);
        let total = self.runs;
        let master_seed = self.master_seed;
        Ok(pool.install(|| {
            (0..total)
                .into_par_iter()
                .map(|index| {
                    let mut rng = run_rng(master_seed, index);
                    let result = run(index, &mut rng);
                    let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
                    if let Some(callback) = progress {
                        callback(finished, total);
                    }
                    result
                })
                .collect()
        }))
    }

    /// Calls `run(index, rng)` for every index, in parallel, and hands each result to `consume`
    /// on the calling thread **in index order**, holding at most `chunk` results at a time: the
    /// runs go in chunks of `chunk` consecutive indices, each chunk in parallel, its results
    /// consumed in order before the next one starts. Memory is bounded by the chunk whatever the
    /// number of runs, and what `consume` sees is the same for a seed whatever the thread count.
    ///
    /// `consume` returns `Ok(true)` to go on, `Ok(false)` to stop after this result (the runs
    /// consumed so far are complete; nothing after them is started once the current chunk is
    /// done), or an error, which stops the campaign and is returned. Returns how many results
    /// were consumed.
    ///
    /// # Example
    /// ```
    /// use aerobat_sim::Campaign;
    /// use aerobat_sim::random::uniform01;
    /// let mut seen = Vec::new();
    /// let done = Campaign::new(10, 3).with_threads(2).for_each_in_order(
    ///     |_, rng| uniform01(rng),
    ///     4,
    ///     |index, value| { seen.push((index, value)); Ok::<_, ()>(index < 6) },
    ///     None,
    /// )?;
    /// assert_eq!(done, Ok(7)); // stopped after index 6
    /// let all = Campaign::new(10, 3).with_threads(1).map(|_, rng| uniform01(rng), None)?;
    /// assert!(seen.iter().all(|&(i, v)| all[i] == v));
    /// # Ok::<(), aerobat_sim::SimError>(())
    /// ```
    pub fn for_each_in_order<T, E, F, C>(
        &self,
        run: F,
        chunk: usize,
        mut consume: C,
        progress: Option<Progress<'_>>,
    ) -> Result<Result<usize, E>, SimError>
    where
        T: Send,
        F: Fn(usize, &mut Xoshiro256PlusPlus) -> T + Sync,
        C: FnMut(usize, T) -> Result<bool, E>,
    {
        let pool = rayon::ThreadPoolBuilder::new()
            .num_threads(self.threads)
            .build()
            .map_err(|e| SimError::ThreadPool {
                message: e.to_string(),
            })?;
        let chunk = chunk.max(1);
        let total = self.runs;
        let master_seed = self.master_seed;
        let done = AtomicUsize::new(0);
        let mut consumed = 0;
        let mut start = 0;
        while start < total {
            let end = start.saturating_add(chunk).min(total);
            let results: Vec<T> = pool.install(|| {
                (start..end)
                    .into_par_iter()
                    .map(|index| {
                        let mut rng = run_rng(master_seed, index);
                        let result = run(index, &mut rng);
                        let finished = done.fetch_add(1, Ordering::Relaxed) + 1;
                        if let Some(callback) = progress {
                            callback(finished, total);
                        }
                        result
                    })
                    .collect()
            });
            for (index, result) in (start..end).zip(results) {
                consumed += 1;
                match consume(index, result) {
                    Ok(true) => {}
                    Ok(false) => return Ok(Ok(consumed)),
                    Err(e) => return Ok(Err(e)),
                }
            }
            start = end;
        }
        Ok(Ok(consumed))
    }

    /// Runs simulations (the closure builds and runs one from its generator) and aggregates them.
    ///
    /// # Example
    /// ```
    /// use aerobat_sim::{Campaign, RunReport, SimError};
    /// # use aerobat_core::RigidBodyState;
    /// # use nalgebra::Vector3;
    /// # fn fake(index: usize) -> RunReport {
    /// #     RunReport { result: Ok(()), t_end: 1.0, steps: 10, metrics: None,
    /// #                 final_rigid_body: RigidBodyState::at_rest(Vector3::zeros()),
    /// #                 final_integral: None }
    /// # }
    /// let report = Campaign::new(4, 9).run(|index, _rng| fake(index), None)?;
    /// assert_eq!(report.aggregate.runs, 4);
    /// # Ok::<(), SimError>(())
    /// ```
    pub fn run<F>(&self, run: F, progress: Option<Progress<'_>>) -> Result<CampaignReport, SimError>
    where
        F: Fn(usize, &mut Xoshiro256PlusPlus) -> RunReport + Sync,
    {
        let reports = self.map(run, progress)?;
        let aggregate = Aggregate::from_reports(&reports);
        Ok(CampaignReport { reports, aggregate })
    }
}

/// Per-run reports (in index order) and their aggregate.
#[derive(Debug, Clone, PartialEq)]
pub struct CampaignReport {
    /// The report of run i at index i.
    pub reports: Vec<RunReport>,
    /// Statistics over the runs.
    pub aggregate: Aggregate,
}

/// Order statistics of a sample (nearest-rank percentiles, module documentation).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Percentiles {
    /// Sample size.
    pub count: usize,
    /// Smallest value.
    pub min: f64,
    /// Arithmetic mean.
    pub mean: f64,
    /// Median (50th percentile).
    pub p50: f64,
    /// 90th percentile.
    pub p90: f64,
    /// 99th percentile.
    pub p99: f64,
    /// Largest value.
    pub max: f64,
}

impl Percentiles {
    /// The statistics of `values`, or `None` when it is empty or holds a NaN.
    ///
    /// # Example
    /// ```
    /// let values: Vec<f64> = (1..=10).map(f64::from).collect();
    /// let p = aerobat_sim::Percentiles::from_values(&values).unwrap();
    /// assert_eq!((p.p50, p.p90, p.p99, p.max), (5.0, 9.0, 10.0, 10.0));
    /// ```
    #[must_use]
    pub fn from_values(values: &[f64]) -> Option<Self> {
        if values.is_empty() || values.iter().any(|v| v.is_nan()) {
            return None;
        }
        let mut sorted = values.to_vec();
        sorted.sort_by(f64::total_cmp);
        let n = sorted.len();
        Some(Self {
            count: n,
            min: sorted[0],
            mean: sorted.iter().sum::<f64>() / n as f64,
            p50: percentile(&sorted, 50.0)?,
            p90: percentile(&sorted, 90.0)?,
            p99: percentile(&sorted, 99.0)?,
            max: sorted[n - 1],
        })
    }
}

/// The nearest-rank `p`-th percentile (0 < p ≤ 100) of ascending `sorted` values, `None` for an
/// empty slice or p outside (0, 100].
///
/// # Example
/// ```
/// use aerobat_sim::campaign::percentile;
/// assert_eq!(percentile(&[1.0, 2.0, 3.0, 4.0], 50.0), Some(2.0));
/// assert_eq!(percentile(&[1.0, 2.0, 3.0, 4.0], 51.0), Some(3.0));
/// ```
#[must_use]
pub fn percentile(sorted: &[f64], p: f64) -> Option<f64> {
    if sorted.is_empty() || !(p > 0.0 && p <= 100.0) {
        return None;
    }
    let n = sorted.len();
    // Exact for the p and n in use: rank = ⌈p·n/100⌉ computed in integers when p is whole.
    let rank = if p.fract() == 0.0 {
        (p as usize * n).div_ceil(100)
    } else {
        (p * n as f64 / 100.0).ceil() as usize
    };
    Some(sorted[rank.clamp(1, n) - 1])
}

/// Statistics over the runs of a campaign. Error statistics are over the completed runs only
/// (a failed run's errors stop at its failure); `None` when no run completed.
#[derive(Debug, Clone, PartialEq)]
pub struct Aggregate {
    /// Number of runs.
    pub runs: usize,
    /// Runs that reached their end.
    pub completed: usize,
    /// completed / runs (0 for an empty campaign).
    pub success_rate: f64,
    /// Statistics of the runs' maximum position error, m.
    pub max_position_error: Option<Percentiles>,
    /// Statistics of the runs' final position error, m.
    pub final_position_error: Option<Percentiles>,
    /// Statistics of the runs' RMS position error, m.
    pub rms_position_error: Option<Percentiles>,
    /// Statistics of the runs' saturated time, s.
    pub saturated_time: Option<Percentiles>,
}

impl Aggregate {
    /// Aggregates run reports.
    ///
    /// # Example
    /// See [`Campaign::run`].
    #[must_use]
    pub fn from_reports(reports: &[RunReport]) -> Self {
        let completed: Vec<_> = reports
            .iter()
            .filter(|r| r.is_completed())
            .filter_map(|r| r.metrics)
            .collect();
        let stat = |f: fn(&crate::Metrics) -> f64| {
            Percentiles::from_values(&completed.iter().map(f).collect::<Vec<_>>())
        };
        let count = reports.iter().filter(|r| r.is_completed()).count();
        Self {
            runs: reports.len(),
            completed: count,
            success_rate: if reports.is_empty() {
                0.0
            } else {
                count as f64 / reports.len() as f64
            },
            max_position_error: stat(|m| m.max_position_error),
            final_position_error: stat(|m| m.final_position_error),
            rms_position_error: stat(|m| m.rms_position_error),
            saturated_time: stat(|m| m.saturated_time),
        }
    }
}
