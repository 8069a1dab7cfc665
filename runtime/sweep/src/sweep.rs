//! [`Sweep`]: a sweep file made into a numbered, validated list of cases.

use crate::base::{Base, Loaded};
use crate::group::Groups;
use crate::overrides::Origin;
use crate::reads::{Frozen, Reads, Recording};
use crate::sample::Sampler;
use crate::spec::{read_spec, Combine, Outputs, Parameter, Spec};
use crate::target::Target;
use crate::values::{number, Values};
use crate::{CaseSource, PreparedCase, SweptValue};
use serde_json::{json, Value as Json};
use std::path::Path;
use vehron_config::yaml::{Node, Pos};
use vehron_config::{ConfigError, Diagnostic, FileSource, Severity, TestcaseConfig, VehicleConfig};

/// A check of a case's vehicle and testcase together: `Err` says why
/// they cannot run (see [`Sweep::load_checked`]).
pub type PairCheckFn<'a> = dyn Fn(&VehicleConfig, &TestcaseConfig) -> Result<(), String> + 'a;

/// One input of a sweep as `sweep.json` lists it.
#[derive(Debug, Clone, PartialEq)]
pub struct SweepInput {
    /// `sweep`, `vehicle`, `testcase`, or the kind of a referenced file
    /// (`drive_cycle`, `motor_map`, `wasm`, `param_table`).
    pub role: String,
    /// As messages show it.
    pub display: String,
    /// As recorded (relative to the root, or `packaged:<name>`).
    pub path: String,
    pub sha256: String,
    pub size_bytes: u64,
}

/// A parameter's value in one case, and where the sweep file writes it.
pub(crate) struct Assigned {
    pub shown: SweptValue,
    pub node: Node,
    pub pos: Pos,
}

/// A sweep file, read and checked: every case it defines has been loaded
/// once through the vehicle and testcase loaders, and none failed.
pub struct Sweep {
    spec: Spec,
    display: String,
    sweep_input: SweepInput,
    vehicles: Vec<Base<VehicleConfig>>,
    testcases: Vec<Base<TestcaseConfig>>,
    sampler: Option<Sampler>,
    names: Vec<String>,
    reads: Frozen,
    warnings: Vec<Diagnostic>,
}

impl Sweep {
    /// Reads the sweep file at `path`, its base files (relative to its
    /// folder, through `fs`) and every file they reference, and validates
    /// every case. `Err` lists every problem, each once, with the cases
    /// that have it.
    pub fn load(path: &Path, fs: &dyn FileSource) -> Result<Sweep, ConfigError> {
        Self::load_checked(path, fs, &|_, _| Ok(()))
    }

    /// [`Sweep::load`], also running `pair` on every case's vehicle and
    /// testcase (the checks that need both files, such as the engine's
    /// run planning), so a pair that cannot run is refused with the rest
    /// before anything runs. Its messages are grouped like the loader's.
    pub fn load_checked(path: &Path, fs: &dyn FileSource, pair: &PairCheckFn<'_>) -> Result<Sweep, ConfigError> {
        let display = path.display().to_string();
        let bytes = vehron_config::read_config_file(path, &display)?;
        let folder = path.parent().unwrap_or(Path::new(""));
        Self::parse_checked(&bytes, &display, &fs.record(path), folder, fs, pair)
    }

