//! The one CSV reader (identification data, `airmotor predict`, simulation input files and
//! scenario tables): CSV as users have it.
//!
//! - A header row of names, then data rows; `,` separates fields. Fields may be quoted (`"a, b"`,
//!   `""` for a quote inside, line breaks inside); spaces and tabs around a field are dropped.
//!   A UTF-8 byte-order mark, CRLF line ends and blank lines are accepted.
//! - Only the columns asked for are parsed ([`Csv::read`]): the others may hold anything (text
//!   such as `split,train`), but every row must have as many fields as the header: a row with
//!   more or fewer is an error with its line.
//! - A value is read as f64 whatever it looks like (`1`, `1.0`, `1e3`, `"2"`; `true` / `false`
//!   as 1 / 0), so an integer column such as a binary PRBS never truncates anything downstream.
//!   An empty cell, a cell that is not a number and a non-finite one (`nan`, `inf`) are errors
//!   that name the line, the column and the text.
//!
//! Speed: the file is read in one piece and each wanted field parsed in place (`fast-float2`,
//! correctly rounded); a file without quote characters below its header is cut into chunks at
//! line ends and parsed on all cores. Results do not depend on the number of chunks.

use crate::util::names::did_you_mean;
use std::fs::File;
use std::io::{Read, Seek, SeekFrom};
use std::ops::Range;
use std::path::{Path, PathBuf};

/// Why a CSV file cannot be used.
#[derive(Debug, thiserror::Error)]
pub enum CsvError {
    /// The file could not be read.
    #[error("{path}: cannot read: {source}", path = .path.display())]
    Io {
        /// The file.
        path: PathBuf,
        /// What the system said.
        source: std::io::Error,
    },
    /// A line is wrong.
    #[error("{path}: line {line}: {message}", path = .path.display())]
    Line {
        /// The file.
        path: PathBuf,
        /// The line (1-based, counted in the file as it is).
        line: usize,
        /// What is wrong, and with which column.
        message: String,
    },
    /// The file as a whole does not fit (empty, no such column).
    #[error("{path}: {message}", path = .path.display())]
    File {
        /// The file.
        path: PathBuf,
        /// What is wrong.
        message: String,
    },
}

/// A CSV file opened for reading, its header parsed; [`Csv::read`] parses the columns asked
/// for. A small file is held in memory; a large one is read in blocks when its columns are
/// asked for.
#[derive(Debug)]
pub struct Csv {
    path: PathBuf,
    /// The whole file, or (when `file` is set) its first bytes, the header among them.
    bytes: Vec<u8>,
    /// A large file, streamed by [`Csv::read`], and its length.
    file: Option<(File, u64)>,
    /// Where the data rows start (after the header's line end).
    body: usize,
    /// The line the data rows start on.
    body_line: usize,
    /// The line of the header.
    header_line: usize,
    names: Vec<String>,
}

/// Below this many bytes of data rows the file is parsed on one thread.
const PARALLEL_BYTES: usize = 1 << 22;

/// The most chunks a file is cut into.
const MAX_CHUNKS: usize = 8;

/// What a streaming reader reads at a time (the buffer stays in the cache; a file read whole
/// would cost a first touch of every page of its buffer).
const BLOCK: usize = 1 << 20;

/// What [`Csv::open`] reads first to find the header (more if the header is longer).
const HEAD: usize = 1 << 16;

/// The header as found in the first bytes of a file.
struct Header {
    names: Vec<String>,
    header_line: usize,
    body: usize,
    body_line: usize,
}

/// Parses the header at the start of `bytes`; `Ok(None)` when `bytes` ends before the header
/// does but is not the whole file (`whole` false).
fn header(bytes: &[u8], whole: bool) -> Result<Option<Header>, (usize, String)> {
    let start = if bytes.starts_with(b"\xEF\xBB\xBF") {
        3
    } else {
        0
    };
    let mut cursor = Cursor {
        bytes,
        pos: start,
        line: 1,
    };
    cursor.skip_blank_lines();
    if cursor.at_end() {
        return if whole {
            Err((
                cursor.line,
                "the file is empty: expected a header row of column names".into(),
            ))
        } else {
            Ok(None)
        };
    }
    let header_line = cursor.line;
    let mut names = Vec::new();
    let parsed = cursor.record(|_, field| {
        names.push(field.text().into_owned());
        Ok(())
    });
    match parsed {
        // Ran off the end of what was read: more is needed (or the file really ends there).
        Ok(()) if cursor.pos > bytes.len() && !whole => Ok(None),
        Err(_) if !whole => Ok(None),
        Err(e) => Err((e.line, e.message)),
        Ok(()) => Ok(Some(Header {
            names,
            header_line,
            body: cursor.pos.min(bytes.len()),
            body_line: cursor.line,
        })),
    }
}

