//go:build wasip1

package abi

import "unsafe"

// Ptr is an address in the module's linear memory.
type Ptr uint32

func at(p Ptr) unsafe.Pointer { return unsafe.Pointer(uintptr(p)) }

// Go's heap lives in linear memory and its GC does not move objects, so a
// Go buffer's address is a linear-memory address the host can use, as
// long as something keeps the buffer reachable: keep does.
var keep [][]byte

func newChunk(n uint32) Ptr {
	buf := make([]byte, n)
	keep = append(keep, buf)
	return Ptr(uintptr(unsafe.Pointer(&buf[0])))
}

// Bytes is the n bytes at p, without copying.
func Bytes(p Ptr, n uint32) []byte { return unsafe.Slice((*byte)(at(p)), n) }

func Load8(p Ptr) uint8         { return *(*uint8)(at(p)) }
func Load32(p Ptr) uint32       { return *(*uint32)(at(p)) }
func LoadF64(p Ptr) float64     { return *(*float64)(at(p)) }
func Store8(p Ptr, v uint8)     { *(*uint8)(at(p)) = v }
func Store32(p Ptr, v uint32)   { *(*uint32)(at(p)) = v }
func StoreF64(p Ptr, v float64) { *(*float64)(at(p)) = v }
