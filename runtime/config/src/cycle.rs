//! Drive-cycle CSV reader. Format: `time_s,speed_kmh` with an optional
//! third column `grade_pct` (road grade, %) or `elevation_m` (grade is
//! derived along distance). A header row is optional for the two-column
//! form (VEHRON files often have none); `#` lines are comments; a UTF-8
//! BOM and Windows line endings are accepted. Time must start at 0 and
//! increase strictly; speeds must be finite and in 0..=500 km/h.

use crate::diag::{excerpt, ConfigError, Diags};
use crate::schema::compact;
use crate::yaml::Pos;

/// Fastest speed a trace may hold, km/h: past any road vehicle, and low
/// enough that the road-load terms stay far from overflow.
pub const MAX_SPEED_KMH: f64 = 500.0;

/// How grade varies along a cycle.
#[derive(Debug, Clone, PartialEq)]
pub enum GradeProfile {
    /// The testcase's constant grade applies.
    None,
    /// Grade at each point (rad), linearly interpolated in time.
    Points(Vec<f64>),
    /// Grade of the segment from point i to i+1 (rad), from elevations.
    Segments(Vec<f64>),
}

/// A speed trace in SI units.
#[derive(Debug, Clone, PartialEq)]
pub struct DriveCycle {
    pub name: String,
    pub time_s: Vec<f64>,
    pub speed_ms: Vec<f64>,
    pub grade: GradeProfile,
}

impl DriveCycle {
    pub fn duration_s(&self) -> f64 {
        *self.time_s.last().unwrap_or(&0.0)
    }

    /// Trapezoidal distance of one pass, m.
    pub fn distance_m(&self) -> f64 {
        self.time_s.windows(2).zip(self.speed_ms.windows(2)).map(|(t, v)| 0.5 * (v[0] + v[1]) * (t[1] - t[0])).sum()
    }

    pub fn max_speed_ms(&self) -> f64 {
        self.speed_ms.iter().copied().fold(0.0, f64::max)
    }
}

#[derive(Clone, Copy, PartialEq)]
enum Third {
    None,
    Grade,
    Elevation,
}

