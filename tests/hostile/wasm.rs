//! The wasm host against hostile components and a hostile cache: a guest
//! that sleeps, overflows its stack or declares unusable channels; code
//! too large to compile; cache entries swapped, shared or refused.
//! Needs the fixtures built (`vehron-guest-build -- fixtures`).

use crate::common::*;
use std::os::unix::fs::PermissionsExt;
use std::path::{Path, PathBuf};
use std::time::Duration;

const DEADLINE: Duration = Duration::from_secs(180);
/// A sleeping guest must not make a run wait: far below one real sleep(1000).
const SLEEP_DEADLINE: Duration = Duration::from_secs(60);

fn fixture(name: &str) -> PathBuf {
    let p = repo().join("guest-models/out/fixtures").join(name);
    assert!(p.is_file(), "{} is missing: build the fixtures with `cargo run --release --locked --manifest-path guest-models/Cargo.toml -p vehron-guest-build -- fixtures`", p.display());
    p
}

fn shipped(name: &str) -> PathBuf {
    repo().join("resources/models").join(name)
}

/// A short parametric case whose battery is (a copy of) the component at
/// `wasm`, beside the vehicle file as a shared case would carry it, so the
/// case lies under its default root.
fn case(dir: &Path, wasm: &Path) {
    let local = format!("models/{}", wasm.file_name().expect("a file").to_string_lossy());
    std::fs::create_dir_all(dir.join("models")).expect("create models/");
    std::fs::copy(wasm, dir.join(&local)).expect("copy the component");
    let vehicle = std::fs::read_to_string(repo().join("tests/bad_input/wasm_infinite_loop/vehicle.yaml"))
        .expect("the template vehicle")
        .replace("../../../guest-models/out/fixtures/battery_infinite_loop.wasm", &local);
    write(dir, "vehicle.yaml", &vehicle);
    std::fs::copy(repo().join("tests/bad_input/wasm_infinite_loop/testcase.yaml"), dir.join("testcase.yaml")).expect("copy testcase");
}

fn run_case(dir: &Path, out: &str, extra: &[&str]) -> Run {
    run_case_within(dir, out, extra, DEADLINE)
}

fn run_case_within(dir: &Path, out: &str, extra: &[&str], deadline: Duration) -> Run {
    let mut args = vec!["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--output", out, "--quiet"];
    args.extend_from_slice(extra);
    vehron(dir, &args, deadline)
}

fn cache_dir(dir: &Path) -> PathBuf {
    dir.join(".cache/vehron/wasm")
}

fn entries(dir: &Path) -> Vec<PathBuf> {
    let mut v: Vec<PathBuf> = std::fs::read_dir(cache_dir(dir)).map(|r| r.flatten().map(|e| e.path()).filter(|p| p.extension().is_some_and(|x| x == "cwasm")).collect()).unwrap_or_default();
    v.sort();
    v
}

/// The one timeseries.csv under `out`.
fn timeseries(out: &Path) -> String {
    let dirs = visible_dirs(out);
    assert_eq!(dirs.len(), 1, "one package in {}", out.display());
    std::fs::read_to_string(dirs[0].join("timeseries.csv")).expect("timeseries.csv")
}

#[test]
fn sleeping_c_guest_does_not_block_the_host() {
    let t = tempfile::tempdir().unwrap();
    case(t.path(), &fixture("battery_c_sleeper.wasm"));
    let r = run_case_within(t.path(), "out", &[], SLEEP_DEADLINE);
    r.assert_ok();
    let csv = timeseries(&t.path().join("out"));
    let header: Vec<&str> = csv.lines().next().unwrap().split(',').collect();
    let col = header.iter().position(|h| h.starts_with("battery.virtual_clock")).unwrap_or_else(|| panic!("no virtual_clock_s column in {header:?}"));
    let last: f64 = csv.lines().last().unwrap().split(',').nth(col).unwrap().parse().unwrap();
    // One sleep(1000) per battery step: the guest's clock moved, ours did not wait.
    assert!(last >= 1000.0, "virtual clock after the run: {last} s");
}

