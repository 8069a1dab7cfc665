package main

import (
	"math"
	"strings"
	"testing"

	"vehron.local/vehron"
	"vehron.local/vehron/motor"
)

// A rating like the packaged Case A motor: 168 kW, 350 N*m, 16 000 rpm.
func setup() motor.Setup {
	return motor.Setup{PeakPowerW: 168e3, PeakTorqueNm: 350, MaxSpeedRadPerS: 1675.5, BaseSpeedRadPerS: 480,
		MaxRegenPowerW: 75.6e3, MaxRegenTorqueNm: 350, InverterEfficiency: 0.985, AmbientTempK: 298.15, DtS: 0.1}
}

func mustInit(t *testing.T) *Drive {
	t.Helper()
	var d Drive
	if err := d.Init(setup(), nil); err != nil {
		t.Fatal(err)
	}
	return &d
}

func step(d *Drive, w, torqueNm float64) motor.Output {
	o, err := d.Step(motor.Input{DtS: 0.1, ShaftSpeedRadPerS: w, TorqueRequestNm: torqueNm, DcBusVoltageV: 697})
	if err != nil {
		panic(err)
	}
	return o
}

func TestPowerBalancesInBothQuadrants(t *testing.T) {
	d := mustInit(t)
	for _, c := range [][2]float64{{300, 200}, {900, 100}, {300, -150}, {50, -20}, {0, 300}, {600, 0}} {
		o := step(d, c[0], c[1])
		shaftW := o.TorqueNm * c[0]
		if got := shaftW + o.MotorLossPowerW + o.InverterLossPowerW; math.Abs(got-o.DcPowerW) > 1e-6*math.Max(1, math.Abs(shaftW)) {
			t.Fatalf("%v: DC %v W but shaft + losses %v W", c, o.DcPowerW, got)
		}
		if o.MotorLossPowerW < 0 || o.InverterLossPowerW < 0 || !(o.Efficiency > 0 && o.Efficiency <= 1) {
			t.Fatalf("%v: %+v", c, o)
		}
		if o.TorqueNm*c[1] < 0 || math.Abs(o.TorqueNm) > math.Abs(c[1]) {
			t.Fatalf("%v: delivered %v N*m", c, o.TorqueNm)
		}
	}
}

func TestTheEnvelopeIsConstantTorqueThenConstantPower(t *testing.T) {
	d := mustInit(t)
	if o := step(d, 200, 1000); o.TorqueNm != 350 || o.MaxMotoringTorqueNm != 350 {
		t.Fatalf("below the corner: %+v", o)
	}
	if o := step(d, 1000, 1000); math.Abs(o.TorqueNm*1000-168e3) > 1e-6 {
		t.Fatalf("above the corner the shaft power is the peak: %v W", o.TorqueNm*1000)
	}
	if o := step(d, 1000, -1000); math.Abs(o.TorqueNm*1000+75.6e3) > 1e-6 || o.MaxGeneratingTorqueNm != 75.6 {
		t.Fatalf("generating at 1000 rad/s: %+v", o)
	}
}

func TestEfficiencyIsHighAtLoadAndFlooredAtLightLoad(t *testing.T) {
	d := mustInit(t)
	if eta := step(d, 480, 336).Efficiency; eta < 0.95 || eta > 0.98 {
		t.Fatalf("near the corner %v", eta)
	}
	if eta := step(d, 100, 0.5).Efficiency; eta != 0.5 {
		t.Fatalf("light load %v", eta)
	}
}

func TestBadParametersAreRefused(t *testing.T) {
	var d Drive
	for _, p := range []vehron.Params{{{Name: "bogus", Scalar: 1}}, {{Name: "min_efficiency", Scalar: 0}}, {{Name: "iron_loss_w_per_rad_s", Scalar: -1}}} {
		if err := d.Init(setup(), p); err == nil || !strings.Contains(err.Error(), p[0].Name) {
			t.Fatalf("%v: %v", p, err)
		}
	}
	if _, err := d.Step(motor.Input{}); err == nil {
		t.Fatal("step after a failed init must fail")
	}
}
