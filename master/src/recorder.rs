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
//!
//! A recorder can also reduce columns as the rows come ([`Recorder::fold`]): a study that
//! reduces a run to peaks or RMS values keeps running [`Running`] accumulators instead of
//! storing every row, and stores only the columns it still needs whole (time histories,
//! settling times). [`Running`] is the one implementation of those reductions: the study's
//! reductions of stored columns run the same code sample by sample, so both give the same
//! bits. A fold can also keep only the last rows of a run ([`Folds::last`], a ring of rows):
//! a measurement over the end of a run (a frequency sweep's last periods) then stores those
//! rows and no others.

use std::io::Write;

use serde::Deserialize;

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
    /// The stored columns (all the recorded columns unless [`Recorder::fold`] chose some).
    headers: Vec<String>,
    /// One per component, in the order of the slaves passed to [`Recorder::record`].
    gathers: Vec<Gather>,
    /// The stored rows, `headers.len()` values each.
    data: Vec<f64>,
    rows: usize,
    /// The text slot of each stored column (None for numbers), the number of text slots of
    /// a row, and the text values, row by row.
    text_slot: Vec<Option<usize>>,
    n_text: usize,
    text_data: Vec<String>,
    /// Set by [`Recorder::fold`]: the reductions computed row by row.
    folding: Option<Box<Folding>>,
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
            rows: 0,
            text_slot,
            n_text,
            text_data: Vec::new(),
            folding: None,
            ended: None,
        })
    }

    /// Reduce as the rows are recorded: keep a [`Running`] accumulator for each of
    /// `folds.reductions` (whose values [`Recorder::folded`] gives) and store only the
    /// columns `folds.keep` (headers, `"time"` for the time), in the order recorded, of the
    /// last `folds.last` rows only when given. Call once, before the first row. A reduction
    /// naming a column that is not recorded is not computed: [`Recorder::folded`] names the
    /// column.
    pub fn fold(&mut self, folds: &Folds) {
        let col = |name: &str| self.headers.iter().position(|h| h == name);
        let mut f = Folding::default();
        for spec in &folds.reductions {
            let of = col(&spec.of).ok_or_else(|| spec.of.clone());
            let against = match &spec.against {
                Some(a) => col(a).map(Some).ok_or_else(|| a.clone()),
                None => Ok(None),
            };
            // The first column missing, in the order a reduction of stored columns looks
            // them up (the displacement first).
            let slot = against.and_then(|x| of.map(|c| (c, x))).map(|(c, x)| {
                let unbounded = spec.from.is_none() && spec.to.is_none();
                match Running::new(spec.reduce, spec.from, spec.to) {
                    Some(_) if spec.reduce == Reduce::Peak && unbounded && x.is_none() => {
                        f.peaks.push((c, 0.0));
                        Slot::Peak(f.peaks.len() - 1)
                    }
                    Some(r) => {
                        f.runs.push((c, x.unwrap_or(c), r));
                        Slot::Run(f.runs.len() - 1)
                    }
                    None => Slot::Whole,
                }
            });
            f.slots.push(slot);
        }
        let width = self.headers.len();
        f.keep = (0..width)
            .filter(|&j| folds.keep.contains(&self.headers[j]))
            .collect();
        f.span = f
            .keep
            .first()
            .copied()
            .filter(|&c0| f.keep.iter().enumerate().all(|(k, &c)| c == c0 + k));
        f.last = folds.last;
        // The length of `data` from which a row overwrites the oldest (0: nothing stored).
        f.full = match (f.keep.len(), f.last) {
            (0, _) => 0,
            (w, Some(n)) => n.saturating_mul(w),
            (_, None) => usize::MAX,
        };
        // The values the fast path fetches: those a reduction or a kept column reads.
        let read: Vec<usize> = f
            .peaks
            .iter()
            .map(|p| p.0)
            .chain(f.runs.iter().flat_map(|r| [r.0, r.1]))
            .chain(f.keep.iter().copied())
            .collect();
        for (k, g) in self.gathers.iter().enumerate() {
            for (i, &c) in g.real_cols.iter().enumerate() {
                if read.contains(&c) {
                    f.fetch.push((k, i, c));
                }
            }
        }
        self.headers = f.keep.iter().map(|&j| self.headers[j].clone()).collect();
        self.text_slot = f.keep.iter().map(|&j| self.text_slot[j]).collect();
        f.row = vec![0.0; width];
        self.folding = Some(Box::new(f));
    }

    /// The value of reduction `k` of [`Recorder::fold`] over the rows recorded, or the name
    /// of a column it needs that is not recorded (`None` when the recorder does not fold or
    /// has fewer reductions).
    pub fn folded(&self, k: usize) -> Option<Result<f64, &str>> {
        let f = self.folding.as_ref()?;
        Some(match f.slots.get(k)? {
            // Every row is in the window of a peak over the whole run.
            Ok(Slot::Peak(j)) => Ok(if self.rows == 0 {
                f64::NAN
            } else {
                f.peaks[*j].1
            }),
            Ok(Slot::Run(j)) => Ok(f.runs[*j].2.value()),
            Ok(Slot::Whole) => Ok(f64::NAN),
            Err(name) => Err(name.as_str()),
        })
    }

    pub fn headers(&self) -> &[String] {
        &self.headers
    }

    /// Make room for `rows` more rows, so that recording does not allocate (no more than
    /// the ring of [`Folds::last`] holds).
    pub fn reserve(&mut self, rows: usize) {
        let rows = match self.last() {
            Some(n) => rows.min(n - self.rows()),
            None => rows,
        };
        self.data.reserve(rows * self.headers.len());
    }

    /// The rows stored: every row recorded, or the last [`Folds::last`] of them.
    pub fn rows(&self) -> usize {
        self.last().map_or(self.rows, |n| self.rows.min(n))
    }

    /// The number of rows the ring of [`Folds::last`] holds, if the recorder keeps one.
    fn last(&self) -> Option<usize> {
        self.folding.as_ref()?.last
    }

    /// Where stored row `i` is in `data`: row `r` of the run is at `r % n` in a ring of
    /// `n` rows ([`Folding::push`]).
    #[inline]
    fn slot(&self, i: usize) -> usize {
        match self.last() {
            Some(n) => (self.rows - self.rows() + i) % n,
            None => i,
        }
    }

    /// Row `i` of the rows stored (time first).
    pub fn row(&self, i: usize) -> &[f64] {
        let (n, i) = (self.headers.len(), self.slot(i));
        &self.data[i * n..(i + 1) * n]
    }

    /// Values of column `header` (e.g. `"tire.x_r"`) over the rows stored, in the order
    /// recorded.
    pub fn column(&self, header: &str) -> Option<Vec<f64>> {
        let j = self.headers.iter().position(|h| h == header)?;
        // The stored rows in the order recorded: a full ring from its oldest row on.
        let (n, rows) = (self.headers.len(), self.rows());
        let first = if rows == 0 { 0 } else { self.slot(0) };
        let order = (first..rows).chain(0..first);
        Some(order.map(|p| self.data[p * n + j]).collect())
    }

    /// Forget the rows (keeps the memory) and restart the reductions.
    pub fn clear(&mut self) {
        self.data.clear();
        self.rows = 0;
        self.text_data.clear();
        self.ended = None;
        if let Some(f) = &mut self.folding {
            f.next = 0;
            for p in &mut f.peaks {
                p.1 = 0.0;
            }
            for (_, _, r) in &mut f.runs {
                if let Some(fresh) = Running::new(r.fold, Some(r.lo), Some(r.hi)) {
                    *r = fresh;
                }
            }
        }
    }

    /// Value references of the variables recorded of component `k` when they are all
    /// Real scalars (then [`Recorder::record_with`] can fill its columns), else `None`.
    pub fn real_only_vrs(&self, k: usize) -> Option<&[u32]> {
        let g = self.gathers.get(k)?;
        (g.int_vrs.is_empty() && g.bool_vrs.is_empty() && g.wide.is_empty() && g.texts.is_empty())
            .then_some(g.real_vrs.as_slice())
    }

    /// The text of column `j` in stored row `i`, for String and Binary columns.
    pub fn text(&self, i: usize, j: usize) -> Option<&str> {
        let k = (*self.text_slot.get(j)?)?;
        // The texts of every row recorded are kept (a ring stores the last rows' numbers).
        let r = self.rows - self.rows() + i;
        self.text_data.get(r * self.n_text + k).map(String::as_str)
    }

    /// Append the row at time `t` from values the caller has already read:
    /// `value(k, i)` is the i-th variable of [`Recorder::real_only_vrs`]`(k)`. Saves the
    /// `fmi2GetReal` calls of [`Recorder::record`] when the master reads those outputs anyway.
    #[inline(always)]
    pub fn record_with(&mut self, t: f64, mut value: impl FnMut(usize, usize) -> f64) {
        self.rows += 1;
        if let Some(f) = &mut self.folding {
            // Only the values the reductions and the kept columns read.
            f.row[0] = t;
            for &(k, i, c) in &f.fetch {
                f.row[c] = value(k, i);
            }
            f.push(&mut self.data);
            return;
        }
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
        let row = match &mut self.folding {
            Some(f) => &mut f.row[..],
            None => {
                self.data.resize(start + self.headers.len(), 0.0);
                &mut self.data[start..]
            }
        };
        row[0] = t;
        let text_start = self.text_data.len();
        // One `?` per component, not a `Result` carried through the loop: the error is
        // large, and moving it around cost about 40 instructions per row (callgrind).
        let gathered = (|| {
            for (g, slave) in self.gathers.iter_mut().zip(slaves) {
                Self::gather(g, slave, row)?;
                if !g.texts.is_empty() {
                    Self::gather_texts(g, slave, &mut self.text_data)?;
                }
            }
            Ok(())
        })();
        if let Err(e) = gathered {
            return Err(self.unrecord(start, text_start, e, t));
        }
        self.rows += 1;
        if let Some(f) = &mut self.folding {
            f.push(&mut self.data);
        }
        Ok(())
    }

    /// A row that [`Recorder::record`] could not read: what it appended is dropped.
    #[cold]
    fn unrecord(&mut self, start: usize, text_start: usize, e: Error, t: f64) -> Error {
        self.data.truncate(start);
        self.text_data.truncate(text_start);
        e.at(t)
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
        let first = self.rows - self.rows();
        for i in 0..self.rows() {
            for (x, slot) in self.row(i).iter().zip(&self.text_slot) {
                match slot {
                    Some(k) => out.text(&self.text_data[(first + i) * self.n_text + k])?,
                    None => out.cell(x)?,
                }
            }
            out.end_row()?;
        }
        out.flush()
    }
}

