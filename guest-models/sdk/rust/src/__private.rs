//! What the export macros expand to: the bindings of the one enabled world
//! and the conversions between its records and the SDK's. Not part of the
//! API.

// One module per world, each generated only under its feature, so a
// component carries its own world's types and nothing else.
// `pub_export_macro` makes wit-bindgen put the world's full description
// (exports included) into the export macro's expansion, so it lands in the
// author's cdylib, which is what the componentiser reads.
#[cfg(feature = "battery")]
pub mod battery_bindings {
    wit_bindgen::generate!({
        path: "wit",
        world: "battery-model",
        pub_export_macro: true,
        export_macro_name: "export_world",
        default_bindings_module: "vehron_guest::__private::battery_bindings",
    });
}

#[cfg(feature = "hvac")]
pub mod hvac_bindings {
    wit_bindgen::generate!({
        path: "wit",
        world: "hvac-model",
        pub_export_macro: true,
        export_macro_name: "export_world",
        default_bindings_module: "vehron_guest::__private::hvac_bindings",
    });
}

#[cfg(feature = "motor")]
pub mod motor_bindings {
    wit_bindgen::generate!({
        path: "wit",
        world: "motor-model",
        pub_export_macro: true,
        export_macro_name: "export_world",
        default_bindings_module: "vehron_guest::__private::motor_bindings",
    });
}

/// The records shared by every world (`types`), converted once per world:
/// each world's bindings have their own copy of the generated types.
macro_rules! convert_types {
    ($module:ident, $bindings:ident) => {
        pub mod $module {
            use super::$bindings::vehron::models::types as wit;
            use crate::{ModelInfo, Param, ParamKind, ParamValue, TableAxis};

            pub fn model_info(info: ModelInfo) -> wit::ModelInfo {
                wit::ModelInfo {
                    name: info.name,
                    version: info.version,
                    description: info.description,
                    provenance: wit::Provenance { author: info.provenance.author, license: info.provenance.license, url: info.provenance.url },
                    params: info
                        .params
                        .into_iter()
                        .map(|p| wit::ParamSpec {
                            name: p.name,
                            unit: p.unit,
                            kind: match p.kind {
                                ParamKind::Scalar { default } => wit::ParamKind::Scalar(default),
                                ParamKind::Table { axes, required } => {
                                    wit::ParamKind::Table(wit::TableSpec { axes: axes.into_iter().map(|(name, unit)| wit::AxisSpec { name, unit }).collect(), required })
                                }
                            },
                            description: p.description,
                        })
                        .collect(),
                    channels: info.channels.into_iter().map(|c| wit::ChannelSpec { name: c.name, unit: c.unit }).collect(),
                }
            }

            pub fn params(given: Vec<wit::Param>) -> Vec<Param> {
                given
                    .into_iter()
                    .map(|p| Param {
                        name: p.name,
                        value: match p.value {
                            wit::ParamValue::Scalar(v) => ParamValue::Scalar(v),
                            wit::ParamValue::Table(t) => ParamValue::Table { axes: t.axes.into_iter().map(|a| TableAxis { name: a.name, unit: a.unit, points: a.points }).collect(), values: t.values },
                        },
                    })
                    .collect()
            }
        }
    };
}

#[cfg(feature = "battery")]
convert_types!(battery_types, battery_bindings);
#[cfg(feature = "hvac")]
convert_types!(hvac_types, hvac_bindings);
#[cfg(feature = "motor")]
convert_types!(motor_types, motor_bindings);

/// The message of a `step` before a successful `init` (the host never does
/// this; a test harness might).
pub const NOT_INITIALISED: &str = "step called before a successful init";

#[cfg(feature = "battery")]
pub use crate::battery::glue::{battery_init, battery_step};
#[cfg(feature = "hvac")]
pub use crate::hvac::glue::{hvac_init, hvac_step};
#[cfg(feature = "motor")]
pub use crate::motor::glue::{motor_init, motor_step};
