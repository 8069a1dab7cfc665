//! Table parameters: values over one or two named axes, looked up with
//! linear / bilinear interpolation and held at the end values outside the
//! axes (no extrapolation). One lookup serves both shapes.

/// One axis of a table: its declared name and unit and its points.
#[derive(Debug, Clone, PartialEq)]
pub struct TableAxis {
    /// The axis name the model declared (e.g. `soc`).
    pub name: String,
    /// The unit of the points (e.g. `K`, `1`).
    pub unit: String,
    /// At least 2, finite, strictly increasing.
    pub points: Vec<f64>,
}

/// Values over one or two axes, row-major: the first axis varies slowest,
/// so the value at `(i, j)` is `values[i * len(axis 2) + j]`.
#[derive(Debug, Clone, PartialEq)]
pub struct Table {
    axes: Vec<TableAxis>,
    values: Vec<f64>,
}

impl Table {
    /// Checks the shape (one or two axes of at least 2 finite, strictly
    /// increasing points; one finite value per grid point). `name` is the
    /// parameter, for the message.
    pub fn new(name: &str, axes: Vec<TableAxis>, values: Vec<f64>) -> Result<Table, String> {
        if axes.is_empty() || axes.len() > 2 {
            return Err(format!("table '{name}' must have 1 or 2 axes, got {}", axes.len()));
        }
        for a in &axes {
            let increasing = a.points.windows(2).all(|w| w[1] > w[0]);
            if a.points.len() < 2 || a.points.iter().any(|p| !p.is_finite()) || !increasing {
                return Err(format!("table '{name}' axis '{}' needs at least 2 finite, strictly increasing points", a.name));
            }
        }
        let expected: usize = axes.iter().map(|a| a.points.len()).product();
        if values.len() != expected {
            return Err(format!("table '{name}': expected {expected} values, got {}", values.len()));
        }
        if let Some(v) = values.iter().find(|v| !v.is_finite()) {
            return Err(format!("table '{name}': every value must be finite, got {v}"));
        }
        Ok(Table { axes, values })
    }

    /// The axes, in the declared order.
    pub fn axes(&self) -> &[TableAxis] {
        &self.axes
    }

    /// Row-major, as described on [`Table`].
    pub fn values(&self) -> &[f64] {
        &self.values
    }

    /// The value at `x` on a one-axis table, linear between the points and
    /// held at the ends. NaN on a two-axis table (use [`Table::at2`]); the
    /// host refuses a non-finite output, so the mistake cannot pass unseen.
    pub fn at(&self, x: f64) -> f64 {
        if self.axes.len() != 1 {
            return f64::NAN;
        }
        let (i, f) = bracket(&self.axes[0].points, x);
        let v = &self.values;
        v[i] + (v[i + 1] - v[i]) * f
    }

    /// The value at `(x, y)` on a two-axis table (`x` on the first axis),
    /// bilinear and held at the edges. NaN on a one-axis table.
    pub fn at2(&self, x: f64, y: f64) -> f64 {
        if self.axes.len() != 2 {
            return f64::NAN;
        }
        let (i, fx) = bracket(&self.axes[0].points, x);
        let (j, fy) = bracket(&self.axes[1].points, y);
        let n = self.axes[1].points.len();
        let v = |a: usize, b: usize| self.values[a * n + b];
        let lo = v(i, j) + (v(i, j + 1) - v(i, j)) * fy;
        let hi = v(i + 1, j) + (v(i + 1, j + 1) - v(i + 1, j)) * fy;
        lo + (hi - lo) * fx
    }
}

/// The cell `[axis[i], axis[i+1]]` holding `x` and the fraction across it;
/// at or below the first point (and for NaN) `(0, 0)`, at or above the
/// last `(n-2, 1)`. `axis` has at least 2 points ([`Table::new`]).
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

#[cfg(test)]
mod tests {
    use super::*;

    fn axis(name: &str, points: &[f64]) -> TableAxis {
        TableAxis { name: name.into(), unit: "1".into(), points: points.to_vec() }
    }

    #[test]
    fn linear_between_points_and_held_at_the_ends() {
        let t = Table::new("t", vec![axis("x", &[0.0, 1.0, 3.0])], vec![10.0, 20.0, 0.0]).unwrap();
        assert_eq!(t.at(0.5), 15.0);
        assert_eq!(t.at(2.0), 10.0);
        assert_eq!(t.at(-5.0), 10.0);
        assert_eq!(t.at(9.0), 0.0);
        assert_eq!(t.at(1.0), 20.0);
        assert!(t.at2(0.0, 0.0).is_nan());
    }

    #[test]
    fn bilinear_matches_the_plane_it_samples() {
        // f(x, y) = 2x + 3y + xy is bilinear, so interpolation is exact.
        let xs = [0.0, 1.0, 4.0];
        let ys = [-1.0, 2.0];
        let f = |x: f64, y: f64| 2.0 * x + 3.0 * y + x * y;
        let values = xs.iter().flat_map(|x| ys.iter().map(move |y| f(*x, *y))).collect();
        let t = Table::new("t", vec![axis("x", &xs), axis("y", &ys)], values).unwrap();
        for (x, y) in [(0.5, 0.0), (2.5, 1.5), (1.0, -1.0), (3.9, 1.99)] {
            assert!((t.at2(x, y) - f(x, y)).abs() < 1e-12, "({x}, {y})");
        }
        assert_eq!(t.at2(10.0, 10.0), f(4.0, 2.0));
        assert_eq!(t.at2(-1.0, -9.0), f(0.0, -1.0));
        assert!(t.at(0.0).is_nan());
    }

    #[test]
    fn refuses_bad_shapes() {
        let e = Table::new("t", vec![axis("x", &[0.0])], vec![1.0]).unwrap_err();
        assert!(e.contains("axis 'x'"), "{e}");
        let e = Table::new("t", vec![axis("x", &[0.0, 0.0])], vec![1.0, 2.0]).unwrap_err();
        assert!(e.contains("strictly increasing"), "{e}");
        let e = Table::new("t", vec![axis("x", &[0.0, 1.0])], vec![1.0]).unwrap_err();
        assert!(e.contains("expected 2 values, got 1"), "{e}");
        let e = Table::new("t", vec![axis("x", &[0.0, 1.0])], vec![1.0, f64::NAN]).unwrap_err();
        assert!(e.contains("finite"), "{e}");
        assert!(Table::new("t", vec![], vec![]).is_err());
    }
}