/// Parses a cycle; `file` names it in messages.
pub fn parse_cycle(text: &str, file: &str, name: &str) -> Result<DriveCycle, ConfigError> {
    crate::diag::refuse_binary(file, text, "time_s,speed_kmh")?;
    let mut d = Diags::new(file);
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let mut third = Third::None;
    let mut header_seen = false;
    let (mut time_s, mut speed_ms, mut extra) = (Vec::new(), Vec::new(), Vec::new());
    let mut data_lines = Vec::new();
    for (i, raw) in text.lines().enumerate() {
        let line_no = i as u32 + 1;
        let line = raw.trim_end_matches('\r').trim();
        if line.is_empty() || line.starts_with('#') {
            continue;
        }
        let cells: Vec<&str> = line.split(',').map(str::trim).collect();
        let pos = Some(Pos { line: line_no, col: 1 });
        if !header_seen && time_s.is_empty() && cells.iter().any(|c| c.parse::<f64>().is_err()) {
            header_seen = true;
            third = match read_header(&cells, &mut d, pos) {
                Some(t) => t,
                None => return Err(ConfigError { diagnostics: d.items }),
            };
            continue;
        }
        header_seen = true;
        let want = if third == Third::None { 2 } else { 3 };
        if cells.len() != want {
            d.error(pos, "", format!("expected {want} columns, found {}", cells.len()), Some(columns_hint(third)));
            continue;
        }
        let mut nums = [0.0; 3];
        let mut ok = true;
        for (k, cell) in cells.iter().enumerate() {
            match cell.parse::<f64>() {
                Ok(x) if x.is_finite() => nums[k] = x,
                _ => {
                    d.error(Some(Pos { line: line_no, col: col_of(raw, k) }), "", format!("`{}` is not a finite number", excerpt(cell)), Some(columns_hint(third)));
                    ok = false;
                }
            }
        }
        if !ok {
            continue;
        }
        if nums[1] < 0.0 {
            d.error(Some(Pos { line: line_no, col: col_of(raw, 1) }), "", format!("speed {} km/h is negative", compact(nums[1])), Some("speeds are magnitudes in km/h, >= 0".into()));
        } else if nums[1] > MAX_SPEED_KMH {
            d.error(
                Some(Pos { line: line_no, col: col_of(raw, 1) }),
                "",
                format!("speed {} km/h is above {MAX_SPEED_KMH} km/h", compact(nums[1])),
                Some("the second column is the speed in km/h; no road vehicle trace goes past 500 km/h".into()),
            );
        }
        if let Some(&prev) = time_s.last() {
            if nums[0] <= prev {
                let what = if nums[0] == prev { "repeats" } else { "goes back from" };
                d.error(pos, "", format!("time {} s {what} {} s on the previous row", compact(nums[0]), compact(prev)), Some("time_s must increase strictly, row by row".into()));
            }
        } else if nums[0] != 0.0 {
            d.error(pos, "", format!("the first time is {} s; a cycle starts at 0 s", compact(nums[0])), Some("shift the times so the first row is at 0".into()));
        }
        time_s.push(nums[0]);
        speed_ms.push(nums[1] / 3.6);
        extra.push(nums[2]);
        data_lines.push(line_no);
    }
    if time_s.len() < 2 && !d.has_errors() {
        let msg = if time_s.is_empty() { "the file holds no data rows".to_string() } else { "a drive cycle needs at least two rows".to_string() };
        d.error(None, "", msg, Some("expected rows of `time_s,speed_kmh`, e.g. `0,0` then `10,30`".into()));
    }
    if d.has_errors() {
        return Err(ConfigError { diagnostics: d.items });
    }
    let grade = match third {
        Third::None => GradeProfile::None,
        Third::Grade => {
            for (g, line) in extra.iter().zip(&data_lines) {
                if g.abs() > 50.0 {
                    d.error(Some(Pos { line: *line, col: 1 }), "", format!("grade {} % is outside -50..=50", compact(*g)), None);
                }
            }
            GradeProfile::Points(extra.iter().map(|g| (g / 100.0).atan()).collect())
        }
        Third::Elevation => GradeProfile::Segments(segment_grades(&time_s, &speed_ms, &extra)),
    };
    if d.has_errors() {
        return Err(ConfigError { diagnostics: d.items });
    }
    Ok(DriveCycle { name: name.to_owned(), time_s, speed_ms, grade })
}

fn read_header(cells: &[&str], d: &mut Diags, pos: Option<Pos>) -> Option<Third> {
    let names: Vec<String> = cells.iter().map(|c| c.to_ascii_lowercase()).collect();
    if names.len() < 2 || names[0] != "time_s" || names[1] != "speed_kmh" {
        d.error(pos, "", format!("unexpected header `{}`", excerpt(&cells.join(","))), Some("the columns are `time_s,speed_kmh` optionally followed by `grade_pct` or `elevation_m`".into()));
        return None;
    }
    match names.get(2).map(String::as_str) {
        None => Some(Third::None),
        Some("grade_pct") if names.len() == 3 => Some(Third::Grade),
        Some("elevation_m") if names.len() == 3 => Some(Third::Elevation),
        Some(other) => {
            let extra = if names.len() > 3 { names[2..].join(",") } else { other.to_string() };
            d.error(pos, "", format!("unknown column `{}`", excerpt(&extra)), Some("a third column may be `grade_pct` or `elevation_m`, nothing else".into()));
            None
        }
    }
}

fn columns_hint(third: Third) -> String {
    match third {
        Third::None => "rows are `time_s,speed_kmh`".into(),
        Third::Grade => "rows are `time_s,speed_kmh,grade_pct`".into(),
        Third::Elevation => "rows are `time_s,speed_kmh,elevation_m`".into(),
    }
}

