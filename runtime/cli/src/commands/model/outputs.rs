//! `model test --out`: one CSV row per trace row, `step` (1-based), the
//! output record's fields, then the channels named as timeseries.csv
//! names them (without the slot prefix). Numbers are formatted as in
//! timeseries.csv (shortest round-trip text, zero as `0.0`); an absent
//! option is an empty cell. Written whole to a temporary file beside the
//! target, then renamed into place.

use super::test::Ran;
use crate::error::CliError;
use std::io::Write;
use std::path::Path;

pub(super) fn write(path: &Path, fields: &[&str], channels: &[String], ran: &Ran) -> Result<(), CliError> {
    let bytes = csv(fields, channels, ran);
    let dir = path.parent().filter(|d| !d.as_os_str().is_empty()).unwrap_or(Path::new("."));
    let fail = |what: &str, e: std::io::Error| CliError::output(format!("{}: cannot {what}: {}", path.display(), vehron_config::io_reason(&e)));
    let name = path.file_name().map(|n| n.to_string_lossy().into_owned()).unwrap_or_default();
    let tmp = dir.join(format!(".{name}.tmp-{}", std::process::id()));
    let written = std::fs::File::create(&tmp).and_then(|mut f| f.write_all(&bytes).and_then(|()| f.sync_all()));
    if let Err(e) = written {
        let _ = std::fs::remove_file(&tmp);
        return Err(fail("write", e));
    }
    std::fs::rename(&tmp, path).map_err(|e| {
        let _ = std::fs::remove_file(&tmp);
        fail("rename into place", e)
    })
}

fn csv(fields: &[&str], channels: &[String], ran: &Ran) -> Vec<u8> {
    let mut out = Vec::with_capacity(64 * (ran.fields.len() + 1));
    out.extend_from_slice(b"step");
    for name in fields.iter().copied().chain(channels.iter().map(String::as_str)) {
        out.push(b',');
        out.extend_from_slice(name.as_bytes());
    }
    out.push(b'\n');
    let mut ryu = ryu::Buffer::new();
    for (k, (values, chans)) in ran.fields.iter().zip(&ran.channels).enumerate() {
        out.extend_from_slice((k + 1).to_string().as_bytes());
        for v in values.iter().copied().chain(chans.iter().map(|&c| Some(c))) {
            out.push(b',');
            if let Some(x) = v {
                number(&mut out, &mut ryu, x);
            }
        }
        out.push(b'\n');
    }
    out
}

/// As timeseries.csv writes a number.
fn number(out: &mut Vec<u8>, ryu: &mut ryu::Buffer, x: f64) {
    if x == 0.0 {
        out.extend_from_slice(b"0.0");
    } else if x.is_finite() {
        out.extend_from_slice(ryu.format_finite(x).as_bytes());
    } else {
        // The slot checks refuse non-finite outputs; a channel may carry one.
        out.extend_from_slice(if x.is_nan() {
            b"nan" as &[u8]
        } else if x > 0.0 {
            b"inf"
        } else {
            b"-inf"
        });
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    #[test]
    fn rows_fields_then_channels_absent_empty() {
        let ran = Ran { fields: vec![vec![Some(1.5), None], vec![Some(-0.0), Some(1e-20)]], channels: vec![vec![2.0], vec![3.25]], step_time: Duration::ZERO };
        let text = String::from_utf8(csv(&["a_w", "b_w"], &["c_v".into()], &ran)).unwrap();
        assert_eq!(text, "step,a_w,b_w,c_v\n1,1.5,,2.0\n2,0.0,1e-20,3.25\n");
    }
}
