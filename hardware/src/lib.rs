//! The hardware adapter's core, independent of the runner: the device file and its register
//! map, the codecs between registers and engineering units, the Modbus TCP client, the
//! real-time link (pacing, fault policy, safe state), the probe, and the Modbus server the
//! rig emulator puts in front of a simulated plant.
//!
//! Data flows one way: [`device`] (the file, checked) -> [`map`] (requests and buffers, with
//! [`codec`]) -> [`client`] (one device connection) -> [`link`] (the real-time thread, paced by
//! [`pacer`]). [`server`] is the other end of the wire, and [`probe`] times a device.

pub mod client;
pub mod codec;
pub mod device;
pub mod link;
pub mod map;
pub mod pacer;
pub mod probe;
pub mod server;
