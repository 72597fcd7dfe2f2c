//! `"type": "linearized_psd"`: response PSDs by the generalized discrete harmonic
//! linearization of section 5.4 (the thesis's own method for Figs. 5.15-5.22), computed
//! from the physics of the `suspension` crate ([`suspension::physics::linearization`])
//! on the SAME system file the time-domain [`psd`](super::psd) studies simulate.
//!
//! Nothing is simulated: each run maps the system's components to the physics parameter
//! structs ([`Linear::from_study`]), starting from the structs' `Default` (which are the
//! FMUs' start values: the `params!` blocks are the FMUs' parameter tables), then the
//! system file's `parameters`, then the run's `set` (the study's `set` and grid values), each
//! through the blocks' own setters looked up by name. A component the linearization cannot
//! represent (another FMU, a damper variant that is not the fixed orifice or the ideal
//! pressure-limited one, a tire that can lift off, a non-random road, a connection with a
//! factor) is an error naming it.
//!
//! The results CSV has the layout of the `psd` analysis (`<variable> rms <lo>-<hi> Hz`), then
//! the convergence of the iteration (5.29)-(5.31): `unconverged` (number of frequencies whose
//! coefficients did not converge) and `max_iterations`. The spectra go to
//! `<csv stem>_psd.csv` (`frequency`, then `<variable> @ <run>`), followed per run by the
//! columns `iterations` and `residual` (the final relative change of the coefficients
//! (5.31)) of every frequency. With `welch`, the frequencies are those of a time-domain
//! psd study's `_psd.csv` (the same bins, so both share one axis), its spectra of the same
//! runs are added as `<variable> welch` series, and the CSV gets the Welch RMS and the
//! relative error of the linearization per band.
//!
//! The study's system as the linear equivalent vehicle: [`vehicle`]; this file: the
//! analysis (its settings, the spectra and band RMS values of each run, the comparison with
//! a time-domain study's Welch spectra).

mod vehicle;

use std::any::Any;
use std::collections::BTreeMap;
use std::path::Path;
use std::sync::OnceLock;

use serde::Deserialize;
use suspension::params::ParamBlock;
use suspension::physics::error::PhysicsError;
use suspension::physics::linearization::{FrequencyGrid, LinearizationOptions, linearized_psd};
use suspension::physics::road::band_variance;

use super::{Analysis, SeriesFile, Sweep, invalid};
use crate::study::{RunResult, RunSpec, Study};
use crate::system::Value;
use crate::{Error, RunOptions};
pub(crate) use vehicle::Damper;
use vehicle::{Linear, Quantity, set_named};

/// `n` frequency bands of equal logarithmic width from `from` to `to` (Hz).
#[derive(Debug, Clone, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LogBands {
    pub from: f64,
    pub to: f64,
    pub n: usize,
}

#[derive(Debug, Default, Deserialize)]
#[serde(deny_unknown_fields)]
pub struct LinearizedPsd {
    /// Variables whose PSDs are computed: outputs of the body FMU (`body.xddot_s`), the
    /// element forces and travels connected to it (`damper_f.f` is the body's `f_s1`,
    /// `damper_f.z` its `z_1`, `tire_f.f` its `f_t1`), the road under a tire (`tire_f.x_r`).
    pub variables: Vec<String>,
    /// Frequency bands `[lo, hi]` (Hz) whose RMS values are the CSV columns
    /// `<variable> rms <lo>-<hi> Hz`.
    #[serde(default)]
    pub bands: Vec<[f64; 2]>,
    /// The discrete frequencies: default the bands of the front tire's random road (its
    /// `f_min`, `f_max`, `n_freq`: the sinusoids the `TireRoad` FMU sums).
    #[serde(default)]
    pub frequencies: Option<LogBands>,
    /// Options of the iteration by name (`psi`, `band_octaves`, `tol`, `max_iter`,
    /// `initial`, `initial_c`, `initial_k`; [`LinearizationOptions`]), over its defaults.
    #[serde(default)]
    pub options: BTreeMap<String, Value>,
    /// The `_psd.csv` of a time-domain `psd` study of the same system and grid (path
    /// relative to the study file): its spectra of the same runs are drawn beside the
    /// linearized ones and compared band by band.
    #[serde(default)]
    pub welch: Option<String>,
    /// Names of the series, set by [`Analysis::check`] (they depend on the damper sites).
    #[serde(skip)]
    series: OnceLock<Vec<String>>,
    /// The `welch` file, read by [`Analysis::check`].
    #[serde(skip)]
    welch_data: OnceLock<Welch>,
}

impl std::fmt::Debug for Welch {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "Welch({} frequencies, {} columns)",
            self.f.len(),
            self.columns.len()
        )
    }
}

/// The spectra of a time-domain psd study (`<csv stem>_psd.csv`).
struct Welch {
    f: Vec<f64>,
    columns: Vec<(String, Vec<f64>)>,
}

