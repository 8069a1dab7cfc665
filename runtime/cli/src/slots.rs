//! The slot factory of the binary: native models, or WebAssembly
//! components through `vehron-wasm-host` when the vehicle says `wasm`.

use std::cell::OnceCell;
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::OnceLock;
use vehron_config::{BatteryChoice, HvacChoice, MotorChoice, VehicleConfig};
use vehron_core::slots::SlotLoadError;
use vehron_core::{BatteryModel, BatterySetup, HvacModel, HvacSetup, MotorModel, MotorSetup};
use vehron_engine::plan::{native_battery, native_hvac, native_motor, SlotFactory};
use vehron_wasm_host::{Host, LoadError, PublicKey};

/// Set by `--no-cache`: every host of this process runs without the
/// compiled-code cache.
static NO_CACHE: AtomicBool = AtomicBool::new(false);

pub fn disable_cache() {
    NO_CACHE.store(true, Ordering::Relaxed);
}

/// `--require-signed`: public keys every wasm model of this process's runs
/// must be signed by, besides the vehicle's own `trusted_signers:`.
static REQUIRED_SIGNERS: OnceLock<Vec<PublicKey>> = OnceLock::new();

/// Reads the `--require-signed` key files (once per process).
pub fn require_signed(files: &[std::path::PathBuf]) -> Result<(), crate::error::CliError> {
    let mut keys = Vec::new();
    for f in files {
        let k =
            vehron_signing::read_public_key(f).map_err(|why| crate::error::CliError::input(format!("--require-signed: {why}"), Some("give the KEY.pub that `vehron model keygen` wrote".into())))?;
        keys.push(k);
    }
    let _ = REQUIRED_SIGNERS.set(keys);
    Ok(())
}

/// The keys a vehicle's models must be signed by: its `trusted_signers:`
/// and `--require-signed`; empty when neither asks.
fn trusted_signers(v: &VehicleConfig) -> Vec<PublicKey> {
    let mut keys = v.trusted_signers.clone();
    keys.extend(REQUIRED_SIGNERS.get().into_iter().flatten().filter(|k| !v.trusted_signers.contains(k)));
    keys
}

/// The signature of one of the vehicle's components and the trust policy,
/// checked on its bytes before the host compiles it.
pub fn check_trust(v: &VehicleConfig, bytes: &[u8], display: &str) -> Result<(), LoadError> {
    let trusted = trusted_signers(v);
    if trusted.is_empty() {
        // The host checks the signature itself on load.
        return Ok(());
    }
    vehron_wasm_host::check_trust(bytes, display, &trusted).map(|_| ())
}

/// The compiled-code cache this process uses (`None` under `--no-cache`).
pub fn cache_dir() -> Option<std::path::PathBuf> {
    if NO_CACHE.load(Ordering::Relaxed) {
        return None;
    }
    vehron_wasm_host::default_cache_dir()
}

/// A WebAssembly host with this process's cache choice. A cache folder
/// that is not private to this user is not used, and that is said once.
pub fn new_host() -> Result<Host, String> {
    let host = Host::new()?.with_cache_dir(cache_dir());
    if let Some(why) = host.cache_refusal() {
        eprintln!("warning: {why}; running without the compiled-code cache");
    }
    Ok(host)
}

#[derive(Default)]
pub struct Slots {
    host: OnceCell<Result<Host, String>>,
}

impl Slots {
    pub fn new() -> Self {
        Self::default()
    }

    /// With a host set up by the caller (tests and benchmarks choose
    /// their own compiled-code cache).
    pub fn with_host(host: Host) -> Self {
        let s = Self::default();
        let _ = s.host.set(Ok(host));
        s
    }

    /// The wasmtime host, created on first use (a native-only run never
    /// starts an engine).
    fn host(&self) -> Result<&Host, SlotLoadError> {
        self.host.get_or_init(new_host).as_ref().map_err(|e| SlotLoadError::host(format!("cannot start the WebAssembly host: {e}")))
    }