impl Csv {
    /// Opens the file and reads its header (the first non-blank line).
    pub fn open(path: &Path) -> Result<Csv, CsvError> {
        let io = |source| CsvError::Io {
            path: path.to_owned(),
            source,
        };
        let file = File::open(path).map_err(io)?;
        let len = file.metadata().map_err(io)?.len();
        let cores = std::thread::available_parallelism().map_or(1, usize::from);
        // Streaming reads parts of the file from several threads at once (positioned reads).
        if !cfg!(unix) || cores < 2 || len < 2 * PARALLEL_BYTES as u64 {
            let mut bytes = Vec::new();
            (&file).read_to_end(&mut bytes).map_err(io)?;
            return Csv::from_bytes(path, bytes);
        }
        let mut size = HEAD;
        loop {
            let bytes = read_at(
                &file,
                0,
                size.min(usize::try_from(len).unwrap_or(usize::MAX)),
            )
            .map_err(io)?;
            let whole = bytes.len() as u64 >= len;
            let mut csv = Csv {
                path: path.to_owned(),
                bytes,
                file: None,
                body: 0,
                body_line: 1,
                header_line: 1,
                names: Vec::new(),
            };
            match header(&csv.bytes, whole) {
                Err((line, message)) => return Err(csv.line_error(line, message)),
                Ok(None) => size = size.saturating_mul(4),
                Ok(Some(h)) => {
                    csv.set_header(h);
                    if !whole {
                        csv.file = Some((file, len));
                    }
                    return Ok(csv);
                }
            }
        }
    }

    /// The same for a file's contents already in memory (`path` is for messages).
    pub fn from_bytes(path: &Path, bytes: Vec<u8>) -> Result<Csv, CsvError> {
        let mut csv = Csv {
            path: path.to_owned(),
            bytes,
            file: None,
            body: 0,
            body_line: 1,
            header_line: 1,
            names: Vec::new(),
        };
        match header(&csv.bytes, true) {
            Ok(Some(h)) => {
                csv.set_header(h);
                Ok(csv)
            }
            Ok(None) => Err(csv.file_error("the header does not end")),
            Err((line, message)) => Err(csv.line_error(line, message)),
        }
    }

    fn set_header(&mut self, h: Header) {
        self.names = h.names;
        self.header_line = h.header_line;
        self.body = h.body;
        self.body_line = h.body_line;
    }

    /// The file.
    pub fn path(&self) -> &Path {
        &self.path
    }

    /// The column names, in file order.
    pub fn names(&self) -> &[String] {
        &self.names
    }

    /// The line of the header row.
    pub fn header_line(&self) -> usize {
        self.header_line
    }

    /// The 0-based index of the column named `name`, if there is one.
    pub fn find(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// The 0-based index of the column named `name`, or an error with the closest name (and
    /// one if the name stands in the header more than once).
    pub fn column(&self, name: &str) -> Result<usize, CsvError> {
        let mut at = self.names.iter().enumerate().filter(|(_, n)| *n == name);
        match (at.next(), at.next()) {
            (Some((i, _)), None) => Ok(i),
            (Some((i, _)), Some((j, _))) => Err(self.line_error(
                self.header_line,
                format!(
                    "the column name `{name}` stands twice (columns {} and {}): rename one",
                    i + 1,
                    j + 1
                ),
            )),
            (None, _) => Err(self.file_error(format!(
                "no column `{name}`{}; the columns are {}",
                did_you_mean(name, self.names.iter().map(String::as_str)),
                self.names.join(", ")
            ))),
        }
    }

    /// The values of the columns `columns` (0-based indices, any order, repeats allowed), one
    /// vector each in that order, row by row. Every row is checked for its number of fields;
    /// only these columns are parsed.
    pub fn read(&self, columns: &[usize]) -> Result<Vec<Vec<f64>>, CsvError> {
        let width = self.names.len();
        if let Some(&bad) = columns.iter().find(|&&c| c >= width) {
            return Err(self.file_error(format!(
                "column {} asked for, the header has {width}",
                bad + 1
            )));
        }
        // slot[c]: where column c's values go (the first request of it; repeats are copied).
        let mut slot = vec![None; width];
        for (k, &c) in columns.iter().enumerate() {
            slot[c].get_or_insert(k);
        }
        let mut values = match &self.file {
            None => self.read_memory(&self.bytes[self.body..], &slot, columns.len())?,
            Some((file, len)) => match self.stream(file, *len, &slot, columns.len()) {
                Err(Streamed::Quoted) => {
                    // A quote may hide a line end in a field: the file in one piece, read
                    // record by record.
                    let all = self.whole()?;
                    self.read_memory(&all[self.body..], &slot, columns.len())?
                }
                Err(Streamed::Io(source)) => {
                    return Err(CsvError::Io {
                        path: self.path.clone(),
                        source,
                    });
                }
                Err(Streamed::Wrong(e)) => return Err(e),
                Ok(values) => values,
            },
        };
        for (k, &c) in columns.iter().enumerate() {
            if let Some(first) = slot[c].filter(|&f| f != k) {
                values[k] = values[first].clone();
            }
        }
        Ok(values)
    }

    /// The whole file in memory (what `bytes` is unless the file is streamed).
    fn whole(&self) -> Result<std::borrow::Cow<'_, [u8]>, CsvError> {
        match &self.file {
            None => Ok(std::borrow::Cow::Borrowed(&self.bytes)),
            Some((file, len)) => read_at(file, 0, usize::try_from(*len).unwrap_or(usize::MAX))
                .map(std::borrow::Cow::Owned)
                .map_err(|source| CsvError::Io {
                    path: self.path.clone(),
                    source,
                }),
        }
    }

