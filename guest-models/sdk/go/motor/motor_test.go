package motor

import (
	"errors"
	"slices"
	"testing"

	"vehron.local/vehron"
	"vehron.local/vehron/internal/abi"
)

func TestMotorLayoutsFollowTheCanonicalABI(t *testing.T) {
	if outputLayout != (abi.Layout{Size: 64, Align: 8}) || !slices.Equal(outputOff, []uint32{0, 8, 16, 24, 32, 40, 48, 56}) {
		t.Fatalf("motor-output %v %v", outputLayout, outputOff)
	}
	if resultLayout != (abi.Layout{Size: 72, Align: 8}) || resultPayload != 8 {
		t.Fatalf("result<motor-output, string> %v %d", resultLayout, resultPayload)
	}
}

type fake struct {
	setup Setup
	input Input
	out   Output
	err   error
}

func (f *fake) Describe() vehron.ModelInfo { return vehron.ModelInfo{} }
func (f *fake) Init(s Setup, _ vehron.Params) error {
	f.setup = s
	return f.err
}
func (f *fake) Step(in Input) (Output, error) {
	f.input = in
	return f.out, f.err
}

func TestInitAndStepRoundTrip(t *testing.T) {
	f := &fake{out: Output{TorqueNm: 100, Efficiency: 0.95, DcPowerW: 3e4, MotorLossPowerW: 1e3,
		InverterLossPowerW: 400, MaxMotoringTorqueNm: 350, MaxGeneratingTorqueNm: 300, Channels: []float64{5, 6}}}
	Export(f)
	if ret := callInit(Setup{InverterEfficiency: 0.98}, 8, 0); abi.Load8(ret) != 0 || f.setup.InverterEfficiency != 0.98 {
		t.Fatal("init")
	}
	ret := callStep(Input{TorqueRequestNm: -40, ShaftSpeedRadPerS: 300})
	if f.input.TorqueRequestNm != -40 || f.input.ShaftSpeedRadPerS != 300 || abi.Load8(ret) != 0 {
		t.Fatalf("step got %+v", f.input)
	}
	for i, want := range []float64{100, 0.95, 3e4, 1e3, 400, 350, 300} {
		if got := abi.LoadF64(ret + 8 + abi.Ptr(8*i)); got != want {
			t.Fatalf("field %d: %v", i, got)
		}
	}
	if abi.Load32(ret+8+60) != 2 || abi.LoadF64(abi.Ptr(abi.Load32(ret+8+56))+8) != 6 {
		t.Fatal("channels")
	}
	f.err = errors.New("hot")
	if ret := callStep(Input{}); abi.Load8(ret) != 1 || abi.Load32(ret+12) != 3 {
		t.Fatal("step error")
	}
}
