//! One guest instance in its own store: the per-call budget, and traps put
//! into words. After a trap an instance is dead: later calls return
//! `SlotError::Trap("instance is unusable after an earlier trap")`.

use std::sync::atomic::AtomicU64;
use std::sync::Arc;
use std::time::Duration;

use vehron_core::slots::SlotError;
use wasmtime::component::ResourceTable;
use wasmtime::{Engine, Store, Trap};
use wasmtime_wasi::{WasiCtx, WasiCtxView, WasiView};

use crate::error::MemoryLimitExceeded;
use crate::limits::{deadline_ticks, Budget, StoreLimits};
use crate::wasi::{self, CapturedOutput, Pipes, MONOTONIC_START_NS};

const DEAD: &str = "instance is unusable after an earlier trap";

/// Guest addresses this high cannot be heap (memory is capped far below):
/// a fault there is a shadow stack that ran below address 0 and wrapped.
const WRAPPED_STACK_ADDRESS: u64 = 0xFF00_0000;
/// This many frames of one function on top of a bad memory access mean
/// the guest recursed until its stack ran out (wasmtime keeps the top 20
/// frames of a backtrace).
const RECURSION_FRAMES: usize = 12;

/// What a store holds: WASI (for guests that import it), resources, limits.
pub(crate) struct State {
    wasi: Option<WasiCtx>,
    pub table: ResourceTable,
    limits: StoreLimits,
    /// The guest's virtual monotonic clock, ns (shared with its WASI clock).
    pub clock_ns: Arc<AtomicU64>,
}

impl WasiView for State {
    fn ctx(&mut self) -> WasiCtxView<'_> {
        WasiCtxView { ctx: self.wasi.as_mut().expect("WASI used by a guest linked without WASI"), table: &mut self.table }
    }
}

pub(crate) struct Instance {
    pub store: Store<State>,
    pub dead: bool,
    pipes: Option<Pipes>,
    budget: Budget,
}

impl Instance {
    pub fn new(engine: &Engine, needs_wasi: bool, budget: Budget) -> Instance {
        let (wasi, pipes, clock_ns) = if needs_wasi {
            let (ctx, pipes, clock) = wasi::new_context();
            (Some(ctx), Some(pipes), clock)
        } else {
            (None, None, Arc::new(AtomicU64::new(MONOTONIC_START_NS)))
        };
        let state = State { wasi, table: ResourceTable::new(), limits: StoreLimits { memory_total: 0 }, clock_ns };
        let mut store = Store::new(engine, state);
        store.limiter(|s| &mut s.limits);
        store.epoch_deadline_trap();
        Instance { store, dead: false, pipes, budget }
    }

    /// A load-time call: large budget, error converted to text (with the
    /// trap described in words).
    pub fn call_load<R>(&mut self, f: impl FnOnce(&mut Store<State>) -> wasmtime::Result<R>) -> Result<R, String> {
        if self.dead {
            return Err(DEAD.into());
        }
        let _ = self.store.set_fuel(self.budget.load_fuel);
        self.store.set_epoch_deadline(deadline_ticks(self.budget.load_deadline));
        f(&mut self.store).map_err(|e| {
            self.dead = true;
            self.describe_trap(&e, self.budget.load_deadline)
        })
    }

    /// Instantiation under the load budget. `Err((message, trapped))`:
    /// an error that is not a trap (nor a limit) is the component's
    /// exports not having the world's types, which wasmtime finds here.
    pub fn instantiate_load<R>(&mut self, f: impl FnOnce(&mut Store<State>) -> wasmtime::Result<R>) -> Result<R, (String, bool)> {
        let mut trapped = true;
        self.call_load(|s| f(s).inspect_err(|e| trapped = e.downcast_ref::<Trap>().is_some() || e.chain().any(|c| c.downcast_ref::<MemoryLimitExceeded>().is_some()))).map_err(|m| (m, trapped))
    }

    /// A per-step call.
    #[inline]
    pub fn call<R>(&mut self, f: impl FnOnce(&mut Store<State>) -> wasmtime::Result<R>) -> Result<R, SlotError> {
        if self.dead {
            return Err(SlotError::Trap(DEAD.into()));
        }
        let _ = self.store.set_fuel(self.budget.step_fuel);
        self.store.set_epoch_deadline(deadline_ticks(self.budget.call_deadline));
        match f(&mut self.store) {
            Ok(r) => Ok(r),
            Err(e) => {
                self.dead = true;
                Err(SlotError::Trap(self.describe_trap(&e, self.budget.call_deadline)))
            }
        }
    }

    pub fn captured(&self) -> CapturedOutput {
        self.pipes.as_ref().map(Pipes::captured).unwrap_or_default()
    }

