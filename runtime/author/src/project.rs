//! `vehron-model.toml`: what a model project is (name, slot, language,
//! WIT version). `vehron model new` writes it; `vehron model build` reads it.
//!
//! ```toml
//! [model]
//! name = "my-battery"   # [a-z][a-z0-9-]*; the component is out/my_battery.wasm
//! slot = "battery"      # battery | hvac | motor
//! language = "rust"     # rust | c | go
//! wit = "0.2.0"         # the vehron:models version the project targets
//! ```

use std::path::{Path, PathBuf};

use serde::Deserialize;

use crate::error::AuthorError;

pub const PROJECT_FILE: &str = "vehron-model.toml";

/// The WIT versions a new project may target.
pub const WIT_VERSIONS: &[&str] = &["0.2.0"];

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Slot {
    Battery,
    Hvac,
    Motor,
}

impl Slot {
    pub const ALL: [Slot; 3] = [Slot::Battery, Slot::Hvac, Slot::Motor];

    pub fn name(self) -> &'static str {
        match self {
            Slot::Battery => "battery",
            Slot::Hvac => "hvac",
            Slot::Motor => "motor",
        }
    }

    /// The WIT world a component of this slot implements.
    pub fn world(self) -> &'static str {
        match self {
            Slot::Battery => "battery-model",
            Slot::Hvac => "hvac-model",
            Slot::Motor => "motor-model",
        }
    }

    pub fn parse(s: &str) -> Option<Slot> {
        Slot::ALL.into_iter().find(|k| k.name() == s)
    }
}

#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "lowercase")]
pub enum Language {
    Rust,
    C,
    Go,
}

impl Language {
    pub const ALL: [Language; 3] = [Language::Rust, Language::C, Language::Go];

    pub fn name(self) -> &'static str {
        match self {
            Language::Rust => "rust",
            Language::C => "c",
            Language::Go => "go",
        }
    }

    pub fn parse(s: &str) -> Option<Language> {
        Language::ALL.into_iter().find(|l| l.name() == s)
    }
}

/// A model project on disk.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Project {
    /// The folder holding `vehron-model.toml` (absolute).
    pub dir: PathBuf,
    pub name: String,
    pub slot: Slot,
    pub language: Language,
    pub wit: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct File {
    model: ModelTable,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct ModelTable {
    name: String,
    slot: Slot,
    language: Language,
    wit: String,
}

impl Project {
    /// Reads `DIR/vehron-model.toml`.
    pub fn load(dir: &Path) -> Result<Project, AuthorError> {
        let file = dir.join(PROJECT_FILE);
        let text = std::fs::read_to_string(&file)
            .map_err(|e| AuthorError::new(format!("{}: cannot read: {e}", file.display())).with_hint("give the folder `vehron model new` wrote (it holds vehron-model.toml)"))?;
        let parsed: File = toml::from_str(&text).map_err(|e| {
            AuthorError::new(format!("{}: {}", file.display(), e.message().trim())).with_hint("expected [model] with name, slot (battery|hvac|motor), language (rust|c|go) and wit (0.2.0)")
        })?;
        let m = parsed.model;
        check_name(&m.name).map_err(|e| AuthorError::new(format!("{}: model.name: {e}", file.display())))?;
        if !WIT_VERSIONS.contains(&m.wit.as_str()) {
            return Err(AuthorError::new(format!("{}: model.wit: no SDK for WIT {}", file.display(), m.wit)).with_hint(format!("supported: {}", WIT_VERSIONS.join(", "))));
        }
        let dir = dir.canonicalize().map_err(|e| AuthorError::new(format!("{}: {e}", dir.display())))?;
        Ok(Project { dir, name: m.name, slot: m.slot, language: m.language, wit: m.wit })
    }

    /// The name as an identifier (`my-battery` → `my_battery`): the Rust
    /// crate, the Go package and the component file stem.
    pub fn ident(&self) -> String {
        self.name.replace('-', "_")
    }
}

/// A model name: `[a-z][a-z0-9-]*`, at most 64 characters, no `--` and no
/// trailing `-` (it becomes a crate, a Go module and a file name).
pub fn check_name(name: &str) -> Result<(), String> {
    let ok_chars = name.chars().all(|c| c.is_ascii_lowercase() || c.is_ascii_digit() || c == '-');
    let first_ok = name.chars().next().is_some_and(|c| c.is_ascii_lowercase());
    if name.is_empty() || name.len() > 64 || !ok_chars || !first_ok || name.ends_with('-') || name.contains("--") {
        return Err(format!("'{name}' is not a model name: use lower-case letters, digits and single dashes, starting with a letter (e.g. my-battery)"));
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn names() {
        assert!(check_name("my-battery").is_ok());
        assert!(check_name("b2").is_ok());
        for bad in ["", "My", "2b", "a--b", "a-", "a_b", "a b"] {
            assert!(check_name(bad).is_err(), "{bad}");
        }
    }

    #[test]
    fn loads_and_refuses() {
        let d = tempfile::tempdir().unwrap();
        let f = d.path().join(PROJECT_FILE);
        std::fs::write(&f, "[model]\nname = \"my-battery\"\nslot = \"battery\"\nlanguage = \"c\"\nwit = \"0.2.0\"\n").unwrap();
        let p = Project::load(d.path()).unwrap();
        assert_eq!((p.slot, p.language, p.ident().as_str()), (Slot::Battery, Language::C, "my_battery"));
        std::fs::write(&f, "[model]\nname = \"x\"\nslot = \"brake\"\nlanguage = \"c\"\nwit = \"0.2.0\"\n").unwrap();
        let e = Project::load(d.path()).unwrap_err();
        assert!(e.message.contains("brake") || e.message.contains("slot"), "{e}");
        std::fs::write(&f, "[model]\nname = \"x\"\nslot = \"hvac\"\nlanguage = \"c\"\nwit = \"0.1.0\"\n").unwrap();
        assert!(Project::load(d.path()).unwrap_err().message.contains("0.1.0"));
    }
}
