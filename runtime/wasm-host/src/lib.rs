//! Runs battery and HVAC models shipped as sandboxed WebAssembly components.
//!
//! One [`Host`] per process owns the wasmtime `Engine` (configured for
//! determinism and limits), the linkers and the compiled-code cache.
//! [`Host::load_battery`] / [`Host::load_hvac`] check a component against
//! the WIT (`wit/since_v0.1.0`, package `vehron:models@0.1.x`) *before*
//! instantiating it, then give back a slot implementing
//! [`vehron_core::slots::BatteryModel`] / [`HvacModel`].
//!
//! Sandbox per instance:
//! * fuel per call ([`LOAD_FUEL`], [`STEP_FUEL`]) and a wall-clock
//!   deadline per call ([`CALL_DEADLINE`], via epoch interruption);
//! * a memory cap ([`MEMORY_LIMIT`]) plus table / instance caps;
//! * guests that import nothing get a store with no WASI at all; guests
//!   that import `wasi:*` preview-2 interfaces (C and Go guests adapted from
//!   preview 1) get a locked-down deterministic WASI: no files, env, args
//!   or network, a fixed wall clock, a monotonic clock that advances a fixed
//!   step per read, seeded randomness, stdout/stderr captured in memory.
//!
//! After a trap an instance is dead: later calls return
//! `SlotError::Trap("instance is unusable after an earlier trap")`.

pub mod since_v0_1_0;

use std::fmt;
use std::path::{Path, PathBuf};
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::thread::JoinHandle;
use std::time::{Duration, Instant};

use sha2::{Digest, Sha256};
use vehron_core::slots::{
    check_battery_output, check_hvac_output, BatteryInput, BatteryModel, BatteryOutput, BatterySetup, HvacInput, HvacModel, HvacOutput, HvacSetup, ModelInfo, ModelSource, SlotError,
};
use wasmtime::component::{Component, Linker, ResourceTable};
use wasmtime::{Config, Engine, Store, Trap};
use wasmtime_wasi::p2::pipe::MemoryOutputPipe;
use wasmtime_wasi::{WasiCtx, WasiCtxBuilder, WasiCtxView, WasiView};

use since_v0_1_0 as v010;

/// The WIT package the host speaks.
pub const WIT_PACKAGE: &str = "vehron:models";
/// Human-readable supported range, used in refusals.
pub const SUPPORTED_RANGE: &str = "vehron:models@>=0.1.0, <0.2.0";
/// The wasmtime release the host is built with (part of the cache key).
pub const WASMTIME_VERSION: &str = "48.0.11";

/// Fuel for instantiation + `describe` + `init` (≈ one unit per wasm
/// instruction). Generous because a Go guest runs its runtime start-up
/// (scheduler, GC, package init) during instantiation.
pub const LOAD_FUEL: u64 = 500_000_000;
/// Fuel per `step` / `channels` / `describe` call after load. An ECM step
/// is a few hundred instructions; 5 M leaves four orders of magnitude of
/// headroom and still stops an infinite loop within a few milliseconds.
pub const STEP_FUEL: u64 = 5_000_000;
/// Wall-clock deadline per call (catches what fuel cannot, e.g. a huge
/// host-call storm). Enforced with epoch interruption.
pub const CALL_DEADLINE: Duration = Duration::from_secs(1);
/// Wall-clock deadline for instantiation + init.
pub const LOAD_DEADLINE: Duration = Duration::from_secs(5);
/// Epoch tick period of the background ticker.
pub const EPOCH_TICK: Duration = Duration::from_millis(10);
/// Linear-memory cap per instance (sum over all memories).
pub const MEMORY_LIMIT: usize = 64 << 20;
/// Table-element cap per table.
pub const TABLE_ELEMENTS_LIMIT: usize = 100_000;
/// Instance / table / memory count caps per store.
pub const INSTANCES_LIMIT: usize = 64;
pub const TABLES_LIMIT: usize = 64;
pub const MEMORIES_LIMIT: usize = 16;
/// Bytes kept per captured stdout / stderr pipe.
pub const CAPTURE_LIMIT: usize = 64 << 10;
/// Max wasm stack.
pub const MAX_WASM_STACK: usize = 512 << 10;
/// The fixed wall-clock time guests see: 2000-01-01T00:00:00Z.
pub const FIXED_WALL_CLOCK_S: u64 = 946_684_800;
/// Start and per-read increment of the guest monotonic clock, ns.
pub const MONOTONIC_START_NS: u64 = 1_000_000_000;
pub const MONOTONIC_STEP_NS: u64 = 1_000;

// ---------------------------------------------------------------------
// Errors
// ---------------------------------------------------------------------

/// Why a component could not be loaded.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum LoadErrorKind {
    /// Could not read the file (only from [`Host::load_battery_file`] etc.).
    Io,
    /// Not a WebAssembly file at all.
    NotWasm,
    /// A core module, not a component.
    CoreModule,
    /// Invalid / unsupported component binary.
    Invalid,
    /// Exports `vehron:models` at an unsupported version.
    UnsupportedVersion,
    /// Exports the wrong interface for this slot (or none).
    WrongWorld,
    /// Imports something the host does not provide.
    BadImports,
    /// Instantiation failed or trapped.
    Instantiate,
    /// The guest's own `init` returned an error.
    GuestInit,
    /// `describe` / `init` trapped.
    Trap,
}

#[derive(Debug, Clone)]
pub struct LoadError {
    pub kind: LoadErrorKind,
    pub path: String,
    pub sha256: Option<String>,
    pub message: String,
}

