//! Every bound the sandbox puts on a guest, in one place: what a component
//! may be before it is compiled, and what an instance may use while it runs.
//!
//! Before compiling (a compiler given 30 MB of code runs for many seconds
//! and may take gigabytes, so size is refused up front):
//! * the component file: at most [`MAX_COMPONENT_BYTES`];
//! * its core modules together: at most [`MAX_CODE_BYTES`] of code-section
//!   bytes, [`MAX_FUNCTIONS`] function bodies, none above
//!   [`MAX_FUNCTION_BODY_BYTES`] (measured with `wasmparser`, no validation).
//!
//! While running, per instance: fuel and a wall-clock deadline per call
//! ([`Budget`]), a memory cap, table / instance caps, a wasm stack cap.

use std::time::Duration;

use crate::error::MemoryLimitExceeded;

/// Largest component file the host compiles: 16 MiB (the config loader
/// refuses larger `.wasm` files while reading; this covers callers that
/// pass bytes directly). The largest shipped model (Go) is 1.9 MB.
pub const MAX_COMPONENT_BYTES: usize = 16 << 20;
/// Largest total code-section size over all core modules: 8 MiB. The Go
/// guest, the biggest shipped kind, has 1.2 MiB (1 340 functions, the
/// largest 12 KiB).
pub const MAX_CODE_BYTES: u64 = 8 << 20;
/// Most function bodies over all core modules.
pub const MAX_FUNCTIONS: u64 = 100_000;
/// Largest single function body: 1 MiB. Compile memory grows with the
/// size of a function, so one huge body is the cheapest way to exhaust it.
pub const MAX_FUNCTION_BODY_BYTES: u64 = 1 << 20;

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

/// Fuel and wall-clock deadlines of the calls into a guest. The defaults
/// are the constants above; a test may raise the fuel to reach a
/// deadline ([`crate::Host::with_budget`]).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Budget {
    pub load_fuel: u64,
    pub step_fuel: u64,
    pub load_deadline: Duration,
    pub call_deadline: Duration,
}

impl Default for Budget {
    fn default() -> Self {
        Budget { load_fuel: LOAD_FUEL, step_fuel: STEP_FUEL, load_deadline: LOAD_DEADLINE, call_deadline: CALL_DEADLINE }
    }
}

/// Epoch ticks for a deadline (one more than the quotient, so a deadline
/// is never shorter than asked).
pub(crate) fn deadline_ticks(d: Duration) -> u64 {
    (d.as_millis() / EPOCH_TICK.as_millis()).max(1) as u64 + 1
}

/// The store's resource limiter: memory summed over all memories.
pub(crate) struct StoreLimits {
    pub memory_total: usize,
}

impl wasmtime::ResourceLimiter for StoreLimits {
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

/// How much code a component carries, summed over its core modules.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct CodeSize {
    pub code_bytes: u64,
    pub functions: u64,
    pub largest_function_bytes: u64,
}

/// Measures the code of every core module in `bytes` (nested ones too)
/// without validating; `None` when the binary does not parse (the
/// compiler then reports why).
pub fn measure_code(bytes: &[u8]) -> Option<CodeSize> {
    let mut size = CodeSize::default();
    for payload in wasmparser::Parser::new(0).parse_all(bytes) {
        match payload.ok()? {
            wasmparser::Payload::CodeSectionStart { count, size: section_bytes, .. } => {
                size.code_bytes += u64::from(section_bytes);
                size.functions += u64::from(count);
            }
            wasmparser::Payload::CodeSectionEntry(body) => {
                size.largest_function_bytes = size.largest_function_bytes.max(body.range().len() as u64);
            }
            _ => {}
        }
        if size.code_bytes > MAX_CODE_BYTES || size.functions > MAX_FUNCTIONS {
            break;
        }
    }
    Some(size)
}

/// Refuses a component over a cap, with a message naming the cap.
pub(crate) fn check_size(bytes: &[u8]) -> Result<(), String> {
    if bytes.len() > MAX_COMPONENT_BYTES {
        return Err(format!("is {} bytes, over the {} MiB cap on model components; refused before compiling", bytes.len(), MAX_COMPONENT_BYTES >> 20));
    }
    let Some(size) = measure_code(bytes) else { return Ok(()) };
    if size.code_bytes > MAX_CODE_BYTES {
        return Err(format!("carries over {} bytes of code, over the {} MiB cap on compiled code; refused before compiling", size.code_bytes, MAX_CODE_BYTES >> 20));
    }
    if size.functions > MAX_FUNCTIONS {
        return Err(format!("has over {} functions, over the cap of {MAX_FUNCTIONS}; refused before compiling", size.functions));
    }
    if size.largest_function_bytes > MAX_FUNCTION_BODY_BYTES {
        return Err(format!("has a function of {} bytes, over the {} KiB cap on one function's code; refused before compiling", size.largest_function_bytes, MAX_FUNCTION_BODY_BYTES >> 10));
    }
    Ok(())
}
