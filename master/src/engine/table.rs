//! Input tables as a source of the engine: the columns of an [`InputTable`] drive Real
//! inputs of the components, sampled at each communication point (linearly interpolated)
//! and, for FMUs that interpolate inputs, with their slopes over the step through
//! `fmi2SetRealInputDerivatives`.

use super::{Clock, Engine};
use crate::model::{Causality, Kind};
use crate::{Error, InputTable, Slave};

/// The table columns that drive a component's Real inputs.
#[derive(Default)]
pub(crate) struct TableInputs {
    vrs: Vec<u32>,
    cols: Vec<usize>,
    values: Vec<f64>,
    slopes: Vec<f64>,
    orders: Vec<i32>,
    /// Pass the slopes too.
    slopes_on: bool,
}

/// The inputs of each of `slaves` that the columns of `table` drive. Each column must name
/// a Real input, as `<name>` (with one component) or `<instance>.<name>`, and every column
/// must be used. With `interpolate`, a component with table inputs must have
/// `canInterpolateInputs` (it then gets the slopes).
pub(crate) fn bind(
    table: &InputTable,
    slaves: &[&Slave],
    interpolate: bool,
) -> Result<Vec<TableInputs>, Error> {
    let single = slaves.len() == 1;
    let mut bound = vec![false; table.names.len()];
    let mut out = Vec::new();
    for slave in slaves {
        let (mut vrs, mut cols) = (Vec::new(), Vec::new());
        let prefix = format!("{}.", slave.name());
        for (j, col) in table.names.iter().enumerate() {
            let name = match col.strip_prefix(&prefix) {
                Some(n) => n,
                None if single => col.as_str(),
                None => continue,
            };
            let var = slave.variable(name).map_err(|e| {
                Error::new(
                    slave.name(),
                    "input table",
                    format!("column \"{col}\": {}", e.message),
                )
            })?;
            if var.causality != Causality::Input || var.kind != Kind::Real || var.is_array() {
                let what = if var.is_array() {
                    "an array (a column drives one scalar Real input)"
                } else {
                    "not a Real input"
                };
                return Err(Error::new(
                    slave.name(),
                    "input table",
                    format!("column \"{col}\": {name} is {what}"),
                ));
            }
            vrs.push(var.vr);
            cols.push(j);
            bound[j] = true;
        }
        if interpolate && !vrs.is_empty() && !slave.info.can_interpolate_inputs {
            return Err(Error::new(
                slave.name(),
                "input table",
                "input derivatives requested but the FMU has canInterpolateInputs=false",
            ));
        }
        let n = vrs.len();
        out.push(TableInputs {
            vrs,
            cols,
            values: vec![0.0; n],
            slopes: vec![0.0; n],
            orders: vec![1; n],
            slopes_on: interpolate,
        });
    }
    if let Some(j) = bound.iter().position(|b| !b) {
        let name = slaves.first().map_or("", |s| s.name());
        return Err(Error::new(
            name,
            "input table",
            format!("column \"{}\" matches no component input", table.names[j]),
        ));
    }
    Ok(out)
}

impl TableInputs {
    /// Give `slave` its table inputs at `t`; with `h > 0` and slopes on, also their slopes
    /// over `[t, t + h]`.
    #[inline(always)]
    fn apply(
        &mut self,
        table: &mut InputTable,
        slave: &mut Slave,
        t: f64,
        h: f64,
    ) -> Result<(), Error> {
        if self.vrs.is_empty() {
            return Ok(());
        }
        let with_slopes = self.slopes_on && h > 0.0;
        table.sample(
            t,
            h,
            &self.cols,
            &mut self.values,
            with_slopes.then_some(&mut self.slopes[..]),
        );
        slave
            .set_real(&self.vrs, &self.values)
            .map_err(|e| e.at(t))?;
        if with_slopes {
            slave
                .set_real_input_derivatives(&self.vrs, &self.orders, &self.slopes)
                .map_err(|e| e.at(t))?;
        }
        Ok(())
    }
}

impl Engine {
    /// The table inputs at `t`: with `step = Some((i, clock))` of the nodes that step at
    /// point `i`, with their slopes over that step; with `None` of every node, values only.
    /// Always inlined: in the loop `step` is known and the span is the step's own.
    #[inline(always)]
    pub(super) fn apply_table(
        &mut self,
        t: f64,
        step: Option<(usize, &Clock)>,
    ) -> Result<(), Error> {
        let Some(table) = &mut self.table else {
            return Ok(());
        };
        // With every step multiple 1, every node steps over the same span.
        let uniform = step
            .filter(|_| self.uniform)
            .map(|(i, clock)| clock.span(i, 1));
        for n in &mut self.nodes {
            let h = match (uniform, step) {
                (Some(h), _) => h,
                (None, Some((i, _))) if i % n.mult != 0 => continue,
                (None, Some((i, clock))) => clock.span(i, n.mult),
                (None, None) => 0.0,
            };
            n.table.apply(table, &mut n.slave, t, h)?;
        }
        Ok(())
    }
}
