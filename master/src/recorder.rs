//! Recording of chosen variables at communication points, and CSV output.
//!
//! Rows are stored in memory as f64 (Integer and Enumeration exactly, Boolean as 0/1) so
//! that recording costs one `fmi2Get*` call per type and component, no formatting and no
//! allocation (reserve the rows up front with [`Recorder::reserve`]). [`Recorder::write_csv`]
//! prints every number with Rust's shortest round-trip formatting without exponent (`{}`),
//! so the file is exact and readable by pandas and FMPy's `read_csv`.
//!
//! Besides the scalars of the 2.0 types (Real, Integer, Enumeration, Boolean, which take
//! the fast path above), any variable of FMI 3.0 is recorded: Float32 with the Reals, the
//! other integer widths and arrays through one call per variable (exact up to 2^53, an
//! array as one column per element, `name[1]`, `name[2]`, ...), and String and Binary
//! values (Binary as hex) as text, kept beside the numbers (their f64 cell is NaN) and
//! quoted in the CSV as needed. A Clock has no value to record: naming one is an error,
//! and the default recordings leave clocks out ([`crate::ModelInfo::recordable_outputs`]).

use std::io::Write;

use crate::csv_out::CsvWriter;
use crate::model::{FmiVersion, Kind, Type, Variable};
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
    /// Variables read one by one (other 3.0 numbers, arrays) and their first column.
    wide: Vec<(Variable, usize)>,
    /// String and Binary variables and their first column (their values are appended to
    /// the text slots in this order, which is the order of the columns).
    texts: Vec<(Variable, usize)>,
}

#[derive(Debug, Clone)]
pub struct Recorder {
    headers: Vec<String>,
    /// One per component, in the order of the slaves passed to [`Recorder::record`].
    gathers: Vec<Gather>,
    data: Vec<f64>,
    /// The text slot of each column (None for numbers), and the text values, row by row.
    text_slot: Vec<Option<usize>>,
    text_data: Vec<String>,
    /// Set when a component ended the run before its stop time (the last row is then at
    /// its last successful time).
    pub ended: Option<crate::Ended>,
}

