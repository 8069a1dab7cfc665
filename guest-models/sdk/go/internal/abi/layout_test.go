package abi

import (
	"slices"
	"testing"
)

// The expected numbers are worked out by hand from the canonical ABI's
// rules (wasm32: string and list are (i32 ptr, i32 len); a variant's
// payload sits after a u8 discriminant at the payload's alignment), so a
// slip in Record or Variant shows up here rather than as garbage in the
// host.
func TestSharedTypeLayouts(t *testing.T) {
	cases := []struct {
		name    string
		got     Layout
		size    uint32
		align   uint32
		offsets []uint32
		gotOffs []uint32
	}{
		{"option<string>", OptString, 12, 4, []uint32{4}, []uint32{OptStringPayload}},
		{"provenance", Provenance, 28, 4, []uint32{0, 8, 16}, ProvenanceOff},
		{"axis-spec", AxisSpec, 16, 4, []uint32{0, 8}, AxisSpecOff},
		{"table-spec", TableSpec, 12, 4, []uint32{0, 8}, TableSpecOff},
		{"param-kind", ParamKind, 24, 8, []uint32{8}, []uint32{ParamKindPayload}},
		{"param-spec", ParamSpec, 48, 8, []uint32{0, 8, 16, 40}, ParamSpecOff},
		{"channel-spec", ChannelSpec, 16, 4, []uint32{0, 8}, ChannelSpecOff},
		{"model-info", ModelInfo, 68, 4, []uint32{0, 8, 16, 24, 52, 60}, ModelInfoOff},
		{"table-axis", TableAxis, 24, 4, []uint32{0, 8, 16}, TableAxisOff},
		{"table", Table, 16, 4, []uint32{0, 8}, TableOff},
		{"param-value", ParamValue, 24, 8, []uint32{8}, []uint32{ParamValuePayload}},
		{"param", Param, 32, 8, []uint32{0, 8}, ParamOff},
		{"result<_, string>", ResultUnitString, 12, 4, []uint32{4}, []uint32{ResultUnitStringPayload}},
		{"option<f64>", OptF64, 16, 8, []uint32{8}, []uint32{OptF64Payload}},
	}
	for _, c := range cases {
		if c.got.Size != c.size || c.got.Align != c.align || !slices.Equal(c.gotOffs, c.offsets) {
			t.Errorf("%s: size %d align %d offsets %v, want %d %d %v",
				c.name, c.got.Size, c.got.Align, c.gotOffs, c.size, c.align, c.offsets)
		}
	}
}

func TestRecordAndVariantRules(t *testing.T) {
	// Padding before a stricter field and at the end.
	l, off := Record(U8, F64, U8)
	if l != (Layout{24, 8}) || !slices.Equal(off, []uint32{0, 8, 16}) {
		t.Fatalf("%v %v", l, off)
	}
	l, off = Record(U8, U8, U32)
	if l != (Layout{8, 4}) || !slices.Equal(off, []uint32{0, 1, 4}) {
		t.Fatalf("%v %v", l, off)
	}
	if l, off := Record(); l != (Layout{0, 1}) || len(off) != 0 {
		t.Fatalf("empty record %v", l)
	}
	// A variant of empty cases is its discriminant alone.
	if l, p := Variant(Empty, Empty); l != (Layout{1, 1}) || p != 1 {
		t.Fatalf("%v %d", l, p)
	}
	if l, p := Result(Empty, Empty); l != (Layout{1, 1}) || p != 1 {
		t.Fatalf("%v %d", l, p)
	}
}
