//! Pinned and signed models through the whole binary: `model keygen`,
//! `model sign`, `model inspect`, and runs whose vehicle pins a model's
//! sha256 or names `trusted_signers:` (or gets `--require-signed`). Keys
//! are made by each test in its own temporary folder; no secret key is
//! committed. Models are copies of resources/models/*.wasm.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// Runs the binary in `dir`, with one compiled-code cache shared by the
/// tests (debug-built test runs would otherwise compile every component).
fn vehron(dir: &Path, args: &[&str]) -> Output {
    let cache = PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("signing-cache");
    Command::new(env!("CARGO_BIN_EXE_vehron")).args(args).current_dir(dir).stdin(std::process::Stdio::null()).env("XDG_CACHE_HOME", cache).output().expect("the binary runs")
}

fn text(o: &Output) -> (String, String) {
    (String::from_utf8_lossy(&o.stdout).into_owned(), String::from_utf8_lossy(&o.stderr).into_owned())
}

fn ok(o: &Output) -> String {
    let (out, err) = text(o);
    assert!(o.status.success(), "exit {:?}\nstdout:\n{out}\nstderr:\n{err}", o.status.code());
    out
}

/// Exit 2 and the stderr text.
fn refused(o: &Output) -> String {
    let (out, err) = text(o);
    assert_eq!(o.status.code(), Some(2), "stdout:\n{out}\nstderr:\n{err}");
    assert!(!err.contains("panicked"), "{err}");
    err
}

/// A temporary study folder: `models/battery.wasm` (a copy of the packaged
/// Rint component), a short testcase, and a vehicle written by `vehicle`.
struct Study {
    dir: tempfile::TempDir,
}

impl Study {
    fn new() -> Study {
        let dir = tempfile::tempdir().unwrap();
        std::fs::create_dir(dir.path().join("models")).unwrap();
        std::fs::copy(root().join("resources/models/rint_c_battery.wasm"), dir.path().join("models/battery.wasm")).unwrap();
        let testcase = "testcase:\n  name: \"Short parametric\"\nroute:\n  mode: parametric\n  distance_km: 0.3\n  target_speed_kmh: 40\nsimulation:\n  dt_s: 0.1\n";
        std::fs::write(dir.path().join("testcase.yaml"), testcase).unwrap();
        Study { dir }
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }

    /// The bench sedan with the wasm battery; `battery_extra` goes under
    /// `battery:` (a pin), `top` before everything (`trusted_signers:`).
    fn vehicle(&self, top: &str, battery_extra: &str) {
        let sedan = std::fs::read_to_string(root().join("tests/fixtures/bench_sedan.yaml")).unwrap();
        let battery = format!("  model: wasm\n  wasm_file: models/battery.wasm\n{battery_extra}");
        assert!(sedan.contains("  model: rint\n"));
        std::fs::write(self.path().join("vehicle.yaml"), format!("{top}{}", sedan.replacen("  model: rint\n", &battery, 1))).unwrap();
    }

    fn run(&self, extra: &[&str]) -> Output {
        let mut args = vec!["run", "vehicle.yaml", "testcase.yaml", "--output", "out", "--quiet"];
        args.extend_from_slice(extra);
        vehron(self.path(), &args)
    }

    /// Writes a key pair `name` / `name.pub`; returns (fingerprint, public key line).
    fn keygen(&self, name: &str) -> (String, String) {
        let out = ok(&vehron(self.path(), &["model", "keygen", "--output", name]));
        let public = std::fs::read_to_string(self.path().join(format!("{name}.pub"))).unwrap().trim().to_string();
        let fingerprint = out.lines().find_map(|l| l.strip_prefix("fingerprint ")).expect("keygen prints the fingerprint").trim().to_string();
        assert!(out.contains(&format!("trusted_signers: [\"{public}\"]")), "{out}");
        (fingerprint, public)
    }

    fn sign(&self, key: &str) -> String {
        ok(&vehron(self.path(), &["model", "sign", "models/battery.wasm", "--key", key]))
    }

    fn summary(&self) -> serde_json::Value {
        let packages: Vec<PathBuf> = std::fs::read_dir(self.path().join("out")).unwrap().map(|e| e.unwrap().path()).collect();
        assert_eq!(packages.len(), 1, "{packages:?}");
        serde_json::from_str(&std::fs::read_to_string(packages[0].join("summary.json")).unwrap()).unwrap()
    }

    fn no_package(&self) {
        assert!(!self.path().join("out").exists() || std::fs::read_dir(self.path().join("out")).unwrap().next().is_none(), "a package was written");
    }
}

