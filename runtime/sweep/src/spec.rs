//! Reading the sweep file into a [`Spec`]: every fault located at its
//! line and YAML path, all of them reported together, and the number of
//! cases counted (with checked arithmetic) before any case is built.

use crate::sample::Method;
use crate::target::{self, Target};
use crate::values::{Stepped, Values};
use vehron_config::diag::{did_you_mean, excerpt};
use vehron_config::schema::{compact, quote_list, Check, FieldType, MapView};
use vehron_config::yaml::{self, Limits, Node, Pos, Value};
use vehron_config::{ConfigError, Diags};

/// Most cases one sweep may have. Ten thousand cases take seconds; a
/// million is an overnight study on one machine and already hundreds of
/// megabytes of tables, so anything larger is almost surely a mistake
/// (a range with a step of 0.001 instead of 1) and is split on purpose.
pub const MAX_CASES: u64 = 1_000_000;

const SWEEP_KEYS: &[&str] = &["name", "description", "vehicles", "testcases", "parameters", "combine", "outputs"];
const RANGE_KEYS: &[&str] = &["from", "to", "step", "n"];
const PACKAGES: &[&str] = &["none", "failed", "all"];

/// A vehicle or testcase as the sweep file names it.
#[derive(Debug, Clone, PartialEq)]
pub struct Listed {
    pub text: String,
    pub pos: Pos,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Parameter {
    /// As the sweep file writes it (the result tables' column name).
    pub name: String,
    pub target: Target,
    /// The key path in the target file (prefix removed).
    pub path: Vec<String>,
    pub key_pos: Pos,
    /// Where its values are written (the list, the range or the value).
    pub value_pos: Pos,
    pub values: Values,
    /// Given as one value, not a list or range: used in every case (also
    /// under zip and sample).
    pub fixed: bool,
}

#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Combine {
    Grid,
    Zip,
    Sample { method: Method, n: u64, seed: u64 },
}

/// `outputs.packages`, in the sweep file and in [`crate::RunOptions`]. A
/// failed case has no results to package: with `Failed` it gets a folder
/// of its inputs and error to rerun it from (see
/// [`vehron_case::PendingCase::finish_failed`]).
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub enum Packages {
    #[default]
    None,
    Failed,
    All,
}

impl Packages {
    pub fn as_str(self) -> &'static str {
        match self {
            Packages::None => "none",
            Packages::Failed => "failed",
            Packages::All => "all",
        }
    }
}

/// `outputs:` — what a run writes beyond the result tables.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Outputs {
    /// Which cases get a full case package.
    pub packages: Packages,
    /// Whether packages carry the time series.
    pub timeseries: bool,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Spec {
    pub name: String,
    pub description: String,
    pub vehicles: Vec<Listed>,
    pub testcases: Vec<Listed>,
    pub parameters: Vec<Parameter>,
    pub combine: Combine,
    pub outputs: Outputs,
    /// Cases per vehicle and testcase pair.
    pub per_pair: u64,
    pub count: u64,
}

/// Reads a sweep file's text; `display` names it in messages.
pub fn read_spec(text: &str, display: &str) -> Result<Spec, ConfigError> {
    let root = yaml::parse(text, Limits::default()).map_err(|e| ConfigError::single(display, Some(e.pos), "", e.message, e.hint))?;
    let mut d = Diags::new(display);
    let Some(sweep) = sweep_node(&root, &mut d) else { return Err(ConfigError { diagnostics: d.items }) };
    let mut view = MapView::new(Some(sweep), "sweep", &mut d);
    let name = view.field::<String>(&mut d, "name", None, Check::Name, "the study's name, recorded in sweep.json");
    let description = view.field::<String>(&mut d, "description", Some(String::new()), Check::Text, "what the study is for");
    let vehicles = read_files(view.take("vehicles"), &mut d, "vehicles", sweep.pos, "vehicles/base.yaml");
    let testcases = read_files(view.take("testcases"), &mut d, "testcases", sweep.pos, "testcases/wltc.yaml");
    let combine_node = view.take("combine");
    let combine = read_combine(combine_node, &mut d);
    let parameters_pos = view.key_pos("parameters");
    let parameters_node = view.take("parameters");
    let parameters = read_parameters(parameters_node, &mut d, combine);
    let outputs = read_outputs(view.take("outputs"), &mut d);
    view.finish(&mut d, SWEEP_KEYS, &[]);
    // Counted even after other errors, so a sweep far too large says so
    // with them (parameters refused above count as one value, so the
    // count shown is a lower bound).
    let per_pair = per_pair(&parameters, combine, &mut d, combine_node.map_or(sweep.pos, |n| n.pos));
    let count = per_pair.and_then(|p| count_cases(vehicles.len() as u64, testcases.len() as u64, p, &parameters, combine, &mut d, parameters_pos.or(combine_node.map(|n| n.pos)).unwrap_or(sweep.pos)));
    match (per_pair, count) {
        (Some(per_pair), Some(count)) if !d.has_errors() => Ok(Spec { name, description, vehicles, testcases, parameters, combine, outputs, per_pair, count }),
        _ => Err(ConfigError { diagnostics: d.items }),
    }
}

