// Package battery exports a Go model as the world
// vehron:models/battery-model@0.2.0. Import it (and no other world
// package), implement Model, and call Export once from init():
//
//	func init() { battery.Export(&MyPack{}) }
//
// The host calls Describe, then Init once, then Step once per battery
// window (the battery rate divisor × the master dt).
package battery

import (
	"vehron.local/vehron"
	"vehron.local/vehron/internal/abi"
)

// Setup is the pack data every battery model gets from the vehicle YAML, in SI.
type Setup struct {
	CapacityAh            float64
	NominalVoltageV       float64
	InternalResistanceOhm float64
	SocInit               float64
	SocMin                float64
	SocMax                float64
	MaxChargeCurrentA     float64
	MaxDischargeCurrentA  float64
	AmbientTempK          float64
	// DtS is the model's own step: rate divisor × master dt.
	DtS float64
}

// Input is one window's demand.
type Input struct {
	DtS float64
	// PowerDemandW is the net power asked of the terminals: + discharges, - charges.
	PowerDemandW float64
	AmbientTempK float64
	PackTempK    float64
	PluggedIn    bool
}

// Limits is what the pack can give and take over the next window at its
// terminals (both >= 0).
type Limits struct {
	MaxDischargePowerW float64
	MaxChargePowerW    float64
}

// State is the pack after a window (or at rest, from Init).
type State struct {
	// CurrentA: + discharge.
	CurrentA         float64
	TerminalVoltageV float64
	Soc              float64
	OcvV             float64
	// LossPowerW: internal loss power over the window, >= 0.
	LossPowerW float64
	Limits     Limits
	// HeatPowerW, when valid, replaces the host's own estimate of the heat
	// generated in the pack.
	HeatPowerW vehron.OptionF64
	// Channels: the values of the channels Describe declares, same order.
	Channels []float64
}

// Model is a battery model.
type Model interface {
	Describe() vehron.ModelInfo
	// Init returns the pack at rest before the first window; its limits
	// bound the first window.
	Init(Setup, vehron.Params) (State, error)
	// Step delivers the demand (within the limits last stated) over the window.
	Step(Input) (State, error)
}

var model Model

// Export makes m the component's battery model; call it once, from init().
func Export(m Model) { model = m }

// The layouts of vehron:models/battery@0.2.0.
var (
	limitsLayout, limitsOff = abi.Record(abi.F64, abi.F64)
	// battery-state { current, terminal-voltage, soc, ocv, loss, limits, heat, channels }
	stateLayout, stateOff = abi.Record(abi.F64, abi.F64, abi.F64, abi.F64, abi.F64,
		limitsLayout, abi.OptF64, abi.List)
	resultLayout, resultPayload = abi.Result(stateLayout, abi.String)
)

func lowerState(p abi.Ptr, s State) {
	o := stateOff
	for i, v := range [...]float64{s.CurrentA, s.TerminalVoltageV, s.Soc, s.OcvV, s.LossPowerW} {
		abi.StoreF64(p+abi.Ptr(o[i]), v)
	}
	abi.StoreF64(p+abi.Ptr(o[5]+limitsOff[0]), s.Limits.MaxDischargePowerW)
	abi.StoreF64(p+abi.Ptr(o[5]+limitsOff[1]), s.Limits.MaxChargePowerW)
	abi.LowerOptF64(p+abi.Ptr(o[6]), s.HeatPowerW)
	abi.LowerF64s(p+abi.Ptr(o[7]), s.Channels)
}

func lowerResult(s State, err error) abi.Ptr {
	ret := abi.AllocFor(resultLayout, 1)
	if err != nil {
		return abi.LowerErr(ret, resultPayload, err)
	}
	abi.Store8(ret, 0)
	lowerState(ret+abi.Ptr(resultPayload), s)
	return ret
}

func describe() abi.Ptr {
	abi.Release()
	return abi.LowerModelInfo(registered().Describe())
}

func registered() Model {
	if model == nil {
		panic("vehron: no battery model exported (call battery.Export from init())")
	}
	return model
}

// callInit and callStep take the flattened core arguments of init and step.
func callInit(s Setup, paramsPtr abi.Ptr, paramsLen uint32) abi.Ptr {
	var st State
	err := abi.Guard(func() (e error) {
		st, e = registered().Init(s, abi.LiftParams(paramsPtr, paramsLen))
		return
	})
	return lowerResult(st, err)
}

func callStep(in Input) abi.Ptr {
	var st State
	err := abi.Guard(func() (e error) {
		st, e = registered().Step(in)
		return
	})
	return lowerResult(st, err)
}