impl Recorder {
    /// A recorder for `components`: `(slave, variable names)` each. Columns are `time`,
    /// then `<instance>.<name>` in the order given.
    pub fn new(components: &[(&Slave, Vec<String>)]) -> Result<Recorder, Error> {
        let mut headers = vec!["time".to_owned()];
        let mut text_slot = vec![None];
        let mut n_text = 0;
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
                let text = matches!(var.kind, Kind::String | Kind::Binary);
                for element in element_names(var) {
                    headers.push(format!("{}.{}{element}", slave.name(), name));
                    text_slot.push(text.then(|| {
                        n_text += 1;
                        n_text - 1
                    }));
                }
                let v3 = slave.version() == FmiVersion::V3;
                let fast = !var.is_array()
                    && (!v3
                        || matches!(
                            var.ty,
                            Type::Int32
                                | Type::Enumeration
                                | Type::Float64
                                | Type::Float32
                                | Type::Boolean
                        ));
                match var.kind {
                    Kind::Clock => {
                        return Err(Error::new(
                            slave.name(),
                            "record",
                            format!("{name}: a Clock has no value to record"),
                        ));
                    }
                    Kind::String | Kind::Binary => g.texts.push((var.clone(), col)),
                    _ if !fast => g.wide.push((var.clone(), col)),
                    Kind::Real => {
                        g.real_vrs.push(var.vr);
                        g.real_cols.push(col);
                    }
                    Kind::Integer | Kind::Enumeration => {
                        g.int_vrs.push(var.vr);
                        g.int_cols.push(col);
                    }
                    Kind::Boolean => {
                        g.bool_vrs.push(var.vr);
                        g.bool_cols.push(col);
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
            text_slot,
            text_data: Vec::new(),
            ended: None,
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
        self.text_data.clear();
        self.ended = None;
    }

    /// Value references of the variables recorded of component `k` when they are all
    /// Real scalars (then [`Recorder::record_with`] can fill its columns), else `None`.
    pub fn real_only_vrs(&self, k: usize) -> Option<&[u32]> {
        let g = self.gathers.get(k)?;
        (g.int_vrs.is_empty() && g.bool_vrs.is_empty() && g.wide.is_empty() && g.texts.is_empty())
            .then_some(g.real_vrs.as_slice())
    }

    /// The text of column `j` in row `i`, for String and Binary columns.
    pub fn text(&self, i: usize, j: usize) -> Option<&str> {
        let n = self.text_slot.iter().flatten().count();
        let k = (*self.text_slot.get(j)?)?;
        self.text_data.get(i * n + k).map(String::as_str)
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
        let text_start = self.text_data.len();
        for (g, slave) in self.gathers.iter_mut().zip(slaves) {
            result = Self::gather(g, slave, row);
            if result.is_ok() && !g.texts.is_empty() {
                result = Self::gather_texts(g, slave, &mut self.text_data);
            }
            if result.is_err() {
                break;
            }
        }
        if result.is_err() {
            self.data.truncate(start);
            self.text_data.truncate(text_start);
        }
        result.map_err(|e| e.at(t))
    }

    /// The String and Binary values of one component, appended in slot order (the slots
    /// of a row are numbered component by component, as the columns).
    #[cold]
    fn gather_texts(g: &Gather, slave: &Slave, out: &mut Vec<String>) -> Result<(), Error> {
        for (var, _) in &g.texts {
            out.extend(slave.get_texts(var)?);
        }
        Ok(())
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
        for (var, c) in &g.wide {
            slave.get_values(var, &mut row[*c..*c + var.len()])?;
        }
        for (var, c) in &g.texts {
            row[*c..*c + var.len()].fill(f64::NAN);
        }
        Ok(())
    }

    /// Write the header and every recorded row as CSV (text values quoted as needed).
    pub fn write_csv(&self, w: &mut impl Write) -> std::io::Result<()> {
        let mut out = CsvWriter::new(w);
        out.row(&self.headers)?;
        let n_text = self.text_slot.iter().flatten().count();
        for i in 0..self.rows() {
            for (x, slot) in self.row(i).iter().zip(&self.text_slot) {
                match slot {
                    Some(k) => out.text(&self.text_data[i * n_text + k])?,
                    None => out.cell(x)?,
                }
            }
            out.end_row()?;
        }
        out.flush()
    }
}

/// The column suffixes of a variable: none for a scalar, `[i]` (1-based, `[i,j]` for
/// more dimensions, the last varying fastest) for each element of an array.
fn element_names(var: &Variable) -> Vec<String> {
    if !var.is_array() {
        return vec![String::new()];
    }
    let mut names = Vec::with_capacity(var.len());
    for k in 0..var.len() {
        let (mut rest, mut index) = (k, Vec::new());
        for &d in var.dims.iter().rev() {
            index.push((rest % d.max(1) + 1).to_string());
            rest /= d.max(1);
        }
        index.reverse();
        names.push(format!("[{}]", index.join(",")));
    }
    names
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::model::{Causality, Variability};

    #[test]
    fn array_columns_are_numbered_from_one_last_index_fastest() {
        let mut v = Variable {
            name: "m".into(),
            vr: 0,
            kind: Kind::Real,
            ty: Type::Float64,
            dims: vec![2, 3],
            causality: Causality::Output,
            variability: Variability::Continuous,
            unit: None,
            start: None,
            declared_type: None,
            description: None,
            dependencies: None,
        };
        assert_eq!(
            element_names(&v),
            ["[1,1]", "[1,2]", "[1,3]", "[2,1]", "[2,2]", "[2,3]"]
        );
        v.dims.clear();
        assert_eq!(element_names(&v), [""]);
    }
}