#[test]
fn sleeping_guest_runs_are_deterministic() {
    let t = tempfile::tempdir().unwrap();
    case(t.path(), &fixture("battery_c_sleeper.wasm"));
    run_case_within(t.path(), "a", &[], SLEEP_DEADLINE).assert_ok();
    run_case_within(t.path(), "b", &[], SLEEP_DEADLINE).assert_ok();
    assert_eq!(timeseries(&t.path().join("a")), timeseries(&t.path().join("b")));
}

#[test]
fn guest_stack_overflow_is_called_a_stack_overflow() {
    let t = tempfile::tempdir().unwrap();
    case(t.path(), &fixture("battery_stack_overflow.wasm"));
    let r = run_case(t.path(), "out", &[]);
    r.assert_no_panic().assert_stderr_contains("stack overflow");
    assert_eq!(r.code, Some(1), "{}", r.stderr);
    assert!(!r.stderr.contains("out-of-bounds"), "{}", r.stderr);
}

#[test]
fn repeated_or_unsafe_channel_names_are_refused() {
    for (file, needle) in
        [("battery_channels_repeated.wasm", "channels[2] name \"v\" is declared twice"), ("battery_channel_with_comma.wasm", "channels[1] name \"a,b\" is not 1 to 64 characters of [a-z0-9_]")]
    {
        let t = tempfile::tempdir().unwrap();
        case(t.path(), &fixture(file));
        run_case(t.path(), "out", &[]).assert_refused().assert_stderr_contains(needle).assert_stderr_contains("CSV columns");
        assert!(entries(t.path()).is_empty(), "{file}: a refused component was cached");
    }
}

#[test]
fn shipped_channel_names_still_load() {
    let t = tempfile::tempdir().unwrap();
    case(t.path(), &shipped("ecm_2rc_battery.wasm"));
    run_case(t.path(), "out", &[]).assert_ok();
    assert!(timeseries(&t.path().join("out")).lines().next().unwrap().contains("v_rc1"));
}

/// A component holding one core module with `functions` bodies of
/// `body_bytes` `nop`s each: tiny to write, slow to compile.
fn component_with_code(functions: u32, body_bytes: u32) -> Vec<u8> {
    fn leb(mut v: u32, out: &mut Vec<u8>) {
        loop {
            let b = (v & 0x7f) as u8;
            v >>= 7;
            out.push(if v == 0 { b } else { b | 0x80 });
            if v == 0 {
                break;
            }
        }
    }
    fn section(id: u8, body: &[u8], out: &mut Vec<u8>) {
        out.push(id);
        leb(body.len() as u32, out);
        out.extend_from_slice(body);
    }
    let mut module = b"\0asm\x01\0\0\0".to_vec();
    section(1, &[1, 0x60, 0, 0], &mut module); // one type: () -> ()
    let mut funcs = Vec::new();
    leb(functions, &mut funcs);
    funcs.extend(std::iter::repeat_n(0u8, functions as usize));
    section(3, &funcs, &mut module);
    let mut body = Vec::new();
    leb(body_bytes, &mut body);
    body.push(0); // no locals
    body.extend(std::iter::repeat_n(0x01u8, body_bytes as usize - 2)); // nop
    body.push(0x0b); // end
    let mut code = Vec::new();
    leb(functions, &mut code);
    for _ in 0..functions {
        code.extend_from_slice(&body);
    }
    section(10, &code, &mut module);
    let mut component = b"\0asm\x0d\0\x01\0".to_vec();
    section(1, &module, &mut component); // a core module section
    component
}

