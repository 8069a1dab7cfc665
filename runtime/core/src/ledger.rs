//! The run's energy books, in joules. Every term is integrated with the
//! master step from the bus, or with the battery's own window, so the
//! identities in [`EnergyLedger::balance_residuals`] hold to rounding.

/// Energy terms of one run, J. Wheel-side terms are signed work of each
/// road-load force over the distance; DC-side terms are ≥ 0.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct EnergyLedger {
    // wheel side
    pub aero_j: f64,
    pub rolling_j: f64,
    pub grade_j: f64,
    pub inertia_j: f64,
    /// Positive part of the inertia work: kinetic energy put in while
    /// accelerating (the paper's E_inertia).
    pub inertia_accel_j: f64,
    /// Positive wheel work (traction) asked by the trace.
    pub wheel_traction_j: f64,
    /// Negative wheel work (braking) asked by the trace, as a positive number.
    pub wheel_braking_j: f64,
    /// Traction the motor envelope could not deliver.
    pub traction_short_j: f64,
    pub traction_short_s: f64,
    /// Traction the battery's stated discharge limit cut before it was
    /// asked (wheel side), and for how long: a cause apart from the
    /// envelope's.
    pub traction_limited_j: f64,
    pub traction_limited_s: f64,
    // drivetrain losses on the traction path
    pub transmission_loss_j: f64,
    pub motor_loss_j: f64,
    pub inverter_loss_j: f64,
    // braking path
    pub friction_brake_j: f64,
    pub regen_path_loss_j: f64,
    // DC bus
    pub drive_j: f64,
    /// Regen the battery actually took (refused regen is not booked).
    pub regen_j: f64,
    pub regen_refused_j: f64,
    /// Regen the battery's stated charge limit cut before it was asked
    /// (DC side); that braking went to the friction brakes.
    pub regen_limited_j: f64,
    pub aux_j: f64,
    pub hvac_j: f64,
    /// Energy into the battery from a charger (battery side).
    pub charge_j: f64,
    pub charge_refused_j: f64,
    /// Charger power the battery's stated charge limit cut (battery side).
    pub charge_limited_j: f64,
    /// Energy drawn from the grid by the charger.
    pub charger_input_j: f64,
    /// Demand the battery could not serve (at soc_min or a current limit).
    pub unserved_j: f64,
    // battery
    /// ∫ V·I dt at the terminals.
    pub battery_terminal_j: f64,
    /// Internal losses (I²R and polarisation).
    pub battery_loss_j: f64,
    /// Wheel traction asked while the trace ran the motor above its top
    /// speed, where the controller cuts torque, and for how long.
    pub overspeed_short_j: f64,
    pub overspeed_short_s: f64,
    /// Drawn by the pack's heater or cooler (DC side).
    pub battery_conditioning_j: f64,
}

impl EnergyLedger {
    /// Net energy drawn from the battery terminals by the loads:
    /// drive + aux + HVAC + pack conditioning − stored regen − stored
    /// charge − unserved.
    #[inline]
    pub fn net_j(&self) -> f64 {
        self.drive_j + self.aux_j + self.hvac_j + self.battery_conditioning_j - self.regen_j - self.charge_j - self.unserved_j
    }

    /// Energy taken from the cells: terminal energy plus internal losses.
    pub fn battery_internal_j(&self) -> f64 {
        self.battery_terminal_j + self.battery_loss_j
    }

    /// Relative residuals of the books' identities:
    /// 1. road load: aero + rolling + grade + inertia = traction − braking;
    /// 2. DC bus: net = ∫ terminal power.
    pub fn balance_residuals(&self) -> [f64; 2] {
        let road = self.aero_j + self.rolling_j + self.grade_j + self.inertia_j;
        let wheel = self.wheel_traction_j - self.wheel_braking_j;
        let scale1 = self.wheel_traction_j.abs().max(self.wheel_braking_j.abs()).max(1.0);
        let scale2 = self.drive_j.abs().max(self.battery_terminal_j.abs()).max(1.0);
        [(road - wheel).abs() / scale1, (self.net_j() - self.battery_terminal_j).abs() / scale2]
    }
}
