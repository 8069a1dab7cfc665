// {{name}}: a one-node cabin (air and interior as one heat capacity behind
// one conductance to the outside) with a thermostatic heater and cooler of
// fixed capacity and COP, written against the VEHRON Go SDK for the world
// vehron:models/hvac-model@0.2.0.
//
// Edit Describe (name, parameters, channels), Init and Step; the SDK's
// hvac package does the ABI glue.
package main

import (
	"errors"
	"math"
	"strconv"

	"vehron.local/vehron"
	"vehron.local/vehron/hvac"
)

func init() { hvac.Export(&Cabin{}) }

// main is never run: the module is a WASI reactor and the host calls the
// exported functions.
func main() {}

// Cabin holds the parameters init resolved and the last step's channel.
type Cabin struct {
	heatCapW, coolCapW float64 // thermal capacities, W
	copHeat, copCool   float64
	uaWPerK            float64 // envelope conductance, W/K
	cJPerK             float64 // cabin heat capacity, J/K
	bandK              float64 // half-width of the dead band, K
	ready              bool
}

var params = []vehron.ParamSpec{
	vehron.Scalar("heater_capacity_w", "W", 5000, "Highest heat the heater adds to the cabin"),
	vehron.Scalar("cooler_capacity_w", "W", 4000, "Highest heat the cooler removes from the cabin"),
	vehron.Scalar("cop_heating", "1", 2.0, "Heat added per electrical W when heating"),
	vehron.Scalar("cop_cooling", "1", 2.5, "Heat removed per electrical W when cooling"),
	vehron.Scalar("cabin_ua_w_per_k", "W/K", 150, "Conductance between the cabin and the outside"),
	vehron.Scalar("cabin_heat_capacity_j_per_k", "J/K", 80000, "Heat capacity of the cabin air and interior"),
	vehron.Scalar("deadband_k", "K", 0.5, "The system is off while the cabin is within this of the set-point"),
}

func (c *Cabin) Describe() vehron.ModelInfo {
	return vehron.ModelInfo{
		Name:        "{{name}}",
		Version:     "0.1.0",
		Description: "One-node cabin with a thermostatic heater and cooler of fixed capacity and COP",
		Provenance:  vehron.Provenance{Author: "{{name}} authors", License: "LicenseRef-Proprietary"},
		Params:      params,
		Channels:    []vehron.ChannelSpec{{Name: "envelope_heat", Unit: "W"}},
	}
}

func finite(x float64) bool { return !math.IsNaN(x) && !math.IsInf(x, 0) }

// fmtF prints a number for an error message (strconv rather than fmt,
// which would add about 600 kB to the component).
func fmtF(x float64) string { return strconv.FormatFloat(x, 'g', -1, 64) }

func (c *Cabin) Init(s hvac.Setup, given vehron.Params) error {
	*c = Cabin{}
	r, err := vehron.Resolve(params, given)
	if err != nil {
		return err
	}
	for _, p := range params {
		v := r.Scalar(p.Name)
		if !finite(v) || v < 0 || (v == 0 && p.Name != "deadband_k") {
			return errors.New("parameter '" + p.Name + "' must be finite and > 0 (deadband_k >= 0), got " + fmtF(v))
		}
	}
	if !finite(s.DtS) || s.DtS <= 0 {
		return errors.New("setup dt-s must be finite and > 0, got " + fmtF(s.DtS))
	}
	c.heatCapW, c.coolCapW = r.Scalar("heater_capacity_w"), r.Scalar("cooler_capacity_w")
	c.copHeat, c.copCool = r.Scalar("cop_heating"), r.Scalar("cop_cooling")
	c.uaWPerK, c.cJPerK = r.Scalar("cabin_ua_w_per_k"), r.Scalar("cabin_heat_capacity_j_per_k")
	c.bandK = r.Scalar("deadband_k")
	c.ready = true
	return nil
}

func (c *Cabin) Step(in hvac.Input) (hvac.Output, error) {
	if !c.ready {
		return hvac.Output{}, errors.New("step called before a successful init")
	}
	if !finite(in.DtS) || in.DtS <= 0 || !finite(in.AmbientTempK) || !finite(in.CabinTempK) ||
		!finite(in.SetpointK) {
		return hvac.Output{}, errors.New("input: dt-s must be finite and > 0 and the temperatures finite")
	}
	envelopeW := c.uaWPerK * (in.AmbientTempK - in.CabinTempK)
	// The heat that would bring the cabin to the set-point in this step,
	// given to it only outside the dead band and within the capacities.
	wantW := c.cJPerK*(in.SetpointK-in.CabinTempK)/in.DtS - envelopeW
	var thermalW, electricalW float64
	switch {
	case in.CabinTempK < in.SetpointK-c.bandK:
		thermalW = min(max(wantW, 0), c.heatCapW)
		electricalW = thermalW / c.copHeat
	case in.CabinTempK > in.SetpointK+c.bandK:
		thermalW = max(min(wantW, 0), -c.coolCapW)
		electricalW = -thermalW / c.copCool
	}
	cabinK := in.CabinTempK + (envelopeW+thermalW)*in.DtS/c.cJPerK
	return hvac.Output{ElectricalPowerW: electricalW, ThermalPowerW: thermalW, CabinTempK: cabinK,
		Channels: []float64{envelopeW}}, nil
}
