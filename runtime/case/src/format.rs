//! Format versions of what a case package holds. `vehron verify` compares
//! them with its own before it trusts a byte-for-byte comparison: a
//! package of another format is reported field by field instead.
//!
//! Bump a number when a reader of the old format would misread the new
//! one, or a rerun of an old package could not reproduce its bytes:
//! - [`SUMMARY_FORMAT`]: a summary.json key renamed, removed, reordered,
//!   or its meaning or unit changed (a key appended at the end is not a
//!   new format).
//! - [`TIMESERIES_FORMAT`]: a column renamed, removed, reordered, its unit
//!   or number formatting changed (the CSV has no room for a version: its
//!   first line stays the header, as VEHRON writes it).
//! - [`MANIFEST_FORMAT`]: a manifest.json key renamed or removed, or the
//!   way files are hashed or the run is recorded changed.
//! - [`PACKAGE_FORMAT`] (manifest `format_version`): whenever any of the
//!   three is bumped, or the package's layout changes.
//!
//! Packages written before format versions existed have none: format 0.

/// manifest.json `format_version`: the package as a whole.
pub const PACKAGE_FORMAT: u64 = 1;
/// summary.json `format_version`.
pub const SUMMARY_FORMAT: u64 = 1;
/// timeseries.csv, recorded in manifest.json `formats`.
pub const TIMESERIES_FORMAT: u64 = 1;
/// manifest.json itself.
pub const MANIFEST_FORMAT: u64 = 1;

/// manifest.json `formats`, in this order.
pub fn formats() -> [(&'static str, u64); 3] {
    [("summary", SUMMARY_FORMAT), ("timeseries", TIMESERIES_FORMAT), ("manifest", MANIFEST_FORMAT)]
}
