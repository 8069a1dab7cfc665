//! Reading a vehicle file into a validated [`VehicleConfig`].

use crate::choice::{BatteryKind, HvacKind, MotorKind, RoadLoadKind};
use crate::diag::{ConfigError, Diagnostic, Diags};
use crate::files::{FileSource, InputFile};
use crate::motor_map::{parse_motor_map, MotorMap};
use crate::schema::{compact, MapView};
use crate::vehicle::*;
use crate::yaml::{Limits, Node};
use serde_json::{json, Value as Json};
use std::path::Path;

/// Which battery model fills the slot.
#[derive(Debug, Clone, PartialEq)]
pub enum BatteryChoice {
    Rint,
    Ecm2Rc,
    /// A component; its bytes are in `VehicleConfig::inputs`.
    Wasm(WasmRef),
}

#[derive(Debug, Clone, PartialEq)]
pub enum HvacChoice {
    CabinLoad,
    /// The native cabin with COPs that follow the ambient temperature.
    HeatPump,
    Wasm(WasmRef),
}

/// Which model fills the traction-motor slot.
#[derive(Debug, Clone, PartialEq)]
pub enum MotorChoice {
    Analytical,
    /// The map is in `VehicleConfig::motor_map`.
    EfficiencyMap,
    Wasm(WasmRef),
}

/// A component named by the vehicle file.
#[derive(Debug, Clone, PartialEq)]
pub struct WasmRef {
    /// The component file as resolved (or `packaged:<name>`).
    pub display: String,
    /// Where the vehicle file names it: `file:line:col: slot.key`, so a
    /// component refused at load is traced to the YAML line.
    pub named_at: String,
}

/// A loaded, checked vehicle.
#[derive(Debug, Clone, PartialEq)]
pub struct VehicleConfig {
    pub body: Body,
    pub battery: Battery,
    pub motor: Motor,
    pub tyre: Tyre,
    pub road_load: RoadLoad,
    pub hvac: Hvac,
    pub charging: Charging,
    pub aux_loads: AuxLoads,
    pub thermal: Thermal,
    pub battery_choice: BatteryChoice,
    pub hvac_choice: HvacChoice,
    pub motor_choice: MotorChoice,
    pub motor_map: Option<MotorMap>,
    /// `charging.dc_curve_file`, read.
    pub dc_curve: Option<crate::DcCurve>,
    /// `trusted_signers:`: when not empty, every wasm model must be signed
    /// by one of these keys.
    pub trusted_signers: Vec<vehron_signing::PublicKey>,
    /// The YAML itself first, then every file it referenced.
    pub inputs: Vec<InputFile>,
    pub warnings: Vec<Diagnostic>,
}

pub const VEHICLE_SECTIONS: &[&str] = &["vehicle", "battery", "motor", "tyre", "hvac", "charging", "aux_loads", "thermal", "road_load", crate::trust::TRUSTED_SIGNERS];
const TESTCASE_ONLY: &[&str] = &["testcase", "route", "environment", "payload", "simulation", "outputs"];

impl VehicleConfig {
    /// Every field with its default filled, as written to `vehicle_resolved.yaml`.
    pub fn resolved_json(&self) -> Json {
        let mut resolved = json!({
            "vehicle": self.body.to_json(),
            "battery": self.battery.to_json(),
            "motor": self.motor.to_json(),
            "tyre": self.tyre.to_json(),
            "hvac": self.hvac.to_json(),
            "charging": self.charging.to_json(),
            "aux_loads": self.aux_loads.to_json(),
            "thermal": self.thermal.to_json(),
            "road_load": self.road_load.to_json(),
        });
        // Only when given, so a vehicle without it resolves as before.
        if !self.trusted_signers.is_empty() {
            resolved[crate::trust::TRUSTED_SIGNERS] = self.trusted_signers.iter().map(|k| k.to_text()).collect();
        }
        resolved
    }

