//! [`TrajectoryCsv`]: `trajectory.csv`, one row per logged control tick.
//!
//! Columns: `time_s, segment, controller, <q names...>, error:<task name>...`: one numeric
//! column per task of any controller (the names given at creation, in their order), empty
//! in the rows of a controller without that task. A tick with a task that has no column is
//! a write error ([`ExecError::UnknownTask`]; the row is written without it). Rows are
//! written as the run goes into a temporary file beside `trajectory.csv`, renamed over it
//! when the writer is finished or dropped ([`crate::files::AtomicFile`]): a reader never
//! sees a file cut mid-line, and a run stopped early leaves a valid CSV of what it did.
//! Conventions: SI units, quaternions x y z w, task errors in the tasks' units (`nan` when
//! unavailable).

use std::collections::HashMap;
use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};

use super::super::{ExecError, TickRecord};
use crate::files::AtomicFile;

/// The CSV writer.
pub struct TrajectoryCsv {
    out: BufWriter<AtomicFile>,
    path: PathBuf,
    every: usize,
    ticks: usize,
    rows: usize,
    /// Column (from 0, among the task columns) of each task name.
    task_column: HashMap<String, usize>,
    /// The current row's task errors (NaN: no such task in the active controller).
    task_row: Vec<f64>,
}

impl TrajectoryCsv {
    /// Creates `path` and writes the header; one row every `every` ticks (≥ 1); a column per
    /// name of `task_names` (duplicates share one).
    pub fn create(
        path: &Path,
        q_names: &[String],
        task_names: &[String],
        every: usize,
    ) -> Result<TrajectoryCsv, ExecError> {
        let io = |source| ExecError::Io {
            path: path.to_path_buf(),
            source,
        };
        let mut out = BufWriter::new(AtomicFile::create(path).map_err(io)?);
        write!(out, "time_s,segment,controller").map_err(io)?;
        for n in q_names {
            write!(out, ",{}", csv_field(n)).map_err(io)?;
        }
        let mut task_column = HashMap::new();
        for n in task_names {
            let next = task_column.len();
            if let std::collections::hash_map::Entry::Vacant(e) = task_column.entry(n.clone()) {
                e.insert(next);
                write!(out, ",{}", csv_field(&format!("error:{n}"))).map_err(io)?;
            }
        }
        writeln!(out).map_err(io)?;
        Ok(TrajectoryCsv {
            out,
            path: path.to_path_buf(),
            every: every.max(1),
            ticks: 0,
            rows: 0,
            task_row: vec![f64::NAN; task_column.len()],
            task_column,
        })
    }

    /// Rows written so far.
    pub fn rows(&self) -> usize {
        self.rows
    }

    /// Logs one tick (every `every`-th one is written).
    pub fn write_tick(&mut self, tick: &TickRecord<'_>) -> Result<(), ExecError> {
        self.ticks += 1;
        if (self.ticks - 1) % self.every != 0 {
            return Ok(());
        }
        let path = &self.path;
        let io = |source| ExecError::Io {
            path: path.clone(),
            source,
        };
        let o = &mut self.out;
        write!(
            o,
            "{:.4},{},{}",
            tick.t_s,
            tick.segment,
            csv_field(tick.controller)
        )
        .map_err(io)?;
        for x in tick.q {
            write!(o, ",{x:.6}").map_err(io)?;
        }
        self.task_row.fill(f64::NAN);
        let mut unknown = None;
        for (n, e) in tick.task_names.iter().zip(tick.task_errors) {
            match self.task_column.get(n) {
                Some(&c) => self.task_row[c] = *e,
                None => unknown = unknown.or(Some(n)),
            }
        }
        for e in &self.task_row {
            if e.is_nan() {
                write!(o, ",").map_err(io)?;
            } else {
                write!(o, ",{e:.6e}").map_err(io)?;
            }
        }
        writeln!(o).map_err(io)?;
        self.rows += 1;
        if let Some(task) = unknown {
            return Err(ExecError::UnknownTask {
                path: path.clone(),
                task: task.clone(),
            });
        }
        Ok(())
    }

    /// Flushes the rows written so far into the temporary file.
    pub fn flush(&mut self) -> Result<(), ExecError> {
        self.out.flush().map_err(|source| ExecError::Io {
            path: self.path.clone(),
            source,
        })
    }

    /// Flushes and renames the file into place (idempotent; later rows are refused).
    pub fn finish(&mut self) -> Result<(), ExecError> {
        self.flush()?;
        self.out.get_mut().commit().map_err(|source| ExecError::Io {
            path: self.path.clone(),
            source,
        })
    }
}

/// A CSV field, quoted when it holds a comma, quote or newline.
fn csv_field(s: &str) -> std::borrow::Cow<'_, str> {
    if s.contains([',', '"', '\n']) {
        format!("\"{}\"", s.replace('"', "\"\"")).into()
    } else {
        s.into()
    }
}