impl fmt::Display for LoadError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match &self.sha256 {
            Some(h) => write!(f, "model {} (sha256 {h}): {}", self.path, self.message),
            None => write!(f, "model {}: {}", self.path, self.message),
        }
    }
}

impl std::error::Error for LoadError {}

struct Ctx<'a> {
    path: &'a str,
    sha: &'a str,
}

impl Ctx<'_> {
    fn err(&self, kind: LoadErrorKind, message: impl Into<String>) -> LoadError {
        LoadError { kind, path: self.path.to_string(), sha256: Some(self.sha.to_string()), message: message.into() }
    }
}

/// The memory limiter's own error, so a trap can be recognised.
#[derive(Debug)]
struct MemoryLimitExceeded {
    desired: usize,
}

impl fmt::Display for MemoryLimitExceeded {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "exceeded the {} MiB memory limit (asked for {} bytes)", MEMORY_LIMIT >> 20, self.desired)
    }
}

impl std::error::Error for MemoryLimitExceeded {}

// ---------------------------------------------------------------------
// Deterministic WASI pieces
// ---------------------------------------------------------------------

struct FixedWallClock;

impl wasmtime_wasi::HostWallClock for FixedWallClock {
    fn resolution(&self) -> Duration {
        Duration::from_secs(1)
    }
    fn now(&self) -> Duration {
        Duration::from_secs(FIXED_WALL_CLOCK_S)
    }
}

/// Starts at 1 s and advances a fixed step per read: never stuck (Go's
/// runtime dies on a clock that never moves), never host-dependent.
struct SteppingMonotonicClock {
    now: AtomicU64,
}

impl wasmtime_wasi::HostMonotonicClock for SteppingMonotonicClock {
    fn resolution(&self) -> u64 {
        MONOTONIC_STEP_NS
    }
    fn now(&self) -> u64 {
        self.now.fetch_add(MONOTONIC_STEP_NS, Ordering::Relaxed)
    }
}

/// 4 KiB of splitmix64 output from a fixed seed, cycled.
fn seeded_bytes(seed: u64) -> Vec<u8> {
    let mut x = seed;
    let mut out = Vec::with_capacity(4096);
    for _ in 0..512 {
        x = x.wrapping_add(0x9E37_79B9_7F4A_7C15);
        let mut z = x;
        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
        z ^= z >> 31;
        out.extend_from_slice(&z.to_le_bytes());
    }
    out
}

// ---------------------------------------------------------------------
// Store state
// ---------------------------------------------------------------------

struct Limits {
    memory_total: usize,
}

impl wasmtime::ResourceLimiter for Limits {
    fn memory_growing(&mut self, current: usize, desired: usize, _maximum: Option<usize>) -> wasmtime::Result<bool> {
        let new_total = self.memory_total - current.min(self.memory_total) + desired;
        if new_total > MEMORY_LIMIT {
            return Err(wasmtime::Error::new(MemoryLimitExceeded { desired }));
        }
        self.memory_total = new_total;
        Ok(true)
    }
    fn table_growing(&mut self, _current: usize, desired: usize, _maximum: Option<usize>) -> wasmtime::Result<bool> {
        Ok(desired <= TABLE_ELEMENTS_LIMIT)
    }
    fn instances(&self) -> usize {
        INSTANCES_LIMIT
    }
    fn tables(&self) -> usize {
        TABLES_LIMIT
    }
    fn memories(&self) -> usize {
        MEMORIES_LIMIT
    }
}

struct State {
    wasi: Option<WasiCtx>,
    table: ResourceTable,
    limits: Limits,
}

impl WasiView for State {
    fn ctx(&mut self) -> WasiCtxView<'_> {
        WasiCtxView { ctx: self.wasi.as_mut().expect("WASI used by a guest linked without WASI"), table: &mut self.table }
    }
}

/// Captured stdout / stderr of a WASI guest (empty for a guest without
/// WASI), each bounded to [`CAPTURE_LIMIT`] bytes.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CapturedOutput {
    pub stdout: Vec<u8>,
    pub stderr: Vec<u8>,
}

// ---------------------------------------------------------------------
// Host
// ---------------------------------------------------------------------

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
    settings_hash: String,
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

