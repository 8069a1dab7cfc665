//! Located diagnostics: every problem names the file, line and column,
//! the YAML path, what was expected, and a hint. A load collects all of
//! them and fails once, listing every error in the file.

use crate::yaml::Pos;
use std::fmt;

/// Most characters of file content a message quotes: enough to
/// recognise a cell or a value, too few to leak a file through errors.
pub const EXCERPT_CHARS: usize = 40;

/// A short, printable piece of file content for a message: at most
/// [`EXCERPT_CHARS`] characters, control and invisible characters
/// escaped (`\0`, `\t`, `\u{1b}`), and `…` when cut.
pub fn excerpt(text: &str) -> String {
    excerpt_n(text, EXCERPT_CHARS)
}

/// [`excerpt`] with another length, for paths (which may be long).
pub fn excerpt_n(text: &str, max_chars: usize) -> String {
    vehron_core::text::excerpt(text, max_chars)
}

/// `text` with every unprintable character escaped, whatever its length:
/// the last guard before a message reaches a terminal.
fn escaped(text: &str) -> String {
    vehron_core::text::terminal(text)
}

#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Severity {
    Error,
    Warning,
}

#[derive(Debug, Clone, PartialEq)]
pub struct Diagnostic {
    pub severity: Severity,
    pub file: String,
    pub pos: Option<Pos>,
    /// Dotted path such as `battery.soc_min`; empty for the whole file.
    pub yaml_path: String,
    pub message: String,
    pub hint: Option<String>,
}

impl fmt::Display for Diagnostic {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let sev = match self.severity {
            Severity::Error => "error",
            Severity::Warning => "warning",
        };
        write!(f, "{sev}: {}", self.file)?;
        if let Some(p) = self.pos {
            write!(f, ":{}:{}", p.line, p.col)?;
        }
        if !self.yaml_path.is_empty() {
            write!(f, ": {}", escaped(&self.yaml_path))?;
        }
        write!(f, ": {}", escaped(&self.message))?;
        if let Some(h) = &self.hint {
            write!(f, "\n  hint: {h}")?;
        }
        Ok(())
    }
}

/// Line and column of the first NUL character, if any: a text file has
/// none, so the file is binary (or `/proc/self/environ`) and is refused
/// without quoting it.
pub fn nul_position(text: &str) -> Option<Pos> {
    let offset = text.find('\0')?;
    let before = &text[..offset];
    let line = before.matches('\n').count() as u32 + 1;
    let col = before.rsplit('\n').next().map_or(0, |l| l.chars().count()) as u32 + 1;
    Some(Pos { line, col })
}

/// The refusal of a CSV with a NUL byte, quoting nothing of it.
pub(crate) fn refuse_binary(file: &str, text: &str, rows: &str) -> Result<(), ConfigError> {
    match nul_position(text) {
        None => Ok(()),
        Some(at) => Err(ConfigError::single(file, Some(at), "", "is not a text file: it contains a NUL byte", Some(format!("expected a CSV text file of rows `{rows}`")))),
    }
}

/// Most errors (and, apart, warnings) one file reports.
pub const MAX_PER_FILE: usize = 50;

/// Collector for one file.
#[derive(Debug, Clone, Default)]
pub struct Diags {
    pub file: String,
    pub items: Vec<Diagnostic>,
}

impl Diags {
    pub fn new(file: impl Into<String>) -> Self {
        Self { file: file.into(), items: Vec::new() }
    }

    pub fn error(&mut self, pos: Option<Pos>, path: &str, message: impl Into<String>, hint: Option<String>) {
        self.push(Severity::Error, pos, path, message.into(), hint);
    }

    pub fn warn(&mut self, pos: Option<Pos>, path: &str, message: impl Into<String>, hint: Option<String>) {
        self.push(Severity::Warning, pos, path, message.into(), hint);
    }

    fn push(&mut self, severity: Severity, pos: Option<Pos>, path: &str, message: String, hint: Option<String>) {
        // A file of a million bad rows must not become a million messages
        // (nor their memory): keep the first ones and say so once.
        let same = self.items.iter().filter(|d| d.severity == severity).count();
        if same > MAX_PER_FILE {
            return;
        }
        if same == MAX_PER_FILE {
            let what = if severity == Severity::Error { "errors" } else { "warnings" };
            let message = format!("further {what} in this file are not shown (the first {MAX_PER_FILE} are above)");
            self.items.push(Diagnostic { severity, file: self.file.clone(), pos: None, yaml_path: String::new(), message, hint: None });
            return;
        }
        // Paths are built from the file's own keys: quote each one short.
        let yaml_path = if path.len() <= EXCERPT_CHARS { path.to_owned() } else { path.split('.').map(excerpt).collect::<Vec<_>>().join(".") };
        self.items.push(Diagnostic { severity, file: self.file.clone(), pos, yaml_path, message, hint });
    }

