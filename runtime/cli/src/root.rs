//! The root folder of a run (`--root DIR`, as Typst has): files that a
//! vehicle or testcase references must lie under it, so a shared case
//! cannot read, print or package files from elsewhere on the machine.
//! By default it is the nearest folder holding every file named on the
//! command line.

use crate::error::CliError;
use std::path::{Path, PathBuf};
use vehron_config::files::canonical_folder;
use vehron_config::Root;

/// The root for `named` files: `explicit` when given (it must hold them
/// all), else their nearest common folder, symlinks resolved.
pub fn for_files(explicit: Option<&Path>, named: &[&Path]) -> Result<Root, CliError> {
    let Some(dir) = explicit else {
        let folders: Vec<PathBuf> = named.iter().filter_map(|p| canonical_folder(p)).collect();
        // With no named file on disk there is nothing to read: the
        // loader reports the missing file first.
        let common = common_ancestor(&folders).unwrap_or_else(|| PathBuf::from("."));
        return Root::new(&common, shown(&common)).map_err(|e| CliError::input(format!("cannot use {} as the root: {}", common.display(), vehron_config::io_reason(&e)), None));
    };
    if !dir.is_dir() {
        return Err(CliError::input(format!("--root {}: not a folder", dir.display()), Some("--root names the folder that referenced files must lie under".into())));
    }
    let root = Root::new(dir, dir.display().to_string()).map_err(|e| CliError::input(format!("--root {}: {}", dir.display(), vehron_config::io_reason(&e)), None))?;
    for p in named {
        if canonical_folder(p).is_some_and(|f| !f.starts_with(root.dir())) {
            return Err(CliError::input(
                format!("{} lies outside the root folder {} given with --root", p.display(), dir.display()),
                Some("the root must hold the files named on the command line; pass a folder above them".into()),
            ));
        }
    }
    Ok(root)
}

fn common_ancestor(folders: &[PathBuf]) -> Option<PathBuf> {
    let (first, rest) = folders.split_first()?;
    let mut common = first.clone();
    for f in rest {
        while !f.starts_with(&common) {
            if !common.pop() {
                break;
            }
        }
    }
    Some(common)
}

/// How messages name the root: relative to the current folder when it
/// lies under it (so messages do not depend on where the study is), else
/// absolute. Only for display; nothing is looked up there.
fn shown(root: &Path) -> String {
    let here = std::env::current_dir().ok().and_then(|d| std::fs::canonicalize(d).ok());
    match here.as_deref().and_then(|h| root.strip_prefix(h).ok()) {
        Some(rel) if rel.as_os_str().is_empty() => ".".into(),
        Some(rel) => rel.display().to_string(),
        None => root.display().to_string(),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_common_ancestor_is_the_nearest_shared_folder() {
        let p = |s: &str| PathBuf::from(s);
        assert_eq!(common_ancestor(&[p("/a/b/vehicles"), p("/a/b/testcases")]), Some(p("/a/b")));
        assert_eq!(common_ancestor(&[p("/a/b"), p("/a/b")]), Some(p("/a/b")));
        assert_eq!(common_ancestor(&[p("/a/b"), p("/c")]), Some(p("/")));
        assert_eq!(common_ancestor(&[]), None);
    }
}
