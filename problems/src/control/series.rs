//! The CSV time series of a closed-loop run, written as the run goes (flushed every 100 rows),
//! so that an interrupted run keeps what it had.

use std::fs::File;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::TickRecord;
use crate::ProblemError;

/// Writes [`TickRecord`]s as CSV rows.
pub struct SeriesWriter {
    out: BufWriter<File>,
    path: PathBuf,
    rows: usize,
    points: usize,
}

fn io(path: &Path, source: std::io::Error) -> ProblemError {
    ProblemError::Io {
        path: path.display().to_string(),
        source,
    }
}

impl SeriesWriter {
    /// The header, for the model's contact points `point_names` (one normal-force column each).
    pub fn header(point_names: &[String]) -> String {
        let mut h: Vec<String> = [
            "step",
            "time",
            "com_x",
            "com_y",
            "com_z",
            "com_ref_x",
            "com_ref_y",
            "com_ref_z",
            "com_error",
        ]
        .iter()
        .map(|s| s.to_string())
        .collect();
        for p in ["hg", "hg_err"] {
            for c in ["ang_x", "ang_y", "ang_z", "lin_x", "lin_y", "lin_z"] {
                h.push(format!("{p}_{c}"));
            }
        }
        h.extend(point_names.iter().map(|n| format!("fn_{n}")));
        h.extend(
            [
                "push_x",
                "push_y",
                "push_z",
                "status",
                "failed",
                "accepted_unsolved",
                "iterations",
                "solve_time_us",
                "tick_time_us",
                "sim_time_us",
                "contacts",
                "loaded_contacts",
                "pgs_iterations",
                "max_slip_speed",
                "max_penetration",
                "base_tilt_deg",
            ]
            .iter()
            .map(|s| s.to_string()),
        );
        h.join(",")
    }

    /// One row.
    pub fn row(r: &TickRecord) -> String {
        let mut f: Vec<String> = vec![r.step.to_string(), format!("{:.6}", r.time)];
        f.extend(r.com.iter().chain(&r.com_ref).map(|v| format!("{v:.9}")));
        f.push(format!("{:.9}", r.com_error));
        f.extend(
            r.momentum
                .iter()
                .chain(&r.momentum_error)
                .map(|v| format!("{v:.9}")),
        );
        f.extend(r.normal_forces.iter().map(|v| format!("{v:.6}")));
        f.extend(r.push.iter().map(|v| format!("{v}")));
        f.push(r.status.name().into());
        f.push(u8::from(r.failed).to_string());
        f.push(u8::from(r.accepted_unsolved).to_string());
        f.push(r.iterations.to_string());
        f.push(format!("{:.3}", r.solve_time_us));
        f.push(format!("{:.3}", r.tick_time_us));
        f.push(format!("{:.3}", r.sim_time_us));
        f.push(r.contacts.to_string());
        f.push(r.loaded_contacts.to_string());
        f.push(r.pgs_iterations.to_string());
        f.push(format!("{:.9}", r.max_slip_speed));
        f.push(format!("{:.9}", r.max_penetration));
        f.push(format!("{:.6}", r.base_tilt_deg));
        f.join(",")
    }

    /// Creates `path` and writes the header.
    pub fn create(path: &Path, point_names: &[String]) -> Result<Self, ProblemError> {
        let file = File::create(path).map_err(|e| io(path, e))?;
        let mut out = BufWriter::new(file);
        writeln!(out, "{}", Self::header(point_names)).map_err(|e| io(path, e))?;
        out.flush().map_err(|e| io(path, e))?;
        Ok(Self {
            out,
            path: path.to_path_buf(),
            rows: 0,
            points: point_names.len(),
        })
    }

    /// Appends a row; flushes every 100 rows.
    pub fn write(&mut self, r: &TickRecord) -> Result<(), ProblemError> {
        if r.normal_forces.len() != self.points {
            return Err(ProblemError::invalid(format!(
                "{} normal forces for {} contact points",
                r.normal_forces.len(),
                self.points
            )));
        }
        writeln!(self.out, "{}", Self::row(r)).map_err(|e| io(&self.path, e))?;
        self.rows += 1;
        if self.rows.is_multiple_of(100) {
            self.out.flush().map_err(|e| io(&self.path, e))?;
        }
        Ok(())
    }

    /// Flushes what is left.
    pub fn finish(mut self) -> Result<usize, ProblemError> {
        self.out.flush().map_err(|e| io(&self.path, e))?;
        Ok(self.rows)
    }
}
