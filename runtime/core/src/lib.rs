//! The engine's vocabulary, free of physics, IO and wasmtime.
//!
//! - [`time`]: the master clock, kept as an integer tick count.
//! - [`rate`]: rate divisors and the window accumulator that gives a slow
//!   module the mean of its inputs since it last ran.
//! - [`bus`]: [`Bus`], the typed state every module reads and writes.
//! - [`slots`]: the [`BatteryModel`] and [`HvacModel`] traits — the seam
//!   where native models and WebAssembly components plug in.
//! - [`params`]: model parameters, numbers or tables over named axes.
//! - [`ledger`]: [`EnergyLedger`], the run's energy books.
//! - [`lanes`]: `f64` and four-lane [`lanes::F64x4`] numbers, so one
//!   model step can run one case or four in lock-step.
//! - [`text`]: escaping of input text for terminals, Markdown and labels.

pub mod bus;
pub mod lanes;
pub mod ledger;
pub mod params;
pub mod rate;
pub mod slots;
pub mod text;
pub mod time;

pub use bus::{Bus, ChargeState, ChargerMode, HvacMode};
pub use ledger::EnergyLedger;
pub use params::{AxisSpec, ParamShape, ParamValue, Table, TableAxis};
pub use rate::{Mean, Phase, RateDivisor, Window};
pub use slots::{
    BatteryInput, BatteryModel, BatteryOutput, BatterySetup, ChannelSpec, HvacInput, HvacModel, HvacOutput, HvacSetup, ModelInfo, MotorInput, MotorModel, MotorOutput, MotorSetup, ParamSpec,
    Provenance, SlotError,
};
pub use time::Clock;

/// Standard gravity, m/s².
pub const G_MS2: f64 = 9.81;
/// Air density used by the aero and cabin models, kg/m³.
pub const RHO_AIR_KGM3: f64 = 1.225;
/// Specific heat of air at constant pressure, J/(kg·K).
pub const CP_AIR_JKGK: f64 = 1005.0;
/// Offset between °C and K.
pub const ZERO_C_K: f64 = 273.15;
/// rpm → rad/s.
pub const RPM_TO_RADS: f64 = std::f64::consts::PI / 30.0;
/// J → Wh.
pub const J_PER_WH: f64 = 3600.0;
