package main

import (
	"math"
	"strings"
	"testing"

	"vehron.local/vehron"
	"vehron.local/vehron/battery"
)

// A pack like the packaged Case A one: 84 kWh at 360 V.
func setup() battery.Setup {
	return battery.Setup{CapacityAh: 233, NominalVoltageV: 360, InternalResistanceOhm: 0.08,
		SocInit: 0.9, SocMin: 0.05, SocMax: 0.98, MaxChargeCurrentA: 300, MaxDischargeCurrentA: 750,
		AmbientTempK: 298.15, DtS: 0.5}
}

func mustInit(t *testing.T, params vehron.Params) *Pack {
	t.Helper()
	var p Pack
	if _, err := p.Init(setup(), params); err != nil {
		t.Fatal(err)
	}
	return &p
}

func TestTerminalPowerMeetsTheDemandAndChargeIsConserved(t *testing.T) {
	p := mustInit(t, nil)
	for _, demand := range []float64{40e3, -25e3, 1, 0} {
		soc0 := p.soc
		s, err := p.Step(battery.Input{DtS: 0.5, PowerDemandW: demand, AmbientTempK: 298, PackTempK: 298})
		if err != nil {
			t.Fatal(err)
		}
		if got := s.TerminalVoltageV * s.CurrentA; math.Abs(got-demand) > 1e-6*math.Max(1, math.Abs(demand)) {
			t.Fatalf("delivered %v W of %v W", got, demand)
		}
		// Energy balance: chemical power = terminal power + I²R loss.
		if chem := s.OcvV * s.CurrentA; math.Abs(chem-demand-s.LossPowerW) > 1e-6*math.Max(1, chem) {
			t.Fatalf("OCV*I %v != demand %v + loss %v", chem, demand, s.LossPowerW)
		}
		if dq := (soc0 - s.Soc) * 233 * 3600; math.Abs(dq-s.CurrentA*0.5) > 1e-6 {
			t.Fatalf("charge %v As for %v A over 0.5 s", dq, s.CurrentA)
		}
		if math.Abs(s.Channels[0]-(s.OcvV-s.TerminalVoltageV)) > 1e-9 {
			t.Fatalf("ocv_drop %v", s.Channels[0])
		}
	}
}

func TestADemandAtTheStatedLimitsIsMetAndBeyondIsClipped(t *testing.T) {
	p := mustInit(t, nil)
	s, _ := p.Step(battery.Input{DtS: 0.5})
	for _, demand := range []float64{s.Limits.MaxDischargePowerW, -s.Limits.MaxChargePowerW} {
		q := *p
		out, _ := q.Step(battery.Input{DtS: 0.5, PowerDemandW: demand})
		if got := out.TerminalVoltageV * out.CurrentA; math.Abs(got-demand) > 1e-6*math.Abs(demand) {
			t.Fatalf("limit %v W: delivered %v W", demand, got)
		}
	}
	out, _ := p.Step(battery.Input{DtS: 0.5, PowerDemandW: 1e9})
	if out.CurrentA != 750 {
		t.Fatalf("a huge demand should draw the 750 A limit, drew %v A", out.CurrentA)
	}
}

func TestTheSocWindowIsNeverCrossed(t *testing.T) {
	p := mustInit(t, nil)
	p.soc = 0.0500001
	s, _ := p.Step(battery.Input{DtS: 0.5, PowerDemandW: 50e3})
	if s.Soc < 0.05 || s.Limits.MaxDischargePowerW != 0 {
		t.Fatalf("soc %v, discharge limit %v", s.Soc, s.Limits.MaxDischargePowerW)
	}
	p.soc = 0.98
	if s, _ := p.Step(battery.Input{DtS: 0.5, PowerDemandW: -5e3}); s.CurrentA != 0 {
		t.Fatalf("charged a full pack with %v A", s.CurrentA)
	}
}

func TestBadParametersAreRefused(t *testing.T) {
	var p Pack
	for _, c := range []struct {
		params vehron.Params
		want   string
	}{
		{vehron.Params{{Name: "bogus", Scalar: 1}}, "unknown parameter 'bogus'"},
		{vehron.Params{{Name: "ocv_slope", Scalar: 1.5}}, "ocv_slope"},
		{vehron.Params{{Name: "resistance_scale", Scalar: 0}}, "resistance_scale"},
	} {
		if _, err := p.Init(setup(), c.params); err == nil || !strings.Contains(err.Error(), c.want) {
			t.Fatalf("%v: got %v", c.params, err)
		}
	}
	if _, err := p.Step(battery.Input{DtS: 0.5}); err == nil {
		t.Fatal("step after a failed init must fail")
	}
}
