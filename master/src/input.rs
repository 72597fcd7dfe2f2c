//! Inputs over time from a CSV file: a `time` column, then one column per input.
//!
//! Values are interpolated linearly between rows and held constant before the first and
//! after the last row. Rows with equal times give a jump: at that instant the later row
//! applies. Reading is allocation-free and O(1) per step for increasing times (a cursor
//! remembers the current row).

use std::path::Path;

#[derive(Debug, Clone)]
pub struct InputTable {
    /// Column names after `time`.
    pub names: Vec<String>,
    times: Vec<f64>,
    /// `columns[j][i]`: column `j` at row `i`.
    columns: Vec<Vec<f64>>,
    cursor: usize,
}

impl InputTable {
    pub fn read(path: impl AsRef<Path>) -> Result<InputTable, String> {
        let path = path.as_ref();
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        InputTable::parse(&text).map_err(|e| format!("{}: {e}", path.display()))
    }

    /// Parse CSV text (comma-separated, header line first, `time` first; quoting and blank
    /// lines as the `csv` crate reads them).
    pub fn parse(text: &str) -> Result<InputTable, String> {
        let mut reader = csv::ReaderBuilder::new()
            .trim(csv::Trim::All)
            .flexible(true) // a short or long row gets our message naming the line
            .from_reader(text.as_bytes());
        let mut names: Vec<String> = reader
            .headers()
            .map_err(|e| e.to_string())?
            .iter()
            .map(str::to_owned)
            .collect();
        if names.is_empty() {
            return Err("empty input file".into());
        }
        if names[0] != "time" {
            return Err(format!(
                "the first column must be \"time\", found {:?}",
                names[0]
            ));
        }
        names.remove(0);
        if names.is_empty() {
            return Err("no input columns after \"time\"".into());
        }
        let mut times = Vec::new();
        let mut columns = vec![Vec::new(); names.len()];
        // The line of the last record's start and its byte offset: newlines are counted
        // from there on, so finding every record's line is linear in the file size.
        let bytes = text.as_bytes();
        let (mut counted_to, mut line) = (0usize, 1usize);
        for record in reader.records() {
            let record = record.map_err(|e| e.to_string())?;
            // The file's line (1-based, blank lines counted): the crate's line counter and
            // byte offset both start a record at the blank lines it skips before it.
            let mut start = record
                .position()
                .map_or(0, |p| p.byte() as usize)
                .clamp(counted_to, bytes.len());
            while start < bytes.len() && matches!(bytes[start], b'\n' | b'\r') {
                start += 1;
            }
            line += bytes[counted_to..start]
                .iter()
                .filter(|&&c| c == b'\n')
                .count();
            counted_to = start;
            if record.len() != names.len() + 1 {
                return Err(format!(
                    "line {line}: {} fields, expected {}",
                    record.len(),
                    names.len() + 1
                ));
            }
            for (j, f) in record.iter().enumerate() {
                let col = if j == 0 { "time" } else { &names[j - 1] };
                let x: f64 = f
                    .parse()
                    .map_err(|_| format!("line {line}, column {col}: {f:?} is not a number"))?;
                if !x.is_finite() {
                    return Err(format!("line {line}, column {col}: {x} is not finite"));
                }
                if j == 0 {
                    if times.last().is_some_and(|&t| x < t) {
                        return Err(format!("line {line}: time {x} decreases"));
                    }
                    times.push(x);
                } else {
                    columns[j - 1].push(x);
                }
            }
        }
        if times.is_empty() {
            return Err("no data rows".into());
        }
        Ok(InputTable {
            names,
            times,
            columns,
            cursor: 0,
        })
    }

    pub fn column(&self, name: &str) -> Option<usize> {
        self.names.iter().position(|n| n == name)
    }

    /// Last row `i` with `times[i] <= t` (0 if `t` is before the first row).
    #[inline]
    fn locate(&self, t: f64, mut i: usize) -> usize {
        if i >= self.times.len() || self.times[i] > t {
            return self.times.partition_point(|&x| x <= t).saturating_sub(1);
        }
        while i + 1 < self.times.len() && self.times[i + 1] <= t {
            i += 1;
        }
        i
    }

