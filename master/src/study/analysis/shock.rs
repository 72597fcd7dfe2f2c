//! `"type": "shock"`: the shock ratios of the thesis over the severity parameter eta
//! (3.38): SDR = |x|max/|x_1|max (3.45), SVR = |xdot|max/|xdot_1|max (3.46),
//! SAR = |xddot|max/|xddot_1|max (3.47), RDR = |z|max/|x_1|max (3.48). The severity values
//! are the last (fastest) axis of the runs.

use std::any::Any;

use serde::Deserialize;

use super::transient::{Reduce, Reduction, default_band, folds, reduce_recording};
use super::{Analysis, Recording, Sweep, invalid};
use crate::Error;
use crate::recorder::Folds;
use crate::study::{RunResult, Study, Values};

/// The result columns, in the order of [`Shock::pairs`].
const COLUMNS: [&str; 4] = ["SDR", "SVR", "SAR", "RDR"];

#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct Shock {
    /// The severity parameter, e.g. `road.eta`.
    pub parameter: String,
    pub values: Values,
    /// Response x, xdot, xddot, z and excitation x_1, xdot_1, xddot_1 variables.
    pub x: String,
    pub xdot: String,
    pub xddot: String,
    pub z: String,
    pub x_1: String,
    pub xdot_1: String,
    pub xddot_1: String,
}

impl Shock {
    /// (response, excitation) of each ratio of [`COLUMNS`].
    fn pairs(&self) -> [(&String, &String); 4] {
        [
            (&self.x, &self.x_1),
            (&self.xdot, &self.xdot_1),
            (&self.xddot, &self.xddot_1),
            (&self.z, &self.x_1),
        ]
    }

    /// The ratios as transient reductions: the peak of each response over the peak of its
    /// excitation.
    fn reductions(&self) -> Vec<Reduction> {
        self.pairs()
            .iter()
            .zip(COLUMNS)
            .map(|((of, over), name)| Reduction {
                name: name.into(),
                of: (*of).clone(),
                reduce: Reduce::Peak,
                over: Some((*over).clone()),
                against: None,
                from: None,
                to: None,
                band: default_band(),
                scale: 1.0,
            })
            .collect()
    }
}

impl Analysis for Shock {
    fn columns(&self) -> Vec<String> {
        COLUMNS.map(String::from).to_vec()
    }

    fn recorded(&self) -> Vec<String> {
        [
            &self.x,
            &self.xdot,
            &self.xddot,
            &self.z,
            &self.x_1,
            &self.xdot_1,
            &self.xddot_1,
        ]
        .into_iter()
        .cloned()
        .collect()
    }

    fn check(&self, study: &Study) -> Result<Option<Sweep>, Error> {
        study.check_variable(&self.parameter, "shock parameter")?;
        let values = self.values.numbers("analysis.values").map_err(invalid)?;
        Ok(Some(Sweep {
            parameter: self.parameter.clone(),
            values,
        }))
    }

    fn folds(&self) -> Option<Folds> {
        Some(folds(&self.reductions(), &[]))
    }

    fn reduce(&self, run: Recording, out: &mut RunResult) -> Result<(), Error> {
        reduce_recording(run, &self.reductions(), &[], out)
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}