    /// The battery slot, with a typed error whose kind decides the exit code.
    pub fn load_battery(&self, v: &VehicleConfig, setup: &BatterySetup) -> Result<Box<dyn BatteryModel>, SlotLoadError> {
        if let BatteryChoice::Wasm(w) = &v.battery_choice {
            let bytes = v.wasm_bytes(vehron_core::slots::BATTERY_SLOT.input_role).expect("the loader read the component");
            check_trust(v, bytes, &w.display).map_err(|e| located(&w.named_at, &e))?;
            let b = self.host()?.load_battery(bytes, &w.display, setup, &v.battery.params).map_err(|e| located(&w.named_at, &e))?;
            return Ok(Box::new(b));
        }
        Ok(native_battery(v, setup).expect("a native choice"))
    }

    /// The HVAC slot, likewise.
    pub fn load_hvac(&self, v: &VehicleConfig, setup: &HvacSetup) -> Result<Box<dyn HvacModel>, SlotLoadError> {
        if let HvacChoice::Wasm(w) = &v.hvac_choice {
            let bytes = v.wasm_bytes(vehron_core::slots::HVAC_SLOT.input_role).expect("the loader read the component");
            check_trust(v, bytes, &w.display).map_err(|e| located(&w.named_at, &e))?;
            let h = self.host()?.load_hvac(bytes, &w.display, setup, &v.hvac.params).map_err(|e| located(&w.named_at, &e))?;
            return Ok(Box::new(h));
        }
        Ok(native_hvac(v).expect("a native choice"))
    }

    /// The traction-motor slot, likewise.
    pub fn load_motor(&self, v: &VehicleConfig, setup: &MotorSetup) -> Result<Box<dyn MotorModel>, SlotLoadError> {
        if let MotorChoice::Wasm(w) = &v.motor_choice {
            let bytes = v.wasm_bytes(vehron_core::slots::MOTOR_SLOT.input_role).expect("the loader read the component");
            check_trust(v, bytes, &w.display).map_err(|e| located(&w.named_at, &e))?;
            let m = self.host()?.load_motor(bytes, &w.display, setup, &v.motor.params).map_err(|e| located(&w.named_at, &e))?;
            return Ok(Box::new(m));
        }
        Ok(native_motor(v, setup).expect("a native choice"))
    }
}

/// A host refusal, prefixed with where the YAML named the component; the
/// kind (input, model, host) is kept.
fn located(named_at: &str, e: &LoadError) -> SlotLoadError {
    let mut typed = e.slot_error();
    typed.message = format!("{named_at}: {}", typed.message);
    typed
}

impl SlotFactory for Slots {
    fn battery(&self, v: &VehicleConfig, setup: &BatterySetup) -> Result<Box<dyn BatteryModel>, SlotLoadError> {
        self.load_battery(v, setup)
    }

    fn hvac(&self, v: &VehicleConfig, setup: &HvacSetup, _occupants: u32) -> Result<Box<dyn HvacModel>, SlotLoadError> {
        self.load_hvac(v, setup)
    }

    fn motor(&self, v: &VehicleConfig, setup: &MotorSetup) -> Result<Box<dyn MotorModel>, SlotLoadError> {
        self.load_motor(v, setup)
    }
}

/// Now as RFC 3339 UTC, for the manifest (the only wall-clock value).
pub fn now_rfc3339() -> String {
    let secs = std::time::SystemTime::now().duration_since(std::time::UNIX_EPOCH).map_or(0, |d| d.as_secs());
    let (days, rem) = (secs / 86_400, secs % 86_400);
    // Civil date from days since 1970-01-01 (Howard Hinnant's algorithm).
    let z = days as i64 + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!("{y:04}-{m:02}-{d:02}T{:02}:{:02}:{:02}Z", rem / 3600, rem % 3600 / 60, rem % 60)
}
