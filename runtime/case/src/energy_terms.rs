//! The energy terms of a run, each declared once.
//!
//! [`ENERGY_TERMS`] is the only list of them: `summary.json`'s
//! `energy_breakdown_wh` (in table order), the package README's energy
//! budget (grouped by [`Section`]), the energy-budget plot (the terms with
//! a [`Bar`]) and the terminal headline (the terms with a `headline`
//! name) all read it. **Adding a term is one entry in [`ENERGY_TERMS`]**
//! (plus the [`EnergyLedger`] field it reads).
//!
//! The declarations live here, in the case writer, because every reader
//! (this crate and the CLI, which depends on it) can reach them without a
//! new dependency, and the engine only fills the ledger: it never needs
//! to know how a term is named or shown.
//!
//! Every term is reported in [`ENERGY_UNIT`] (the ledger books joules):
//! the summary's map is named `energy_breakdown_wh`, so a term in another
//! unit could not join it.

use vehron_core::{EnergyLedger, J_PER_WH};

/// The unit of every term as reported.
pub const ENERGY_UNIT: &str = "Wh";

/// What the sign of a term means. It decides how a term is drawn and
/// written, not how the net is summed: `net` is the ledger's own
/// [`EnergyLedger::net_j`], so its figure never depends on this table.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Sign {
    /// Energy used, lost or not delivered; never negative.
    Spent,
    /// Energy put into the battery (regen, charge); never negative, but
    /// drawn negative in the plot and subtracted in the net.
    Stored,
    /// Either sign: positive is energy taken, negative energy given back
    /// (grade downhill, net inertia, the net itself).
    Either,
}

/// Where a term sits in the README's energy budget; the budget lists the
/// sections in this order, each in table order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Section {
    /// Work at the wheels: road load and what the trace asked.
    Wheel,
    /// Losses between the wheels and the DC bus.
    Drivetrain,
    /// Flows on the DC bus and from the charger.
    DcBus,
    /// At and inside the battery.
    Battery,
    /// The net from the battery: the budget's bold last row.
    Total,
}

/// A bar's colour group in the energy-budget plot; the plot lists the
/// groups in this order.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Tint {
    RoadLoad,
    Loss,
    DcBus,
    Battery,
}

/// A term's bar in the energy-budget plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Bar {
    /// Short label beside the bar.
    pub label: &'static str,
    pub tint: Tint,
    /// Drawn only when the term is positive (charging, unserved demand),
    /// after the bars that are always drawn in its group.
    pub only_if_positive: bool,
}

/// One energy term of a run.
#[derive(Clone, Copy)]
pub struct EnergyTerm {
    /// Key in `summary.json`'s `energy_breakdown_wh`.
    pub key: &'static str,
    /// Name in the README's energy budget.
    pub label: &'static str,
    /// How to read it, one line.
    pub about: &'static str,
    pub sign: Sign,
    pub section: Section,
    pub bar: Option<Bar>,
    /// Short name in the terminal's energy headline, if it is there.
    pub headline: Option<&'static str>,
    /// The term from the run's books, J.
    pub joules: fn(&EnergyLedger) -> f64,
}

impl EnergyTerm {
    /// The term as reported, [`ENERGY_UNIT`].
    pub fn wh(&self, ledger: &EnergyLedger) -> f64 {
        (self.joules)(ledger) / J_PER_WH
    }

    const fn new(key: &'static str, section: Section, sign: Sign, label: &'static str, about: &'static str, joules: fn(&EnergyLedger) -> f64) -> Self {
        EnergyTerm { key, label, about, sign, section, bar: None, headline: None, joules }
    }

    const fn bar(self, tint: Tint, label: &'static str) -> Self {
        EnergyTerm { bar: Some(Bar { label, tint, only_if_positive: false }), ..self }
    }

    const fn bar_if_positive(self, tint: Tint, label: &'static str) -> Self {
        EnergyTerm { bar: Some(Bar { label, tint, only_if_positive: true }), ..self }
    }

    const fn headline(self, name: &'static str) -> Self {
        EnergyTerm { headline: Some(name), ..self }
    }
}

use Section::{Battery, DcBus, Drivetrain, Total, Wheel};
use Sign::{Either, Spent, Stored};

