//! Results as files: CSV (time first, then the variables by name, as FMPy writes them) and
//! JSON, each written to a temporary name beside its target and renamed when complete, so a
//! failed run never leaves a half-written result.

use crate::master::Sink;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file written under a temporary name and renamed into place by [`AtomicFile::commit`].
///
/// The temporary is `.<name>.<pid>.partial` beside the target, registered with
/// [`crate::cleanup`] (a signal removes it), and partial files of dead processes beside the
/// target are swept when a new one starts.
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    writer: BufWriter<File>,
    _registered: crate::cleanup::Registered,
}

impl AtomicFile {
    /// Starts writing `target` (its folder is created if needed).
    pub fn create(target: &Path) -> std::io::Result<AtomicFile> {
        if let Some(dir) = target.parent().filter(|d| !d.as_os_str().is_empty()) {
            std::fs::create_dir_all(dir)?;
        }
        let name = target
            .file_name()
            .map(|n| n.to_string_lossy().into_owned())
            .unwrap_or_default();
        let prefix = format!(".{name}.");
        let folder = target
            .parent()
            .filter(|d| !d.as_os_str().is_empty())
            .unwrap_or(Path::new("."));
        crate::cleanup::sweep(folder, |n| {
            crate::cleanup::pid_after(n.strip_suffix(".partial")?, &prefix, '.')
        });
        let temporary = target.with_file_name(format!("{prefix}{}.partial", crate::cleanup::pid()));
        let registered = crate::cleanup::register(&temporary);
        let writer = BufWriter::with_capacity(1 << 16, File::create(&temporary)?);
        Ok(AtomicFile {
            target: target.to_owned(),
            temporary,
            writer,
            _registered: registered,
        })
    }

    /// The buffered writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// Flushes and renames the file into place.
    pub fn commit(self) -> std::io::Result<()> {
        let target = self.target.clone();
        self.commit_as(&target)
    }

    /// Flushes and renames the file to `path` instead of its target (a failed run's rows
    /// beside the good results they must not replace); `path` must be in the same folder.
    pub fn commit_as(mut self, path: &Path) -> std::io::Result<()> {
        self.writer.flush()?;
        self.writer.get_ref().sync_all()?;
        std::fs::rename(&self.temporary, path)?;
        Ok(())
    }
}

impl Drop for AtomicFile {
    fn drop(&mut self) {
        // Not committed (or committed, then the file no longer exists): remove the partial file.
        let _ = std::fs::remove_file(&self.temporary);
    }
}

/// Writes `bytes` to `target` atomically.
pub fn write_atomic(target: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let mut file = AtomicFile::create(target)?;
    file.writer().write_all(bytes)?;
    file.commit()
}

/// Most communication steps a run takes unless forced (`--force`).
pub const MAX_STEPS: u64 = 100_000_000;
/// Largest estimated results CSV a run writes unless forced (`--force`), bytes (5 GB).
pub const MAX_CSV_BYTES: u64 = 5_000_000_000;
/// Bytes per value in the estimate: a shortest round-trip number is at most 17 significant
/// digits, a sign, a point, an exponent and the separator (24); real columns average less.
pub const BYTES_PER_VALUE: u64 = 20;

/// Rows a run records: the first point, every `decimation`-th step and the last.
pub fn rows_recorded(steps: u64, decimation: u64) -> u64 {
    1 + steps.div_ceil(decimation.max(1))
}

/// Why a run of `steps` communication steps whose CSV has `rows` rows of `columns` values
/// (time included) is too big to start unless forced, if it is: the size said in numbers.
pub fn too_big(steps: u64, rows: u64, columns: usize) -> Option<String> {
    let bytes = rows
        .saturating_mul(columns as u64)
        .saturating_mul(BYTES_PER_VALUE);
    let size = format!(
        "about {:.1} GB ({rows} rows x {columns} columns x {BYTES_PER_VALUE} bytes)",
        bytes as f64 / 1e9
    );
    if steps > MAX_STEPS {
        Some(format!(
            "the grid has {steps} steps, more than {MAX_STEPS:.0e} (its CSV would be {size})"
        ))
    } else if bytes > MAX_CSV_BYTES {
        Some(format!(
            "its CSV would be {size}, more than {:.0} GB",
            MAX_CSV_BYTES as f64 / 1e9
        ))
    } else {
        None
    }
}

/// Size of the chunks rows are written to the file in.
const CHUNK: usize = 1 << 16;

/// A CSV recorder: a header of quoted names, then one row per recorded point.
pub struct CsvSink {
    file: AtomicFile,
    line: Vec<u8>,
    /// How each column (time first) is written: learned from its values.
    formats: Vec<Format>,
    /// Rows written so far, and the time of the last.
    rows: u64,
    last_time: Option<f64>,
    /// The separator written before each value: `,` between columns, a space between the
    /// elements of an array column.
    separators: Vec<u8>,
}

