//go:build !wasip1

package abi

import (
	"encoding/binary"
	"math"
)

// Ptr is an offset into Memory, a stand-in for linear memory that lets
// `go test` run the lifting and lowering on the host.
type Ptr uint32

// Memory is the simulated linear memory (little-endian, like wasm).
// Offsets below 8 are never handed out, so 0 stays a null pointer.
var Memory = make([]byte, 8)

func newChunk(n uint32) Ptr {
	base := Ptr(len(Memory))
	Memory = append(Memory, make([]byte, n)...)
	return base
}

func Bytes(p Ptr, n uint32) []byte { return Memory[p : p+Ptr(n) : p+Ptr(n)] }

func Load8(p Ptr) uint8         { return Memory[p] }
func Load32(p Ptr) uint32       { return binary.LittleEndian.Uint32(Memory[p:]) }
func LoadF64(p Ptr) float64     { return math.Float64frombits(binary.LittleEndian.Uint64(Memory[p:])) }
func Store8(p Ptr, v uint8)     { Memory[p] = v }
func Store32(p Ptr, v uint32)   { binary.LittleEndian.PutUint32(Memory[p:], v) }
func StoreF64(p Ptr, v float64) { binary.LittleEndian.PutUint64(Memory[p:], math.Float64bits(v)) }
