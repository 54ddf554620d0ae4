//! The Modbus TCP server of the rig emulator: a register image laid out by a device file,
//! served by tokio-modbus on a thread of its own, with fault injection for tests (answer late,
//! stop answering, drop the connection, return exceptions), and the real-time loop that steps
//! a simulated plant behind it ([`emulate`]).

use crate::device::{Access, Device, Table};
use crate::pacer::{Pacer, RealtimeMode, Spread, now_ns, setup_thread};
use std::future::Future;
use std::io;
use std::net::SocketAddr;
use std::pin::Pin;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::{Arc, Mutex, MutexGuard};
use std::task::{Context, Poll};
use std::time::Duration;
use tokio::io::{AsyncRead, AsyncWrite, ReadBuf};
use tokio::net::TcpStream;
use tokio_modbus::server::tcp::Server as TcpServer;
use tokio_modbus::{ExceptionCode, Request, Response, SlaveRequest};

/// The four tables of a device's registers.
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Image {
    /// Coils.
    pub coils: Vec<u16>,
    /// Discrete inputs.
    pub discrete: Vec<u16>,
    /// Holding registers.
    pub holding: Vec<u16>,
    /// Input registers.
    pub input: Vec<u16>,
}

impl Image {
    /// An image large enough for every signal and configuration register of `device`, with
    /// the write signals at their safe values (a module powers up safe).
    pub fn for_device(device: &Device) -> Image {
        let mut image = Image::default();
        let mut grow = |table: Table, end: usize| {
            let t = image.table_mut(table);
            if t.len() < end {
                t.resize(end, 0);
            }
        };
        for s in &device.signals {
            grow(s.table, usize::from(s.address) + usize::from(s.width()));
        }
        if let Some(w) = &device.watchdog {
            for r in w.setup.iter().chain(&w.teardown) {
                grow(*r.table.get_ref(), usize::from(*r.address.get_ref()) + 1);
            }
        }
        for s in device.writes() {
            let a = usize::from(s.address);
            let codec = s.codec;
            codec.encode(s.safe.unwrap_or(0.0), &mut image.table_mut(s.table)[a..]);
        }
        image
    }

    /// A table.
    pub fn table(&self, table: Table) -> &Vec<u16> {
        match table {
            Table::Coil => &self.coils,
            Table::Discrete => &self.discrete,
            Table::Holding => &self.holding,
            Table::Input => &self.input,
        }
    }

    /// A table, to change.
    pub fn table_mut(&mut self, table: Table) -> &mut Vec<u16> {
        match table {
            Table::Coil => &mut self.coils,
            Table::Discrete => &mut self.discrete,
            Table::Holding => &mut self.holding,
            Table::Input => &mut self.input,
        }
    }

    fn range(&self, table: Table, address: u16, count: u16) -> Result<&[u16], ExceptionCode> {
        let (a, n) = (usize::from(address), usize::from(count));
        self.table(table)
            .get(a..a + n)
            .filter(|_| n > 0)
            .ok_or(ExceptionCode::IllegalDataAddress)
    }

    fn range_mut(
        &mut self,
        table: Table,
        address: u16,
        count: usize,
    ) -> Result<&mut [u16], ExceptionCode> {
        let a = usize::from(address);
        self.table_mut(table)
            .get_mut(a..a + count)
            .filter(|r| !r.is_empty())
            .ok_or(ExceptionCode::IllegalDataAddress)
    }
}

/// Faults the server injects, counted in requests (1 = the first request).
#[derive(Debug, Clone, Default, PartialEq, Eq)]
pub struct Injection {
    /// Answer every request after this many `delay` late.
    pub delay_after: Option<u64>,
    /// How late.
    pub delay: Duration,
    /// Stop answering after this many requests (the connection stays open).
    pub stop_after: Option<u64>,
    /// Close the connection on the request after this many.
    pub drop_after: Option<u64>,
    /// Answer with exception `exception_code` after this many.
    pub exception_after: Option<u64>,
    /// The exception code (default 4, server device failure).
    pub exception_code: u8,
}

