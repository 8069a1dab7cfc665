//! The deterministic, locked-down WASI a guest that imports `wasi:*` gets:
//! no files, env, args or network, a fixed wall clock, a virtual monotonic
//! clock, seeded randomness, stdout/stderr captured in memory.
//!
//! Sleeping never blocks the host: `subscribe-duration` / `subscribe-instant`
//! (what `nanosleep`, `sleep` and `poll` with a timeout come down to) move the
//! guest's virtual clock forward by the time asked and hand back a pollable
//! that is ready at once. Without that, a guest sleeping 1000 s inside a host
//! call would hold the thread past any epoch deadline, which only fires when
//! the guest is back in wasm code.

use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use wasmtime::component::{Linker, Resource, ResourceTable};
use wasmtime::StoreContextMut;
use wasmtime_wasi::p2::pipe::MemoryOutputPipe;
use wasmtime_wasi::p2::{DynPollable, Pollable};
use wasmtime_wasi::{WasiCtx, WasiCtxBuilder};

use crate::instance::State;
use crate::limits::CAPTURE_LIMIT;

/// The fixed wall-clock time guests see: 2000-01-01T00:00:00Z.
pub const FIXED_WALL_CLOCK_S: u64 = 946_684_800;
/// Start and per-read increment of the guest monotonic clock, ns.
pub const MONOTONIC_START_NS: u64 = 1_000_000_000;
pub const MONOTONIC_STEP_NS: u64 = 1_000;

/// The monotonic-clock interface as wasmtime-wasi 48 defines it in the
/// linker (its WIT is `wasi:clocks@0.2.12`); the sleep overrides replace
/// two of its functions under this exact name.
const MONOTONIC_CLOCK_INTERFACE: &str = "wasi:clocks/monotonic-clock@0.2.12";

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
/// runtime dies on a clock that never moves), never host-dependent. A
/// sleep moves it forward through the shared counter.
struct VirtualMonotonicClock {
    now_ns: Arc<AtomicU64>,
}

impl wasmtime_wasi::HostMonotonicClock for VirtualMonotonicClock {
    fn resolution(&self) -> u64 {
        MONOTONIC_STEP_NS
    }
    fn now(&self) -> u64 {
        self.now_ns.fetch_add(MONOTONIC_STEP_NS, Ordering::Relaxed)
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

/// Captured stdout / stderr of a WASI guest (empty for a guest without
/// WASI), each bounded to [`CAPTURE_LIMIT`] bytes.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct CapturedOutput {
    pub stdout: Vec<u8>,
    pub stderr: Vec<u8>,
}

/// The in-memory pipes a guest's stdout and stderr go to.
pub(crate) struct Pipes {
    pub stdout: MemoryOutputPipe,
    pub stderr: MemoryOutputPipe,
}

impl Pipes {
    pub fn captured(&self) -> CapturedOutput {
        CapturedOutput { stdout: self.stdout.contents().to_vec(), stderr: self.stderr.contents().to_vec() }
    }
}

/// A fresh WASI context for one instance, its pipes, and the handle of its
/// virtual clock.
pub(crate) fn new_context() -> (WasiCtx, Pipes, Arc<AtomicU64>) {
    let pipes = Pipes { stdout: MemoryOutputPipe::new(CAPTURE_LIMIT), stderr: MemoryOutputPipe::new(CAPTURE_LIMIT) };
    let clock = Arc::new(AtomicU64::new(MONOTONIC_START_NS));
    let mut b = WasiCtxBuilder::new();
    b.stdout(pipes.stdout.clone())
        .stderr(pipes.stderr.clone())
        .wall_clock(FixedWallClock)
        .monotonic_clock(VirtualMonotonicClock { now_ns: clock.clone() })
        .secure_random(wasmtime_wasi::Deterministic::new(seeded_bytes(0x5645_4852_4f4e_0001)))
        .insecure_random(wasmtime_wasi::Deterministic::new(seeded_bytes(0x5645_4852_4f4e_0002)))
        .insecure_random_seed(0x5645_4852_4f4e_0003)
        .allow_tcp(false)
        .allow_udp(false)
        .allow_ip_name_lookup(false)
        .socket_addr_check(|_, _| Box::pin(async { false }));
    (b.build(), pipes, clock)
}

/// A pollable that is ready as soon as it is polled.
struct ReadyNow;

#[wasmtime_wasi::async_trait]
impl Pollable for ReadyNow {
    async fn ready(&mut self) {}
}

fn ready_now(table: &mut ResourceTable) -> wasmtime::Result<Resource<DynPollable>> {
    let own = table.push(ReadyNow)?;
    wasmtime_wasi::p2::subscribe(table, own)
}

/// WASI preview 2 (synchronous), with sleeping made virtual.
pub(crate) fn add_to_linker(linker: &mut Linker<State>) -> wasmtime::Result<()> {
    wasmtime_wasi::p2::add_to_linker_sync(linker)?;
    // Defining over an existing name fails without shadowing: proof that
    // the name below is the one wasmtime-wasi uses (after an upgrade that
    // renames it, the host refuses to start instead of letting sleeps block).
    let probe = linker.instance(MONOTONIC_CLOCK_INTERFACE)?.func_wrap("subscribe-duration", |_: StoreContextMut<'_, State>, (_,): (u64,)| Ok((0u32,)));
    if probe.is_ok() {
        wasmtime::bail!("{MONOTONIC_CLOCK_INTERFACE} is not defined by wasmtime-wasi; update the sleep overrides to its monotonic-clock interface");
    }
    linker.allow_shadowing(true);
    let mut clock = linker.instance(MONOTONIC_CLOCK_INTERFACE)?;
    clock.func_wrap("subscribe-duration", |mut store: StoreContextMut<'_, State>, (duration_ns,): (u64,)| {
        let state = store.data_mut();
        state.clock_ns.fetch_add(duration_ns, Ordering::Relaxed);
        Ok((ready_now(&mut state.table)?,))
    })?;
    clock.func_wrap("subscribe-instant", |mut store: StoreContextMut<'_, State>, (when_ns,): (u64,)| {
        let state = store.data_mut();
        state.clock_ns.fetch_max(when_ns, Ordering::Relaxed);
        Ok((ready_now(&mut state.table)?,))
    })?;
    linker.allow_shadowing(false);
    Ok(())
}