    /// [`Sweep::load_checked`] of a sweep file's text that is not a file
    /// on disk (the Python package's dict): `display` names it in
    /// messages, `recorded` in `sweep.json`, and its bases are relative
    /// to `folder`.
    pub fn parse_checked(bytes: &[u8], display: &str, recorded: &str, folder: &Path, fs: &dyn FileSource, pair: &PairCheckFn<'_>) -> Result<Sweep, ConfigError> {
        let display = display.to_string();
        let text = std::str::from_utf8(bytes)
            .map_err(|e| ConfigError::single(&display, None, "", format!("is not UTF-8 text (invalid byte at offset {})", e.valid_up_to()), Some("save the file as UTF-8".into())))?;
        let spec = read_spec(text, &display)?;
        let sweep_input = input("sweep", &display, recorded, bytes);
        let mut reads = Reads::default();
        let mut d = vehron_config::Diags::new(&display);
        let vehicles = crate::base::read_bases(&spec.vehicles, Target::Vehicle, folder, fs, &mut reads, &mut d);
        let testcases = crate::base::read_bases(&spec.testcases, Target::Testcase, folder, fs, &mut reads, &mut d);
        if !d.has_errors() {
            for p in &spec.parameters {
                crate::base::check_settable(p, vehicles.iter().map(|b| &b.file).chain(testcases.iter().map(|b| &b.file)), &mut d);
            }
        }
        if d.has_errors() {
            return Err(ConfigError { diagnostics: d.items });
        }
        let warnings = d.items;
        let names = spec.parameters.iter().map(|p| p.name.clone()).collect();
        let sampler = sampler(&spec);
        let mut sweep = Sweep { spec, display, sweep_input, vehicles, testcases, sampler, names, reads: Frozen::default(), warnings };
        let recording = Recording::new(fs, reads);
        sweep.validate(&recording, pair)?;
        sweep.reads = Frozen(recording.into_reads());
        Ok(sweep)
    }

    /// Loads every case once (the base files without parameters once in
    /// all), grouping the findings.
    fn validate(&mut self, files: &Recording<'_>, pair: &PairCheckFn<'_>) -> Result<(), ConfigError> {
        for b in &mut self.vehicles {
            b.load_fixed(&self.spec.parameters, files);
        }
        for b in &mut self.testcases {
            b.load_fixed(&self.spec.parameters, files);
        }
        let (mut errors, mut warnings) = (Groups::default(), Groups::default());
        for index in 0..self.spec.count {
            let (v, t, r) = self.split(index);
            let assigned = self.assigned(r);
            let vehicle = self.build(&self.vehicles[v], &assigned, files);
            let testcase = self.build(&self.testcases[t], &assigned, files);
            if let (Ok(vehicle), Ok(testcase)) = (&vehicle, &testcase) {
                if let Err(text) = pair(vehicle, testcase) {
                    errors.add(&self.pair_error(&text), index);
                }
            }
            let vehicle = vehicle.as_deref().map(Loaded::warnings);
            let testcase = testcase.as_deref().map(Loaded::warnings);
            for found in [vehicle, testcase] {
                let items = match &found {
                    Ok(warnings) => *warnings,
                    Err(e) => e.diagnostics.as_slice(),
                };
                for d in items {
                    if d.severity == Severity::Error {
                        errors.add(d, index);
                    } else {
                        warnings.add(d, index);
                    }
                }
            }
        }
        let total = self.spec.count;
        let width = id_width(total);
        let id = move |i: u64| format!("c{i:0width$}");
        // The sweep file's own warnings first, then the cases'.
        let mut warned = std::mem::take(&mut self.warnings);
        warned.extend(warnings.finish(total, &id));
        if errors.has_errors() {
            let mut all = errors.finish(total, &id);
            all.extend(warned);
            return Err(ConfigError { diagnostics: all });
        }
        self.warnings = warned;
        Ok(())
    }

    /// A pair check's message (already located in the base files) as one
    /// diagnostic of the sweep file.
    fn pair_error(&self, text: &str) -> Diagnostic {
        let text = text.strip_prefix("error: ").unwrap_or(text).replace("\n  hint:", "; hint:").replace('\n', " ");
        let message = format!("the vehicle and testcase cannot run together: {text}");
        vehron_config::ConfigError::single(&self.display, None, "", message, None).diagnostics.remove(0)
    }

