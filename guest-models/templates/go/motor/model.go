// {{name}}: a traction motor and inverter with a constant-torque /
// constant-power envelope and an efficiency from a copper-plus-iron loss
// model, written against the VEHRON Go SDK for the world
// vehron:models/motor-model@0.2.0.
//
// Edit Describe (name, parameters, channels), Init and Step; the SDK's
// motor package does the ABI glue.
package main

import (
	"errors"
	"math"
	"strconv"

	"vehron.local/vehron"
	"vehron.local/vehron/motor"
)

func init() { motor.Export(&Drive{}) }

// main is never run: the module is a WASI reactor and the host calls the
// exported functions.
func main() {}

// Drive holds the rating and the loss coefficients init resolved.
type Drive struct {
	setup  motor.Setup
	kCu    float64 // copper loss per torque squared, W/(N*m)^2
	kFe    float64 // iron loss per shaft speed, W/(rad/s)
	etaMin float64
	ready  bool
}

var params = []vehron.ParamSpec{
	vehron.Scalar("copper_loss_w_per_nm2", "W/(N*m)^2", 0.05, "Copper loss k_cu: P_cu = k_cu*T^2"),
	vehron.Scalar("iron_loss_w_per_rad_s", "W*s/rad", 0.5, "Iron and friction loss k_fe: P_fe = k_fe*w"),
	vehron.Scalar("min_efficiency", "1", 0.5, "Floor of the motor efficiency at light load"),
}

func (d *Drive) Describe() vehron.ModelInfo {
	return vehron.ModelInfo{
		Name:        "{{name}}",
		Version:     "0.1.0",
		Description: "Constant-torque/constant-power motor, efficiency from copper and iron losses, inverter from the setup",
		Provenance:  vehron.Provenance{Author: "{{name}} authors", License: "LicenseRef-Proprietary"},
		Params:      params,
		Channels:    []vehron.ChannelSpec{{Name: "shaft_power", Unit: "W"}},
	}
}

func finite(x float64) bool { return !math.IsNaN(x) && !math.IsInf(x, 0) }

// fmtF prints a number for an error message (strconv rather than fmt,
// which would add about 600 kB to the component).
func fmtF(x float64) string { return strconv.FormatFloat(x, 'g', -1, 64) }

func (d *Drive) Init(s motor.Setup, given vehron.Params) error {
	*d = Drive{}
	r, err := vehron.Resolve(params, given)
	if err != nil {
		return err
	}
	kCu, kFe, etaMin := r.Scalar("copper_loss_w_per_nm2"), r.Scalar("iron_loss_w_per_rad_s"), r.Scalar("min_efficiency")
	for _, name := range []string{"copper_loss_w_per_nm2", "iron_loss_w_per_rad_s"} {
		if v := r.Scalar(name); !finite(v) || v < 0 {
			return errors.New("parameter '" + name + "' must be finite and >= 0, got " + fmtF(v))
		}
	}
	if !(etaMin > 0 && etaMin <= 1) {
		return errors.New("parameter 'min_efficiency' must be in (0, 1], got " + fmtF(etaMin))
	}
	if !(s.InverterEfficiency > 0 && s.InverterEfficiency <= 1) || !(s.PeakTorqueNm > 0) || !(s.PeakPowerW > 0) {
		return errors.New("setup: peak torque and power must be > 0 and the inverter efficiency in (0, 1]")
	}
	d.setup, d.kCu, d.kFe, d.etaMin, d.ready = s, kCu, kFe, etaMin, true
	return nil
}

// torqueLimit is the envelope at shaft speed w: constant torque up to the
// corner where the power limit takes over.
func torqueLimit(torqueNm, powerW, w float64) float64 {
	if w <= 0 {
		return torqueNm
	}
	return min(torqueNm, powerW/w)
}

// efficiency of the motor at torque t and speed w: shaft power over shaft
// power plus losses when motoring, the share left after losses when
// generating, floored at min_efficiency; 1 with no shaft power.
func (d *Drive) efficiency(t, w float64) float64 {
	p := math.Abs(t * w)
	if p == 0 {
		return 1
	}
	loss := d.kCu*t*t + d.kFe*w
	eta := p / (p + loss)
	if t < 0 {
		eta = (p - loss) / p
	}
	return min(max(eta, d.etaMin), 1)
}

func (d *Drive) Step(in motor.Input) (motor.Output, error) {
	if !d.ready {
		return motor.Output{}, errors.New("step called before a successful init")
	}
	if !finite(in.ShaftSpeedRadPerS) || !finite(in.TorqueRequestNm) {
		return motor.Output{}, errors.New("input: shaft speed and torque request must be finite")
	}
	s := d.setup
	w := min(max(in.ShaftSpeedRadPerS, 0), s.MaxSpeedRadPerS)
	maxMotor := torqueLimit(s.PeakTorqueNm, s.PeakPowerW, w)
	maxGen := torqueLimit(s.MaxRegenTorqueNm, s.MaxRegenPowerW, w)
	t := min(max(in.TorqueRequestNm, -maxGen), maxMotor)
	pMech := t * w
	eta := d.efficiency(t, w)
	etaInv := s.InverterEfficiency
	out := motor.Output{TorqueNm: t, Efficiency: eta, MaxMotoringTorqueNm: maxMotor,
		MaxGeneratingTorqueNm: maxGen, Channels: []float64{pMech}}
	if pMech > 0 {
		pElec := pMech / eta
		out.DcPowerW = pElec / etaInv
		out.MotorLossPowerW, out.InverterLossPowerW = pElec-pMech, out.DcPowerW-pElec
	} else {
		// Generating: the motor keeps (1 - eta) of the shaft power, the
		// inverter passes etaInv of the rest to the bus.
		pElec := -pMech * eta
		out.DcPowerW = -pElec * etaInv
		out.MotorLossPowerW, out.InverterLossPowerW = -pMech-pElec, pElec*(1-etaInv)
	}
	return out, nil
}