impl CsvSink {
    /// Starts a CSV file with columns `time` and `names`.
    pub fn create(target: &Path, names: &[String]) -> std::io::Result<CsvSink> {
        CsvSink::create_grouped(target, names, &vec![1; names.len()])
    }

    /// As [`CsvSink::create`], column `i` holding `widths[i]` values separated by spaces (an
    /// array, as FMPy writes it); a row then has `widths` summed values.
    pub fn create_grouped(
        target: &Path,
        names: &[String],
        widths: &[usize],
    ) -> std::io::Result<CsvSink> {
        let mut file = AtomicFile::create(target)?;
        let header: Vec<String> = std::iter::once("time")
            .chain(names.iter().map(String::as_str))
            .map(|n| format!("\"{}\"", n.replace('"', "\"\"")))
            .collect();
        writeln!(file.writer(), "{}", header.join(","))?;
        let separators = widths
            .iter()
            .flat_map(|&w| {
                std::iter::once(b',').chain(std::iter::repeat_n(b' ', w.saturating_sub(1)))
            })
            .collect();
        Ok(CsvSink {
            file,
            line: Vec::with_capacity(CHUNK + 4096),
            formats: Vec::new(),
            rows: 0,
            last_time: None,
            separators,
        })
    }

    /// Rows written so far.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Time of the last row written, if any.
    pub fn last_time(&self) -> Option<f64> {
        self.last_time
    }

    /// Flushes and renames the file into place.
    pub fn commit(self) -> std::io::Result<()> {
        let CsvSink { mut file, line, .. } = self;
        file.writer().write_all(&line)?;
        file.commit()
    }

    /// Flushes and renames the file to `path` (see [`AtomicFile::commit_as`]).
    pub fn commit_as(self, path: &Path) -> std::io::Result<()> {
        let CsvSink { mut file, line, .. } = self;
        file.writer().write_all(&line)?;
        file.commit_as(path)
    }
}

/// Appends the shortest text that reads back as exactly `x` (zmij: Schubfach-style shortest
/// round trip, about twice as fast as ryu here; `1.0` is written `1`, as FMPy writes it).
fn push_number(line: &mut Vec<u8>, x: f64) {
    if x.is_finite() {
        let mut buffer = zmij::Buffer::new();
        let text = buffer.format_finite(x).as_bytes();
        line.extend_from_slice(text.strip_suffix(b".0").unwrap_or(text));
    } else if x.is_nan() {
        line.extend_from_slice(b"nan");
    } else if x > 0.0 {
        line.extend_from_slice(b"inf");
    } else {
        line.extend_from_slice(b"-inf");
    }
}

/// Powers of ten up to the most fractional digits [`push_decimal`] writes.
const POW10: [f64; 10] = [1e0, 1e1, 1e2, 1e3, 1e4, 1e5, 1e6, 1e7, 1e8, 1e9];

/// Writes `x` as the decimal with at most `digits` fractional digits that reads back as
/// exactly `x`, if there is one and it is the shortest such text; otherwise writes nothing
/// and returns false.
///
/// `m = round(|x| 10^digits)` is that decimal when `m / 10^digits` (one correctly rounded
/// division) gives `x` back. It is then also the shortest: decimals with at most `digits`
/// fractional digits lie `10^-digits` apart, wider than the interval of reals that round to
/// `x` while `m < 2^51`, so no shorter one reads back as `x`. The range is limited to where
/// the shortest form has no exponent (`1e-3 <= |x| < 1e9`), so the text equals
/// [`push_number`]'s.
fn push_decimal(line: &mut Vec<u8>, x: f64, digits: usize) -> bool {
    let a = x.abs();
    if !(1e-3..1e9).contains(&a) {
        return false;
    }
    let scaled = a * POW10[digits];
    if scaled >= (1u64 << 51) as f64 {
        return false;
    }
    let m = scaled.round();
    if m / POW10[digits] != a {
        return false;
    }
    let (mut m, mut digits) = (m as u64, digits);
    while digits > 0 && m % 10 == 0 {
        m /= 10;
        digits -= 1;
    }
    if x < 0.0 {
        line.push(b'-');
    }
    let mut text = [0u8; 24];
    let mut at = text.len();
    let mut put = |d: u8| {
        at -= 1;
        text[at] = d;
    };
    for _ in 0..digits {
        put(b'0' + (m % 10) as u8);
        m /= 10;
    }
    if digits > 0 {
        put(b'.');
    }
    loop {
        put(b'0' + (m % 10) as u8);
        m /= 10;
        if m == 0 {
            break;
        }
    }
    line.extend_from_slice(&text[at..]);
    true
}

/// How a column's values are written, learned as they come.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Format {
    /// Not known yet: the next value searches for a short decimal form; the count is of the
    /// values that had none.
    Search(u8),
    /// The last value was a decimal with this many fractional digits: try that first.
    Decimal(usize, u8),
    /// The values are not short decimals: always the general algorithm.
    General,
}

