package vehron

import (
	"math"
	"strings"
	"testing"
)

var specs = []ParamSpec{
	Scalar("r_ohm", "ohm", 0.1, "resistance"),
	TableParam("ocv_v", "V", []AxisSpec{{"soc", "1"}}, false, "OCV; default: flat"),
	TableParam("r0_ohm", "ohm", []AxisSpec{{"temperature", "K"}, {"soc", "1"}}, true, "R0 map"),
}

func table2() *Table {
	// v = 1 + 2*soc + 10*(t - 250)/50 on the grid: bilinear is exact on it.
	return &Table{Axes: []TableAxis{{"temperature", "K", []float64{250, 300}}, {"soc", "1", []float64{0, 0.5, 1}}},
		Values: []float64{1, 2, 3, 11, 12, 13}}
}

func TestResolveFillsDefaultsAndRefusesWhatDoesNotFit(t *testing.T) {
	r, err := Resolve(specs, Params{{Name: "r0_ohm", Table: table2()}})
	if err != nil {
		t.Fatal(err)
	}
	if r.Scalar("r_ohm") != 0.1 || r.Table("ocv_v") != nil || r.Table("r0_ohm") == nil {
		t.Fatal("defaults")
	}
	if _, given := r.Given("r_ohm"); given || !math.IsNaN(r.Scalar("undeclared")) || !math.IsNaN(r.Scalar("r0_ohm")) {
		t.Fatal("Given, or Scalar of a name that is not a declared number")
	}
	if _, err := Resolve(nil, Params{{Name: "x", Scalar: 1}}); err == nil || !strings.HasSuffix(err.Error(), "this model takes no parameters") {
		t.Fatal(err)
	}
	r, _ = Resolve(specs, Params{{Name: "r_ohm", Scalar: 0.2}, {Name: "r0_ohm", Table: table2()}})
	if r.Scalar("r_ohm") != 0.2 {
		t.Fatal("given scalar")
	}
	for _, c := range []struct {
		given Params
		want  string
	}{
		{Params{{Name: "nope", Scalar: 1}}, "unknown parameter 'nope'; accepted: r_ohm, ocv_v, r0_ohm"},
		{Params{{Name: "r_ohm", Table: table2()}, {Name: "r0_ohm", Table: table2()}}, "'r_ohm' is a number, not a table"},
		{Params{{Name: "r0_ohm", Scalar: 1}}, "'r0_ohm' is a table, not a number"},
		{nil, "parameter 'r0_ohm' (a table over temperature [K] × soc [1]) is required"},
		{Params{{Name: "r_ohm", Scalar: 1}, {Name: "r_ohm", Scalar: 2}}, "'r_ohm' is given more than once"},
		{Params{{Name: "r_ohm", Scalar: math.Inf(1)}}, "'r_ohm' must be finite, got +Inf"},
		{Params{{Name: "ocv_v", Table: table2()}}, "table 'ocv_v' must be over soc [1], got temperature [K] × soc [1]"},
		{Params{{Name: "r0_ohm", Table: &Table{Axes: table2().Axes, Values: []float64{1, 2}}}}, "expected 6 values, got 2"},
		{Params{{Name: "r0_ohm", Table: &Table{Axes: []TableAxis{{"temperature", "K", []float64{300, 250}}, {"soc", "1", []float64{0, 0.5, 1}}},
			Values: make([]float64, 6)}}}, "axis 'temperature' needs at least 2 finite, strictly increasing points"},
	} {
		if _, err := Resolve(specs, c.given); err == nil || !strings.Contains(err.Error(), c.want) {
			t.Errorf("%v: got %v, want %q", c.given, err, c.want)
		}
	}
}

func TestTablesInterpolateAndClamp(t *testing.T) {
	tb := table2()
	exact := func(temp, soc float64) float64 { return 1 + 2*soc + 10*(temp-250)/50 }
	for _, p := range [][2]float64{{250, 0}, {275, 0.25}, {290, 0.9}, {300, 1}} {
		if got := tb.At(p[0], p[1]); math.Abs(got-exact(p[0], p[1])) > 1e-12 {
			t.Errorf("%v: %v, want %v", p, got, exact(p[0], p[1]))
		}
	}
	if tb.At(100, -1) != 1 || tb.At(400, 2) != 13 || tb.At(math.NaN(), math.NaN()) != 1 {
		t.Error("outside the grid must clamp, NaN read as the first point")
	}
	one := &Table{Axes: []TableAxis{{"soc", "1", []float64{0, 0.5, 1}}}, Values: []float64{300, 350, 400}}
	if one.At(0.75) != 375 || one.At(-3) != 300 || one.At(9) != 400 {
		t.Error("one axis")
	}
}

func TestBracketFindsTheCell(t *testing.T) {
	pts := []float64{0, 1, 2, 4}
	for _, c := range []struct {
		x    float64
		i    int
		frac float64
	}{{-1, 0, 0}, {0, 0, 0}, {0.5, 0, 0.5}, {1, 1, 0}, {3, 2, 0.5}, {4, 2, 1}, {7, 2, 1}} {
		if i, f := Bracket(pts, c.x); i != c.i || f != c.frac {
			t.Errorf("%v: (%d, %v), want (%d, %v)", c.x, i, f, c.i, c.frac)
		}
	}
}
