//! CSV files of serialisable rows: read whole, written whole (through a temporary file), or
//! appended to row by row as a long run goes (what `sequences` and `battery` write).

use std::path::Path;

use serde::Serialize;

/// Reads the rows of a CSV file of `T` (none when it does not exist); unreadable rows (a line
/// cut by a kill) are dropped.
pub fn read_csv<T: serde::de::DeserializeOwned>(path: &Path) -> Result<Vec<T>, String> {
    if !path.exists() {
        return Ok(Vec::new());
    }
    let mut r = csv::Reader::from_path(path).map_err(|e| format!("{}: {e}", path.display()))?;
    Ok(r.deserialize().filter_map(Result::ok).collect())
}

/// Writes `rows` as the whole of a CSV file (through a temporary file).
pub fn write_csv<T: Serialize>(path: &Path, rows: &[T]) -> Result<(), String> {
    let tmp = path.with_extension("tmp");
    {
        let mut w = csv::Writer::from_path(&tmp).map_err(|e| format!("{}: {e}", tmp.display()))?;
        for r in rows {
            w.serialize(r).map_err(|e| e.to_string())?;
        }
        w.flush().map_err(|e| format!("{}: {e}", tmp.display()))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| format!("{}: {e}", path.display()))
}

/// A CSV file appended to row by row (its header written when it is new or empty).
pub struct Appender {
    w: csv::Writer<std::fs::File>,
}

impl Appender {
    /// Opens `path` for appending.
    pub fn open(path: &Path) -> Result<Self, String> {
        let fresh = std::fs::metadata(path).map_or(true, |m| m.len() == 0);
        let f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| format!("{}: {e}", path.display()))?;
        Ok(Self {
            w: csv::WriterBuilder::new().has_headers(fresh).from_writer(f),
        })
    }

    /// Appends a row and flushes it.
    pub fn push<T: Serialize>(&mut self, row: &T) -> Result<(), String> {
        self.w.serialize(row).map_err(|e| e.to_string())?;
        self.w.flush().map_err(|e| e.to_string())
    }
}
