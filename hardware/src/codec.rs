//! Values on the wire: Modbus data types (bits, 16-bit and 32-bit registers in the four byte
//! orders), and the scaling between raw register values and engineering units
//! (`value = offset + gain * raw`).
//!
//! A 32-bit value with big-endian bytes `A B C D` (A most significant) occupies two registers;
//! the order names follow libmodbus (`modbus_get_float_abcd` ...):
//!
//! | order | register n | register n+1 | also called |
//! |---|---|---|---|
//! | `abcd` | `AB` | `CD` | big endian, high word first (the Modbus default) |
//! | `cdab` | `CD` | `AB` | word swap, low word first (many PLCs, mbpoll without `-B`) |
//! | `badc` | `BA` | `DC` | byte swap |
//! | `dcba` | `DC` | `BA` | little endian |

use serde::{Deserialize, Serialize};

/// The type of a signal's raw value.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum DataType {
    /// One bit (coil or discrete input).
    Bool,
    /// Unsigned 16-bit register.
    U16,
    /// Signed 16-bit register (two's complement).
    I16,
    /// Unsigned 32-bit, two registers.
    U32,
    /// Signed 32-bit, two registers.
    I32,
    /// IEEE 754 single precision, two registers.
    F32,
}

impl DataType {
    /// Registers (or bits) the type occupies.
    pub fn width(self) -> u16 {
        match self {
            DataType::Bool | DataType::U16 | DataType::I16 => 1,
            DataType::U32 | DataType::I32 | DataType::F32 => 2,
        }
    }

    /// The smallest and largest raw value.
    pub fn raw_range(self) -> (f64, f64) {
        match self {
            DataType::Bool => (0.0, 1.0),
            DataType::U16 => (0.0, f64::from(u16::MAX)),
            DataType::I16 => (f64::from(i16::MIN), f64::from(i16::MAX)),
            DataType::U32 => (0.0, f64::from(u32::MAX)),
            DataType::I32 => (f64::from(i32::MIN), f64::from(i32::MAX)),
            DataType::F32 => (-f64::from(f32::MAX), f64::from(f32::MAX)),
        }
    }

    /// Whether raw values are whole numbers.
    pub fn is_integer(self) -> bool {
        self != DataType::F32
    }
}

/// Byte order of a 32-bit value across two registers (see the module comment).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, Deserialize, Serialize)]
#[serde(rename_all = "lowercase")]
pub enum WordOrder {
    /// `AB CD`: big endian, high word first.
    #[default]
    Abcd,
    /// `BA DC`: bytes swapped in each word.
    Badc,
    /// `CD AB`: low word first.
    Cdab,
    /// `DC BA`: little endian.
    Dcba,
}

/// Splits a 32-bit pattern into two registers in `order`.
pub fn split32(bits: u32, order: WordOrder) -> [u16; 2] {
    let [a, b, c, d] = bits.to_be_bytes();
    let word = |hi: u8, lo: u8| (u16::from(hi) << 8) | u16::from(lo);
    match order {
        WordOrder::Abcd => [word(a, b), word(c, d)],
        WordOrder::Badc => [word(b, a), word(d, c)],
        WordOrder::Cdab => [word(c, d), word(a, b)],
        WordOrder::Dcba => [word(d, c), word(b, a)],
    }
}

/// Joins two registers in `order` into a 32-bit pattern.
pub fn join32(regs: [u16; 2], order: WordOrder) -> u32 {
    let [r0h, r0l] = regs[0].to_be_bytes();
    let [r1h, r1l] = regs[1].to_be_bytes();
    let [a, b, c, d] = match order {
        WordOrder::Abcd => [r0h, r0l, r1h, r1l],
        WordOrder::Badc => [r0l, r0h, r1l, r1h],
        WordOrder::Cdab => [r1h, r1l, r0h, r0l],
        WordOrder::Dcba => [r1l, r1h, r0l, r0h],
    };
    u32::from_be_bytes([a, b, c, d])
}

/// How one signal's value is carried: type, byte order and scaling.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Codec {
    /// Raw type.
    pub ty: DataType,
    /// Byte order of 32-bit types.
    pub order: WordOrder,
    /// Engineering units per raw count.
    pub gain: f64,
    /// Engineering value at raw 0.
    pub offset: f64,
}

/// What encoding a value did to make it fit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fit {
    /// The value was represented as closely as the type allows.
    Exact,
    /// The value lay outside the raw type's range and was saturated.
    Saturated,
}

impl Codec {
    /// The raw value (as f64) for engineering `value`: `(value - offset) / gain`, rounded to
    /// the nearest integer for integer types and saturated to the type's range.
    pub fn to_raw(&self, value: f64) -> (f64, Fit) {
        let mut raw = (value - self.offset) / self.gain;
        if self.ty == DataType::Bool {
            raw = if raw >= 0.5 { 1.0 } else { 0.0 };
        } else if self.ty.is_integer() {
            raw = raw.round();
        }
        let (lo, hi) = self.ty.raw_range();
        if raw.is_nan() {
            return (0.0, Fit::Saturated);
        }
        if raw < lo {
            (lo, Fit::Saturated)
        } else if raw > hi {
            (hi, Fit::Saturated)
        } else {
            (raw, Fit::Exact)
        }
    }

    /// The engineering value of a raw value.
    pub fn to_value(&self, raw: f64) -> f64 {
        if self.ty == DataType::Bool {
            raw
        } else {
            self.offset + self.gain * raw
        }
    }

