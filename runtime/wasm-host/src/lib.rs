//! Runs battery, HVAC and traction-motor models shipped as sandboxed
//! WebAssembly components.
//!
//! One [`Host`] per process owns the wasmtime `Engine` (configured for
//! determinism and limits), the linkers and the compiled-code cache.
//! [`Host::load_battery`] / [`Host::load_hvac`] / [`Host::load_motor`]
//! check a component against the WIT (`wit/since_v0.1.0` and
//! `wit/since_v0.2.0`, [`SUPPORTED_RANGE`]) and its parameters against
//! what it declares *before* its `init` runs, then give back a slot
//! implementing the core slot trait. Each slot kind is described once, by
//! its `vehron_core::SlotDef`.
//!
//! The pieces, one concern each:
//! * [`limits`]: size caps checked before compiling ([`MAX_COMPONENT_BYTES`],
//!   [`MAX_CODE_BYTES`]...), fuel, deadlines and memory per instance;
//! * `wasi`: the deterministic WASI for guests that import it (sleeping
//!   advances a virtual clock instead of blocking);
//! * `cache`: the compiled-code cache, verified before use;
//! * `trust`: a component's signature (a broken one is refused before
//!   compiling) and the trusted signers a vehicle may insist on;
//! * `load`: the checks from bytes to a prepared component;
//! * `slot` + `since_v0_1_0` / `since_v0_2_0`: slot kinds and the adapter
//!   per WIT version;
//! * `description`, `params`: what `describe` says and what the YAML
//!   gives, checked;
//! * `instance`: calls into a guest and traps put into words;
//! * `inspect`, `models`: what callers get back.

mod cache;
mod description;
mod error;
mod inspect;
mod instance;
pub mod limits;
mod load;
mod models;
mod params;
pub mod since_v0_1_0;
pub mod since_v0_2_0;
mod slot;
mod trust;
mod wasi;

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, Ordering};
use std::sync::{Arc, OnceLock};
use std::thread::JoinHandle;
use std::time::Duration;

use sha2::{Digest, Sha256};
use vehron_core::slots::{BatterySetup, HvacSetup, MotorSetup, SlotDef};
use vehron_core::ParamValue;
use wasmtime::component::Linker;
use wasmtime::{Config, Engine};

pub use cache::{cache_info, clear_cache, CacheInfo, MAX_CACHE_BYTES};
pub use description::{MAX_NAME_CHARS, MAX_PROVENANCE_CHARS, MAX_UNIT_CHARS};
pub use error::{LoadError, LoadErrorKind};
pub use inspect::Inspection;
pub use limits::*;
pub use models::{WasmBattery, WasmHvac, WasmMotor};
pub use params::{check_params, ParamProblem, ParamProblemKind};
pub use trust::check_trust;
pub use vehron_signing::{PublicKey, Signer};
pub use wasi::{CapturedOutput, FIXED_WALL_CLOCK_S, MONOTONIC_START_NS, MONOTONIC_STEP_NS};

use cache::CodeCache;
use instance::State;
use since_v0_1_0 as v010;
use since_v0_2_0 as v020;

/// The WIT package the host speaks.
pub const WIT_PACKAGE: &str = "vehron:models";
/// Human-readable supported range, used in refusals.
pub const SUPPORTED_RANGE: &str = "vehron:models@>=0.1.0, <0.3.0";
/// The wasmtime release the host is built with (part of the cache key).
pub const WASMTIME_VERSION: &str = "48.0.11";

/// Where a component's machine code came from on load.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum CodeSource {
    /// Compiled now and written to the cache.
    Compiled,
    /// Compiled now; no cache configured (or writing it failed).
    CompiledUncached,
    /// Deserialised from the compiled-code cache.
    Cache,
}

/// Load statistics, for logs and tests.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct LoadStats {
    pub code: CodeSource,
    /// Compile or cache-read time.
    pub code_time: Duration,
    /// Whole load (decode, checks, instantiate, describe, init).
    pub total_time: Duration,
}

/// One per process: engine, linkers, epoch ticker, cache.
pub struct Host {
    engine: Engine,
    plain_linker: Linker<State>,
    wasi_linker: Linker<State>,
    cache_dir: Option<PathBuf>,
    /// Opened on first use, so a host that never compiles never touches
    /// the directory.
    cache: OnceLock<Result<CodeCache, String>>,
    settings_hash: String,
    budget: Budget,
    stop: Arc<AtomicBool>,
    ticker: Option<JoinHandle<()>>,
}