    /// The fields of [`VehicleConfig::resolved_json`] that name a file this
    /// vehicle read, with the role it was recorded under. Parameter tables
    /// are absent: the resolved file carries them inline.
    pub fn file_fields(&self) -> Vec<crate::emit::FileField> {
        use crate::emit::FileField;
        // A component is named by `wasm_file`, or VEHRON's `external_module_path`.
        let wasm_key = |model: &str| if model == "wasm" { "wasm_file" } else { "external_module_path" };
        let mut out = Vec::new();
        if matches!(self.battery_choice, BatteryChoice::Wasm(_)) {
            out.push(FileField { section: "battery", key: wasm_key(&self.battery.model), role: "battery_model" });
        }
        if matches!(self.hvac_choice, HvacChoice::Wasm(_)) {
            out.push(FileField { section: "hvac", key: wasm_key(&self.hvac.model), role: "hvac_model" });
        }
        if matches!(self.motor_choice, MotorChoice::Wasm(_)) {
            out.push(FileField { section: "motor", key: "wasm_file", role: "motor_model" });
        }
        if self.motor_map.is_some() {
            out.push(FileField { section: "motor", key: "map_file", role: "motor_map" });
        }
        if self.dc_curve.is_some() {
            out.push(FileField { section: "charging", key: "dc_curve_file", role: "dc_curve" });
        }
        out
    }

    /// Total mass of the vehicle without testcase payload, kg.
    pub fn mass_kg(&self) -> f64 {
        self.body.mass_kg + self.body.payload_kg
    }

    pub fn wasm_bytes(&self, role: &str) -> Option<&[u8]> {
        self.inputs.iter().find(|f| f.role == role).map(|f| f.bytes.as_slice())
    }
}

/// Reads a vehicle file from disk.
pub fn load_vehicle(path: &Path, files: &dyn FileSource) -> Result<VehicleConfig, ConfigError> {
    let display = path.display().to_string();
    let bytes = crate::read_config_file(path, &display)?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_vehicle(&bytes, &display, base, files)
}

pub fn parse_vehicle(bytes: &[u8], display: &str, base_dir: &Path, files: &dyn FileSource) -> Result<VehicleConfig, ConfigError> {
    let root = crate::parse_root(bytes, display, Limits::default())?;
    parse_vehicle_tree(&root, bytes, display, base_dir, files)
}