/// A write the server received.
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Written {
    /// Table.
    pub table: Table,
    /// First address.
    pub address: u16,
    /// Raw values.
    pub values: Vec<u16>,
}

/// What the server and its clients share.
#[derive(Debug)]
pub struct Shared {
    image: Mutex<Image>,
    /// Requests received.
    pub requests: AtomicU64,
    injection: Injection,
    log_writes: bool,
}

impl Shared {
    /// The image, locked.
    pub fn image(&self) -> MutexGuard<'_, Image> {
        self.image.lock().unwrap_or_else(|e| e.into_inner())
    }

    fn answer(&self, request: Request<'static>) -> Result<Response, ExceptionCode> {
        let mut image = self.image();
        let mut wrote = None;
        let response = match request {
            Request::ReadCoils(a, n) => Response::ReadCoils(
                image
                    .range(Table::Coil, a, n)?
                    .iter()
                    .map(|&b| b != 0)
                    .collect(),
            ),
            Request::ReadDiscreteInputs(a, n) => Response::ReadDiscreteInputs(
                image
                    .range(Table::Discrete, a, n)?
                    .iter()
                    .map(|&b| b != 0)
                    .collect(),
            ),
            Request::ReadHoldingRegisters(a, n) => {
                Response::ReadHoldingRegisters(image.range(Table::Holding, a, n)?.to_vec())
            }
            Request::ReadInputRegisters(a, n) => {
                Response::ReadInputRegisters(image.range(Table::Input, a, n)?.to_vec())
            }
            Request::WriteSingleCoil(a, v) => {
                image.range_mut(Table::Coil, a, 1)?[0] = u16::from(v);
                wrote = Some((Table::Coil, a, vec![u16::from(v)]));
                Response::WriteSingleCoil(a, v)
            }
            Request::WriteMultipleCoils(a, bits) => {
                let t = image.range_mut(Table::Coil, a, bits.len())?;
                for (o, &b) in t.iter_mut().zip(bits.iter()) {
                    *o = u16::from(b);
                }
                wrote = Some((Table::Coil, a, t.to_vec()));
                Response::WriteMultipleCoils(a, bits.len() as u16)
            }
            Request::WriteSingleRegister(a, v) => {
                image.range_mut(Table::Holding, a, 1)?[0] = v;
                wrote = Some((Table::Holding, a, vec![v]));
                Response::WriteSingleRegister(a, v)
            }
            Request::WriteMultipleRegisters(a, words) => {
                image
                    .range_mut(Table::Holding, a, words.len())?
                    .copy_from_slice(&words);
                wrote = Some((Table::Holding, a, words.to_vec()));
                Response::WriteMultipleRegisters(a, words.len() as u16)
            }
            Request::ReadWriteMultipleRegisters(ra, n, wa, words) => {
                // The write happens before the read (Modbus application protocol, FC 23).
                image.range(Table::Holding, ra, n)?;
                image
                    .range_mut(Table::Holding, wa, words.len())?
                    .copy_from_slice(&words);
                wrote = Some((Table::Holding, wa, words.to_vec()));
                Response::ReadWriteMultipleRegisters(image.range(Table::Holding, ra, n)?.to_vec())
            }
            _ => return Err(ExceptionCode::IllegalFunction),
        };
        drop(image);
        if self.log_writes
            && let Some((table, address, values)) = wrote
        {
            // One line per write, for tests and for a user watching the emulator.
            println!(
                "write {} {address} {}",
                table.name(),
                values
                    .iter()
                    .map(u16::to_string)
                    .collect::<Vec<_>>()
                    .join(" ")
            );
        }
        Ok(response)
    }
}

type Answer = Pin<Box<dyn Future<Output = Result<Option<Response>, ExceptionCode>> + Send>>;

/// One connection's service.
struct Service {
    shared: Arc<Shared>,
    dropped: Arc<AtomicBool>,
}

impl tokio_modbus::server::Service for Service {
    type Request = SlaveRequest<'static>;
    type Response = Option<Response>;
    type Exception = ExceptionCode;
    type Future = Answer;

