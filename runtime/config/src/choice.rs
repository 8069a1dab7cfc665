//! Model and mode choices (`battery.model`, `route.mode`, ...) as enums:
//! the YAML spelling is parsed once at load, so the rest of the program
//! matches on variants instead of comparing strings. Declared with
//! [`choice!`], which keeps each variant next to its one accepted spelling.

use crate::yaml::{Node, Value};

/// The spelling a choice field was given, as a message quotes it: a bare
/// number (`model: 2024`) reads as its text, as for any string field.
pub(crate) fn choice_text(node: &Node) -> Option<String> {
    match &node.value {
        Value::Str { text, .. } => Some(text.clone()),
        Value::Number(x) => Some(format!("{x}")),
        _ => None,
    }
}

/// Reads a choice: `Err` says what was expected and what was found, in
/// the words a string field with a `Check::OneOf` uses.
pub(crate) fn parse_choice<T>(node: &Node, spellings: &[&str], parse: fn(&str) -> Option<T>) -> Result<T, String> {
    match choice_text(node) {
        Some(text) => parse(&text).ok_or_else(|| format!("expected one of {}, found \"{}\"", crate::schema::quote_list(spellings), crate::diag::excerpt(&text))),
        None => Err(format!("expected a string, found {}", crate::schema::found(node))),
    }
}

/// Declares a choice enum with its YAML spellings, `FieldType`, `Display`,
/// `Serialize` (as its spelling) and `Deref<Target = str>`, so code that
/// prints or records the spelling keeps working unchanged.
#[macro_export]
macro_rules! choice {
    ($(#[$meta:meta])* pub enum $E:ident { $($(#[$vmeta:meta])* $V:ident = $s:literal),+ $(,)? }) => {
        $(#[$meta])*
        #[derive(Debug, Clone, Copy, PartialEq, Eq, Hash)]
        pub enum $E { $($(#[$vmeta])* $V),+ }

        impl $E {
            /// Every accepted spelling, in declaration order.
            pub const SPELLINGS: &'static [&'static str] = &[$($s),+];

            pub fn as_str(self) -> &'static str {
                match self { $($E::$V => $s),+ }
            }

            pub fn parse(text: &str) -> Option<Self> {
                match text { $($s => Some($E::$V),)+ _ => None }
            }
        }

        impl std::fmt::Display for $E {
            fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
                f.write_str(self.as_str())
            }
        }

        impl std::ops::Deref for $E {
            type Target = str;
            fn deref(&self) -> &str {
                self.as_str()
            }
        }

        impl serde::Serialize for $E {
            fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
                s.serialize_str(self.as_str())
            }
        }

        impl $crate::schema::FieldType for $E {
            fn schema_type() -> serde_json::Value {
                serde_json::json!("string")
            }
            fn from_node(node: &$crate::yaml::Node) -> Result<Self, String> {
                $crate::choice::parse_choice(node, Self::SPELLINGS, Self::parse)
            }
            fn check(&self, _: $crate::schema::Check) -> Result<(), String> {
                Ok(())
            }
            fn to_json(&self) -> serde_json::Value {
                serde_json::json!(self.as_str())
            }
            fn placeholder() -> Self {
                [$($E::$V),+][0]
            }
        }
    };
}

choice! {
    /// `vehicle.powertrain`.
    pub enum Powertrain { Bev = "bev" }
}

choice! {
    /// `battery.model`: which model fills the battery slot.
    pub enum BatteryKind { Rint = "rint", Ecm2Rc = "ecm_2rc", Wasm = "wasm", External = "external" }
}

choice! {
    /// `motor.model`: which model fills the traction-motor slot.
    pub enum MotorKind { Analytical = "analytical", EfficiencyMap = "efficiency_map", Wasm = "wasm" }
}

choice! {
    /// `tyre.model`.
    pub enum TyreKind { RollingResistance = "rolling_resistance" }
}

choice! {
    /// `road_load.model`: how aero and rolling forces are computed.
    pub enum RoadLoadKind { SteadyState = "steady_state", Coastdown = "coastdown" }
}

choice! {
    /// `hvac.model`: which model fills the HVAC slot.
    pub enum HvacKind { CabinLoad = "cabin_load", Wasm = "wasm", External = "external", HeatPump = "heat_pump" }
}

choice! {
    /// `route.mode`: what the vehicle drives.
    pub enum RouteMode { Parametric = "parametric", DriveCycle = "drive_cycle" }
}

choice! {
    /// `charging.mode` of a testcase.
    pub enum ChargingMode { None = "none", Ac = "ac", Dc = "dc" }
}

choice! {
    /// `motor.regen_path`: how braking power reaches the battery.
    pub enum RegenPath { SingleFactor = "single_factor", Components = "components" }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::schema::FieldType;
    use crate::yaml::Pos;
    use serde_json::json;

    fn node(text: &str, quoted: bool) -> Node {
        Node { value: Value::Str { text: text.into(), quoted }, pos: Pos { line: 1, col: 1 } }
    }

    #[test]
    fn spellings_round_trip_and_unknown_ones_are_named() {
        for s in BatteryKind::SPELLINGS {
            let k = BatteryKind::from_node(&node(s, false)).unwrap();
            assert_eq!((k.as_str(), k.to_json()), (*s, json!(s)));
        }
        let e = BatteryKind::from_node(&node("ecm2rc", true)).unwrap_err();
        assert_eq!(e, "expected one of `rint`, `ecm_2rc`, `wasm`, `external`, found \"ecm2rc\"");
        assert_eq!(&*RouteMode::DriveCycle, "drive_cycle");
        assert_eq!(serde_json::to_value(ChargingMode::Ac).unwrap(), json!("ac"));
    }
}