fn sweep_node<'n>(root: &'n Node, d: &mut Diags) -> Option<&'n Node> {
    let start = Some(Pos { line: 1, col: 1 });
    let hint = Some("a sweep file is one `sweep:` mapping with name, vehicles, testcases and parameters".to_string());
    let Value::Map(entries) = &root.value else {
        let what = if root.value == Value::Null { "the file is empty".to_string() } else { format!("expected a `sweep:` mapping at the top level, found {}", root.type_name()) };
        d.error(start, "", what, hint);
        return None;
    };
    for (k, _) in entries.iter().filter(|(k, _)| k.name != "sweep") {
        let hint =
            if k.name == "vehicle" || k.name == "testcase" { "this looks like a vehicle or testcase file; pass the sweep file that names it" } else { "a sweep file holds one `sweep:` mapping" };
        d.error(Some(k.pos), &k.name, format!("unknown key `{}`", excerpt(&k.name)), Some(hint.into()));
    }
    let sweep = entries.iter().find(|(k, _)| k.name == "sweep").map(|(_, v)| v);
    if sweep.is_none() {
        d.error(start, "sweep", "required section `sweep:` is missing", hint);
    }
    sweep.filter(|_| !d.has_errors())
}

/// A path or a list of paths, none empty, none twice.
fn read_files(node: Option<&Node>, d: &mut Diags, key: &str, parent: Pos, example: &str) -> Vec<Listed> {
    let path = format!("sweep.{key}");
    let items: Vec<&Node> = match node.map(|n| &n.value) {
        None => {
            d.error(Some(parent), &path, format!("required key `{key}` is missing"), Some(format!("add `{key}: [{example}]` (paths relative to the sweep file's folder)")));
            return Vec::new();
        }
        Some(Value::Seq(items)) => items.iter().collect(),
        Some(_) => vec![node.unwrap()],
    };
    if items.is_empty() {
        d.error(node.map(|n| n.pos), &path, "the list is empty", Some(format!("name at least one file, for example `{key}: [{example}]`")));
    }
    let mut out: Vec<Listed> = Vec::new();
    for item in items {
        match &item.value {
            Value::Str { text, .. } if !text.trim().is_empty() => {
                if let Some(first) = out.iter().find(|l| l.text == *text) {
                    d.error(Some(item.pos), &path, format!("`{}` is listed twice (first at line {})", excerpt(text), first.pos.line), Some("list each file once; cases would repeat".into()));
                }
                out.push(Listed { text: text.clone(), pos: item.pos });
            }
            _ => d.error(Some(item.pos), &path, format!("expected a file path, found {}", shown(item)), Some(format!("give a path relative to the sweep file's folder, for example `{example}`"))),
        }
    }
    out
}

fn read_combine(node: Option<&Node>, d: &mut Diags) -> Combine {
    let Some(node) = node else { return Combine::Grid };
    let path = "sweep.combine";
    let forms = "`combine:` is `grid`, `zip`, or `{sample: {method: lhs, n: 1000, seed: 7}}`";
    match &node.value {
        Value::Str { text, .. } if text == "grid" => Combine::Grid,
        Value::Str { text, .. } if text == "zip" => Combine::Zip,
        Value::Map(entries) if entries.len() == 1 && entries[0].0.name == "sample" => read_sample(&entries[0].1, d),
        Value::Str { text, .. } => {
            let hint = did_you_mean(text, ["grid", "zip", "sample"]).map_or(forms.to_string(), |s| format!("did you mean `{s}`? {forms}"));
            let message = if text == "sample" { "`sample` needs its settings".to_string() } else { format!("expected `grid`, `zip` or a `sample:` mapping, found `{}`", excerpt(text)) };
            d.error(Some(node.pos), path, message, Some(hint));
            Combine::Grid
        }
        _ => {
            d.error(Some(node.pos), path, format!("expected `grid`, `zip` or a `sample:` mapping, found {}", node.type_name()), Some(forms.into()));
            Combine::Grid
        }
    }
}