    /// [`Csv::read`] of data rows held in memory (`body`): in chunks on all cores, each
    /// writing into its own part of the columns.
    fn read_memory(
        &self,
        body: &[u8],
        slot: &[Option<usize>],
        outputs: usize,
    ) -> Result<Vec<Vec<f64>>, CsvError> {
        let width = self.names.len();
        let chunks = chunks(body);
        // At most one row per line end (and one for a last line without one): the parts are
        // sized by counting those.
        let bounds = in_parallel(&chunks, |r| {
            let c = &body[r.clone()];
            memchr::memchr_iter(b'\n', c).count()
                + usize::from(c.last().is_some_and(|&b| b != b'\n'))
        });
        let total: usize = bounds.iter().sum();
        let mut values: Vec<Vec<f64>> = (0..outputs).map(|_| vec![0.0; total]).collect();
        let mut parts: Vec<Vec<&mut [f64]>> = chunks.iter().map(|_| Vec::new()).collect();
        for column in values.iter_mut() {
            let mut rest = column.as_mut_slice();
            for (part, &bound) in parts.iter_mut().zip(&bounds) {
                let (mine, later) = rest.split_at_mut(bound);
                part.push(mine);
                rest = later;
            }
        }
        let jobs: Vec<(Range<usize>, Vec<&mut [f64]>)> = chunks.into_iter().zip(parts).collect();
        let results = in_parallel_mut(jobs, |(range, mut out)| {
            let mut cursor = Cursor {
                bytes: &body[..range.end],
                pos: range.start,
                line: 0,
            };
            let rows = rows(&mut cursor, slot, width, &mut out);
            (rows, cursor.line)
        });
        // Line numbers: each chunk counted its own from 0; the first error in file order wins.
        let mut line0 = self.body_line;
        let mut kept = Vec::with_capacity(results.len());
        for (rows, lines) in results {
            match rows {
                Ok(n) => kept.push(n),
                Err(fault) => {
                    return Err(self.line_error(line0 + fault.line, fault.describe(&self.names)));
                }
            }
            line0 += lines;
        }
        // Close the gaps that blank lines left at the ends of the parts.
        for column in values.iter_mut() {
            let (mut to, mut from) = (0, 0);
            for (&n, &bound) in kept.iter().zip(&bounds) {
                if to != from {
                    column.copy_within(from..from + n, to);
                }
                to += n;
                from += bound;
            }
            column.truncate(to);
        }
        Ok(values)
    }

    /// [`Csv::read`] of a large file, streamed: the data rows cut into one part per core at
    /// line starts, each read in blocks and parsed by its own thread; gives up on the first
    /// quote character (a line end may then lie inside a field).
    fn stream(
        &self,
        file: &File,
        len: u64,
        slot: &[Option<usize>],
        outputs: usize,
    ) -> Result<Vec<Vec<f64>>, Streamed> {
        let width = self.names.len();
        let body = self.body as u64;
        let cores = std::thread::available_parallelism().map_or(1, usize::from);
        let n = cores
            .min(MAX_CHUNKS)
            .min(usize::try_from((len - body) / PARALLEL_BYTES as u64).unwrap_or(MAX_CHUNKS))
            .max(1);
        let mut cuts = vec![body];
        for k in 1..n {
            let at = body + (len - body) * k as u64 / n as u64;
            let start = line_start(file, at.max(*cuts.last().unwrap_or(&body)), len)
                .map_err(Streamed::Io)?;
            cuts.push(start);
        }
        cuts.push(len);
        let parts: Vec<Range<u64>> = cuts.windows(2).map(|w| w[0]..w[1]).collect();
        let results = in_parallel(&parts, |range| {
            stream_part(file, range.clone(), slot, width, outputs)
        });
        let mut line0 = self.body_line;
        let mut values: Vec<Vec<f64>> = Vec::new();
        for result in results {
            let (part, lines) = match result {
                Ok(done) => done,
                Err(Part::Quoted) => return Err(Streamed::Quoted),
                Err(Part::Io(e)) => return Err(Streamed::Io(e)),
                Err(Part::Fault(fault)) => {
                    return Err(Streamed::Wrong(
                        self.line_error(line0 + fault.line, fault.describe(&self.names)),
                    ));
                }
            };
            line0 += lines;
            if values.is_empty() {
                values = part;
            } else {
                for (all, more) in values.iter_mut().zip(part) {
                    all.extend_from_slice(&more);
                }
            }
        }
        Ok(values)
    }

    /// The line data row `row` (0-based) starts on, for messages about a value found wrong
    /// after reading (e.g. time going back); `None` past the last row.
    pub fn line_of_row(&self, row: usize) -> Option<usize> {
        let all = self.whole().ok()?;
        let mut cursor = Cursor {
            bytes: &all,
            pos: self.body,
            line: self.body_line,
        };
        let mut k = 0;
        loop {
            cursor.skip_blank_lines();
            if cursor.at_end() {
                return None;
            }
            if k == row {
                return Some(cursor.line);
            }
            cursor.record(|_, _| Ok(())).ok()?;
            k += 1;
        }
    }

    fn line_error(&self, line: usize, message: String) -> CsvError {
        CsvError::Line {
            path: self.path.clone(),
            line,
            message,
        }
    }

    fn file_error(&self, message: impl Into<String>) -> CsvError {
        CsvError::File {
            path: self.path.clone(),
            message: message.into(),
        }
    }
}

/// Why a streamed read stopped.
enum Streamed {
    /// A quote character: read the file whole instead.
    Quoted,
    /// The file could not be read.
    Io(std::io::Error),
    /// A row is wrong (said with its line).
    Wrong(CsvError),
}