#[test]
fn too_much_code_is_refused_before_compiling() {
    let t = tempfile::tempdir().unwrap();
    // 12 MiB of code in 24 functions: under the 16 MiB file cap, over the 8 MiB code cap.
    std::fs::write(t.path().join("big.wasm"), component_with_code(24, 512 << 10)).unwrap();
    let r = vehron(t.path(), &["model", "inspect", "big.wasm"], DEADLINE);
    r.assert_refused().assert_stderr_contains("over the 8 MiB cap on compiled code");
    assert!(r.wall < Duration::from_secs(20), "took {:?}", r.wall);
}

#[test]
fn one_huge_function_is_refused_before_compiling() {
    let t = tempfile::tempdir().unwrap();
    std::fs::write(t.path().join("huge_fn.wasm"), component_with_code(1, 3 << 20)).unwrap();
    vehron(t.path(), &["model", "inspect", "huge_fn.wasm"], DEADLINE).assert_refused().assert_stderr_contains("over the 1024 KiB cap on one function's code");
}

#[test]
fn oversized_component_file_is_refused_naming_the_cap() {
    let t = tempfile::tempdir().unwrap();
    let mut bytes = component_with_code(1, 16);
    bytes.resize(17 << 20, 0);
    std::fs::write(t.path().join("huge.wasm"), bytes).unwrap();
    vehron(t.path(), &["model", "inspect", "huge.wasm"], DEADLINE).assert_refused().assert_stderr_contains("limited to 16777216 bytes (16 MiB)");
}

#[test]
fn swapped_cache_entry_is_not_run() {
    let t = tempfile::tempdir().unwrap();
    let (ecm, rint) = (t.path().join("ecm"), t.path().join("rint"));
    for (d, m) in [(&ecm, "ecm_2rc_battery.wasm"), (&rint, "rint_c_battery.wasm")] {
        std::fs::create_dir_all(d).unwrap();
        case(d, &shipped(m));
    }
    // Both share one cache through XDG_CACHE_HOME of the first folder.
    let run = |d: &Path, out: &str| {
        let mut c = command(d, &["run", "--vehicle", "vehicle.yaml", "--testcase", "testcase.yaml", "--output", out, "--quiet"]);
        c.env("XDG_CACHE_HOME", t.path().join(".cache"));
        run_command(c, DEADLINE)
    };
    run(&ecm, "first").assert_ok();
    let ecm_entry = entries(t.path());
    assert_eq!(ecm_entry.len(), 1, "{ecm_entry:?}");
    run(&rint, "first").assert_ok();
    let rint_entry: Vec<PathBuf> = entries(t.path()).into_iter().filter(|e| *e != ecm_entry[0]).collect();
    assert_eq!(rint_entry.len(), 1);
    std::fs::copy(&rint_entry[0], &ecm_entry[0]).unwrap();
    run(&ecm, "second").assert_ok();
    assert_eq!(timeseries(&ecm.join("second")), timeseries(&ecm.join("first")), "the ECM vehicle ran other code from the cache");
}

#[test]
fn cache_is_private_and_holds_only_accepted_components() {
    let t = tempfile::tempdir().unwrap();
    case(t.path(), &fixture("battery_init_error.wasm"));
    run_case(t.path(), "out", &[]).assert_refused();
    assert!(entries(t.path()).is_empty(), "a component refused at init was cached");
    case(t.path(), &shipped("rint_c_battery.wasm"));
    run_case(t.path(), "out", &[]).assert_ok();
    let mode = |p: &Path| std::fs::metadata(p).unwrap().permissions().mode() & 0o777;
    assert_eq!(mode(&cache_dir(t.path())), 0o700);
    assert_eq!(mode(&t.path().join(".cache/vehron")), 0o700);
    let e = entries(t.path());
    assert_eq!(e.len(), 1);
    assert_eq!(mode(&e[0]), 0o600);
}

