package vehron

import (
	"errors"
	"sort"
	"strconv"
)

// Resolved holds every declared parameter's value after init: the given
// value or the scalar's default.
type Resolved struct {
	specs   []ParamSpec
	scalars map[string]float64
	tables  map[string]*Table
}

// Resolve checks the given parameters against the declared ones and fills
// in the defaults. It refuses an unknown name, a table given for a number
// (or a number for a table), and a required table left out, with the
// message init should return.
func Resolve(specs []ParamSpec, given Params) (Resolved, error) {
	r := Resolved{specs: specs, scalars: map[string]float64{}, tables: map[string]*Table{}}
	for _, s := range specs {
		if s.Table == nil {
			r.scalars[s.Name] = s.Default
		}
	}
	for _, p := range given {
		spec, ok := findSpec(specs, p.Name)
		switch {
		case !ok:
			return Resolved{}, errors.New("unknown parameter '" + p.Name + "'")
		case spec.Table == nil && p.Table != nil:
			return Resolved{}, errors.New("parameter '" + p.Name + "' must be a number, not a table")
		case spec.Table != nil && p.Table == nil:
			return Resolved{}, errors.New("parameter '" + p.Name + "' must be a table, not a number")
		case spec.Table != nil:
			r.tables[p.Name] = p.Table
		default:
			r.scalars[p.Name] = p.Scalar
		}
	}
	for _, s := range specs {
		if s.Table != nil && s.Table.Required && r.tables[s.Name] == nil {
			return Resolved{}, errors.New("table parameter '" + s.Name + "' is required")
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

// The SDK avoids fmt: it would add about 600 kB to every component.

// Scalar is the value of a declared number parameter. Asking for a name
// the model did not declare as a number is a programming error and
// panics (the world glue turns it into an init error).
func (r Resolved) Scalar(name string) float64 {
	v, ok := r.scalars[name]
	if !ok {
		panic("vehron: '" + name + "' is not a declared scalar parameter")
	}
	return v
}

// Table is the value of a declared table parameter, or nil when an
// optional table was not given.
func (r Resolved) Table(name string) *Table {
	s, ok := findSpec(r.specs, name)
	if !ok || s.Table == nil {
		panic("vehron: '" + name + "' is not a declared table parameter")
	}
	return r.tables[name]
}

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
