//go:build wasip1 && !vehron_wit_v0_2

// Hand-written canonical-ABI glue for the world vehron:models/hvac-model@0.1.0
// (no third-party Go modules are available, so no wit-bindgen-go).
//
// Core signatures (canonical ABI, wasm32, MAX_FLAT_PARAMS 16, MAX_FLAT_RESULTS 1):
//
//	describe: ()                                      -> i32 (ptr to model-info)
//	init:     (f64 f64 f64 f64, i32 ptr, i32 len)     -> i32 (ptr to result<_, string>)
//	step:     (f64 f64 f64 f64 f64, i32, f64)         -> i32 (ptr to result<hvac-output, string>)
//	channels: ()                                      -> i32 (ptr to list<f64>)
//
// Memory layouts (offsets in bytes):
//
//	string            ptr@0 len@4                              size 8,  align 4
//	param-spec        name@0 unit@8 default-value@16 desc@24   size 32, align 8
//	channel-spec      name@0 unit@8                            size 16, align 4
//	model-info        name@0 version@8 description@16
//	                  params@24 channels@32                    size 40, align 4
//	param             name@0 value@8                           size 16, align 8
//	result<_,string>  tag@0 (u8) err@4                         size 12, align 4
//	result<hvac-output,string>
//	                  tag@0 (u8) ok: f64@8 f64@16 f64@24 / err@8 size 32, align 8
//	list<f64>         ptr@0 len@4                              size 8,  align 4
//
// Ownership: everything returned to the host lives in Go-allocated buffers
// kept reachable in `keep` until the next export call (the host copies the
// results out before it calls again, and Go's GC does not move objects), so
// no cabi_post_* functions are needed. Argument memory the host allocates
// through cabi_export_realloc is kept in `args` until the call that uses it
// returns. The realloc is exported as `cabi_export_realloc`, not
// `cabi_realloc`, so that the WASI adapter does not call into Go to allocate
// its own state before the Go runtime has been initialised.
package main

import "unsafe"

var (
	model Model
	keep  [][]byte // results of the current call
	args  [][]byte // argument memory allocated by the host for the next call
)

func addr(p uint32) unsafe.Pointer { return unsafe.Pointer(uintptr(p)) }

func ld32(p uint32) uint32      { return *(*uint32)(addr(p)) }
func ldf64(p uint32) float64    { return *(*float64)(addr(p)) }
func st8(p uint32, v uint8)     { *(*uint8)(addr(p)) = v }
func st32(p uint32, v uint32)   { *(*uint32)(addr(p)) = v }
func stf64(p uint32, v float64) { *(*float64)(addr(p)) = v }

// allocIn returns an aligned block of size bytes inside a fresh Go buffer
// that stays reachable through *list.
func allocIn(list *[][]byte, size, align uint32) uint32 {
	if size == 0 {
		return align // any aligned non-null pointer will do for empty data
	}
	buf := make([]byte, size+align)
	base := uint32(uintptr(unsafe.Pointer(&buf[0])))
	*list = append(*list, buf)
	return (base + align - 1) &^ (align - 1)
}

func alloc(size, align uint32) uint32 { return allocIn(&keep, size, align) }

// beginCall drops the previous call's results.
func beginCall() {
	clear(keep)
	keep = keep[:0]
}

// endCall drops the argument memory of the call that is returning.
func endCall() {
	clear(args)
	args = args[:0]
}

func liftString(ptr, n uint32) string {
	if n == 0 {
		return ""
	}
	return string(unsafe.Slice((*byte)(addr(ptr)), n)) // copies
}

// lowerString stores a string (ptr, len) pair at p.
func lowerString(p uint32, s string) {
	n := uint32(len(s))
	data := alloc(n, 1)
	if n > 0 {
		copy(unsafe.Slice((*byte)(addr(data)), n), s)
	}
	st32(p, data)
	st32(p+4, n)
}

//go:wasmexport cabi_export_realloc
func cabiExportRealloc(oldPtr, oldSize, align, newSize uint32) uint32 {
	p := allocIn(&args, newSize, align)
	if oldPtr != 0 && oldSize != 0 && newSize != 0 {
		copy(unsafe.Slice((*byte)(addr(p)), min(oldSize, newSize)),
			unsafe.Slice((*byte)(addr(oldPtr)), min(oldSize, newSize)))
	}
	return p
}

//go:wasmexport vehron:models/hvac@0.1.0#describe
func wasmDescribe() uint32 {
	beginCall()
	defer endCall()
	ret := alloc(40, 4)
	lowerString(ret+0, Name)
	lowerString(ret+8, Version)
	lowerString(ret+16, Description)

	ps := alloc(32*uint32(len(Params)), 8)
	for i, p := range Params {
		b := ps + 32*uint32(i)
		lowerString(b+0, p.Name)
		lowerString(b+8, p.Unit)
		stf64(b+16, p.Default)
		lowerString(b+24, p.Description)
	}
	st32(ret+24, ps)
	st32(ret+28, uint32(len(Params)))

	cs := alloc(16*uint32(len(Channels)), 4)
	for i, c := range Channels {
		b := cs + 16*uint32(i)
		lowerString(b+0, c.Name)
		lowerString(b+8, c.Unit)
	}
	st32(ret+32, cs)
	st32(ret+36, uint32(len(Channels)))
	return ret
}

//go:wasmexport vehron:models/hvac@0.1.0#init
func wasmInit(cabinTempInitK, setpointK, ambientTempK, dtS float64, paramsPtr, paramsLen uint32) uint32 {
	beginCall()
	defer endCall()
	params := make([]Param, paramsLen)
	for i := range params {
		b := paramsPtr + 16*uint32(i)
		params[i] = Param{Name: liftString(ld32(b), ld32(b+4)), Value: ldf64(b + 8)}
	}
	msg := model.Init(Setup{cabinTempInitK, setpointK, ambientTempK, dtS}, params)
	ret := alloc(12, 4)
	if msg == "" {
		st8(ret, 0)
	} else {
		st8(ret, 1)
		lowerString(ret+4, msg)
	}
	return ret
}

//go:wasmexport vehron:models/hvac@0.1.0#step
func wasmStep(dtS, ambientTempK, cabinTempK, speed, solar float64, occupants uint32, setpointK float64) uint32 {
	beginCall()
	defer endCall()
	out, msg := model.Step(Input{dtS, ambientTempK, cabinTempK, speed, solar, occupants, setpointK})
	ret := alloc(32, 8)
	if msg == "" {
		st8(ret, 0)
		stf64(ret+8, out.ElectricalPowerW)
		stf64(ret+16, out.ThermalPowerW)
		stf64(ret+24, out.CabinTempK)
	} else {
		st8(ret, 1)
		lowerString(ret+8, msg)
	}
	return ret
}

//go:wasmexport vehron:models/hvac@0.1.0#channels
func wasmChannels() uint32 {
	beginCall()
	defer endCall()
	vals := model.ChannelValues()
	ret := alloc(8, 4)
	data := alloc(8*uint32(len(vals)), 8)
	for i, v := range vals {
		stf64(data+8*uint32(i), v)
	}
	st32(ret, data)
	st32(ret+4, uint32(len(vals)))
	return ret
}
