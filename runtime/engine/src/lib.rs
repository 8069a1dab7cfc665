//! The VEHRON simulation loop: [`Simulation`] takes a vehicle and a
//! testcase, builds the reference model stack ([`plan::Plan`]) with the
//! battery and HVAC slots from a [`SlotFactory`], and runs the fixed-step
//! multi-rate loop described in [`sim`], producing a [`RunResult`].

pub mod calibrate;
mod finite;
pub mod plan;
pub mod record;
pub mod route;
pub mod sim;
pub mod stability;

pub use plan::{NativeSlots, Plan, SlotFactory};
pub use record::{ticks_to_s, Cumulative, ModuleRecord, Recorder, Row, RowSink, RunResult, StopReason, IN_MEMORY_ROW_CAP};
pub use sim::{RunError, Simulation};
