//! What `vehron verify` found, and how it is told: text on stderr for a
//! person, or with `--json` one object on stdout. The exit code is the
//! error's (4 tampered, 5 rerun differs, 6 another version).

use super::diff_csv::{compare_csv, CsvDiff};
use super::diff_json::{field_diffs, first_order_difference, FieldDiff};
use super::files::FileCheck;
use crate::error::{CliError, EXIT_OK, EXIT_TAMPERED};
use serde_json::{json, Value};
use std::path::{Path, PathBuf};

/// The program and format versions that wrote (or verify) a package.
#[derive(Debug, Clone, PartialEq)]
pub struct Versions {
    pub program: String,
    /// manifest.json `format_version` (0: none, before format versions).
    pub package: u64,
    /// manifest.json `formats`, and summary.json's own `format_version`.
    pub formats: Vec<(String, u64)>,
    pub summary_key: u64,
}

impl Versions {
    pub fn ours() -> Self {
        let formats = vehron_case::format::formats().iter().map(|(k, v)| (k.to_string(), *v)).collect();
        Self { program: env!("CARGO_PKG_VERSION").into(), package: vehron_case::format::PACKAGE_FORMAT, formats, summary_key: vehron_case::format::SUMMARY_FORMAT }
    }

    pub fn of_package(manifest: &Value, summary: Option<&Value>) -> Self {
        let program = manifest.get("program_version").or_else(|| summary?.get("program_version")).and_then(Value::as_str).unwrap_or("unknown").to_string();
        let given = manifest.get("formats");
        let formats = vehron_case::format::formats().iter().map(|(k, _)| (k.to_string(), given.and_then(|f| f.get(*k)).and_then(Value::as_u64).unwrap_or(0))).collect();
        let summary_key = summary.and_then(|s| s.get("format_version")).and_then(Value::as_u64).unwrap_or(0);
        Self { program, package: manifest.get("format_version").and_then(Value::as_u64).unwrap_or(0), formats, summary_key }
    }

    fn text(&self) -> String {
        let f: Vec<String> = self.formats.iter().map(|(k, v)| format!("{k} {v}")).collect();
        format!("vehron {}, package format {} ({})", self.program, self.package, f.join(", "))
    }

    fn json(&self) -> Value {
        let formats: serde_json::Map<String, Value> = self.formats.iter().map(|(k, v)| (k.clone(), json!(v))).collect();
        json!({ "program_version": self.program, "format_version": self.package, "formats": formats })
    }
}

pub struct Outcome {
    package: PathBuf,
    written: Versions,
    ours: Versions,
    pub files: FileCheck,
    /// Why the rerun did not produce results to compare.
    pub rerun_error: Option<String>,
    summary: Option<SummaryCmp>,
    timeseries: Option<CsvDiff>,
}

struct SummaryCmp {
    identical: bool,
    fields: Vec<FieldDiff>,
    /// Same values, but keys in another order or other formatting.
    layout: Option<String>,
}

impl Outcome {
    pub fn new(package: &Path, written: Versions, ours: Versions, files: FileCheck) -> Self {
        Self { package: package.to_path_buf(), written, ours, files, rerun_error: None, summary: None, timeseries: None }
    }

    pub fn same_version(&self) -> bool {
        self.written == self.ours
    }

    pub fn identical(&self) -> bool {
        self.rerun_error.is_none() && self.summary.as_ref().is_some_and(|s| s.identical) && self.timeseries.as_ref().is_none_or(CsvDiff::identical)
    }

    /// Compares the package's summary.json and timeseries.csv with the rerun's.
    pub fn compare(&mut self, pkg: &Path, summary: &Path, timeseries: &Path) -> Result<(), CliError> {
        let read = |p: &Path| std::fs::read(p).map_err(|e| CliError::output(format!("cannot read {}: {}", p.display(), vehron_config::io_reason(&e))));
        let (a, b) = (read(&pkg.join("summary.json"))?, read(summary)?);
        let parse = |bytes: &[u8]| serde_json::from_slice::<Value>(bytes).unwrap_or(Value::Null);
        let (va, vb) = (parse(&a), parse(&b));
        let fields = if a == b { Vec::new() } else { field_diffs(&va, &vb) };
        let layout = (a != b && fields.is_empty()).then(|| first_order_difference(&va, &vb).unwrap_or_else(|| "same keys and values, other formatting".into()));
        self.summary = Some(SummaryCmp { identical: a == b, fields, layout });
        let theirs = pkg.join("timeseries.csv");
        if theirs.is_file() || timeseries.is_file() {
            let open = |p: &Path| std::fs::File::open(p).map(std::io::BufReader::new).map_err(|e| CliError::output(format!("cannot read {}: {}", p.display(), vehron_config::io_reason(&e))));
            let d = compare_csv(open(&theirs)?, open(timeseries)?).map_err(|e| CliError::output(format!("cannot compare the time series: {e}")))?;
            self.timeseries = Some(d);
        }
        Ok(())
    }