impl Welch {
    fn read(path: &Path) -> Result<Welch, String> {
        let mut r = csv::Reader::from_path(path).map_err(|e| {
            format!(
                "{}: {e} (run the time-domain psd study first)",
                path.display()
            )
        })?;
        let head: Vec<String> = r
            .headers()
            .map_err(|e| format!("{}: {e}", path.display()))?
            .iter()
            .map(String::from)
            .collect();
        if head.first().map(String::as_str) != Some("frequency") {
            return Err(format!(
                "{}: not a psd series file (no frequency column)",
                path.display()
            ));
        }
        let mut cols = vec![Vec::new(); head.len()];
        for (i, row) in r.records().enumerate() {
            let row = row.map_err(|e| format!("{}: {e}", path.display()))?;
            for (k, cell) in row.iter().enumerate().take(head.len()) {
                let x = if cell.is_empty() {
                    f64::NAN
                } else {
                    cell.parse().map_err(|_| {
                        format!(
                            "{}: row {}: \"{cell}\" is not a number",
                            path.display(),
                            i + 2
                        )
                    })?
                };
                cols[k].push(x);
            }
        }
        let f = cols.remove(0);
        Ok(Welch {
            f,
            columns: head.into_iter().skip(1).zip(cols).collect(),
        })
    }

    fn column(&self, name: &str) -> Option<&[f64]> {
        self.columns
            .iter()
            .find(|(n, _)| n == name)
            .map(|(_, c)| c.as_slice())
    }
}

/// Linear interpolation of `(x, y)` (x increasing) at `at`; NaN outside.
fn interpolate(x: &[f64], y: &[f64], at: f64) -> f64 {
    let k = x.partition_point(|&v| v < at);
    if k == 0 {
        return if x.first() == Some(&at) {
            y[0]
        } else {
            f64::NAN
        };
    }
    if k == x.len() {
        return f64::NAN;
    }
    let s = (at - x[k - 1]) / (x[k] - x[k - 1]);
    y[k - 1] + s * (y[k] - y[k - 1])
}

impl LinearizedPsd {
    fn column_names(&self, what: &str) -> Vec<String> {
        self.variables
            .iter()
            .flat_map(|v| {
                self.bands
                    .iter()
                    .map(move |b| format!("{v} {what} {}-{} Hz", b[0], b[1]))
            })
            .collect()
    }

    fn options(&self) -> Result<LinearizationOptions, Error> {
        let mut o = LinearizationOptions::default();
        for (k, v) in &self.options {
            match set_named(&mut o, k, &v.text()) {
                Ok(true) => {}
                Ok(false) => {
                    let known: Vec<&str> = LinearizationOptions::params()
                        .iter()
                        .map(|m| m.name)
                        .collect();
                    return Err(invalid(format!(
                        "analysis.options.{k}: not an option (one of {})",
                        known.join(", ")
                    )));
                }
                Err(e) => return Err(invalid(format!("analysis.options: {e}"))),
            }
        }
        Ok(o)
    }

    /// The label of a run in the series files: `param=value, ...` of its grid values (as
    /// [`crate::study::StudyResult::label`] writes it).
    fn run_label(study: &Study, spec: &RunSpec) -> String {
        study
            .file
            .grid
            .iter()
            .zip(&spec.values)
            .map(|(a, v)| format!("{}={v}", a.parameter))
            .collect::<Vec<_>>()
            .join(", ")
    }
}

impl Analysis for LinearizedPsd {
    fn columns(&self) -> Vec<String> {
        let mut c = self.column_names("rms");
        if self.welch.is_some() {
            c.extend(self.column_names("welch rms"));
            c.extend(self.column_names("error"));
        }
        c.push("unconverged".into());
        c.push("max_iterations".into());
        c
    }

    fn recorded(&self) -> Vec<String> {
        Vec::new()
    }

    fn check(&self, study: &Study) -> Result<Option<Sweep>, Error> {
        if let Some(b) = self.bands.iter().find(|b| !(b[0] >= 0.0 && b[1] > b[0])) {
            return Err(invalid(format!(
                "analysis.bands: {b:?} is not 0 <= lo < hi"
            )));
        }
        if let Some(g) = &self.frequencies
            && !(g.from > 0.0 && g.to > g.from && g.n >= 1)
        {
            return Err(invalid(
                "analysis.frequencies: need 0 < from < to and n >= 1",
            ));
        }
        self.options()?;
        // The system with the study's fixed settings: names checked before anything runs.
        let base: Vec<(String, String)> = study
            .file
            .set
            .iter()
            .map(|(k, v)| (k.clone(), v.text()))
            .collect();
        let lin = Linear::from_study(study, &base)?;
        for v in &self.variables {
            lin.quantity(v)
                .map_err(|e| invalid(format!("analysis.variables: {e}")))?;
        }
        let mut series = self.variables.clone();
        if let Some(w) = &self.welch {
            // Read once: the study checks its analysis more than once.
            if self.welch_data.get().is_none() {
                let data = Welch::read(&study.base.join(w))
                    .map_err(|e| invalid(format!("analysis.welch: {e}")))?;
                let _ = self.welch_data.set(data);
            }
            series.extend(self.variables.iter().map(|v| format!("{v} welch")));
        }
        series.extend(["converged", "iterations", "error"].map(String::from));
        for (site, _) in lin.vehicle.sites() {
            series.extend(["Z", "c_eq", "k_eq"].map(|q| format!("{site} {q}")));
        }
        let _ = self.series.set(series);
        Ok(None)
    }

