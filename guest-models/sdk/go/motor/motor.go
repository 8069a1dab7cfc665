// Package motor exports a Go model as the world
// vehron:models/motor-model@0.2.0. Import it (and no other world
// package), implement Model, and call Export once from init():
//
//	func init() { motor.Export(&MyMotor{}) }
//
// The host calls Describe, then Init once, then Step once per motor
// window (every master step) with the torque the drive asks of the shaft.
package motor

import (
	"vehron.local/vehron"
	"vehron.local/vehron/internal/abi"
)

// Setup is the motor rating every motor model gets from the vehicle YAML, in SI.
type Setup struct {
	PeakPowerW         float64
	PeakTorqueNm       float64
	MaxSpeedRadPerS    float64
	BaseSpeedRadPerS   float64
	MaxRegenPowerW     float64
	MaxRegenTorqueNm   float64
	InverterEfficiency float64
	AmbientTempK       float64
	// DtS is the model's own step: rate divisor × master dt.
	DtS float64
}

// Input is one window's request.
type Input struct {
	DtS float64
	// ShaftSpeedRadPerS >= 0 and at most the setup's max speed.
	ShaftSpeedRadPerS float64
	// TorqueRequestNm: + motoring, - generating.
	TorqueRequestNm float64
	DcBusVoltageV   float64
	MotorTempK      float64
	CoolantTempK    float64
	AmbientTempK    float64
}

// Output is the drive over the window.
type Output struct {
	// TorqueNm: same sign as the request and no larger in magnitude.
	TorqueNm float64
	// Efficiency of the motor at this operating point, in (0, 1].
	Efficiency float64
	// DcPowerW at the inverter's DC terminals: + drawn while motoring,
	// - fed back while generating.
	DcPowerW float64
	// Losses, both >= 0.
	MotorLossPowerW    float64
	InverterLossPowerW float64
	// The torque envelope at this speed, both >= 0.
	MaxMotoringTorqueNm   float64
	MaxGeneratingTorqueNm float64
	// Channels: the values of the channels Describe declares, same order.
	Channels []float64
}

// Model is a traction motor and inverter model.
type Model interface {
	Describe() vehron.ModelInfo
	Init(Setup, vehron.Params) error
	Step(Input) (Output, error)
}

var model Model

// Export makes m the component's motor model; call it once, from init().
func Export(m Model) { model = m }

// The layouts of vehron:models/motor@0.2.0.
var (
	// motor-output { torque, efficiency, dc-power, motor-loss, inverter-loss,
	//                max-motoring, max-generating, channels }
	outputLayout, outputOff = abi.Record(abi.F64, abi.F64, abi.F64, abi.F64, abi.F64,
		abi.F64, abi.F64, abi.List)
	resultLayout, resultPayload = abi.Result(outputLayout, abi.String)
)

func lowerOutput(p abi.Ptr, o Output) {
	for i, v := range [...]float64{o.TorqueNm, o.Efficiency, o.DcPowerW, o.MotorLossPowerW,
		o.InverterLossPowerW, o.MaxMotoringTorqueNm, o.MaxGeneratingTorqueNm} {
		abi.StoreF64(p+abi.Ptr(outputOff[i]), v)
	}
	abi.LowerF64s(p+abi.Ptr(outputOff[7]), o.Channels)
}

func registered() Model {
	if model == nil {
		panic("vehron: no motor model exported (call motor.Export from init())")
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
