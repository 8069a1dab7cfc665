//! `vehron validate`: load each file the way a run would, report all.

use crate::args::ValidateArgs;
use crate::error::CliError;
use crate::{packaged, report};
use vehron_config::Filesystem;

pub fn validate(a: ValidateArgs) -> Result<(), CliError> {
    let fs = Filesystem { packaged: Some(&packaged::lookup) };
    let mut failed = 0;
    for path in &a.files {
        let display = path.display().to_string();
        let is_csv = path.extension().is_some_and(|e| e.eq_ignore_ascii_case("csv"));
        let outcome: Result<(String, Vec<vehron_config::Diagnostic>), vehron_config::ConfigError> = if is_csv {
            std::fs::read(path)
                .map_err(|e| vehron_config::ConfigError::single(&display, None, "", format!("cannot open: {}", vehron_config::io_reason(&e)), None))
                .and_then(|bytes| {
                    let name = path.file_stem().map_or(String::new(), |s| s.to_string_lossy().into_owned());
                    vehron_config::parse_cycle(&String::from_utf8_lossy(&bytes), &display, &name)
                })
                .map(|c| (format!("drive cycle, {} rows, {:.0} s, {:.3} km, top {:.1} km/h", c.time_s.len(), c.duration_s(), c.distance_m() / 1000.0, c.max_speed_ms() * 3.6), Vec::new()))
        } else if looks_like_testcase(path) {
            vehron_config::load_testcase(path, &fs).map(|t| (format!("testcase `{}`", t.identity.name), t.warnings))
        } else {
            vehron_config::load_vehicle(path, &fs).map(|v| (format!("vehicle `{}`", v.body.name), v.warnings))
        };
        match outcome {
            Ok((what, warnings)) => {
                for w in warnings {
                    report::say(&w);
                }
                report::say(&format!("ok: {display}: {what}"));
            }
            Err(e) => {
                report::say(&e);
                failed += 1;
            }
        }
    }
    if failed > 0 {
        return Err(CliError::input(format!("{failed} of {} file(s) did not validate", a.files.len()), None));
    }
    Ok(())
}

/// A testcase has a `testcase:` or `route:` section at the top level.
fn looks_like_testcase(path: &std::path::Path) -> bool {
    std::fs::read_to_string(path).is_ok_and(|s| s.lines().any(|l| l.starts_with("testcase:") || l.starts_with("route:")))
}