    pub fn has_errors(&self) -> bool {
        self.items.iter().any(|d| d.severity == Severity::Error)
    }

    pub fn warnings(&self) -> impl Iterator<Item = &Diagnostic> {
        self.items.iter().filter(|d| d.severity == Severity::Warning)
    }

    /// `Ok(warnings)` when there is no error, else every diagnostic.
    pub fn finish(self) -> Result<Vec<Diagnostic>, ConfigError> {
        if self.has_errors() {
            Err(ConfigError { diagnostics: self.items })
        } else {
            Ok(self.items)
        }
    }
}

/// A file that could not be loaded, with everything wrong in it.
#[derive(Debug, Clone, PartialEq)]
pub struct ConfigError {
    pub diagnostics: Vec<Diagnostic>,
}

impl ConfigError {
    pub fn single(file: &str, pos: Option<Pos>, path: &str, message: impl Into<String>, hint: Option<String>) -> Self {
        let mut d = Diags::new(file);
        d.error(pos, path, message, hint);
        Self { diagnostics: d.items }
    }

    pub fn errors(&self) -> impl Iterator<Item = &Diagnostic> {
        self.diagnostics.iter().filter(|d| d.severity == Severity::Error)
    }
}

impl fmt::Display for ConfigError {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let n = self.errors().count();
        for (i, d) in self.errors().enumerate() {
            if i > 0 {
                writeln!(f)?;
            }
            write!(f, "{d}")?;
        }
        if n > 1 {
            write!(f, "\n{n} errors")?;
        }
        Ok(())
    }
}

impl std::error::Error for ConfigError {}

/// The closest candidate to a misspelt name, if it is close enough to be
/// a plausible typo.
pub fn did_you_mean<'a>(name: &str, candidates: impl IntoIterator<Item = &'a str>) -> Option<&'a str> {
    let lower = name.to_ascii_lowercase();
    candidates.into_iter().map(|c| (edit_distance(&lower, c), c)).filter(|(d, c)| *d <= (c.len() / 3).max(2)).min_by_key(|(d, _)| *d).map(|(_, c)| c)
}

fn edit_distance(a: &str, b: &str) -> usize {
    let b: Vec<char> = b.chars().collect();
    let mut prev: Vec<usize> = (0..=b.len()).collect();
    for (i, ca) in a.chars().enumerate() {
        let mut cur = vec![i + 1; b.len() + 1];
        for (j, cb) in b.iter().enumerate() {
            let sub = prev[j] + usize::from(ca != *cb);
            cur[j + 1] = sub.min(prev[j + 1] + 1).min(cur[j] + 1);
        }
        prev = cur;
    }
    prev[b.len()]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn suggestions_for_typos_only() {
        let keys = ["mass_kg", "payload_kg", "frontal_area_m2"];
        assert_eq!(did_you_mean("mas_kg", keys), Some("mass_kg"));
        assert_eq!(did_you_mean("frontal_area", keys), Some("frontal_area_m2"));
        assert_eq!(did_you_mean("colour", keys), None);
    }

    #[test]
    fn excerpts_are_short_and_printable() {
        assert_eq!(excerpt("abc"), "abc");
        assert_eq!(excerpt("a\0b\tc\u{1b}[31m"), "a\\0b\\tc\\u{1b}[31m");
        let long = "x".repeat(100);
        assert_eq!(excerpt(&long), format!("{}…", "x".repeat(EXCERPT_CHARS)));
        assert_eq!(excerpt("\u{202e}evil"), "\\u{202e}evil");
    }

    #[test]
    fn display_escapes_what_a_terminal_would_act_on() {
        let mut d = Diags::new("t.yaml");
        d.error(None, "a\u{1b}b", "found `\u{1b}[2J`", None);
        assert_eq!(d.items[0].to_string(), "error: t.yaml: a\\u{1b}b: found `\\u{1b}[2J`");
    }

    #[test]
    fn display_names_file_line_path_and_hint() {
        let mut d = Diags::new("car.yaml");
        d.error(Some(Pos { line: 5, col: 12 }), "vehicle.mass_kg", "expected a number > 0, found -1600", Some("mass is the kerb mass in kg".into()));
        let e = d.finish().unwrap_err();
        assert_eq!(e.to_string(), "error: car.yaml:5:12: vehicle.mass_kg: expected a number > 0, found -1600\n  hint: mass is the kerb mass in kg");
    }
}
