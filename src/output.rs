//! The program's output, in one place: progress bars, files written whole, CSV files read whole
//! or appended to as a long run goes, JSON documents, and standard output.
//!
//! - A long command shows one kind of bar ([`progress`]: what it counts, how many of how many,
//!   elapsed and remaining time, the item at hand) or, for one long step, a [`spinner`]. Bars
//!   draw on standard error and only on a terminal, so scripts and logs get the results alone.
//! - A file is written whole through a temporary file beside it ([`write_text`], [`write_json`],
//!   [`write_csv`]): a run killed while writing leaves the old file or the new one, never half
//!   of one. Errors name the file.
//! - Rows that a resumable run writes as it goes are appended and flushed one by one
//!   ([`Appender`]); a line cut by a kill is dropped when the file is read back ([`read_csv`]).
//! - Standard output is written with [`print`], for which a closed pipe (`| head`) is the end of
//!   the output, not an error.

use std::ffi::OsString;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::time::Duration;

use indicatif::{ProgressBar, ProgressStyle};
use serde::Serialize;

/// A progress bar of `len` steps: `label [bar] pos/len unit [elapsed < remaining] message`.
/// `unit` names what is counted ("ticks", "solves"; empty for items).
pub fn progress(len: usize, label: &str, unit: &str) -> ProgressBar {
    let unit = if unit.is_empty() {
        String::new()
    } else {
        format!(" {unit}")
    };
    let template =
        format!("{{prefix}} {{bar:40}} {{pos}}/{{len}}{unit} [{{elapsed_precise}} < {{eta_precise}}] {{msg}}");
    ProgressBar::new(len as u64)
        .with_style(ProgressStyle::with_template(&template).expect("valid template"))
        .with_prefix(label.to_string())
}

/// A spinner for one long step without a count, ticking on its own until it is cleared.
pub fn spinner(message: String) -> ProgressBar {
    let s = ProgressBar::new_spinner().with_message(message);
    s.enable_steady_tick(Duration::from_millis(120));
    s
}

/// The temporary file beside `path` that a whole write goes through (`path` + ".tmp").
fn temporary(path: &Path) -> PathBuf {
    let mut name: OsString = path.as_os_str().to_owned();
    name.push(".tmp");
    PathBuf::from(name)
}

/// Writes `text` as the whole of `path`, through a temporary file.
pub fn write_text(path: &Path, text: &str) -> Result<(), String> {
    let tmp = temporary(path);
    std::fs::write(&tmp, text).map_err(|e| format!("cannot write '{}': {e}", tmp.display()))?;
    std::fs::rename(&tmp, path).map_err(|e| format!("cannot write '{}': {e}", path.display()))
}

/// `value` as pretty-printed JSON ending in a newline.
pub fn json_pretty<T: Serialize + ?Sized>(value: &T) -> Result<String, String> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| format!("cannot serialise to JSON: {e}"))
}

/// `value` as one line of JSON (JSON Lines), ending in a newline.
pub fn json_line<T: Serialize + ?Sized>(value: &T) -> Result<String, String> {
    serde_json::to_string(value)
        .map(|s| s + "\n")
        .map_err(|e| format!("cannot serialise to JSON: {e}"))
}

/// Writes `value` as the whole of `path`, pretty-printed JSON, through a temporary file.
pub fn write_json<T: Serialize + ?Sized>(path: &Path, value: &T) -> Result<(), String> {
    write_text(path, &json_pretty(value)?)
}

/// Writes `text` to standard output; a closed pipe (`| head`) ends the output quietly.
pub fn print(text: &str) -> Result<(), String> {
    let mut out = std::io::stdout().lock();
    match out.write_all(text.as_bytes()).and_then(|_| out.flush()) {
        Err(e) if e.kind() != std::io::ErrorKind::BrokenPipe => {
            Err(format!("cannot write to standard output: {e}"))
        }
        _ => Ok(()),
    }
}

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
    let tmp = temporary(path);
    {
        let mut w = csv::Writer::from_path(&tmp)
            .map_err(|e| format!("cannot write '{}': {e}", tmp.display()))?;
        for r in rows {
            w.serialize(r).map_err(|e| e.to_string())?;
        }
        w.flush()
            .map_err(|e| format!("cannot write '{}': {e}", tmp.display()))?;
    }
    std::fs::rename(&tmp, path).map_err(|e| format!("cannot write '{}': {e}", path.display()))
}

/// A CSV file appended to row by row (its header written when it is new or empty).
pub struct Appender {
    w: csv::Writer<std::fs::File>,
}

