//! The register map turned into requests: write signals grouped into contiguous blocks, read
//! signals into spans, and the requests of one cycle (FC 23 read/write multiple where the
//! device allows it, otherwise writes then reads). Values go in and out through [`Frame`],
//! the buffers of one cycle, so a cycle allocates nothing.

use crate::codec::Fit;
use crate::device::{Access, Actuation, Device, Signal, Table};

/// Most registers one FC 3 / FC 4 / FC 23 read returns.
pub const MAX_READ_REGISTERS: u16 = 125;
/// Most registers one FC 23 writes (FC 16 allows 123).
pub const MAX_RW_WRITE_REGISTERS: u16 = 121;
/// Most registers one FC 16 writes.
pub const MAX_WRITE_REGISTERS: u16 = 123;
/// Most bits one FC 1 / FC 2 returns or FC 15 writes.
pub const MAX_BITS: u16 = 1968;
/// Unused registers a read span may cover between two signals before it is split.
const MAX_GAP: u16 = 8;

/// A contiguous block of registers (or bits) of one table.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Block {
    /// Table.
    pub table: Table,
    /// First address.
    pub address: u16,
    /// Registers or bits.
    pub count: u16,
}

impl Block {
    fn describe(&self) -> String {
        if self.count == 1 {
            format!("{} {}", self.table.name(), self.address)
        } else {
            format!(
                "{} {}..{}",
                self.table.name(),
                self.address,
                u32::from(self.address) + u32::from(self.count) - 1
            )
        }
    }
}

/// One request.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Op {
    /// Write block `w` (FC 16 for registers, FC 15 for coils).
    Write(usize),
    /// Read block `r` (FC 1, 2, 3 or 4).
    Read(usize),
    /// FC 23: write block `w`, then read block `r`, in one request.
    ReadWrite {
        /// The read block.
        r: usize,
        /// The write block.
        w: usize,
    },
}

/// Where a signal's raw value lives in the frame.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Slot {
    /// Block index (write blocks for write signals, read blocks for read signals).
    pub block: usize,
    /// Offset in the block.
    pub offset: usize,
}

/// The requests of a device's cycle.
#[derive(Debug, Clone)]
pub struct IoPlan {
    /// Blocks written.
    pub write_blocks: Vec<Block>,
    /// Blocks read.
    pub read_blocks: Vec<Block>,
    /// One cycle at the deadline (actuation `deadline`): writes and reads, combined by FC 23
    /// where allowed.
    pub exchange: Vec<Op>,
    /// The writes alone (actuation `immediate`, and the safe state).
    pub write_ops: Vec<Op>,
    /// The reads alone (actuation `immediate`, the first read at start).
    pub read_ops: Vec<Op>,
    /// Per write signal (file order), its slot in the write blocks.
    pub write_slots: Vec<Slot>,
    /// Per read signal (file order), its slot in the read blocks.
    pub read_slots: Vec<Slot>,
}

/// Groups signals of one access into blocks: contiguous for writes (a write must not touch
/// registers it does not own), with short gaps for reads.
fn blocks(signals: &[&Signal], gap: u16, max_regs: u16) -> (Vec<Block>, Vec<Slot>) {
    let mut order: Vec<usize> = (0..signals.len()).collect();
    order.sort_by_key(|&i| (signals[i].table, signals[i].address));
    let mut blocks: Vec<Block> = Vec::new();
    let mut slots = vec![
        Slot {
            block: 0,
            offset: 0
        };
        signals.len()
    ];
    for i in order {
        let s = signals[i];
        let end = u32::from(s.address) + u32::from(s.width());
        let limit = if s.table.is_bits() {
            MAX_BITS
        } else {
            max_regs
        };
        let joins = blocks.last().is_some_and(|b| {
            let b_end = u32::from(b.address) + u32::from(b.count);
            b.table == s.table
                && u32::from(s.address) <= b_end + u32::from(gap)
                && end - u32::from(b.address) <= u32::from(limit)
        });
        if !joins {
            blocks.push(Block {
                table: s.table,
                address: s.address,
                count: 0,
            });
        }
        let k = blocks.len() - 1;
        let b = &mut blocks[k];
        b.count = (end - u32::from(b.address)) as u16;
        slots[i] = Slot {
            block: k,
            offset: usize::from(s.address - b.address),
        };
    }
    (blocks, slots)
}