fn read_sample(node: &Node, d: &mut Diags) -> Combine {
    let mut view = MapView::new(Some(node), "sweep.combine.sample", d);
    let method = view.field::<String>(d, "method", Some("lhs".into()), Check::OneOf(Method::SPELLINGS), "lhs (Latin hypercube: every n-th of each range holds one sample) or random");
    let n = view.field::<u32>(d, "n", None, Check::Count(1, MAX_CASES as u32), "the number of samples");
    let seed = view.field::<u32>(d, "seed", Some(0), Check::Any, "the seed of the sampler: the same seed gives the same samples on every machine");
    view.finish(d, &["method", "n", "seed"], &[]);
    let method = if method == "random" { Method::Random } else { Method::Lhs };
    Combine::Sample { method, n: u64::from(n), seed: u64::from(seed) }
}

fn read_outputs(node: Option<&Node>, d: &mut Diags) -> Outputs {
    let mut view = MapView::new(node, "sweep.outputs", d);
    let packages = view.field::<String>(d, "packages", Some("none".into()), Check::OneOf(PACKAGES), "which cases get a full case package: none, failed or all");
    let timeseries = view.field::<bool>(d, "timeseries", Some(false), Check::Any, "whether case packages carry the time series");
    view.finish(d, &["packages", "timeseries"], &[]);
    let packages = match packages.as_str() {
        "failed" => Packages::Failed,
        "all" => Packages::All,
        _ => Packages::None,
    };
    Outputs { packages, timeseries }
}

fn read_parameters(node: Option<&Node>, d: &mut Diags, combine: Combine) -> Vec<Parameter> {
    let entries = match node.map(|n| &n.value) {
        None | Some(Value::Null) => return Vec::new(),
        Some(Value::Map(entries)) => entries,
        Some(_) => {
            let n = node.unwrap();
            d.error(Some(n.pos), "sweep.parameters", format!("expected a mapping of `section.key: values`, found {}", n.type_name()), Some("for example `battery.capacity_kwh: [60, 70, 80]`".into()));
            return Vec::new();
        }
    };
    let sampled = matches!(combine, Combine::Sample { .. });
    let mut out: Vec<Parameter> = Vec::new();
    for (key, value) in entries {
        let at = format!("sweep.parameters.{}", key.name);
        let (target, path) = match target::resolve(&key.name) {
            Ok(t) => t,
            Err(e) => {
                d.error(Some(key.pos), &at, e.message, Some(e.hint));
                continue;
            }
        };
        if let Some(first) = out.iter().find(|p| p.target == target && p.path == path) {
            d.error(Some(key.pos), &at, format!("sets the same key as `{}` (line {})", first.name, first.key_pos.line), Some("give each key once".into()));
            continue;
        }
        let Some(values) = read_values(value, d, &at, sampled) else { continue };
        let fixed = !matches!(value.value, Value::Seq(_) | Value::Map(_));
        out.push(Parameter { name: key.name.clone(), target, path, key_pos: key.pos, value_pos: value.pos, values, fixed });
    }
    out
}

fn read_values(node: &Node, d: &mut Diags, at: &str, sampled: bool) -> Option<Values> {
    match &node.value {
        Value::Seq(items) => {
            if sampled {
                d.error(Some(node.pos), at, "a list cannot be sampled", Some("under `combine: sample` give a range `{from: .., to: ..}` (the sampler picks the values), or one fixed value".into()));
                return None;
            }
            if items.is_empty() {
                d.error(Some(node.pos), at, "the list is empty", Some("give at least one value, or remove the parameter".into()));
                return None;
            }
            let bad: Vec<&Node> = items.iter().filter(|i| !is_value(i)).collect();
            for item in &bad {
                d.error(Some(item.pos), at, format!("expected a number, a text or true/false, found {}", shown(item)), None);
            }
            bad.is_empty().then(|| Values::List(items.clone()))
        }
        Value::Map(_) => read_range(node, d, at, sampled),
        _ if is_value(node) => Some(Values::List(vec![node.clone()])),
        _ => {
            d.error(Some(node.pos), at, format!("expected a list of values or a range, found {}", shown(node)), Some("for example `[60, 70, 80]` or `{from: 60, to: 80, step: 10}`".into()));
            None
        }
    }
}

