//! The case folder's name, derived from the inputs' names so that it
//! always fits a file system: names are bounded at load (120 characters)
//! but a folder name must also survive the `_NNN` counter, the hidden
//! `.partial-PID` working name and long parent paths, so it is cut to
//! [`MAX_CASE_NAME_BYTES`] and a short hash of the full names keeps cut
//! names of different cases apart.

use crate::CaseInputs;
use sha2::{Digest, Sha256};

/// Longest case folder name before the `_NNN` counter, in bytes. A slug is
/// ASCII, so bytes and characters agree.
pub const MAX_CASE_NAME_BYTES: usize = 80;
/// Hex digits of the hash appended to a cut name.
const HASH_HEX: usize = 8;

/// Lower-case, spaces and every non-alphanumeric character become `_`,
/// runs of `_` collapse, no leading or trailing `_` (VEHRON's slug).
pub fn slug(s: &str) -> String {
    let mut out = String::with_capacity(s.len());
    for c in s.chars().flat_map(char::to_lowercase) {
        if c.is_alphanumeric() && c.is_ascii() {
            out.push(c);
        } else if !out.ends_with('_') {
            out.push('_');
        }
    }
    out.trim_matches('_').to_string()
}

/// `case_<powertrain>_<archetype>_<testcase slug>` (VEHRON's name without
/// its timestamp; [`crate::write_case`] appends a counter instead), cut to
/// [`MAX_CASE_NAME_BYTES`] with a hash of the full names when longer.
pub fn case_name(inputs: &CaseInputs) -> String {
    let body = &inputs.vehicle.body;
    let names = [body.powertrain.as_str(), body.archetype.as_str(), inputs.testcase.identity.name.as_str()];
    let mut parts = vec!["case".to_string()];
    for p in names.map(slug) {
        if !p.is_empty() {
            parts.push(p);
        }
    }
    bounded(&parts.join("_"), &names)
}

/// `full` when it fits; else its start, `_` and a hash of `names`.
fn bounded(full: &str, names: &[&str]) -> String {
    if full.len() <= MAX_CASE_NAME_BYTES {
        return full.to_owned();
    }
    let mut h = Sha256::new();
    for n in names {
        h.update(n.as_bytes());
        h.update([0u8]); // keeps ("ab", "c") and ("a", "bc") apart
    }
    let hex: String = h.finalize().iter().take(HASH_HEX / 2).map(|b| format!("{b:02x}")).collect();
    let keep = MAX_CASE_NAME_BYTES - HASH_HEX - 1;
    let head = full[..keep].trim_end_matches('_');
    format!("{head}_{hex}")
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_names_are_unchanged() {
        assert_eq!(bounded("case_bev_car_wltc", &["bev", "car", "WLTC"]), "case_bev_car_wltc");
        assert_eq!(slug("  Flat highway, 100 km/h! "), "flat_highway_100_km_h");
    }

    #[test]
    fn long_names_are_cut_with_a_hash_that_tells_them_apart() {
        let a = "x".repeat(200);
        let b = format!("{}y", "x".repeat(199));
        let na = bounded(&format!("case_bev_car_{a}"), &["bev", "car", &a]);
        let nb = bounded(&format!("case_bev_car_{b}"), &["bev", "car", &b]);
        assert_eq!(na.len(), MAX_CASE_NAME_BYTES);
        assert_eq!(nb.len(), MAX_CASE_NAME_BYTES);
        assert_ne!(na, nb);
        assert!(na.starts_with("case_bev_car_xxx"), "{na}");
        // A cut never leaves `__` before the hash.
        let c = bounded(&format!("case_{}_{}", "a".repeat(70), "b".repeat(20)), &["a", "b"]);
        assert!(!c.contains("__") && c.len() <= MAX_CASE_NAME_BYTES, "{c}");
    }
}
