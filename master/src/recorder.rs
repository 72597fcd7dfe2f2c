//! Recording of chosen variables at communication points, and CSV output.
//!
//! Rows are stored in memory as f64 (Integer and Enumeration exactly, Boolean as 0/1) so
//! that recording costs one `fmi2Get*` call per type and component, no formatting and no
//! allocation (reserve the rows up front with [`Recorder::reserve`]). [`Recorder::write_csv`]
//! prints every number with Rust's shortest round-trip formatting without exponent (`{}`),
//! so the file is exact and readable by pandas and FMPy's `read_csv`.

use std::io::Write;

use crate::model::Kind;
use crate::{Error, Slave};

/// What a component contributes to each row: value references of one type and the columns
/// they go to.
#[derive(Debug, Clone, Default)]
struct Gather {
    real_vrs: Vec<u32>,
    real_cols: Vec<usize>,
    /// The first of `real_cols` when they are consecutive: `fmi2GetReal` then writes
    /// straight into the row, without `real_buf`.
    real_start: Option<usize>,
    real_buf: Vec<f64>,
    int_vrs: Vec<u32>,
    int_cols: Vec<usize>,
    int_buf: Vec<i32>,
    bool_vrs: Vec<u32>,
    bool_cols: Vec<usize>,
    bool_buf: Vec<i32>,
}

#[derive(Debug, Clone)]
pub struct Recorder {
    headers: Vec<String>,
    /// One per component, in the order of the slaves passed to [`Recorder::record`].
    gathers: Vec<Gather>,
    data: Vec<f64>,
}

impl Recorder {
    /// A recorder for `components`: `(slave, variable names)` each. Columns are `time`,
    /// then `<instance>.<name>` in the order given.
    pub fn new(components: &[(&Slave, Vec<String>)]) -> Result<Recorder, Error> {
        let mut headers = vec!["time".to_owned()];
        let mut gathers = Vec::new();
        for (slave, names) in components {
            let mut g = Gather::default();
            for name in names {
                let var = slave.info.variable(name).ok_or_else(|| {
                    Error::new(
                        slave.name(),
                        "record",
                        format!("no variable named \"{name}\""),
                    )
                })?;
                let col = headers.len();
                headers.push(format!("{}.{}", slave.name(), name));
                match var.kind {
                    Kind::Real => (g.real_vrs.push(var.vr), g.real_cols.push(col)),
                    Kind::Integer | Kind::Enumeration => {
                        (g.int_vrs.push(var.vr), g.int_cols.push(col))
                    }
                    Kind::Boolean => (g.bool_vrs.push(var.vr), g.bool_cols.push(col)),
                    Kind::String => {
                        return Err(Error::new(
                            slave.name(),
                            "record",
                            format!("{name}: String variables cannot be recorded"),
                        ));
                    }
                };
            }
            g.real_buf = vec![0.0; g.real_vrs.len()];
            g.real_start = g
                .real_cols
                .first()
                .copied()
                .filter(|&c0| g.real_cols.iter().enumerate().all(|(k, &c)| c == c0 + k));
            g.int_buf = vec![0; g.int_vrs.len()];
            g.bool_buf = vec![0; g.bool_vrs.len()];
            gathers.push(g);
        }
        Ok(Recorder {
            headers,
            gathers,
            data: Vec::new(),
        })
    }

    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// Make room for `rows` more rows, so that recording does not allocate.
    pub fn reserve(&mut self, rows: usize) {
        self.data.reserve(rows * self.headers.len());
    }

    pub fn rows(&self) -> usize {
        self.data.len() / self.headers.len()
    }

    /// Row `i` (time first).
    pub fn row(&self, i: usize) -> &[f64] {
        let n = self.headers.len();
        &self.data[i * n..(i + 1) * n]
    }

    /// Values of column `header` (e.g. `"tire.x_r"`) over all rows.
    pub fn column(&self, header: &str) -> Option<Vec<f64>> {
        let j = self.headers.iter().position(|h| h == header)?;
        Some((0..self.rows()).map(|i| self.row(i)[j]).collect())
    }

