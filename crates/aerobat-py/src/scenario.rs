//! Whole flights and campaigns of a scenario (aerobat-scenario): `_fly` runs one scenario and
//! returns its trace (the columns of `trace.csv`, the same f64 values the CLI writes) and its
//! `summary.json` as a dict; `_campaign_shard` flies a subset of a campaign's runs by seed index
//! and returns their `runs.csv` records with the shard's mergeable statistics; `_campaign_summary`
//! merges shards into `campaign.json`. The Python layer (`aerobat.fly`, `aerobat.campaign`) wraps
//! them; a scenario crosses process boundaries as a built-in name, TOML text or a dict.

use aerobat_core::{ControlError, ReferenceError};
use aerobat_scenario::campaign::{self, CampaignStats, RUNS_COLUMNS};
use aerobat_scenario::{ControllerKind, Overrides, Prepared, Scenario, ScenarioError, Summary};
use aerobat_sim::trace::{COLUMNS, INTEGRAL_COLUMNS, integral_columns};
use aerobat_sim::{SimError, TraceRow, TraceSink};
use numpy::PyArray1;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};

use crate::errors::{self, Attr};

/// A scenario error as `ScenarioError` with its key path.
fn scenario_error(e: &ScenarioError) -> PyErr {
    let mut attributes = Vec::new();
    if let Some(path) = e.path() {
        attributes.push(("key", Attr::Str(path.to_owned())));
    }
    errors::raise("ScenarioError", e.to_string(), &attributes)
}

/// A scenario from Python: a built-in name or a TOML path (str or os.PathLike), TOML text
/// (`("toml", text, file_stem)`, how the Python layer ships a file to another process), or a dict with
/// the scenario schema.
pub(crate) fn scenario_from(obj: &Bound<'_, PyAny>) -> PyResult<Scenario> {
    if let Ok(d) = obj.cast::<PyDict>() {
        let mut de = pythonize::Depythonizer::from_object(d.as_any());
        return Scenario::from_deserializer(&mut de).map_err(|e| scenario_error(&e));
    }
    if let Ok((tag, text, stem)) = obj.extract::<(String, String, String)>()
        && tag == "toml"
    {
        let mut scenario = Scenario::from_toml_str(&text).map_err(|e| scenario_error(&e))?;
        // As `Scenario::from_path` names a file without a `name` key after its stem.
        if scenario.name == "scenario"
            && !stem.is_empty()
            && stem
                .chars()
                .all(|c| c.is_ascii_alphanumeric() || c == '-' || c == '_')
        {
            scenario.name = stem;
        }
        return Ok(scenario);
    }
    let fspath = obj.py().import("os")?.getattr("fspath")?;
    let name: String = fspath
        .call1((obj,))
        .and_then(|p| p.extract())
        .map_err(|_| {
            errors::input(
                "scenario",
                "expected a built-in name, a TOML path or a dict",
            )
        })?;
    Scenario::resolve(&name).map_err(|e| scenario_error(&e))
}

fn overrides(
    controller: Option<&str>,
    dt: Option<f64>,
    duration: Option<f64>,
) -> PyResult<Overrides> {
    let controller = match controller {
        None => None,
        Some(name) => Some(
            name.parse::<ControllerKind>()
                .map_err(|message| errors::input("controller", message))?,
        ),
    };
    Ok(Overrides {
        controller,
        dt,
        duration,
    })
}

/// The trace as columns, filled row by row with the values `CsvTraceWriter` writes.
struct Columns {
    data: Vec<Vec<f64>>,
    integral: bool,
}

impl TraceSink for Columns {
    fn record(&mut self, row: &TraceRow) -> Result<(), SimError> {
        for (column, v) in self.data.iter_mut().zip(row.columns()) {
            column.push(v);
        }
        if self.integral {
            let extra = integral_columns(row.integral.as_ref());
            for (column, v) in self.data[COLUMNS.len()..].iter_mut().zip(extra) {
                column.push(v);
            }
        }
        Ok(())
    }
}

/// The typed cause of a failed run: {"kind", "t", "stage_t", "message"} and the fields of the
/// kind (`singularity` and `margin` of a singular configuration, ...).
fn failure<'py>(py: Python<'py>, error: &SimError) -> PyResult<Bound<'py, PyDict>> {
    let d = PyDict::new(py);
    d.set_item("message", error.to_string())?;
    let (kind, t, stage_t) = match error {
        SimError::Control { t, stage_t, source } => match source {
            ControlError::Singular {
                singularity,
                margin,
            } => {
                d.set_item("singularity", errors::singularity_name(*singularity))?;
                d.set_item("margin", *margin)?;
                ("singular-configuration", Some(*t), Some(*stage_t))
            }
            ControlError::NonFinite { what } => {
                d.set_item("what", *what)?;
                ("control-non-finite", Some(*t), Some(*stage_t))
            }
            ControlError::ReferenceOrder { .. } => ("reference-order", Some(*t), Some(*stage_t)),
        },
        SimError::SingularCrossing {
            t,
            stage_t,
            t_before,
            singularity,
            margin_before,
            margin_after,
        } => {
            d.set_item("singularity", errors::singularity_name(*singularity))?;
            d.set_item("t_before", *t_before)?;
            d.set_item("margin_before", *margin_before)?;
            d.set_item("margin_after", *margin_after)?;
            ("singular-crossing", Some(*t), Some(*stage_t))
        }
        SimError::Reference { t, stage_t, source } => {
            match source {
                ReferenceError::FreeFall { margin, .. }
                | ReferenceError::HeadingUndefined { margin, .. } => {
                    d.set_item("margin", *margin)?;
                }
                ReferenceError::NonFinite { .. } => {}
            }
            ("reference", Some(*t), Some(*stage_t))
        }
        SimError::NonFinite { t, stage_t, what } => {
            d.set_item("what", *what)?;
            ("non-finite", Some(*t), Some(*stage_t))
        }
        SimError::InvalidConfig { .. } => ("invalid-config", None, None),
        SimError::Trace { .. } => ("trace", None, None),
        SimError::ThreadPool { .. } => ("thread-pool", None, None),
    };
    d.set_item("kind", kind)?;
    d.set_item("t", t)?;
    d.set_item("stage_t", stage_t)?;
    Ok(d)
}

