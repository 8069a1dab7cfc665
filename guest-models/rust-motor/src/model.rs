//! The traction motor of the native `runtime/models/src/motor.rs`, written
//! again for the guest (the guest workspace cannot depend on the runtime):
//! a torque envelope (constant torque to the base speed, constant power
//! above, separate generating limits), the analytical efficiency
//! `η = η_base − 0.06 (1 − λ_T) − 0.03 λ_ω` clipped to [η_min, η_max] or a
//! bilinear efficiency map, an optional fixed regen efficiency, and the
//! inverter, with the generating quadrant of the native motor slot
//! (`runtime/models/src/motor_slot.rs`). Every expression is written in the
//! native order so the two agree bit for bit.

/// The rating from the vehicle file and the model's parameters, SI.
#[derive(Debug, Clone, PartialEq)]
pub struct Motor {
    pub peak_power_w: f64,
    pub peak_torque_nm: f64,
    pub max_speed_rad_per_s: f64,
    pub base_speed_rad_per_s: f64,
    pub regen_power_w: f64,
    pub regen_torque_nm: f64,
    pub inverter_efficiency: f64,
    pub base_efficiency: f64,
    pub min_efficiency: f64,
    pub max_efficiency: f64,
    /// Replaces the efficiency while generating, when set.
    pub regen_efficiency: Option<f64>,
    pub map: Option<EfficiencyMap>,
}

/// Efficiency over speed (rad/s) × torque (N·m), row-major by speed: the
/// SDK's table, so the bilinear lookup is the one every model shares.
#[derive(Debug, Clone, PartialEq)]
pub struct EfficiencyMap(vehron_guest::Table);

/// One operating point (mirror of the WIT `motor-output`, plus the
/// quantities the channels report).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Operating {
    pub torque_nm: f64,
    pub efficiency: f64,
    /// + drawn while motoring, − fed back while generating.
    pub dc_power_w: f64,
    pub motor_loss_w: f64,
    pub inverter_loss_w: f64,
    pub max_motoring_torque_nm: f64,
    pub max_generating_torque_nm: f64,
    /// Shaft power, W (negative when generating).
    pub shaft_power_w: f64,
    /// Motoring shaft power asked beyond the envelope, W (>= 0).
    pub unmet_shaft_power_w: f64,
}

impl Motor {
    /// Torque limit at speed `w` for motoring or generating.
    pub fn torque_limit_nm(&self, w: f64, generating: bool) -> f64 {
        let (t, p) = if generating {
            (self.regen_torque_nm, self.regen_power_w)
        } else {
            (self.peak_torque_nm, self.peak_power_w)
        };
        if w <= self.base_speed_rad_per_s { t } else { t.min(p / w) }
    }

    /// Analytical efficiency: η_base − 0.06 (1 − λ_T) − 0.03 λ_ω, clipped.
    pub fn analytical_efficiency(&self, torque_nm: f64, w: f64) -> f64 {
        let lt = (torque_nm.abs() / self.peak_torque_nm).min(1.0);
        let lw = (w / self.max_speed_rad_per_s).min(1.0);
        (self.base_efficiency - 0.06 * (1.0 - lt) - 0.03 * lw).clamp(self.min_efficiency, self.max_efficiency)
    }

    /// The motor and inverter at shaft speed `speed` for a torque request.
    pub fn step(&self, torque_request_nm: f64, speed_rad_per_s: f64) -> Operating {
        let w = speed_rad_per_s.clamp(0.0, self.max_speed_rad_per_s);
        let generating = torque_request_nm < 0.0;
        let limit = self.torque_limit_nm(w, generating);
        let t = if generating { torque_request_nm.max(-limit) } else { torque_request_nm.min(limit) };
        let p_mech = t * w;
        let mut eta = match &self.map {
            Some(m) => m.lookup(w, t).clamp(self.min_efficiency, self.max_efficiency),
            None => self.analytical_efficiency(t, w),
        };
        if generating && let Some(e) = self.regen_efficiency {
            eta = e;
        }
        let unmet = if generating { 0.0 } else { (torque_request_nm - t) * w };
        let (dc, motor_loss, inverter_loss) = if p_mech > 0.0 {
            let p_elec = p_mech / eta;
            let p_dc = p_elec / self.inverter_efficiency;
            (p_dc, p_elec - p_mech, p_dc - p_elec)
        } else {
            // Generating (or no shaft power): the native motor slot's rule.
            // The motor loses (1 - η) of the shaft power, the inverter
            // passes η_inv of the rest to the bus and loses the remainder.
            let fed_back_w = -p_mech * eta * self.inverter_efficiency;
            let inverter_loss = fed_back_w * (1.0 - self.inverter_efficiency) / self.inverter_efficiency;
            (-fed_back_w, -p_mech * (1.0 - eta), inverter_loss)
        };
        Operating {
            torque_nm: t,
            efficiency: eta,
            dc_power_w: dc,
            motor_loss_w: motor_loss,
            inverter_loss_w: inverter_loss,
            max_motoring_torque_nm: self.torque_limit_nm(w, false),
            max_generating_torque_nm: self.torque_limit_nm(w, true),
            shaft_power_w: p_mech,
            unmet_shaft_power_w: unmet,
        }
    }
}

impl EfficiencyMap {
    /// The map over `speeds_rad_per_s` × `torques_nm` (each at least 2
    /// finite, strictly increasing points; one value per grid point).
    pub fn new(speeds_rad_per_s: Vec<f64>, torques_nm: Vec<f64>, efficiency: Vec<f64>) -> Result<Self, String> {
        let axis = |name: &str, unit: &str, points| vehron_guest::TableAxis { name: name.into(), unit: unit.into(), points };
        let axes = vec![axis("speed", "rad/s", speeds_rad_per_s), axis("torque", "N*m", torques_nm)];
        vehron_guest::Table::new("efficiency_map", axes, efficiency).map(Self)
    }

    /// Bilinear interpolation, clamped to the grid's edges. Torque is
    /// looked up by magnitude unless the map itself has negative torques
    /// (the native rule).
    pub fn lookup(&self, speed_rad_per_s: f64, torque_nm: f64) -> f64 {
        let t = if self.0.axes()[1].points[0] >= 0.0 { torque_nm.abs() } else { torque_nm };
        self.0.at2(speed_rad_per_s, t)
    }
}
