//! Which file and key a parameter name sets, from the same section
//! declarations the loaders read (`vehron_config::json_schema`).

use vehron_config::json_schema::{SectionDecl, TESTCASE_FILE, VEHICLE_FILE};

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Target {
    Vehicle,
    Testcase,
}

impl Target {
    pub fn as_str(self) -> &'static str {
        match self {
            Target::Vehicle => "vehicle",
            Target::Testcase => "testcase",
        }
    }

    fn decls(self) -> &'static [SectionDecl] {
        match self {
            Target::Vehicle => VEHICLE_FILE,
            Target::Testcase => TESTCASE_FILE,
        }
    }
}

/// Why a name does not resolve: the message and hint for the sweep file.
#[derive(Debug, Clone, PartialEq)]
pub struct Unresolved {
    pub message: String,
    pub hint: String,
}

/// Resolves a parameter name to the file it sets and the key path in it.
///
/// `vehicle.` or `testcase.` in front picks the file explicitly
/// (`vehicle.battery.capacity_kwh`); otherwise the name is looked up in
/// both files' declarations and must name a key of exactly one
/// (`vehicle.mass_kg` is the `vehicle:` section's key). A name declared in
/// both (`charging.…` keys both files have) must be prefixed.
pub fn resolve(name: &str) -> Result<(Target, Vec<String>), Unresolved> {
    let parts: Vec<&str> = name.split('.').collect();
    for target in [Target::Vehicle, Target::Testcase] {
        if parts.first() == Some(&target.as_str()) && declares(target, &parts[1..]) {
            return Ok((target, own(&parts[1..])));
        }
    }
    let hits: Vec<Target> = [Target::Vehicle, Target::Testcase].into_iter().filter(|t| declares(*t, &parts)).collect();
    match hits.as_slice() {
        [one] => Ok((*one, own(&parts))),
        [_, _] => Err(Unresolved { message: format!("`{name}` is a key of both the vehicle and the testcase file"), hint: format!("say which: `vehicle.{name}` or `testcase.{name}`") }),
        _ => Err(unknown(name, &parts)),
    }
}

fn own(parts: &[&str]) -> Vec<String> {
    parts.iter().map(|p| p.to_string()).collect()
}

/// Whether `parts` names a field of `target`'s file: `section.key`,
/// `simulation.rate_divisors.key`, or an entry of a `params:` mapping
/// (`battery.params.r0_table`), whose names are the model's own.
fn declares(target: Target, parts: &[&str]) -> bool {
    target.decls().iter().any(|decl| {
        let section: Vec<&str> = decl.name.split('.').collect();
        if parts.len() <= section.len() || parts[..section.len()] != section[..] {
            return false;
        }
        let rest = &parts[section.len()..];
        let fields = (decl.fields)();
        match rest {
            [key] => fields.iter().any(|f| f.name == *key),
            [map, entry] => !entry.is_empty() && fields.iter().any(|f| f.name == *map && f.schema_type == "object"),
            _ => false,
        }
    })
}

/// Every `section.key` of both files, as a parameter may name them.
pub fn all_paths() -> Vec<String> {
    let mut out = Vec::new();
    for target in [Target::Vehicle, Target::Testcase] {
        for decl in target.decls() {
            out.extend((decl.fields)().iter().map(|f| format!("{}.{}", decl.name, f.name)));
        }
    }
    out
}

fn unknown(name: &str, parts: &[&str]) -> Unresolved {
    let paths = all_paths();
    // A prefixed name is matched without its prefix, and suggested with it.
    let (prefix, bare) = match parts.first() {
        Some(&p) if (p == "vehicle" || p == "testcase") && parts.len() > 2 => (format!("{p}."), parts[1..].join(".")),
        _ => (String::new(), name.to_string()),
    };
    let hint = match vehron_config::diag::did_you_mean(&bare, paths.iter().map(String::as_str)) {
        Some(s) => format!("did you mean `{prefix}{s}`?"),
        None if parts.len() < 2 => "name a key as `section.key`, for example `battery.capacity_kwh` or `environment.ambient_temp_c`".into(),
        None => "parameters name a key of the vehicle or testcase file as `section.key`; `vehron schema vehicle` and `vehron schema testcase` list them".into(),
    };
    Unresolved { message: format!("`{}` is not a key of the vehicle or the testcase file", vehron_config::diag::excerpt(name)), hint }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn path(name: &str) -> (Target, String) {
        let (t, p) = resolve(name).unwrap();
        (t, p.join("."))
    }

    #[test]
    fn names_resolve_to_the_file_that_declares_them() {
        assert_eq!(path("battery.capacity_kwh"), (Target::Vehicle, "battery.capacity_kwh".into()));
        assert_eq!(path("environment.ambient_temp_c"), (Target::Testcase, "environment.ambient_temp_c".into()));
        assert_eq!(path("vehicle.mass_kg"), (Target::Vehicle, "vehicle.mass_kg".into()));
        assert_eq!(path("vehicle.vehicle.mass_kg"), (Target::Vehicle, "vehicle.mass_kg".into()));
        assert_eq!(path("testcase.payload.cargo_kg"), (Target::Testcase, "payload.cargo_kg".into()));
        assert_eq!(path("simulation.rate_divisors.thermal"), (Target::Testcase, "simulation.rate_divisors.thermal".into()));
        assert_eq!(path("battery.params.r0_scale"), (Target::Vehicle, "battery.params.r0_scale".into()));
    }

    #[test]
    fn unknown_names_say_what_to_write() {
        let e = resolve("battery.capacity_kw").unwrap_err();
        assert_eq!(e.message, "`battery.capacity_kw` is not a key of the vehicle or the testcase file");
        assert_eq!(e.hint, "did you mean `battery.capacity_kwh`?");
        assert_eq!(resolve("vehicle.batery.capacity_kwh").unwrap_err().hint, "did you mean `vehicle.battery.capacity_kwh`?");
        assert!(resolve("battery").unwrap_err().hint.starts_with("name a key as `section.key`"));
        assert!(resolve("battery.capacity_kwh.x").is_err());
    }
}
