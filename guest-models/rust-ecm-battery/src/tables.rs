//! The optional table forms of the ECM's OCV and R0: linear interpolation
//! over one axis, bilinear over two, both clamped to the table's end points (no extrapolation).
//!
//! The host has already checked a table against its `table-spec` (axis
//! names and units, at least two strictly increasing finite points per
//! axis, one finite value per grid point); `Table1::new`/`Table2::new`
//! check the shape again so a bad table is an `init` error, not a panic.

/// Values over one axis: `values[i]` at `points[i]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table1 {
    points: Vec<f64>,
    values: Vec<f64>,
}

/// Values over two axes, row-major: `values[i * ys.len() + j]` at `(xs[i], ys[j])`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table2 {
    xs: Vec<f64>,
    ys: Vec<f64>,
    values: Vec<f64>,
}

/// The tables an ECM may be given; `None` keeps the scalar form.
#[derive(Debug, Clone, PartialEq, Default)]
pub struct EcmTables {
    /// OCV over SoC, V.
    pub ocv_v: Option<Table1>,
    /// R0 over pack temperature (K) × SoC, ohm.
    pub r0_ohm: Option<Table2>,
}

fn check_axis(name: &str, points: &[f64]) -> Result<(), String> {
    if points.len() < 2 {
        return Err(format!("table axis '{name}' needs at least 2 points, got {}", points.len()));
    }
    if points.iter().any(|p| !p.is_finite()) || points.windows(2).any(|w| w[1] <= w[0]) {
        return Err(format!("table axis '{name}' must be finite and strictly increasing"));
    }
    Ok(())
}

fn check_values(what: &str, values: &[f64], expected: usize) -> Result<(), String> {
    if values.len() != expected {
        return Err(format!("{what}: expected {expected} values, got {}", values.len()));
    }
    if values.iter().any(|v| !(v.is_finite() && *v > 0.0)) {
        return Err(format!("{what}: every value must be finite and > 0"));
    }
    Ok(())
}

impl Table1 {
    pub fn new(what: &str, axis: &str, points: Vec<f64>, values: Vec<f64>) -> Result<Self, String> {
        check_axis(axis, &points)?;
        check_values(what, &values, points.len())?;
        Ok(Self { points, values })
    }

    /// Linear interpolation at `x`, clamped to the end points.
    pub fn at(&self, x: f64) -> f64 {
        let (i, f) = bracket(&self.points, x);
        self.values[i] + (self.values[i + 1] - self.values[i]) * f
    }
}

impl Table2 {
    pub fn new(what: &str, axes: [&str; 2], xs: Vec<f64>, ys: Vec<f64>, values: Vec<f64>) -> Result<Self, String> {
        check_axis(axes[0], &xs)?;
        check_axis(axes[1], &ys)?;
        check_values(what, &values, xs.len() * ys.len())?;
        Ok(Self { xs, ys, values })
    }

    /// Bilinear interpolation at `(x, y)`, each clamped to its axis ends.
    pub fn at(&self, x: f64, y: f64) -> f64 {
        let (i, fx) = bracket(&self.xs, x);
        let (j, fy) = bracket(&self.ys, y);
        let n = self.ys.len();
        let v = |a: usize, b: usize| self.values[a * n + b];
        let lo = v(i, j) + (v(i, j + 1) - v(i, j)) * fy;
        let hi = v(i + 1, j) + (v(i + 1, j + 1) - v(i + 1, j)) * fy;
        lo + (hi - lo) * fx
    }
}

/// The cell `[axis[i], axis[i+1]]` holding `x` and the fraction across it;
/// below the first point `(0, 0)`, above the last `(n-2, 1)`.
fn bracket(axis: &[f64], x: f64) -> (usize, f64) {
    let n = axis.len();
    if x.is_nan() || x <= axis[0] {
        return (0, 0.0);
    }
    if x >= axis[n - 1] {
        return (n - 2, 1.0);
    }
    let i = (axis.partition_point(|a| *a <= x) - 1).min(n - 2);
    (i, (x - axis[i]) / (axis[i + 1] - axis[i]))
}