/// Why one streamed part stopped.
enum Part {
    Quoted,
    Io(std::io::Error),
    /// A row is wrong (its line counted from the part's start).
    Fault(Fault),
}

/// Data rows held in memory cut into chunks at line ends: one unless they are large, the
/// machine has several cores and no quote character could put a line end inside a field.
fn chunks(body: &[u8]) -> Vec<Range<usize>> {
    let cores = std::thread::available_parallelism().map_or(1, usize::from);
    let n = cores
        .min(MAX_CHUNKS)
        .min(body.len() / PARALLEL_BYTES)
        .max(1);
    if n == 1 || memchr::memchr(b'"', body).is_some() {
        return std::iter::once(0..body.len()).collect();
    }
    let mut cuts = vec![0];
    for k in 1..n {
        let at = (body.len() * k / n).max(*cuts.last().unwrap_or(&0));
        let end = memchr::memchr(b'\n', &body[at..]).map_or(body.len(), |i| at + i + 1);
        cuts.push(end);
    }
    cuts.push(body.len());
    cuts.windows(2).map(|w| w[0]..w[1]).collect()
}

/// Up to `n` bytes of `file` from `at` (fewer at its end).
fn read_at(file: &File, at: u64, n: usize) -> std::io::Result<Vec<u8>> {
    let mut out = Vec::new();
    let mut f = file;
    f.seek(SeekFrom::Start(at))?;
    f.take(n as u64).read_to_end(&mut out)?;
    Ok(out)
}

/// Fills `buf` from `file` at `at` without moving the file's position (so threads can share
/// the file).
#[cfg(unix)]
fn read_exact_at(file: &File, buf: &mut [u8], at: u64) -> std::io::Result<()> {
    std::os::unix::fs::FileExt::read_exact_at(file, buf, at)
}

/// Elsewhere files are never streamed (see [`Csv::open`]); this moves the position.
#[cfg(not(unix))]
fn read_exact_at(file: &File, buf: &mut [u8], at: u64) -> std::io::Result<()> {
    let mut f = file;
    f.seek(SeekFrom::Start(at))?;
    f.read_exact(buf)
}

/// The first line start at or after `at` (`len` if none): just after the first line end at or
/// after `at - 1`.
fn line_start(file: &File, at: u64, len: u64) -> std::io::Result<u64> {
    let mut from = at.saturating_sub(1);
    while from < len {
        let window = read_at(file, from, 1 << 12)?;
        if window.is_empty() {
            break;
        }
        if let Some(i) = memchr::memchr(b'\n', &window) {
            return Ok(from + i as u64 + 1);
        }
        from += window.len() as u64;
    }
    Ok(len)
}

/// Parses the data rows in `range` of `file` (starting at a line start, ending at one or at
/// the end of the file) block by block; its columns and the line ends it passed.
fn stream_part(
    file: &File,
    range: Range<u64>,
    slot: &[Option<usize>],
    width: usize,
    outputs: usize,
) -> Result<(Vec<Vec<f64>>, usize), Part> {
    let mut values: Vec<Vec<f64>> = vec![Vec::new(); outputs];
    // buf[..filled] holds what is read and not yet parsed (a line carried over at its start).
    let mut buf = vec![0u8; BLOCK];
    let mut filled = 0;
    let mut at = range.start;
    let mut lines = 0;
    let mut sized = false;
    loop {
        let want = usize::try_from(range.end - at)
            .unwrap_or(usize::MAX)
            .min(BLOCK);
        if buf.len() < filled + want {
            buf.resize(filled + want, 0); // a line longer than a block
        }
        read_exact_at(file, &mut buf[filled..filled + want], at).map_err(Part::Io)?;
        if memchr::memchr(b'"', &buf[filled..filled + want]).is_some() {
            return Err(Part::Quoted);
        }
        filled += want;
        at += want as u64;
        let last = at >= range.end;
        let end = if last {
            filled
        } else {
            match memchr::memrchr(b'\n', &buf[..filled]) {
                Some(i) => i + 1,
                None => continue, // a line longer than a block: read on
            }
        };
        if !sized {
            // The rows to expect, from the line length of the first block.
            let per_line = end / memchr::memchr_iter(b'\n', &buf[..end]).count().max(1);
            let expected = usize::try_from(range.end - range.start).unwrap_or(0) / per_line.max(1);
            for v in values.iter_mut() {
                v.reserve(expected + expected / 16 + 16);
            }
            sized = true;
        }
        let mut cursor = Cursor {
            bytes: &buf[..end],
            pos: 0,
            line: 0,
        };
        rows(&mut cursor, slot, width, &mut values).map_err(|f| {
            Part::Fault(Fault {
                line: lines + f.line,
                kind: f.kind,
            })
        })?;
        lines += cursor.line;
        if last {
            return Ok((values, lines));
        }
        buf.copy_within(end..filled, 0);
        filled -= end;
    }
}

/// `f` of every item, the first on this thread and the others on threads of their own.
fn in_parallel<T: Sync, R: Send>(items: &[T], f: impl Fn(&T) -> R + Sync) -> Vec<R> {
    match items {
        [] => Vec::new(),
        [one] => vec![f(one)],
        [first, rest @ ..] => std::thread::scope(|s| {
            let f = &f;
            let handles: Vec<_> = rest.iter().map(|item| s.spawn(move || f(item))).collect();
            let mut out = vec![f(first)];
            out.extend(handles.into_iter().map(join));
            out
        }),
    }
}