/// What a recorder reduces as the rows are recorded ([`Recorder::fold`]).
#[derive(Debug, Clone, Default)]
pub struct Folds {
    pub reductions: Vec<FoldSpec>,
    /// The columns still stored (headers; `"time"` for the time).
    pub keep: Vec<String>,
    /// Store only the last `n` rows of `keep` (a ring of `n` rows; none for 0), e.g. the
    /// periods a frequency sweep measures at the end of a run; `None` stores every row.
    pub last: Option<usize>,
}

/// One reduction of a recorded column (`of`, a header), over the rows with `from <= t <=
/// to`.
#[derive(Debug, Clone)]
pub struct FoldSpec {
    pub of: String,
    /// The displacement column of [`Reduce::Work`].
    pub against: Option<String>,
    /// Any but [`Reduce::SettlingTime`] ([`Reduce::on_the_fly`]).
    pub reduce: Reduce,
    pub from: Option<f64>,
    pub to: Option<f64>,
}

/// How a recorded variable is reduced to one number (a study's `reduce`,
/// [`crate::study::Reduction`]); all but the settling time are computed one sample at a
/// time by [`Running`].
#[derive(Debug, Clone, Copy, Deserialize, PartialEq)]
#[serde(rename_all = "snake_case")]
pub enum Reduce {
    /// max |v|
    Peak,
    Max,
    Min,
    /// sqrt of the trapezoidal time average of v^2 (|v| of a single sample).
    Rms,
    /// The trapezoidal time average of v (v of a single sample).
    Mean,
    /// The last recorded value.
    Final,
    PeakToPeak,
    /// The last time |v - final| exceeded `band` times its largest value.
    SettlingTime,
    /// `integral of v d(against)` over the window (trapezoidal rule): over a whole cycle of
    /// a force against its displacement, the area of the force-displacement loop, i.e. the
    /// energy the element dissipates per cycle (positive for a tension force resisting
    /// extension).
    Work,
}