    fn call(&self, req: Self::Request) -> Self::Future {
        let shared = self.shared.clone();
        let n = shared.requests.fetch_add(1, Ordering::Relaxed) + 1;
        let inj = &shared.injection;
        let after = |limit: Option<u64>| limit.is_some_and(|l| n > l);
        if after(inj.stop_after) {
            return Box::pin(std::future::ready(Ok(None)));
        }
        if after(inj.drop_after) {
            self.dropped.store(true, Ordering::Relaxed);
            return Box::pin(std::future::ready(Ok(None)));
        }
        if after(inj.exception_after) {
            let code = ExceptionCode::new(inj.exception_code);
            return Box::pin(std::future::ready(Err(code)));
        }
        let delay = after(inj.delay_after).then_some(inj.delay);
        match delay {
            None => Box::pin(std::future::ready(shared.answer(req.request).map(Some))),
            Some(d) => Box::pin(async move {
                tokio::time::sleep(d).await;
                shared.answer(req.request).map(Some)
            }),
        }
    }
}

/// A TCP stream that fails once its connection is to be dropped (fault injection).
struct Conn {
    stream: TcpStream,
    dropped: Arc<AtomicBool>,
}

fn aborted() -> io::Error {
    io::Error::new(
        io::ErrorKind::ConnectionAborted,
        "dropped by fault injection",
    )
}

impl AsyncRead for Conn {
    fn poll_read(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &mut ReadBuf<'_>,
    ) -> Poll<io::Result<()>> {
        if self.dropped.load(Ordering::Relaxed) {
            return Poll::Ready(Err(aborted()));
        }
        Pin::new(&mut self.stream).poll_read(cx, buf)
    }
}

impl AsyncWrite for Conn {
    fn poll_write(
        mut self: Pin<&mut Self>,
        cx: &mut Context<'_>,
        buf: &[u8],
    ) -> Poll<io::Result<usize>> {
        if self.dropped.load(Ordering::Relaxed) {
            return Poll::Ready(Err(aborted()));
        }
        Pin::new(&mut self.stream).poll_write(cx, buf)
    }

    fn poll_flush(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_flush(cx)
    }

    fn poll_shutdown(mut self: Pin<&mut Self>, cx: &mut Context<'_>) -> Poll<io::Result<()>> {
        Pin::new(&mut self.stream).poll_shutdown(cx)
    }
}

/// A running server.
pub struct Server {
    /// The address it listens on.
    pub addr: SocketAddr,
    /// Image and counters.
    pub shared: Arc<Shared>,
    stop: Option<tokio::sync::oneshot::Sender<()>>,
    thread: Option<std::thread::JoinHandle<()>>,
}

impl std::fmt::Debug for Server {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Server").field("addr", &self.addr).finish()
    }
}

impl Server {
    /// Listens on `bind` (port 0: any free port) and serves `image` on a thread of its own.
    /// `log_writes` prints one line per write received on stdout.
    pub fn start(
        bind: SocketAddr,
        image: Image,
        injection: Injection,
        log_writes: bool,
    ) -> io::Result<Server> {
        let shared = Arc::new(Shared {
            image: Mutex::new(image),
            requests: AtomicU64::new(0),
            injection,
            log_writes,
        });
        let runtime = tokio::runtime::Builder::new_current_thread()
            .enable_io()
            .enable_time()
            .build()?;
        let std_listener = std::net::TcpListener::bind(bind)?;
        std_listener.set_nonblocking(true)?;
        let addr = std_listener.local_addr()?;
        let (stop, stopped) = tokio::sync::oneshot::channel::<()>();
        let state = shared.clone();
        let thread = std::thread::Builder::new()
            .name("airmotor-modbus-server".into())
            .spawn(move || {
                runtime.block_on(async move {
                    let Ok(listener) = tokio::net::TcpListener::from_std(std_listener) else {
                        return;
                    };
                    let server = TcpServer::new(listener);
                    let on_connected = |stream: TcpStream, _addr: SocketAddr| {
                        let state = state.clone();
                        async move {
                            let _ = stream.set_nodelay(true);
                            let dropped = Arc::new(AtomicBool::new(false));
                            let service = Service {
                                shared: state,
                                dropped: dropped.clone(),
                            };
                            Ok(Some((service, Conn { stream, dropped })))
                        }
                    };
                    let _ = server
                        .serve_until(&on_connected, |_err| {}, async move {
                            let _ = stopped.await;
                        })
                        .await;
                });
            })?;
        Ok(Server {
            addr,
            shared,
            stop: Some(stop),
            thread: Some(thread),
        })
    }
}

