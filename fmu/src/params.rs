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
/// Scalar fields come first; an optional `arrays { ... }` block declares array fields, each
/// exposed as one scalar variable per element (FMI 2 has no arrays) named by the field and
/// the element's index as written, e.g. `medium_s @ [0 1 2]` -> `medium_s0`, `medium_s1`,
/// `medium_s2`. An array's single doc line is the elements' description with " <index>."
/// appended.
///
/// ```ignore
/// param_set! {
///     /// Constants of the rotor.
///     pub struct RotorParams {
///         /// Rotor inertia.
///         inertia: f64 = 2.0e-4, "kg.m2", [0.0, f64::INFINITY];
///     }
///     arrays {
///         /// Coefficient of q^-i of S, i =
///         s: [f64; 3] @ [0 1 2] = [1.0, 0.0, 0.0], "", [-1.0e3, 1.0e3];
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
        arrays {
            $(
                #[doc = $adoc:literal]
                $afield:ident : [$aty:ty; $alen:literal] @ [$($idx:literal)+] = $adefault:expr,
                    $aunit:literal, [$amin:expr, $amax:expr];
            )*
        }
    ) => {
        $(#[$meta])*
        #[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
        $vis struct $name {
            $( $(#[doc = $doc])+ pub $field: $ty, )*
            $( #[doc = $adoc] pub $afield: [$aty; $alen], )*
        }

        $(
            const _: () = assert!(
                [$(stringify!($idx)),+].len() == $alen,
                concat!("param_set!: `", stringify!($afield), "` lists another number of indices than its length")
            );
        )*

        impl Default for $name {
            fn default() -> Self {
                $name { $( $field: $default, )* $( $afield: $adefault, )* }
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
                $( $( $crate::params::ParamInfo {
                    name: concat!(stringify!($afield), stringify!($idx)),
                    ty: <$aty as $crate::params::ParamValue>::TYPE,
                    unit: $aunit,
                    min: $amin,
                    max: $amax,
                    description: concat!($adoc, " ", stringify!($idx), "."),
                }, )+ )*
            ];

            #[allow(unused_assignments, unused_comparisons)]
            fn get(&self, i: usize) -> f64 {
                let mut k = 0usize;
                $(
                    if i == k {
                        return $crate::params::ParamValue::to_f64(self.$field);
                    }
                    k += 1;
                )*
                $(
                    if i >= k && i < k + $alen {
                        return $crate::params::ParamValue::to_f64(self.$afield[i - k]);
                    }
                    k += $alen;
                )*
                f64::NAN
            }

            #[allow(unused_assignments, unused_comparisons)]
            fn set(&mut self, i: usize, value: f64) {
                let mut k = 0usize;
                $(
                    if i == k {
                        self.$field = <$ty as $crate::params::ParamValue>::from_f64(value);
                        return;
                    }
                    k += 1;
                )*
                $(
                    if i >= k && i < k + $alen {
                        self.$afield[i - k] = <$aty as $crate::params::ParamValue>::from_f64(value);
                        return;
                    }
                    k += $alen;
                )*
            }
        }
    };
    (
        $(#[$meta:meta])*
        $vis:vis struct $name:ident { $($body:tt)* }
    ) => {
        $crate::param_set! {
            $(#[$meta])*
            $vis struct $name { $($body)* }
            arrays {}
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
        arrays {
            /// Tooth height, tooth
            height: [f64; 2] @ [1 2] = [0.5, 0.75], "mm", [0.0, 10.0];
        }
    }

    #[test]
    fn info_get_set_and_variables_agree() {
        let mut p = TestParams::default();
        assert_eq!(TestParams::INFO.len(), 5);
        assert_eq!(TestParams::INFO[4].name, "height2");
        assert_eq!(TestParams::INFO[4].description, " Tooth height, tooth 2.");
        assert_eq!(p.get(4), 0.75);
        p.set(3, 2.0);
        assert_eq!(p.height, [2.0, 0.75]);
        assert!(p.get(5).is_nan());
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
        assert_eq!(
            TestParams::from_values(&[1.0, 3.0, 0.0, 4.0, 5.0]).height,
            [4.0, 5.0]
        );
    }
}