/// Whether the last byte of the non-empty file `path` is a newline.
fn ends_with_newline(path: &Path) -> Result<bool, String> {
    use std::io::{Read, Seek, SeekFrom};
    let err = |e: std::io::Error| format!("cannot read '{}': {e}", path.display());
    let mut f = std::fs::File::open(path).map_err(err)?;
    f.seek(SeekFrom::End(-1)).map_err(err)?;
    let mut last = [0u8];
    f.read_exact(&mut last).map_err(err)?;
    Ok(last[0] == b'\n')
}

impl Appender {
    /// Opens `path` for appending. A last line cut by a kill (no newline at its end) is ended
    /// first, so that the next row starts a line of its own (the cut one is then dropped on
    /// reading, see [`read_csv`]).
    pub fn open(path: &Path) -> Result<Self, String> {
        let fresh = std::fs::metadata(path).map_or(true, |m| m.len() == 0);
        let cut = !fresh && !ends_with_newline(path)?;
        let mut f = std::fs::OpenOptions::new()
            .create(true)
            .append(true)
            .open(path)
            .map_err(|e| format!("cannot open '{}': {e}", path.display()))?;
        if cut {
            f.write_all(b"\n")
                .map_err(|e| format!("cannot write '{}': {e}", path.display()))?;
        }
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

#[cfg(test)]
mod tests {
    use super::*;

    #[derive(Serialize, serde::Deserialize, Debug, PartialEq)]
    struct Row {
        name: String,
        value: f64,
    }

    fn scratch(name: &str) -> PathBuf {
        let dir =
            std::env::temp_dir().join(format!("hqpbench-output-{}-{name}", std::process::id()));
        let _ = std::fs::remove_dir_all(&dir);
        std::fs::create_dir_all(&dir).unwrap();
        dir
    }

    #[test]
    fn whole_writes_leave_no_temporary_file_and_replace_the_old_text() {
        let dir = scratch("whole");
        let path = dir.join("summary.json");
        write_text(&path, "old").unwrap();
        write_json(
            &path,
            &Row {
                name: "a".into(),
                value: 1.5,
            },
        )
        .unwrap();
        let text = std::fs::read_to_string(&path).unwrap();
        assert!(
            text.ends_with("}\n") && text.contains("\"value\": 1.5"),
            "{text}"
        );
        let names: Vec<_> = std::fs::read_dir(&dir)
            .unwrap()
            .map(|e| e.unwrap().file_name())
            .collect();
        assert_eq!(names, vec![OsString::from("summary.json")]);
        // A file that cannot be written is an error that names it.
        let err = write_text(&dir.join("missing/x.md"), "t").unwrap_err();
        assert!(err.contains("missing/x.md.tmp"), "{err}");
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn appended_rows_are_read_back_and_a_cut_line_is_dropped() {
        let dir = scratch("append");
        let path = dir.join("runs.csv");
        {
            let mut a = Appender::open(&path).unwrap();
            a.push(&Row {
                name: "a".into(),
                value: 1.0,
            })
            .unwrap();
        }
        {
            // Reopened: no second header.
            let mut a = Appender::open(&path).unwrap();
            a.push(&Row {
                name: "b".into(),
                value: 2.0,
            })
            .unwrap();
        }
        let mut f = std::fs::OpenOptions::new()
            .append(true)
            .open(&path)
            .unwrap();
        f.write_all(b"c,").unwrap();
        let rows: Vec<Row> = read_csv(&path).unwrap();
        assert_eq!(
            rows,
            vec![
                Row {
                    name: "a".into(),
                    value: 1.0
                },
                Row {
                    name: "b".into(),
                    value: 2.0
                }
            ]
        );
        // Appending after the cut line ends it first: the new row is read back, the cut one not.
        Appender::open(&path)
            .unwrap()
            .push(&Row {
                name: "d".into(),
                value: 4.0,
            })
            .unwrap();
        let rows: Vec<Row> = read_csv(&path).unwrap();
        assert_eq!(rows.len(), 3, "{rows:?}");
        assert_eq!(rows[2].name, "d");
        write_csv(&path, &rows[..1]).unwrap();
        assert_eq!(read_csv::<Row>(&path).unwrap().len(), 1);
        assert!(read_csv::<Row>(&dir.join("none.csv")).unwrap().is_empty());
        std::fs::remove_dir_all(&dir).unwrap();
    }

    #[test]
    fn json_lines_are_one_line_each() {
        let line = json_line(&Row {
            name: "x".into(),
            value: 0.25,
        })
        .unwrap();
        assert_eq!(line, "{\"name\":\"x\",\"value\":0.25}\n");
    }
}
