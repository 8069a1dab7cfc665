// Package hvac exports a Go model as the world
// vehron:models/hvac-model@0.2.0. Import it (and no other world package),
// implement Model, and call Export once from init():
//
//	func init() { hvac.Export(&MyCabin{}) }
//
// The host calls Describe, then Init once, then Step once per HVAC window
// (the HVAC rate divisor × the master dt). The host owns the cabin
// temperature: each step starts from the input's CabinTempK.
package hvac

import (
	"vehron.local/vehron"
	"vehron.local/vehron/internal/abi"
)

// Setup is what every HVAC model gets at init, in SI.
type Setup struct {
	CabinTempInitK float64
	SetpointK      float64
	AmbientTempK   float64
	// DtS is the model's own step: rate divisor × master dt.
	DtS float64
}

// Input is one window's conditions.
type Input struct {
	DtS                   float64
	AmbientTempK          float64
	CabinTempK            float64
	VehicleSpeedMPerS     float64
	SolarIrradianceWPerM2 float64
	Occupants             uint32
	SetpointK             float64
}

// Output is the HVAC over the window.
type Output struct {
	// ElectricalPowerW drawn from the high-voltage bus, >= 0.
	ElectricalPowerW float64
	// ThermalPowerW added to the cabin: + heating, - cooling.
	ThermalPowerW float64
	CabinTempK    float64
	// Channels: the values of the channels Describe declares, same order.
	Channels []float64
}

// Model is an HVAC model.
type Model interface {
	Describe() vehron.ModelInfo
	Init(Setup, vehron.Params) error
	Step(Input) (Output, error)
}

var model Model

// Export makes m the component's HVAC model; call it once, from init().
func Export(m Model) { model = m }

// The layouts of vehron:models/hvac@0.2.0.
var (
	// hvac-output { electrical-power, thermal-power, cabin-temp, channels }
	outputLayout, outputOff     = abi.Record(abi.F64, abi.F64, abi.F64, abi.List)
	resultLayout, resultPayload = abi.Result(outputLayout, abi.String)
)

func lowerOutput(p abi.Ptr, o Output) {
	abi.StoreF64(p+abi.Ptr(outputOff[0]), o.ElectricalPowerW)
	abi.StoreF64(p+abi.Ptr(outputOff[1]), o.ThermalPowerW)
	abi.StoreF64(p+abi.Ptr(outputOff[2]), o.CabinTempK)
	abi.LowerF64s(p+abi.Ptr(outputOff[3]), o.Channels)
}

func registered() Model {
	if model == nil {
		panic("vehron: no hvac model exported (call hvac.Export from init())")
	}
	return model
}

func describe() abi.Ptr {
	abi.Release()
	return abi.LowerModelInfo(registered().Describe())
}

func callInit(s Setup, paramsPtr abi.Ptr, paramsLen uint32) abi.Ptr {
	err := abi.Guard(func() error {
		return registered().Init(s, abi.LiftParams(paramsPtr, paramsLen))
	})
	return abi.LowerUnitResult(err)
}

func callStep(in Input) abi.Ptr {
	var out Output
	err := abi.Guard(func() (e error) {
		out, e = registered().Step(in)
		return
	})
	ret := abi.AllocFor(resultLayout, 1)
	if err != nil {
		return abi.LowerErr(ret, resultPayload, err)
	}
	abi.Store8(ret, 0)
	lowerOutput(ret+abi.Ptr(resultPayload), out)
	return ret
}
