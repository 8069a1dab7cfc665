//! `model test --against`: per output field, the largest difference
//! between the component and a native twin over the trace. The relative
//! difference is taken against the largest |native value| of that field
//! over the trace, so a field passing through zero does not blow it up.
//! A comparison is information: it fails the command only when
//! `--tolerance` is given and some field's relative difference exceeds it.

use super::test::Ran;
use crate::error::CliError;

/// The largest difference of one field.
#[derive(Debug, Clone, PartialEq)]
pub(super) struct FieldDiff {
    pub max_abs: f64,
    pub rel: f64,
    /// 1-based step of the largest absolute difference.
    pub at_step: usize,
    /// Steps where one model gives the field (an option) and the other not.
    pub one_sided: usize,
}

pub(super) fn diff(ours: &Ran, theirs: &Ran, field: usize) -> FieldDiff {
    let mut d = FieldDiff { max_abs: 0.0, rel: 0.0, at_step: 1, one_sided: 0 };
    let mut scale: f64 = 0.0;
    for (k, (a, b)) in ours.fields.iter().zip(&theirs.fields).enumerate() {
        match (a[field], b[field]) {
            (Some(x), Some(y)) => {
                scale = scale.max(y.abs());
                let e = (x - y).abs();
                if e > d.max_abs {
                    (d.max_abs, d.at_step) = (e, k + 1);
                }
            }
            (None, None) => {}
            _ => d.one_sided += 1,
        }
    }
    d.rel = if d.max_abs == 0.0 { 0.0 } else { d.max_abs / scale.max(f64::MIN_POSITIVE) };
    d
}

pub(super) fn report(native: &str, fields: &[&str], ours: &Ran, theirs: &Ran, tolerance: Option<f64>) -> Result<(), CliError> {
    println!("against native `{native}` (same setup and trace; relative to the field's largest |native value|):");
    println!("  {:<26} {:>12} {:>12} {:>8}", "field", "max |diff|", "relative", "at step");
    let mut over = Vec::new();
    for (i, name) in fields.iter().enumerate() {
        let d = diff(ours, theirs, i);
        let note = if d.one_sided > 0 { format!("  (given by one model only at {} steps)", d.one_sided) } else { String::new() };
        println!("  {name:<26} {:>12.3e} {:>12.3e} {:>8}{note}", d.max_abs, d.rel, d.at_step);
        if tolerance.is_some_and(|t| d.rel > t) {
            over.push(format!("{name} {:.3e} at step {}", d.rel, d.at_step));
        }
    }
    match tolerance {
        Some(t) if !over.is_empty() => Err(CliError::run(format!("the component differs from native `{native}` by more than --tolerance {t:e}: {}", over.join(", ")))),
        Some(t) => {
            println!("every field within --tolerance {t:e}");
            Ok(())
        }
        None => {
            println!("(a comparison is information: it does not fail the command unless --tolerance is given)");
            Ok(())
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::time::Duration;

    fn ran(rows: &[[Option<f64>; 2]]) -> Ran {
        Ran { fields: rows.iter().map(|r| r.to_vec()).collect(), channels: vec![Vec::new(); rows.len()], step_time: Duration::ZERO }
    }

    #[test]
    fn largest_difference_its_step_and_scale() {
        let a = ran(&[[Some(1.0), None], [Some(10.5), Some(1.0)], [Some(-3.0), None]]);
        let b = ran(&[[Some(1.0), None], [Some(10.0), None], [Some(-2.0), None]]);
        assert_eq!(diff(&a, &b, 0), FieldDiff { max_abs: 1.0, rel: 0.1, at_step: 3, one_sided: 0 });
        assert_eq!(diff(&a, &b, 1), FieldDiff { max_abs: 0.0, rel: 0.0, at_step: 1, one_sided: 1 });
        assert!(report("rint", &["x", "y"], &a, &b, Some(0.05)).is_err());
        assert!(report("rint", &["x", "y"], &a, &b, Some(0.2)).is_ok());
    }
}