/// Values without a short decimal form before a column is written the general way only.
const GIVE_UP: u8 = 16;

impl Format {
    /// Writes `x` and learns from it: a time grid `start + n h` with a decimal step, counts and
    /// levels are short decimals, which integer arithmetic writes faster than the general
    /// shortest-round-trip algorithm (with the same text).
    fn push(&mut self, line: &mut Vec<u8>, x: f64) {
        match *self {
            Format::Decimal(k, misses) => {
                if push_decimal(line, x, k) {
                    *self = Format::Decimal(k, 0);
                    return;
                }
                *self = if misses + 1 >= GIVE_UP {
                    Format::General
                } else {
                    Format::Decimal(k, misses + 1)
                };
                if let Some(k) = (0..POW10.len()).find(|&k| push_decimal(line, x, k)) {
                    *self = Format::Decimal(k, 0);
                    return;
                }
            }
            Format::Search(misses) => {
                if let Some(k) = (0..POW10.len()).find(|&k| push_decimal(line, x, k)) {
                    *self = Format::Decimal(k, 0);
                    return;
                }
                *self = if misses + 1 >= GIVE_UP {
                    Format::General
                } else {
                    Format::Search(misses + 1)
                };
            }
            Format::General => {}
        }
        push_number(line, x);
    }
}

impl Sink for CsvSink {
    fn row(&mut self, time: f64, values: &[f64]) -> std::io::Result<()> {
        // Rows gather in `line` and go to the file in chunks of about 64 KiB.
        if self.formats.len() != values.len() + 1 {
            self.formats = vec![Format::Search(0); values.len() + 1];
        }
        self.formats[0].push(&mut self.line, time);
        for ((format, &v), &separator) in self.formats[1..]
            .iter_mut()
            .zip(values)
            .zip(self.separators.iter().chain(std::iter::repeat(&b',')))
        {
            self.line.push(separator);
            format.push(&mut self.line, v);
        }
        self.line.push(b'\n');
        if self.line.len() >= CHUNK {
            self.file.writer().write_all(&self.line)?;
            self.line.clear();
        }
        self.rows += 1;
        self.last_time = Some(time);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn short_decimals_are_written_as_the_general_algorithm_writes_them() {
        let general = |x: f64| {
            let mut line = Vec::new();
            push_number(&mut line, x);
            line
        };
        let mut checked = 0;
        for h in [1e-3, 0.01, 0.1, 0.5, 1e-4, 2.5e-5, 0.2, 1.0, 1e-9] {
            for start in [0.0, 5.0, -1.0, 0.3] {
                let mut digits = None;
                for n in (0..20_000u64).chain((1..60).map(|e| 1u64 << (e / 2)).map(|n| n * 7)) {
                    let t = start + n as f64 * h;
                    for k in digits.into_iter().chain(0..POW10.len()) {
                        let mut line = Vec::new();
                        if push_decimal(&mut line, t, k) {
                            assert_eq!(
                                String::from_utf8_lossy(&line),
                                String::from_utf8_lossy(&general(t)),
                                "t = {t:e}, digits {k}"
                            );
                            digits = Some(k);
                            checked += 1;
                            break;
                        }
                    }
                }
            }
        }
        assert!(checked > 300_000, "the fast path ran {checked} times");
        let mut line = Vec::new();
        assert!(
            !push_decimal(&mut line, 0.1 + 0.2, 9),
            "0.30000000000000004"
        );
        assert!(!push_decimal(&mut line, 1e-7, 9) && !push_decimal(&mut line, 2e9, 0));
        assert!(line.is_empty());
    }

    #[test]
    fn numbers_read_back_exactly_and_files_appear_only_when_committed() {
        let mut line = Vec::new();
        for x in [
            0.1,
            1.0,
            -2.5e-300,
            123456789.125,
            1e21,
            5e-324,
            f64::MAX,
            -0.0,
            0.3,
        ] {
            line.clear();
            push_number(&mut line, x);
            let text = String::from_utf8(line.clone()).expect("utf8");
            assert_eq!(text.parse::<f64>().expect("number"), x, "{text}");
        }
        let dir = tempfile::tempdir().expect("dir");
        let target = dir.path().join("r.csv");
        let mut sink = CsvSink::create(&target, &["a".into()]).expect("create");
        sink.row(0.0, &[1.5]).expect("row");
        assert!(!target.exists(), "nothing at the target before commit");
        drop(sink);
        assert!(!target.exists());
        assert_eq!(
            std::fs::read_dir(dir.path()).expect("list").count(),
            0,
            "the partial file is removed"
        );
        let mut sink = CsvSink::create(&target, &["a".into()]).expect("create");
        sink.row(0.0, &[1.5]).expect("row");
        sink.commit().expect("commit");
        assert_eq!(
            std::fs::read_to_string(&target).expect("read"),
            "\"time\",\"a\"\n0,1.5\n"
        );
    }
}