impl IoPlan {
    /// Plans the requests for `device`.
    pub fn new(device: &Device) -> IoPlan {
        let writes: Vec<&Signal> = device.writes().collect();
        let reads: Vec<&Signal> = device.reads().collect();
        let (write_blocks, write_slots) = blocks(&writes, 0, MAX_WRITE_REGISTERS);
        let (read_blocks, read_slots) = blocks(&reads, MAX_GAP, MAX_READ_REGISTERS);
        let write_ops: Vec<Op> = (0..write_blocks.len()).map(Op::Write).collect();
        let read_ops: Vec<Op> = (0..read_blocks.len()).map(Op::Read).collect();
        let mut exchange = Vec::new();
        // FC 23 takes one holding write block and one holding read block.
        let allowed =
            device.cycle.read_write_multiple && device.cycle.actuation == Actuation::Deadline;
        let pair = write_blocks
            .iter()
            .position(|b| b.table == Table::Holding && b.count <= MAX_RW_WRITE_REGISTERS)
            .zip(read_blocks.iter().position(|b| b.table == Table::Holding))
            .filter(|_| allowed);
        for w in 0..write_blocks.len() {
            match pair {
                Some((pw, pr)) if pw == w => exchange.push(Op::ReadWrite { r: pr, w }),
                _ => exchange.push(Op::Write(w)),
            }
        }
        for r in 0..read_blocks.len() {
            if pair.is_none_or(|(_, pr)| pr != r) {
                exchange.push(Op::Read(r));
            }
        }
        IoPlan {
            write_blocks,
            read_blocks,
            exchange,
            write_ops,
            read_ops,
            write_slots,
            read_slots,
        }
    }

    /// A fresh frame sized for this plan.
    pub fn frame(&self) -> Frame {
        Frame {
            write: self
                .write_blocks
                .iter()
                .map(|b| vec![0; usize::from(b.count)])
                .collect(),
            read: self
                .read_blocks
                .iter()
                .map(|b| vec![0; usize::from(b.count)])
                .collect(),
        }
    }

    /// One line per request, for the dry run and the docs.
    pub fn describe(&self, ops: &[Op]) -> Vec<String> {
        ops.iter()
            .map(|op| match *op {
                Op::Write(w) => {
                    let b = &self.write_blocks[w];
                    let fc = if b.table.is_bits() { "FC 15" } else { "FC 16" };
                    format!("{fc} write {}", b.describe())
                }
                Op::Read(r) => {
                    let b = &self.read_blocks[r];
                    let fc = match b.table {
                        Table::Coil => "FC 1",
                        Table::Discrete => "FC 2",
                        Table::Holding => "FC 3",
                        Table::Input => "FC 4",
                    };
                    format!("{fc} read {}", b.describe())
                }
                Op::ReadWrite { r, w } => format!(
                    "FC 23 write {}, read {}",
                    self.write_blocks[w].describe(),
                    self.read_blocks[r].describe()
                ),
            })
            .collect()
    }
}

/// The raw buffers of one cycle: one vector per block (bits as 0 / 1).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Frame {
    /// Write blocks.
    pub write: Vec<Vec<u16>>,
    /// Read blocks.
    pub read: Vec<Vec<u16>>,
}

/// What putting commands into a frame did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct Clamped {
    /// Commands outside their limits, clamped to them.
    pub to_limits: u32,
    /// Commands the raw type could not carry, saturated.
    pub saturated: u32,
}

impl Frame {
    /// Encodes the write signals' engineering `values` (file order of the write signals),
    /// clamping each to its limits.
    pub fn put(&mut self, plan: &IoPlan, writes: &[&Signal], values: &[f64]) -> Clamped {
        let mut clamped = Clamped::default();
        for ((s, slot), &v) in writes.iter().zip(&plan.write_slots).zip(values) {
            let mut v = v;
            if let Some([lo, hi]) = s.limits
                && !(lo..=hi).contains(&v)
            {
                v = if v.is_nan() {
                    s.safe.unwrap_or(lo)
                } else {
                    v.clamp(lo, hi)
                };
                clamped.to_limits += 1;
            }
            let regs = &mut self.write[slot.block][slot.offset..];
            if s.codec.encode(v, regs) == Fit::Saturated {
                clamped.saturated += 1;
            }
        }
        clamped
    }

