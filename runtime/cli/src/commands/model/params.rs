//! The parameters `model test` and `model check` give a component:
//! `--params FILE` (a YAML mapping shaped as a vehicle slot's `params:`,
//! read by the vehicle loader's own code) and `--param name=value`
//! scalars over it. They are checked against what the component declares
//! with the host's own check, each fault located where it was written;
//! `vehron validate` locates the same faults in a vehicle file.

use crate::error::CliError;
use std::path::Path;
use vehron_config::yaml::Pos;
use vehron_config::{ConfigError, ParamMap};
use vehron_core::slots::ParamSpec;
use vehron_wasm_host::{ParamProblem, ParamProblemKind};

/// Where one given value was written.
enum Origin {
    /// `--param TEXT`.
    Flag(String),
    /// A key of the `--params` file.
    File,
}

/// The parameters of one run, in the order given (the file's, then the
/// flags that are new; a flag replaces the file's value of its name).
pub(super) struct Given {
    pub values: ParamMap,
    origins: Vec<Origin>,
    file: Option<vehron_config::InputFile>,
}

pub(super) fn gather(flags: &[String], file: Option<&Path>) -> Result<Given, CliError> {
    let mut g = Given { values: Vec::new(), origins: Vec::new(), file: None };
    if let Some(path) = file {
        let display = path.display().to_string();
        let bytes = vehron_config::read_config_file(path, &display)?;
        let root = crate::root::for_files(None, &[path])?;
        let fs = vehron_config::RootedFilesystem { root, packaged: None };
        let base = path.parent().unwrap_or(Path::new("."));
        let (map, _tables) = vehron_config::parse_param_file(&bytes, &display, base, &fs)?;
        g.origins = map.iter().map(|_| Origin::File).collect();
        g.values = map;
        g.file = Some(vehron_config::InputFile { role: "params".into(), path: display.clone(), display, lookup: vehron_config::Lookup::CommandLine, bytes });
    }
    for flag in flags {
        let (name, value) = scalar_flag(flag)?;
        match g.values.iter().position(|(n, _)| *n == name) {
            Some(i) if matches!(g.origins[i], Origin::Flag(_)) => return Err(CliError::input(format!("--param `{flag}`: `{name}` is given twice"), None)),
            Some(i) => {
                g.values[i].1 = vehron_core::ParamValue::Scalar(value);
                g.origins[i] = Origin::Flag(flag.clone());
            }
            None => {
                g.values.push((name, vehron_core::ParamValue::Scalar(value)));
                g.origins.push(Origin::Flag(flag.clone()));
            }
        }
    }
    Ok(g)
}

fn scalar_flag(flag: &str) -> Result<(String, f64), CliError> {
    let usage = || Some("--param takes NAME=NUMBER, e.g. `--param r0_ohm=0.05`; tables go in a --params FILE".to_string());
    let (name, value) = flag.split_once('=').map(|(n, v)| (n.trim(), v.trim())).ok_or_else(|| CliError::input(format!("--param `{flag}`: expected NAME=NUMBER"), usage()))?;
    if !vehron_config::params::valid_param_name(name) {
        return Err(CliError::input(format!("--param `{flag}`: `{name}` is not a parameter name (1 to 64 characters of a-z, 0-9 and _)"), usage()));
    }
    let x = value.parse::<f64>().ok().filter(|x| x.is_finite()).ok_or_else(|| CliError::input(format!("--param `{flag}`: `{value}` is not a finite number"), usage()))?;
    Ok((name.to_string(), x))
}

impl Given {
    /// The host's check of these values against `specs` (`version`: the
    /// WIT version the component exports); a fault names the flag, or the
    /// file, line and key it was written at.
    pub(super) fn check(&self, specs: &[ParamSpec], version: &str, model: &str) -> Result<(), CliError> {
        let Err(p) = vehron_wasm_host::check_params(specs, &self.values, version) else { return Ok(()) };
        let hint = problem_hint(&p, specs, "--param NAME=VALUE or --params FILE");
        let at = self.values.iter().position(|(n, _)| *n == p.name).map(|i| &self.origins[i]);
        match (at, &self.file) {
            (Some(Origin::Flag(text)), _) => Err(CliError::input(format!("--param `{text}`: {model}: {}", p.message), hint)),
            (Some(Origin::File), Some(file)) => {
                let pos = vehron_config::reparse(file).and_then(|root| vehron_config::entry(&root, &[p.name.as_str()]).map(|(pos, _)| pos));
                Err(ConfigError::single(&file.display, pos, &p.name, format!("{model}: {}", p.message), hint).into())
            }
            _ => Err(CliError::input(format!("{model}: {}", p.message), hint)),
        }
    }
}

/// What to do about a parameter fault: the closest declared name for an
/// unknown one, the declared list otherwise; `how` says where values go.
pub(crate) fn problem_hint(p: &ParamProblem, specs: &[ParamSpec], how: &str) -> Option<String> {
    let names = || specs.iter().map(|s| s.name.as_str());
    match p.kind {
        ParamProblemKind::Unknown => Some(match vehron_config::diag::did_you_mean(&p.name, names()) {
            Some(close) => format!("did you mean `{close}`? `vehron model inspect` lists what the model declares"),
            None => "`vehron model inspect` lists what the model declares, with units and defaults".to_string(),
        }),
        ParamProblemKind::Missing => Some(format!("give it with {how}; a table is an inline `axes:`/`values:` mapping or `{{ csv: file.csv }}`")),
        ParamProblemKind::Value | ParamProblemKind::Twice => Some("`vehron model inspect` shows each parameter's kind, unit and table axes".to_string()),
    }
}

/// Where a parameter fault sits in a vehicle file's `section.params`:
/// the key of the named parameter, else the `params:` key, else the
/// section (a missing required table).
pub(crate) fn vehicle_position(file: &vehron_config::InputFile, section: &str, p: &ParamProblem) -> (Option<Pos>, String) {
    let Some(root) = vehron_config::reparse(file) else { return (None, format!("{section}.params")) };
    if let Some((pos, _)) = vehron_config::entry(&root, &[section, "params", p.name.as_str()]) {
        return (Some(pos), format!("{section}.params.{}", p.name));
    }
    let pos = vehron_config::entry(&root, &[section, "params"]).or_else(|| vehron_config::entry(&root, &[section])).map(|(pos, _)| pos);
    (pos, format!("{section}.params"))
}