/// The same for items handed over by value.
fn in_parallel_mut<T: Send, R: Send>(items: Vec<T>, f: impl Fn(T) -> R + Sync) -> Vec<R> {
    let mut items = items.into_iter();
    let Some(first) = items.next() else {
        return Vec::new();
    };
    std::thread::scope(|s| {
        let f = &f;
        let handles: Vec<_> = items.map(|item| s.spawn(move || f(item))).collect();
        let mut out = vec![f(first)];
        out.extend(handles.into_iter().map(join));
        out
    })
}

/// A scoped thread's result (its panic, if it panicked, goes on here).
fn join<R>(handle: std::thread::ScopedJoinHandle<'_, R>) -> R {
    match handle.join() {
        Ok(r) => r,
        Err(panic) => std::panic::resume_unwind(panic),
    }
}

/// What is wrong at a place of a chunk (its line counted from the chunk's start).
#[derive(Debug)]
struct Fault {
    line: usize,
    kind: FaultKind,
}

#[derive(Debug)]
enum FaultKind {
    /// A field opened with a quote is not closed.
    Unterminated,
    /// A row with `fields` fields where the header has `width`.
    Width { fields: usize, width: usize },
    /// An empty cell in column `column`.
    Empty { column: usize },
    /// Text that is not a number in column `column`.
    NotNumber { column: usize, text: String },
    /// A number that is not finite.
    NotFinite { column: usize, text: String },
}

impl Fault {
    fn describe(&self, names: &[String]) -> String {
        let col = |c: &usize| format!("column {} (`{}`)", c + 1, names[*c]);
        match &self.kind {
            FaultKind::Unterminated => {
                "a field opened with `\"` is not closed before the end of the file".into()
            }
            FaultKind::Width { fields, width } => format!(
                "{fields} field{}, the header has {width} (every row needs one field per \
                 column)",
                if *fields == 1 { "" } else { "s" }
            ),
            FaultKind::Empty { column } => {
                format!("{}: an empty cell where a number is needed", col(column))
            }
            FaultKind::NotNumber { column, text } => {
                format!("{}: `{text}` is not a number", col(column))
            }
            FaultKind::NotFinite { column, text } => {
                format!("{}: `{text}` is not a finite number", col(column))
            }
        }
    }
}

/// A header record's fault, said in words.
struct HeaderFault {
    line: usize,
    message: String,
}

/// A field as found: a slice of the file, or the unquoted text of a quoted field.
enum Field<'a> {
    Raw(&'a [u8]),
    Owned(Vec<u8>),
}

impl Field<'_> {
    fn bytes(&self) -> &[u8] {
        match self {
            Field::Raw(b) => b,
            Field::Owned(b) => b,
        }
    }

    fn text(&self) -> std::borrow::Cow<'_, str> {
        String::from_utf8_lossy(self.bytes())
    }
}

/// A position in the bytes and its line (counted from wherever the cursor started).
struct Cursor<'a> {
    bytes: &'a [u8],
    pos: usize,
    line: usize,
}

fn is_space(b: u8) -> bool {
    b == b' ' || b == b'\t'
}

fn trim(mut b: &[u8]) -> &[u8] {
    while let [first, rest @ ..] = b {
        if is_space(*first) || *first == b'\r' {
            b = rest;
        } else {
            break;
        }
    }
    while let [rest @ .., last] = b {
        if is_space(*last) || *last == b'\r' {
            b = rest;
        } else {
            break;
        }
    }
    b
}

impl<'a> Cursor<'a> {
    fn at_end(&self) -> bool {
        self.pos >= self.bytes.len()
    }

    /// Skips lines holding nothing but spaces, tabs and a line end.
    fn skip_blank_lines(&mut self) {
        let mut p = self.pos;
        while p < self.bytes.len() {
            match self.bytes[p] {
                b' ' | b'\t' | b'\r' => p += 1,
                b'\n' => {
                    p += 1;
                    self.pos = p;
                    self.line += 1;
                }
                _ => return,
            }
        }
        self.pos = p;
    }

