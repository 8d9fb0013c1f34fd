//! Recorders: a time-series CSV (one column per recorded variable, unit in the header) and a
//! progress bar on a terminal.
//!
//! The header goes through the `csv` crate (a name with a comma or a quote is quoted, and
//! the orchestrator's `plot::Series::read` reads it back); rows are encoded directly: numbers as below,
//! String outputs always quoted. Numbers are written with Rust's `Display` for
//! `f64` — the shortest text that reads back to the same bits, `0` for zero — so identical runs
//! give identical bytes. Each row is encoded whole, then handed to a file buffer flushed at the
//! end and after a failure, so a run that stops early leaves a valid file whose last row is
//! complete.

use crate::master::{Bus, Column, Observer, Plan};
use std::io::Write;

/// The header cell of the time column.
pub const TIME_COLUMN: &str = "time [s]";

/// Writes the recorded columns every `every` ticks.
pub struct CsvRecorder {
    out: std::io::BufWriter<std::fs::File>,
    /// The row being encoded.
    line: Vec<u8>,
    columns: Vec<Column>,
    every: u64,
    /// The last tick (its row is written whatever the interval: the file ends at the stop time).
    last: u64,
    number: String,
    rows: u64,
}

impl CsvRecorder {
    /// Creates `path` and writes the header.
    ///
    /// # Errors
    /// I/O.
    pub fn create(path: &std::path::Path, plan: &Plan) -> std::io::Result<Self> {
        let mut rec = Self {
            out: std::io::BufWriter::new(std::fs::File::create(path)?),
            line: Vec::with_capacity(4096),
            columns: plan.record.iter().map(|r| r.1).collect(),
            every: plan.record_every,
            last: plan.ticks,
            number: String::with_capacity(32),
            rows: 0,
        };
        let header =
            std::iter::once(TIME_COLUMN).chain(plan.record.iter().map(|(name, _)| name.as_str()));
        let mut row = row_writer(&mut rec.line);
        row.write_record(header)?;
        row.flush()?;
        drop(row);
        rec.emit_row()?;
        Ok(rec)
    }

    /// Rows written.
    pub fn rows(&self) -> u64 {
        self.rows
    }

    /// Moves the encoded row into the file buffer (whole rows only).
    fn emit_row(&mut self) -> std::io::Result<()> {
        self.out.write_all(&self.line)?;
        self.line.clear();
        Ok(())
    }
}

/// A CSV writer that encodes one row into `line`.
fn row_writer(line: &mut Vec<u8>) -> csv::Writer<&mut Vec<u8>> {
    csv::WriterBuilder::new()
        .buffer_capacity(1024)
        .from_writer(line)
}

impl Observer for CsvRecorder {
    fn observe(&mut self, tick: u64, t: f64, bus: Bus<'_>) -> std::io::Result<()> {
        if !tick.is_multiple_of(self.every) && tick != self.last {
            return Ok(());
        }
        self.write_row(t, bus)
    }

    fn observe_last(&mut self, _tick: u64, t: f64, bus: Bus<'_>) -> std::io::Result<()> {
        self.write_row(t, bus)
    }

    fn finish(&mut self, _t: f64, _completed: bool) -> std::io::Result<()> {
        self.out.flush()
    }
}

impl CsvRecorder {
    /// One row: the time and every column. Numbers never need quoting; Strings are always
    /// quoted (a quote inside doubled), so a String that looks like a number stays one.
    fn write_row(&mut self, t: f64, bus: Bus<'_>) -> std::io::Result<()> {
        use std::fmt::Write as _;
        self.number.clear();
        let _ = write!(self.number, "{t}");
        self.line.extend_from_slice(self.number.as_bytes());
        for c in &self.columns {
            self.line.push(b',');
            match c {
                Column::Number(s) => {
                    self.number.clear();
                    let _ = write!(self.number, "{}", bus.values[*s]);
                    self.line.extend_from_slice(self.number.as_bytes());
                }
                Column::Text(s) => {
                    self.line.push(b'"');
                    for b in bus.texts[*s].bytes() {
                        if b == b'"' {
                            self.line.push(b'"');
                        }
                        self.line.push(b);
                    }
                    self.line.push(b'"');
                }
            }
        }
        self.line.push(b'\n');
        self.emit_row()?;
        self.rows += 1;
        Ok(())
    }
}

/// A progress bar on stderr while a run steps, drawn only when stderr is a terminal (nothing
/// reaches a CI log).
pub struct Progress {
    bar: Option<indicatif::ProgressBar>,
}

impl Progress {
    /// For a run of `ticks` steps.
    pub fn new(ticks: u64) -> Self {
        use std::io::IsTerminal;
        let bar = std::io::stderr().is_terminal().then(|| {
            let bar = indicatif::ProgressBar::new(ticks);
            bar.set_style(
                indicatif::ProgressStyle::with_template(
                    "[{bar:20}] {percent:>3} %  {msg}  ({eta} left)",
                )
                .unwrap_or_else(|_| indicatif::ProgressStyle::default_bar())
                .progress_chars("#>."),
            );
            bar
        });
        Self { bar }
    }
}

impl Observer for Progress {
    fn observe(&mut self, tick: u64, t: f64, _bus: Bus<'_>) -> std::io::Result<()> {
        if let Some(bar) = &self.bar {
            bar.set_position(tick);
            // The message is redrawn at the bar's own rate; format only now and then.
            if tick.is_multiple_of(100) || tick == bar.length().unwrap_or(0) {
                bar.set_message(format!("t = {t:.0} s"));
            }
        }
        Ok(())
    }

    fn finish(&mut self, _t: f64, _completed: bool) -> std::io::Result<()> {
        // The command's own report follows (or the error): the bar has done its job.
        if let Some(bar) = self.bar.take() {
            bar.finish_and_clear();
        }
        Ok(())
    }
}