fn hex(bytes: &[u8]) -> String {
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
            l.instance(v010::TYPES_INTERFACE).map_err(|e| format!("wasm linker: {e}"))?;
        }
        wasmtime_wasi::p2::add_to_linker_sync(&mut wasi_linker).map_err(|e| format!("wasm linker (WASI): {e}"))?;

        let mut h = ShaHasher(Sha256::new());
        std::hash::Hash::hash(&engine.precompile_compatibility_hash(), &mut h);
        h.0.update(WASMTIME_VERSION.as_bytes());
        let settings_hash = hex(&h.0.finalize());

        let stop = Arc::new(AtomicBool::new(false));
        let ticker = {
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
                .map_err(|e| format!("epoch ticker thread: {e}"))?
        };

        Ok(Host { engine, plain_linker, wasi_linker, cache_dir: default_cache_dir(), settings_hash, stop, ticker: Some(ticker) })
    }

    /// Override the compiled-code cache directory; `None` disables it.
    pub fn with_cache_dir(mut self, dir: Option<PathBuf>) -> Host {
        self.cache_dir = dir;
        self
    }

    pub fn cache_dir(&self) -> Option<&Path> {
        self.cache_dir.as_deref()
    }

    fn cache_path(&self, sha: &str) -> Option<PathBuf> {
        let dir = self.cache_dir.as_ref()?;
        let mut h = Sha256::new();
        h.update(sha.as_bytes());
        h.update(b"|wasmtime ");
        h.update(WASMTIME_VERSION.as_bytes());
        h.update(b"|");
        h.update(self.settings_hash.as_bytes());
        Some(dir.join(format!("{}.cwasm", &hex(&h.finalize())[..40])))
    }

    fn compile(&self, bytes: &[u8], sha: &str) -> wasmtime::Result<(Component, CodeSource)> {
        let path = self.cache_path(sha);
        if let Some(p) = &path {
            if p.is_file() {
                // SAFETY: only files in our own cache directory, written by
                // `Component::serialize` of this wasmtime with these engine
                // settings (both are in the key); wasmtime re-checks the
                // header and rejects incompatible artefacts.
                //
                // The file is read into memory rather than mmapped with
                // `deserialize_file`: another process truncating or
                // rewriting a mapped cache file in place would SIGBUS us.
                if let Ok(bytes) = std::fs::read(p) {
                    if let Ok(c) = unsafe { Component::deserialize(&self.engine, &bytes) } {
                        return Ok((c, CodeSource::Cache));
                    }
                }
                let _ = std::fs::remove_file(p);
            }
        }
        let c = Component::from_binary(&self.engine, bytes)?;
        let mut source = CodeSource::CompiledUncached;
        if let Some(p) = &path {
            if let Ok(ser) = c.serialize() {
                if write_atomic(p, &ser).is_ok() {
                    source = CodeSource::Compiled;
                }
            }
        }
        Ok((c, source))
    }

    /// Loads a battery component from bytes; `display_path` is used in
    /// messages and in `ModelInfo::source`.
    pub fn load_battery(&self, bytes: &[u8], display_path: &str, setup: &BatterySetup, params: &[(String, f64)]) -> Result<WasmBattery, LoadError> {
        let t0 = Instant::now();
        let sha = sha256_hex(bytes);
        let ctx = Ctx { path: display_path, sha: &sha };
        let pre = self.prepare(bytes, &ctx, Slot::Battery)?;
        let bpre =
            v010::battery_world::BatteryModelPre::new(pre.pre).map_err(|e| ctx.err(LoadErrorKind::WrongWorld, format!("its battery interface does not match vehron:models/battery@0.1.0: {e}")))?;
        let mut inst = self.new_instance(pre.needs_wasi);
        let bindings = inst.call_load(|s| bpre.instantiate(s)).map_err(|e| ctx.err(LoadErrorKind::Instantiate, format!("instantiation failed: {e}")))?;
        let g = bindings.vehron_models_battery();
        let described = inst.call_load(|s| g.call_describe(s)).map_err(|e| ctx.err(LoadErrorKind::Trap, format!("describe trapped: {e}")))?;
        let mut info = v010::battery_info(described);
        let wit_setup = v010::battery_setup(setup);
        let wparams = v010::battery_params(params);
        match inst.call_load(|s| g.call_init(s, wit_setup, &wparams)) {
            Ok(Ok(())) => {}
            Ok(Err(m)) => return Err(ctx.err(LoadErrorKind::GuestInit, format!("init failed: {m}"))),
            Err(e) => return Err(ctx.err(LoadErrorKind::Trap, format!("init trapped: {e}"))),
        }
        finish_info(&mut info, bytes, display_path, &sha, &pre.export, "battery-model", params);
        let n_channels = info.channels.len();
        let initial = BatteryOutput {
            current_a: 0.0,
            terminal_voltage_v: setup.nominal_voltage_v,
            soc: setup.soc_init,
            ocv_v: setup.nominal_voltage_v,
            loss_power_w: 0.0,
            max_discharge_power_w: 0.0,
            max_charge_power_w: 0.0,
        };
        Ok(WasmBattery { inst, bindings, info, initial, n_channels, stats: LoadStats { code: pre.code, code_time: pre.code_time, total_time: t0.elapsed() } })
    }

    /// Loads an HVAC component from bytes.
    pub fn load_hvac(&self, bytes: &[u8], display_path: &str, setup: &HvacSetup, params: &[(String, f64)]) -> Result<WasmHvac, LoadError> {
        let t0 = Instant::now();
        let sha = sha256_hex(bytes);
        let ctx = Ctx { path: display_path, sha: &sha };
        let pre = self.prepare(bytes, &ctx, Slot::Hvac)?;
        let hpre = v010::hvac_world::HvacModelPre::new(pre.pre).map_err(|e| ctx.err(LoadErrorKind::WrongWorld, format!("its hvac interface does not match vehron:models/hvac@0.1.0: {e}")))?;
        let mut inst = self.new_instance(pre.needs_wasi);
        let bindings = inst.call_load(|s| hpre.instantiate(s)).map_err(|e| ctx.err(LoadErrorKind::Instantiate, format!("instantiation failed: {e}")))?;
        let g = bindings.vehron_models_hvac();
        let described = inst.call_load(|s| g.call_describe(s)).map_err(|e| ctx.err(LoadErrorKind::Trap, format!("describe trapped: {e}")))?;
        let mut info = v010::hvac_info(described);
        let wit_setup = v010::hvac_setup(setup);
        let wparams = v010::hvac_params(params);
        match inst.call_load(|s| g.call_init(s, wit_setup, &wparams)) {
            Ok(Ok(())) => {}
            Ok(Err(m)) => return Err(ctx.err(LoadErrorKind::GuestInit, format!("init failed: {m}"))),
            Err(e) => return Err(ctx.err(LoadErrorKind::Trap, format!("init trapped: {e}"))),
        }
        finish_info(&mut info, bytes, display_path, &sha, &pre.export, "hvac-model", params);
        let n_channels = info.channels.len();
        Ok(WasmHvac { inst, bindings, info, n_channels, stats: LoadStats { code: pre.code, code_time: pre.code_time, total_time: t0.elapsed() } })
    }

    /// Reads a file and loads it as a battery.
    pub fn load_battery_file(&self, path: &Path, setup: &BatterySetup, params: &[(String, f64)]) -> Result<WasmBattery, LoadError> {
        let bytes = read(path)?;
        self.load_battery(&bytes, &path.display().to_string(), setup, params)
    }

    /// Reads a file and loads it as an HVAC.
    pub fn load_hvac_file(&self, path: &Path, setup: &HvacSetup, params: &[(String, f64)]) -> Result<WasmHvac, LoadError> {
        let bytes = read(path)?;
        self.load_hvac(&bytes, &path.display().to_string(), setup, params)
    }

    /// What a component is, without a slot: world, exports, imports, hash,
    /// and its `describe()` (instantiated with no init).
    pub fn inspect(&self, bytes: &[u8], display_path: &str) -> Result<Inspection, LoadError> {
        let sha = sha256_hex(bytes);
        let ctx = Ctx { path: display_path, sha: &sha };
        check_magic(bytes, &ctx)?;
        let (component, _, _) = self.compile_checked(bytes, &ctx)?;
        let surface = surface(&self.engine, &component);
        let export = find_export(&surface.exports, &ctx)?;
        let slot = match export.interface.as_str() {
            "battery" => Slot::Battery,
            "hvac" => Slot::Hvac,
            other => return Err(ctx.err(LoadErrorKind::WrongWorld, format!("exports {} which is neither a battery nor an hvac model", export_name(&export, other)))),
        };
        let pre = self.prepare_component(component, &ctx, slot, CodeSource::Cache, Duration::ZERO)?;
        let mut inst = self.new_instance(pre.needs_wasi);
        let (info, world) = match slot {
            Slot::Battery => {
                let bpre = v010::battery_world::BatteryModelPre::new(pre.pre).map_err(|e| ctx.err(LoadErrorKind::WrongWorld, e.to_string()))?;
                let b = inst.call_load(|s| bpre.instantiate(s)).map_err(|e| ctx.err(LoadErrorKind::Instantiate, format!("instantiation failed: {e}")))?;
                let d = inst.call_load(|s| b.vehron_models_battery().call_describe(s)).map_err(|e| ctx.err(LoadErrorKind::Trap, format!("describe trapped: {e}")))?;
                (v010::battery_info(d), "battery-model")
            }
            Slot::Hvac => {
                let hpre = v010::hvac_world::HvacModelPre::new(pre.pre).map_err(|e| ctx.err(LoadErrorKind::WrongWorld, e.to_string()))?;
                let h = inst.call_load(|s| hpre.instantiate(s)).map_err(|e| ctx.err(LoadErrorKind::Instantiate, format!("instantiation failed: {e}")))?;
                let d = inst.call_load(|s| h.vehron_models_hvac().call_describe(s)).map_err(|e| ctx.err(LoadErrorKind::Trap, format!("describe trapped: {e}")))?;
                (v010::hvac_info(d), "hvac-model")
            }
        };
        let mut info = info;
        finish_info(&mut info, bytes, display_path, &sha, &export, world, &[]);
        Ok(Inspection {
            path: display_path.to_string(),
            sha256: sha,
            size_bytes: bytes.len() as u64,
            package: export.package.clone(),
            version: export.version.clone(),
            world: world.to_string(),
            interface: export.full.clone(),
            exports: surface.exports,
            imports: surface.imports,
            uses_wasi: pre.needs_wasi,
            info,
        })
    }

    fn new_instance(&self, needs_wasi: bool) -> Instance {
        let (wasi, captured) = if needs_wasi {
            let out = MemoryOutputPipe::new(CAPTURE_LIMIT);
            let err = MemoryOutputPipe::new(CAPTURE_LIMIT);
            let mut b = WasiCtxBuilder::new();
            b.stdout(out.clone())
                .stderr(err.clone())
                .wall_clock(FixedWallClock)
                .monotonic_clock(SteppingMonotonicClock { now: AtomicU64::new(MONOTONIC_START_NS) })
                .secure_random(wasmtime_wasi::Deterministic::new(seeded_bytes(0x5645_4852_4f4e_0001)))
                .insecure_random(wasmtime_wasi::Deterministic::new(seeded_bytes(0x5645_4852_4f4e_0002)))
                .insecure_random_seed(0x5645_4852_4f4e_0003)
                .allow_tcp(false)
                .allow_udp(false)
                .allow_ip_name_lookup(false)
                .socket_addr_check(|_, _| Box::pin(async { false }));
            (Some(b.build()), Some((out, err)))
        } else {
            (None, None)
        };
        let state = State { wasi, table: ResourceTable::new(), limits: Limits { memory_total: 0 } };
        let mut store = Store::new(&self.engine, state);
        store.limiter(|s| &mut s.limits);
        store.epoch_deadline_trap();
        Instance { store, dead: false, captured }
    }

    fn compile_checked(&self, bytes: &[u8], ctx: &Ctx<'_>) -> Result<(Component, CodeSource, Duration), LoadError> {
        let t = Instant::now();
        let (c, src) = self.compile(bytes, ctx.sha).map_err(|e| ctx.err(LoadErrorKind::Invalid, format!("is not a valid WebAssembly component: {e}")))?;
        Ok((c, src, t.elapsed()))
    }

    fn prepare(&self, bytes: &[u8], ctx: &Ctx<'_>, slot: Slot) -> Result<Prepared, LoadError> {
        check_magic(bytes, ctx)?;
        let (component, code, code_time) = self.compile_checked(bytes, ctx)?;
        self.prepare_component(component, ctx, slot, code, code_time)
    }

    fn prepare_component(&self, component: Component, ctx: &Ctx<'_>, slot: Slot, code: CodeSource, code_time: Duration) -> Result<Prepared, LoadError> {
        let surface = surface(&self.engine, &component);
        let export = find_export(&surface.exports, ctx)?;
        if export.interface != slot.interface() {
            return Err(ctx.err(LoadErrorKind::WrongWorld, format!("exports {} but the {} slot needs {}", export.full, slot.interface(), slot.wit_name())));
        }
        // Imports: only WASI preview 2 and the type-only `types` interface.
        let mut needs_wasi = false;
        let mut refused = Vec::new();
        for name in &surface.imports {
            if let Some(p) = parse_name(name) {
                if p.package.starts_with("wasi:") && p.version.starts_with("0.2.") {
                    needs_wasi = true;
                    continue;
                }
                if p.package == WIT_PACKAGE && p.interface == "types" && version_supported(&p.version) {
                    continue;
                }
            }
            refused.push(name.clone());
        }
        if !refused.is_empty() {
            return Err(
                ctx.err(LoadErrorKind::BadImports, format!("imports {} which the host does not provide (a model may import nothing, or WASI preview 2 interfaces wasi:*@0.2.x)", refused.join(", ")))
            );
        }
        let linker = if needs_wasi { &self.wasi_linker } else { &self.plain_linker };
        let pre = linker.instantiate_pre(&component).map_err(|e| ctx.err(LoadErrorKind::BadImports, format!("its imports cannot be satisfied ({}): {e}", surface.imports.join(", "))))?;
        Ok(Prepared { pre, needs_wasi, export, code, code_time })
    }
}