/// [`parse_vehicle`] of a tree parsed already (by
/// [`parse_config_tree`](crate::parse_config_tree)) and perhaps edited:
/// a sweep parses each base file once and loads every case from a copy of
/// the tree with the case's values set, through these same checks.
/// `bytes` are recorded as the vehicle file's input.
pub fn parse_vehicle_tree(root: &Node, bytes: &[u8], display: &str, base_dir: &Path, files: &dyn FileSource) -> Result<VehicleConfig, ConfigError> {
    let mut d = Diags::new(display);
    crate::check_file_kind(root, &mut d, "vehicle", VEHICLE_SECTIONS, TESTCASE_ONLY, "--testcase")?;
    let mut top = MapView::new(Some(root), "", &mut d);

    let body = read_section(&mut top, &mut d, "vehicle", true, Body::read_fields, Body::KEYS, &[]);
    let battery = read_section(&mut top, &mut d, "battery", true, Battery::read_fields, Battery::KEYS, &[]);
    let motor = read_section(&mut top, &mut d, "motor", true, Motor::read_fields, Motor::KEYS, &[]);
    let tyre = read_section(&mut top, &mut d, "tyre", false, Tyre::read_fields, Tyre::KEYS, &[]);
    let hvac = read_section(&mut top, &mut d, "hvac", false, Hvac::read_fields, Hvac::KEYS, HVAC_INERT);
    let charging = read_section(&mut top, &mut d, "charging", false, Charging::read_fields, Charging::KEYS, &[]);
    let aux_loads = read_section(&mut top, &mut d, "aux_loads", false, AuxLoads::read_fields, AuxLoads::KEYS, &[]);
    let thermal = read_section(&mut top, &mut d, "thermal", false, Thermal::read_fields, Thermal::KEYS, THERMAL_INERT);
    let road_load = read_section(&mut top, &mut d, "road_load", false, RoadLoad::read_fields, RoadLoad::KEYS, &[]);
    let trusted_signers = crate::trust::read_trusted_signers(&mut top, &mut d);
    top.finish(&mut d, VEHICLE_SECTIONS, SECTION_INERT);

    let sect = |name: &str| crate::section_node(root, name);
    if thermal.battery_model == BatteryThermalKind::Trend {
        warn_present(&mut d, sect("battery"), "battery", BATTERY_INERT_FIELDS);
    }
    warn_present(&mut d, sect("charging"), "charging", CHARGING_INERT_FIELDS);

    let mut inputs = vec![crate::named_input("vehicle", display, bytes, files)];
    let (mut battery, mut motor, mut charging) = (battery, motor, charging);
    check_battery(&mut battery, &mut d, sect("battery"));
    check_road_load(&road_load, &mut d, sect("road_load"));
    crate::battery_checks::check_pack_thermal(&thermal, &mut d, sect("thermal"));
    // Parameters first: the slot choice warns about them on a native model.
    let tables = crate::params::ParamFiles { files, base_dir };
    let mut hvac = hvac;
    battery.params = crate::params::read_params(&mut d, sect("battery"), "battery", &tables, &mut inputs);
    crate::battery_checks::check_native_tables(&battery, &mut d, sect("battery"));
    // A native pack reads its tables from `params` (checked just above).
    let native_pack = matches!(battery.model, BatteryKind::Rint | BatteryKind::Ecm2Rc);
    let battery_wasm_params = if native_pack { &[][..] } else { &battery.params[..] };
    hvac.params = crate::params::read_params(&mut d, sect("hvac"), "hvac", &tables, &mut inputs);
    motor.params = crate::params::read_params(&mut d, sect("motor"), "motor", &tables, &mut inputs);
    let battery_choice = slot_choice(&mut d, files, base_dir, sect("battery"), "battery", &battery.model, &battery.wasm_file, &battery.external_module_path, battery_wasm_params, &mut inputs);
    let hvac_choice = slot_choice(&mut d, files, base_dir, sect("hvac"), "hvac", &hvac.model, &hvac.wasm_file, &hvac.external_module_path, &hvac.params, &mut inputs);
    let motor_choice = slot_choice(&mut d, files, base_dir, sect("motor"), "motor", &motor.model, &motor.wasm_file, &None, &motor.params, &mut inputs);
    let is_wasm = |c: &Option<Option<WasmRef>>| matches!(c, Some(Some(_)));
    crate::trust::check_pin(&mut d, sect("battery"), "battery", &battery.model, is_wasm(&battery_choice), &mut battery.wasm_sha256, &inputs);
    crate::trust::check_pin(&mut d, sect("hvac"), "hvac", &hvac.model, is_wasm(&hvac_choice), &mut hvac.wasm_sha256, &inputs);
    crate::trust::check_pin(&mut d, sect("motor"), "motor", &motor.model, is_wasm(&motor_choice), &mut motor.wasm_sha256, &inputs);
    let battery_choice = battery_choice.map(|w| match w {
        Some(w) => BatteryChoice::Wasm(w),
        None if battery.model == BatteryKind::Ecm2Rc => BatteryChoice::Ecm2Rc,
        None => BatteryChoice::Rint,
    });
    let hvac_choice = hvac_choice.map(|w| match w {
        Some(w) => HvacChoice::Wasm(w),
        None if hvac.model == HvacKind::HeatPump => HvacChoice::HeatPump,
        None => HvacChoice::CabinLoad,
    });
    let motor_choice = motor_choice.map(|w| match w {
        Some(w) => MotorChoice::Wasm(w),
        None if motor.model == MotorKind::EfficiencyMap => MotorChoice::EfficiencyMap,
        None => MotorChoice::Analytical,
    });
    let motor_map = check_motor(&motor, &mut d, sect("motor"), files, base_dir, &mut inputs);
    crate::thermo_check::check_derate(&motor, &mut d, sect("motor"));
    crate::thermo_check::check_heat_pump_keys(&hvac, &mut d, sect("hvac"));
    let dc_curve = crate::dc_curve::read_dc_curve(charging.dc_curve_file.as_deref(), &mut d, sect("charging"), files, base_dir, &mut inputs);
    if let (Some(lo), Some(hi)) = (charging.temp_min_charge_c, charging.temp_max_charge_c) {
        if lo >= hi {
            let pos = crate::key_pos(sect("charging"), "temp_max_charge_c");
            d.error(pos, "charging.temp_max_charge_c", format!("must be greater than temp_min_charge_c ({} °C), found {}", compact(lo), compact(hi)), None);
        }
    }

    let warnings = d.finish()?;
    crate::defaults::resolve_vehicle(&mut battery, &mut motor, &mut charging, thermal.battery_model);
    Ok(VehicleConfig {
        body,
        battery,
        motor,
        tyre,
        road_load,
        hvac,
        charging,
        aux_loads,
        thermal,
        battery_choice: battery_choice.expect("errors returned above"),
        hvac_choice: hvac_choice.expect("errors returned above"),
        motor_choice: motor_choice.expect("errors returned above"),
        motor_map,
        dc_curve,
        trusted_signers,
        inputs,
        warnings,
    })
}

