//! The Modbus TCP client: tokio-modbus's client driven by a single-threaded runtime of its
//! own, so it blocks like tokio-modbus's `sync` client and runs on a plain thread (the link's
//! real-time thread). It differs from `sync::tcp::connect` only in opening the socket itself,
//! with TCP_NODELAY. A timeout bounds every request, and any failure drops the connection (a
//! late reply would otherwise be taken for the next request's); the next request reconnects.

use crate::device::{Device, Table};
use crate::map::{Frame, IoPlan, Op};
use std::net::{SocketAddr, ToSocketAddrs};
use std::time::Duration;
use tokio_modbus::client::{Context, Reader, Writer};
use tokio_modbus::{ExceptionCode, Slave};

/// Why a request failed.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum IoError {
    /// No reply within the request timeout.
    #[error("no reply within {0} ms")]
    Timeout(f64),
    /// The device answered with a Modbus exception.
    #[error("{request}: Modbus exception {code} ({name})")]
    Exception {
        /// The request.
        request: String,
        /// Exception code.
        code: u8,
        /// Its name.
        name: String,
    },
    /// The connection failed (refused, reset, closed).
    #[error("{0}")]
    Link(String),
    /// The reply did not match the request.
    #[error("bad reply: {0}")]
    Protocol(String),
}

impl IoError {
    /// Whether the connection must be re-established before the next request.
    pub fn breaks_link(&self) -> bool {
        !matches!(self, IoError::Exception { .. })
    }
}

/// Names of the standard exception codes.
pub fn exception_name(code: u8) -> &'static str {
    match code {
        1 => "illegal function",
        2 => "illegal data address",
        3 => "illegal data value",
        4 => "server device failure",
        5 => "acknowledge",
        6 => "server device busy",
        8 => "memory parity error",
        10 => "gateway path unavailable",
        11 => "gateway target device failed to respond",
        _ => "non-standard",
    }
}

/// A connection to one device, re-established on demand.
pub struct Client {
    addr: SocketAddr,
    text: String,
    unit_id: u8,
    connect_timeout: Duration,
    timeout: Duration,
    runtime: tokio::runtime::Runtime,
    ctx: Option<Context>,
    /// Connections made (the first included).
    pub connects: u64,
}

impl std::fmt::Debug for Client {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Client")
            .field("addr", &self.text)
            .field("connected", &self.ctx.is_some())
            .finish()
    }
}

/// Resolves `host:port` to a socket address.
pub fn resolve(host: &str, port: u16) -> Result<SocketAddr, String> {
    (host, port)
        .to_socket_addrs()
        .map_err(|e| format!("cannot resolve {host}: {e}"))?
        .next()
        .ok_or_else(|| format!("{host} has no address"))
}

fn ms(d: Duration) -> f64 {
    d.as_secs_f64() * 1000.0
}

impl Client {
    /// A client for `device` (not connected yet); `timeout` is the per-request timeout.
    pub fn new(device: &Device, timeout: Duration) -> Result<Client, String> {
        let addr = resolve(&device.host, device.port)?;
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_io()
            .enable_time()
            .build()
            .map_err(|e| format!("cannot start the client's runtime: {e}"))?;
        Ok(Client {
            runtime,
            addr,
            text: device.address(),
            unit_id: device.unit_id,
            connect_timeout: Duration::from_secs_f64(device.connect_timeout),
            timeout,
            ctx: None,
            connects: 0,
        })
    }

    /// `host:port`.
    pub fn address(&self) -> &str {
        &self.text
    }

    /// The per-request timeout.
    pub fn timeout(&self) -> Duration {
        self.timeout
    }

    /// Sets the per-request timeout.
    pub fn set_timeout(&mut self, timeout: Duration) {
        self.timeout = timeout;
    }

    /// Whether a connection is open.
    pub fn is_connected(&self) -> bool {
        self.ctx.is_some()
    }

    /// Drops the connection (the next request reconnects).
    pub fn disconnect(&mut self) {
        self.ctx = None;
    }

    /// Connects if not connected, waiting at most `limit` (or the connect timeout).
    pub fn connect(&mut self, limit: Option<Duration>) -> Result<(), IoError> {
        if self.ctx.is_some() {
            return Ok(());
        }
        let t = limit.map_or(self.connect_timeout, |l| l.min(self.connect_timeout));
        let t = t.max(Duration::from_millis(1));
        let addr = self.addr;
        let stream = self.runtime.block_on(async move {
            tokio::time::timeout(t, tokio::net::TcpStream::connect(addr)).await
        });
        match stream {
            Ok(Ok(stream)) => {
                // Requests and replies are small and answered at once: never hold one back.
                let _ = stream.set_nodelay(true);
                self.ctx = Some(tokio_modbus::client::tcp::attach_slave(
                    stream,
                    Slave(self.unit_id),
                ));
                self.connects += 1;
                Ok(())
            }
            Err(_) => Err(IoError::Link(format!(
                "connect to {} timed out after {} ms",
                self.text,
                ms(t)
            ))),
            Ok(Err(e)) => Err(IoError::Link(format!("connect to {}: {e}", self.text))),
        }
    }

    /// Runs one request on the connection (connecting first), bounded by the timeout.
    fn call<T, F>(&mut self, request: F) -> tokio_modbus::Result<T>
    where
        F: AsyncFnOnce(&mut Context) -> tokio_modbus::Result<T>,
    {
        if let Err(e) = self.connect(None) {
            return Err(tokio_modbus::Error::Transport(std::io::Error::new(
                std::io::ErrorKind::NotConnected,
                e.to_string(),
            )));
        }
        let ctx = self.ctx.as_mut().expect("connected");
        let timeout = self.timeout;
        self.runtime.block_on(async move {
            match tokio::time::timeout(timeout, request(ctx)).await {
                Ok(r) => r,
                Err(_) => Err(tokio_modbus::Error::Transport(std::io::Error::new(
                    std::io::ErrorKind::TimedOut,
                    "timed out",
                ))),
            }
        })
    }

