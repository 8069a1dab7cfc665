package abi

import (
	"errors"

	"vehron.local/vehron"
)

// LiftString copies the string at (ptr, n) out of linear memory.
func LiftString(ptr Ptr, n uint32) string {
	if n == 0 {
		return ""
	}
	return string(Bytes(ptr, n))
}

// LowerString stores the (ptr, len) pair of a copy of s at p.
func LowerString(p Ptr, s string) {
	n := uint32(len(s))
	data := Alloc(n, 1)
	copy(Bytes(data, n), s)
	Store32(p, uint32(data))
	Store32(p+4, n)
}

// LowerF64s stores the (ptr, len) pair of a copy of vs at p.
func LowerF64s(p Ptr, vs []float64) {
	data := AllocFor(F64, len(vs))
	for i, v := range vs {
		StoreF64(data+Ptr(8*i), v)
	}
	Store32(p, uint32(data))
	Store32(p+4, uint32(len(vs)))
}

func liftF64s(p Ptr) []float64 {
	ptr, n := Ptr(Load32(p)), Load32(p+4)
	vs := make([]float64, n)
	for i := range vs {
		vs[i] = LoadF64(ptr + Ptr(8*i))
	}
	return vs
}

// LowerOptF64 stores an option<f64> at p.
func LowerOptF64(p Ptr, o vehron.OptionF64) {
	if !o.Valid {
		Store8(p, 0)
		return
	}
	Store8(p, 1)
	StoreF64(p+Ptr(OptF64Payload), o.Value)
}

func lowerOptString(p Ptr, s string) {
	if s == "" {
		Store8(p, 0)
		return
	}
	Store8(p, 1)
	LowerString(p+Ptr(OptStringPayload), s)
}

// LowerModelInfo stores a model-info and returns its address.
func LowerModelInfo(m vehron.ModelInfo) Ptr {
	ret := AllocFor(ModelInfo, 1)
	o := ModelInfoOff
	LowerString(ret+Ptr(o[0]), m.Name)
	LowerString(ret+Ptr(o[1]), m.Version)
	LowerString(ret+Ptr(o[2]), m.Description)
	prov := ret + Ptr(o[3])
	LowerString(prov+Ptr(ProvenanceOff[0]), m.Provenance.Author)
	LowerString(prov+Ptr(ProvenanceOff[1]), m.Provenance.License)
	lowerOptString(prov+Ptr(ProvenanceOff[2]), m.Provenance.URL)

	ps := AllocFor(ParamSpec, len(m.Params))
	for i, spec := range m.Params {
		b := ps + Ptr(ParamSpec.Size*uint32(i))
		LowerString(b+Ptr(ParamSpecOff[0]), spec.Name)
		LowerString(b+Ptr(ParamSpecOff[1]), spec.Unit)
		kind := b + Ptr(ParamSpecOff[2])
		payload := kind + Ptr(ParamKindPayload)
		if spec.Table == nil {
			Store8(kind, 0)
			StoreF64(payload, spec.Default)
		} else {
			Store8(kind, 1)
			axes := AllocFor(AxisSpec, len(spec.Table.Axes))
			for j, ax := range spec.Table.Axes {
				a := axes + Ptr(AxisSpec.Size*uint32(j))
				LowerString(a+Ptr(AxisSpecOff[0]), ax.Name)
				LowerString(a+Ptr(AxisSpecOff[1]), ax.Unit)
			}
			Store32(payload+Ptr(TableSpecOff[0]), uint32(axes))
			Store32(payload+Ptr(TableSpecOff[0])+4, uint32(len(spec.Table.Axes)))
			Store8(payload+Ptr(TableSpecOff[1]), boolByte(spec.Table.Required))
		}
		LowerString(b+Ptr(ParamSpecOff[3]), spec.Description)
	}
	Store32(ret+Ptr(o[4]), uint32(ps))
	Store32(ret+Ptr(o[4])+4, uint32(len(m.Params)))

	cs := AllocFor(ChannelSpec, len(m.Channels))
	for i, c := range m.Channels {
		b := cs + Ptr(ChannelSpec.Size*uint32(i))
		LowerString(b+Ptr(ChannelSpecOff[0]), c.Name)
		LowerString(b+Ptr(ChannelSpecOff[1]), c.Unit)
	}
	Store32(ret+Ptr(o[5]), uint32(cs))
	Store32(ret+Ptr(o[5])+4, uint32(len(m.Channels)))
	return ret
}

func boolByte(b bool) uint8 {
	if b {
		return 1
	}
	return 0
}

// LiftParams copies the list<param> at (ptr, n) out of linear memory.
func LiftParams(ptr Ptr, n uint32) vehron.Params {
	params := make(vehron.Params, n)
	for i := range params {
		b := ptr + Ptr(Param.Size*uint32(i))
		name := b + Ptr(ParamOff[0])
		params[i].Name = LiftString(Ptr(Load32(name)), Load32(name+4))
		value := b + Ptr(ParamOff[1])
		payload := value + Ptr(ParamValuePayload)
		if Load8(value) == 0 {
			params[i].Scalar = LoadF64(payload)
			continue
		}
		axesAt := payload + Ptr(TableOff[0])
		axesPtr, nAxes := Ptr(Load32(axesAt)), Load32(axesAt+4)
		t := &vehron.Table{Axes: make([]vehron.TableAxis, nAxes), Values: liftF64s(payload + Ptr(TableOff[1]))}
		for j := range t.Axes {
			a := axesPtr + Ptr(TableAxis.Size*uint32(j))
			t.Axes[j] = vehron.TableAxis{
				Name:   LiftString(Ptr(Load32(a+Ptr(TableAxisOff[0]))), Load32(a+Ptr(TableAxisOff[0])+4)),
				Unit:   LiftString(Ptr(Load32(a+Ptr(TableAxisOff[1]))), Load32(a+Ptr(TableAxisOff[1])+4)),
				Points: liftF64s(a + Ptr(TableAxisOff[2])),
			}
		}
		params[i].Table = t
	}
	return params
}

// LowerErr stores the err case of a result whose payload is at offset
// payload and returns ret.
func LowerErr(ret Ptr, payload uint32, err error) Ptr {
	Store8(ret, 1)
	LowerString(ret+Ptr(payload), err.Error())
	return ret
}

// LowerUnitResult stores a result<_, string> and returns its address.
func LowerUnitResult(err error) Ptr {
	ret := AllocFor(ResultUnitString, 1)
	if err != nil {
		return LowerErr(ret, ResultUnitStringPayload, err)
	}
	Store8(ret, 0)
	return ret
}

// Guard runs one export call: it ends the previous call's results first
// and the host's argument memory last, and turns a panic in model code
// into an error (a trap would abort the whole run without a message).
func Guard(call func() error) (err error) {
	Release()
	defer EndCall()
	defer func() {
		if r := recover(); r != nil {
			err = errors.New("model panicked: " + panicText(r))
		}
	}()
	return call()
}

// panicText describes a recovered panic value without fmt (which would
// add about 600 kB to every component).
func panicText(r any) string {
	switch v := r.(type) {
	case string:
		return v
	case error:
		return v.Error()
	case interface{ String() string }:
		return v.String()
	default:
		return "a value that is neither a string nor an error"
	}
}
