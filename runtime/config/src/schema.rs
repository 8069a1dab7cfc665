//! Field descriptors shared by the reader, the resolved-config writer, the
//! JSON Schema generator and the README's YAML reference, so the four can
//! never disagree. Sections are declared once with [`section!`].

use crate::diag::{did_you_mean, Diags};
use crate::text_rules::{check_text, NO_CONTROL_PATTERN};
pub use crate::text_rules::{MAX_NAME_CHARS, MAX_PATH_CHARS, MAX_TEXT_CHARS};
use crate::yaml::{Key, Node, Pos, Value};
use serde_json::{json, Value as Json};

/// What a numeric or string field must satisfy.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Check {
    Any,
    /// > 0
    Positive,
    /// >= 0
    NonNegative,
    /// 0 ..= 1
    Fraction,
    /// (0, 1]: an efficiency or transmittance.
    Efficiency,
    /// lo ..= hi
    Range(f64, f64),
    /// (0, hi]: a size that must be positive, with a physical ceiling.
    PositiveUpTo(f64),
    /// >= 1 (rate divisors, repetitions)
    AtLeastOne,
    /// A whole number in lo ..= hi (counts, rate divisors).
    Count(u32, u32),
    NonEmpty,
    OneOf(&'static [&'static str]),
    /// A name shown in reports and used in folder names: 1 to
    /// [`MAX_NAME_CHARS`] characters, no control characters.
    Name,
    /// Short free text that may be empty: at most [`MAX_NAME_CHARS`]
    /// characters, no control characters.
    Label,
    /// Longer free text: at most [`MAX_TEXT_CHARS`] characters; line
    /// breaks and tabs are the only control characters allowed.
    Text,
    /// A file path, relative to the file that names it: at most
    /// [`MAX_PATH_CHARS`] characters, no control characters.
    Path,
    /// A sha256 as 64 hex digits of either case (a model pin).
    Sha256,
}

impl Check {
    /// Human text for "expected ...".
    pub fn describe(self) -> String {
        match self {
            Check::Any => "a finite number".into(),
            Check::Positive => "a number > 0".into(),
            Check::NonNegative => "a number >= 0".into(),
            Check::Fraction => "a number in 0..=1".into(),
            Check::Efficiency => "a fraction in (0, 1]".into(),
            Check::Range(lo, hi) => format!("a number in {}..={}", compact(lo), compact(hi)),
            Check::PositiveUpTo(hi) => format!("a number in (0, {}]", compact(hi)),
            Check::AtLeastOne => "a whole number >= 1".into(),
            Check::Count(lo, hi) => format!("a whole number in {lo}..={hi}"),
            Check::NonEmpty => "a non-empty text".into(),
            Check::OneOf(options) => format!("one of {}", quote_list(options)),
            Check::Name => format!("a name of 1 to {MAX_NAME_CHARS} characters, no control characters"),
            Check::Label => format!("text of at most {MAX_NAME_CHARS} characters, no control characters"),
            Check::Text => format!("text of at most {MAX_TEXT_CHARS} characters (line breaks and tabs are the only control characters allowed)"),
            Check::Path => "a file path (relative to this file)".into(),
            Check::Sha256 => "a sha256 of 64 hex digits".into(),
        }
    }

    /// Length limit and allowed control characters of a text check.
    fn text_rule(self) -> Option<(usize, &'static [char])> {
        match self {
            Check::Name | Check::Label => Some((MAX_NAME_CHARS, &[])),
            Check::Text => Some((MAX_TEXT_CHARS, &['\n', '\t'])),
            Check::Path => Some((MAX_PATH_CHARS, &[])),
            _ => None,
        }
    }

    fn number_ok(self, x: f64) -> bool {
        if !x.is_finite() {
            return false;
        }
        match self {
            Check::Any | Check::NonEmpty | Check::OneOf(_) | Check::Name | Check::Label | Check::Text | Check::Path | Check::Sha256 => true,
            Check::Positive => x > 0.0,
            Check::NonNegative => x >= 0.0,
            Check::Fraction => (0.0..=1.0).contains(&x),
            Check::Efficiency => x > 0.0 && x <= 1.0,
            Check::Range(lo, hi) => (lo..=hi).contains(&x),
            Check::PositiveUpTo(hi) => x > 0.0 && x <= hi,
            Check::AtLeastOne => x >= 1.0,
            Check::Count(lo, hi) => x.fract() == 0.0 && (f64::from(lo)..=f64::from(hi)).contains(&x),
        }
    }

