//! The log every instance writes into: the FMU's messages with instance name and status.

use std::sync::Mutex;
use std::sync::atomic::{AtomicUsize, Ordering};

/// An FMI status code.
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord, serde::Serialize)]
pub enum Status {
    /// OK.
    Ok,
    /// Warning.
    Warning,
    /// Discard.
    Discard,
    /// Error.
    Error,
    /// Fatal.
    Fatal,
    /// Pending (FMI 2 asynchronous steps).
    Pending,
}

impl Status {
    /// From the C value; unknown values are taken as Fatal.
    pub fn from_code(code: i32) -> Status {
        match code {
            0 => Status::Ok,
            1 => Status::Warning,
            2 => Status::Discard,
            3 => Status::Error,
            5 => Status::Pending,
            _ => Status::Fatal,
        }
    }
}

impl std::fmt::Display for Status {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "{self:?}")
    }
}

/// One message.
#[derive(Debug, Clone, PartialEq, serde::Serialize)]
pub struct LogRecord {
    /// Instance name.
    pub instance: String,
    /// Status the FMU gave the message.
    pub status: Status,
    /// Log category.
    pub category: String,
    /// The text.
    pub message: String,
}

/// Collected messages; optionally echoed to stderr as they arrive.
#[derive(Debug, Default)]
pub struct Log {
    records: Mutex<Vec<LogRecord>>,
    /// Number of records, readable without the lock (every FMI call asks for it).
    count: AtomicUsize,
    echo: bool,
}

impl Log {
    /// A log that also prints every message to stderr (`echo`) or only keeps them.
    pub fn new(echo: bool) -> Log {
        Log {
            records: Mutex::new(Vec::new()),
            count: AtomicUsize::new(0),
            echo,
        }
    }

    /// Adds a message.
    pub fn push(&self, record: LogRecord) {
        if self.echo {
            eprintln!(
                "[{}] {} {}: {}",
                record.instance, record.status, record.category, record.message
            );
        }
        self.records
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .push(record);
        self.count.fetch_add(1, Ordering::Release);
    }

    /// A copy of every message so far.
    pub fn records(&self) -> Vec<LogRecord> {
        self.records
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .clone()
    }

    /// Messages of `instance` from position `from` on, joined for an error message.
    pub fn since(&self, instance: &str, from: usize) -> String {
        let records = self.records.lock().unwrap_or_else(|p| p.into_inner());
        let texts: Vec<&str> = records
            .iter()
            .skip(from)
            .filter(|r| r.instance == instance)
            .map(|r| r.message.as_str())
            .collect();
        if texts.is_empty() {
            String::new()
        } else {
            format!(": {}", texts.join("; "))
        }
    }

    /// Number of messages so far.
    pub fn len(&self) -> usize {
        self.count.load(Ordering::Acquire)
    }

    /// Whether no message arrived.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }
}
