//! Problems only a vehicle and a testcase together reveal, such as a
//! vehicle time constant shorter than the window the testcase steps it
//! over. Each file loads on its own first; the pair is checked when a run
//! is planned, and the error still points at the vehicle file's line: the
//! key is found again in the YAML the vehicle was loaded from (kept in
//! [`VehicleConfig::inputs`]), so loading carries no position tables.

use crate::diag::{ConfigError, Diags};
use crate::files::InputFile;
use crate::load_testcase::TestcaseConfig;
use crate::load_vehicle::VehicleConfig;
use crate::yaml::{Node, Pos};

/// Collects located errors against one loaded file of the pair (the
/// vehicle's, or the testcase's).
pub struct PairCheck<'v> {
    inputs: &'v [InputFile],
    /// The role of the file the errors point into (`vehicle`, `testcase`).
    role: &'static str,
    /// The file's YAML tree, parsed again on the first error only.
    root: Option<Option<Node>>,
    d: Diags,
}

impl<'v> PairCheck<'v> {
    /// Errors against the vehicle file.
    pub fn new(vehicle: &'v VehicleConfig) -> Self {
        Self::of(&vehicle.inputs, "vehicle", "vehicle")
    }

    /// Errors against the testcase file.
    pub fn for_testcase(testcase: &'v TestcaseConfig) -> Self {
        Self::of(&testcase.inputs, "testcase", "the testcase")
    }

    fn of(inputs: &'v [InputFile], role: &'static str, unnamed: &str) -> Self {
        let file = inputs.iter().find(|f| f.role == role).map_or_else(|| unnamed.to_string(), |f| f.display.clone());
        Self { inputs, role, root: None, d: Diags::new(file) }
    }

    /// Records an error at `section.key` of the file: the key's position
    /// when the file sets it, else the section's, else none.
    pub fn error(&mut self, section: &str, key: &str, message: impl Into<String>, hint: Option<String>) {
        let pos = self.locate(&[section, key]).or_else(|| self.locate(&[section]));
        self.d.error(pos, &format!("{section}.{key}"), message, hint);
    }

    /// Records an error at the value of the key `path` names (any depth),
    /// positioned only when the file sets that key.
    pub fn error_at_value(&mut self, path: &[&str], message: impl Into<String>, hint: Option<String>) {
        let pos = self.tree().and_then(|root| crate::entry(root, path)).map(|(_, value)| value.pos);
        self.d.error(pos, &path.join("."), message, hint);
    }

    /// `Err` with every recorded error, in the usual located form.
    pub fn finish(self) -> Result<(), ConfigError> {
        self.d.finish().map(|_| ())
    }

    /// The recorded errors as one message, for a caller that refuses the
    /// pair after recording at least one.
    pub fn into_message(self) -> String {
        self.finish().map_or_else(|e| e.to_string(), |_| String::new())
    }

    fn locate(&mut self, path: &[&str]) -> Option<Pos> {
        crate::entry(self.tree()?, path).map(|(key_pos, _)| key_pos)
    }

    fn tree(&mut self) -> Option<&Node> {
        let (inputs, role) = (self.inputs, self.role);
        self.root.get_or_insert_with(|| crate::reparse(inputs.iter().find(|f| f.role == role)?)).as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::files::Filesystem;
    use std::path::Path;

    const CAR: &str = "vehicle:\n  name: c\n  mass_kg: 1500\n  frontal_area_m2: 2.2\n  drag_coefficient: 0.3\n  wheel_radius_m: 0.3\nbattery:\n  capacity_kwh: 50\n  nominal_voltage_v: 400\n  internal_resistance_ohm: 0.1\nmotor:\n  peak_power_kw: 100\n  peak_torque_nm: 250\n  max_speed_rpm: 12000\nthermal:\n  coolant_tau_s: 4\n";

    #[test]
    fn errors_point_at_the_key_or_its_section() {
        let v = crate::parse_vehicle(CAR.as_bytes(), "car.yaml", Path::new(""), &Filesystem { packaged: None }).unwrap();
        let mut p = PairCheck::new(&v);
        p.error("thermal", "coolant_tau_s", "too short", Some("raise it".into()));
        p.error("thermal", "motor_tau_s", "also short", None);
        p.error("hvac", "control_tau_s", "no section", None);
        let text = p.finish().unwrap_err().to_string();
        assert!(text.starts_with("error: car.yaml:16:3: thermal.coolant_tau_s: too short\n  hint: raise it\n"), "{text}");
        assert!(text.contains("error: car.yaml:15:1: thermal.motor_tau_s: also short"), "{text}");
        assert!(text.contains("error: car.yaml: hvac.control_tau_s: no section"), "{text}");
    }

    #[test]
    fn nothing_recorded_is_ok() {
        let v = crate::parse_vehicle(CAR.as_bytes(), "car.yaml", Path::new(""), &Filesystem { packaged: None }).unwrap();
        assert!(PairCheck::new(&v).finish().is_ok());
    }
}
