package abi

// arena hands out aligned blocks from chunks of memory that it reuses
// after reset: the results of one call live in one arena until the
// host's post-return, the host's argument memory in another until the
// call that reads it returns. Reuse keeps a step from feeding the GC.
type arena struct {
	chunks []chunk
	cur    int    // chunk being filled
	used   uint32 // bytes used in it
}

type chunk struct {
	base Ptr
	size uint32
}

const chunkBytes = 4096

func (a *arena) alloc(size, align uint32) Ptr {
	if size == 0 {
		return Ptr(align) // any aligned non-null address will do for no data
	}
	for ; a.cur < len(a.chunks); a.cur, a.used = a.cur+1, 0 {
		c := a.chunks[a.cur]
		start := alignUp(uint32(c.base)+a.used, align)
		if start+size <= uint32(c.base)+c.size {
			a.used = start + size - uint32(c.base)
			return Ptr(start)
		}
	}
	n := max(chunkBytes, size+align)
	a.chunks = append(a.chunks, chunk{newChunk(n), n})
	a.cur, a.used = len(a.chunks)-1, 0
	return a.alloc(size, align)
}

func (a *arena) reset() { a.cur, a.used = 0, 0 }

var results, args arena

// Alloc returns memory for a result; it stays valid until Release.
func Alloc(size, align uint32) Ptr { return results.alloc(size, align) }

// AllocFor is Alloc for n values of a layout.
func AllocFor(l Layout, n int) Ptr { return Alloc(l.Size*uint32(n), l.Align) }

// Release ends the previous call's results (the post-return functions
// and the start of every export call call it).
func Release() { results.reset() }

// EndCall drops the argument memory the host allocated for the call that
// is returning.
func EndCall() { args.reset() }

// Realloc is cabi_export_realloc: the host asks for memory to pass
// arguments in (strings and lists of params).
func Realloc(oldPtr Ptr, oldSize, align, newSize uint32) Ptr {
	p := args.alloc(newSize, align)
	if oldPtr != 0 && oldSize != 0 && newSize != 0 {
		n := min(oldSize, newSize)
		copy(Bytes(p, n), Bytes(oldPtr, n))
	}
	return p
}
