//! Hostile fixtures and error paths. Needs the guests built:
//! `cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- all`
//! (a missing fixture fails the test with that command).

mod common;
use common::*;

use vehron_core::slots::SlotError;
use vehron_wasm_host::{Budget, Host, LoadError, LoadErrorKind, WasmBattery, MAX_COMPONENT_BYTES};

fn load(host: &Host, name: &str) -> Result<WasmBattery, LoadError> {
    let (b, p) = fixture(name);
    host.load_battery(&b, &p, &battery_setup(), &[])
}

fn load_err(host: &Host, name: &str) -> LoadError {
    match load(host, name) {
        Ok(_) => panic!("{name} loaded but should have been refused"),
        Err(e) => {
            eprintln!("{name}: {e}");
            e
        }
    }
}

/// The control case loads and steps on this host.
fn assert_host_still_works(host: &Host) {
    let mut b = load(host, "battery_well_behaved.wasm").expect("well-behaved fixture loads");
    let o = bstep(&mut b, &battery_input(10_000.0)).expect("well-behaved step");
    assert!(o.current_a > 0.0 && o.soc < 0.8, "{o:?}");
}

fn trap_msg(r: Result<vehron_core::slots::BatteryOutput, SlotError>) -> String {
    match r {
        Err(SlotError::Trap(m)) => {
            eprintln!("trap: {m}");
            m
        }
        other => panic!("expected a trap, got {other:?}"),
    }
}

#[test]
fn junk_bytes_and_core_modules_are_refused_precisely() {
    let host = host();
    let e = host.load_battery(b"hello world, not wasm", "junk.wasm", &battery_setup(), &[]).err().unwrap();
    assert_eq!(e.kind, LoadErrorKind::NotWasm);
    let s = e.to_string();
    assert!(s.contains("junk.wasm") && s.contains("sha256 ") && s.contains("is not a WebAssembly file"), "{s}");

    let core = wat::parse_str("(module (func (export \"f\")))").unwrap();
    let e = host.load_battery(&core, "core.wasm", &battery_setup(), &[]).err().unwrap();
    assert_eq!(e.kind, LoadErrorKind::CoreModule);
    assert!(e.to_string().contains("is a core WebAssembly module, not a component; `vehron model build DIR` builds"), "{e}");
    assert!(!e.to_string().contains("wasm-tools"), "{e}");

    let e = host.load_battery(b"\0asm\x0d\x00\x01\x00garbage", "trunc.wasm", &battery_setup(), &[]).err().unwrap();
    assert_eq!(e.kind, LoadErrorKind::Invalid, "{e}");
    assert_host_still_works(&host);
}

#[test]
fn fixture_not_wasm_and_core_module() {
    let host = host();
    let e = load_err(&host, "not_wasm.wasm");
    assert_eq!(e.kind, LoadErrorKind::NotWasm, "{e}");
    let e = load_err(&host, "core_module.wasm");
    assert_eq!(e.kind, LoadErrorKind::CoreModule, "{e}");
    assert!(e.to_string().contains("core_module.wasm"), "{e}");
    assert_host_still_works(&host);
}

#[test]
fn a_component_claiming_0_2_0_with_the_0_1_shapes_is_refused_by_type() {
    let e = load_err(&host(), "battery_wit_0_2_0.wasm");
    assert_eq!(e.kind, LoadErrorKind::WrongWorld, "{e}");
    assert!(e.to_string().contains("does not match vehron:models/battery@0.2.0"), "{e}");
}

#[test]
fn unsupported_versions_are_refused_before_instantiation() {
    let host = host();
    let e = load_err(&host, "battery_wit_1_0_0.wasm");
    assert_eq!(e.kind, LoadErrorKind::UnsupportedVersion, "{e}");
    let s = e.to_string();
    assert!(s.contains("vehron:models/battery@1.0.0"), "{s}");
    assert!(s.contains("supported: vehron:models@>=0.1.0, <0.3.0"), "{s}");
    assert_host_still_works(&host);
}

#[test]
fn wrong_world_is_refused() {
    let host = host();
    let e = load_err(&host, "hvac_wrong_slot.wasm");
    assert_eq!(e.kind, LoadErrorKind::WrongWorld, "{e}");
    assert!(e.to_string().contains("exports vehron:models/hvac@0.1.0 but the battery slot needs vehron:models/battery@0.1.0"), "{e}");
    let (b, p) = fixture("battery_well_behaved.wasm");
    let e = host.load_hvac(&b, &p, &hvac_setup(), &[]).err().expect("battery in the hvac slot");
    assert_eq!(e.kind, LoadErrorKind::WrongWorld, "{e}");
    assert!(e.to_string().contains("exports vehron:models/battery@0.1.0 but the hvac slot needs vehron:models/hvac@0.1.0"), "{e}");
    assert_host_still_works(&host);
}