    fn stderr_tail(&self) -> String {
        let Some(pipes) = &self.pipes else { return String::new() };
        let bytes = pipes.stderr.contents();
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
            return self.describe_wasm_trap(*t, e, deadline);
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

    fn describe_wasm_trap(&self, t: Trap, e: &wasmtime::Error, deadline: Duration) -> String {
        match t {
            Trap::OutOfFuel => "ran out of fuel (infinite loop?)".to_string(),
            Trap::Interrupt => format!("wall-clock deadline of {} ms exceeded", deadline.as_millis()),
            Trap::UnreachableCodeReached => {
                let tail = self.stderr_tail();
                if !tail.is_empty() {
                    return format!("panicked: {tail}");
                }
                let frames = backtrace_names(e);
                if frames.is_empty() {
                    "unreachable (the guest panicked or aborted)".to_string()
                } else {
                    format!("unreachable (the guest panicked or aborted) in {frames}")
                }
            }
            Trap::StackOverflow => "stack overflow".to_string(),
            Trap::MemoryOutOfBounds => match (recursion(e), fault_address(e)) {
                (Some(name), _) => format!("stack overflow: {name} recursed until the guest's stack in linear memory ran out"),
                (None, Some(a)) if a >= WRAPPED_STACK_ADDRESS => "stack overflow (the guest's stack in linear memory ran past address 0)".to_string(),
                _ => "out-of-bounds memory access".to_string(),
            },
            Trap::IntegerDivisionByZero => "integer division by zero".to_string(),
            Trap::IntegerOverflow => "integer overflow".to_string(),
            Trap::BadConversionToInteger => "invalid float-to-integer conversion".to_string(),
            Trap::IndirectCallToNull | Trap::BadSignature => "invalid indirect call".to_string(),
            other => other.to_string(),
        }
    }
}

/// The function and depth of a runaway recursion at the top of a trap's
/// backtrace. Guests keep their own stack in linear memory, so when it
/// runs out the trap is a bad memory access, not wasm's `StackOverflow`
/// (which only covers the engine's call stack); the backtrace tells them
/// apart.
fn recursion(e: &wasmtime::Error) -> Option<String> {
    let bt = e.downcast_ref::<wasmtime::WasmBacktrace>()?;
    let names: Vec<String> = bt.to_string().lines().filter_map(frame_name).collect();
    // The faulting frame may be a helper (memset...) called by the recursion.
    let (start, depth) = (0..names.len().min(4)).map(|i| (i, names[i..].iter().take_while(|n| **n == names[i]).count())).max_by_key(|(_, d)| *d)?;
    (depth >= RECURSION_FRAMES).then(|| names[start].clone())
}

/// The guest address of a memory fault, from the context wasmtime attaches
/// ("memory fault at wasm address 0x... in linear memory of size 0x...").
fn fault_address(e: &wasmtime::Error) -> Option<u64> {
    e.chain().find_map(|cause| {
        let text = cause.to_string();
        let hex = text.strip_prefix("memory fault at wasm address 0x")?;
        let end = hex.find(|c: char| !c.is_ascii_hexdigit()).unwrap_or(hex.len());
        u64::from_str_radix(&hex[..end], 16).ok()
    })
}

/// The innermost guest function names of a trap's wasm backtrace,
/// demangled, without hashes: `f <- g <- h`.
fn backtrace_names(e: &wasmtime::Error) -> String {
    let Some(bt) = e.downcast_ref::<wasmtime::WasmBacktrace>() else { return String::new() };
    let names: Vec<String> = bt.to_string().lines().filter_map(frame_name).collect();
    // Skip the panic / abort machinery of the guest's standard library.
    let runtime = |n: &str| ["std::", "core::", "alloc::", "__rustc::", "__rust", "rust_panic", "abort", "<std::", "<core::", "<alloc::"].iter().any(|p| n.starts_with(p));
    let user: Vec<&str> = names.iter().map(String::as_str).filter(|n| !runtime(n)).take(3).collect();
    if user.is_empty() {
        names.iter().take(3).cloned().collect::<Vec<_>>().join(" <- ")
    } else {
        user.join(" <- ")
    }
}

/// `  3: 0x1234 - module!name::h0123…` -> `name`, without hash or crate
/// disambiguators; `None` for lines that are not frames.
fn frame_name(line: &str) -> Option<String> {
    let l = line.trim_start();
    let (idx, rest) = l.split_once(':')?;
    if idx.is_empty() || !idx.bytes().all(|b| b.is_ascii_digit()) {
        return None;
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
    Some(clean)
}

/// Stdout then stderr of a guest as text, `None` when both are empty.
pub(crate) fn output_text(c: &CapturedOutput) -> Option<String> {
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
