//! Parameter sets: a physics block's constants as a typed struct that the FMU also exposes,
//! one scalar variable per field, declared once with [`param_set!`](crate::param_set).

use model_description::{ScalarType, Variable};

/// A Rust type an FMU parameter can have, stored exactly in an `f64`.
pub trait ParamValue: Copy {
    /// Its FMI scalar type.
    const TYPE: ScalarType;
    /// The value as f64 (Boolean as 0/1).
    fn to_f64(self) -> f64;
    /// The value from f64 (already checked to be of this type).
    fn from_f64(x: f64) -> Self;
}

impl ParamValue for f64 {
    const TYPE: ScalarType = ScalarType::Float64;
    fn to_f64(self) -> f64 {
        self
    }
    fn from_f64(x: f64) -> Self {
        x
    }
}

impl ParamValue for i32 {
    const TYPE: ScalarType = ScalarType::Int32;
    fn to_f64(self) -> f64 {
        f64::from(self)
    }
    fn from_f64(x: f64) -> Self {
        x as i32
    }
}

impl ParamValue for bool {
    const TYPE: ScalarType = ScalarType::Boolean;
    fn to_f64(self) -> f64 {
        if self { 1.0 } else { 0.0 }
    }
    fn from_f64(x: f64) -> Self {
        x != 0.0
    }
}

/// Checks that parameter `name` is finite.
pub fn finite(name: &str, v: f64) -> Result<(), String> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(format!("parameter `{name}`: {v} is not finite"))
    }
}

/// Checks that parameter `name` is finite and greater than 0.
pub fn positive(name: &str, v: f64, unit: &str) -> Result<(), String> {
    finite(name, v)?;
    if v > 0.0 {
        Ok(())
    } else {
        Err(format!(
            "parameter `{name}`: {v} {unit} must be greater than 0"
        ))
    }
}

/// Checks that parameter `name` is finite and at least 0.
pub fn non_negative(name: &str, v: f64, unit: &str) -> Result<(), String> {
    finite(name, v)?;
    if v >= 0.0 {
        Ok(())
    } else {
        Err(format!("parameter `{name}`: {v} {unit} must be >= 0"))
    }
}

/// What the FMU says about one parameter.
#[derive(Debug, Clone, Copy)]
pub struct ParamInfo {
    /// Variable name (without the model's prefix).
    pub name: &'static str,
    /// FMI scalar type.
    pub ty: ScalarType,
    /// Unit name (empty: none).
    pub unit: &'static str,
    /// Smallest allowed value (may be -inf).
    pub min: f64,
    /// Largest allowed value (may be +inf).
    pub max: f64,
    /// One sentence: the field's doc comment.
    pub description: &'static str,
}

/// A typed set of parameters whose fields are FMU variables.
pub trait ParamSet: Default + Clone {
    /// One entry per field, in declaration order.
    const INFO: &'static [ParamInfo];
    /// Field `i` as f64.
    fn get(&self, i: usize) -> f64;
    /// Sets field `i` from f64.
    fn set(&mut self, i: usize, value: f64);

    /// The FMU variables of this set (fixed parameters, defaults as start values).
    fn variables(prefix: &str) -> Vec<Variable> {
        let defaults = Self::default();
        Self::INFO
            .iter()
            .enumerate()
            .map(|(i, p)| {
                Variable::parameter(p.name, p.ty, defaults.get(i))
                    .prefixed(prefix)
                    .describe(p.description.trim())
                    .unit(p.unit)
                    .range(p.min, p.max)
            })
            .collect()
    }

    /// The set from values in declaration order.
    fn from_values(values: &[f64]) -> Self {
        let mut set = Self::default();
        for (i, &v) in values.iter().enumerate().take(Self::INFO.len()) {
            set.set(i, v);
        }
        set
    }
}

/// Declares a parameter struct, its `Default` and its [`ParamSet`] from one list of fields.
///
/// ```ignore
/// param_set! {
///     /// Constants of the rotor.
///     pub struct RotorParams {
///         /// Rotor inertia.
///         inertia: f64 = 2.0e-4, "kg.m2", [0.0, f64::INFINITY];
///     }
/// }
/// ```
#[macro_export]
macro_rules! param_set {
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident {
            $(
                $(#[doc = $doc:literal])+
                $field:ident : $ty:ty = $default:expr, $unit:literal, [$min:expr, $max:expr];
            )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        $vis struct $name {
            $( $(#[doc = $doc])+ pub $field: $ty, )*
        }

        impl Default for $name {
            fn default() -> Self {
                $name { $( $field: $default, )* }
            }
        }

        impl $crate::params::ParamSet for $name {
            const INFO: &'static [$crate::params::ParamInfo] = &[
                $( $crate::params::ParamInfo {
                    name: stringify!($field),
                    ty: <$ty as $crate::params::ParamValue>::TYPE,
                    unit: $unit,
                    min: $min,
                    max: $max,
                    description: concat!($($doc),+),
                }, )*
            ];

            #[allow(unused_assignments)]
            fn get(&self, i: usize) -> f64 {
                let mut k = 0usize;
                $(
                    if i == k {
                        return $crate::params::ParamValue::to_f64(self.$field);
                    }
                    k += 1;
                )*
                f64::NAN
            }

            #[allow(unused_assignments)]
            fn set(&mut self, i: usize, value: f64) {
                let mut k = 0usize;
                $(
                    if i == k {
                        self.$field = <$ty as $crate::params::ParamValue>::from_f64(value);
                        return;
                    }
                    k += 1;
                )*
            }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    crate::param_set! {
        /// A test set.
        pub struct TestParams {
            /// Mass of the thing.
            mass: f64 = 2.5, "kg", [0.0, f64::INFINITY];
            /// Number of teeth.
            teeth: i32 = 12, "", [1.0, 100.0];
            /// Whether it is on.
            on: bool = false, "", [f64::NEG_INFINITY, f64::INFINITY];
        }
    }

    #[test]
    fn info_get_set_and_variables_agree() {
        let mut p = TestParams::default();
        assert_eq!(TestParams::INFO.len(), 3);
        assert_eq!(p.get(1), 12.0);
        p.set(1, 7.0);
        p.set(2, 1.0);
        assert_eq!((p.teeth, p.on), (7, true));
        let vars = TestParams::variables("gear.");
        assert_eq!(vars[0].name, "gear.mass");
        assert_eq!(vars[0].description, "Mass of the thing.");
        assert_eq!(vars[1].ty, ScalarType::Int32);
        assert_eq!(vars[1].min, Some(1.0));
        assert_eq!(TestParams::from_values(&[1.0, 3.0, 0.0]).teeth, 3);
    }
}
