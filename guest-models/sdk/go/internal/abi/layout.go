// Package abi is the canonical-ABI glue shared by the world packages:
// the memory layout of every vehron:models@0.2.0 type, computed here by
// the canonical ABI's rules rather than written out by hand, and the
// lifting and lowering of the shared records. Only the files with the
// wasip1 build tag touch real linear memory; on the host the same code
// runs against a simulated memory so `go test` can check it.
package abi

// Layout is a type's size and alignment in linear memory.
type Layout struct {
	Size  uint32
	Align uint32
}

// The primitive and pointer-pair layouts on wasm32.
var (
	U8     = Layout{1, 1}
	Bool   = U8
	U32    = Layout{4, 4}
	F64    = Layout{8, 8}
	String = Layout{8, 4} // ptr, len
	List   = Layout{8, 4} // ptr, len
	Empty  = Layout{0, 1} // no payload (a result's `_`, an option's none)
)

func alignUp(x, a uint32) uint32 { return (x + a - 1) &^ (a - 1) }

// Record lays fields out in order, each at its own alignment; the record
// is aligned to its strictest field and padded to a multiple of it.
// It returns the layout and each field's offset.
func Record(fields ...Layout) (Layout, []uint32) {
	offsets := make([]uint32, len(fields))
	off, align := uint32(0), uint32(1)
	for i, f := range fields {
		off = alignUp(off, f.Align)
		offsets[i] = off
		off += f.Size
		align = max(align, f.Align)
	}
	return Layout{alignUp(off, align), align}, offsets
}

// Variant lays out a discriminant (u8 up to 256 cases, which is all
// vehron's types need) followed by the largest case, at the strictest
// case alignment. It returns the layout and the payload offset.
func Variant(cases ...Layout) (Layout, uint32) {
	if len(cases) > 256 {
		panic("abi: variants of more than 256 cases need a wider discriminant")
	}
	size, align := uint32(0), U8.Align
	for _, c := range cases {
		size = max(size, c.Size)
		align = max(align, c.Align)
	}
	payload := alignUp(U8.Size, align)
	return Layout{alignUp(payload+size, align), align}, payload
}

// Option is variant { none, some(T) }.
func Option(t Layout) (Layout, uint32) { return Variant(Empty, t) }

// Result is variant { ok(T), err(E) }; Empty stands for `_`.
func Result(ok, err Layout) (Layout, uint32) { return Variant(ok, err) }