impl fmt::Debug for Host {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.debug_struct("Host").field("cache_dir", &self.cache_dir).finish_non_exhaustive()
    }
}

impl Drop for Host {
    fn drop(&mut self) {
        self.stop.store(true, Ordering::Relaxed);
        if let Some(t) = self.ticker.take() {
            t.thread().unpark();
            let _ = t.join();
        }
    }
}

struct ShaHasher(Sha256);

impl std::hash::Hasher for ShaHasher {
    fn finish(&self) -> u64 {
        0
    }
    fn write(&mut self, bytes: &[u8]) {
        self.0.update(bytes);
    }
}

pub(crate) fn hex(bytes: &[u8]) -> String {
    use std::fmt::Write;
    let mut s = String::with_capacity(bytes.len() * 2);
    for b in bytes {
        let _ = write!(s, "{b:02x}");
    }
    s
}

pub fn sha256_hex(bytes: &[u8]) -> String {
    hex(&Sha256::digest(bytes))
}

/// `$XDG_CACHE_HOME/vehron/wasm`, else `~/.cache/vehron/wasm`.
pub fn default_cache_dir() -> Option<PathBuf> {
    if let Some(x) = std::env::var_os("XDG_CACHE_HOME").filter(|x| !x.is_empty()) {
        return Some(PathBuf::from(x).join("vehron").join("wasm"));
    }
    std::env::var_os("HOME").filter(|h| !h.is_empty()).map(|h| PathBuf::from(h).join(".cache").join("vehron").join("wasm"))
}

impl Host {
    /// Engine for determinism and limits, the default cache directory.
    pub fn new() -> Result<Host, String> {
        let mut config = Config::new();
        config
            .wasm_component_model(true)
            .consume_fuel(true)
            .epoch_interruption(true)
            .cranelift_nan_canonicalization(true)
            .relaxed_simd_deterministic(true)
            .max_wasm_stack(MAX_WASM_STACK)
            // No async component model: per-call state for concurrency is
            // skipped, which makes a call ~2.4x cheaper.
            .concurrency_support(false);
        let engine = Engine::new(&config).map_err(|e| format!("wasm engine: {e}"))?;

        let mut plain_linker: Linker<State> = Linker::new(&engine);
        let mut wasi_linker: Linker<State> = Linker::new(&engine);
        // `types` is a type-only interface; a component may still import it.
        for l in [&mut plain_linker, &mut wasi_linker] {
            for types in [v010::TYPES_INTERFACE, v020::TYPES_INTERFACE] {
                l.instance(types).map_err(|e| format!("wasm linker: {e}"))?;
            }
        }
        wasi::add_to_linker(&mut wasi_linker).map_err(|e| format!("wasm linker (WASI): {e}"))?;

        let mut h = ShaHasher(Sha256::new());
        std::hash::Hash::hash(&engine.precompile_compatibility_hash(), &mut h);
        h.0.update(WASMTIME_VERSION.as_bytes());
        let settings_hash = hex(&h.0.finalize());

        let stop = Arc::new(AtomicBool::new(false));
        let ticker = spawn_epoch_ticker(&engine, &stop)?;
        let host = Host { engine, plain_linker, wasi_linker, cache_dir: default_cache_dir(), cache: OnceLock::new(), settings_hash, budget: Budget::default(), stop, ticker: Some(ticker) };
        Ok(host)
    }

    /// Override the compiled-code cache directory; `None` disables it. A
    /// directory that cannot be made private, or is not ours, is not
    /// used: the host runs without a cache and [`Host::cache_refusal`]
    /// says why.
    pub fn with_cache_dir(mut self, dir: Option<PathBuf>) -> Host {
        self.cache = OnceLock::new();
        self.cache_dir = dir;
        self
    }

    /// The configured compiled-code cache directory (`None`: no cache).
    pub fn cache_dir(&self) -> Option<&Path> {
        self.cache_dir.as_deref()
    }

    /// Why the configured cache directory is not used, if it is not
    /// (opens it to find out).
    pub fn cache_refusal(&self) -> Option<&str> {
        self.cache_dir.as_ref()?;
        self.code_cache_result().err().map(String::as_str)
    }

