//go:build wasip1

package motor

import "vehron.local/vehron/internal/abi"

// The core exports wit-component expects for the interface
// vehron:models/motor@0.2.0, with the canonical ABI's flattened
// signatures (records of scalars become their fields; every result goes
// through memory and the export returns its address).

//go:wasmexport vehron:models/motor@0.2.0#describe
func wasmDescribe() uint32 { return uint32(describe()) }

//go:wasmexport vehron:models/motor@0.2.0#init
func wasmInit(peakW, peakNm, maxSpeed, baseSpeed, regenW, regenNm, invEff, ambientK, dtS float64,
	paramsPtr, paramsLen uint32) uint32 {
	s := Setup{peakW, peakNm, maxSpeed, baseSpeed, regenW, regenNm, invEff, ambientK, dtS}
	return uint32(callInit(s, abi.Ptr(paramsPtr), paramsLen))
}

//go:wasmexport vehron:models/motor@0.2.0#step
func wasmStep(dtS, speed, torqueNm, busV, motorK, coolantK, ambientK float64) uint32 {
	return uint32(callStep(Input{dtS, speed, torqueNm, busV, motorK, coolantK, ambientK}))
}

// The post-returns end the results' lifetime once the host has read them.

//go:wasmexport cabi_post_vehron:models/motor@0.2.0#describe
func postDescribe(uint32) { abi.Release() }

//go:wasmexport cabi_post_vehron:models/motor@0.2.0#init
func postInit(uint32) { abi.Release() }

//go:wasmexport cabi_post_vehron:models/motor@0.2.0#step
func postStep(uint32) { abi.Release() }