/// Every energy term, in `summary.json` order.
pub static ENERGY_TERMS: [EnergyTerm; 28] = [
    EnergyTerm::new("aero", Wheel, Spent, "Aerodynamic drag (wheel)", "work against air drag at the wheels", |l| l.aero_j).bar(Tint::RoadLoad, "Aerodynamic drag"),
    EnergyTerm::new("rolling", Wheel, Spent, "Rolling resistance (wheel)", "work against tyre rolling resistance at the wheels", |l| l.rolling_j).bar(Tint::RoadLoad, "Rolling resistance"),
    EnergyTerm::new("grade", Wheel, Either, "Grade (wheel)", "work against gravity: positive climbing, negative descending", |l| l.grade_j).bar(Tint::RoadLoad, "Grade"),
    EnergyTerm::new("inertia", Wheel, Either, "Inertia, net (wheel)", "kinetic energy gained (positive) or lost (negative) over the run", |l| l.inertia_j).bar(Tint::RoadLoad, "Inertia (net)"),
    EnergyTerm::new("inertia_accel", Wheel, Spent, "Kinetic energy put in while accelerating", "positive part of the inertia work", |l| l.inertia_accel_j)
        .bar(Tint::RoadLoad, "Kinetic energy in (accel.)"),
    EnergyTerm::new("wheel_traction", Wheel, Spent, "Wheel traction asked", "positive wheel work the trace asked for", |l| l.wheel_traction_j),
    EnergyTerm::new("wheel_braking", Wheel, Spent, "Wheel braking asked", "braking wheel work the trace asked for, as a positive number", |l| l.wheel_braking_j),
    EnergyTerm::new(
        "traction_battery_limited",
        Wheel,
        Spent,
        "Traction cut by the battery's limit",
        "wheel traction the battery's stated discharge limit cut before it was asked (the trace was kept)",
        |l| l.traction_limited_j,
    ),
    EnergyTerm::new("drive", DcBus, Spent, "Drive (DC)", "DC energy drawn for traction", |l| l.drive_j).bar(Tint::DcBus, "Drive (DC)").headline("drive"),
    EnergyTerm::new("regen", DcBus, Stored, "Regen stored (DC)", "braking energy the battery took back", |l| l.regen_j).bar(Tint::DcBus, "Regen stored").headline("regen"),
    EnergyTerm::new("regen_refused", DcBus, Spent, "Regen refused by the battery", "regen the battery could not take (full or at its current limit)", |l| l.regen_refused_j),
    EnergyTerm::new(
        "regen_battery_limited",
        DcBus,
        Spent,
        "Regen cut by the battery's limit",
        "regen the battery's stated charge limit cut before it was asked; the friction brakes took that braking",
        |l| l.regen_limited_j,
    ),
    EnergyTerm::new("aux", DcBus, Spent, "Auxiliaries (DC)", "DC energy drawn by the auxiliaries", |l| l.aux_j).bar(Tint::DcBus, "Auxiliaries").headline("aux"),
    EnergyTerm::new("hvac", DcBus, Spent, "HVAC (DC)", "DC energy drawn by the HVAC", |l| l.hvac_j).bar(Tint::DcBus, "HVAC").headline("HVAC"),
    EnergyTerm::new("charge", DcBus, Stored, "Charge stored", "charger energy the battery took", |l| l.charge_j).bar_if_positive(Tint::Battery, "Charge stored").headline("charge"),
    EnergyTerm::new("charger_input", DcBus, Spent, "Charger input (grid)", "energy the charger drew from the grid", |l| l.charger_input_j),
    EnergyTerm::new("charge_battery_limited", DcBus, Spent, "Charge cut by the battery's limit", "charger power the battery's stated charge limit cut (battery side)", |l| l.charge_limited_j),
    EnergyTerm::new("unserved", DcBus, Spent, "Unserved demand", "demand the battery could not serve (at soc_min or a current limit)", |l| l.unserved_j)
        .bar_if_positive(Tint::Battery, "Unserved demand"),
    EnergyTerm::new("battery_terminal", Battery, Either, "Battery terminals", "∫ V·I dt at the battery terminals: positive discharging", |l| l.battery_terminal_j),
    EnergyTerm::new("battery_loss", Battery, Spent, "Battery internal loss", "heat inside the battery (I²R and polarisation)", |l| l.battery_loss_j).bar(Tint::Battery, "Battery internal loss"),
    EnergyTerm::new("transmission_loss", Drivetrain, Spent, "Transmission loss", "lost in the gearbox and final drive", |l| l.transmission_loss_j).bar(Tint::Loss, "Transmission loss"),
    EnergyTerm::new("motor_loss", Drivetrain, Spent, "Motor loss", "lost in the motor", |l| l.motor_loss_j).bar(Tint::Loss, "Motor loss"),
    EnergyTerm::new("inverter_loss", Drivetrain, Spent, "Inverter loss", "lost in the inverter", |l| l.inverter_loss_j).bar(Tint::Loss, "Inverter loss"),
    EnergyTerm::new("friction_brake", Drivetrain, Spent, "Friction braking", "braking energy turned to heat by the friction brakes", |l| l.friction_brake_j).bar(Tint::Loss, "Friction braking"),
    EnergyTerm::new("regen_path_loss", Drivetrain, Spent, "Regen path loss", "lost between the wheels and the battery while regenerating", |l| l.regen_path_loss_j).bar(Tint::Loss, "Regen path loss"),
    EnergyTerm::new("net", Total, Either, "Net from the battery", "drive + aux + HVAC + pack conditioning − regen − charge − unserved", |l| l.net_j())
        .bar(Tint::Battery, "Net from battery")
        .headline("net"),
    EnergyTerm::new("battery_conditioning", DcBus, Spent, "Pack conditioning (DC)", "DC energy the pack's heater or cooler drew (thermal.battery_model: lumped)", |l| l.battery_conditioning_j)
        .bar_if_positive(Tint::DcBus, "Pack conditioning"),
    EnergyTerm::new(
        "traction_overspeed",
        Wheel,
        Spent,
        "Traction not delivered above the motor's top speed",
        "wheel traction the trace asked while it ran the motor above max_speed_rpm, where the controller cuts torque (the trace was kept)",
        |l| l.overspeed_short_j,
    ),
];

