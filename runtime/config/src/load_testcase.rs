//! Reading a testcase file into a validated [`TestcaseConfig`].

use crate::choice::{ChargingMode, RouteMode};
use crate::cycle::{parse_cycle, DriveCycle};
use crate::diag::{ConfigError, Diagnostic, Diags};
use crate::files::{FileSource, InputFile};
use crate::load_vehicle::read_section;
use crate::load_vehicle::VehicleConfig;
use crate::schema::{compact, MapView};
use crate::testcase::*;
use crate::yaml::Limits;
use serde_json::{json, Value as Json};
use std::path::Path;

pub use crate::defaults::{DEFAULT_MAX_DURATION_S, RANGE_TEST_MAX_DURATION_S};

#[derive(Debug, Clone, PartialEq)]
pub struct TestcaseConfig {
    pub identity: Identity,
    pub environment: Environment,
    pub route: Route,
    pub payload: Payload,
    pub simulation: Simulation,
    pub rates: RateDivisors,
    pub charging: ChargingUse,
    pub cycle: Option<DriveCycle>,
    pub inputs: Vec<InputFile>,
    pub warnings: Vec<Diagnostic>,
}

pub const TESTCASE_SECTIONS: &[&str] = &["testcase", "environment", "route", "payload", "simulation", "charging"];
const VEHICLE_ONLY: &[&str] = &["vehicle", "battery", "motor", "tyre", "hvac", "aux_loads", "road_load"];

impl TestcaseConfig {
    /// The run's time limit (resolved at load).
    pub fn max_duration_s(&self) -> f64 {
        self.simulation.max_duration_s
    }

    pub fn is_drive_cycle(&self) -> bool {
        self.route.mode == RouteMode::DriveCycle
    }

    /// Whether the vehicle is plugged into AC during the window.
    pub fn charges_ac(&self) -> bool {
        self.charging.enabled && self.charging.mode == ChargingMode::Ac
    }

    /// Whether the vehicle is plugged into a DC fast charger during the window.
    pub fn charges_dc(&self) -> bool {
        self.charging.enabled && self.charging.mode == ChargingMode::Dc
    }

    /// The charging target SoC this testcase gives `vehicle`: its own, else
    /// a default from the vehicle's battery.
    pub fn target_soc(&self, vehicle: &VehicleConfig) -> f64 {
        crate::defaults::target_soc(self.charging.target_soc, &vehicle.battery)
    }

    /// Testcase payload mass added to the vehicle, kg.
    pub fn payload_kg(&self) -> f64 {
        f64::from(self.payload.passengers) * self.payload.passenger_mass_kg + self.payload.cargo_kg
    }

    /// Every field with its default filled, as written to
    /// `testcase_resolved.yaml`: the charging target SoC defaults from the
    /// vehicle the testcase runs with, so the package states that number.
    pub fn resolved_json_for(&self, vehicle: &VehicleConfig) -> Json {
        let mut json = self.resolved_json();
        json["charging"]["target_soc"] = json!(self.target_soc(vehicle));
        json
    }

    /// The fields of [`TestcaseConfig::resolved_json`] that name a file
    /// this testcase read (see [`VehicleConfig::file_fields`]).
    pub fn file_fields(&self) -> Vec<crate::emit::FileField> {
        let cycle = crate::emit::FileField { section: "route", key: "drive_cycle_file", role: "drive_cycle" };
        self.cycle.iter().map(|_| cycle).collect()
    }

    /// [`TestcaseConfig::resolved_json_for`] without a vehicle:
    /// `charging.target_soc` stays `null` unless the file gives it.
    pub fn resolved_json(&self) -> Json {
        let mut sim = self.simulation.to_json();
        if let Json::Object(m) = &mut sim {
            m.insert("rate_divisors".into(), self.rates.to_json());
        }
        json!({
            "testcase": self.identity.to_json(),
            "environment": self.environment.to_json(),
            "route": self.route.to_json(),
            "payload": self.payload.to_json(),
            "simulation": sim,
            "charging": self.charging.to_json(),
        })
    }
}