    fn schema(self, s: &mut serde_json::Map<String, Json>) {
        match self {
            Check::Positive => {
                s.insert("exclusiveMinimum".into(), json!(0));
            }
            Check::NonNegative => {
                s.insert("minimum".into(), json!(0));
            }
            Check::Fraction => {
                s.insert("minimum".into(), json!(0));
                s.insert("maximum".into(), json!(1));
            }
            Check::Efficiency => {
                s.insert("exclusiveMinimum".into(), json!(0));
                s.insert("maximum".into(), json!(1));
            }
            Check::Range(lo, hi) => {
                s.insert("minimum".into(), json!(lo));
                s.insert("maximum".into(), json!(hi));
            }
            Check::PositiveUpTo(hi) => {
                s.insert("exclusiveMinimum".into(), json!(0));
                s.insert("maximum".into(), json!(hi));
            }
            Check::AtLeastOne => {
                s.insert("minimum".into(), json!(1));
            }
            Check::Count(lo, hi) => {
                s.insert("minimum".into(), json!(lo));
                s.insert("maximum".into(), json!(hi));
            }
            Check::NonEmpty => {
                s.insert("minLength".into(), json!(1));
            }
            Check::Name => {
                s.insert("minLength".into(), json!(1));
                s.insert("maxLength".into(), json!(MAX_NAME_CHARS));
                s.insert("pattern".into(), json!(NO_CONTROL_PATTERN));
            }
            Check::Label | Check::Path => {
                s.insert("maxLength".into(), json!(if self == Check::Path { MAX_PATH_CHARS } else { MAX_NAME_CHARS }));
                s.insert("pattern".into(), json!(NO_CONTROL_PATTERN));
            }
            Check::Text => {
                s.insert("maxLength".into(), json!(MAX_TEXT_CHARS));
                s.insert("pattern".into(), json!("^[^\\u0000-\\u0008\\u000b-\\u001f\\u007f-\\u009f]*$"));
            }
            Check::OneOf(options) => {
                s.insert("enum".into(), json!(options));
            }
            Check::Sha256 => {
                s.insert("pattern".into(), json!("^[0-9a-fA-F]{64}$"));
            }
            Check::Any => {}
        }
    }
}

/// A number as messages show it: the shortest text that reads back as the
/// same value, in exponent form outside 1e-4..1e6 so a hostile 1e300
/// prints as `1e300`, not as 301 digits.
pub fn compact(x: f64) -> String {
    let a = x.abs();
    if x == 0.0 || !x.is_finite() || (1e-4..1e6).contains(&a) {
        format!("{x}")
    } else {
        format!("{x:e}")
    }
}

pub fn quote_list(items: &[&str]) -> String {
    items.iter().map(|s| format!("`{s}`")).collect::<Vec<_>>().join(", ")
}

pub use crate::params::ParamMap;

/// Rust types a field can have.
pub trait FieldType: Sized + Clone {
    /// JSON Schema `type` of the field.
    fn schema_type() -> Json;
    /// Converts a node, or explains what was wrong.
    fn from_node(node: &Node) -> Result<Self, String>;
    /// As [`FieldType::from_node`], for a field declared with `check`, so
    /// a value the type cannot hold is refused naming the declared range.
    fn from_node_checked(node: &Node, _check: Check) -> Result<Self, String> {
        Self::from_node(node)
    }
    /// Applies the field's check; `Err` is the found value as text.
    fn check(&self, check: Check) -> Result<(), String>;
    fn to_json(&self) -> Json;
    /// Value used after an error so reading can go on.
    fn placeholder() -> Self;
    /// JSON Schema keywords beyond `type` (a parameter map's entries).
    fn schema_extra() -> Option<Json> {
        None
    }
}

pub(crate) fn found(node: &Node) -> String {
    match &node.value {
        Value::Str { text, quoted: true } => format!("the string \"{}\"", crate::diag::excerpt(text)),
        Value::Str { text, quoted: false } => format!("`{}`", crate::diag::excerpt(text)),
        Value::Number(x) => compact(*x),
        Value::Bool(b) => b.to_string(),
        other => Node { value: other.clone(), pos: node.pos }.type_name().to_string(),
    }
}

