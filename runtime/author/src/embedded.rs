//! The files built into the binary (see build.rs): templates, SDKs and the
//! WIT 0.2.0 package, by logical path (`templates/rust/battery/Cargo.toml`,
//! `sdk/c/vehron_sdk.h`, `wit/battery.wit`).

use crate::componentize::WitWorld;
use crate::error::AuthorError;
use crate::project::Slot;

include!(concat!(env!("OUT_DIR"), "/embedded.rs"));

/// The files under `prefix/` (`prefix` without the trailing slash), with
/// their paths relative to it.
pub fn under(prefix: &str) -> impl Iterator<Item = (&'static str, &'static [u8])> + '_ {
    under_in(EMBEDDED, prefix)
}

/// [`under`] over any set of `(logical path, bytes)` (tests give their own).
pub fn under_in<'f: 'p, 'p>(files: &'f [(&'f str, &'f [u8])], prefix: &'p str) -> impl Iterator<Item = (&'f str, &'f [u8])> + 'p {
    files.iter().filter_map(move |(path, bytes)| {
        let rel = path.strip_prefix(prefix)?.strip_prefix('/')?;
        Some((rel, *bytes))
    })
}

/// The `.wit` files of the package new projects target, as text.
pub fn wit_files() -> Vec<(&'static str, &'static str)> {
    under("wit").filter_map(|(name, bytes)| Some((name, std::str::from_utf8(bytes).ok()?))).collect()
}

/// The world of `slot` in the built-in WIT: what every component a project
/// builds is checked against, whatever the project's own copy says.
pub fn world(slot: Slot) -> Result<WitWorld, AuthorError> {
    let files = wit_files();
    if files.is_empty() {
        return Err(AuthorError::new("this vehron was built without its WIT files (wit/since_v0.2.0)"));
    }
    WitWorld::from_files("vehron's built-in WIT vehron:models@0.2.0", &files, slot.world())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_wit_package_is_embedded_and_holds_every_world() {
        let names: Vec<&str> = wit_files().iter().map(|(n, _)| *n).collect();
        assert!(names.contains(&"worlds.wit") && names.contains(&"types.wit"), "{names:?}");
        for slot in Slot::ALL {
            let w = world(slot).unwrap();
            assert_eq!(w.export_names(), [format!("vehron:models/{}@0.2.0", slot.name())]);
        }
    }

    #[test]
    fn nothing_but_sources_is_embedded() {
        for (path, _) in EMBEDDED {
            let name = path.rsplit('/').next().unwrap();
            assert!(!path.split('/').any(|c| c == "target" || c == "out" || c.starts_with('.') && c != ".gitignore"), "{path}");
            assert!(!name.ends_with(".wasm") && !name.ends_with(".a") && !name.ends_with(".so"), "{path}");
        }
        let mut paths: Vec<&str> = EMBEDDED.iter().map(|(p, _)| *p).collect();
        paths.dedup();
        assert_eq!(paths.len(), EMBEDDED.len(), "sorted and unique");
    }
}
