package battery

import (
	"errors"
	"math"
	"slices"
	"testing"

	"vehron.local/vehron"
	"vehron.local/vehron/internal/abi"
)

func TestBatteryLayoutsFollowTheCanonicalABI(t *testing.T) {
	if limitsLayout != (abi.Layout{Size: 16, Align: 8}) || !slices.Equal(limitsOff, []uint32{0, 8}) {
		t.Fatalf("battery-limits %v %v", limitsLayout, limitsOff)
	}
	// Five f64, the limits record, option<f64> (16 bytes at align 8), a list.
	if stateLayout != (abi.Layout{Size: 80, Align: 8}) || !slices.Equal(stateOff, []uint32{0, 8, 16, 24, 32, 40, 56, 72}) {
		t.Fatalf("battery-state %v %v", stateLayout, stateOff)
	}
	if resultLayout != (abi.Layout{Size: 88, Align: 8}) || resultPayload != 8 {
		t.Fatalf("result<battery-state, string> %v %d", resultLayout, resultPayload)
	}
}

// fake returns what it is told, and remembers what it got.
type fake struct {
	setup  Setup
	params vehron.Params
	input  Input
	state  State
	err    error
	panics bool
}

func (f *fake) Describe() vehron.ModelInfo { return vehron.ModelInfo{Name: "fake"} }
func (f *fake) Init(s Setup, p vehron.Params) (State, error) {
	f.setup, f.params = s, p
	return f.state, f.err
}
func (f *fake) Step(in Input) (State, error) {
	if f.panics {
		var m map[string]int
		m["x"] = 1 // a nil-map write: a runtime error
	}
	f.input = in
	return f.state, f.err
}

func TestInitAndStepLiftTheirArgumentsAndLowerTheState(t *testing.T) {
	f := &fake{state: State{CurrentA: 12.5, TerminalVoltageV: 355, Soc: 0.7, OcvV: 356, LossPowerW: 12.5,
		Limits: Limits{MaxDischargePowerW: 2e5, MaxChargePowerW: 9e4}, HeatPowerW: vehron.Some(13),
		Channels: []float64{1, 2}}}
	Export(f)
	ret := callInit(Setup{CapacityAh: 100, DtS: 0.5}, 8, 0)
	if f.setup.CapacityAh != 100 || f.setup.DtS != 0.5 || len(f.params) != 0 {
		t.Fatalf("init got %+v %v", f.setup, f.params)
	}
	check := func(ret abi.Ptr) {
		t.Helper()
		if abi.Load8(ret) != 0 {
			t.Fatal("ok expected")
		}
		s := ret + 8
		for i, want := range []float64{12.5, 355, 0.7, 356, 12.5, 2e5, 9e4} {
			if got := abi.LoadF64(s + abi.Ptr(8*i)); got != want {
				t.Fatalf("field %d: %v, want %v", i, got, want)
			}
		}
		if abi.Load8(s+56) != 1 || abi.LoadF64(s+64) != 13 {
			t.Fatal("heat-power-w")
		}
		ch, n := abi.Ptr(abi.Load32(s+72)), abi.Load32(s+76)
		if n != 2 || abi.LoadF64(ch) != 1 || abi.LoadF64(ch+8) != 2 {
			t.Fatal("channels")
		}
	}
	check(ret)
	ret = callStep(Input{DtS: 0.5, PowerDemandW: -3000, PluggedIn: true})
	if f.input.PowerDemandW != -3000 || !f.input.PluggedIn {
		t.Fatalf("step got %+v", f.input)
	}
	check(ret)
	// No heat is none; an error is the err case with its message.
	f.state.HeatPowerW = vehron.OptionF64{}
	if abi.Load8(callStep(Input{})+8+56) != 0 {
		t.Fatal("heat none")
	}
	f.err = errors.New("pack on fire")
	ret = callStep(Input{})
	if abi.Load8(ret) != 1 || abi.LiftString(abi.Ptr(abi.Load32(ret+8)), abi.Load32(ret+12)) != "pack on fire" {
		t.Fatal("err case")
	}
	f.err, f.panics = nil, true
	if abi.Load8(callStep(Input{})) != 1 {
		t.Fatal("a panic must come back as an error")
	}
	if info := describe(); abi.LiftString(abi.Ptr(abi.Load32(info)), abi.Load32(info+4)) != "fake" {
		t.Fatal("describe")
	}
}

