//! The package's files against its manifest.json: every file listed must
//! be there with its size and sha256, and every file there must be listed
//! (the manifest does not list itself). All problems are collected, not
//! just the first.

use serde_json::Value;
use std::collections::BTreeMap;
use std::path::{Component, Path};

pub const MANIFEST: &str = "manifest.json";

/// What the check found.
#[derive(Debug, Default)]
pub struct FileCheck {
    /// Files the manifest lists.
    pub listed: usize,
    /// `path: what differs`.
    pub changed: Vec<String>,
    pub missing: Vec<String>,
    pub unlisted: Vec<String>,
    /// Faults of the manifest itself (a key missing, a path that escapes).
    pub manifest: Vec<String>,
}

impl FileCheck {
    pub fn tampered(&self) -> bool {
        !(self.changed.is_empty() && self.missing.is_empty() && self.unlisted.is_empty() && self.manifest.is_empty())
    }

    /// One line per problem, grouped.
    pub fn lines(&self) -> Vec<String> {
        let mut out: Vec<String> = self.manifest.iter().map(|m| format!("manifest.json: {m}")).collect();
        out.extend(self.changed.iter().map(|c| format!("changed   {c}")));
        out.extend(self.missing.iter().map(|m| format!("missing   {m}")));
        out.extend(self.unlisted.iter().map(|u| format!("unlisted  {u}")));
        out
    }
}

/// A listed path that stays inside the package: relative, no `..`.
fn inside(p: &str) -> bool {
    let path = Path::new(p);
    !p.is_empty() && path.components().all(|c| matches!(c, Component::Normal(_)))
}

/// Checks the files under `dir` against `manifest`.
pub fn check(dir: &Path, manifest: &Value) -> FileCheck {
    let mut fc = FileCheck::default();
    if manifest.get("created").is_none() {
        fc.manifest.push("the `created` key is missing".into());
    }
    let mut listed: BTreeMap<String, (u64, String)> = BTreeMap::new();
    match manifest.get("files").and_then(Value::as_array) {
        None => fc.manifest.push("no `files` list".into()),
        Some(files) => {
            for (i, f) in files.iter().enumerate() {
                let entry = (f.get("path").and_then(Value::as_str), f.get("size_bytes").and_then(Value::as_u64), f.get("sha256").and_then(Value::as_str));
                match entry {
                    (Some(p), Some(size), Some(sha)) if inside(p) && p != MANIFEST => {
                        if listed.insert(p.to_string(), (size, sha.to_string())).is_some() {
                            fc.manifest.push(format!("`{p}` is listed twice"));
                        }
                    }
                    (Some(p), Some(_), Some(_)) => fc.manifest.push(format!("files[{i}]: `{p}` is not a path inside the package")),
                    _ => fc.manifest.push(format!("files[{i}] lacks a path, size_bytes or sha256")),
                }
            }
        }
    }
    fc.listed = listed.len();
    let mut present = Vec::new();
    walk(dir, "", &mut present, &mut fc);
    for rel in &present {
        match listed.get(rel) {
            None if rel != MANIFEST => fc.unlisted.push(rel.clone()),
            None => {}
            Some((size, sha)) => match vehron_case::manifest::hash_file(&dir.join(rel)) {
                Ok((s, _)) if s != *size => fc.changed.push(format!("{rel}: {s} bytes, the manifest says {size}")),
                Ok((_, h)) if h != *sha => fc.changed.push(format!("{rel}: sha256 {h}, the manifest says {sha}")),
                Ok(_) => {}
                Err(e) => fc.changed.push(format!("{rel}: cannot be read ({})", vehron_config::io_reason(&e))),
            },
        }
    }
    fc.missing = listed.keys().filter(|p| !present.contains(p)).cloned().collect();
    fc
}

/// Every file under `dir`, relative with `/`, sorted. A symbolic link is
/// never followed: the manifest covers files, so a link is a change.
fn walk(dir: &Path, prefix: &str, out: &mut Vec<String>, fc: &mut FileCheck) {
    let Ok(entries) = std::fs::read_dir(dir) else {
        fc.changed.push(format!("{}: the folder cannot be read", if prefix.is_empty() { "." } else { prefix }));
        return;
    };
    let mut names: Vec<(String, std::fs::FileType)> = entries.flatten().filter_map(|e| Some((e.file_name().into_string().ok()?, e.file_type().ok()?))).collect();
    names.sort_by(|a, b| a.0.cmp(&b.0));
    for (name, kind) in names {
        let rel = if prefix.is_empty() { name.clone() } else { format!("{prefix}/{name}") };
        if kind.is_dir() {
            walk(&dir.join(&name), &rel, out, fc);
        } else if kind.is_symlink() {
            fc.changed.push(format!("{rel}: is a symbolic link, not a file"));
        } else {
            out.push(rel);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use serde_json::json;

    #[test]
    fn changed_missing_and_unlisted_files_are_all_named() {
        let d = std::env::temp_dir().join(format!("vehron-verify-files-{}", std::process::id()));
        let _ = std::fs::remove_dir_all(&d);
        std::fs::create_dir_all(d.join("inputs")).unwrap();
        std::fs::write(d.join("a.txt"), "a").unwrap();
        std::fs::write(d.join("inputs/b.txt"), "b").unwrap();
        std::fs::write(d.join("extra.txt"), "x").unwrap();
        std::fs::write(d.join(MANIFEST), "{}").unwrap();
        let sha_a = vehron_case::manifest::hash_file(&d.join("a.txt")).unwrap().1;
        let m = json!({"created": null, "files": [
            {"path": "a.txt", "size_bytes": 1, "sha256": sha_a},
            {"path": "inputs/b.txt", "size_bytes": 1, "sha256": "00"},
            {"path": "gone.txt", "size_bytes": 1, "sha256": "00"},
            {"path": "../escape", "size_bytes": 1, "sha256": "00"},
        ]});
        let fc = check(&d, &m);
        assert!(fc.tampered());
        assert_eq!(fc.listed, 3);
        assert_eq!(fc.changed.len(), 1, "{:?}", fc.changed);
        assert!(fc.changed[0].starts_with("inputs/b.txt: sha256 "), "{:?}", fc.changed);
        assert_eq!(fc.missing, ["gone.txt"]);
        assert_eq!(fc.unlisted, ["extra.txt"]);
        assert_eq!(fc.manifest, ["files[3]: `../escape` is not a path inside the package"]);
        let ok = json!({"created": "x", "files": [{"path": "a.txt", "size_bytes": 1, "sha256": sha_a}]});
        std::fs::remove_dir_all(d.join("inputs")).unwrap();
        std::fs::remove_file(d.join("extra.txt")).unwrap();
        assert!(!check(&d, &ok).tampered(), "{:?}", check(&d, &ok).lines());
        let _ = std::fs::remove_dir_all(&d);
    }
}