    fn settle<T>(
        &mut self,
        request: impl FnOnce() -> String,
        result: tokio_modbus::Result<T>,
    ) -> Result<T, IoError> {
        let e = match result {
            Ok(Ok(v)) => return Ok(v),
            Ok(Err(code)) => {
                let code = u8::from(code);
                return Err(IoError::Exception {
                    request: request(),
                    code,
                    name: exception_name(code).into(),
                });
            }
            Err(tokio_modbus::Error::Transport(e)) if e.kind() == std::io::ErrorKind::TimedOut => {
                IoError::Timeout(ms(self.timeout))
            }
            Err(tokio_modbus::Error::Transport(e)) => IoError::Link(format!("{}: {e}", self.text)),
            Err(tokio_modbus::Error::Protocol(e)) => IoError::Protocol(e.to_string()),
        };
        self.ctx = None;
        Err(e)
    }

    /// Reads `count` registers (or bits, as 0 / 1) of `table` from `address` into `out`.
    pub fn read(
        &mut self,
        table: Table,
        address: u16,
        count: u16,
        out: &mut [u16],
    ) -> Result<(), IoError> {
        let request = || format!("read {} {address} x{count}", table.name());
        match table {
            Table::Holding | Table::Input => {
                let r = self.call(async |ctx: &mut Context| {
                    if table == Table::Holding {
                        ctx.read_holding_registers(address, count).await
                    } else {
                        ctx.read_input_registers(address, count).await
                    }
                });
                let words = self.settle(request, r)?;
                copy_words(&words, out).inspect_err(|_| self.ctx = None)
            }
            Table::Coil | Table::Discrete => {
                let r = self.call(async |ctx: &mut Context| {
                    if table == Table::Coil {
                        ctx.read_coils(address, count).await
                    } else {
                        ctx.read_discrete_inputs(address, count).await
                    }
                });
                let bits = self.settle(request, r)?;
                if bits.len() < usize::from(count) {
                    self.ctx = None;
                    return Err(IoError::Protocol(format!(
                        "asked for {count} bits, got {}",
                        bits.len()
                    )));
                }
                for (o, b) in out.iter_mut().zip(bits) {
                    *o = u16::from(b);
                }
                Ok(())
            }
        }
    }

    /// Writes `values` (registers, or bits as 0 / 1) to `table` from `address`.
    pub fn write(&mut self, table: Table, address: u16, values: &[u16]) -> Result<(), IoError> {
        let request = || format!("write {} {address} x{}", table.name(), values.len());
        match table {
            Table::Holding => {
                let r = self.call(async |ctx: &mut Context| {
                    ctx.write_multiple_registers(address, values).await
                });
                self.settle(request, r)
            }
            Table::Coil => {
                let bits: Vec<bool> = values.iter().map(|&v| v != 0).collect();
                let r = self
                    .call(async |ctx: &mut Context| ctx.write_multiple_coils(address, &bits).await);
                self.settle(request, r)
            }
            t => Err(IoError::Protocol(format!("{} is read-only", t.name()))),
        }
    }

    /// FC 23: writes `values` to holding registers at `write_address`, then reads `count` from
    /// `read_address` into `out`, in one request.
    pub fn read_write(
        &mut self,
        read_address: u16,
        count: u16,
        write_address: u16,
        values: &[u16],
        out: &mut [u16],
    ) -> Result<(), IoError> {
        let r = self.call(async |ctx: &mut Context| {
            ctx.read_write_multiple_registers(read_address, count, write_address, values)
                .await
        });
        let words = self.settle(
            || {
                format!(
                    "FC 23 read holding {read_address} x{count}, write holding {write_address} x{}",
                    values.len()
                )
            },
            r,
        )?;
        copy_words(&words, out).inspect_err(|_| self.ctx = None)
    }

    /// Runs the requests `ops` of `plan` on `frame`.
    pub fn run(&mut self, plan: &IoPlan, ops: &[Op], frame: &mut Frame) -> Result<(), IoError> {
        for op in ops {
            match *op {
                Op::Write(w) => {
                    let b = &plan.write_blocks[w];
                    self.write(b.table, b.address, &frame.write[w])?;
                }
                Op::Read(r) => {
                    let b = &plan.read_blocks[r];
                    self.read(b.table, b.address, b.count, &mut frame.read[r])?;
                }
                Op::ReadWrite { r, w } => {
                    let (rb, wb) = (&plan.read_blocks[r], &plan.write_blocks[w]);
                    self.read_write(
                        rb.address,
                        rb.count,
                        wb.address,
                        &frame.write[w],
                        &mut frame.read[r],
                    )?;
                }
            }
        }
        Ok(())
    }
}

fn copy_words(words: &[u16], out: &mut [u16]) -> Result<(), IoError> {
    if words.len() < out.len() {
        return Err(IoError::Protocol(format!(
            "asked for {} registers, got {}",
            out.len(),
            words.len()
        )));
    }
    out.copy_from_slice(&words[..out.len()]);
    Ok(())
}

/// The exception code a server answers with, as tokio-modbus spells it.
pub fn exception(code: u8) -> ExceptionCode {
    ExceptionCode::new(code)
}
