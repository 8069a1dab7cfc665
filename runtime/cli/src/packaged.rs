//! Vehicles, testcases, drive cycles and models built into the binary.

use std::path::Path;
use vehron_config::FileSource;

include!(concat!(env!("OUT_DIR"), "/packaged.rs"));

/// `(kind, file name, bytes)` of every packaged file of a kind.
pub fn of_kind(kind: &str) -> impl Iterator<Item = (&'static str, &'static [u8])> + '_ {
    PACKAGED.iter().filter(move |(k, _, _)| *k == kind).map(|(_, n, b)| (*n, *b))
}

/// Finds a packaged vehicle or testcase by stem, `.yaml` optional.
pub fn find(kind: &str, name: &str) -> Option<(&'static str, &'static [u8])> {
    let stem = name.strip_suffix(".yaml").unwrap_or(name);
    of_kind(kind).find(|(n, _)| n.strip_suffix(".yaml") == Some(stem))
}

/// Stems of the YAML files of a kind: the vehicles or testcases one can
/// run (a vehicle's data tables sit beside it but are not vehicles).
pub fn stems(kind: &str) -> Vec<&'static str> {
    of_kind(kind).filter_map(|(n, _)| n.strip_suffix(".yaml")).collect()
}

/// Fallback for files a config references by name: packaged drive
/// cycles, motor maps and models, matched on the file name.
pub fn lookup(kind: &str, rel: &str) -> Option<(&'static str, &'static [u8])> {
    let folder = match kind {
        "drive_cycle" => "drive_cycles",
        "wasm" => "models",
        // A vehicle's own data files (parameter tables, motor maps) are
        // packaged beside it.
        "param_table" | "motor_map" => "vehicles",
        // A sweep file's bases named without a folder (`wltc_class3b`).
        "vehicle" => "vehicles",
        "testcase" => "testcases",
        _ => return None,
    };
    let name = Path::new(rel).file_name()?.to_str()?;
    of_kind(folder).find(|(n, _)| *n == name)
}

/// Resolves references of a packaged example inside the package only,
/// so a stray local file cannot stand in for packaged data.
pub struct PackagedOnly;

impl FileSource for PackagedOnly {
    fn read(&self, _base: &Path, rel: &str, kind: &str) -> Result<(String, Vec<u8>), String> {
        lookup(kind, rel).map(|(n, b)| (format!("packaged:{n}"), b.to_vec())).ok_or_else(|| format!("packaged file `{rel}` not found"))
    }
}
