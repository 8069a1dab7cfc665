//go:build wasip1

package hvac

import "vehron.local/vehron/internal/abi"

// The core exports wit-component expects for the interface
// vehron:models/hvac@0.2.0, with the canonical ABI's flattened signatures
// (records of scalars become their fields, a bool or u32 an i32; every
// result goes through memory and the export returns its address).

//go:wasmexport vehron:models/hvac@0.2.0#describe
func wasmDescribe() uint32 { return uint32(describe()) }

//go:wasmexport vehron:models/hvac@0.2.0#init
func wasmInit(cabinInitK, setpointK, ambientK, dtS float64, paramsPtr, paramsLen uint32) uint32 {
	return uint32(callInit(Setup{cabinInitK, setpointK, ambientK, dtS}, abi.Ptr(paramsPtr), paramsLen))
}

//go:wasmexport vehron:models/hvac@0.2.0#step
func wasmStep(dtS, ambientK, cabinK, speed, solar float64, occupants uint32, setpointK float64) uint32 {
	return uint32(callStep(Input{dtS, ambientK, cabinK, speed, solar, occupants, setpointK}))
}

// The post-returns end the results' lifetime once the host has read them.

//go:wasmexport cabi_post_vehron:models/hvac@0.2.0#describe
func postDescribe(uint32) { abi.Release() }

//go:wasmexport cabi_post_vehron:models/hvac@0.2.0#init
func postInit(uint32) { abi.Release() }

//go:wasmexport cabi_post_vehron:models/hvac@0.2.0#step
func postStep(uint32) { abi.Release() }