fn read(path: &Path) -> Result<Vec<u8>, LoadError> {
    std::fs::read(path).map_err(|e| LoadError { kind: LoadErrorKind::Io, path: path.display().to_string(), sha256: None, message: format!("cannot read: {e}") })
}

fn write_atomic(path: &Path, data: &[u8]) -> std::io::Result<()> {
    let dir = path.parent().unwrap_or(Path::new("."));
    std::fs::create_dir_all(dir)?;
    let tmp = dir.join(format!(".{}.{}.tmp", path.file_name().and_then(|n| n.to_str()).unwrap_or("cwasm"), std::process::id()));
    std::fs::write(&tmp, data)?;
    std::fs::rename(&tmp, path).inspect_err(|_| {
        let _ = std::fs::remove_file(&tmp);
    })
}

fn finish_info(info: &mut ModelInfo, bytes: &[u8], path: &str, sha: &str, export: &ExportName, world: &str, params: &[(String, f64)]) {
    info.kind = "wasm".into();
    info.source =
        Some(ModelSource { path: path.to_string(), size_bytes: bytes.len() as u64, sha256: sha.to_string(), wit_package: format!("{}@{}", export.package, export.version), world: world.to_string() });
    let mut values: Vec<(String, f64)> = info
        .params
        .iter()
        .map(|p| {
            let v = params.iter().rev().find(|(n, _)| *n == p.name).map_or(p.default_value, |(_, v)| *v);
            (p.name.clone(), v)
        })
        .collect();
    for (n, v) in params {
        if !values.iter().any(|(m, _)| m == n) {
            values.push((n.clone(), *v));
        }
    }
    info.param_values = values;
}