    /// One record of any fields (the header), each handed to `field(index, text)`; the cursor
    /// ends after the record's line end.
    fn record(
        &mut self,
        mut field: impl FnMut(usize, Field<'a>) -> Result<(), HeaderFault>,
    ) -> Result<(), HeaderFault> {
        let mut k = 0;
        loop {
            let (f, end) = self.field().map_err(|line| HeaderFault {
                line,
                message: "a field opened with `\"` is not closed before the end of the file".into(),
            })?;
            field(k, f)?;
            k += 1;
            if end {
                return Ok(());
            }
        }
    }

    /// The next field and whether it ended its record (line end or end of the file); the
    /// cursor ends after its separator. Err: an unterminated quote (the line it opened on).
    #[inline]
    fn field(&mut self) -> Result<(Field<'a>, bool), usize> {
        let b = self.bytes;
        let mut p = self.pos;
        while p < b.len() && is_space(b[p]) {
            p += 1;
        }
        if p < b.len() && b[p] == b'"' {
            return self.quoted(p);
        }
        let start = p;
        while p < b.len() && b[p] != b',' && b[p] != b'\n' {
            p += 1;
        }
        let end = p >= b.len() || b[p] == b'\n';
        let text = trim(&b[start..p]);
        self.pos = p + 1;
        if end && p < b.len() {
            self.line += 1;
        }
        Ok((Field::Raw(text), end))
    }

    /// A quoted field opening at `open`: up to the closing quote (`""` is a quote, line ends
    /// are kept), then anything up to the separator is appended, trimmed.
    #[cold]
    fn quoted(&mut self, open: usize) -> Result<(Field<'a>, bool), usize> {
        let b = self.bytes;
        let opened_on = self.line;
        let mut out = Vec::new();
        let mut p = open + 1;
        loop {
            let Some(i) = memchr::memchr(b'"', &b[p..]) else {
                return Err(opened_on);
            };
            let chunk = &b[p..p + i];
            self.line += chunk.iter().filter(|&&c| c == b'\n').count();
            out.extend_from_slice(chunk);
            p += i + 1;
            if b.get(p) == Some(&b'"') {
                out.push(b'"');
                p += 1;
            } else {
                break;
            }
        }
        let start = p;
        while p < b.len() && b[p] != b',' && b[p] != b'\n' {
            p += 1;
        }
        let rest = trim(&b[start..p]);
        if !rest.is_empty() {
            out.extend_from_slice(rest);
        }
        let end = p >= b.len() || b[p] == b'\n';
        self.pos = p + 1;
        if end && p < b.len() {
            self.line += 1;
        }
        Ok((Field::Owned(out), end))
    }

    /// Skips the rest of an unquoted field (the cursor after its separator); whether it ended
    /// the record.
    #[inline]
    fn skip_unquoted(&mut self) -> bool {
        let b = self.bytes;
        let mut p = self.pos;
        while p < b.len() && b[p] != b',' && b[p] != b'\n' {
            p += 1;
        }
        let end = p >= b.len() || b[p] == b'\n';
        self.pos = p + 1;
        if end && p < b.len() {
            self.line += 1;
        }
        end
    }
}

/// Parses the data rows under the cursor: each field of a wanted column (`slot[c]`: which
/// output) into row `r` of `values[slot]`, every row checked for `width` fields; the number of
/// rows.
fn rows(
    cursor: &mut Cursor,
    slot: &[Option<usize>],
    width: usize,
    values: &mut impl Sink,
) -> Result<usize, Fault> {
    let mut row = 0;
    loop {
        cursor.skip_blank_lines();
        if cursor.at_end() {
            return Ok(row);
        }
        let line = cursor.line;
        let fault = |kind| Fault { line, kind };
        let mut column = 0;
        loop {
            let wanted = slot.get(column).copied().flatten();
            let end = match wanted {
                Some(k) => {
                    let (value, end) = number(cursor, column).map_err(fault)?;
                    values.put(k, row, value);
                    end
                }
                None => {
                    let b = cursor.bytes;
                    let mut p = cursor.pos;
                    while p < b.len() && is_space(b[p]) {
                        p += 1;
                    }
                    if p < b.len() && b[p] == b'"' {
                        cursor
                            .quoted(p)
                            .map_err(|l| Fault {
                                line: l,
                                kind: FaultKind::Unterminated,
                            })?
                            .1
                    } else {
                        cursor.skip_unquoted()
                    }
                }
            };
            column += 1;
            if end {
                break;
            }
        }
        if column != width {
            return Err(fault(FaultKind::Width {
                fields: column,
                width,
            }));
        }
        row += 1;
    }
}

/// Powers of ten that f64 holds exactly.
const POW10: [f64; 23] = [
    1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9, 1e10, 1e11, 1e12, 1e13, 1e14, 1e15, 1e16,
    1e17, 1e18, 1e19, 1e20, 1e21, 1e22,
];

/// A plain decimal `[+-]digits[.digits]` (no exponent) at the start of `b` whose digits, as an
/// integer, are at most 2^53 and whose fraction has at most 22 digits, and the bytes it took:
/// then `digits / 10^fraction` is two exact f64 values and one correctly rounded division
/// (Clinger's fast path), the value fast-float2 would give. Anything else: `None`.
#[inline]
fn plain_decimal(b: &[u8]) -> Option<(f64, usize)> {
    let mut p = 0;
    let negative = match b.first() {
        Some(b'-') => {
            p = 1;
            true
        }
        Some(b'+') => {
            p = 1;
            false
        }
        _ => false,
    };
    let mut m: u64 = 0;
    let mut digits = 0usize;
    while let Some(d) = b.get(p).map(|c| c.wrapping_sub(b'0')).filter(|&d| d < 10) {
        m = m.wrapping_mul(10).wrapping_add(u64::from(d));
        digits += 1;
        p += 1;
    }
    let mut fraction = 0usize;
    if b.get(p) == Some(&b'.') {
        p += 1;
        while let Some(d) = b.get(p).map(|c| c.wrapping_sub(b'0')).filter(|&d| d < 10) {
            m = m.wrapping_mul(10).wrapping_add(u64::from(d));
            fraction += 1;
            p += 1;
        }
    }
    // 19 digits cannot wrap a u64; an exponent or too many digits go the general way.
    let total = digits + fraction;
    if total == 0 || total > 19 || m > 1 << 53 || fraction > 22 {
        return None;
    }
    if matches!(b.get(p), Some(b'e' | b'E')) {
        return None;
    }
    let v = m as f64 / POW10[fraction];
    Some((if negative { -v } else { v }, p))
}

/// Where [`rows`] puts the values: row `row` of output `k`.
trait Sink {
    fn put(&mut self, k: usize, row: usize, value: f64);
}

/// Preallocated parts of the columns, written by row.
impl Sink for Vec<&mut [f64]> {
    #[inline]
    fn put(&mut self, k: usize, row: usize, value: f64) {
        self[k][row] = value;
    }
}

/// Growing columns, appended to.
impl Sink for Vec<Vec<f64>> {
    #[inline]
    fn put(&mut self, k: usize, _: usize, value: f64) {
        self[k].push(value);
    }
}

/// The number in the field at the cursor (column `column`), and whether the field ended its
/// record.
#[inline]
fn number(cursor: &mut Cursor, column: usize) -> Result<(f64, bool), FaultKind> {
    let b = cursor.bytes;
    let mut p = cursor.pos;
    while p < b.len() && is_space(b[p]) {
        p += 1;
    }
    // Fast path: a number right there, then spaces and the separator.
    if let Some((v, n)) =
        plain_decimal(&b[p..]).or_else(|| fast_float2::parse_partial::<f64, _>(&b[p..]).ok())
    {
        let mut q = p + n;
        while q < b.len() && (is_space(b[q]) || b[q] == b'\r') {
            q += 1;
        }
        if q >= b.len() || b[q] == b',' || b[q] == b'\n' {
            let end = q >= b.len() || b[q] == b'\n';
            if !v.is_finite() {
                return Err(FaultKind::NotFinite {
                    column,
                    text: String::from_utf8_lossy(trim(&b[p..q])).into_owned(),
                });
            }
            cursor.pos = q + 1;
            if end && q < b.len() {
                cursor.line += 1;
            }
            return Ok((v, end));
        }
    }
    // Anything else: the whole field (quoted or not), then its value.
    let (field, end) = cursor.field().map_err(|_| FaultKind::Unterminated)?;
    let text = trim(field.bytes());
    let value = match text {
        b"" => return Err(FaultKind::Empty { column }),
        b"true" | b"True" => 1.0,
        b"false" | b"False" => 0.0,
        t => fast_float2::parse::<f64, _>(t).map_err(|_| FaultKind::NotNumber {
            column,
            text: String::from_utf8_lossy(t).into_owned(),
        })?,
    };
    if !value.is_finite() {
        return Err(FaultKind::NotFinite {
            column,
            text: String::from_utf8_lossy(text).into_owned(),
        });
    }
    Ok((value, end))
}

#[cfg(test)]
mod tests {
    use super::*;