#[test]
fn shared_cache_folder_is_refused_and_the_run_goes_on() {
    let t = tempfile::tempdir().unwrap();
    case(t.path(), &shipped("rint_c_battery.wasm"));
    std::fs::create_dir_all(cache_dir(t.path())).unwrap();
    std::fs::set_permissions(cache_dir(t.path()), std::fs::Permissions::from_mode(0o777)).unwrap();
    let r = run_case(t.path(), "out", &[]);
    r.assert_ok().assert_stderr_contains("is writable by others").assert_stderr_contains("running without the compiled-code cache");
    assert_eq!(r.stderr.matches("running without").count(), 1, "{}", r.stderr);
    assert!(entries(t.path()).is_empty());
}

#[test]
fn symlinked_cache_entry_is_not_followed() {
    let t = tempfile::tempdir().unwrap();
    case(t.path(), &shipped("rint_c_battery.wasm"));
    run_case(t.path(), "a", &[]).assert_ok();
    let entry = entries(t.path()).pop().unwrap();
    // Someone replaces the entry with a link to a file of theirs.
    let planted = t.path().join("planted.cwasm");
    std::fs::rename(&entry, &planted).unwrap();
    std::os::unix::fs::symlink(&planted, &entry).unwrap();
    run_case(t.path(), "b", &[]).assert_ok();
    assert!(!std::fs::symlink_metadata(&entry).unwrap().file_type().is_symlink(), "the link was kept and followed");
}

#[test]
fn no_cache_flag_and_cache_commands() {
    let t = tempfile::tempdir().unwrap();
    case(t.path(), &shipped("rint_c_battery.wasm"));
    run_case(t.path(), "a", &["--no-cache"]).assert_ok();
    assert!(entries(t.path()).is_empty(), "--no-cache wrote the cache");
    run_case(t.path(), "b", &[]).assert_ok();
    assert_eq!(entries(t.path()).len(), 1);
    let info = vehron(t.path(), &["cache", "info"], DEADLINE);
    info.assert_ok();
    assert!(info.stdout.contains("entries    1"), "{}", info.stdout);
    vehron(t.path(), &["cache", "clear"], DEADLINE).assert_ok();
    assert!(entries(t.path()).is_empty());
}

#[test]
fn calibrate_runs_wasm_vehicles() {
    let t = tempfile::tempdir().unwrap();
    let vehicle = repo().join("resources/vehicles/case_a_wasm_ecm_heat_pump.yaml");
    let testcase = repo().join("resources/testcases/flat_highway_100kmh_25km.yaml");
    let out = t.path().join("calibrated.yaml");
    let (v, tc, o) = (vehicle.display().to_string(), testcase.display().to_string(), out.display().to_string());
    let r = vehron(t.path(), &["calibrate", "--vehicle", &v, "--testcase", &tc, "--param", "vehicle.drag_coefficient", "--bounds", "0.2", "0.35", "--target", "14", "--write", &o], DEADLINE);
    assert!(!r.stderr.contains("without the WebAssembly host"), "{}", r.stderr);
    r.assert_ok();
    let cd: f64 = r.stdout.trim().parse().expect("the solved value on stdout");
    assert!((0.2..0.35).contains(&cd), "{cd}");
    assert!(std::fs::read_to_string(&out).unwrap().contains("wasm_file: ../models/ecm_2rc_battery.wasm"));
}

#[test]
fn model_inspect_takes_packaged_names_from_anywhere() {
    let t = tempfile::tempdir().unwrap();
    for name in ["ecm_2rc_battery", "ecm_2rc_battery.wasm", "resources/models/ecm_2rc_battery.wasm"] {
        let r = vehron(t.path(), &["model", "inspect", name], DEADLINE);
        r.assert_ok();
        assert!(r.stdout.contains("packaged:ecm_2rc_battery.wasm") && r.stdout.contains("ecm-2rc-rust"), "{name}: {}", r.stdout);
    }
    vehron(t.path(), &["model", "inspect", "no_such_model"], DEADLINE).assert_refused().assert_stderr_contains("rint_c_battery.wasm");
}
