//! The state bus: one typed record shared by every module. Modules read
//! what they need and write their outputs back; fields hold their last
//! value between a slow module's steps (zero-order hold).

/// What the charger is doing (a fixed set, so the bus stays `Copy`).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChargeState {
    #[default]
    Idle,
    /// Legacy constant-power charging window.
    Cp,
    AcCp,
    AcCv,
    Done,
    Fault,
    DcCp,
    DcCv,
}

impl ChargeState {
    pub fn as_str(self) -> &'static str {
        match self {
            ChargeState::Idle => "IDLE",
            ChargeState::Cp => "CP",
            ChargeState::AcCp => "AC_CP",
            ChargeState::AcCv => "AC_CV",
            ChargeState::Done => "DONE",
            ChargeState::Fault => "FAULT",
            ChargeState::DcCp => "DC_CP",
            ChargeState::DcCv => "DC_CV",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum ChargerMode {
    #[default]
    None,
    ConstantPower,
    Ac,
    Dc,
}

impl ChargerMode {
    pub fn as_str(self) -> &'static str {
        match self {
            ChargerMode::None => "none",
            ChargerMode::ConstantPower => "constant_power",
            ChargerMode::Ac => "ac",
            ChargerMode::Dc => "dc",
        }
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum HvacMode {
    #[default]
    Off,
    Cooling,
    Heating,
}

impl HvacMode {
    pub fn as_str(self) -> &'static str {
        match self {
            HvacMode::Off => "off",
            HvacMode::Cooling => "cooling",
            HvacMode::Heating => "heating",
        }
    }

    /// The mode implied by the heat a system adds to the cabin.
    #[inline]
    pub fn from_thermal_power(q_w: f64) -> Self {
        if q_w > 0.0 {
            HvacMode::Heating
        } else if q_w < 0.0 {
            HvacMode::Cooling
        } else {
            HvacMode::Off
        }
    }
}

/// Every signal exchanged between modules, in SI units. Signs: power
/// into the battery is negative current; `p_regen_w` is positive when
/// energy is recovered; `wheel_power_w` is negative while braking.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Bus {
    // motion
    pub v_ms: f64,
    pub a_ms2: f64,
    pub distance_m: f64,
    pub grade_rad: f64,
    pub target_v_ms: f64,
    pub throttle: f64,
    pub brake: f64,
    // road load at the wheel
    pub f_aero_n: f64,
    pub f_roll_n: f64,
    pub f_grade_n: f64,
    pub f_inertia_n: f64,
    pub wheel_torque_nm: f64,
    pub wheel_power_w: f64,
    // drivetrain
    pub motor_torque_nm: f64,
    pub motor_speed_rads: f64,
    pub motor_efficiency: f64,
    pub motor_torque_limit_nm: f64,
    pub motor_loss_w: f64,
    pub inverter_efficiency: f64,
    /// Wheel traction the motor envelope could not supply.
    pub traction_short_w: f64,
    // electrical loads (DC bus)
    pub p_drive_w: f64,
    pub p_regen_w: f64,
    pub p_friction_brake_w: f64,
    pub p_hvac_w: f64,
    pub q_hvac_w: f64,
    pub hvac_mode: HvacMode,
    pub p_aux_w: f64,
    // charging
    pub p_external_charge_w: f64,
    pub charger_input_power_w: f64,
    pub is_plugged_in: bool,
    pub charger_mode: ChargerMode,
    pub charge_state: ChargeState,
    // battery
    pub soc: f64,
    pub v_batt_v: f64,
    pub i_batt_a: f64,
    pub p_batt_w: f64,
    pub v_ocv_v: f64,
    pub p_batt_loss_w: f64,
    // temperatures
    pub t_batt_k: f64,
    pub t_motor_k: f64,
    pub t_coolant_k: f64,
    pub t_cabin_k: f64,
    pub t_ambient_k: f64,
    /// DC power the pack's heater or cooler draws (`thermal.battery_model:
    /// lumped` with conditioning).
    pub p_batt_conditioning_w: f64,
}

impl Bus {
    /// Net power the loads ask of the battery terminals (+ discharge).
    #[inline]
    pub fn net_battery_demand_w(&self) -> f64 {
        self.p_drive_w + self.p_hvac_w + self.p_aux_w + self.p_batt_conditioning_w - self.p_regen_w - self.p_external_charge_w
    }
}