fn is_value(n: &Node) -> bool {
    match &n.value {
        Value::Number(x) => x.is_finite(),
        Value::Bool(_) | Value::Str { .. } => true,
        _ => false,
    }
}

fn shown(n: &Node) -> String {
    match &n.value {
        Value::Str { text, .. } => format!("`{}`", excerpt(text)),
        Value::Number(x) => compact(*x),
        _ => n.type_name().to_string(),
    }
}

fn read_range(node: &Node, d: &mut Diags, at: &str, sampled: bool) -> Option<Values> {
    let Value::Map(entries) = &node.value else { return None };
    let get = |k: &str| entries.iter().find(|(key, _)| key.name == k).map(|(key, v)| (key.pos, v));
    let errors_before = d.items.len();
    for (key, _) in entries.iter().filter(|(k, _)| !RANGE_KEYS.contains(&k.name.as_str())) {
        let hint = did_you_mean(&key.name, RANGE_KEYS.iter().copied()).map_or_else(|| format!("a range has the keys {}", quote_list(RANGE_KEYS)), |s| format!("did you mean `{s}`?"));
        d.error(Some(key.pos), &format!("{at}.{}", key.name), format!("unknown key `{}`", excerpt(&key.name)), Some(hint));
    }
    let mut number = |k: &str| -> Option<f64> {
        let (_, v) = get(k)?;
        match f64::from_node(v) {
            Ok(x) if x.is_finite() => Some(x),
            Ok(x) => {
                d.error(Some(v.pos), &format!("{at}.{k}"), format!("expected a finite number, found {}", compact(x)), None);
                None
            }
            Err(message) => {
                d.error(Some(v.pos), &format!("{at}.{k}"), message, None);
                None
            }
        }
    };
    let (from, to) = (number("from"), number("to"));
    let step = number("step");
    let n = number("n");
    for k in ["from", "to"].into_iter().filter(|k| get(k).is_none()) {
        d.error(Some(node.pos), at, format!("the range has no `{k}`"), Some(range_forms(sampled)));
    }
    if sampled {
        for k in ["step", "n"] {
            if let Some((pos, _)) = get(k) {
                d.error(Some(pos), &format!("{at}.{k}"), format!("`{k}` has no place under `combine: sample`"), Some("the sampler places the values: give only `from` and `to`".into()));
            }
        }
    } else if d.items.len() > errors_before {
        // An unknown key is likely the misspelt `step` or `n`: say that only.
    } else if get("step").is_some() && get("n").is_some() {
        d.error(get("n").map(|(p, _)| p), &format!("{at}.n"), "give `step` or `n`, not both", Some(range_forms(false)));
    } else if get("step").is_none() && get("n").is_none() {
        d.error(Some(node.pos), at, "the range has neither `step` nor `n`", Some(range_forms(false)));
    }
    if d.items.len() > errors_before {
        return None;
    }
    let (from, to) = (from?, to?);
    if from > to {
        let pos = get("to").map(|(_, v)| v.pos);
        d.error(pos, &format!("{at}.to"), format!("`to` ({}) is below `from` ({})", compact(to), compact(from)), Some("ranges run upwards: swap `from` and `to`".into()));
        return None;
    }
    if sampled {
        return Some(Values::Interval { from, to });
    }
    if let Some(n) = n {
        if n.fract() != 0.0 || !(1.0..=MAX_CASES as f64).contains(&n) {
            let pos = get("n").map(|(_, v)| v.pos);
            d.error(pos, &format!("{at}.n"), format!("expected a whole number in 1..={MAX_CASES}, found {}", compact(n)), Some("`n` is how many evenly spaced values, both ends included".into()));
            return None;
        }
        return Some(Values::Spaced { from, to, n: n as u64 });
    }
    let step = step?;
    let step_pos = get("step").map(|(_, v)| v.pos);
    if step <= 0.0 {
        d.error(
            step_pos,
            &format!("{at}.step"),
            format!("expected a number > 0, found {}", compact(step)),
            Some("`step` is the distance between values; ranges run upwards from `from` to `to`".into()),
        );
        return None;
    }
    match Stepped::new(from, to, step, MAX_CASES) {
        Some(s) => Some(Values::Stepped(s)),
        None => {
            let values = ((to - from) / step).floor() + 1.0;
            d.error(
                Some(node.pos),
                at,
                format!("the range has {} values; a sweep has at most {MAX_CASES} cases", compact(values)),
                Some("is the step a thousand times too small? use a larger `step`, or `n` to say how many values".into()),
            );
            None
        }
    }
}