#[test]
fn init_error_is_the_guests_own_message() {
    let host = host();
    let e = load_err(&host, "battery_init_error.wasm");
    assert_eq!(e.kind, LoadErrorKind::GuestInit, "{e}");
    assert!(e.to_string().contains("cell voltage out of range"), "{e}");
    // Unknown parameter: refused by the host before the guest's init.
    let (b, p) = fixture("battery_well_behaved.wasm");
    let e = host.load_battery(&b, &p, &battery_setup(), &[scalar("bogus", 1.0)]).err().unwrap();
    assert_eq!(e.kind, LoadErrorKind::BadParams, "{e}");
    assert!(e.to_string().contains("unknown parameter `bogus`"), "{e}");
    assert_host_still_works(&host);
}

#[test]
fn infinite_loop_runs_out_of_fuel_and_the_instance_dies() {
    let host = host();
    let mut b = load(&host, "battery_infinite_loop.wasm").unwrap();
    let t = std::time::Instant::now();
    let m = trap_msg(bstep(&mut b, &battery_input(1000.0)));
    assert!(m.contains("ran out of fuel (infinite loop?)"), "{m}");
    assert!(t.elapsed().as_secs_f64() < 2.0);
    assert!(b.is_dead());
    let m = trap_msg(bstep(&mut b, &battery_input(1000.0)));
    assert_eq!(m, "instance is unusable after an earlier trap");
    assert_host_still_works(&host);
}

#[test]
fn memory_hog_hits_the_memory_limit() {
    let host = host();
    let mut b = load(&host, "battery_memory_hog.wasm").unwrap();
    let m = trap_msg(bstep(&mut b, &battery_input(1000.0)));
    assert!(m.contains("exceeded the 64 MiB memory limit"), "{m}");
    assert_eq!(trap_msg(bstep(&mut b, &battery_input(1.0))), "instance is unusable after an earlier trap");
    assert_host_still_works(&host);
}

#[test]
fn panic_with_wasi_reports_stderr() {
    let host = host();
    let mut b = load(&host, "battery_panic_stderr.wasm").unwrap();
    let m = trap_msg(bstep(&mut b, &battery_input(1000.0)));
    assert!(m.starts_with("panicked: "), "{m}");
    assert!(m.contains("fixture panic: cell 7 thermal runaway"), "{m}");
    let cap = b.captured_output();
    assert!(String::from_utf8_lossy(&cap.stderr).contains("thermal runaway"));
    assert_host_still_works(&host);
}

#[test]
fn panic_without_wasi_is_an_unreachable_trap() {
    let host = host();
    let mut b = load(&host, "battery_panic_trap.wasm").unwrap();
    let m = trap_msg(bstep(&mut b, &battery_input(1000.0)));
    assert!(m.contains("unreachable"), "{m}");
    assert!(m.contains("Guest>::step"), "function names from the backtrace: {m}");
    assert_eq!(b.captured_output(), Default::default());
    assert_host_still_works(&host);
}

#[test]
fn nan_and_out_of_range_outputs_are_bad_output() {
    let host = host();
    let mut b = load(&host, "battery_nan_current.wasm").unwrap();
    match bstep(&mut b, &battery_input(1000.0)) {
        Err(SlotError::BadOutput(m)) => assert!(m.contains("current-a is NaN"), "{m}"),
        other => panic!("{other:?}"),
    }
    let mut b = load(&host, "battery_soc_out_of_range.wasm").unwrap();
    match bstep(&mut b, &battery_input(1000.0)) {
        Err(SlotError::BadOutput(m)) => assert!(m.contains("soc is 1.7"), "{m}"),
        other => panic!("{other:?}"),
    }
    // A bad output is not a trap: the instance stays usable.
    assert!(!b.is_dead());
    assert_host_still_works(&host);
}