impl Reduce {
    /// Whether [`Running`] computes it as the rows come (a settling time needs the final
    /// value before it can look at the others).
    pub fn on_the_fly(self) -> bool {
        self != Reduce::SettlingTime
    }
}

/// The reductions of a folding recorder: the row being recorded and the values of it the
/// fast path fetches (`(component, index, column)`), the stored columns (the first when they
/// are consecutive, `span`, so that a row copies as one slice; for a ring of the `last` rows,
/// the length of the data when it is `full` and the row the next row overwrites), the
/// reductions (a peak over the whole run as its column and the largest |v| so far; any
/// other as `(column, against column, accumulator)`), and where each reduction is (or the
/// column it lacks).
#[derive(Debug, Clone, Default)]
struct Folding {
    row: Vec<f64>,
    fetch: Vec<(usize, usize, usize)>,
    keep: Vec<usize>,
    span: Option<usize>,
    last: Option<usize>,
    full: usize,
    next: usize,
    peaks: Vec<(usize, f64)>,
    runs: Vec<(usize, usize, Running)>,
    slots: Vec<Result<Slot, String>>,
}

/// Where a reduction of a [`Folding`] is: the index of its peak or of its accumulator, or
/// nowhere (a settling time, which needs the whole series).
#[derive(Debug, Clone, Copy)]
enum Slot {
    Peak(usize),
    Run(usize),
    Whole,
}

