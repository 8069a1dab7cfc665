//go:build wasip1

package abi

// The realloc the component's exports use to receive arguments. It is
// deliberately not named cabi_realloc: the WASI preview-1 adapter would
// take a function of that name to allocate its own state, before Go's
// runtime is initialised, and instantiation would crash.
//
//go:wasmexport cabi_export_realloc
func cabiExportRealloc(oldPtr, oldSize, align, newSize uint32) uint32 {
	return uint32(Realloc(Ptr(oldPtr), oldSize, align, newSize))
}