fn range_forms(sampled: bool) -> String {
    if sampled {
        "under `combine: sample` a range is `{from: -10, to: 35}`".into()
    } else {
        "a range is `{from: -10, to: 35, step: 5}` (from, from + step, ... up to to) or `{from: 60, to: 80, n: 5}` (n evenly spaced values)".into()
    }
}

/// Cases per vehicle × testcase pair, or `None` after an error.
fn per_pair(parameters: &[Parameter], combine: Combine, d: &mut Diags, combine_pos: Pos) -> Option<u64> {
    match combine {
        Combine::Grid => parameters.iter().try_fold(1u64, |acc, p| acc.checked_mul(p.values.count())).or(Some(u64::MAX)),
        Combine::Sample { n, .. } => {
            if !parameters.iter().any(|p| matches!(p.values, Values::Interval { .. })) {
                // After other errors the range may be among the parameters refused.
                if d.has_errors() {
                    return None;
                }
                d.error(
                    Some(combine_pos),
                    "sweep.combine",
                    "`sample` needs at least one parameter with a range",
                    Some("give a parameter as `{from: 60, to: 80}`; the sampler places its values".into()),
                );
                return None;
            }
            Some(n)
        }
        Combine::Zip => {
            let mut first: Option<&Parameter> = None;
            for p in parameters.iter().filter(|p| !p.fixed) {
                match first {
                    None => first = Some(p),
                    Some(f) if f.values.count() != p.values.count() => {
                        d.error(
                            Some(p.value_pos),
                            &format!("sweep.parameters.{}", p.name),
                            format!("has {} values but `{}` (line {}) has {}", p.values.count(), f.name, f.key_pos.line, f.values.count()),
                            Some("under `combine: zip` case k takes the k-th value of every parameter, so every list and range needs the same length (a single value is used in every case)".into()),
                        );
                    }
                    Some(_) => {}
                }
            }
            Some(first.map_or(1, |f| f.values.count()))
        }
    }
}

/// Vehicles × testcases × cases per pair, refused above [`MAX_CASES`].
fn count_cases(vehicles: u64, testcases: u64, per_pair: u64, parameters: &[Parameter], combine: Combine, d: &mut Diags, pos: Pos) -> Option<u64> {
    let total = vehicles.checked_mul(testcases).and_then(|vt| vt.checked_mul(per_pair)).filter(|&t| t <= MAX_CASES);
    if total.is_some() {
        return total;
    }
    let mut factors = vec![plural(vehicles, "vehicle"), plural(testcases, "testcase")];
    let mut product = vehicles as f64 * testcases as f64;
    match combine {
        Combine::Grid => {
            for p in parameters {
                product *= p.values.count() as f64;
                factors.push(format!("{} {}", p.values.count(), p.name));
            }
        }
        _ => {
            product *= per_pair as f64;
            factors.push(plural(per_pair, if matches!(combine, Combine::Zip) { "zipped value" } else { "sample" }));
        }
    }
    let shown = if product < 1e15 { format!("{product}") } else { compact(product) };
    d.error(
        Some(pos),
        "sweep.parameters",
        format!("the sweep makes {shown} cases ({}); the limit is {MAX_CASES}", factors.join(" × ")),
        Some("split the study into several sweep files, use fewer values, or cover the space with `combine: {sample: {method: lhs, n: 1000}}`".into()),
    );
    None
}

fn plural(n: u64, what: &str) -> String {
    format!("{n} {what}{}", if n == 1 { "" } else { "s" })
}
