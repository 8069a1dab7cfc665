//! Model parameters as the vehicle YAML gives them: numbers, or tables
//! over one or two named axes that carry their units (an OCV(SoC) curve,
//! an R0(T, SoC) grid). The config layer builds them; the wasm host checks
//! them against what a model declares before its `init`.

/// One axis of a table: its name, unit and strictly increasing points.
#[derive(Debug, Clone, PartialEq)]
pub struct TableAxis {
    pub name: String,
    /// Unit of the points, e.g. "K", "1" for dimensionless.
    pub unit: String,
    pub points: Vec<f64>,
}

/// Values over one or two axes, row-major: the first axis varies slowest,
/// so a 2-D value at `(i, j)` is `values[i * axes[1].points.len() + j]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    pub axes: Vec<TableAxis>,
    pub values: Vec<f64>,
}

/// The most axes a table may have.
pub const MAX_TABLE_AXES: usize = 2;

impl Table {
    /// Why the table's shape or numbers are unusable, or `None`: one or two
    /// axes, each with at least two finite, strictly increasing points, and
    /// exactly one finite value per grid point.
    pub fn shape_problem(&self) -> Option<String> {
        if self.axes.is_empty() || self.axes.len() > MAX_TABLE_AXES {
            return Some(format!("a table has 1 or 2 axes, this one has {}", self.axes.len()));
        }
        for a in &self.axes {
            if a.points.len() < 2 {
                return Some(format!("axis `{}` has {} point(s); an axis needs at least 2", a.name, a.points.len()));
            }
            if let Some(i) = a.points.iter().position(|p| !p.is_finite()) {
                return Some(format!("axis `{}` point {} is {}, expected a finite number", a.name, i + 1, a.points[i]));
            }
            if let Some(i) = a.points.windows(2).position(|w| w[1] <= w[0]) {
                return Some(format!("axis `{}` is not strictly increasing at point {} ({} then {})", a.name, i + 2, a.points[i], a.points[i + 1]));
            }
        }
        let expected: usize = self.axes.iter().map(|a| a.points.len()).product();
        if self.values.len() != expected {
            let dims: Vec<String> = self.axes.iter().map(|a| a.points.len().to_string()).collect();
            return Some(format!("the table has {} values; its axes ({}) need {expected}", self.values.len(), dims.join(" × ")));
        }
        if let Some(i) = self.values.iter().position(|v| !v.is_finite()) {
            return Some(format!("value {} is {}, expected a finite number", i + 1, self.values[i]));
        }
        None
    }
}

impl Table {
    /// The value at `at` (one coordinate per axis, in axis order): linear
    /// between grid points, bilinear on a 2-D grid, and held at the edge
    /// values outside the grid (clamped, never extrapolated). The table
    /// must have passed [`Table::shape_problem`].
    pub fn at(&self, at: &[f64]) -> f64 {
        let (i, fi) = bracket(&self.axes[0].points, at[0]);
        let Some(cols) = self.axes.get(1) else {
            return self.values[i] + (self.values[i + 1] - self.values[i]) * fi;
        };
        grid_at(&self.values, cols.points.len(), (i, fi), bracket(&cols.points, at[1]))
    }
}

/// Bilinear interpolation on a row-major grid of `n_cols` columns, between
/// the cells [`bracket`] found on each axis (the one formula the tables and
/// the motor's efficiency map share).
#[inline]
pub fn grid_at(values: &[f64], n_cols: usize, (i, fi): (usize, f64), (j, fj): (usize, f64)) -> f64 {
    let v = |a: usize, b: usize| values[a * n_cols + b];
    let lo = v(i, j) + (v(i, j + 1) - v(i, j)) * fj;
    let hi = v(i + 1, j) + (v(i + 1, j + 1) - v(i + 1, j)) * fj;
    lo + (hi - lo) * fi
}

/// The grid cell holding `x` (its lower index) and the fraction across it,
/// clamped to the axis; NaN reads as the first point. The axis has at
/// least two strictly increasing points.
#[inline]
pub fn bracket(points: &[f64], x: f64) -> (usize, f64) {
    let n = points.len();
    if x.is_nan() || x <= points[0] {
        return (0, 0.0);
    }
    if x >= points[n - 1] {
        return (n - 2, 1.0);
    }
    let i = (points.partition_point(|p| *p <= x) - 1).min(n - 2);
    (i, (x - points[i]) / (points[i + 1] - points[i]))
}

/// A parameter value: a number or a table.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamValue {
    Scalar(f64),
    Table(Table),
}

impl ParamValue {
    pub fn as_scalar(&self) -> Option<f64> {
        match self {
            ParamValue::Scalar(x) => Some(*x),
            ParamValue::Table(_) => None,
        }
    }
}

/// What shape of value a model expects for a parameter.
#[derive(Debug, Clone, PartialEq)]
pub enum ParamShape {
    Scalar,
    /// A table over these axes (name and unit each), in this order.
    Table(Vec<AxisSpec>),
}

/// An axis a model declares for a table parameter.
#[derive(Debug, Clone, PartialEq)]
pub struct AxisSpec {
    pub name: String,
    pub unit: String,
}

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(name: &str, points: &[f64]) -> TableAxis {
        TableAxis { name: name.into(), unit: "1".into(), points: points.to_vec() }
    }

    #[test]
    fn lookup_is_exact_on_planes_and_clamped_outside() {
        let t = Table { axes: vec![axis("t", &[250.0, 300.0]), axis("soc", &[0.0, 0.5, 1.0])], values: vec![1.0, 2.0, 3.0, 11.0, 12.0, 13.0] };
        // v = 1 + 2 soc + 10 (t − 250) / 50 on the grid: bilinear is exact on it.
        for (tk, soc) in [(250.0, 0.0), (275.0, 0.25), (290.0, 0.8), (300.0, 1.0)] {
            assert!((t.at(&[tk, soc]) - (1.0 + 2.0 * soc + 10.0 * (tk - 250.0) / 50.0)).abs() < 1e-12, "{tk} {soc}");
        }
        assert_eq!(t.at(&[200.0, -1.0]), 1.0);
        assert_eq!(t.at(&[400.0, 2.0]), 13.0);
        let line = Table { axes: vec![axis("soc", &[0.0, 1.0])], values: vec![3.0, 4.0] };
        assert_eq!((line.at(&[0.25]), line.at(&[-3.0]), line.at(&[7.0])), (3.25, 3.0, 4.0));
    }

    #[test]
    fn a_good_grid_passes_and_each_fault_is_named() {
        let good = Table { axes: vec![axis("t", &[250.0, 300.0]), axis("soc", &[0.0, 0.5, 1.0])], values: vec![1.0; 6] };
        assert_eq!(good.shape_problem(), None);
        let mut t = good.clone();
        t.values.pop();
        assert!(t.shape_problem().unwrap().contains("5 values; its axes (2 × 3) need 6"));
        let mut t = good.clone();
        t.axes[1].points = vec![0.0, 0.5, 0.5];
        assert!(t.shape_problem().unwrap().contains("not strictly increasing at point 3"));
        let mut t = good.clone();
        t.values[4] = f64::NAN;
        assert!(t.shape_problem().unwrap().contains("value 5 is NaN"));
        let mut t = good;
        t.axes.push(axis("x", &[0.0, 1.0]));
        assert!(t.shape_problem().unwrap().contains("1 or 2 axes"));
    }
}