func limits() PackLimits {
	return PackLimits{CapacityAs: 150 * 3600, SocMin: 0.05, SocMax: 0.98, MaxChargeCurrentA: 300,
		MaxDischargeCurrentA: 750, WindowS: 0.5, MaxVoltageV: math.Inf(1), MinVoltageV: math.Inf(-1)}
}

func TestTerminalPowerEqualsTheDemand(t *testing.T) {
	for _, p := range []float64{20e3, -15e3, 1, 0} {
		i := CurrentForPower(p, 360, 0.08, 0.5, 0.5, limits())
		if got := (360 - 0.08*i) * i; math.Abs(got-p) > 1e-9*math.Max(1, math.Abs(p)) {
			t.Fatalf("%v W: %v W", p, got)
		}
	}
}

func TestBeyondThePeakThePeakWithinLimits(t *testing.T) {
	if i := CurrentForPower(1e9, 360, 0.08, 0.5, 0.5, limits()); i != 750 {
		t.Fatal(i)
	}
	l := limits()
	l.MaxDischargeCurrentA = 1e6
	if i := CurrentForPower(1e9, 360, 0.08, 0.5, 0.5, l); i != 360/0.16 {
		t.Fatal(i)
	}
}

func TestADemandAtTheStatedLimitsIsMetInFull(t *testing.T) {
	for _, soc := range []float64{0.5, 0.050001, 0.97999, 0.98, 0.05} {
		lim := PowerLimits(360, 0.08, soc, limits())
		for _, p := range []float64{lim.MaxDischargePowerW, -lim.MaxChargePowerW} {
			i := CurrentForPower(p, 360, 0.08, soc, 0.5, limits())
			if got := (360 - 0.08*i) * i; math.Abs(got-p) > 1e-6*math.Max(1, math.Abs(p)) {
				t.Fatalf("soc %v: %v of %v", soc, got, p)
			}
		}
	}
}

func TestTheSocWindowIsNeverCrossed(t *testing.T) {
	i := CurrentForPower(-50e3, 360, 0.08, 0.9799999, 0.5, limits())
	if after := 0.9799999 - i*0.5/limits().CapacityAs; after > 0.98+1e-15 {
		t.Fatal(after)
	}
	if CurrentForPower(-5e3, 360, 0.08, 0.98, 0.5, limits()) != 0 || CurrentForPower(5e3, 360, 0.08, 0.05, 0.5, limits()) != 0 {
		t.Fatal("no charge when full, no discharge when empty")
	}
}

func TestTheVoltageWindowCapsBothCurrents(t *testing.T) {
	l := limits()
	l.MaxVoltageV, l.MinVoltageV = 380, 340
	if i := CurrentForPower(-1e6, 360, 0.08, 0.5, 0.5, l); math.Abs(i+250) > 1e-9 {
		t.Fatal(i)
	}
	if i := CurrentForPower(1e6, 360, 0.08, 0.5, 0.5, l); math.Abs(i-250) > 1e-9 {
		t.Fatal(i)
	}
	lim := PowerLimits(360, 0.08, 0.5, l)
	if math.Abs(lim.MaxDischargePowerW-340*250) > 1e-6 || math.Abs(lim.MaxChargePowerW-380*250) > 1e-6 {
		t.Fatal(lim)
	}
	if PowerLimits(380, 0.08, 0.5, l).MaxChargePowerW != 0 || PowerLimits(340, 0.08, 0.5, l).MaxDischargePowerW != 0 {
		t.Fatal("at the window's edge")
	}
}

func TestLimitsFromSetup(t *testing.T) {
	l := LimitsFromSetup(Setup{CapacityAh: 100, SocMin: 0.1, SocMax: 0.9, MaxChargeCurrentA: 50, MaxDischargeCurrentA: 200, DtS: 0.5})
	if l.CapacityAs != 360000 || l.WindowS != 0.5 || !math.IsInf(l.MaxVoltageV, 1) || !math.IsInf(l.MinVoltageV, -1) {
		t.Fatal(l)
	}
}