    /// Decodes the read signals into `out` (file order of the read signals).
    pub fn get(&self, plan: &IoPlan, reads: &[&Signal], out: &mut [f64]) {
        for ((s, slot), o) in reads.iter().zip(&plan.read_slots).zip(out) {
            *o = s.codec.decode(&self.read[slot.block][slot.offset..]);
        }
    }
}

/// The first read signal whose value lies outside its limits: `name = value outside [lo, hi]`.
pub fn out_of_limits(reads: &[&Signal], values: &[f64]) -> Option<String> {
    reads.iter().zip(values).find_map(|(s, &v)| match s.limits {
        Some([lo, hi]) if !(lo..=hi).contains(&v) => {
            Some(format!("{} = {v} outside its limits [{lo}, {hi}]", s.name))
        }
        _ => None,
    })
}

/// The signals of `device` with `access`, in file order.
pub fn of(device: &Device, access: Access) -> Vec<&Signal> {
    device
        .signals
        .iter()
        .filter(|s| s.access == access)
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::path::Path;

    fn device(text: &str) -> Device {
        Device::parse(Path::new("d.toml"), text).expect("device")
    }

    const RIG: &str = r#"
[connection]
host = "127.0.0.1"
[[signal]]
name = "valve_command"
access = "write"
table = "holding"
address = 10
type = "i16"
safe = 0
[[signal]]
name = "brake"
access = "write"
table = "holding"
address = 11
safe = 1
[[signal]]
name = "adc_speed"
access = "read"
table = "holding"
address = 0
[[signal]]
name = "speed"
access = "read"
table = "holding"
address = 2
type = "f32"
[[signal]]
name = "pressure"
access = "read"
table = "input"
address = 0
type = "i32"
word_order = "cdab"
gain = 0.001
"#;

    #[test]
    fn one_fc23_per_cycle_where_the_device_allows_it() {
        let d = device(RIG);
        let plan = IoPlan::new(&d);
        assert_eq!(
            plan.describe(&plan.exchange),
            [
                "FC 23 write holding 10..11, read holding 0..3",
                "FC 4 read input 0..1"
            ]
        );
        assert_eq!(
            plan.describe(&plan.write_ops),
            ["FC 16 write holding 10..11"]
        );
        let d = device(&RIG.replace(
            "host = \"127.0.0.1\"",
            "host = \"127.0.0.1\"\n[cycle]\nread_write_multiple = false",
        ));
        let plan = IoPlan::new(&d);
        assert_eq!(
            plan.describe(&plan.exchange),
            [
                "FC 16 write holding 10..11",
                "FC 3 read holding 0..3",
                "FC 4 read input 0..1"
            ]
        );
    }

    #[test]
    fn writes_never_cover_registers_they_do_not_own() {
        let d = device(&RIG.replace("address = 11", "address = 13"));
        let plan = IoPlan::new(&d);
        assert_eq!(
            plan.describe(&plan.write_ops),
            ["FC 16 write holding 10", "FC 16 write holding 13"]
        );
    }

    #[test]
    fn values_go_through_the_frame() {
        let d = device(RIG);
        let plan = IoPlan::new(&d);
        let mut frame = plan.frame();
        let writes = of(&d, Access::Write);
        let reads = of(&d, Access::Read);
        let c = frame.put(&plan, &writes, &[-900.0, 1.0]);
        assert_eq!(c, Clamped::default());
        assert_eq!(frame.write[0], [(-900i16) as u16, 1]);
        frame.read[0] = vec![1234, 0, 0x3F80, 0];
        frame.read[1] = vec![0xFFFF, 0xFFFF]; // -1 in either word order
        let mut out = [0.0; 3];
        frame.get(&plan, &reads, &mut out);
        assert_eq!(out, [1234.0, 1.0, -0.001]);
        assert_eq!(out_of_limits(&reads, &out), None);
    }
}