    /// Forget the rows (keeps the memory).
    pub fn clear(&mut self) {
        self.data.clear();
    }

    /// Value references of the variables recorded of component `k` when they are all
    /// Real (then [`Recorder::record_with`] can fill its columns), else `None`.
    pub fn real_only_vrs(&self, k: usize) -> Option<&[u32]> {
        let g = self.gathers.get(k)?;
        (g.int_vrs.is_empty() && g.bool_vrs.is_empty()).then_some(g.real_vrs.as_slice())
    }

    /// Append the row at time `t` from values the caller has already read:
    /// `value(k, i)` is the i-th variable of [`Recorder::real_only_vrs`]`(k)`. Saves the
    /// `fmi2GetReal` calls of [`Recorder::record`] when the master reads those outputs anyway.
    #[inline]
    pub fn record_with(&mut self, t: f64, mut value: impl FnMut(usize, usize) -> f64) {
        let start = self.data.len();
        self.data.resize(start + self.headers.len(), 0.0);
        let row = &mut self.data[start..];
        row[0] = t;
        for (k, g) in self.gathers.iter().enumerate() {
            for (i, &c) in g.real_cols.iter().enumerate() {
                row[c] = value(k, i);
            }
        }
    }

    /// Append the row at time `t`, reading `slaves[k]` for component `k`. On error nothing is
    /// appended.
    #[inline]
    pub fn record<'a>(
        &mut self,
        t: f64,
        slaves: impl IntoIterator<Item = &'a Slave>,
    ) -> Result<(), Error> {
        let start = self.data.len();
        self.data.resize(start + self.headers.len(), 0.0);
        let row = &mut self.data[start..];
        row[0] = t;
        let mut result = Ok(());
        for (g, slave) in self.gathers.iter_mut().zip(slaves) {
            result = Self::gather(g, slave, row);
            if result.is_err() {
                break;
            }
        }
        if result.is_err() {
            self.data.truncate(start);
        }
        result.map_err(|e| e.at(t))
    }

    #[inline]
    fn gather(g: &mut Gather, slave: &Slave, row: &mut [f64]) -> Result<(), Error> {
        if let Some(c) = g.real_start {
            slave.get_real(&g.real_vrs, &mut row[c..c + g.real_vrs.len()])?;
        } else if !g.real_vrs.is_empty() {
            slave.get_real(&g.real_vrs, &mut g.real_buf)?;
            for (&c, &x) in g.real_cols.iter().zip(&g.real_buf) {
                row[c] = x;
            }
        }
        if !g.int_vrs.is_empty() {
            slave.get_integer(&g.int_vrs, &mut g.int_buf)?;
            for (&c, &x) in g.int_cols.iter().zip(&g.int_buf) {
                row[c] = x as f64;
            }
        }
        if !g.bool_vrs.is_empty() {
            slave.get_boolean(&g.bool_vrs, &mut g.bool_buf)?;
            for (&c, &x) in g.bool_cols.iter().zip(&g.bool_buf) {
                row[c] = (x != 0) as i32 as f64;
            }
        }
        Ok(())
    }

    /// Write the header and every recorded row as CSV.
    pub fn write_csv(&self, w: &mut impl Write) -> std::io::Result<()> {
        let quoted: Vec<String> = self
            .headers
            .iter()
            .map(|h| {
                if h.contains([',', '"']) {
                    format!("\"{}\"", h.replace('"', "\"\""))
                } else {
                    h.clone()
                }
            })
            .collect();
        writeln!(w, "{}", quoted.join(","))?;
        for i in 0..self.rows() {
            for (j, x) in self.row(i).iter().enumerate() {
                if j > 0 {
                    w.write_all(b",")?;
                }
                write!(w, "{x}")?;
            }
            w.write_all(b"\n")?;
        }
        w.flush()
    }
}