fn col_of(raw: &str, cell: usize) -> u32 {
    let mut col = 1;
    for (i, part) in raw.split(',').enumerate() {
        if i == cell {
            return col + (part.len() - part.trim_start().len()) as u32;
        }
        col += part.chars().count() as u32 + 1;
    }
    col
}

/// Grade of each segment from the rise over the road distance travelled in
/// it (`sin θ = rise / distance`, so grade work is exactly m g Δh); a
/// segment covered at standstill keeps the previous grade.
fn segment_grades(time_s: &[f64], speed_ms: &[f64], elevation_m: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(time_s.len());
    let mut last = 0.0;
    for i in 0..time_s.len() - 1 {
        let run = 0.5 * (speed_ms[i] + speed_ms[i + 1]) * (time_s[i + 1] - time_s[i]);
        let rise = elevation_m[i + 1] - elevation_m[i];
        if run > 1e-9 {
            last = (rise / run).clamp(-1.0, 1.0).asin();
        }
        out.push(last);
    }
    out.push(last);
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn vehron_style_headerless_with_comment() {
        let c = parse_cycle("# time_s,speed_kmh\n0,0\n10,36\n20,0\n", "c.csv", "c").unwrap();
        assert_eq!(c.time_s, vec![0.0, 10.0, 20.0]);
        assert_eq!(c.speed_ms[1], 10.0);
        assert_eq!(c.distance_m(), 100.0);
        assert_eq!(c.grade, GradeProfile::None);
    }

    #[test]
    fn bom_crlf_and_header_accepted() {
        let c = parse_cycle("\u{feff}time_s,speed_kmh\r\n0,0\r\n1,3.6\r\n", "c.csv", "c").unwrap();
        assert_eq!(c.speed_ms, vec![0.0, 1.0]);
    }

    #[test]
    fn elevation_gives_segment_grades() {
        let c = parse_cycle("time_s,speed_kmh,elevation_m\n0,36\n", "c.csv", "c");
        assert!(c.is_err());
        let c = parse_cycle("time_s,speed_kmh,elevation_m\n0,36,0\n10,36,10\n20,36,10\n", "c.csv", "c").unwrap();
        let GradeProfile::Segments(g) = c.grade else { panic!() };
        assert!((g[0] - (0.1f64).asin()).abs() < 1e-15);
        assert_eq!(g[1], 0.0);
    }

    #[test]
    fn every_bad_row_is_reported_with_its_line() {
        let e = parse_cycle("0,0\n1,abc\n2,5\n2,6\n3,-2\n", "bad.csv", "bad").unwrap_err();
        let text = e.to_string();
        assert!(text.contains("bad.csv:2:3: `abc` is not a finite number"), "{text}");
        assert!(text.contains("bad.csv:4:1: time 2 s repeats"), "{text}");
        assert!(text.contains("bad.csv:5:3: speed -2 km/h is negative"), "{text}");
    }

    #[test]
    fn speeds_past_500_kmh_are_refused_with_a_short_number() {
        assert!(parse_cycle("0,0\n1,500\n", "x.csv", "x").is_ok());
        let text = parse_cycle("0,0\n1,1e200\n2,500.5\n", "x.csv", "x").unwrap_err().to_string();
        assert!(text.contains("x.csv:2:3: speed 1e200 km/h is above 500 km/h"), "{text}");
        assert!(text.contains("x.csv:3:3: speed 500.5 km/h is above 500 km/h"), "{text}");
    }

    #[test]
    fn unknown_column_and_empty_file() {
        assert!(parse_cycle("time_s,speed_kmh,rpm\n0,0,0\n", "x.csv", "x").unwrap_err().to_string().contains("unknown column `rpm`"));
        assert!(parse_cycle("", "x.csv", "x").unwrap_err().to_string().contains("no data rows"));
        assert!(parse_cycle("0,0\n1,nan\n", "x.csv", "x").unwrap_err().to_string().contains("`nan` is not a finite number"));
    }
}