#[test]
fn keygen_sign_inspect_and_a_trusted_run_records_the_signer() {
    let s = Study::new();
    let (fingerprint, public) = s.keygen("supplier");
    assert_eq!(fingerprint.len(), 16);
    #[cfg(unix)]
    {
        use std::os::unix::fs::PermissionsExt;
        assert_eq!(std::fs::metadata(s.path().join("supplier")).unwrap().permissions().mode() & 0o777, 0o600);
    }
    let refused_again = refused(&vehron(s.path(), &["model", "keygen", "--output", "supplier"]));
    assert!(refused_again.contains("already exists"), "{refused_again}");

    let unsigned = std::fs::read(s.path().join("models/battery.wasm")).unwrap();
    let signed_out = s.sign("supplier");
    assert!(signed_out.contains(&fingerprint) && signed_out.contains("before") && signed_out.contains("after"), "{signed_out}");
    let signed = std::fs::read(s.path().join("models/battery.wasm")).unwrap();
    assert_eq!(&signed[..unsigned.len()], &unsigned[..], "signing appends one section and changes nothing else");

    let inspect = ok(&vehron(s.path(), &["model", "inspect", "models/battery.wasm"]));
    assert!(inspect.contains(&format!("signer     {fingerprint} ({public}); the signature holds")), "{inspect}");
    let json: serde_json::Value = serde_json::from_str(&ok(&vehron(s.path(), &["model", "inspect", "--json", "models/battery.wasm"]))).unwrap();
    assert_eq!(json["signer"], serde_json::json!({"fingerprint": fingerprint, "public_key": public, "valid": true}));

    s.vehicle(&format!("trusted_signers: [\"{public}\"]\n"), "");
    ok(&s.run(&[]));
    let summary = s.summary();
    let battery = summary["models"].as_array().unwrap().iter().find(|m| m["slot"] == "battery").unwrap();
    let keys: Vec<&str> = battery.as_object().unwrap().keys().map(String::as_str).collect();
    assert_eq!(&keys[keys.len() - 2..], ["world", "signer"], "signer comes right after world");
    assert_eq!(battery["signer"], serde_json::json!({"fingerprint": fingerprint, "public_key": public, "valid": true}));
    assert_eq!(battery["sha256"], serde_json::json!(vehron_sha256(&signed)));
}

fn vehron_sha256(bytes: &[u8]) -> String {
    vehron_signing::sha256_hex(bytes)
}

#[test]
fn unsigned_and_foreign_models_are_refused_naming_the_fingerprints() {
    let s = Study::new();
    let (trusted_fp, trusted) = s.keygen("reviewer_trusts");
    let (other_fp, _) = s.keygen("someone_else");
    s.vehicle(&format!("trusted_signers: [\"{trusted}\"]\n"), "");

    let err = refused(&s.run(&[]));
    assert!(err.contains("vehicle.yaml:") && err.contains("battery.wasm_file") && err.contains("models/battery.wasm"), "{err}");
    assert!(err.contains("is unsigned") && err.contains(&trusted_fp), "{err}");
    s.no_package();

    s.sign("someone_else");
    let err = refused(&s.run(&[]));
    assert!(err.contains(&format!("is signed by {other_fp}")) && err.contains(&format!("trusted: {trusted_fp}")), "{err}");
    s.no_package();
    // validate applies the same policy without running.
    let err = refused(&vehron(s.path(), &["validate", "vehicle.yaml"]));
    assert!(err.contains(&other_fp), "{err}");
}

#[test]
fn require_signed_refuses_an_unsigned_model_and_accepts_its_signer() {
    let s = Study::new();
    let (fp, _) = s.keygen("k");
    s.vehicle("", "");
    let err = refused(&s.run(&["--require-signed", "k.pub"]));
    assert!(err.contains("is unsigned") && err.contains(&fp), "{err}");
    s.no_package();
    // The packaged wasm vehicle's models are unsigned too.
    let err = refused(&vehron(s.path(), &["run-example", "case_a_wasm_ecm_heat_pump", "wltc_class3b", "--require-signed", "k.pub", "--output", "out", "--quiet"]));
    assert!(err.contains("is unsigned"), "{err}");
    let err = refused(&s.run(&["--require-signed", "k"]));
    assert!(err.contains("secret key file"), "a secret key is not taken for a public one: {err}");
    s.sign("k");
    ok(&s.run(&["--require-signed", "k.pub"]));
    assert_eq!(s.summary()["models"][0]["signer"]["fingerprint"], serde_json::json!(fp));
}