#[derive(Clone, Copy, PartialEq, Eq, Debug)]
enum Slot {
    Battery,
    Hvac,
}

impl Slot {
    fn interface(self) -> &'static str {
        match self {
            Slot::Battery => "battery",
            Slot::Hvac => "hvac",
        }
    }
    fn wit_name(self) -> &'static str {
        match self {
            Slot::Battery => v010::BATTERY_INTERFACE,
            Slot::Hvac => v010::HVAC_INTERFACE,
        }
    }
}

struct Prepared {
    pre: wasmtime::component::InstancePre<State>,
    needs_wasi: bool,
    export: ExportName,
    code: CodeSource,
    code_time: Duration,
}

/// `ns:pkg/iface@version`, split.
#[derive(Debug, Clone)]
struct ExportName {
    full: String,
    package: String,
    interface: String,
    version: String,
}

fn export_name(e: &ExportName, _iface: &str) -> String {
    e.full.clone()
}

fn parse_name(name: &str) -> Option<ExportName> {
    let (path, version) = match name.split_once('@') {
        Some((p, v)) => (p, v),
        None => (name, ""),
    };
    let (package, interface) = path.split_once('/')?;
    if !package.contains(':') {
        return None;
    }
    Some(ExportName { full: name.to_string(), package: package.to_string(), interface: interface.to_string(), version: version.to_string() })
}

