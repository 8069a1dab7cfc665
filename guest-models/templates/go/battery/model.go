// {{name}}: a Rint battery pack (one resistance behind an open-circuit
// voltage that rises linearly with the state of charge), written against
// the VEHRON Go SDK for the world vehron:models/battery-model@0.2.0.
//
// Edit Describe (name, parameters, channels), Init and Step; the SDK's
// battery package does the ABI glue.
package main

import (
	"errors"
	"math"
	"strconv"

	"vehron.local/vehron"
	"vehron.local/vehron/battery"
)

func init() { battery.Export(&Pack{}) }

// main is never run: the module is a WASI reactor and the host calls the
// exported functions.
func main() {}

// Pack is the model's state between steps.
type Pack struct {
	setup    battery.Setup
	lim      battery.PackLimits
	ocvSlope float64 // fraction of the nominal voltage per unit SoC
	rOhm     float64 // internal resistance, ohm
	soc      float64
	ready    bool
}

var params = []vehron.ParamSpec{
	vehron.Scalar("ocv_slope", "1", 0.12,
		"OCV rise from empty to full as a fraction of the nominal voltage: OCV = V_nom*(1 + ocv_slope*(soc - 0.5))"),
	vehron.Scalar("resistance_scale", "1", 1.0,
		"Factor on the vehicle's internal resistance (ageing, temperature)"),
}

func (p *Pack) Describe() vehron.ModelInfo {
	return vehron.ModelInfo{
		Name:        "{{name}}",
		Version:     "0.1.0",
		Description: "Rint pack: OCV linear in SoC around the nominal voltage, behind the internal resistance",
		Provenance:  vehron.Provenance{Author: "{{name}} authors", License: "LicenseRef-Proprietary"},
		Params:      params,
		Channels:    []vehron.ChannelSpec{{Name: "ocv_drop", Unit: "V"}},
	}
}

func finite(x float64) bool { return !math.IsNaN(x) && !math.IsInf(x, 0) }

// fmtF prints a number for an error message (strconv rather than fmt,
// which would add about 600 kB to the component).
func fmtF(x float64) string { return strconv.FormatFloat(x, 'g', -1, 64) }

// ocv is the open-circuit voltage at a state of charge, V.
func (p *Pack) ocv(soc float64) float64 {
	return p.setup.NominalVoltageV * (1 + p.ocvSlope*(soc-0.5))
}

// state reports current i over the window at OCV e (the voltage it was
// solved with), and the limits for the next window from the new SoC.
func (p *Pack) state(i, e float64) battery.State {
	eNext := p.ocv(p.soc)
	return battery.State{
		CurrentA:         i,
		TerminalVoltageV: e - p.rOhm*i,
		Soc:              p.soc,
		OcvV:             e,
		LossPowerW:       p.rOhm * i * i,
		Limits:           battery.PowerLimits(eNext, p.rOhm, p.soc, p.lim),
		Channels:         []float64{p.rOhm * i},
	}
}

func (p *Pack) Init(s battery.Setup, given vehron.Params) (battery.State, error) {
	*p = Pack{}
	r, err := vehron.Resolve(params, given)
	if err != nil {
		return battery.State{}, err
	}
	slope, scale := r.Scalar("ocv_slope"), r.Scalar("resistance_scale")
	if !finite(slope) || slope < 0 || slope >= 1 {
		return battery.State{}, errors.New("parameter 'ocv_slope' must be in [0, 1), got " + fmtF(slope))
	}
	if !finite(scale) || scale <= 0 {
		return battery.State{}, errors.New("parameter 'resistance_scale' must be > 0, got " + fmtF(scale))
	}
	for _, v := range []float64{s.CapacityAh, s.NominalVoltageV, s.InternalResistanceOhm, s.DtS} {
		if !finite(v) || v <= 0 {
			return battery.State{}, errors.New("setup: capacity-ah, nominal-voltage-v, internal-resistance-ohm and dt-s must be finite and > 0")
		}
	}
	p.setup, p.lim = s, battery.LimitsFromSetup(s)
	p.ocvSlope, p.rOhm = slope, s.InternalResistanceOhm*scale
	p.soc = min(max(s.SocInit, s.SocMin), s.SocMax)
	p.ready = true
	return p.state(0, p.ocv(p.soc)), nil
}

func (p *Pack) Step(in battery.Input) (battery.State, error) {
	if !p.ready {
		return battery.State{}, errors.New("step called before a successful init")
	}
	if !finite(in.DtS) || in.DtS <= 0 || !finite(in.PowerDemandW) {
		return battery.State{}, errors.New("input: dt-s must be finite and > 0 and power-demand-w finite, got " +
			fmtF(in.DtS) + " s and " + fmtF(in.PowerDemandW) + " W")
	}
	e := p.ocv(p.soc)
	i := battery.CurrentForPower(in.PowerDemandW, e, p.rOhm, p.soc, in.DtS, p.lim)
	p.soc = min(max(p.soc-i*in.DtS/p.lim.CapacityAs, p.lim.SocMin), p.lim.SocMax)
	return p.state(i, e), nil
}