/// A byte changed inside the code of a signed component: the file would
/// also fail to validate, but the refusal is the signature's, which proves
/// the check runs before compiling.
#[test]
fn tampered_code_is_caught_by_the_signature_before_compiling() {
    let s = Study::new();
    let (fp, _) = s.keygen("k");
    let unsigned_len = std::fs::metadata(s.path().join("models/battery.wasm")).unwrap().len() as usize;
    s.sign("k");
    let mut bytes = std::fs::read(s.path().join("models/battery.wasm")).unwrap();
    let mid = unsigned_len / 2;
    bytes[mid..mid + 16].fill(0xff);
    std::fs::write(s.path().join("models/battery.wasm"), &bytes).unwrap();
    // The same damage without the signature section is a compile error.
    std::fs::write(s.path().join("models/damaged_unsigned.wasm"), &bytes[..unsigned_len]).unwrap();
    let compile = refused(&vehron(s.path(), &["model", "inspect", "models/damaged_unsigned.wasm"]));
    assert!(compile.contains("not a valid WebAssembly component"), "{compile}");

    let want = format!("signature does not hold: the file changed after it was signed by {fp}");
    for o in [vehron(s.path(), &["model", "inspect", "models/battery.wasm"]), {
        s.vehicle("", "");
        s.run(&[])
    }] {
        let err = refused(&o);
        assert!(err.contains(&want), "{err}");
        assert!(!err.contains("not a valid WebAssembly component"), "{err}");
    }
    s.no_package();
}

#[test]
fn the_pin_line_from_inspect_works_and_a_mismatch_shows_both_hashes() {
    let s = Study::new();
    let inspect = ok(&vehron(s.path(), &["model", "inspect", "models/battery.wasm"]));
    let pin = inspect.lines().find_map(|l| l.strip_prefix("pin        ")).expect("inspect prints the pin line");
    let pin = pin.split("   (").next().unwrap().trim();
    let pinned_sha = vehron_sha256(&std::fs::read(s.path().join("models/battery.wasm")).unwrap());
    assert_eq!(pin, format!("wasm_sha256: \"{pinned_sha}\""));
    s.vehicle("", &format!("  {pin}\n"));
    ok(&s.run(&[]));

    // The same pin in capitals is the same pin.
    std::fs::remove_dir_all(s.path().join("out")).unwrap();
    s.vehicle("", &format!("  wasm_sha256: \"{}\"\n", pinned_sha.to_uppercase()));
    ok(&vehron(s.path(), &["validate", "vehicle.yaml"]));

    // Signing changes the shipped file, so the old pin no longer holds.
    s.keygen("k");
    s.sign("k");
    let now = vehron_sha256(&std::fs::read(s.path().join("models/battery.wasm")).unwrap());
    s.vehicle("", &format!("  {pin}\n"));
    let err = refused(&s.run(&[]));
    assert!(err.contains("vehicle.yaml:14:3: battery.wasm_sha256"), "the error is at the pin's line: {err}");
    assert!(err.contains(&pinned_sha) && err.contains(&now), "both hashes: {err}");
    assert!(err.contains(&format!("wasm_sha256: \"{now}\"")), "the line to paste: {err}");
    s.no_package();
}

#[test]
fn a_malformed_pin_is_a_located_error() {
    let s = Study::new();
    s.vehicle("", "  wasm_sha256: \"not-a-hash\"\n");
    let err = refused(&vehron(s.path(), &["validate", "vehicle.yaml"]));
    assert!(err.contains("vehicle.yaml:14:16: battery.wasm_sha256: expected a sha256 of 64 hex digits, found \"not-a-hash\""), "{err}");
    assert!(err.contains("hint:") && err.contains("vehron model inspect"), "{err}");
}

#[test]
fn sign_refuses_what_is_not_a_component_and_never_overwrites_with_output() {
    let s = Study::new();
    let (fp_a, _) = s.keygen("a");
    let (fp_b, _) = s.keygen("b");
    std::fs::write(s.path().join("module.wasm"), b"\0asm\x01\0\0\0").unwrap();
    let err = refused(&vehron(s.path(), &["model", "sign", "module.wasm", "--key", "a"]));
    assert!(err.contains("is not a WebAssembly component"), "{err}");
    let err = refused(&vehron(s.path(), &["model", "sign", "models/battery.wasm", "--key", "a.pub"]));
    assert!(err.contains("this is a public key"), "{err}");

    let original = std::fs::read(s.path().join("models/battery.wasm")).unwrap();
    ok(&vehron(s.path(), &["model", "sign", "models/battery.wasm", "--key", "a", "--output", "signed.wasm"]));
    assert_eq!(std::fs::read(s.path().join("models/battery.wasm")).unwrap(), original, "--output leaves the input alone");
    let err = refused(&vehron(s.path(), &["model", "sign", "models/battery.wasm", "--key", "b", "--output", "signed.wasm"]));
    assert!(err.contains("already exists"), "{err}");
    // Signing again in place replaces the signature.
    let again = ok(&vehron(s.path(), &["model", "sign", "signed.wasm", "--key", "b"]));
    assert!(again.contains(&format!("replaces the signature by {fp_a}")), "{again}");
    let inspect = ok(&vehron(s.path(), &["model", "inspect", "signed.wasm"]));
    assert!(inspect.contains(&format!("signer     {fp_b}")), "{inspect}");
    assert_eq!(std::fs::read(s.path().join("signed.wasm")).unwrap().len(), std::fs::read(s.path().join("models/battery.wasm")).unwrap().len() + 116);
}
