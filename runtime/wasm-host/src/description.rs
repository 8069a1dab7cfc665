//! What `describe` returns is checked before anything relies on it:
//! parameter and channel names become YAML keys and CSV columns, units
//! and provenance are printed and recorded. A refusal names the field.

use vehron_core::slots::{ModelInfo, Provenance};
use vehron_core::ParamShape;

/// Longest parameter, channel or axis name.
pub const MAX_NAME_CHARS: usize = 64;
/// Longest unit text.
pub const MAX_UNIT_CHARS: usize = 32;
/// Longest provenance author, licence or URL.
pub const MAX_PROVENANCE_CHARS: usize = 200;

/// Why a description is unusable, naming the field: `None` when fine.
pub(crate) fn description_problem(info: &ModelInfo) -> Option<String> {
    let mut seen: Vec<&str> = Vec::new();
    for (i, p) in info.params.iter().enumerate() {
        let field = format!("params[{}]", i + 1);
        if let Some(m) = name_problem(&p.name, &field, &seen).or_else(|| unit_problem(&p.unit, &format!("{field} ({}) unit", p.name), false)) {
            return Some(m);
        }
        if let ParamShape::Table(axes) = &p.shape {
            if axes.is_empty() || axes.len() > vehron_core::params::MAX_TABLE_AXES {
                return Some(format!("{field} ({}) is a table over {} axes; a table has 1 or 2", p.name, axes.len()));
            }
            for (j, a) in axes.iter().enumerate() {
                let axis = format!("{field} ({}) axis {}", p.name, j + 1);
                if let Some(m) = name_problem(&a.name, &axis, &[]).or_else(|| unit_problem(&a.unit, &format!("{axis} unit"), false)) {
                    return Some(m);
                }
            }
        }
        seen.push(&p.name);
    }
    seen.clear();
    for (i, c) in info.channels.iter().enumerate() {
        let field = format!("channels[{}]", i + 1);
        // A channel's unit is part of its CSV column name.
        if let Some(m) = name_problem(&c.name, &field, &seen).or_else(|| unit_problem(&c.unit, &format!("{field} ({}) unit", c.name), true)) {
            return Some(format!("{m} (channel names and units become CSV columns of timeseries.csv)"));
        }
        seen.push(&c.name);
    }
    info.provenance.as_ref().and_then(provenance_problem)
}

fn name_problem(name: &str, field: &str, earlier: &[&str]) -> Option<String> {
    if name.is_empty() || name.chars().count() > MAX_NAME_CHARS || !name.bytes().all(|b| b.is_ascii_lowercase() || b.is_ascii_digit() || b == b'_') {
        return Some(format!("{field} name {name:?} is not 1 to {MAX_NAME_CHARS} characters of [a-z0-9_]"));
    }
    if earlier.contains(&name) {
        return Some(format!("{field} name {name:?} is declared twice; names must be unique"));
    }
    None
}

fn unit_problem(unit: &str, field: &str, in_column: bool) -> Option<String> {
    let csv_unsafe = |c: char| in_column && (c.is_whitespace() || matches!(c, ',' | '"' | '\'' | ';'));
    if unit.chars().count() > MAX_UNIT_CHARS || unit.chars().any(|c| c.is_control() || csv_unsafe(c)) {
        let rule = if in_column { ", no whitespace, comma or quote (it becomes part of a CSV column)" } else { "" };
        return Some(format!("{field} {unit:?} is not short printable text (at most {MAX_UNIT_CHARS} characters, no control characters{rule})"));
    }
    None
}

fn provenance_problem(p: &Provenance) -> Option<String> {
    let line = |text: &str, field: &str| {
        (text.trim().is_empty() || text.chars().count() > MAX_PROVENANCE_CHARS || text.chars().any(char::is_control))
            .then(|| format!("provenance.{field} {text:?} is not non-empty printable single-line text of at most {MAX_PROVENANCE_CHARS} characters"))
    };
    line(&p.author, "author").or_else(|| line(&p.license, "license")).or_else(|| {
        let url = p.url.as_deref()?;
        line(url, "url").or_else(|| {
            let scheme_ok = url.strip_prefix("https://").or_else(|| url.strip_prefix("http://")).is_some_and(|rest| !rest.is_empty() && !rest.contains(char::is_whitespace));
            (!scheme_ok).then(|| format!("provenance.url {url:?} is not an https:// or http:// URL"))
        })
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use vehron_core::slots::{ChannelSpec, ParamSpec};
    use vehron_core::AxisSpec;

    fn info() -> ModelInfo {
        ModelInfo {
            params: vec![ParamSpec {
                name: "r0_ohm".into(),
                unit: "ohm".into(),
                shape: ParamShape::Table(vec![AxisSpec { name: "soc".into(), unit: "1".into() }]),
                default_value: None,
                required: true,
                description: String::new(),
            }],
            channels: vec![ChannelSpec::new("loss", "W")],
            provenance: Some(Provenance { author: "A. Author".into(), license: "MIT".into(), url: Some("https://example.org/m".into()) }),
            ..ModelInfo::default()
        }
    }

    #[test]
    fn each_fault_names_its_field() {
        assert_eq!(description_problem(&info()), None);
        let mut i = info();
        i.channels.push(ChannelSpec::new("loss", "W"));
        assert!(description_problem(&i).unwrap().contains("channels[2] name \"loss\" is declared twice"));
        let mut i = info();
        i.channels[0].name = "soc,x".into();
        assert!(description_problem(&i).unwrap().contains("channels[1] name \"soc,x\""));
        let mut i = info();
        i.channels[0].unit = "W h".into();
        assert!(description_problem(&i).unwrap().contains("channels[1] (loss) unit"));
        let mut i = info();
        i.params[0].name = "R0".into();
        assert!(description_problem(&i).unwrap().contains("params[1] name \"R0\""));
        let mut i = info();
        i.params[0].shape = ParamShape::Table(Vec::new());
        assert!(description_problem(&i).unwrap().contains("table over 0 axes"));
        let mut i = info();
        i.provenance.as_mut().unwrap().author = "two\nlines".into();
        assert!(description_problem(&i).unwrap().contains("provenance.author"));
        let mut i = info();
        i.provenance.as_mut().unwrap().license = " ".into();
        assert!(description_problem(&i).unwrap().contains("provenance.license"));
        let mut i = info();
        i.provenance.as_mut().unwrap().url = Some("ftp://x".into());
        assert!(description_problem(&i).unwrap().contains("provenance.url"));
        let mut i = info();
        i.provenance.as_mut().unwrap().url = None;
        assert_eq!(description_problem(&i), None);
    }
}
