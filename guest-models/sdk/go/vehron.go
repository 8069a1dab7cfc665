// Package vehron is the Go SDK for VEHRON model components
// (vehron:models@0.2.0): the records every world shares (how a model
// describes itself, its parameters and channels) and typed parameter
// lookup. A model imports exactly one world package (battery, hvac or
// motor) and registers itself there with Export; that package holds the
// canonical-ABI glue, so no model code ever touches linear memory.
package vehron

// ModelInfo is what describe returns (types.model-info).
type ModelInfo struct {
	Name        string
	Version     string
	Description string
	Provenance  Provenance
	Params      []ParamSpec
	Channels    []ChannelSpec
}

// Provenance says who made the model and under which terms it is shared.
type Provenance struct {
	Author string
	// License is an SPDX expression, e.g. "Apache-2.0 OR MIT".
	License string
	// URL is optional: "" is sent as none.
	URL string
}

// ChannelSpec is one extra output channel (written as <slot>.<name>_<unit>).
type ChannelSpec struct {
	Name string
	// Unit, "1" for dimensionless.
	Unit string
}

// AxisSpec is one axis of a table parameter as the model declares it.
type AxisSpec struct {
	Name string
	Unit string
}

// TableSpec is the kind of a table parameter: its axes, in order, and
// whether the vehicle YAML must give it.
type TableSpec struct {
	Axes     []AxisSpec
	Required bool
}

// ParamSpec declares one parameter. Build it with Scalar or TableParam.
type ParamSpec struct {
	Name        string
	Unit        string
	Description string
	// Default of a scalar parameter (ignored when Table is set).
	Default float64
	// Table, when set, makes this a table parameter.
	Table *TableSpec
}

// Scalar declares a number parameter with its default.
func Scalar(name, unit string, def float64, description string) ParamSpec {
	return ParamSpec{Name: name, Unit: unit, Default: def, Description: description}
}

// TableParam declares a table parameter over one or two axes. An optional
// table the YAML leaves out is not passed to init: say in the description
// what the model uses instead.
func TableParam(name, unit string, axes []AxisSpec, required bool, description string) ParamSpec {
	return ParamSpec{Name: name, Unit: unit, Description: description,
		Table: &TableSpec{Axes: axes, Required: required}}
}

// TableAxis is one axis of a table value: name, unit and at least two
// finite, strictly increasing points.
type TableAxis struct {
	Name   string
	Unit   string
	Points []float64
}

// Table holds values over one or two axes, row-major (the first axis
// varies slowest).
type Table struct {
	Axes   []TableAxis
	Values []float64
}

// Param is one parameter value from the vehicle YAML, as init receives
// it: a number, or a table when Table is non-nil. The host has already
// checked it against the model's ParamSpec.
type Param struct {
	Name   string
	Scalar float64
	Table  *Table
}

// Params is the list init receives.
type Params []Param

// OptionF64 is an optional number (WIT option<f64>).
type OptionF64 struct {
	Value float64
	Valid bool
}

// Some returns a present OptionF64.
func Some(v float64) OptionF64 { return OptionF64{Value: v, Valid: true} }
