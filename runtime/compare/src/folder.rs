//! Writing a comparison folder: everything into a private temporary
//! folder beside the target, then one rename, so a reader never sees a
//! half-written comparison and a failure leaves nothing behind. An
//! existing non-empty folder is refused, never overwritten.

use crate::build::Comparison;
use crate::overlay::{self, Line, OVERLAYS};
use crate::package::Package;
use crate::{page, render, CompareError};
use std::path::{Path, PathBuf};

/// Writes `comparison.json`, `comparison.md`, `index.html` and
/// `plots/*.png|svg` into `dir` (created; it must not exist or be empty).
pub fn write(dir: &Path, c: &Comparison, packages: &[Package]) -> Result<PathBuf, CompareError> {
    if dir.is_file() {
        return Err(CompareError::input(format!("{} is a file; --output names the folder to write the comparison into", dir.display()), None));
    }
    if std::fs::read_dir(dir).is_ok_and(|mut d| d.next().is_some()) {
        return Err(CompareError::input(
            format!("{} already exists and is not empty; a comparison never overwrites a folder", dir.display()),
            Some("name a new folder with --output, or remove this one".into()),
        ));
    }
    let name = dir.file_name().ok_or_else(|| CompareError::input(format!("{}: --output needs a folder name", dir.display()), None))?;
    let parent = dir.parent().filter(|p| !p.as_os_str().is_empty()).unwrap_or(Path::new("."));
    std::fs::create_dir_all(parent).map_err(|e| write_err(parent, "create", &e))?;
    let tmp = parent.join(format!(".{}.tmp-{}", name.to_string_lossy(), std::process::id()));
    let _ = std::fs::remove_dir_all(&tmp);
    // rename(2) also replaces an empty folder (checked above).
    let result = fill(&tmp, c, packages).and_then(|()| std::fs::rename(&tmp, dir).map_err(|e| write_err(dir, "rename into", &e)));
    if result.is_err() {
        let _ = std::fs::remove_dir_all(&tmp);
    }
    result.map(|()| dir.to_path_buf())
}

fn write_err(path: &Path, action: &str, e: &std::io::Error) -> CompareError {
    CompareError::output(format!("cannot {action} {}: {}", path.display(), vehron_config::io_reason(e)))
}

fn put(path: &Path, bytes: &[u8]) -> Result<(), CompareError> {
    std::fs::write(path, bytes).map_err(|e| write_err(path, "write", &e))
}

fn fill(tmp: &Path, c: &Comparison, packages: &[Package]) -> Result<(), CompareError> {
    std::fs::create_dir(tmp).map_err(|e| write_err(tmp, "create", &e))?;
    put(&tmp.join("comparison.json"), render::json_text(c).as_bytes())?;
    put(&tmp.join("comparison.md"), render::markdown(c).as_bytes())?;
    let lines: Vec<Line> =
        c.packages.iter().zip(packages).filter_map(|(l, p)| p.series.as_ref().map(|series| Line { label: l.label.clone(), caption: [l.vehicle.clone(), l.testcase.clone()], series })).collect();
    let mut svgs = Vec::new();
    if !lines.is_empty() {
        let plots = tmp.join("plots");
        std::fs::create_dir(&plots).map_err(|e| write_err(&plots, "create", &e))?;
        // One thread per plot; results are taken in order, so the files
        // and the page do not depend on which finished first.
        let rendered: Vec<Result<String, CompareError>> = std::thread::scope(|s| {
            let handles: Vec<_> = OVERLAYS
                .iter()
                .map(|o| {
                    let (lines, plots) = (&lines, &plots);
                    s.spawn(move || {
                        let png = plots.join(format!("{}.png", o.name));
                        overlay::png(o, lines, &png).map_err(|r| CompareError::output(format!("cannot render {}: {r}", png.display())))?;
                        overlay::svg(o, lines).map_err(|r| CompareError::output(format!("cannot render {}.svg: {r}", o.name)))
                    })
                })
                .collect();
            handles.into_iter().map(|h| h.join().unwrap_or_else(|_| Err(CompareError::output("a plot thread panicked")))).collect()
        });
        for (o, svg) in OVERLAYS.iter().zip(rendered) {
            let svg = svg?;
            put(&plots.join(format!("{}.svg", o.name)), svg.as_bytes())?;
            svgs.push((o.title.to_string(), svg));
        }
    }
    put(&tmp.join("index.html"), page::index_html(c, &svgs).as_bytes())
}