    /// Prints the outcome and returns the exit code as the result.
    pub fn finish(self, json: bool, code: u8) -> Result<(), CliError> {
        if json {
            println!("{}", serde_json::to_string_pretty(&self.to_json(code)).expect("JSON serialises"));
        } else {
            for line in self.lines() {
                eprintln!("{}", crate::report::shown(&line));
            }
            if code == EXIT_OK {
                eprintln!("verdict      {}", self.verdict(code));
            }
        }
        if code == EXIT_OK {
            return Ok(());
        }
        Err(CliError { code, message: self.verdict(code), hint: self.hint(code) })
    }

    fn verdict(&self, code: u8) -> String {
        let f = &self.files;
        match code {
            EXIT_OK => "reproduced: summary.json and timeseries.csv are byte-identical to a rerun".into(),
            EXIT_TAMPERED => format!(
                "the package does not match its manifest: {} changed, {} missing, {} unlisted file(s){}",
                f.changed.len(),
                f.missing.len(),
                f.unlisted.len(),
                if f.manifest.is_empty() { String::new() } else { format!(", {} manifest fault(s)", f.manifest.len()) }
            ),
            crate::error::EXIT_DIFFERS => "the rerun differs from the package (same program and format version)".into(),
            _ => format!("written by another program or format version ({}); the rerun is compared field by field above", self.written.text()),
        }
    }

    fn hint(&self, code: u8) -> Option<String> {
        match code {
            EXIT_TAMPERED => Some("a file was edited, removed or added after the run; rerun the case to get a clean package".into()),
            crate::error::EXIT_DIFFERS => Some("the inputs in the package no longer give its results: a copied input was swapped, or results were edited with the manifest re-hashed".into()),
            _ => None,
        }
    }

    fn lines(&self) -> Vec<String> {
        let mut out = vec![
            format!("package      {}", self.package.display()),
            format!("written by   {}", self.written.text()),
            format!("verified by  {}", self.ours.text()),
            format!("files        {} checked against manifest.json: {}", self.files.listed, if self.files.tampered() { "PROBLEMS" } else { "all intact" }),
        ];
        out.extend(self.files.lines().into_iter().map(|l| format!("  {l}")));
        if let Some(e) = &self.rerun_error {
            out.push(format!("rerun        failed: {e}"));
        }
        let report = !self.same_version();
        if let Some(s) = &self.summary {
            out.push(match (s.identical, s.fields.first(), &s.layout) {
                (true, _, _) => "summary      identical (byte for byte)".into(),
                (false, Some(first), _) => format!("summary      differs in {} key(s); first: {}", s.fields.len(), first.describe()),
                (false, None, layout) => format!("summary      same values, other bytes: {}", layout.as_deref().unwrap_or("")),
            });
            if report {
                out.extend(s.fields.iter().map(|f| format!("  {}", f.describe())));
            }
        }
        if let Some(d) = &self.timeseries {
            out.push(if d.identical() {
                format!("timeseries   identical ({} rows)", d.rows.0)
            } else {
                let first = d.first.as_ref().map_or(String::new(), |c| format!("; first: {}", c.describe()));
                format!("timeseries   differs: {} of {} rows{first}", d.differing_rows, d.rows.0)
            });
            if d.rows.0 != d.rows.1 {
                out.push(format!("  rows: {} in the package, {} rerun", d.rows.0, d.rows.1));
            }
            if report || d.header_differs {
                out.extend(d.columns.iter().map(|c| format!("  {}", c.describe())));
                out.extend(d.only_rerun.iter().map(|c| format!("  {c}: absent from the package")));
            }
        }
        out
    }

    fn to_json(&self, code: u8) -> Value {
        let f = &self.files;
        let summary = self.summary.as_ref().map(|s| {
            let fields: Vec<Value> = s.fields.iter().map(|d| json!({ "path": d.path, "package": d.old, "rerun": d.new, "relative_change": d.relative_change() })).collect();
            json!({ "identical": s.identical, "differences": fields, "layout": s.layout })
        });
        let timeseries = self.timeseries.as_ref().map(|d| {
            let cols: Vec<Value> = d
                .columns
                .iter()
                .map(|c| json!({ "name": c.name, "in_rerun": c.in_rerun, "differing_rows": c.differing, "max_abs_difference": c.max_abs.as_ref().map(|m| json!({ "value": m.0, "row": m.1, "time_s": m.2 })) }))
                .collect();
            let first = d.first.as_ref().map(|c| json!({ "row": c.row, "time_s": c.time_s, "column": c.column, "package": c.old, "rerun": c.new }));
            json!({ "identical": d.identical(), "rows": { "package": d.rows.0, "rerun": d.rows.1 }, "differing_rows": d.differing_rows, "first": first, "columns": cols, "only_rerun": d.only_rerun })
        });
        json!({
            "package": self.package.display().to_string(),
            "written_by": self.written.json(),
            "verified_by": self.ours.json(),
            "files": { "checked": f.listed, "changed": f.changed, "missing": f.missing, "unlisted": f.unlisted, "manifest": f.manifest },
            "rerun_error": self.rerun_error,
            "summary": summary,
            "timeseries": timeseries,
            "exit_code": code,
            "verdict": self.verdict(code),
        })
    }
}