impl FieldType for f64 {
    fn schema_type() -> Json {
        json!("number")
    }
    fn from_node(node: &Node) -> Result<Self, String> {
        match &node.value {
            Value::Number(x) => Ok(*x),
            Value::Str { text, quoted } => {
                let hint = if *quoted && text.trim().parse::<f64>().is_ok() {
                    " (remove the quotes)"
                } else if text.contains(',') && text.replace(',', ".").parse::<f64>().is_ok() {
                    " (use `.` as the decimal separator)"
                } else if text.contains('_') {
                    " (write the number without `_`)"
                } else {
                    ""
                };
                Err(format!("expected a number, found {}{hint}", found(node)))
            }
            _ => Err(format!("expected a number, found {}", found(node))),
        }
    }
    fn check(&self, check: Check) -> Result<(), String> {
        if check.number_ok(*self) {
            Ok(())
        } else {
            Err(compact(*self))
        }
    }
    fn to_json(&self) -> Json {
        json!(self)
    }
    fn placeholder() -> Self {
        0.0
    }
}

impl FieldType for u32 {
    fn schema_type() -> Json {
        json!("integer")
    }
    fn from_node(node: &Node) -> Result<Self, String> {
        Self::from_node_checked(node, Check::NonNegative)
    }
    fn from_node_checked(node: &Node, check: Check) -> Result<Self, String> {
        match f64::from_node(node) {
            Ok(x) if x.fract() == 0.0 && (0.0..=f64::from(u32::MAX)).contains(&x) => Ok(x as u32),
            Ok(x) => {
                let expected = match check {
                    Check::Count(..) | Check::AtLeastOne => check.describe(),
                    _ => "a whole number >= 0".into(),
                };
                // A whole number is shown as typed while it is short.
                let shown = if x.fract() == 0.0 && x.abs() < 1e15 { format!("{}", x as i64) } else { compact(x) };
                Err(format!("expected {expected}, found {shown}"))
            }
            Err(_) => Err(format!("expected a whole number, found {}", found(node))),
        }
    }
    fn check(&self, check: Check) -> Result<(), String> {
        f64::from(*self).check(check).map_err(|_| self.to_string())
    }
    fn to_json(&self) -> Json {
        json!(self)
    }
    fn placeholder() -> Self {
        1
    }
}

impl FieldType for bool {
    fn schema_type() -> Json {
        json!("boolean")
    }
    fn from_node(node: &Node) -> Result<Self, String> {
        match &node.value {
            Value::Bool(b) => Ok(*b),
            Value::Str { text, quoted: false } if matches!(text.to_ascii_lowercase().as_str(), "yes" | "no" | "on" | "off" | "y" | "n") => {
                Err(format!("expected `true` or `false`, found `{text}` (YAML 1.2 booleans are only true/false)"))
            }
            _ => Err(format!("expected `true` or `false`, found {}", found(node))),
        }
    }
    fn check(&self, _: Check) -> Result<(), String> {
        Ok(())
    }
    fn to_json(&self) -> Json {
        json!(self)
    }
    fn placeholder() -> Self {
        false
    }
}

impl FieldType for String {
    fn schema_type() -> Json {
        json!("string")
    }
    fn from_node(node: &Node) -> Result<Self, String> {
        match &node.value {
            Value::Str { text, .. } => Ok(text.clone()),
            // A bare number where a name is expected (name: 2024) is fine.
            Value::Number(x) => Ok(format!("{x}")),
            _ => Err(format!("expected a string, found {}", found(node))),
        }
    }
    fn check(&self, check: Check) -> Result<(), String> {
        if let Some((max_chars, allowed)) = check.text_rule() {
            return check_text(self, check == Check::Name, max_chars, allowed);
        }
        let ok = match check {
            Check::NonEmpty => !self.trim().is_empty(),
            Check::OneOf(options) => options.contains(&self.as_str()),
            Check::Sha256 => vehron_signing::is_sha256(self),
            _ => true,
        };
        if ok {
            Ok(())
        } else {
            Err(format!("\"{}\"", crate::diag::excerpt(self)))
        }
    }
    fn to_json(&self) -> Json {
        json!(self)
    }
    fn placeholder() -> Self {
        String::new()
    }
}

