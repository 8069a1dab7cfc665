package main

import (
	"errors"

	"vehron.local/vehron"
	"vehron.local/vehron/hvac"
)

// The component: model.go's Model behind the SDK's hvac world
// (vehron:models/hvac-model@0.2.0), which does the canonical-ABI glue.
func init() { hvac.Export(&component{}) }

// main is never run: the module is built as a WASI reactor
// (-buildmode=c-shared) and the host calls the exported functions after
// _initialize.
func main() {}

type component struct{ m Model }

func (c *component) Describe() vehron.ModelInfo {
	info := vehron.ModelInfo{
		Name:        Name,
		Version:     Version,
		Description: Description,
		Provenance:  vehron.Provenance{Author: "VEHRON-rs example models", License: "Apache-2.0 OR MIT"},
	}
	for _, p := range Params {
		info.Params = append(info.Params, vehron.Scalar(p.Name, p.Unit, p.Default, p.Description))
	}
	for _, ch := range Channels {
		info.Channels = append(info.Channels, vehron.ChannelSpec{Name: ch.Name, Unit: ch.Unit})
	}
	return info
}

func (c *component) Init(s hvac.Setup, given vehron.Params) error {
	params := make([]Param, len(given))
	for i, p := range given {
		if p.Table != nil {
			c.m = Model{} // a refused init leaves no model to step
			return errors.New("parameter '" + p.Name + "' must be a number, not a table")
		}
		params[i] = Param{Name: p.Name, Value: p.Scalar}
	}
	return asError(c.m.Init(Setup{s.CabinTempInitK, s.SetpointK, s.AmbientTempK, s.DtS}, params))
}

func (c *component) Step(in hvac.Input) (hvac.Output, error) {
	out, msg := c.m.Step(Input{in.DtS, in.AmbientTempK, in.CabinTempK, in.VehicleSpeedMPerS,
		in.SolarIrradianceWPerM2, in.Occupants, in.SetpointK})
	if msg != "" {
		return hvac.Output{}, errors.New(msg)
	}
	return hvac.Output{ElectricalPowerW: out.ElectricalPowerW, ThermalPowerW: out.ThermalPowerW,
		CabinTempK: out.CabinTempK, Channels: c.m.ChannelValues()}, nil
}

func asError(msg string) error {
	if msg == "" {
		return nil
	}
	return errors.New(msg)
}
