package abi

// The layouts of vehron:models/types@0.2.0, field offsets in WIT order.
var (
	OptString, OptStringPayload = Option(String)
	// provenance { author, license, url: option<string> }
	Provenance, ProvenanceOff = Record(String, String, OptString)
	// axis-spec { name, unit }
	AxisSpec, AxisSpecOff = Record(String, String)
	// table-spec { axes: list<axis-spec>, required: bool }
	TableSpec, TableSpecOff = Record(List, Bool)
	// param-kind { scalar(f64), table(table-spec) }
	ParamKind, ParamKindPayload = Variant(F64, TableSpec)
	// param-spec { name, unit, kind, description }
	ParamSpec, ParamSpecOff = Record(String, String, ParamKind, String)
	// channel-spec { name, unit }
	ChannelSpec, ChannelSpecOff = Record(String, String)
	// model-info { name, version, description, provenance, params, channels }
	ModelInfo, ModelInfoOff = Record(String, String, String, Provenance, List, List)
	// table-axis { name, unit, points: list<f64> }
	TableAxis, TableAxisOff = Record(String, String, List)
	// table { axes: list<table-axis>, values: list<f64> }
	Table, TableOff = Record(List, List)
	// param-value { scalar(f64), table(table) }
	ParamValue, ParamValuePayload = Variant(F64, Table)
	// param { name, value: param-value }
	Param, ParamOff = Record(String, ParamValue)
	// result<_, string>, what hvac and motor init return
	ResultUnitString, ResultUnitStringPayload = Result(Empty, String)
	OptF64, OptF64Payload                     = Option(F64)
)
