package vehron

import (
	"errors"
	"math"
	"slices"
	"sort"
	"strconv"
	"strings"
)

// Resolved holds the parameters init was given, checked against the
// declared ones; Scalar falls back to the declared defaults.
type Resolved struct {
	specs   []ParamSpec
	scalars map[string]float64
	tables  map[string]*Table
}

// Resolve checks the given parameters against the declared ones: every
// name declared and given once, scalars finite, tables over the declared
// axes (names and units, in order) with a valid shape, required tables
// present. The host checks the same before init; repeating it here gives
// a test that calls Init directly the same rules and messages (those of
// the Rust SDK).
func Resolve(specs []ParamSpec, given Params) (Resolved, error) {
	r := Resolved{specs: specs, scalars: map[string]float64{}, tables: map[string]*Table{}}
	for _, p := range given {
		spec, ok := findSpec(specs, p.Name)
		if !ok {
			return Resolved{}, errors.New(unknown(specs, p.Name))
		}
		if _, dup := r.scalars[p.Name]; dup || r.tables[p.Name] != nil {
			return Resolved{}, errors.New("parameter '" + p.Name + "' is given more than once")
		}
		switch {
		case spec.Table == nil && p.Table != nil:
			return Resolved{}, errors.New("parameter '" + p.Name + "' is a number, not a table")
		case spec.Table != nil && p.Table == nil:
			return Resolved{}, errors.New("parameter '" + p.Name + "' is a table, not a number")
		case spec.Table == nil:
			if !finite(p.Scalar) {
				return Resolved{}, errors.New("parameter '" + p.Name + "' must be finite, got " + fmtF(p.Scalar))
			}
			r.scalars[p.Name] = p.Scalar
		default:
			if err := checkTable(p.Name, spec.Table.Axes, p.Table); err != nil {
				return Resolved{}, err
			}
			r.tables[p.Name] = p.Table
		}
	}
	for _, s := range specs {
		if s.Table != nil && s.Table.Required && r.tables[s.Name] == nil {
			return Resolved{}, errors.New("parameter '" + s.Name + "' (a table over " + showAxes(s.Table.Axes) + ") is required")
		}
	}
	return r, nil
}

func findSpec(specs []ParamSpec, name string) (ParamSpec, bool) {
	for _, s := range specs {
		if s.Name == name {
			return s, true
		}
	}
	return ParamSpec{}, false
}

func unknown(specs []ParamSpec, name string) string {
	if len(specs) == 0 {
		return "unknown parameter '" + name + "'; this model takes no parameters"
	}
	names := make([]string, len(specs))
	for i, s := range specs {
		names[i] = s.Name
	}
	return "unknown parameter '" + name + "'; accepted: " + strings.Join(names, ", ")
}

func showAxes(axes []AxisSpec) string {
	parts := make([]string, len(axes))
	for i, a := range axes {
		parts[i] = a.Name + " [" + a.Unit + "]"
	}
	return strings.Join(parts, " × ")
}

// checkTable refuses a table over other axes than declared, or of a bad
// shape (the lookups in At rely on a good one).
func checkTable(name string, want []AxisSpec, t *Table) error {
	got := make([]AxisSpec, len(t.Axes))
	for i, a := range t.Axes {
		got[i] = AxisSpec{a.Name, a.Unit}
	}
	if !slices.Equal(got, want) {
		return errors.New("table '" + name + "' must be over " + showAxes(want) + ", got " + showAxes(got))
	}
	if len(t.Axes) < 1 || len(t.Axes) > 2 {
		return errors.New("table '" + name + "' must have 1 or 2 axes, got " + strconv.Itoa(len(t.Axes)))
	}
	expected := 1
	for _, a := range t.Axes {
		ok := len(a.Points) >= 2
		for k, x := range a.Points {
			ok = ok && finite(x) && (k == 0 || x > a.Points[k-1])
		}
		if !ok {
			return errors.New("table '" + name + "' axis '" + a.Name + "' needs at least 2 finite, strictly increasing points")
		}
		expected *= len(a.Points)
	}
	if len(t.Values) != expected {
		return errors.New("table '" + name + "': expected " + strconv.Itoa(expected) + " values, got " + strconv.Itoa(len(t.Values)))
	}
	for _, v := range t.Values {
		if !finite(v) {
			return errors.New("table '" + name + "': every value must be finite, got " + fmtF(v))
		}
	}
	return nil
}

func finite(x float64) bool { return !math.IsNaN(x) && !math.IsInf(x, 0) }

// The SDK avoids fmt: it would add about 600 kB to every component.
func fmtF(x float64) string { return strconv.FormatFloat(x, 'g', -1, 64) }

// Scalar is the number parameter name: the given value, else its declared
// default; NaN for a name not declared as a number (a mistake in the
// model, which the host then reports as a non-finite output).
func (r Resolved) Scalar(name string) float64 {
	if v, ok := r.scalars[name]; ok {
		return v
	}
	if s, ok := findSpec(r.specs, name); ok && s.Table == nil {
		return s.Default
	}
	return math.NaN()
}

// Given is the number parameter name if the vehicle gave it (for
// defaults derived from the setup).
func (r Resolved) Given(name string) (float64, bool) {
	v, ok := r.scalars[name]
	return v, ok
}

// Table is the table parameter name if the vehicle gave it, else nil.
func (r Resolved) Table(name string) *Table { return r.tables[name] }

// At interpolates the table at one coordinate per axis: linear over one
// axis, bilinear over two, clamped to the grid (never extrapolated); a NaN
// coordinate reads as the axis's first point.
func (t *Table) At(x ...float64) float64 {
	if len(x) != len(t.Axes) {
		panic("vehron: a table over " + strconv.Itoa(len(t.Axes)) + " axes read at " +
			strconv.Itoa(len(x)) + " coordinates")
	}
	i, fi := Bracket(t.Axes[0].Points, x[0])
	if len(t.Axes) == 1 {
		return t.Values[i] + (t.Values[i+1]-t.Values[i])*fi
	}
	cols := len(t.Axes[1].Points)
	j, fj := Bracket(t.Axes[1].Points, x[1])
	v := func(a, b int) float64 { return t.Values[a*cols+b] }
	lo := v(i, j) + (v(i, j+1)-v(i, j))*fj
	hi := v(i+1, j) + (v(i+1, j+1)-v(i+1, j))*fj
	return lo + (hi-lo)*fi
}

// Bracket finds the grid cell holding x (its lower index) and the fraction
// across it, clamped to the axis; NaN reads as the first point. The axis
// has at least two strictly increasing points.
func Bracket(points []float64, x float64) (int, float64) {
	n := len(points)
	if x != x || x <= points[0] {
		return 0, 0
	}
	if x >= points[n-1] {
		return n - 2, 1
	}
	i := sort.Search(n, func(k int) bool { return points[k] > x }) - 1
	i = min(i, n-2)
	return i, (x - points[i]) / (points[i+1] - points[i])
}