/// Reads one section through its generated reader and reports leftovers.
pub(crate) fn read_section<T>(top: &mut MapView<'_>, d: &mut Diags, name: &str, required: bool, read: fn(&mut MapView<'_>, &mut Diags) -> T, keys: &[&'static str], inert: &[(&str, &str)]) -> T {
    let node = top.take(name);
    if node.is_none() && required {
        let hint = match crate::diag::did_you_mean(name, top.unused_keys()) {
            Some(k) => format!("`{k}:` looks like a misspelling of `{name}:`"),
            None => format!("add a `{name}:` mapping"),
        };
        d.error(top.pos, name, format!("required section `{name}:` is missing"), Some(hint));
        // Its required keys are missing too, but saying so for each one
        // would bury the one real error; read the defaults silently.
        let mut quiet = Diags::new(d.file.clone());
        let mut view = MapView::new(None, name, &mut quiet);
        return read(&mut view, &mut quiet);
    }
    let mut view = MapView::new(node, name, d);
    let value = read(&mut view, d);
    view.finish(d, keys, inert);
    value
}

fn warn_present(d: &mut Diags, node: Option<&Node>, section: &str, fields: &[(&str, &str)]) {
    for (key, why) in fields {
        if let Some(pos) = crate::key_pos(node, key) {
            d.warn(Some(pos), &format!("{section}.{key}"), "has no effect", Some(why.to_string()));
        }
    }
}

fn check_battery(b: &mut Battery, d: &mut Diags, node: Option<&Node>) {
    let pos = |k| crate::key_pos(node, k);
    if b.soc_min >= b.soc_max {
        d.error(
            pos("soc_max").or(pos("soc_min")),
            "battery.soc_max",
            format!("must be greater than soc_min ({}), found {}", compact(b.soc_min), compact(b.soc_max)),
            Some("the usable window is soc_min < soc_max".into()),
        );
    } else if b.soc_init > b.soc_max || b.soc_init < b.soc_min {
        let clamped = b.soc_init.clamp(b.soc_min, b.soc_max);
        d.warn(
            pos("soc_init"),
            "battery.soc_init",
            format!("{} lies outside [soc_min, soc_max] = [{}, {}]; the run starts at {}", compact(b.soc_init), compact(b.soc_min), compact(b.soc_max), compact(clamped)),
            None,
        );
        b.soc_init = clamped;
    }
    if b.model != BatteryKind::Ecm2Rc {
        for key in ["r0_ohm", "r1_ohm", "c1_f", "r2_ohm", "c2_f", "ocv_empty_v", "ocv_full_v", "ocv_shape_gain"] {
            if key != "ocv_full_v" && pos(key).is_some() {
                d.warn(pos(key), &format!("battery.{key}"), format!("only affects the ecm_2rc model; this battery is `{}`", b.model), None);
            }
        }
    }
    // Given values only (derived ones are NaN here): the defaults keep
    // empty below full by construction.
    let (e, f) = (b.ocv_empty_v, b.ocv_full_v);
    {
        if e >= f {
            d.error(pos("ocv_full_v"), "battery.ocv_full_v", format!("must be greater than ocv_empty_v ({}), found {}", compact(e), compact(f)), None);
        }
    }
    crate::battery_checks::check_voltage_window(b, d, node);
}

/// The coastdown coefficients belong to the coastdown model: all three
/// are needed with it, and none may be given with steady_state (where
/// they would silently do nothing).
fn check_road_load(r: &RoadLoad, d: &mut Diags, node: Option<&Node>) {
    let given = [("f0_n", r.f0_n), ("f1_n_per_kmh", r.f1_n_per_kmh), ("f2_n_per_kmh2", r.f2_n_per_kmh2)];
    if r.model == RoadLoadKind::Coastdown {
        let missing: Vec<&str> = given.iter().filter(|(_, v)| v.is_none()).map(|(k, _)| *k).collect();
        if let Some(first) = missing.first() {
            let hint = "give f0_n, f1_n_per_kmh and f2_n_per_kmh2: the target road-load coefficients of F = f0 + f1 v + f2 v², v in km/h";
            d.error(crate::key_pos(node, "model"), &format!("road_load.{first}"), format!("required when model is `coastdown` (missing: {})", missing.join(", ")), Some(hint.into()));
        }
        return;
    }
    for (key, _) in given.iter().filter(|(_, v)| v.is_some()) {
        let hint = "set `model: coastdown` to use the coefficients, or remove them to keep Cd A and Crr";
        d.error(crate::key_pos(node, key), &format!("road_load.{key}"), "only applies to `model: coastdown`; this road load is `steady_state`", Some(hint.into()));
    }
}

