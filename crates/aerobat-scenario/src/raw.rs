//! The scenario file as written: the top-level table with `deny_unknown_fields`, its sections
//! typed with the owning crates' configuration types (`[vehicle]` aerobat-plant's
//! `VehicleSpec`, `[controller]` aerobat-control's `ControllerConfig`, `[simulation]` this
//! crate's section of aerobat-sim's and aerobat-plant's types, …). The tagged tables
//! (`[trajectory]`, `[heading]`) and `[simulation]` (which holds the tagged `wind`) stay tables
//! here: the `validate` module reads their `kind` and then the kind's own struct, so that errors
//! keep naming the key.

use serde::Deserialize;

use crate::{CampaignSpec, InitialError, ModelSpec, OutputSpec};

/// The whole file.
#[derive(Debug, Clone, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub(crate) struct ScenarioFile {
    pub name: Option<String>,
    pub description: Option<String>,
    /// s.
    pub duration: Option<f64>,
    pub vehicle: Option<aerobat_plant::VehicleSpec>,
    pub trajectory: Option<toml::Table>,
    pub heading: Option<toml::Table>,
    pub initial_error: Option<InitialError>,
    pub controller: Option<aerobat_control::ControllerConfig>,
    pub model: Option<ModelSpec>,
    pub simulation: Option<toml::Table>,
    pub campaign: Option<CampaignSpec>,
    pub output: Option<OutputSpec>,
}
