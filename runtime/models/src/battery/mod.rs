//! Battery packs. Both models solve, each step, for the current that
//! makes the terminal power equal the window-mean demand (so the DC
//! books close exactly), within current, voltage and power limits and the
//! SoC window; the internal loss (chemical minus terminal power) is
//! reported on its own. Equations: `guest-models/SPEC.md` (shared with
//! the example guests); the native tables: [`tables`].

mod ecm;
mod rint;
mod solve;
pub mod tables;

pub use ecm::{Ecm2Rc, EcmParams};
pub use rint::{Rint, RintCore, RintOutput};
pub use solve::{current_for_power, PackLimits};
pub use tables::{PackTable, PackTables, TableAxes};
