//! Frozen components: files in `resources/models/` that no guest in this
//! checkout builds any more (the 0.1.0 builds of the example models), kept
//! byte for byte. `guest-models/frozen.toml` lists each one with its
//! sha256 and the commit whose sources built it.

use anyhow::{Context, Result, bail};
use serde::Deserialize;

use crate::layout::Layout;
use crate::ship::sha256_hex;

/// One frozen component, as `frozen.toml` lists it.
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Frozen {
    /// File name in `resources/models/`.
    pub file: String,
    /// The model name its `describe` reports.
    pub model: String,
    pub world: String,
    /// The WIT package version it implements, e.g. `0.1.0`.
    pub wit: String,
    /// The guest folder it was built from, relative to the repository.
    pub source: String,
    /// The commit whose `source` built it.
    pub built_from: String,
    pub sha256: String,
}

#[derive(Deserialize)]
#[serde(deny_unknown_fields)]
struct List {
    frozen: Vec<Frozen>,
}

/// The committed list, `guest-models/frozen.toml`.
pub fn load(layout: &Layout) -> Result<Vec<Frozen>> {
    let path = layout.guests.join("frozen.toml");
    let text = std::fs::read_to_string(&path)
        .with_context(|| format!("could not read {}", layout.display_rel(&path)))?;
    parse(&text).with_context(|| format!("invalid {}", layout.display_rel(&path)))
}

pub(crate) fn parse(text: &str) -> Result<Vec<Frozen>> {
    let list: List = toml::from_str(text)?;
    let mut names: Vec<&str> = list.frozen.iter().map(|f| f.file.as_str()).collect();
    names.sort_unstable();
    if let Some(w) = names.windows(2).find(|w| w[0] == w[1]) {
        bail!("{} is listed twice", w[0]);
    }
    for f in &list.frozen {
        if f.sha256.len() != 64
            || !f
                .sha256
                .bytes()
                .all(|b| b.is_ascii_hexdigit() && !b.is_ascii_uppercase())
        {
            bail!("{}: sha256 must be 64 lower-case hex digits", f.file);
        }
    }
    Ok(list.frozen)
}

/// What is wrong with a frozen file in `resources/models/`, if anything.
pub fn problem(layout: &Layout, f: &Frozen) -> Option<String> {
    let path = layout.resources.join(&f.file);
    let rel = layout.display_rel(&path);
    match std::fs::read(&path) {
        Ok(bytes) if sha256_hex(&bytes) == f.sha256 => None,
        Ok(bytes) => Some(format!(
            "{rel} is frozen with sha256 {} but holds {} ({} bytes)",
            f.sha256,
            sha256_hex(&bytes),
            bytes.len()
        )),
        Err(e) => Some(format!("{rel} is frozen but cannot be read: {e}")),
    }
}

/// Fails on the first frozen file that is missing or not its bytes.
pub fn require_intact(layout: &Layout, frozen: &[Frozen]) -> Result<()> {
    let problems: Vec<String> = frozen.iter().filter_map(|f| problem(layout, f)).collect();
    if !problems.is_empty() {
        bail!(
            "{}\nhint: restore the frozen files with `git checkout -- resources/models/`; they are never rebuilt",
            problems.join("\n")
        );
    }
    Ok(())
}