    fn csv(text: &str) -> Result<Csv, CsvError> {
        Csv::from_bytes(Path::new("d.csv"), text.as_bytes().to_vec())
    }

    fn read(text: &str, columns: &[&str]) -> Result<Vec<Vec<f64>>, CsvError> {
        let c = csv(text)?;
        let idx = columns
            .iter()
            .map(|n| c.column(n))
            .collect::<Result<Vec<_>, _>>()?;
        c.read(&idx)
    }

    fn error(text: &str, columns: &[&str]) -> String {
        read(text, columns).expect_err("an error").to_string()
    }

    #[test]
    fn integers_booleans_and_quoted_numbers_read_as_floats() {
        let v = read(
            "\"time\",\"u\",\"y\"\r\n0,1,0.5\n0.1,true,\"1e-3\"\n",
            &["u", "y"],
        )
        .expect("read");
        assert_eq!(v, [vec![1.0, 1.0], vec![0.5, 1e-3]]);
        assert!(error("time,u,y\n0,1,2\n", &["yy"]).contains("no column `yy` (did you mean `y`?)"));
    }

    #[test]
    fn bom_crlf_quoted_header_blank_lines_and_text_columns() {
        let text = "\u{feff}\"time [s]\" , \"valve, counts\",\"say \"\"hi\"\"\",split\r\n\r\n \
                    0 , 1 ,x,train\r\n\"2\",  3,\"a, \"\"b\"\"\",test\r\n";
        let c = csv(text).expect("header");
        assert_eq!(
            c.names(),
            ["time [s]", "valve, counts", "say \"hi\"", "split"]
        );
        let v = c.read(&[0, 1]).expect("read");
        assert_eq!(v, [vec![0.0, 2.0], vec![1.0, 3.0]]);
        // A line end inside a quoted text field is part of it; lines still count right.
        let e = error("t,note,v\n0,\"two\nlines\",1\n1,x,\n", &["t", "v"]);
        assert!(
            e.ends_with("line 4: column 3 (`v`): an empty cell where a number is needed"),
            "{e}"
        );
    }