#[test]
fn wasi_sandbox_is_locked_down_and_deterministic() {
    let host = host();
    let e = load_err(&host, "wasi_probe.wasm");
    assert_eq!(e.kind, LoadErrorKind::GuestInit, "{e}");
    let s = e.to_string();
    eprintln!("{s}");
    assert!(s.contains("open /etc/hostname: denied"), "{s}");
    assert!(s.contains("read_dir .: denied"), "{s}");
    assert!(s.contains("wall clock: 946684800.000 s since 1970"), "{s}");
    assert!(s.contains("env: 0 vars, 0 args"), "{s}");
    assert!(!s.contains("monotonic clock: 0 ns"), "{s}");
    // Same report on a second, fresh instance: nothing host-dependent.
    let e2 = load_err(&host, "wasi_probe.wasm");
    assert_eq!(s, e2.to_string());
    let (b, p) = fixture("wasi_probe.wasm");
    let i = host.inspect(&b, &p).unwrap();
    assert!(i.uses_wasi);
    assert!(i.imports.iter().any(|n| n.starts_with("wasi:")), "{:?}", i.imports);
    assert!(i.info.description.contains("open /etc/hostname: denied"), "{}", i.info.description);
    assert_host_still_works(&host);
}

#[test]
fn all_hostile_fixtures_on_one_host() {
    // Every fixture in sequence on one host; the control case still runs.
    let host = host();
    for f in ["not_wasm.wasm", "core_module.wasm", "battery_wit_0_2_0.wasm", "battery_wit_1_0_0.wasm", "hvac_wrong_slot.wasm", "battery_init_error.wasm", "wasi_probe.wasm"] {
        assert!(load(&host, f).is_err(), "{f}");
    }
    for f in ["battery_infinite_loop.wasm", "battery_memory_hog.wasm", "battery_panic_stderr.wasm", "battery_panic_trap.wasm", "battery_nan_current.wasm", "battery_soc_out_of_range.wasm"] {
        let mut b = load(&host, f).unwrap();
        assert!(bstep(&mut b, &battery_input(5000.0)).is_err(), "{f}");
    }
    assert_host_still_works(&host);
}

#[test]
fn stack_overflow_in_linear_memory_is_called_so() {
    let host = host();
    let mut b = load(&host, "battery_stack_overflow.wasm").unwrap();
    let m = trap_msg(bstep(&mut b, &battery_input(1000.0)));
    assert!(m.starts_with("stack overflow"), "{m}");
    assert_host_still_works(&host);
}

#[test]
fn epoch_deadline_stops_a_guest_that_fuel_would_not() {
    // Fuel raised out of reach, so only the wall-clock deadline can end
    // the infinite loop: this reaches the epoch path on its own.
    let budget = Budget { step_fuel: u64::MAX / 2, call_deadline: std::time::Duration::from_millis(200), ..Budget::default() };
    let host = host().with_budget(budget);
    let mut b = load(&host, "battery_infinite_loop.wasm").unwrap();
    let m = trap_msg(bstep(&mut b, &battery_input(1000.0)));
    assert_eq!(m, "wall-clock deadline of 200 ms exceeded");
    assert!(b.is_dead());
}

#[test]
fn bad_channel_names_are_refused_at_load() {
    let host = host();
    for (f, needle) in
        [("battery_channels_repeated.wasm", "channels[2] name \"v\" is declared twice"), ("battery_channel_with_comma.wasm", "channels[1] name \"a,b\" is not 1 to 64 characters of [a-z0-9_]")]
    {
        let e = load_err(&host, f);
        assert_eq!(e.kind, LoadErrorKind::InvalidDescription, "{e}");
        assert!(e.to_string().contains(needle), "{e}");
    }
}

#[test]
fn sleeping_c_guest_advances_its_virtual_clock_only() {
    let host = host();
    let t = std::time::Instant::now();
    let mut b = load(&host, "battery_c_sleeper.wasm").expect("nanosleep(1000 s) in init returns, the clock moved 1000 s");
    let mut ch = [0.0];
    for _ in 0..3 {
        vehron_core::slots::BatteryModel::step(&mut b, &battery_input(1000.0), &mut ch).unwrap();
    }
    assert!(ch[0] >= 3000.0, "{ch:?}");
    assert!(t.elapsed().as_secs() < 60, "{:?}", t.elapsed());
}

#[test]
fn oversized_bytes_are_refused_before_compiling() {
    let host = uncached_host();
    let mut bytes = b"\0asm\x0d\0\x01\0".to_vec();
    bytes.resize(MAX_COMPONENT_BYTES + 1, 0);
    let e = host.load_battery(&bytes, "big.wasm", &battery_setup(), &[]).err().unwrap();
    assert_eq!(e.kind, LoadErrorKind::TooLarge, "{e}");
    assert!(e.to_string().contains("over the 16 MiB cap"), "{e}");
}
