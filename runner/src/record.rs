//! Results as files: CSV (time first, then the variables by name, as FMPy writes them) and
//! JSON, each written to a temporary name beside its target and renamed when complete, so a
//! failed run never leaves a half-written result.

use crate::master::Sink;
use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

/// A file written under a temporary name and renamed into place by [`AtomicFile::commit`].
pub struct AtomicFile {
    target: PathBuf,
    temporary: PathBuf,
    writer: BufWriter<File>,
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
        let temporary = target.with_file_name(format!(".{name}.{}.partial", std::process::id()));
        let writer = BufWriter::with_capacity(1 << 16, File::create(&temporary)?);
        Ok(AtomicFile {
            target: target.to_owned(),
            temporary,
            writer,
        })
    }

    /// The buffered writer.
    pub fn writer(&mut self) -> &mut BufWriter<File> {
        &mut self.writer
    }

    /// Flushes and renames the file into place.
    pub fn commit(mut self) -> std::io::Result<()> {
        self.writer.flush()?;
        self.writer.get_ref().sync_all()?;
        std::fs::rename(&self.temporary, &self.target)?;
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

/// Size of the chunks rows are written to the file in.
const CHUNK: usize = 1 << 16;

/// A CSV recorder: a header of quoted names, then one row per recorded point.
pub struct CsvSink {
    file: AtomicFile,
    line: Vec<u8>,
    /// The recorded values, kept for the summary and for identification later.
    pub keep: Option<Vec<Vec<f64>>>,
}

impl CsvSink {
    /// Starts a CSV file with columns `time` and `names`; `keep` also keeps the rows in memory.
    pub fn create(target: &Path, names: &[String], keep: bool) -> std::io::Result<CsvSink> {
        let mut file = AtomicFile::create(target)?;
        let header: Vec<String> = std::iter::once("time")
            .chain(names.iter().map(String::as_str))
            .map(|n| format!("\"{}\"", n.replace('"', "\"\"")))
            .collect();
        writeln!(file.writer(), "{}", header.join(","))?;
        Ok(CsvSink {
            file,
            line: Vec::with_capacity(CHUNK + 4096),
            keep: keep.then(Vec::new),
        })
    }

    /// Flushes and renames the file into place.
    pub fn commit(self) -> std::io::Result<Option<Vec<Vec<f64>>>> {
        let CsvSink {
            mut file,
            keep,
            line,
        } = self;
        file.writer().write_all(&line)?;
        file.commit()?;
        Ok(keep)
    }
}

/// Appends the shortest text that reads back as exactly `x`.
fn push_number(line: &mut Vec<u8>, x: f64) {
    if x.is_finite() {
        // ryu writes at most 24 bytes; formatting straight into the line saves a copy per value.
        line.reserve(24);
        let start = line.len();
        // SAFETY: 24 bytes are reserved past `start`, and `format64` writes at most 24 bytes of
        // ASCII there and returns how many, so the new length covers only initialised bytes.
        unsafe {
            let written = ryu::raw::format64(x, line.as_mut_ptr().add(start));
            line.set_len(start + written);
        }
        if line.ends_with(b".0") {
            line.truncate(line.len() - 2);
        }
    } else if x.is_nan() {
        line.extend_from_slice(b"nan");
    } else if x > 0.0 {
        line.extend_from_slice(b"inf");
    } else {
        line.extend_from_slice(b"-inf");
    }
}

impl Sink for CsvSink {
    fn row(&mut self, time: f64, values: &[f64]) -> std::io::Result<()> {
        // Rows gather in `line` and go to the file in chunks of about 64 KiB.
        push_number(&mut self.line, time);
        for &v in values {
            self.line.push(b',');
            push_number(&mut self.line, v);
        }
        self.line.push(b'\n');
        if self.line.len() >= CHUNK {
            self.file.writer().write_all(&self.line)?;
            self.line.clear();
        }
        if let Some(rows) = &mut self.keep {
            let mut row = Vec::with_capacity(values.len() + 1);
            row.push(time);
            row.extend_from_slice(values);
            rows.push(row);
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers_read_back_exactly_and_files_appear_only_when_committed() {
        let mut line = Vec::new();
        for x in [0.1, 1.0, -2.5e-300, 123456789.125, 1e21] {
            line.clear();
            push_number(&mut line, x);
            let text = String::from_utf8(line.clone()).expect("utf8");
            assert_eq!(text.parse::<f64>().expect("number"), x, "{text}");
        }
        let dir = tempfile::tempdir().expect("dir");
        let target = dir.path().join("r.csv");
        let mut sink = CsvSink::create(&target, &["a".into()], true).expect("create");
        sink.row(0.0, &[1.5]).expect("row");
        assert!(!target.exists(), "nothing at the target before commit");
        drop(sink);
        assert!(!target.exists());
        assert_eq!(
            std::fs::read_dir(dir.path()).expect("list").count(),
            0,
            "the partial file is removed"
        );
        let mut sink = CsvSink::create(&target, &["a".into()], true).expect("create");
        sink.row(0.0, &[1.5]).expect("row");
        let kept = sink.commit().expect("commit").expect("rows");
        assert_eq!(kept, vec![vec![0.0, 1.5]]);
        assert_eq!(
            std::fs::read_to_string(&target).expect("read"),
            "\"time\",\"a\"\n0,1.5\n"
        );
    }
}