    /// Encodes engineering `value` into `regs` (`width()` registers).
    pub fn encode(&self, value: f64, regs: &mut [u16]) -> Fit {
        let (raw, fit) = self.to_raw(value);
        self.encode_raw(raw, regs);
        fit
    }

    /// Writes an in-range raw value into `regs`.
    pub fn encode_raw(&self, raw: f64, regs: &mut [u16]) {
        match self.ty {
            DataType::Bool | DataType::U16 => regs[0] = raw as u16,
            DataType::I16 => regs[0] = (raw as i16) as u16,
            DataType::U32 => regs[..2].copy_from_slice(&split32(raw as u32, self.order)),
            DataType::I32 => regs[..2].copy_from_slice(&split32((raw as i32) as u32, self.order)),
            DataType::F32 => {
                regs[..2].copy_from_slice(&split32((raw as f32).to_bits(), self.order))
            }
        }
    }

    /// The raw value held in `regs`.
    pub fn decode_raw(&self, regs: &[u16]) -> f64 {
        match self.ty {
            DataType::Bool => f64::from(u16::from(regs[0] != 0)),
            DataType::U16 => f64::from(regs[0]),
            DataType::I16 => f64::from(regs[0] as i16),
            DataType::U32 => f64::from(join32([regs[0], regs[1]], self.order)),
            DataType::I32 => f64::from(join32([regs[0], regs[1]], self.order) as i32),
            DataType::F32 => f64::from(f32::from_bits(join32([regs[0], regs[1]], self.order))),
        }
    }

    /// The engineering value held in `regs`.
    pub fn decode(&self, regs: &[u16]) -> f64 {
        self.to_value(self.decode_raw(regs))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    const ORDERS: [WordOrder; 4] = [
        WordOrder::Abcd,
        WordOrder::Badc,
        WordOrder::Cdab,
        WordOrder::Dcba,
    ];

    #[test]
    fn the_four_orders_of_one_point_zero() {
        // 1.0f32 = 0x3F80_0000: bytes A = 3F, B = 80, C = 00, D = 00.
        let bits = 1.0f32.to_bits();
        assert_eq!(split32(bits, WordOrder::Abcd), [0x3F80, 0x0000]);
        assert_eq!(split32(bits, WordOrder::Badc), [0x803F, 0x0000]);
        assert_eq!(split32(bits, WordOrder::Cdab), [0x0000, 0x3F80]);
        assert_eq!(split32(bits, WordOrder::Dcba), [0x0000, 0x803F]);
        let bits = 0x1234_5678;
        assert_eq!(split32(bits, WordOrder::Abcd), [0x1234, 0x5678]);
        assert_eq!(split32(bits, WordOrder::Badc), [0x3412, 0x7856]);
        assert_eq!(split32(bits, WordOrder::Cdab), [0x5678, 0x1234]);
        assert_eq!(split32(bits, WordOrder::Dcba), [0x7856, 0x3412]);
        for order in ORDERS {
            assert_eq!(join32(split32(bits, order), order), bits, "{order:?}");
        }
    }

    #[test]
    fn every_type_and_order_round_trips_with_scaling() {
        let cases: [(DataType, &[f64]); 5] = [
            (DataType::U16, &[0.0, 1.0, 800.0, 65535.0]),
            (
                DataType::I16,
                &[-32768.0, -4095.0, -1.0, 0.0, 4095.0, 32767.0],
            ),
            (DataType::U32, &[0.0, 65536.0, 4_294_967_295.0]),
            (
                DataType::I32,
                &[-2_147_483_648.0, -70000.0, 0.0, 2_147_483_647.0],
            ),
            (DataType::F32, &[-1.5e30, -0.25, 0.0, 3.5, 1.0e-30]),
        ];
        for (ty, raws) in cases {
            for order in ORDERS {
                for (gain, offset) in [(1.0, 0.0), (0.1, -50.0), (-2.5, 1000.0)] {
                    let codec = Codec {
                        ty,
                        order,
                        gain,
                        offset,
                    };
                    for &raw in raws {
                        let value = codec.to_value(raw);
                        let mut regs = [0u16; 2];
                        assert_eq!(codec.encode(value, &mut regs), Fit::Exact);
                        let back = codec.decode_raw(&regs);
                        let tol = if ty == DataType::F32 {
                            (raw.abs() + (offset / gain).abs()) * 1e-6
                        } else {
                            0.0
                        };
                        assert!(
                            (back - raw).abs() <= tol,
                            "{ty:?} {order:?} gain {gain}: {raw} -> {value} -> {regs:?} -> {back}"
                        );
                    }
                }
            }
        }
    }

    #[test]
    fn integers_round_and_saturate() {
        let codec = Codec {
            ty: DataType::I16,
            order: WordOrder::Abcd,
            gain: 0.5,
            offset: 0.0,
        };
        let mut regs = [0u16; 1];
        assert_eq!(codec.encode(1.3, &mut regs), Fit::Exact);
        assert_eq!(regs[0], 3); // 2.6 rounds to 3
        assert_eq!(codec.encode(-1.0e9, &mut regs), Fit::Saturated);
        assert_eq!(regs[0] as i16, i16::MIN);
        assert_eq!(codec.encode(f64::NAN, &mut regs), Fit::Saturated);
        assert_eq!(regs[0], 0);
        let bits = Codec {
            ty: DataType::Bool,
            order: WordOrder::Abcd,
            gain: 1.0,
            offset: 0.0,
        };
        assert_eq!(bits.encode(1.0, &mut regs), Fit::Exact);
        assert_eq!(regs[0], 1);
        assert_eq!(bits.decode(&[7]), 1.0);
    }
}