/// `>=0.1.0, <0.2.0`.
fn version_supported(v: &str) -> bool {
    let core = v.split(['-', '+']).next().unwrap_or("");
    let mut it = core.split('.');
    matches!(
        (it.next(), it.next(), it.next(), it.next()),
        (Some("0"), Some("1"), Some(p), None) if !p.is_empty() && p.bytes().all(|b| b.is_ascii_digit())
    ) && !v.contains('-')
}

fn check_magic(bytes: &[u8], ctx: &Ctx<'_>) -> Result<(), LoadError> {
    if bytes.len() < 8 || &bytes[0..4] != b"\0asm" {
        return Err(
            ctx.err(LoadErrorKind::NotWasm, "is not a WebAssembly file (no \\0asm header); a model must be a WebAssembly component (.wasm) exporting vehron:models/battery or vehron:models/hvac")
        );
    }
    match bytes[4..8] {
        [1, 0, 0, 0] => Err(ctx.err(
            LoadErrorKind::CoreModule,
            "is a core WebAssembly module, not a component; componentise it with `wasm-tools component new` (with the wasi_snapshot_preview1 reactor adapter if it uses WASI), or build it for wasm32-wasip2",
        )),
        [_, _, 1, 0] => Ok(()),
        _ => Err(ctx.err(
            LoadErrorKind::Invalid,
            format!("is a WebAssembly binary of unknown version/layer {:?}", &bytes[4..8]),
        )),
    }
}

struct Surface {
    exports: Vec<String>,
    imports: Vec<String>,
}

fn surface(engine: &Engine, c: &Component) -> Surface {
    let ty = c.component_type();
    Surface { exports: ty.exports(engine).map(|(n, _)| n.to_string()).collect(), imports: ty.imports(engine).map(|(n, _)| n.to_string()).collect() }
}

fn find_export(exports: &[String], ctx: &Ctx<'_>) -> Result<ExportName, LoadError> {
    let ours: Vec<ExportName> = exports.iter().filter_map(|e| parse_name(e)).filter(|p| p.package == WIT_PACKAGE && (p.interface == "battery" || p.interface == "hvac")).collect();
    let Some(first) = ours.first() else {
        let list = if exports.is_empty() { "nothing".to_string() } else { exports.join(", ") };
        return Err(ctx.err(LoadErrorKind::WrongWorld, format!("exports {list}, not a vehron:models battery or hvac interface (supported: {SUPPORTED_RANGE})")));
    };
    if !version_supported(&first.version) {
        let v = if first.version.is_empty() { "(unversioned)".to_string() } else { first.version.clone() };
        return Err(ctx.err(
            LoadErrorKind::UnsupportedVersion,
            format!("exports {}, built against an unsupported version {WIT_PACKAGE}@{v} of the WIT (supported: {SUPPORTED_RANGE}); rebuild the model against wit/since_v0.1.0", first.full),
        ));
    }
    if ours.len() > 1 {
        return Err(ctx.err(
            LoadErrorKind::WrongWorld,
            format!("exports several model interfaces ({}); a component must fill exactly one slot", ours.iter().map(|o| o.full.as_str()).collect::<Vec<_>>().join(", ")),
        ));
    }
    Ok(first.clone())
}

// ---------------------------------------------------------------------
// Instances
// ---------------------------------------------------------------------

const DEAD: &str = "instance is unusable after an earlier trap";

struct Instance {
    store: Store<State>,
    dead: bool,
    captured: Option<(MemoryOutputPipe, MemoryOutputPipe)>,
}

impl Instance {
    fn deadline_ticks(d: Duration) -> u64 {
        (d.as_millis() / EPOCH_TICK.as_millis()).max(1) as u64 + 1
    }

    /// A load-time call: large budget, error converted to text (with the
    /// trap described in words).
    fn call_load<R>(&mut self, f: impl FnOnce(&mut Store<State>) -> wasmtime::Result<R>) -> Result<R, String> {
        if self.dead {
            return Err(DEAD.into());
        }
        let _ = self.store.set_fuel(LOAD_FUEL);
        self.store.set_epoch_deadline(Self::deadline_ticks(LOAD_DEADLINE));
        f(&mut self.store).map_err(|e| {
            self.dead = true;
            self.describe_trap(&e, LOAD_DEADLINE)
        })
    }

    /// A per-step call.
    #[inline]
    fn call<R>(&mut self, f: impl FnOnce(&mut Store<State>) -> wasmtime::Result<R>) -> Result<R, SlotError> {
        if self.dead {
            return Err(SlotError::Trap(DEAD.into()));
        }
        let _ = self.store.set_fuel(STEP_FUEL);
        self.store.set_epoch_deadline(Self::deadline_ticks(CALL_DEADLINE));
        match f(&mut self.store) {
            Ok(r) => Ok(r),
            Err(e) => {
                self.dead = true;
                Err(SlotError::Trap(self.describe_trap(&e, CALL_DEADLINE)))
            }
        }
    }

    fn stderr_tail(&self) -> String {
        let Some((_, err)) = &self.captured else { return String::new() };
        let bytes = err.contents();
        let text = String::from_utf8_lossy(&bytes);
        let text = text.trim_end();
        let lines: Vec<&str> = text.lines().map(str::trim).filter(|l| !l.is_empty() && !l.starts_with("note: run with `RUST_BACKTRACE")).collect();
        let tail = lines[lines.len().saturating_sub(6)..].join(" / ");
        if tail.len() > 1024 {
            let mut cut = tail.len() - 1024;
            while !tail.is_char_boundary(cut) {
                cut += 1;
            }
            tail[cut..].to_string()
        } else {
            tail
        }
    }

