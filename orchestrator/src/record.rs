//! Recorders: a time-series CSV (one column per recorded variable, unit in the header), a
//! farm summary (`summary.json`), and a progress line on a terminal.
//!
//! The CSV is written through a buffer flushed at the end and after a failure, one whole row at
//! a time, so a run that stops early leaves a valid file whose last row is complete.

use crate::master::{Observer, Plan};
use std::io::Write;

/// Writes the recorded columns every `every` ticks.
pub struct CsvRecorder {
    out: std::io::BufWriter<std::fs::File>,
    columns: Vec<usize>,
    every: u64,
    line: String,
    rows: u64,
}

impl CsvRecorder {
    /// Creates `path` and writes the header.
    ///
    /// # Errors
    /// I/O.
    pub fn create(path: &std::path::Path, plan: &Plan) -> std::io::Result<Self> {
        let mut out = std::io::BufWriter::new(std::fs::File::create(path)?);
        let mut header = String::from("time [s]");
        for (name, _) in &plan.record {
            header.push(',');
            header.push_str(&csv_field(name));
        }
        writeln!(out, "{header}")?;
        Ok(Self {
            out,
            columns: plan.record.iter().map(|r| r.1).collect(),
            every: plan.record_every,
            line: String::with_capacity(4096),
            rows: 0,
        })
    }

    /// Rows written.
    pub fn rows(&self) -> u64 {
        self.rows
    }
}

fn csv_field(s: &str) -> String {
    if s.contains(',') || s.contains('"') {
        format!("\"{}\"", s.replace('"', "\"\""))
    } else {
        s.to_string()
    }
}

impl Observer for CsvRecorder {
    fn observe(&mut self, tick: u64, t: f64, bus: &[f64]) -> std::io::Result<()> {
        if tick % self.every != 0 {
            return Ok(());
        }
        use std::fmt::Write as _;
        self.line.clear();
        let _ = write!(self.line, "{t}");
        for c in &self.columns {
            // Shortest representation that round-trips: byte-identical for identical runs.
            let _ = write!(self.line, ",{}", bus[*c]);
        }
        self.line.push('\n');
        self.out.write_all(self.line.as_bytes())?;
        self.rows += 1;
        Ok(())
    }

    fn finish(&mut self, _t: f64, _completed: bool) -> std::io::Result<()> {
        self.out.flush()
    }
}

/// A progress line on stderr when it is a terminal.
pub struct Progress {
    ticks: u64,
    last: std::time::Instant,
    enabled: bool,
}

impl Progress {
    /// For a run of `ticks` steps.
    pub fn new(ticks: u64) -> Self {
        use std::io::IsTerminal;
        Self {
            ticks,
            last: std::time::Instant::now(),
            enabled: std::io::stderr().is_terminal(),
        }
    }
}

impl Observer for Progress {
    fn observe(&mut self, tick: u64, t: f64, _bus: &[f64]) -> std::io::Result<()> {
        if self.enabled && (self.last.elapsed().as_millis() > 200 || tick == self.ticks) {
            self.last = std::time::Instant::now();
            let pct = 100.0 * tick as f64 / self.ticks.max(1) as f64;
            let bar = (pct / 5.0) as usize;
            eprint!(
                "\r[{}{}] {pct:5.1} %  t = {t:.0} s ",
                "#".repeat(bar),
                ".".repeat(20 - bar.min(20))
            );
        }
        Ok(())
    }

    fn finish(&mut self, _t: f64, _completed: bool) -> std::io::Result<()> {
        if self.enabled {
            eprintln!();
        }
        Ok(())
    }
}