/// The terms in the README's order: by [`Section`], each in table order.
pub fn by_section() -> Vec<&'static EnergyTerm> {
    let mut terms: Vec<&EnergyTerm> = ENERGY_TERMS.iter().collect();
    terms.sort_by_key(|t| t.section); // stable: table order within a section
    terms
}

/// The plot's bars of a run, top to bottom: (label, value Wh, tint), by
/// [`Tint`], the always-drawn ones first in each; stored energy negative.
pub fn bars(ledger: &EnergyLedger) -> Vec<(&'static str, f64, Tint)> {
    let mut terms: Vec<(&EnergyTerm, Bar)> = ENERGY_TERMS.iter().filter_map(|t| t.bar.map(|b| (t, b))).collect();
    terms.sort_by_key(|(_, b)| (b.tint, b.only_if_positive));
    terms
        .into_iter()
        .filter(|(t, b)| !b.only_if_positive || (t.joules)(ledger) > 0.0)
        .map(|(t, b)| {
            let wh = t.wh(ledger);
            (b.label, if t.sign == Stored { -wh } else { wh }, b.tint)
        })
        .collect()
}

/// The terminal's energy headline, `net N Wh = drive N + aux N − regen N`:
/// the total, then the spent terms added, then the stored ones taken off.
pub fn headline(ledger: &EnergyLedger) -> String {
    let named = |keep: fn(&EnergyTerm) -> bool| ENERGY_TERMS.iter().filter(move |t| keep(t)).filter_map(|t| t.headline.map(|name| (name, t.wh(ledger))));
    let mut s = String::new();
    for (name, wh) in named(|t| t.section == Total) {
        s += &format!("{name} {wh:.1} {ENERGY_UNIT} =");
    }
    for (i, (name, wh)) in named(|t| t.section != Total && t.sign != Stored).enumerate() {
        s += &format!("{} {name} {wh:.1}", if i == 0 { "" } else { " +" });
    }
    for (name, wh) in named(|t| t.section != Total && t.sign == Stored) {
        s += &format!(" − {name} {wh:.1}");
    }
    s
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn keys_are_unique_and_described() {
        for (i, t) in ENERGY_TERMS.iter().enumerate() {
            assert!(ENERGY_TERMS[..i].iter().all(|u| u.key != t.key), "{} is declared twice", t.key);
            assert!(!t.label.is_empty() && !t.about.is_empty(), "{} is not described", t.key);
            assert!(t.key.bytes().all(|b| b.is_ascii_lowercase() || b == b'_'), "{}: a summary key is snake_case", t.key);
        }
        assert_eq!(ENERGY_TERMS.iter().filter(|t| t.section == Total).count(), 1, "one net");
    }

    #[test]
    fn headline_reads_like_the_net() {
        let l = EnergyLedger { drive_j: 7200.0, aux_j: 3600.0, hvac_j: 360.0, regen_j: 1800.0, charge_j: 0.0, ..Default::default() };
        assert_eq!(headline(&l), "net 2.6 Wh = drive 2.0 + aux 1.0 + HVAC 0.1 − regen 0.5 − charge 0.0");
    }

    #[test]
    fn conditional_bars_come_last_in_their_group() {
        let mut l = EnergyLedger { charge_j: 3600.0, regen_j: 3600.0, ..Default::default() };
        let labels: Vec<&str> = bars(&l).iter().map(|b| b.0).collect();
        assert_eq!(&labels[labels.len() - 3..], ["Battery internal loss", "Net from battery", "Charge stored"]);
        assert!(bars(&l).iter().any(|b| b.0 == "Regen stored" && b.1 == -1.0), "stored energy is drawn negative");
        l.charge_j = 0.0;
        assert!(bars(&l).iter().all(|b| b.0 != "Charge stored"));
    }
}