    fn run(
        &self,
        study: &Study,
        _: RunOptions,
        spec: &RunSpec,
        out: &mut RunResult,
    ) -> Result<(), Error> {
        let lin = Linear::from_study(study, &spec.set)?;
        let fail = |e: PhysicsError| Error::new("study", "linearized_psd", e.0);
        let grid = match &self.frequencies {
            Some(g) => FrequencyGrid::log_bands(g.from, g.to, g.n),
            None => FrequencyGrid::of_random_road(&lin.front_road),
        }
        .map_err(fail)?;
        let res = linearized_psd(&lin.vehicle, &lin.road, &grid, &self.options()?).map_err(fail)?;
        let (nv, nb) = (self.variables.len(), self.bands.len());
        let mut cols = Vec::new();
        for (j, v) in self.variables.iter().enumerate() {
            let q = lin
                .quantity(v)
                .map_err(|e| Error::new("study", "linearized_psd", e))?;
            let (psd, rms): (Vec<f64>, Vec<f64>) = match q {
                Quantity::Vehicle(name) => {
                    let missing =
                        || Error::new("study", "linearized_psd", format!("no PSD of {name}"));
                    let psd = res.psd(name).ok_or_else(missing)?.to_vec();
                    let rms = self
                        .bands
                        .iter()
                        .map(|b| res.band_rms(name, b[0], b[1]).ok_or_else(missing))
                        .collect::<Result<_, _>>()?;
                    (psd, rms)
                }
                // The road's own spectrum, its band RMS in closed form (the bracket of (5.29)).
                Quantity::Road => {
                    let r = &lin.road;
                    let rms = self
                        .bands
                        .iter()
                        .map(|b| {
                            let (lo, hi) = (
                                b[0].max(lin.front_road.f_min),
                                b[1].min(lin.front_road.f_max),
                            );
                            if hi > lo {
                                band_variance(r.S_0, r.w_1, r.w_2, r.v, lo, hi).sqrt()
                            } else {
                                0.0
                            }
                        })
                        .collect();
                    (res.road_psd.clone(), rms)
                }
            };
            out.numbers[j * nb..(j + 1) * nb].copy_from_slice(&rms);
            cols.push(psd);
        }
        if let Some(w) = self.welch_data.get() {
            let label = Self::run_label(study, spec);
            for (j, v) in self.variables.iter().enumerate() {
                let name = format!("{v} @ {label}");
                let p = w.column(&name).ok_or_else(|| {
                    Error::new(
                        "study",
                        "linearized_psd",
                        format!(
                            "{}: no column \"{name}\" (the welch study must have the same grid)",
                            self.welch.as_deref().unwrap_or("")
                        ),
                    )
                })?;
                cols.push(grid.f.iter().map(|&f| interpolate(&w.f, p, f)).collect());
                for (k, b) in self.bands.iter().enumerate() {
                    let welch = crate::spectrum::band_rms(&w.f, p, b[0], b[1]);
                    out.numbers[nv * nb + j * nb + k] = welch;
                    out.numbers[2 * nv * nb + j * nb + k] = out.numbers[j * nb + k] / welch - 1.0;
                }
            }
        }
        let n = out.numbers.len();
        out.numbers[n - 2] = res.converged.iter().filter(|c| !**c).count() as f64;
        out.numbers[n - 1] = res.iterations.iter().copied().max().unwrap_or(0) as f64;
        let unconverged = res.non_converged();
        if !unconverged.is_empty() {
            let shown: Vec<String> = unconverged
                .iter()
                .take(8)
                .map(|f| format!("{f:.3}"))
                .collect();
            eprintln!(
                "linearized_psd {}: the iteration (5.31) did not converge at {} of {} frequencies: {} Hz{}",
                Self::run_label(study, spec),
                unconverged.len(),
                grid.f.len(),
                shown.join(", "),
                if unconverged.len() > shown.len() {
                    ", ..."
                } else {
                    ""
                }
            );
        }
        cols.push(res.converged.iter().map(|&c| c as i32 as f64).collect());
        cols.push(res.iterations.iter().map(|&i| i as f64).collect());
        cols.push(res.error.clone());
        for s in &res.sites {
            cols.extend([s.Z.clone(), s.c_eq.clone(), s.k_eq.clone()]);
        }
        out.histories = Some((grid.f.clone(), cols));
        Ok(())
    }

    fn series(&self) -> Option<SeriesFile<'_>> {
        Some(SeriesFile {
            variables: self.series.get().unwrap_or(&self.variables),
            suffix: "psd",
            axis: "frequency",
        })
    }

    fn shardable(&self) -> Result<(), String> {
        Err("a linearized_psd study writes spectra, which shards do not carry: run it whole".into())
    }

    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
}