    /// Case `index` as (vehicle, testcase, combination of values).
    fn split(&self, index: u64) -> (usize, usize, u64) {
        let per_pair = self.spec.per_pair;
        let pair = index / per_pair;
        let t = self.testcases.len() as u64;
        ((pair / t) as usize, (pair % t) as usize, index % per_pair)
    }

    /// Every parameter's value in combination `r`.
    pub(crate) fn assigned(&self, r: u64) -> Vec<Assigned> {
        let params = &self.spec.parameters;
        let mut ks = vec![0u64; params.len()];
        match self.spec.combine {
            Combine::Grid => {
                // Mixed radix, the last parameter varying fastest.
                let mut rest = r;
                for (k, p) in ks.iter_mut().zip(params).rev() {
                    *k = rest % p.values.count();
                    rest /= p.values.count();
                }
            }
            Combine::Zip => ks.iter_mut().zip(params).filter(|(_, p)| !p.fixed).for_each(|(k, _)| *k = r),
            Combine::Sample { .. } => {}
        }
        let mut sampled = 0;
        params
            .iter()
            .zip(ks)
            .map(|(p, k)| {
                let ((shown, node), pos) = match &p.values {
                    Values::Interval { .. } => {
                        let x = self.sampler.as_ref().expect("a sampled sweep has a sampler").value(sampled, r);
                        sampled += 1;
                        (number(x, p.value_pos), p.value_pos)
                    }
                    v => (v.value(k, p.value_pos), v.pos_of(k, p.value_pos)),
                };
                Assigned { shown, node, pos }
            })
            .collect()
    }

    /// One base file's config in a case, through `files`.
    fn build<'s, T: Loaded>(&'s self, base: &'s Base<T>, assigned: &[Assigned], files: &dyn FileSource) -> Result<std::borrow::Cow<'s, T>, ConfigError> {
        let origins: Vec<Origin> = self
            .spec
            .parameters
            .iter()
            .zip(assigned)
            .filter(|(p, _)| p.target == T::TARGET)
            .map(|(p, a)| Origin { key: p.path.join("."), sweep_path: format!("sweep.parameters.{}", p.name), pos: a.pos })
            .collect();
        let values = self.spec.parameters.iter().zip(assigned).filter(|(p, _)| p.target == T::TARGET).map(|(p, a)| (p.path.as_slice(), a.node.value.clone()));
        base.load(values, files, &self.display, &origins)
    }

    pub fn spec(&self) -> &Spec {
        &self.spec
    }

    pub fn name(&self) -> &str {
        &self.spec.name
    }

    pub fn outputs(&self) -> Outputs {
        self.spec.outputs
    }

    /// Warnings of the sweep file and of the cases, each once.
    pub fn warnings(&self) -> &[Diagnostic] {
        &self.warnings
    }

    /// The id of case `index`: `c` and the index, zero-padded to the
    /// width of the last index, so ids sort as the cases do.
    pub fn case_id(&self, index: u64) -> String {
        let width = id_width(self.spec.count);
        format!("c{index:0width$}")
    }

    /// The sweep file, the base files, then every file they reference, in
    /// the order first read, each once.
    pub fn inputs(&self) -> Vec<SweepInput> {
        let mut out = vec![self.sweep_input.clone()];
        out.extend(self.vehicles.iter().map(|b| b.file.input.clone()));
        out.extend(self.testcases.iter().map(|b| b.file.input.clone()));
        for (kind, r) in self.reads.0.files() {
            let i = input(kind, &r.display, &r.path, &r.bytes);
            if !out.iter().any(|o| o.path == i.path && o.sha256 == i.sha256) {
                out.push(i);
            }
        }
        out
    }

    /// What identifies this sweep's outputs (the spec, every input with
    /// its sha256, the program), for [`crate::RunOptions`]: a journal,
    /// shard or merge of another identity is refused.
    pub fn identity(&self, program_version: &str) -> crate::SweepIdentity {
        let inputs = self.inputs().into_iter().map(|i| crate::InputRecord { role: i.role, path: i.path, sha256: i.sha256, size_bytes: i.size_bytes }).collect();
        crate::SweepIdentity { spec: self.spec_json(), inputs, program_version: program_version.into() }
    }