impl Folding {
    /// Feed the row to the reductions and store its kept columns (over the oldest row when
    /// the ring of [`Folds::last`] is full).
    #[inline(always)]
    fn push(&mut self, data: &mut Vec<f64>) {
        let (row, t) = (&self.row[..], self.row[0]);
        for (c, m) in &mut self.peaks {
            *m = peak(*m, row[*c]);
        }
        for (c, x, r) in &mut self.runs {
            r.push(t, row[*c], row[*x]);
        }
        if data.len() < self.full {
            match self.span {
                Some(c) => data.extend_from_slice(&row[c..c + self.keep.len()]),
                None => data.extend(self.keep.iter().map(|&c| row[c])),
            }
        } else if self.full > 0 {
            self.overwrite(data);
        }
    }

    /// The ring of the last rows is full: the row replaces the oldest one.
    fn overwrite(&mut self, data: &mut [f64]) {
        let w = self.keep.len();
        let slot = &mut data[self.next * w..(self.next + 1) * w];
        match self.span {
            Some(c) => slot.copy_from_slice(&self.row[c..c + w]),
            None => {
                for (d, &c) in slot.iter_mut().zip(&self.keep) {
                    *d = self.row[c];
                }
            }
        }
        self.next += 1;
        if self.next * w == self.full {
            self.next = 0;
        }
    }
}