impl<T: FieldType> FieldType for Option<T> {
    fn schema_type() -> Json {
        json!([T::schema_type(), "null"])
    }
    fn from_node(node: &Node) -> Result<Self, String> {
        match node.value {
            Value::Null => Ok(None),
            _ => T::from_node(node).map(Some),
        }
    }
    fn from_node_checked(node: &Node, check: Check) -> Result<Self, String> {
        match node.value {
            Value::Null => Ok(None),
            _ => T::from_node_checked(node, check).map(Some),
        }
    }
    fn check(&self, check: Check) -> Result<(), String> {
        match self {
            Some(v) => v.check(check),
            None => Ok(()),
        }
    }
    fn to_json(&self) -> Json {
        match self {
            Some(v) => v.to_json(),
            None => Json::Null,
        }
    }
    fn placeholder() -> Self {
        None
    }
}

impl FieldType for Vec<String> {
    fn schema_type() -> Json {
        json!("array")
    }
    fn from_node(node: &Node) -> Result<Self, String> {
        match &node.value {
            Value::Seq(items) => items.iter().map(String::from_node).collect(),
            Value::Null => Ok(Vec::new()),
            _ => Err(format!("expected a list, found {}", found(node))),
        }
    }
    fn check(&self, _: Check) -> Result<(), String> {
        Ok(())
    }
    fn to_json(&self) -> Json {
        json!(self)
    }
    fn placeholder() -> Self {
        Vec::new()
    }
}

/// One declared field, as the schema and docs see it.
#[derive(Debug, Clone)]
pub struct FieldSpec {
    pub name: &'static str,
    pub schema_type: Json,
    pub unit: &'static str,
    pub doc: &'static str,
    pub check: Check,
    /// `None` means required, unless the field is `derived`.
    pub default: Option<Json>,
    /// The default is computed from other fields when the file leaves the
    /// key out (or gives `null`); the doc says how.
    pub derived: bool,
    /// Further JSON Schema keywords of the field's type.
    pub schema_extra: Option<Json>,
}

impl FieldSpec {
    /// What the field accepts, for the YAML reference: follows the type
    /// (a bool or a map has no numeric check to describe).
    pub fn allowed(&self) -> String {
        let base = match &self.schema_type {
            Json::Array(types) => types.first().and_then(Json::as_str).unwrap_or(""),
            t => t.as_str().unwrap_or(""),
        };
        match (base, self.check) {
            ("boolean", _) => "`true` or `false`".into(),
            ("object", _) => "a mapping of name: number or table (see Table parameters)".into(),
            ("array", _) => "a list of texts".into(),
            ("string", Check::Any) => "text".into(),
            ("integer", c) => c.describe().replacen("a number", "a whole number", 1),
            (_, c) => c.describe(),
        }
    }

    pub fn json_schema(&self) -> Json {
        let mut s = serde_json::Map::new();
        s.insert("type".into(), self.schema_type.clone());
        let unit = if self.unit.is_empty() { String::new() } else { format!(" [{}]", self.unit) };
        s.insert("description".into(), json!(format!("{}{unit}", self.doc)));
        if let Some(d) = &self.default {
            s.insert("default".into(), d.clone());
        }
        self.check.schema(&mut s);
        if let Some(Json::Object(extra)) = &self.schema_extra {
            s.extend(extra.clone());
        }
        Json::Object(s)
    }
}

/// A mapping being read: remembers which keys were used, so the rest can
/// be reported as unknown (error) or known-but-inert (warning).
pub struct MapView<'n> {
    pub path: String,
    pub pos: Option<Pos>,
    entries: &'n [(Key, Node)],
    used: Vec<bool>,
}

