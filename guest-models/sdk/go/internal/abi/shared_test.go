package abi

import (
	"errors"
	"strings"
	"testing"

	"vehron.local/vehron"
)

// Independent readers at hard-coded offsets, so the tests do not reuse
// the layout tables they check.
func str(p Ptr) string { return LiftString(Ptr(Load32(p)), Load32(p+4)) }

func TestModelInfoIsLoweredAtTheCanonicalOffsets(t *testing.T) {
	info := vehron.ModelInfo{
		Name: "pack", Version: "1.2.3", Description: "a pack",
		Provenance: vehron.Provenance{Author: "me", License: "MIT", URL: "https://x"},
		Params: []vehron.ParamSpec{
			vehron.Scalar("r_ohm", "ohm", 0.05, "resistance"),
			vehron.TableParam("ocv", "V", []vehron.AxisSpec{{Name: "soc", Unit: "1"}, {Name: "t", Unit: "K"}}, true, "OCV map"),
		},
		Channels: []vehron.ChannelSpec{{Name: "drop", Unit: "V"}},
	}
	p := LowerModelInfo(info)
	if str(p) != "pack" || str(p+8) != "1.2.3" || str(p+16) != "a pack" {
		t.Fatal("name, version or description")
	}
	if str(p+24) != "me" || str(p+32) != "MIT" || Load8(p+40) != 1 || str(p+44) != "https://x" {
		t.Fatal("provenance")
	}
	params, n := Ptr(Load32(p+52)), Load32(p+56)
	if n != 2 || params%8 != 0 {
		t.Fatalf("%d params at %d", n, params)
	}
	if str(params) != "r_ohm" || str(params+8) != "ohm" || Load8(params+16) != 0 ||
		LoadF64(params+24) != 0.05 || str(params+40) != "resistance" {
		t.Fatal("scalar param-spec")
	}
	tab := params + 48
	if str(tab) != "ocv" || Load8(tab+16) != 1 || Load8(tab+24+8) != 1 || str(tab+40) != "OCV map" {
		t.Fatal("table param-spec")
	}
	axes, nAxes := Ptr(Load32(tab+24)), Load32(tab+28)
	if nAxes != 2 || str(axes) != "soc" || str(axes+8) != "1" || str(axes+16) != "t" || str(axes+24) != "K" {
		t.Fatal("axis-specs")
	}
	ch, nCh := Ptr(Load32(p+60)), Load32(p+64)
	if nCh != 1 || str(ch) != "drop" || str(ch+8) != "V" {
		t.Fatal("channels")
	}
	// No URL is sent as none.
	info.Provenance.URL = ""
	if Load8(LowerModelInfo(info)+40) != 0 {
		t.Fatal("empty url must be none")
	}
}

// putString writes s as host argument memory and its (ptr, len) at p.
func putString(p Ptr, s string) {
	data := Realloc(0, 0, 1, uint32(len(s)))
	copy(Bytes(data, uint32(len(s))), s)
	Store32(p, uint32(data))
	Store32(p+4, uint32(len(s)))
}

func putF64s(p Ptr, vs ...float64) {
	data := Realloc(0, 0, 8, uint32(8*len(vs)))
	for i, v := range vs {
		StoreF64(data+Ptr(8*i), v)
	}
	Store32(p, uint32(data))
	Store32(p+4, uint32(len(vs)))
}

func TestParamsAreLiftedFromTheCanonicalOffsets(t *testing.T) {
	list := Realloc(0, 0, 8, 2*32)
	putString(list, "k")
	Store8(list+8, 0)
	StoreF64(list+16, -2.5)
	tab := list + 32
	putString(tab, "map")
	Store8(tab+8, 1)
	axes := Realloc(0, 0, 4, 24)
	putString(axes, "soc")
	putString(axes+8, "1")
	putF64s(axes+16, 0, 1)
	Store32(tab+16, uint32(axes))
	Store32(tab+20, 1)
	putF64s(tab+24, 3, 4)

	got := LiftParams(list, 2)
	EndCall()
	if len(got) != 2 || got[0].Name != "k" || got[0].Scalar != -2.5 || got[0].Table != nil {
		t.Fatalf("%+v", got)
	}
	tb := got[1].Table
	if got[1].Name != "map" || tb == nil || len(tb.Axes) != 1 || tb.Axes[0].Name != "soc" ||
		tb.Axes[0].Unit != "1" || len(tb.Axes[0].Points) != 2 || tb.Values[1] != 4 {
		t.Fatalf("%+v", got[1])
	}
	if v := tb.At(0.25); v != 3.25 {
		t.Fatalf("lifted table reads %v", v)
	}
}

func TestResultsAndTheArena(t *testing.T) {
	ok := LowerUnitResult(nil)
	if Load8(ok) != 0 {
		t.Fatal("ok tag")
	}
	bad := LowerUnitResult(errors.New("no good"))
	if Load8(bad) != 1 || str(bad+4) != "no good" {
		t.Fatal("err case")
	}
	// Blocks are aligned and do not overlap, also past a chunk's end.
	Release()
	prev := Ptr(0)
	for _, size := range []uint32{3, 8, 5000, 1, 16} {
		p := Alloc(size, 8)
		if p%8 != 0 || p < prev {
			t.Fatalf("block %d at %d after %d", size, p, prev)
		}
		prev = p + Ptr(size)
	}
	// After a release the memory is reused rather than grown.
	Release()
	before := len(Memory)
	for range 100 {
		Release()
		Alloc(100, 8)
	}
	if len(Memory) != before {
		t.Fatalf("memory grew from %d to %d", before, len(Memory))
	}
	// Realloc keeps the old contents.
	p := Realloc(0, 0, 1, 4)
	copy(Bytes(p, 4), "abcd")
	q := Realloc(p, 4, 1, 6)
	if string(Bytes(q, 4)) != "abcd" {
		t.Fatal("realloc lost the data")
	}
	EndCall()
}

func TestGuardTurnsAPanicIntoAnError(t *testing.T) {
	err := Guard(func() error { panic("boom") })
	if err == nil || !strings.Contains(err.Error(), "boom") {
		t.Fatalf("%v", err)
	}
	if err := Guard(func() error { return nil }); err != nil {
		t.Fatal(err)
	}
}