/// What `_fly` returns: the trace columns as {name: array}, the summary dict, the failure dict
/// or None.
type FlyResult<'py> = (
    Bound<'py, PyDict>,
    Bound<'py, PyAny>,
    Option<Bound<'py, PyDict>>,
);

/// Flies `scenario`: (trace columns as {name: array}, summary dict, failure dict or None).
#[pyfunction]
#[pyo3(signature = (scenario, controller=None, dt=None, duration=None))]
pub(crate) fn _fly<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    controller: Option<&str>,
    dt: Option<f64>,
    duration: Option<f64>,
) -> PyResult<FlyResult<'py>> {
    let scenario = scenario_from(scenario)?;
    let overrides = overrides(controller, dt, duration)?;
    let prepared = Prepared::new(scenario, overrides).map_err(|e| scenario_error(&e))?;
    let integral = prepared.law.has_integral_states();
    let names: Vec<&str> = COLUMNS
        .iter()
        .chain(if integral { &INTEGRAL_COLUMNS[..] } else { &[] })
        .copied()
        .collect();
    let mut columns = Columns {
        data: vec![Vec::new(); names.len()],
        integral,
    };
    let (report, wall_time_s) = py.detach(|| {
        let start = std::time::Instant::now();
        let report = prepared.run(&mut columns);
        (report, start.elapsed().as_secs_f64())
    });
    let summary = Summary::new(&prepared, &report, wall_time_s);
    let trace = PyDict::new(py);
    for (name, data) in names.iter().zip(columns.data) {
        trace.set_item(*name, PyArray1::from_vec(py, data))?;
    }
    let summary = pythonize::pythonize(py, &summary)
        .map_err(|e| errors::raise("SimulationError", e.to_string(), &[]))?;
    let failure = report.error().map(|e| failure(py, e)).transpose()?;
    Ok((trace, summary, failure))
}

/// Flies runs `indices` of the campaign of `scenario` with master seed `seed` (in parallel,
/// without the GIL): ({column: [values]} of their `runs.csv` records in index order, the
/// shard's statistics as a dict for `_campaign_summary`).
#[pyfunction]
#[pyo3(signature = (scenario, seed, indices, controller=None, dt=None, duration=None))]
pub(crate) fn _campaign_shard<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    seed: u64,
    indices: Vec<usize>,
    controller: Option<&str>,
    dt: Option<f64>,
    duration: Option<f64>,
) -> PyResult<(Bound<'py, PyList>, Bound<'py, PyAny>)> {
    use rayon::prelude::*;
    let scenario = scenario_from(scenario)?;
    let prepared = Prepared::new(scenario, overrides(controller, dt, duration)?)
        .map_err(|e| scenario_error(&e))?;
    let runs: Vec<campaign::CampaignRun> = py.detach(|| {
        crate::pool::install(|| {
            indices
                .par_iter()
                .map(|&k| campaign::run(&prepared, seed, k))
                .collect()
        })
    });
    let mut stats = CampaignStats::default();
    let records = PyList::empty(py);
    for run in &runs {
        stats.add(run);
        let record = PyDict::new(py);
        for (name, value) in RUNS_COLUMNS.iter().zip(run.record()) {
            record.set_item(*name, value)?;
        }
        records.append(record)?;
    }
    let stats = pythonize::pythonize(py, &stats)
        .map_err(|e| errors::raise("SimulationError", e.to_string(), &[]))?;
    Ok((records, stats))
}

/// Merges shard statistics (dicts from `_campaign_shard`) into the campaign's summary
/// (`campaign.json` as a dict).
#[pyfunction]
#[pyo3(signature = (scenario, seed, runs, shards, wall_time_s, controller=None, dt=None, duration=None))]
#[allow(clippy::too_many_arguments)]
pub(crate) fn _campaign_summary<'py>(
    py: Python<'py>,
    scenario: &Bound<'py, PyAny>,
    seed: u64,
    runs: usize,
    shards: Vec<Bound<'py, PyAny>>,
    wall_time_s: f64,
    controller: Option<&str>,
    dt: Option<f64>,
    duration: Option<f64>,
) -> PyResult<Bound<'py, PyAny>> {
    let scenario = scenario_from(scenario)?;
    let prepared = Prepared::new(scenario, overrides(controller, dt, duration)?)
        .map_err(|e| scenario_error(&e))?;
    let mut all = CampaignStats::default();
    for shard in shards {
        let stats: CampaignStats =
            pythonize::depythonize(&shard).map_err(|e| errors::input("shards", e.to_string()))?;
        all.merge(&stats);
    }
    let summary = all.summary(&prepared, seed, runs, wall_time_s);
    pythonize::pythonize(py, &summary)
        .map_err(|e| errors::raise("SimulationError", e.to_string(), &[]))
}

/// The scenario's campaign defaults (runs, seed).
#[pyfunction]
pub(crate) fn _campaign_defaults(scenario: &Bound<'_, PyAny>) -> PyResult<(usize, u64)> {
    let scenario = scenario_from(scenario)?;
    Ok((scenario.campaign.runs, scenario.campaign.seed))
}