impl<'n> MapView<'n> {
    /// A view of `node`, which must be a mapping; `None` (section absent)
    /// reads as an empty mapping so every default applies.
    pub fn new(node: Option<&'n Node>, path: &str, d: &mut Diags) -> Self {
        let entries: &'n [(Key, Node)] = match node.map(|n| &n.value) {
            Some(Value::Map(entries)) => entries,
            Some(Value::Null) | None => &[],
            Some(_) => {
                let n = node.unwrap();
                d.error(Some(n.pos), path, format!("expected a mapping, found {}", n.type_name()), Some(format!("`{path}:` holds `key: value` lines indented under it")));
                &[]
            }
        };
        Self { path: path.to_owned(), pos: node.map(|n| n.pos), entries, used: vec![false; entries.len()] }
    }

    pub fn child_path(&self, key: &str) -> String {
        if self.path.is_empty() {
            key.to_owned()
        } else {
            format!("{}.{key}", self.path)
        }
    }

    /// The node under `key`, marking it used.
    pub fn take(&mut self, key: &str) -> Option<&'n Node> {
        let i = self.entries.iter().position(|(k, _)| k.name == key)?;
        self.used[i] = true;
        Some(&self.entries[i].1)
    }

    /// Keys not read yet, for did-you-mean hints.
    pub fn unused_keys(&self) -> Vec<&'n str> {
        self.entries.iter().zip(&self.used).filter(|(_, u)| !**u).map(|((k, _), _)| k.name.as_str()).collect()
    }

    pub fn has(&self, key: &str) -> bool {
        self.entries.iter().any(|(k, _)| k.name == key)
    }

    pub fn key_pos(&self, key: &str) -> Option<Pos> {
        self.entries.iter().find(|(k, _)| k.name == key).map(|(k, _)| k.pos)
    }

    /// Reads a typed field with its default and check.
    pub fn field<T: FieldType>(&mut self, d: &mut Diags, name: &str, default: Option<T>, check: Check, doc: &str) -> T {
        let path = self.child_path(name);
        let node = self.take(name);
        let value = match node {
            None => match default {
                Some(v) => return v,
                None => {
                    d.error(self.pos, &path, format!("required key `{name}` is missing"), Some(format!("add `{name}: ...` ({doc})")));
                    return T::placeholder();
                }
            },
            Some(n) => match T::from_node_checked(n, check) {
                Ok(v) => v,
                Err(msg) => {
                    let hint = choice_hint(check, n).unwrap_or_else(|| doc.to_string());
                    d.error(Some(n.pos), &path, msg, Some(hint));
                    return default.unwrap_or_else(T::placeholder);
                }
            },
        };
        if let Err(found) = value.check(check) {
            let pos = node.map(|n| n.pos);
            let hint = match check {
                Check::OneOf(_) => did_you_mean(found.trim_matches('"'), option_list(check)).map(|s| format!("did you mean `{s}`?")),
                _ => None,
            }
            .or_else(|| Some(doc.to_string()));
            d.error(pos, &path, format!("expected {}, found {found}", check.describe()), hint);
            return default.unwrap_or(value);
        }
        value
    }

    /// Reports keys nobody read. `inert` lists keys VEHRON files carry
    /// that have no effect here (a warning naming each, with a hint);
    /// anything else is an error with a did-you-mean suggestion.
    pub fn finish(self, d: &mut Diags, known: &[&'static str], inert: &[(&str, &str)]) {
        for (i, (key, node)) in self.entries.iter().enumerate() {
            if self.used[i] {
                continue;
            }
            let path = self.child_path(&key.name);
            if let Some((_, why)) = inert.iter().find(|(k, _)| *k == key.name) {
                d.warn(Some(key.pos), &path, "has no effect and is ignored", Some(why.to_string()));
                continue;
            }
            let _ = node;
            let hint = match did_you_mean(&key.name, known.iter().copied()) {
                Some(s) => format!("did you mean `{s}`?"),
                None => format!("known keys here: {}", known.join(", ")),
            };
            d.error(Some(key.pos), &path, format!("unknown key `{}`", crate::diag::excerpt(&key.name)), Some(hint));
        }
    }
}

/// A did-you-mean for a misspelt choice (`model: ecm2rc`).
fn choice_hint(check: Check, node: &Node) -> Option<String> {
    let Check::OneOf(options) = check else { return None };
    let text = crate::choice::choice_text(node)?;
    did_you_mean(&crate::diag::excerpt(&text), options.iter().copied()).map(|s| format!("did you mean `{s}`?"))
}

fn option_list(check: Check) -> Vec<&'static str> {
    match check {
        Check::OneOf(o) => o.to_vec(),
        _ => Vec::new(),
    }
}

/// JSON Schema object for a section's fields.
pub fn object_schema(description: &str, fields: &[FieldSpec], extra: Vec<(&str, Json)>) -> Json {
    let mut props = serde_json::Map::new();
    let mut required = Vec::new();
    for f in fields {
        props.insert(f.name.into(), f.json_schema());
        if f.default.is_none() && !f.derived {
            required.push(f.name);
        }
    }
    for (k, v) in extra {
        props.insert(k.into(), v);
    }
    let mut s = serde_json::Map::new();
    s.insert("type".into(), json!("object"));
    s.insert("description".into(), json!(description));
    s.insert("properties".into(), Json::Object(props));
    if !required.is_empty() {
        s.insert("required".into(), json!(required));
    }
    s.insert("additionalProperties".into(), json!(false));
    Json::Object(s)
}
