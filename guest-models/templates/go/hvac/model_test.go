package main

import (
	"math"
	"strings"
	"testing"

	"vehron.local/vehron"
	"vehron.local/vehron/hvac"
)

func mustInit(t *testing.T, params vehron.Params) *Cabin {
	t.Helper()
	var c Cabin
	if err := c.Init(hvac.Setup{CabinTempInitK: 263.15, SetpointK: 295.15, AmbientTempK: 263.15, DtS: 2}, params); err != nil {
		t.Fatal(err)
	}
	return &c
}

func input(ambientK, cabinK float64) hvac.Input {
	return hvac.Input{DtS: 2, AmbientTempK: ambientK, CabinTempK: cabinK, VehicleSpeedMPerS: 15,
		SolarIrradianceWPerM2: 0, Occupants: 1, SetpointK: 295.15}
}

func TestEveryStepBalancesTheCabinsEnergy(t *testing.T) {
	c := mustInit(t, nil)
	for _, in := range []hvac.Input{input(263.15, 263.15), input(308.15, 310), input(295.15, 295.3), input(280, 294)} {
		o, err := c.Step(in)
		if err != nil {
			t.Fatal(err)
		}
		stored := c.cJPerK * (o.CabinTempK - in.CabinTempK)
		if gained := (o.Channels[0] + o.ThermalPowerW) * in.DtS; math.Abs(stored-gained) > 1e-6*math.Max(1, math.Abs(gained)) {
			t.Fatalf("%+v: stored %v J, gained %v J", in, stored, gained)
		}
		if o.ElectricalPowerW < 0 {
			t.Fatalf("electrical power %v < 0", o.ElectricalPowerW)
		}
	}
}

func TestAColdCabinIsHeatedAtCapacityAndTheCOP(t *testing.T) {
	c := mustInit(t, nil)
	o, _ := c.Step(input(263.15, 263.15))
	if o.ThermalPowerW != 5000 || o.ElectricalPowerW != 2500 {
		t.Fatalf("%+v", o)
	}
	o, _ = c.Step(input(308.15, 313.15))
	if o.ThermalPowerW != -4000 || o.ElectricalPowerW != 1600 {
		t.Fatalf("%+v", o)
	}
}

func TestTheCabinSettlesAtTheSetPointWithinTheBand(t *testing.T) {
	c := mustInit(t, nil)
	in := input(268.15, 268.15)
	for range 5000 {
		o, err := c.Step(in)
		if err != nil {
			t.Fatal(err)
		}
		in.CabinTempK = o.CabinTempK
	}
	// It drifts down to the band's edge, then is heated back: it may pass
	// the edge by one step's loss, UA*dT*dt/C, about 0.1 K here.
	if drift := 150 * 27.0 * 2 / 80000; in.CabinTempK < 295.15-0.5-drift || in.CabinTempK > 295.15+1e-9 {
		t.Fatalf("cabin at %v K", in.CabinTempK)
	}
	// Inside the dead band the system is off.
	if o, _ := c.Step(input(295.15, 295.4)); o.ThermalPowerW != 0 || o.ElectricalPowerW != 0 {
		t.Fatalf("%+v", o)
	}
}

func TestBadParametersAreRefused(t *testing.T) {
	var c Cabin
	s := hvac.Setup{DtS: 2}
	for _, p := range []vehron.Params{{{Name: "bogus", Scalar: 1}}, {{Name: "cop_heating", Scalar: 0}}, {{Name: "deadband_k", Scalar: -1}}} {
		if err := c.Init(s, p); err == nil || !strings.Contains(err.Error(), p[0].Name) {
			t.Fatalf("%v: %v", p, err)
		}
	}
	if _, err := c.Step(input(280, 280)); err == nil {
		t.Fatal("step after a failed init must fail")
	}
}
