//! [`section!`](crate::section!) and its helpers: a config section's
//! struct, field descriptors, reader and resolved JSON, from one list of
//! fields (see [`crate::schema`] for the types and checks they use).

/// The default of a field: `required`, `derived` (computed from other
/// fields after loading, see `defaults.rs`) or `(expr)`.
#[macro_export]
macro_rules! field_default {
    (required) => {
        None
    };
    (derived) => {
        None
    };
    ($e:expr) => {
        Some(($e).into())
    };
}

/// Whether a field's default is `derived`.
#[macro_export]
macro_rules! field_is_derived {
    (derived) => {
        true
    };
    ($other:tt) => {
        false
    };
}

/// The JSON Schema type of a field: a derived one may also be `null`
/// (which asks for the derived value, as leaving the key out does).
#[macro_export]
macro_rules! field_schema_type {
    (derived, $ty:ty) => {
        <Option<$ty> as $crate::schema::FieldType>::schema_type()
    };
    ($other:tt, $ty:ty) => {
        <$ty as $crate::schema::FieldType>::schema_type()
    };
}

/// Reads one field. A `derived` field is a plain `f64` that reads as NaN
/// until the loader computes it, so a derived value that was never filled
/// shows as `null` in the resolved YAML (and fails the test that says so).
#[macro_export]
macro_rules! field_read {
    (derived, $view:expr, $d:expr, $ty:ty, $name:expr, $check:expr, $doc:expr) => {
        $view.field::<Option<$ty>>($d, $name, Some(None), $check, $doc).unwrap_or(f64::NAN)
    };
    ($default:tt, $view:expr, $d:expr, $ty:ty, $name:expr, $check:expr, $doc:expr) => {
        $view.field::<$ty>($d, $name, $crate::field_default!($default), $check, $doc)
    };
}

/// Declares a config section: the struct, its field descriptors, its
/// reader and its resolved (every default filled) JSON form.
#[macro_export]
macro_rules! section {
    (
        $(#[$meta:meta])*
        pub struct $S:ident {
            $( $(#[$fmeta:meta])* $field:ident : $ty:ty = $default:tt, $check:expr, $unit:literal, $doc:literal; )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq)]
        pub struct $S {
            $( $(#[$fmeta])* #[doc = $doc] pub $field: $ty, )*
        }

        impl $S {
            pub const KEYS: &'static [&'static str] = &[$(stringify!($field)),*];

            pub fn fields() -> Vec<$crate::schema::FieldSpec> {
                vec![$(
                    $crate::schema::FieldSpec {
                        name: stringify!($field),
                        schema_type: $crate::field_schema_type!($default, $ty),
                        unit: $unit,
                        doc: $doc,
                        check: $check,
                        default: {
                            let d: Option<$ty> = $crate::field_default!($default);
                            d.map(|v| $crate::schema::FieldType::to_json(&v))
                        },
                        derived: $crate::field_is_derived!($default),
                        schema_extra: <$ty as $crate::schema::FieldType>::schema_extra(),
                    }
                ),*]
            }

            /// Reads the declared fields; the caller finishes the view.
            pub fn read_fields(view: &mut $crate::schema::MapView<'_>, d: &mut $crate::diag::Diags) -> Self {
                Self {
                    $( $field: $crate::field_read!($default, view, d, $ty, stringify!($field), $check, $doc), )*
                }
            }

            pub fn to_json(&self) -> serde_json::Value {
                let mut m = serde_json::Map::new();
                $( m.insert(stringify!($field).into(), $crate::schema::FieldType::to_json(&self.$field)); )*
                serde_json::Value::Object(m)
            }
        }
    };
}
