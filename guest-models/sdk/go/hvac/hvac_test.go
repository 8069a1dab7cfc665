package hvac

import (
	"errors"
	"slices"
	"testing"

	"vehron.local/vehron"
	"vehron.local/vehron/internal/abi"
)

func TestHvacLayoutsFollowTheCanonicalABI(t *testing.T) {
	if outputLayout != (abi.Layout{Size: 32, Align: 8}) || !slices.Equal(outputOff, []uint32{0, 8, 16, 24}) {
		t.Fatalf("hvac-output %v %v", outputLayout, outputOff)
	}
	if resultLayout != (abi.Layout{Size: 40, Align: 8}) || resultPayload != 8 {
		t.Fatalf("result<hvac-output, string> %v %d", resultLayout, resultPayload)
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
	f := &fake{out: Output{ElectricalPowerW: 800, ThermalPowerW: -2000, CabinTempK: 296, Channels: []float64{7}}}
	Export(f)
	if ret := callInit(Setup{SetpointK: 295, DtS: 2}, 8, 0); abi.Load8(ret) != 0 || f.setup.SetpointK != 295 {
		t.Fatal("init")
	}
	ret := callStep(Input{Occupants: 3, VehicleSpeedMPerS: 12})
	if f.input.Occupants != 3 || f.input.VehicleSpeedMPerS != 12 || abi.Load8(ret) != 0 {
		t.Fatalf("step got %+v", f.input)
	}
	if abi.LoadF64(ret+8) != 800 || abi.LoadF64(ret+16) != -2000 || abi.LoadF64(ret+24) != 296 ||
		abi.Load32(ret+36) != 1 || abi.LoadF64(abi.Ptr(abi.Load32(ret+32))) != 7 {
		t.Fatal("hvac-output")
	}
	f.err = errors.New("bad")
	if ret := callInit(Setup{}, 8, 0); abi.Load8(ret) != 1 || abi.Load32(ret+8) != 3 {
		t.Fatal("init error")
	}
	if ret := callStep(Input{}); abi.Load8(ret) != 1 || abi.Load32(ret+12) != 3 {
		t.Fatal("step error")
	}
}
