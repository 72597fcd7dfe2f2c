//! The one CSV writer of the master (recordings, study results, study series), on the
//! `csv` crate that also reads the input tables: RFC 4180 quoting (a field with a comma, a
//! quote or a line break is quoted, quotes doubled), `\n` line ends, numbers written by
//! the caller's format (`{}` for recordings: shortest round trip; `{:e}` for studies).

use std::fmt::{Display, Write as _};
use std::io::{self, Write};

pub struct CsvWriter<W: Write> {
    w: csv::Writer<W>,
    cell: String,
}

fn io_error(e: csv::Error) -> io::Error {
    match e.into_kind() {
        csv::ErrorKind::Io(e) => e,
        other => io::Error::other(format!("{other:?}")),
    }
}

impl<W: Write> CsvWriter<W> {
    pub fn new(w: W) -> Self {
        CsvWriter {
            w: csv::WriterBuilder::new().from_writer(w),
            cell: String::new(),
        }
    }

    /// A text field, quoted when it needs to be.
    pub fn text(&mut self, s: &str) -> io::Result<()> {
        self.w.write_field(s).map_err(io_error)
    }

    /// A field of anything printable (a number with its format: `format_args!("{x:e}")`).
    pub fn cell(&mut self, x: impl Display) -> io::Result<()> {
        self.cell.clear();
        // Writing to a String cannot fail.
        let _ = write!(self.cell, "{x}");
        self.w.write_field(&self.cell).map_err(io_error)
    }

    /// A whole row of text fields.
    pub fn row<S: AsRef<str>>(&mut self, fields: impl IntoIterator<Item = S>) -> io::Result<()> {
        for f in fields {
            self.text(f.as_ref())?;
        }
        self.end_row()
    }

    pub fn end_row(&mut self) -> io::Result<()> {
        self.w.write_record(None::<&[u8]>).map_err(io_error)
    }

    pub fn flush(&mut self) -> io::Result<()> {
        self.w.flush()
    }
}

/// `s` on one line (line breaks become spaces), for the message cells of a study.
pub fn one_line(s: &str) -> String {
    s.replace("\r\n", " ").replace('\n', " ")
}

#[cfg(test)]
mod tests {
    use super::*;

    /// RFC 4180 quoting, and exactly the bytes of the hand-written writers it replaced:
    /// a field is quoted only when it holds a comma, a quote or a line break.
    #[test]
    fn fields_are_quoted_only_when_needed() {
        let mut v = Vec::new();
        let mut w = CsvWriter::new(&mut v);
        w.row(["time", "a.x", "a,b", "say \"hi\"", ""]).unwrap();
        w.cell(0.1).unwrap();
        w.cell(format_args!("{:e}", 1500.0)).unwrap();
        w.text("two\nlines").unwrap();
        w.text(&one_line("two\nlines")).unwrap();
        w.text("").unwrap();
        w.end_row().unwrap();
        w.flush().unwrap();
        drop(w);
        assert_eq!(
            String::from_utf8(v).unwrap(),
            "time,a.x,\"a,b\",\"say \"\"hi\"\"\",\n0.1,1.5e3,\"two\nlines\",two lines,\n"
        );
    }
}