/// The largest |v| so far, `m`, after the sample `v`: the one step of [`Reduce::Peak`].
#[inline(always)]
fn peak(m: f64, v: f64) -> f64 {
    m.max(v.abs())
}

/// One [`Reduce`] of samples `v` at ascending times `t` (and, for [`Reduce::Work`], the
/// displacement `x`), over the samples with `lo <= t <= hi`, one sample at a time: the
/// operations, and their order, of the reduction of the whole stored series (a left fold
/// from the first sample), so that a reduction on the fly gives the same bits.
#[derive(Debug, Clone)]
pub struct Running {
    fold: Reduce,
    lo: f64,
    hi: f64,
    /// Samples in the window so far.
    n: usize,
    t0: f64,
    /// The previous sample: time, value, the value the sum takes (v or v^2), displacement.
    t: f64,
    v: f64,
    g: f64,
    x: f64,
    /// The trapezoidal sum, the largest |v| or v, the smallest v.
    sum: f64,
    max: f64,
    min: f64,
}

impl Running {
    /// A reduction over the samples with `from <= t <= to` (unbounded where `None`); `None`
    /// for a settling time ([`Reduce::on_the_fly`]).
    pub fn new(fold: Reduce, from: Option<f64>, to: Option<f64>) -> Option<Running> {
        fold.on_the_fly().then(|| Running {
            fold,
            lo: from.unwrap_or(f64::NEG_INFINITY),
            hi: to.unwrap_or(f64::INFINITY),
            n: 0,
            t0: 0.0,
            t: 0.0,
            v: 0.0,
            g: 0.0,
            x: 0.0,
            sum: match fold {
                // What `Iterator::sum` of the loop's terms starts from.
                Reduce::Work => std::iter::empty::<f64>().sum(),
                _ => 0.0,
            },
            max: match fold {
                Reduce::Peak => 0.0,
                _ => f64::NEG_INFINITY,
            },
            min: f64::INFINITY,
        })
    }

    /// The next sample: value `v` at time `t` (`x`: the displacement of [`Reduce::Work`],
    /// ignored by the others).
    #[inline(always)]
    pub fn push(&mut self, t: f64, v: f64, x: f64) {
        if !(t >= self.lo && t <= self.hi) {
            return;
        }
        match self.fold {
            Reduce::Peak => self.max = peak(self.max, v),
            Reduce::Max => self.max = self.max.max(v),
            Reduce::Min => self.min = self.min.min(v),
            Reduce::PeakToPeak => {
                self.max = self.max.max(v);
                self.min = self.min.min(v);
            }
            Reduce::Final => {}
            Reduce::Rms | Reduce::Mean => {
                let g = if self.fold == Reduce::Rms { v * v } else { v };
                if self.n == 0 {
                    self.t0 = t;
                } else {
                    self.sum += 0.5 * (self.g + g) * (t - self.t);
                }
                self.g = g;
            }
            Reduce::SettlingTime => {}
            Reduce::Work => {
                if self.n > 0 {
                    self.sum += 0.5 * (self.v + v) * (x - self.x);
                }
                self.x = x;
            }
        }
        self.t = t;
        self.v = v;
        self.n += 1;
    }

