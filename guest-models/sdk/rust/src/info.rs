//! How a model describes itself to the host (`describe`).

use crate::params::ParamSpec;

/// What `describe` returns: the model's name, version, provenance, the
/// parameters it accepts and the channels it reports.
#[derive(Debug, Clone, PartialEq)]
pub struct ModelInfo {
    /// Shown by `vehron model inspect` and recorded in every run.
    pub name: String,
    /// The model's own version (e.g. `env!("CARGO_PKG_VERSION")`).
    pub version: String,
    /// One or two sentences: what the model is.
    pub description: String,
    /// Who made it and under which licence.
    pub provenance: Provenance,
    /// Every parameter the model accepts; [`crate::Params`] refuses others.
    pub params: Vec<ParamSpec>,
    /// Extra outputs, in the order each state's `channels` lists them.
    pub channels: Vec<ChannelSpec>,
}

/// Who made the model and under which terms it is shared.
#[derive(Debug, Clone, PartialEq)]
pub struct Provenance {
    /// A person or an organisation.
    pub author: String,
    /// An SPDX licence expression, e.g. `Apache-2.0 OR MIT`.
    pub license: String,
    /// Where the model or its documentation lives, if anywhere.
    pub url: Option<String>,
}

/// One extra output, written to timeseries.csv as `<slot>.<name>_<unit>`.
#[derive(Debug, Clone, PartialEq)]
pub struct ChannelSpec {
    /// `[a-z0-9_]+`, unique within the model.
    pub name: String,
    /// `"1"` for dimensionless (then the column has no unit suffix).
    pub unit: String,
}

impl ChannelSpec {
    /// A channel `name` in `unit`.
    pub fn new(name: &str, unit: &str) -> Self {
        Self { name: name.into(), unit: unit.into() }
    }
}