    #[test]
    fn ragged_rows_and_bad_cells_name_their_line() {
        let e = error("time,u,y\n\n0,1,2\n1,2\n", &["u"]);
        assert_eq!(
            e,
            "d.csv: line 4: 2 fields, the header has 3 (every row needs one field per column)"
        );
        let e = error("time,u,y\n0,1,2\n1,2,3,4\n", &["y"]);
        assert!(
            e.starts_with("d.csv: line 3: 4 fields, the header has 3"),
            "{e}"
        );
        let e = error("time,u\n0,1\n0.1,x\n", &["u"]);
        assert_eq!(e, "d.csv: line 3: column 2 (`u`): `x` is not a number");
        let e = error("time,u\n0,1\n0.1,1x\n", &["u"]);
        assert!(e.ends_with("`1x` is not a number"), "{e}");
        let e = error("time,u\n0,nan\n", &["u"]);
        assert!(e.ends_with("`nan` is not a finite number"), "{e}");
        let e = error("time,u\n0,\"1\n", &["u"]);
        assert!(
            e.contains("line 2: a field opened with `\"` is not closed"),
            "{e}"
        );
        assert!(
            error("\n \n", &["u"])
                .ends_with("the file is empty: expected a header row of column names")
        );
        let e = error("u,u\n1,2\n", &["u"]);
        assert!(e.contains("stands twice (columns 1 and 2)"), "{e}");
        // Unwanted columns are not parsed, but still counted.
        assert_eq!(
            read("a,b\nhello,1\n\"x,y\",2\n", &["b"]).expect("read"),
            [vec![1.0, 2.0]]
        );
    }

    #[test]
    fn the_plain_decimal_fast_path_equals_fast_float() {
        let mut rng = airmotor_rng::SplitMix64::new(3);
        let mut texts: Vec<String> = [
            "0",
            "-0",
            "-0.0",
            "+1",
            "1.",
            ".5",
            "007.250",
            "9007199254740992",
            "9007199254740993",
            "0.1",
            "123456.789012345678",
            "1e5",
            "-1.5E-3",
            "12345678901234567890",
            "0.0000000000000000000001",
            "3.14159265358979",
            "-",
            ".",
            "+.",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for _ in 0..20_000 {
            let digits = 1 + rng.below(18);
            let m = rng.next_u64() % 10u64.pow(digits as u32);
            let f = rng.below(digits + 1);
            let text = format!("{m:0digits$}");
            texts.push(format!("{}.{}", &text[..digits - f], &text[digits - f..]));
        }
        for t in &texts {
            let ours = plain_decimal(t.as_bytes());
            let theirs = fast_float2::parse_partial::<f64, _>(t.as_bytes()).ok();
            if let Some((v, n)) = ours {
                let (w, k) = theirs.expect(t);
                assert_eq!((v.to_bits(), n), (w.to_bits(), k), "{t}");
                assert_eq!(v.to_bits(), t.parse::<f64>().expect(t).to_bits(), "{t}");
            }
        }
        assert!(
            plain_decimal(b"1e5").is_none() && plain_decimal(b"12345678901234567890").is_none()
        );
        assert_eq!(plain_decimal(b"-2.50,x"), Some((-2.5, 5)));
    }

    #[test]
    fn chunks_and_streams_give_the_same_values_and_lines_as_one_pass() {
        let mut text = String::from("time,u,y,label\n");
        for k in 0..300_000 {
            text.push_str(&format!(
                "{},{},{:.6},row{k}\n",
                k as f64 * 1e-3,
                k % 2,
                (k as f64).sin()
            ));
            if k % 7919 == 0 {
                text.push_str(" \r\n"); // blank lines leave gaps at the ends of the parts
            }
        }
        let several = std::thread::available_parallelism().map_or(1, usize::from) > 1;
        let c = csv(&text).expect("header");
        assert!(chunks(&c.bytes[c.body..]).len() > 1 || !several);
        let parallel = c.read(&[2, 0, 2]).expect("read");
        assert_eq!(parallel[0].len(), 300_000);
        assert_eq!(parallel[0], parallel[2]);
        assert_eq!(
            (parallel[1][299_999], parallel[1][250_000]),
            (299.999, 250.0)
        );
        let one = {
            let mut cursor = Cursor {
                bytes: &c.bytes[c.body..],
                pos: 0,
                line: 0,
            };
            let mut v: Vec<Vec<f64>> = vec![Vec::new(); 2];
            let n = rows(&mut cursor, &[Some(1), None, Some(0), None], 4, &mut v).expect("rows");
            assert_eq!(n, 300_000);
            v
        };
        assert_eq!(one, parallel[..2]);
        // The same file opened from disk is streamed in blocks: the same values.
        let dir = tempfile::tempdir().expect("dir");
        let path = dir.path().join("big.csv");
        let open = |t: &str| {
            std::fs::write(&path, t).expect("write");
            Csv::open(&path).expect("open")
        };
        let streamed = open(&text);
        assert!(streamed.file.is_some() || !several);
        assert_eq!(streamed.read(&[2, 0, 2]).expect("read"), parallel);
        // A quote anywhere: the file is read whole, record by record (a line end may be in a
        // field).
        let quoted = text.replacen("row7\n", "\"row\n7\"\n", 1);
        let q = open(&quoted).read(&[2, 0, 2]).expect("read");
        assert_eq!(q, parallel);
        // An error deep in a later chunk or part names its line in the file.
        let bad = text.replacen("row250000", "row250000,extra", 1);
        let line = 250_002 + 250_000 / 7919 + 1;
        for e in [
            csv(&bad).expect("header").read(&[1]).expect_err("ragged"),
            open(&bad).read(&[1]).expect_err("ragged"),
        ] {
            assert!(
                e.to_string().contains(&format!("line {line}: 5 fields")),
                "{e}"
            );
        }
        assert_eq!(c.line_of_row(250_000), Some(line));
        assert_eq!(open(&text).line_of_row(250_000), Some(line));
    }
}