    /// Where `t` falls from row `i` (its [`InputTable::locate`]): the row and the weight of
    /// the next one, `None` where the table holds row `i` (before the first row, after the
    /// last). Once per sample for all its columns.
    #[inline]
    fn segment(&self, i: usize, t: f64) -> (usize, Option<f64>) {
        let ts = &self.times;
        if t <= ts[0] || i + 1 >= ts.len() {
            return (i, None);
        }
        (i, Some((t - ts[i]) / (ts[i + 1] - ts[i])))
    }

    /// Column `j` on the segment of [`InputTable::segment`].
    #[inline(always)]
    fn at(&self, j: usize, (i, w): (usize, Option<f64>)) -> f64 {
        let xs = &self.columns[j];
        match w {
            None => xs[i],
            Some(w) => xs[i] + w * (xs[i + 1] - xs[i]),
        }
    }

    #[inline]
    fn interpolate(&self, j: usize, i: usize, t: f64) -> f64 {
        self.at(j, self.segment(i, t))
    }

    /// Column `j` at time `t`.
    pub fn value(&mut self, j: usize, t: f64) -> f64 {
        self.cursor = self.locate(t, self.cursor);
        self.interpolate(j, self.cursor, t)
    }

    /// Columns `cols` at time `t` into `values`, and, if `slopes` is given, their mean slope
    /// over `[t, t + h]`: `(u(t + h) - u(t)) / h`. That slope is the first-order input
    /// derivative handed to FMUs that interpolate inputs: it equals the table's slope when
    /// the step lies within one segment, and makes the FMU's input reach the table value at
    /// `t + h` exactly when it does not.
    #[inline]
    pub fn sample(
        &mut self,
        t: f64,
        h: f64,
        cols: &[usize],
        values: &mut [f64],
        slopes: Option<&mut [f64]>,
    ) {
        self.cursor = self.locate(t, self.cursor);
        let at_t = self.segment(self.cursor, t);
        for (v, &j) in values.iter_mut().zip(cols) {
            *v = self.at(j, at_t);
        }
        if let Some(slopes) = slopes {
            let at_end = self.segment(self.locate(t + h, self.cursor), t + h);
            for ((d, &j), v) in slopes.iter_mut().zip(cols).zip(values.iter()) {
                *d = if h > 0.0 {
                    (self.at(j, at_end) - v) / h
                } else {
                    0.0
                };
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interpolates_holds_and_jumps() {
        let mut t = InputTable::parse("time,a\n0,0\n1,2\n1,5\n3,1\n").unwrap();
        assert_eq!(t.value(0, -1.0), 0.0);
        assert_eq!(t.value(0, 0.5), 1.0);
        assert_eq!(t.value(0, 1.0), 5.0); // the later of two equal-time rows
        assert_eq!(t.value(0, 2.0), 3.0);
        assert_eq!(t.value(0, 9.0), 1.0);
        assert_eq!(t.value(0, 0.25), 0.5); // going back in time
        let (mut v, mut d) = ([0.0], [0.0]);
        t.sample(1.5, 1.0, &[0], &mut v, Some(&mut d));
        assert_eq!((v[0], d[0]), (4.0, -2.0));
        t.sample(0.5, 1.0, &[0], &mut v, Some(&mut d)); // across the jump: secant
        assert_eq!((v[0], d[0]), (1.0, 3.0));
    }

    #[test]
    fn reads_quoted_headers_blank_lines_and_spaces() {
        let mut t = InputTable::parse("\"time\",\"z r\"\n\n0, 1\n\n2 ,3\n").unwrap();
        assert_eq!(t.names, ["z r"]);
        assert_eq!(t.value(0, 1.0), 2.0);
        let e = InputTable::parse("time,a\n0,1\n\n1,x\n").unwrap_err();
        assert!(e.starts_with("line 4,"), "{e}");
    }

    #[test]
    fn rejects_bad_files_naming_the_problem() {
        for (text, needle) in [
            ("x,a\n0,1\n", "time"),
            ("time,a\n0,1\n1,x\n", "column a"),
            ("time,a\n1,1\n0,1\n", "decreases"),
            ("time,a\n0,1,2\n", "fields"),
            ("time,a\n", "no data"),
            ("", "empty"),
            ("time\n0\n", "no input columns"),
            ("time,a\n0,inf\n", "not finite"),
        ] {
            let e = InputTable::parse(text).unwrap_err();
            assert!(e.contains(needle), "{text:?}: {e}");
        }
    }
}