    fn describe_trap(&self, e: &wasmtime::Error, deadline: Duration) -> String {
        for cause in e.chain() {
            if let Some(m) = cause.downcast_ref::<MemoryLimitExceeded>() {
                return m.to_string();
            }
        }
        if let Some(t) = e.downcast_ref::<Trap>() {
            let tail = self.stderr_tail();
            return match t {
                Trap::OutOfFuel => "ran out of fuel (infinite loop?)".to_string(),
                Trap::Interrupt => {
                    format!("wall-clock deadline of {} ms exceeded", deadline.as_millis())
                }
                Trap::UnreachableCodeReached if !tail.is_empty() => format!("panicked: {tail}"),
                Trap::UnreachableCodeReached => {
                    let frames = backtrace_names(e);
                    if frames.is_empty() {
                        "unreachable (the guest panicked or aborted)".to_string()
                    } else {
                        format!("unreachable (the guest panicked or aborted) in {frames}")
                    }
                }
                Trap::StackOverflow => "stack overflow".to_string(),
                Trap::MemoryOutOfBounds => "out-of-bounds memory access".to_string(),
                Trap::IntegerDivisionByZero => "integer division by zero".to_string(),
                Trap::IntegerOverflow => "integer overflow".to_string(),
                Trap::BadConversionToInteger => "invalid float-to-integer conversion".to_string(),
                Trap::IndirectCallToNull | Trap::BadSignature => "invalid indirect call".to_string(),
                other => other.to_string(),
            };
        }
        // WASI `exit`, a failed grow forced to trap, a host error...
        let tail = self.stderr_tail();
        let mut msg = format!("{e:#}");
        if let Some(x) = e.downcast_ref::<wasmtime_wasi::I32Exit>() {
            msg = format!("called exit({})", x.0);
        }
        if tail.is_empty() {
            msg
        } else {
            format!("{msg}: {tail}")
        }
    }

    fn captured(&self) -> CapturedOutput {
        match &self.captured {
            Some((o, e)) => CapturedOutput { stdout: o.contents().to_vec(), stderr: e.contents().to_vec() },
            None => CapturedOutput::default(),
        }
    }
}

/// The innermost guest function names of a trap's wasm backtrace,
/// demangled, without hashes: `f <- g <- h`.
fn backtrace_names(e: &wasmtime::Error) -> String {
    let Some(bt) = e.downcast_ref::<wasmtime::WasmBacktrace>() else { return String::new() };
    let text = bt.to_string();
    let mut names = Vec::new();
    for line in text.lines() {
        let l = line.trim_start();
        let Some((idx, rest)) = l.split_once(':') else { continue };
        if idx.is_empty() || !idx.bytes().all(|b| b.is_ascii_digit()) {
            continue;
        }
        let name = rest.rsplit(" - ").next().unwrap_or(rest).trim();
        let name = name.split_once('!').map_or(name, |(_, n)| n);
        // Drop the `::h0123456789abcdef` hash of Rust symbols.
        let name = match name.rfind("::h") {
            Some(i) if name.len() - i == 19 => &name[..i],
            _ => name,
        };
        // Drop v0-mangling crate disambiguators: `std[a543996e6e7dbf1e]`.
        let mut clean = String::with_capacity(name.len());
        let mut depth = 0;
        for ch in name.chars() {
            match ch {
                '[' => depth += 1,
                ']' if depth > 0 => depth -= 1,
                _ if depth == 0 => clean.push(ch),
                _ => {}
            }
        }
        names.push(clean);
    }
    // Skip the panic / abort machinery of the guest's standard library.
    let runtime = |n: &str| ["std::", "core::", "alloc::", "__rustc::", "__rust", "rust_panic", "abort", "<std::", "<core::", "<alloc::"].iter().any(|p| n.starts_with(p));
    let user: Vec<&str> = names.iter().map(String::as_str).filter(|n| !runtime(n)).take(3).collect();
    if user.is_empty() {
        names.iter().take(3).cloned().collect::<Vec<_>>().join(" <- ")
    } else {
        user.join(" <- ")
    }
}

// ---------------------------------------------------------------------
// Slots
// ---------------------------------------------------------------------

/// A battery component in the battery slot.
///
/// `initial()` is not a guest call: it reports the pack at rest from the
/// setup — `soc = soc_init`, `ocv = terminal = nominal_voltage_v`, zero
/// current, zero loss and (unknown) zero power limits. The first `step`
/// returns the model's own values.
pub struct WasmBattery {
    inst: Instance,
    bindings: v010::battery_world::BatteryModel,
    info: ModelInfo,
    initial: BatteryOutput,
    n_channels: usize,
    stats: LoadStats,
}

impl WasmBattery {
    pub fn captured_output(&self) -> CapturedOutput {
        self.inst.captured()
    }
    pub fn load_stats(&self) -> LoadStats {
        self.stats
    }
    /// True after a trap; every call then fails without entering the guest.
    pub fn is_dead(&self) -> bool {
        self.inst.dead
    }
}

/// Stdout then stderr of a guest as text, `None` when both are empty.
fn output_text(c: &CapturedOutput) -> Option<String> {
    if c.stdout.is_empty() && c.stderr.is_empty() {
        return None;
    }
    let mut s = String::new();
    for (name, bytes) in [("stdout", &c.stdout), ("stderr", &c.stderr)] {
        if !bytes.is_empty() {
            s.push_str(&format!("--- {name} ---\n{}\n", String::from_utf8_lossy(bytes)));
        }
    }
    Some(s)
}