pub fn load_testcase(path: &Path, files: &dyn FileSource) -> Result<TestcaseConfig, ConfigError> {
    let display = path.display().to_string();
    let bytes = crate::read_config_file(path, &display)?;
    let base = path.parent().unwrap_or(Path::new("."));
    parse_testcase(&bytes, &display, base, files)
}

pub fn parse_testcase(bytes: &[u8], display: &str, base_dir: &Path, files: &dyn FileSource) -> Result<TestcaseConfig, ConfigError> {
    let root = crate::parse_root(bytes, display, Limits::default())?;
    parse_testcase_tree(&root, bytes, display, base_dir, files)
}

/// [`parse_testcase`] of a tree parsed already and perhaps edited (see
/// [`parse_vehicle_tree`](crate::parse_vehicle_tree)).
pub fn parse_testcase_tree(root: &crate::yaml::Node, bytes: &[u8], display: &str, base_dir: &Path, files: &dyn FileSource) -> Result<TestcaseConfig, ConfigError> {
    let mut d = Diags::new(display);
    crate::check_file_kind(root, &mut d, "testcase", TESTCASE_SECTIONS, VEHICLE_ONLY, "--vehicle")?;
    let mut top = MapView::new(Some(root), "", &mut d);
    let identity = read_section(&mut top, &mut d, "testcase", true, Identity::read_fields, Identity::KEYS, &[]);
    let environment = read_section(&mut top, &mut d, "environment", false, Environment::read_fields, Environment::KEYS, &[]);
    let mut route = read_section(&mut top, &mut d, "route", true, Route::read_fields, Route::KEYS, &[]);
    let payload = read_section(&mut top, &mut d, "payload", false, Payload::read_fields, Payload::KEYS, &[]);
    let mut sim_view = MapView::new(top.take("simulation"), "simulation", &mut d);
    let mut simulation = Simulation::read_fields(&mut sim_view, &mut d);
    let rates = {
        let mut v = MapView::new(sim_view.take("rate_divisors"), "simulation.rate_divisors", &mut d);
        let r = RateDivisors::read_fields(&mut v, &mut d);
        v.finish(&mut d, RateDivisors::KEYS, &[]);
        r
    };
    let mut sim_keys = Simulation::KEYS.to_vec();
    sim_keys.push("rate_divisors");
    sim_view.finish(&mut d, &sim_keys, &[]);
    let charging = read_section(&mut top, &mut d, "charging", false, ChargingUse::read_fields, ChargingUse::KEYS, &[]);
    top.finish(&mut d, TESTCASE_SECTIONS, OUTPUTS_INERT);

    let mut inputs = vec![crate::named_input("testcase", display, bytes, files)];
    let route_node = crate::section_node(root, "route");
    let rpos = |k: &str| crate::key_pos(route_node, k);
    let cycle = check_route(&route, &mut d, &rpos, files, base_dir, &mut inputs);
    check_windows(&simulation, &charging, &mut d, root);
    check_air(&environment, &mut d, crate::section_node(root, "environment"));
    let warnings = d.finish()?;
    crate::defaults::resolve_testcase(&mut route, &mut simulation);
    let mut environment = environment;
    crate::defaults::resolve_environment(&mut environment);
    Ok(TestcaseConfig { identity, environment, route, payload, simulation, rates, charging, cycle, inputs, warnings })
}