    /// The sweep as `sweep.json` records it: what was asked, normalised
    /// (ranges as written, the number of values each gives, the count).
    pub fn spec_json(&self) -> Json {
        let s = &self.spec;
        let combine = match s.combine {
            Combine::Grid => json!("grid"),
            Combine::Zip => json!("zip"),
            Combine::Sample { method, n, seed } => json!({"sample": {"method": method.as_str(), "n": n, "seed": seed}}),
        };
        json!({
            "name": s.name,
            "description": s.description,
            "vehicles": s.vehicles.iter().map(|l| l.text.clone()).collect::<Vec<_>>(),
            "testcases": s.testcases.iter().map(|l| l.text.clone()).collect::<Vec<_>>(),
            "parameters": s.parameters.iter().map(parameter_json).collect::<Vec<_>>(),
            "combine": combine,
            "outputs": {"packages": s.outputs.packages.as_str(), "timeseries": s.outputs.timeseries},
            "cases": s.count,
        })
    }
}

fn parameter_json(p: &Parameter) -> Json {
    let values = match &p.values {
        Values::List(items) => json!(items.iter().map(crate::base::node_json).collect::<Vec<_>>()),
        Values::Stepped(st) => json!({"from": st.from, "to": st.to, "step": st.step}),
        Values::Spaced { from, to, n } => json!({"from": from, "to": to, "n": n}),
        Values::Interval { from, to } => json!({"from": from, "to": to}),
    };
    let count = if matches!(p.values, Values::Interval { .. }) { Json::Null } else { json!(p.values.count()) };
    json!({"name": p.name, "file": p.target.as_str(), "key": p.path.join("."), "values": values, "count": count})
}

fn sampler(spec: &Spec) -> Option<Sampler> {
    let Combine::Sample { method, n, seed } = spec.combine else { return None };
    let ranges = spec.parameters.iter().filter_map(|p| if let Values::Interval { from, to } = p.values { Some((from, to)) } else { None }).collect();
    Some(Sampler::new(method, n, seed, ranges))
}

pub(crate) fn input(role: &str, display: &str, path: &str, bytes: &[u8]) -> SweepInput {
    SweepInput { role: role.into(), display: display.into(), path: path.into(), sha256: vehron_signing::sha256_hex(bytes), size_bytes: bytes.len() as u64 }
}

/// Digits of the last case index (at least one).
fn id_width(count: u64) -> usize {
    count.saturating_sub(1).max(1).ilog10() as usize + 1
}

impl CaseSource for Sweep {
    fn len(&self) -> u64 {
        self.spec.count
    }

    fn parameter_names(&self) -> &[String] {
        &self.names
    }

    fn prepare(&self, index: u64) -> Result<PreparedCase, String> {
        if index >= self.spec.count {
            return Err(format!("case {index} does not exist: the sweep has {} cases", self.spec.count));
        }
        let (v, t, r) = self.split(index);
        let assigned = self.assigned(r);
        let vehicle = self.build(&self.vehicles[v], &assigned, &self.reads).map_err(|e| e.to_string())?.into_owned();
        let testcase = self.build(&self.testcases[t], &assigned, &self.reads).map_err(|e| e.to_string())?.into_owned();
        Ok(PreparedCase {
            index,
            id: self.case_id(index),
            vehicle_label: self.vehicles[v].file.label.clone(),
            testcase_label: self.testcases[t].file.label.clone(),
            values: assigned.into_iter().map(|a| a.shown).collect(),
            vehicle,
            testcase,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ids_are_padded_to_the_last_index() {
        assert_eq!([1, 2, 10, 11, 10_000, 10_001].map(id_width), [1, 1, 1, 2, 4, 5]);
    }
}
