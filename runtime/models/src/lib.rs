//! The reference BEV model stack as pure functions of parameters, state
//! and inputs (the engine owns time and the bus):
//!
//! - [`dynamics`]: prescribed-speed longitudinal road load.
//! - [`reducer`]: fixed-ratio gear between wheel and motor.
//! - [`motor`]: analytical envelope and efficiency, or a bilinear
//!   efficiency map, plus the inverter; [`motor_slot`] wraps it as the
//!   native twin of a motor-slot model; [`motor_derate`] lowers its
//!   envelope as the winding warms.
//! - [`regen`]: blended regenerative braking with blend factor β.
//! - [`battery`]: Rint and two-RC equivalent-circuit packs.
//! - [`hvac`]: lumped cabin with heating and cooling; [`heat_pump`]
//!   prices its heat at COPs that follow the ambient temperature.
//! - [`thermal`]: battery, motor and coolant temperature trends.
//! - [`charger`]: AC constant-power / constant-voltage charging.

pub mod battery;
pub mod charger;
pub mod dynamics;
pub mod heat_pump;
pub mod hvac;
pub mod motor;
pub mod motor_derate;
pub mod motor_slot;
pub mod reducer;
pub mod regen;
pub mod thermal;
