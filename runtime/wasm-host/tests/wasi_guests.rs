//! The C (Rint) and Go (thermostat) guests, componentised with the WASI
//! preview-1 reactor adapter: they import `wasi:*` preview-2 interfaces and
//! run in the deterministic sandbox. Needs the guests built:
//! `cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- all`
//! (or `-- examples --out DIR` and `VEHRON_GUEST_DIR=DIR`).

mod common;
use common::*;

use vehron_core::slots::{BatteryModel, HvacModel};

#[test]
fn c_rint_battery_runs_in_the_wasi_sandbox_and_matches_the_rust_rint() {
    let host = host();
    let (b, p) = guest("rint_c_battery.wasm");
    let i = host.inspect(&b, &p).unwrap();
    assert_eq!(i.world, "battery-model");
    let mut c = host.load_battery(&b, &p, &battery_setup(), &[]).unwrap();
    assert_eq!(c.info().kind, "wasm");
    let (rb, rp) = fixture("battery_well_behaved.wasm");
    let mut r = host.load_battery(&rb, &rp, &battery_setup(), &[]).unwrap();
    for k in 0..3000 {
        let x = bstep(&mut c, &battery_input(demand(k))).unwrap();
        let y = bstep(&mut r, &battery_input(demand(k))).unwrap();
        let close = |a: f64, b: f64| (a - b).abs() <= 1e-9 * a.abs().max(b.abs()).max(1.0);
        assert!(close(x.soc, y.soc) && close(x.current_a, y.current_a), "step {k}: C {x:?} vs Rust {y:?}");
    }
}

#[test]
fn go_thermostat_hvac_runs_and_is_deterministic() {
    let host = host();
    let (b, p) = guest("thermostat_go_hvac.wasm");
    let i = host.inspect(&b, &p).unwrap();
    assert_eq!(i.world, "hvac-model");
    assert!(i.uses_wasi, "{:?}", i.imports);
    let mut a = host.load_hvac(&b, &p, &hvac_setup(), &[]).unwrap();
    let mut c = host.load_hvac(&b, &p, &hvac_setup(), &[]).unwrap();
    let (mut ta, mut tc) = (283.15, 283.15);
    let mut cha = vec![0.0; a.info().channels.len()];
    let mut chc = cha.clone();
    for k in 0..2000 {
        let x = a.step(&hvac_input(ta), &mut cha).unwrap_or_else(|e| panic!("step {k}: {e}; output {:?}", a.captured_output()));
        let y = c.step(&hvac_input(tc), &mut chc).unwrap();
        assert_eq!(x.electrical_power_w.to_bits(), y.electrical_power_w.to_bits(), "step {k}");
        assert_eq!(x.cabin_temp_k.to_bits(), y.cabin_temp_k.to_bits(), "step {k}");
        ta = x.cabin_temp_k;
        tc = y.cabin_temp_k;
        assert_eq!(cha, chc);
    }
    assert!(ta > 283.15, "cabin {ta}");
    assert_eq!(a.captured_output(), c.captured_output());
}
