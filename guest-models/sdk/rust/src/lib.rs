//! `vehron-guest`: write a VEHRON model in plain Rust.
//!
//! A model is a type implementing the trait of its slot ([`Battery`],
//! [`Hvac`] or [`Motor`]) in plain Rust records, exported with the slot's
//! macro (`vehron_guest::export_battery!(MyPack);`). The macro implements the
//! WIT world `vehron:models/<slot>-model@0.2.0` for a hidden type, keeps the
//! model instance between calls and maps the records field by field, so no
//! generated type reaches the author.
//!
//! Enable exactly one of the features `battery`, `hvac`, `motor`: each
//! generates the bindings of its world only.
//!
//! Also here, usable on the host in unit tests: typed parameters
//! ([`ParamSpec`], [`Params`], [`Table`]) and the shared battery solvers
//! ([`current_for_power`], [`power_limits`]).
//!
//! Units are SI and in the field names (`power_demand_w`, `dt_s`). Signs:
//! battery current and power + discharge, - charge; motor torque and DC
//! power + motoring, - generating; HVAC thermal power + heating, - cooling.

// On the host several features may meet (a workspace testing models of
// different slots together unifies them); a component fills one slot.
#[cfg(all(target_arch = "wasm32", any(all(feature = "battery", feature = "hvac"), all(feature = "battery", feature = "motor"), all(feature = "hvac", feature = "motor"),)))]
compile_error!("vehron-guest: enable exactly one of the features `battery`, `hvac`, `motor` (a component fills one slot)");

mod info;
mod params;
mod solve;
mod table;

pub use info::{ChannelSpec, ModelInfo, Provenance};
pub use params::{Param, ParamKind, ParamSpec, ParamValue, Params};
pub use solve::{LimitWindow, PowerLimits, current_for_power, max_power_current_a, power_limits};
pub use table::{Table, TableAxis};

#[cfg(feature = "battery")]
mod battery;
#[cfg(feature = "battery")]
pub use battery::{Battery, BatteryInput, BatteryLimits, BatterySetup, BatteryState};

#[cfg(feature = "hvac")]
mod hvac;
#[cfg(feature = "hvac")]
pub use hvac::{Hvac, HvacInput, HvacOutput, HvacSetup};

#[cfg(feature = "motor")]
mod motor;
#[cfg(feature = "motor")]
pub use motor::{Motor, MotorInput, MotorOutput, MotorSetup};

/// The generated bindings and the record mapping the export macros use.
/// Not part of the API: names and shapes here may change.
#[doc(hidden)]
pub mod __private;