#[allow(clippy::too_many_arguments)]
fn slot_choice(
    d: &mut Diags,
    files: &dyn FileSource,
    base_dir: &Path,
    node: Option<&Node>,
    slot: &str,
    model: &str,
    wasm_file: &Option<String>,
    external: &Option<String>,
    params: &[(String, crate::params::ParamValue)],
    inputs: &mut Vec<InputFile>,
) -> Option<Option<WasmRef>> {
    let pos = |k| crate::key_pos(node, k);
    let guide = "see docs/writing-a-model.md";
    let path = match model {
        "wasm" => match wasm_file {
            Some(p) => p.clone(),
            None => {
                d.error(pos("model"), &format!("{slot}.wasm_file"), "required when model is `wasm`", Some(format!("add `wasm_file: path/to/model.wasm`; {guide}")));
                return None;
            }
        },
        "external" => match external {
            Some(p) if p.ends_with(".wasm") => p.clone(),
            Some(p) => {
                d.error(
                    pos("external_module_path"),
                    &format!("{slot}.external_module_path"),
                    format!("`{}` is not a WebAssembly component", crate::diag::excerpt_n(p, 160)),
                    Some(format!("external models run as sandboxed .wasm components, not Python files: build the model for the `{slot}-model` world and set `model: wasm` and `wasm_file:`; {guide}")),
                );
                return None;
            }
            None => {
                d.error(pos("model"), &format!("{slot}.external_module_path"), "required when model is `external`", Some(format!("set `model: wasm` and `wasm_file:`; {guide}")));
                return None;
            }
        },
        _ => {
            if !params.is_empty() {
                d.warn(pos("params"), &format!("{slot}.params"), format!("only used by wasm models; this {slot} is `{model}`"), None);
            }
            if wasm_file.is_some() {
                d.warn(pos("wasm_file"), &format!("{slot}.wasm_file"), format!("ignored because {slot}.model is `{model}`"), Some("set `model: wasm` to use it".into()));
            }
            return Some(None);
        }
    };
    let key = if model == "wasm" { "wasm_file" } else { "external_module_path" };
    let yaml_path = format!("{slot}.{key}");
    let reference =
        crate::Reference { files, base_dir, kind: "wasm", role: format!("{slot}_model"), pos: pos(key), yaml_path: &yaml_path, hint: "relative paths are resolved against the vehicle file's folder" };
    let at = reference.read(&path, d, inputs)?;
    let input = &inputs[at];
    let at = pos(key).map_or(String::new(), |p| format!(":{}:{}", p.line, p.col));
    // The recorded path, so the model's entry in summary.json does not
    // change with where the study folder is.
    Some(Some(WasmRef { display: input.path.clone(), named_at: format!("{}{at}: {yaml_path}", d.file) }))
}

fn check_motor(m: &Motor, d: &mut Diags, node: Option<&Node>, files: &dyn FileSource, base_dir: &Path, inputs: &mut Vec<InputFile>) -> Option<MotorMap> {
    let pos = |k| crate::key_pos(node, k);
    if m.min_efficiency > m.max_efficiency {
        d.error(pos("max_efficiency"), "motor.max_efficiency", format!("must be >= min_efficiency ({}), found {}", compact(m.min_efficiency), compact(m.max_efficiency)), None);
    }
    match (m.model, &m.map_file) {
        (MotorKind::EfficiencyMap, None) => {
            d.error(pos("model"), "motor.map_file", "required when model is `efficiency_map`", Some("add `map_file: path/to/map.csv` (speed_rpm,torque_nm,efficiency)".into()));
            None
        }
        (MotorKind::EfficiencyMap, Some(path)) => {
            let reference = crate::Reference {
                files,
                base_dir,
                kind: "motor_map",
                role: "motor_map".into(),
                pos: pos("map_file"),
                yaml_path: "motor.map_file",
                hint: "relative paths are resolved against the vehicle file's folder",
            };
            reference.read_parsed(path, d, inputs, parse_motor_map)
        }
        (_, Some(_)) => {
            d.warn(pos("map_file"), "motor.map_file", format!("ignored because motor.model is `{}`", m.model), Some("set `model: efficiency_map` to use the map".into()));
            None
        }
        _ => None,
    }
}