    /// The reduction of the samples so far (NaN when none fell in the window).
    pub fn value(&self) -> f64 {
        if self.n == 0 {
            return f64::NAN;
        }
        match self.fold {
            Reduce::Peak | Reduce::Max => self.max,
            Reduce::Min => self.min,
            Reduce::PeakToPeak => self.max - self.min,
            Reduce::Final => self.v,
            Reduce::Rms | Reduce::Mean => {
                let rms = self.fold == Reduce::Rms;
                if self.n == 1 {
                    return if rms { self.v.abs() } else { self.v };
                }
                let m = self.sum / (self.t - self.t0);
                if rms { m.sqrt() } else { m }
            }
            Reduce::Work if self.n < 2 => f64::NAN,
            Reduce::Work => self.sum,
            Reduce::SettlingTime => f64::NAN,
        }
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

    /// A recorder of the time and the Real columns `c.a`, `c.b` of one component, as
    /// [`Recorder::new`] makes it, fed through [`Recorder::record_with`].
    fn bare() -> Recorder {
        let headers: Vec<String> = ["time", "c.a", "c.b"].map(String::from).to_vec();
        Recorder {
            gathers: vec![Gather {
                real_vrs: vec![0, 1],
                real_cols: vec![1, 2],
                real_start: Some(1),
                real_buf: vec![0.0; 2],
                ..Gather::default()
            }],
            data: Vec::new(),
            rows: 0,
            text_slot: vec![None; headers.len()],
            headers,
            n_text: 0,
            text_data: Vec::new(),
            folding: None,
            ended: None,
        }
    }

    fn bits(v: &[f64]) -> Vec<u64> {
        v.iter().map(|x| x.to_bits()).collect()
    }

    fn csv(rec: &Recorder) -> String {
        let mut v = Vec::new();
        rec.write_csv(&mut v).unwrap();
        String::from_utf8(v).unwrap()
    }

    #[test]
    fn a_ring_of_the_last_rows_stores_the_tail_of_the_stored_rows() {
        // Row r at t = r / 8: a = sin r, b = -r.
        let feed = |rec: &mut Recorder, rows: std::ops::Range<usize>| {
            for r in rows {
                let v = [(r as f64).sin(), -(r as f64)];
                rec.record_with(r as f64 / 8.0, |_, i| v[i]);
            }
        };
        let peak_of_a = FoldSpec {
            of: "c.a".into(),
            against: None,
            reduce: Reduce::Peak,
            from: None,
            to: None,
        };
        // Columns apart (copied one by one) and consecutive (copied as one slice).
        let keeps = [["c.b", "time"], ["c.b", "c.a"]];
        let cases = keeps.into_iter().flat_map(|keep| {
            [0, 1, 3, 7, 50]
                .into_iter()
                .flat_map(move |last| [0, 1, 2, 3, 6, 7, 8, 20, 21].map(|n| (keep, last, n)))
        });
        for (keep, last, n) in cases {
            let folds = |last| Folds {
                reductions: vec![peak_of_a.clone()],
                keep: keep.map(String::from).to_vec(),
                last,
            };
            let mut every = bare();
            every.fold(&folds(None));
            let mut ring = bare();
            ring.fold(&folds(Some(last)));
            ring.reserve(1_000_000);
            assert!(
                ring.data.capacity() <= 2 * last.max(4),
                "reserves beyond the ring"
            );
            // Once, then again after a clear (the ring restarts at its first row).
            for _ in 0..2 {
                every.clear();
                ring.clear();
                feed(&mut every, 0..n);
                feed(&mut ring, 0..n);
                let kept = n.min(last);
                assert_eq!(
                    (ring.rows(), every.rows()),
                    (kept, n),
                    "last {last}, {n} rows"
                );
                assert_eq!(ring.headers(), every.headers());
                assert_eq!(ring.headers().len(), 2);
                for h in keep {
                    let tail = &every.column(h).unwrap()[n - kept..];
                    let got = ring.column(h).unwrap();
                    assert_eq!(bits(&got), bits(tail), "{h}: last {last}, {n} rows");
                }
                let lines: Vec<String> = csv(&every).lines().map(String::from).collect();
                let want = [&lines[..1], &lines[1 + n - kept..]].concat().join("\n") + "\n";
                assert_eq!(csv(&ring), want);
                // The reductions see every row.
                let peak = ring.folded(0).unwrap().unwrap();
                let want = every.folded(0).unwrap().unwrap();
                assert!(peak.to_bits() == want.to_bits() || (n == 0 && peak.is_nan()));
            }
        }
    }
}
