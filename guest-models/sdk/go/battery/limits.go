package battery

import "math"

// PackLimits are the limits that clip a pack's current: the SoC window,
// the current limits, the window the power limits are stated for, and an
// optional terminal-voltage window.
type PackLimits struct {
	CapacityAs           float64
	SocMin, SocMax       float64
	MaxChargeCurrentA    float64
	MaxDischargeCurrentA float64
	// WindowS is the battery window the limits are stated for: the SoC
	// headroom left is spread over it.
	WindowS float64
	// MaxVoltageV and MinVoltageV bound the terminal voltage (±Inf for none).
	MaxVoltageV, MinVoltageV float64
}

// LimitsFromSetup takes the limits from the vehicle's pack data, with no
// terminal-voltage window.
func LimitsFromSetup(s Setup) PackLimits {
	return PackLimits{
		CapacityAs: s.CapacityAh * 3600, SocMin: s.SocMin, SocMax: s.SocMax,
		MaxChargeCurrentA: s.MaxChargeCurrentA, MaxDischargeCurrentA: s.MaxDischargeCurrentA,
		WindowS: s.DtS, MaxVoltageV: inf, MinVoltageV: -inf,
	}
}

var inf = math.Inf(1)

// currentCeilings is the highest discharge and charge current (both >= 0)
// a source eEff behind rEff may carry: the current limits and the
// terminal-voltage window.
func (l PackLimits) currentCeilings(eEff, rEff float64) (dis, chg float64) {
	if l.MinVoltageV == -inf && l.MaxVoltageV == inf {
		return l.MaxDischargeCurrentA, l.MaxChargeCurrentA
	}
	dis = min(l.MaxDischargeCurrentA, max((eEff-l.MinVoltageV)/rEff, 0))
	chg = min(l.MaxChargeCurrentA, max((l.MaxVoltageV-eEff)/rEff, 0))
	return dis, chg
}

// CurrentForPower is the current (+ discharge) a source eEff behind rEff
// carries to deliver pW at its terminals over dtS, solving
// P = (E − R·I)·I for the smaller root (the peak-power current when pW is
// beyond the peak), clipped to the current limits and voltage window, to
// no discharge at SocMin and no charge at SocMax, and to the SoC headroom
// left in this step.
func CurrentForPower(pW, eEff, rEff, soc, dtS float64, l PackLimits) float64 {
	disc := eEff*eEff - 4*rEff*pW
	var i float64
	if disc < 0 {
		i = eEff / (2 * rEff)
	} else {
		i = 2 * pW / (eEff + math.Sqrt(disc))
	}
	disA, chgA := l.currentCeilings(eEff, rEff)
	i = max(-chgA, min(i, disA))
	if soc <= l.SocMin && i > 0 {
		i = 0
	}
	if soc >= l.SocMax && i < 0 {
		i = 0
	}
	if i > 0 {
		i = min(i, (soc-l.SocMin)*l.CapacityAs/dtS)
	} else if i < 0 {
		i = max(i, (soc-l.SocMax)*l.CapacityAs/dtS)
	}
	return i
}

// PowerLimits is the power (both >= 0) the pack can deliver and accept at
// its terminals over the next window, under the same limits
// CurrentForPower applies, so a demand within them is met in full.
func PowerLimits(eEff, rEff, soc float64, l PackLimits) Limits {
	headDis := max((soc-l.SocMin)*l.CapacityAs/l.WindowS, 0)
	headChg := max((l.SocMax-soc)*l.CapacityAs/l.WindowS, 0)
	disA, chgA := l.currentCeilings(eEff, rEff)
	id := min(min(disA, eEff/(2*rEff)), headDis)
	ic := min(chgA, headChg)
	var out Limits
	if soc > l.SocMin {
		out.MaxDischargePowerW = (eEff - rEff*id) * id
	}
	if soc < l.SocMax {
		out.MaxChargePowerW = (eEff + rEff*ic) * ic
	}
	return out
}