impl Drop for Server {
    fn drop(&mut self) {
        if let Some(stop) = self.stop.take() {
            let _ = stop.send(());
        }
        if let Some(t) = self.thread.take() {
            let _ = t.join();
        }
    }
}

/// A simulated plant behind the server: the device's write signals are its inputs, its read
/// signals its outputs (both in device-file order, engineering units).
pub trait Plant {
    /// The outputs at the start.
    fn outputs(&mut self, out: &mut [f64]) -> Result<(), String>;
    /// Advances from `t` by `h` with `inputs` held, then gives the outputs.
    fn step(&mut self, t: f64, h: f64, inputs: &[f64], out: &mut [f64]) -> Result<(), String>;
}

/// How the emulator's loop went.
#[derive(Debug, Clone, serde::Serialize)]
pub struct EmulatorReport {
    /// Scheduling of the loop.
    pub realtime: RealtimeMode,
    /// Plant steps taken.
    pub steps: u64,
    /// Slots missed (the plant was then stepped over the missed time at once).
    pub misses: u64,
    /// Wake-up lateness, us.
    pub lateness_us: Spread,
}

/// Steps `plant` every `step` seconds in real time behind `server` until `stop` is raised (or
/// for `duration` seconds): inputs decoded from the image, outputs encoded into it.
pub fn emulate(
    device: &Device,
    server: &Server,
    plant: &mut dyn Plant,
    step: f64,
    realtime: bool,
    duration: Option<f64>,
    stop: &AtomicBool,
) -> Result<EmulatorReport, String> {
    let mode = setup_thread(realtime);
    let writes: Vec<_> = device
        .signals
        .iter()
        .filter(|s| s.access == Access::Write)
        .collect();
    let reads: Vec<_> = device
        .signals
        .iter()
        .filter(|s| s.access == Access::Read)
        .collect();
    let mut inputs = vec![0.0; writes.len()];
    let mut outputs = vec![0.0; reads.len()];
    let put = |outputs: &[f64]| {
        let mut image = server.shared.image();
        for (s, &v) in reads.iter().zip(outputs) {
            let a = usize::from(s.address);
            s.codec.encode(v, &mut image.table_mut(s.table)[a..]);
        }
    };
    plant.outputs(&mut outputs)?;
    put(&outputs);
    let period_ns = (step * 1e9).round() as i64;
    let pacer = Pacer::new(now_ns(), period_ns);
    let last = duration.map(|d| (d / step).round() as u64);
    let mut lateness = Vec::new();
    let (mut k, mut steps, mut misses) = (0u64, 0u64, 0u64);
    while !stop.load(Ordering::Relaxed) && last.is_none_or(|l| k < l) {
        let next = pacer.next_free(k + 1, now_ns());
        misses += next - (k + 1);
        let wake = pacer.wait(next);
        lateness.push(wake.lateness_ns as f64 / 1e3);
        {
            let image = server.shared.image();
            for (s, v) in writes.iter().zip(inputs.iter_mut()) {
                let a = usize::from(s.address);
                *v = s.codec.decode(&image.table(s.table)[a..]);
            }
        }
        // Over a missed slot the plant steps the whole elapsed time: its clock stays the wall's.
        let h = (next - k) as f64 * step;
        plant.step(k as f64 * step, h, &inputs, &mut outputs)?;
        put(&outputs);
        steps += 1;
        k = next;
    }
    Ok(EmulatorReport {
        realtime: mode,
        steps,
        misses,
        lateness_us: Spread::of(&mut lateness),
    })
}