impl BatteryModel for WasmBattery {
    fn captured_output(&self) -> Option<String> {
        output_text(&self.captured_output())
    }

    fn info(&self) -> &ModelInfo {
        &self.info
    }

    fn initial(&self) -> BatteryOutput {
        self.initial
    }

    #[inline]
    fn step(&mut self, input: &BatteryInput) -> Result<BatteryOutput, SlotError> {
        let g = self.bindings.vehron_models_battery();
        let wi = v010::battery_input(input);
        match self.inst.call(|s| g.call_step(s, wi))? {
            Ok(o) => {
                let o = v010::battery_output(o);
                check_battery_output(&o)?;
                Ok(o)
            }
            Err(m) => Err(SlotError::Guest(m)),
        }
    }

    fn channels(&mut self, out: &mut [f64]) -> Result<(), SlotError> {
        if self.n_channels == 0 && out.is_empty() {
            return Ok(());
        }
        let g = self.bindings.vehron_models_battery();
        let v = self.inst.call(|s| g.call_channels(s))?;
        copy_channels(&v, out, self.n_channels)
    }
}

/// An HVAC component in the HVAC slot.
pub struct WasmHvac {
    inst: Instance,
    bindings: v010::hvac_world::HvacModel,
    info: ModelInfo,
    n_channels: usize,
    stats: LoadStats,
}

impl WasmHvac {
    pub fn captured_output(&self) -> CapturedOutput {
        self.inst.captured()
    }
    pub fn load_stats(&self) -> LoadStats {
        self.stats
    }
    pub fn is_dead(&self) -> bool {
        self.inst.dead
    }
}

impl HvacModel for WasmHvac {
    fn captured_output(&self) -> Option<String> {
        output_text(&self.captured_output())
    }

    fn info(&self) -> &ModelInfo {
        &self.info
    }

    #[inline]
    fn step(&mut self, input: &HvacInput) -> Result<HvacOutput, SlotError> {
        let g = self.bindings.vehron_models_hvac();
        let wi = v010::hvac_input(input);
        match self.inst.call(|s| g.call_step(s, wi))? {
            Ok(o) => {
                let o = v010::hvac_output(o);
                check_hvac_output(&o)?;
                Ok(o)
            }
            Err(m) => Err(SlotError::Guest(m)),
        }
    }

    fn channels(&mut self, out: &mut [f64]) -> Result<(), SlotError> {
        if self.n_channels == 0 && out.is_empty() {
            return Ok(());
        }
        let g = self.bindings.vehron_models_hvac();
        let v = self.inst.call(|s| g.call_channels(s))?;
        copy_channels(&v, out, self.n_channels)
    }
}

fn copy_channels(v: &[f64], out: &mut [f64], declared: usize) -> Result<(), SlotError> {
    if v.len() != declared || out.len() != declared {
        return Err(SlotError::BadOutput(format!("channels returned {} values; the model declares {declared} (buffer {})", v.len(), out.len())));
    }
    out.copy_from_slice(v);
    Ok(())
}

// ---------------------------------------------------------------------
// Inspection
// ---------------------------------------------------------------------

/// What `vehron model inspect` prints.
#[derive(Debug, Clone)]
pub struct Inspection {
    pub path: String,
    pub sha256: String,
    pub size_bytes: u64,
    /// `vehron:models`.
    pub package: String,
    /// e.g. `0.1.0`.
    pub version: String,
    /// `battery-model` or `hvac-model`.
    pub world: String,
    /// The exported interface, e.g. `vehron:models/battery@0.1.0`.
    pub interface: String,
    pub exports: Vec<String>,
    pub imports: Vec<String>,
    /// Imports WASI (gets the deterministic sandboxed WASI).
    pub uses_wasi: bool,
    /// `describe()`, with `source` filled and `param_values` the defaults.
    pub info: ModelInfo,
}

/// Same as [`Host::load_battery`].
pub fn load_battery(host: &Host, bytes: &[u8], display_path: &str, setup: &BatterySetup, params: &[(String, f64)]) -> Result<WasmBattery, LoadError> {
    host.load_battery(bytes, display_path, setup, params)
}

/// Same as [`Host::load_hvac`].
pub fn load_hvac(host: &Host, bytes: &[u8], display_path: &str, setup: &HvacSetup, params: &[(String, f64)]) -> Result<WasmHvac, LoadError> {
    host.load_hvac(bytes, display_path, setup, params)
}

/// Inspect with a throw-away host (default compiled-code cache). A caller
/// that already has a [`Host`] should use [`Host::inspect`].
pub fn inspect(bytes: &[u8], display_path: &str) -> Result<Inspection, LoadError> {
    let host = Host::new().map_err(|m| LoadError { kind: LoadErrorKind::Instantiate, path: display_path.into(), sha256: Some(sha256_hex(bytes)), message: m })?;
    host.inspect(bytes, display_path)
}

#[cfg(test)]
mod unit {
    use super::*;

    #[test]
    fn thread_bounds() {
        fn send<T: Send>() {}
        fn sync<T: Sync>() {}
        send::<Host>();
        sync::<Host>();
        send::<WasmBattery>();
        send::<WasmHvac>();
    }

    #[test]
    fn versions() {
        assert!(version_supported("0.1.0"));
        assert!(version_supported("0.1.7"));
        assert!(!version_supported("0.2.0"));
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