    fn code_cache_result(&self) -> Result<&CodeCache, &String> {
        let dir = self.cache_dir.as_deref().unwrap_or(Path::new(""));
        self.cache.get_or_init(|| CodeCache::open(dir, &self.settings_hash)).as_ref()
    }

    /// The cache, when configured and usable.
    pub(crate) fn code_cache(&self) -> Option<&CodeCache> {
        self.cache_dir.as_ref()?;
        self.code_cache_result().ok()
    }

    /// Fuel and deadlines per call (default [`Budget::default`]).
    pub fn with_budget(mut self, budget: Budget) -> Host {
        self.budget = budget;
        self
    }
}

/// The background thread that advances the engine's epoch every
/// [`EPOCH_TICK`], which is what the per-call deadlines count.
fn spawn_epoch_ticker(engine: &Engine, stop: &Arc<AtomicBool>) -> Result<JoinHandle<()>, String> {
    let engine = engine.clone();
    let stop = stop.clone();
    std::thread::Builder::new()
        .name("vehron-wasm-epoch".into())
        .spawn(move || {
            while !stop.load(Ordering::Relaxed) {
                std::thread::park_timeout(EPOCH_TICK);
                engine.increment_epoch();
            }
        })
        .map_err(|e| format!("epoch ticker thread: {e}"))
}

/// Same as [`Host::load_battery`].
pub fn load_battery(host: &Host, bytes: &[u8], display_path: &str, setup: &BatterySetup, params: &[(String, ParamValue)]) -> Result<WasmBattery, LoadError> {
    host.load_battery(bytes, display_path, setup, params)
}

/// Same as [`Host::load_hvac`].
pub fn load_hvac(host: &Host, bytes: &[u8], display_path: &str, setup: &HvacSetup, params: &[(String, ParamValue)]) -> Result<WasmHvac, LoadError> {
    host.load_hvac(bytes, display_path, setup, params)
}

/// Same as [`Host::load_motor`].
pub fn load_motor(host: &Host, bytes: &[u8], display_path: &str, setup: &MotorSetup, params: &[(String, ParamValue)]) -> Result<WasmMotor, LoadError> {
    host.load_motor(bytes, display_path, setup, params)
}

/// The slot kinds this host fills, in `vehron_core::SLOTS` order.
pub fn slot_defs() -> impl Iterator<Item = &'static SlotDef> {
    slot::KINDS.iter().map(|k| &k.def)
}

/// Inspect with a throw-away host (default compiled-code cache). A caller
/// that already has a [`Host`] should use [`Host::inspect`].
pub fn inspect(bytes: &[u8], display_path: &str) -> Result<Inspection, LoadError> {
    let host = Host::new().map_err(|m| LoadError { kind: LoadErrorKind::HostStart, path: display_path.into(), sha256: Some(sha256_hex(bytes)), model: None, message: m })?;
    host.inspect(bytes, display_path)
}

#[cfg(test)]
mod unit {
    use super::*;
    use crate::load::{parse_name, version_supported};

    #[test]
    fn thread_bounds() {
        fn send<T: Send>() {}
        fn sync<T: Sync>() {}
        send::<Host>();
        sync::<Host>();
        send::<WasmBattery>();
        send::<WasmHvac>();
        send::<WasmMotor>();
    }

    #[test]
    fn kinds_follow_the_core_slot_definitions() {
        let host: Vec<SlotDef> = slot_defs().copied().collect();
        assert_eq!(host, vehron_core::slots::SLOTS.to_vec());
    }

    #[test]
    fn versions() {
        assert!(version_supported("0.1.0"));
        assert!(version_supported("0.1.7"));
        assert!(version_supported("0.2.0"));
        assert!(version_supported("0.2.3"));
        assert!(!version_supported("0.3.0"));
        assert!(!version_supported("1.0.0"));
        assert!(!version_supported("0.1.0-rc1"));
        assert!(!version_supported(""));
    }

    #[test]
    fn names() {
        let p = parse_name("vehron:models/battery@0.1.0").unwrap();
        assert_eq!((p.package.as_str(), p.interface.as_str(), p.version.as_str()), ("vehron:models", "battery", "0.1.0"));
        assert!(parse_name("run").is_none());
    }
}