fn check_route(route: &Route, d: &mut Diags, rpos: &dyn Fn(&str) -> Option<crate::yaml::Pos>, files: &dyn FileSource, base_dir: &Path, inputs: &mut Vec<InputFile>) -> Option<DriveCycle> {
    if route.mode == RouteMode::Parametric {
        if route.distance_km.is_none() {
            d.error(rpos("mode"), "route.distance_km", "required for a parametric route", Some("add `distance_km: 25` (the run stops there)".into()));
        }
        if route.target_speed_kmh == 0.0 {
            d.warn(rpos("target_speed_kmh"), "route.target_speed_kmh", "is 0: the vehicle stands still until max_duration_s", None);
        }
        if route.range_test || route.repeat.is_some() {
            d.error(rpos("mode"), "route.mode", "`range_test` and `repeat` need `mode: drive_cycle`", None);
        }
        if route.drive_cycle_file.is_some() {
            d.warn(rpos("drive_cycle_file"), "route.drive_cycle_file", "ignored because route.mode is `parametric`", Some("set `mode: drive_cycle` to use it".into()));
        }
        return None;
    }
    if route.repeat.is_some() && route.distance_km.is_some() {
        d.error(rpos("repeat"), "route.repeat", "give either `repeat` or `distance_km`, not both", Some("distance_km repeats the cycle until the distance is reached".into()));
    }
    if route.range_test && (route.repeat.is_some() || route.distance_km.is_some()) {
        d.error(rpos("range_test"), "route.range_test", "a range test repeats the cycle until soc_min; remove `repeat` and `distance_km`", None);
    }
    let Some(path) = &route.drive_cycle_file else {
        d.error(rpos("mode"), "route.drive_cycle_file", "required when mode is `drive_cycle`", Some("name a CSV (time_s,speed_kmh) or a packaged cycle such as `wltc_class3b.csv`".into()));
        return None;
    };
    let reference = crate::Reference {
        files,
        base_dir,
        kind: "drive_cycle",
        role: "drive_cycle".into(),
        pos: rpos("drive_cycle_file"),
        yaml_path: "route.drive_cycle_file",
        hint: "relative paths are resolved against the testcase file's folder; `vehron list-examples` shows the packaged cycles",
    };
    let name = Path::new(path).file_stem().map_or(path.clone(), |s| s.to_string_lossy().into_owned());
    reference.read_parsed(path, d, inputs, |text, display| parse_cycle(text, display, &name))
}

/// Density and pressure are two ways to state the same thing: one only.
fn check_air(env: &Environment, d: &mut Diags, node: Option<&crate::yaml::Node>) {
    // A given density is finite here (derived ones read as NaN).
    if env.pressure_kpa.is_some() && !env.air_density_kg_m3.is_nan() {
        let hint = "keep pressure_kpa (density follows from it and ambient_temp_c) or air_density_kg_m3, not both";
        d.error(crate::key_pos(node, "pressure_kpa"), "environment.pressure_kpa", "cannot be given together with air_density_kg_m3", Some(hint.into()));
    }
}

fn check_windows(sim: &Simulation, ch: &ChargingUse, d: &mut Diags, root: &crate::yaml::Node) {
    let sim_node = crate::section_node(root, "simulation");
    if sim.external_charging_power_kw > 0.0 && sim.external_charging_end_s <= sim.external_charging_start_s {
        d.error(
            crate::key_pos(sim_node, "external_charging_end_s"),
            "simulation.external_charging_end_s",
            format!("must be after external_charging_start_s ({} s)", compact(sim.external_charging_start_s)),
            None,
        );
    }
    let ch_node = crate::section_node(root, "charging");
    if ch.enabled && ch.mode == ChargingMode::Ac && ch.end_s <= ch.start_s {
        d.error(
            crate::key_pos(ch_node, "end_s"),
            "charging.end_s",
            format!("must be after start_s ({} s), found {}", compact(ch.start_s), compact(ch.end_s)),
            Some("the plug-in window is start_s..end_s".into()),
        );
    }
    if ch.enabled && ch.mode == ChargingMode::None {
        d.warn(crate::key_pos(ch_node, "enabled"), "charging.enabled", "is true but mode is `none`: no charging happens", Some("set `mode: ac`".into()));
    }
    if ch.enabled && ch.mode == ChargingMode::Ac && sim.external_charging_power_kw > 0.0 {
        d.error(crate::key_pos(sim_node, "external_charging_power_kw"), "simulation.external_charging_power_kw", "cannot be combined with AC charging in the same run", None);
    }
}
