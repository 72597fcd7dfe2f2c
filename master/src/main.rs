//! `cosim`: run and inspect FMI 2.0 and 3.0 Co-Simulation FMUs. A thin shell over the library.

use std::io::{BufWriter, Write};
use std::path::{Path, PathBuf};
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use cosim::{FmiVersion, Fmu, RunConfig, RunOptions, System, run_single};

#[derive(Parser)]
#[command(
    version,
    about = "Co-simulation master for FMI 2.0 and 3.0 Co-Simulation FMUs"
)]
struct Cli {
    /// Echo FMU log messages to stderr.
    #[arg(short, long, global = true)]
    verbose: bool,
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand)]
#[allow(clippy::large_enum_variant)] // parsed once
enum Command {
    /// Say which FMI version an FMU is and list its variables.
    Info { fmu: PathBuf },
    /// Simulate a system (SYSTEM.json, see docs/system-format.md, or an SSP archive
    /// SYSTEM.ssp, see docs/ssp.md) or one FMU (X.fmu) and write the chosen variables as
    /// CSV.
    Run {
        fmu: PathBuf,
        /// Instance name (default: the model identifier); CSV columns are <instance>.<name>.
        #[arg(long)]
        instance: Option<String>,
        /// Set a parameter (or input start value) before initialization: name=value
        /// (inst.name=value for a system).
        #[arg(long = "set", value_name = "VAR=VALUE")]
        set: Vec<String>,
        #[arg(long)]
        start: Option<f64>,
        #[arg(long)]
        stop: Option<f64>,
        /// Communication step size.
        #[arg(long)]
        step: Option<f64>,
        #[arg(long)]
        tolerance: Option<f64>,
        /// CSV with a time column and columns named after FMU inputs (linearly interpolated).
        #[arg(long)]
        input: Option<PathBuf>,
        /// Also pass the input slopes with fmi2SetRealInputDerivatives (canInterpolateInputs).
        #[arg(long)]
        interpolate_inputs: bool,
        /// Comma-separated variables to record (default: all outputs).
        #[arg(long, value_delimiter = ',')]
        record: Option<Vec<String>>,
        /// Output CSV (default: the system's recording.csv, else stdout).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Recording interval, a multiple of the step (default: every step).
        #[arg(long)]
        interval: Option<f64>,
        /// A system with the FMUs of this FMI version (2.0 or 3.0) for every component
        /// named by model identifier (the 3.0 ones are target/fmus/fmi3/<Id>.fmu).
        #[arg(long, value_name = "VERSION")]
        fmi: Option<FmiVersion>,
    },
    /// Write a system (SYSTEM.json) as an SSP 1.0 archive with its FMUs, which
    /// OMSimulator, libcosim, FMPy and `cosim run` run (docs/ssp.md).
    ExportSsp {
        system: PathBuf,
        /// The archive (default: SYSTEM.ssp beside SYSTEM.json).
        #[arg(short, long)]
        out: Option<PathBuf>,
        /// The system with the FMUs of this FMI version (2.0 or 3.0), as `run --fmi`.
        #[arg(long, value_name = "VERSION")]
        fmi: Option<FmiVersion>,
    },
    /// Run a study (STUDY.json, see docs/study-format.md): many runs of one system in
    /// parallel, reduced to a results CSV and PNG plots; prints the results table.
    Study {
        study: PathBuf,
        /// Worker threads (default: one per core).
        #[arg(long)]
        threads: Option<usize>,
        /// No progress bar.
        #[arg(short, long)]
        quiet: bool,
        /// Run only the K-th of N contiguous parts of the runs and write their raw results
        /// as JSON lines (to --out, else stdout) for --merge; failed runs are rows too.
        #[arg(long, value_name = "K/N", conflicts_with_all = ["merge", "manifest"])]
        shard: Option<cosim::study::Shard>,
        /// Shard output file (default: stdout).
        #[arg(long, requires = "shard")]
        out: Option<PathBuf>,
        /// Merge the shard files of --shard into the study's CSV and plots (the same bytes
        /// as running the study whole); prints the results table.
        #[arg(long, num_args = 1.., value_name = "SHARD")]
        merge: Vec<PathBuf>,
        /// Print what a worker needs to run shards, as JSON: the run count and the absolute
        /// paths of the study file, the system file and each component's FMU.
        #[arg(long, conflicts_with = "merge")]
        manifest: bool,
        /// The system with the FMUs of this FMI version (2.0 or 3.0), as `run --fmi`.
        #[arg(long, value_name = "VERSION")]
        fmi: Option<FmiVersion>,
    },
    /// Run a system and the monolithic reference of the same components; print the
    /// largest difference of every recorded variable.
    Compare {
        system: PathBuf,
        /// Set a parameter of both: inst.var=value.
        #[arg(long = "set", value_name = "INST.VAR=VALUE")]
        set: Vec<String>,
        #[arg(long)]
        stop: Option<f64>,
        #[arg(long)]
        step: Option<f64>,
        /// The system with the FMUs of this FMI version (2.0 or 3.0), as `run --fmi`.
        #[arg(long, value_name = "VERSION")]
        fmi: Option<FmiVersion>,
    },
}

fn split_set(set: &[String]) -> Result<Vec<(String, String)>, String> {
    set.iter()
        .map(|s| {
            s.split_once('=')
                .map(|(k, v)| (k.trim().to_owned(), v.trim().to_owned()))
                .ok_or_else(|| format!("--set {s}: expected VAR=VALUE"))
        })
        .collect()
}

/// `--set` pairs, or the exit code of a usage error (reported on stderr).
fn set_pairs(set: &[String]) -> Result<Vec<(String, String)>, ExitCode> {
    split_set(set).map_err(|e| {
        eprintln!("error: {e}");
        ExitCode::from(2)
    })
}

fn open_out(out: Option<&PathBuf>) -> Result<Box<dyn Write>, String> {
    Ok(match out {
        Some(p) => Box::new(BufWriter::new(
            std::fs::File::create(p).map_err(|e| format!("{}: {e}", p.display()))?,
        )),
        None => Box::new(BufWriter::new(std::io::stdout().lock())),
    })
}

/// `cosim run SYSTEM.json`: the rows recorded up to a failure are written in any case.
fn run_system(
    path: &Path,
    fmi: Option<FmiVersion>,
    opts: &RunOptions,
    out: Option<PathBuf>,
) -> Result<(), String> {
    let sys = System::load_with(path, fmi).map_err(|e| e.to_string())?;
    warn_archive(&sys);
    let out = out.or_else(|| sys.file.recording.csv.as_ref().map(|c| sys.base.join(c)));
    let (rec, result) = sys.run(opts);
    if let Some(rec) = rec {
        let mut w = open_out(out.as_ref())?;
        rec.write_csv(&mut w)
            .map_err(|e| format!("write CSV: {e}"))?;
        if let Some(e) = &rec.ended {
            eprintln!("note: {e}");
        }
    }
    result.map(|_| ()).map_err(|e| e.to_string())
}

/// What an imported SSP archive set that the system ignores (parameters of no variable).
fn warn_archive(sys: &System) {
    for w in sys.archive.iter().flat_map(|a| &a.warnings) {
        eprintln!("warning: {w}");
    }
}

/// `cosim export-ssp SYSTEM.json`: the archive, and a note of what only `cosim` applies.
fn export_ssp(path: &Path, fmi: Option<FmiVersion>, out: Option<PathBuf>) -> Result<(), String> {
    let sys = System::load_with(path, fmi).map_err(|e| e.to_string())?;
    let out = out.unwrap_or_else(|| path.with_extension("ssp"));
    let notes = cosim::ssp::export(&sys, path, &out).map_err(|e| e.to_string())?;
    if !notes.is_empty() {
        eprintln!(
            "note: kept in cosim's annotation, which OMSimulator, libcosim and FMPy skip \
             (they run their own fixed-step master): {}",
            notes.join(", ")
        );
    }
    println!("wrote {}", out.display());
    Ok(())
}

/// What `cosim study` does besides running the study whole.
enum StudyMode {
    Whole,
    Shard(cosim::study::Shard, Option<PathBuf>),
    Merge(Vec<PathBuf>),
    Manifest,
}

/// `cosim study STUDY.json`: results of failed runs are written (with their error) too.
fn run_study(
    path: &Path,
    fmi: Option<FmiVersion>,
    threads: Option<usize>,
    quiet: bool,
    mode: StudyMode,
) -> Result<(), String> {
    let study = cosim::Study::load_with(path, fmi).map_err(|e| e.to_string())?;
    warn_archive(&study.system);
    let result = match mode {
        StudyMode::Whole => study.run(threads, quiet),
        StudyMode::Merge(files) => study.merge(&files),
        StudyMode::Manifest => return manifest(path, &study),
        StudyMode::Shard(shard, out) => {
            let mut w = open_out(out.as_ref())?;
            let failed = study
                .run_shard(shard, threads, quiet, &mut w)
                .map_err(|e| e.to_string())?;
            if failed > 0 {
                eprintln!("shard {shard}: {failed} runs failed (their rows carry the messages)");
            }
            return Ok(());
        }
    }
    .map_err(|e| e.to_string())?;
    let files = study.write(&result).map_err(|e| e.to_string());
    // The results table, aligned, on stdout.
    let mut head: Vec<String> = result.parameter_columns.clone();
    head.extend(result.number_columns.iter().cloned());
    let rows: Vec<Vec<String>> = result
        .runs
        .iter()
        .map(|r| {
            let mut c = r.values.clone();
            c.extend(r.numbers.iter().map(|x| {
                if x.is_finite() {
                    format!("{x:.5}")
                } else {
                    "failed".into()
                }
            }));
            c
        })
        .collect();
    let width: Vec<usize> = (0..head.len())
        .map(|j| {
            rows.iter()
                .map(|r| r[j].len())
                .chain([head[j].len()])
                .max()
                .unwrap_or(0)
        })
        .collect();
    let line = |cells: &[String]| {
        cells
            .iter()
            .zip(&width)
            .map(|(c, w)| format!("{c:>w$}"))
            .collect::<Vec<_>>()
            .join("  ")
    };
    if let Some(t) = &study.file.title {
        println!("{t}");
    }
    println!("{}", line(&head));
    for r in &rows {
        println!("{}", line(r));
    }
    for r in &result.runs {
        if let Some(e) = &r.error {
            eprintln!("run {} failed: {e}", result.label(r));
        }
    }
    for f in files? {
        println!("wrote {}", f.display());
    }
    match result.failures() {
        0 => Ok(()),
        n => Err(format!("{n} of {} runs failed", result.runs.len())),
    }
}

/// `cosim study --manifest`: what a worker needs, for `tools/dask_study.py`.
fn manifest(path: &Path, study: &cosim::Study) -> Result<(), String> {
    let abs = |p: &Path| {
        std::fs::canonicalize(p)
            .map(|p| p.display().to_string())
            .map_err(|e| format!("{}: {e}", p.display()))
    };
    let fmus = study
        .system
        .fmu_paths()
        .iter()
        .map(|p| abs(p))
        .collect::<Result<Vec<_>, _>>()?;
    let m = serde_json::json!({
        "runs": study.run_count().map_err(|e| e.to_string())?,
        "study": abs(path)?,
        "system": abs(&study.base.join(&study.file.system))?,
        "fmus": fmus,
    });
    println!("{m}");
    Ok(())
}

/// Relative tolerance of the monolithic reference of `cosim compare`: its global error is
/// 10-100 times this (docs/coupling.md), far below the coupling errors it measures.
#[cfg(feature = "monolithic")]
const REFERENCE_RTOL: f64 = 1e-10;

#[cfg(feature = "monolithic")]
fn compare(path: &Path, fmi: Option<FmiVersion>, opts: &RunOptions) -> Result<(), String> {
    use suspension::monolithic::{RefComponent, RefConnection, simulate};
    let sys = System::load_with(path, fmi).map_err(|e| e.to_string())?;
    let (rec, result) = sys.run(opts);
    result.map_err(|e| e.to_string())?;
    let rec = rec.expect("a successful run has a recorder");
    let f = &sys.file;
    let comps: Vec<RefComponent> = f
        .components
        .iter()
        .zip(&sys.fmus)
        .map(|(c, fmu)| RefComponent {
            name: c.name.clone(),
            model: fmu.info.model_identifier.clone(),
            parameters: c
                .parameters
                .iter()
                .map(|(k, v)| (k.clone(), v.text()))
                .chain(opts.set.iter().filter_map(|(name, v)| {
                    let (inst, var) = cosim::system::split_name(name)?;
                    (inst == c.name).then(|| (var.to_owned(), v.clone()))
                }))
                .filter_map(|(k, text)| {
                    let var = fmu.info.variable(&k)?;
                    let x = text.parse::<f64>().ok().or_else(|| {
                        let items = fmu.info.enumerations.get(var.declared_type.as_ref()?)?;
                        items
                            .iter()
                            .find(|(n, _)| *n == text)
                            .map(|(_, v)| *v as f64)
                    });
                    x.or(match text.as_str() {
                        "true" => Some(1.0),
                        "false" => Some(0.0),
                        _ => None,
                    })
                    .map(|x| (k, x))
                })
                .collect(),
        })
        .collect();
    let pair = |s: &str| {
        let (a, b) = cosim::system::split_name(s).expect("validated");
        (a.to_owned(), b.to_owned())
    };
    let mut conns = Vec::new();
    for c in &f.connections {
        for (i, s) in c.sources().into_iter().enumerate() {
            conns.push(RefConnection {
                from: pair(s),
                to: pair(&c.to),
                factor: c.factor,
                offset: if i == 0 { c.offset } else { 0.0 },
            });
        }
    }
    let record: Vec<(String, String)> = rec.headers()[1..].iter().map(|h| pair(h)).collect();
    let e = &f.experiment;
    let stop = opts.stop.unwrap_or(e.stop);
    let dt = (rec.row(1)[0] - rec.row(0)[0]).max(1e-12);
    let reference = simulate(&comps, &conns, e.start, stop, dt, REFERENCE_RTOL, &record)?;
    println!("variable,max_abs_difference,max_abs_reference");
    // Pair the rows by time (both are sorted).
    let mut pairs = Vec::new();
    let mut i = 0;
    for (k, &t) in reference.time.iter().enumerate() {
        while i < rec.rows() && rec.row(i)[0] < t - 1e-9 * (1.0 + t.abs()) {
            i += 1;
        }
        if i < rec.rows() && (rec.row(i)[0] - t).abs() <= 1e-9 * (1.0 + t.abs()) {
            pairs.push((i, k));
        }
    }
    if pairs.is_empty() {
        return Err("the reference and the co-simulation share no time points".into());
    }
    for (j, h) in rec.headers()[1..].iter().enumerate() {
        let (mut err, mut scale) = (0.0f64, 0.0f64);
        for &(i, k) in &pairs {
            let r = reference.values[j][k];
            err = err.max((rec.row(i)[j + 1] - r).abs());
            scale = scale.max(r.abs());
        }
        println!("{h},{err:e},{scale:e}");
    }
    Ok(())
}

#[cfg(not(feature = "monolithic"))]
fn compare(_: &Path, _: Option<FmiVersion>, _: &RunOptions) -> Result<(), String> {
    Err("cosim was built without the monolithic reference: cargo build -p cosim --features monolithic".into())
}

fn info(path: &PathBuf) -> Result<(), cosim::Error> {
    let fmu = Fmu::open(path)?;
    let i = &fmu.info;
    let v = i.fmi_version;
    println!("FMI {v} Co-Simulation FMU");
    match v {
        FmiVersion::V2 => {
            println!(
                "{} (modelIdentifier {}, guid {})",
                i.model_name, i.model_identifier, i.guid
            );
            println!(
                "canInterpolateInputs={} maxOutputDerivativeOrder={} canGetAndSetFMUstate={} canSerializeFMUstate={}",
                i.can_interpolate_inputs,
                i.max_output_derivative_order,
                i.can_get_and_set_fmu_state,
                i.can_serialize_fmu_state
            );
        }
        FmiVersion::V3 => {
            println!(
                "{} (modelIdentifier {}, instantiationToken {})",
                i.model_name, i.model_identifier, i.guid
            );
            println!(
                "maxOutputDerivativeOrder={} canGetAndSetFMUState={} canSerializeFMUState={} (no input derivatives: inputs are held over each step)",
                i.max_output_derivative_order,
                i.can_get_and_set_fmu_state,
                i.can_serialize_fmu_state
            );
        }
    }
    println!(
        "{:<12} {:>4}  {:<20} {:<11} {:<24} {:<9} {:<10} description",
        "name", "vr", "causality", "variability", "type", "unit", "start"
    );
    for v in &i.variables {
        let ty = match &v.declared_type {
            Some(d) => format!("{}({d})", v.type_name(i.fmi_version)),
            None => v.type_name(i.fmi_version),
        };
        println!(
            "{:<12} {:>4}  {:<20} {:<11} {:<24} {:<9} {:<10} {}",
            v.name,
            v.vr,
            v.causality.to_string(),
            v.variability.to_string(),
            ty,
            v.unit.as_deref().unwrap_or(""),
            v.start.as_deref().unwrap_or(""),
            v.description.as_deref().unwrap_or("")
        );
    }
    Ok(())
}

fn main() -> ExitCode {
    restore_sigpipe();
    let cli = Cli::parse();
    cosim::logger::install();
    cosim::logger::set_verbose(cli.verbose);
    let result = match cli.command {
        Command::Info { fmu } => info(&fmu),
        Command::Run {
            fmu,
            instance,
            set,
            start,
            stop,
            step,
            tolerance,
            input,
            interpolate_inputs,
            record,
            out,
            interval,
            fmi,
        } => {
            let pairs = match set_pairs(&set) {
                Ok(p) => p,
                Err(code) => return code,
            };
            if fmu
                .extension()
                .is_some_and(|e| e == "json" || e.eq_ignore_ascii_case("ssp"))
            {
                let opts = RunOptions {
                    set: pairs,
                    stop,
                    step,
                    logging: cli.verbose,
                    ..RunOptions::default()
                };
                return finish(run_system(&fmu, fmi, &opts, out));
            }
            if fmi.is_some() {
                eprintln!(
                    "error: --fmi picks the FMUs of a system file; an .fmu file is its own version"
                );
                return ExitCode::from(2);
            }
            let cfg = RunConfig {
                fmu,
                instance,
                set: pairs,
                start,
                stop,
                step,
                tolerance,
                input,
                interpolate_inputs,
                record,
                interval,
                logging: cli.verbose,
            };
            let mut w: Box<dyn Write> = match &out {
                Some(p) => match std::fs::File::create(p) {
                    Ok(f) => Box::new(BufWriter::new(f)),
                    Err(e) => {
                        eprintln!("error: {}: {e}", p.display());
                        return ExitCode::from(2);
                    }
                },
                None => Box::new(BufWriter::new(std::io::stdout().lock())),
            };
            run_single(&cfg, &mut w).map(|f| {
                if let Some(e) = f.ended {
                    eprintln!("note: {e}");
                }
            })
        }
        Command::Study {
            study,
            threads,
            quiet,
            shard,
            out,
            merge,
            manifest,
            fmi,
        } => {
            let mode = match (shard, merge.is_empty(), manifest) {
                (Some(s), _, _) => StudyMode::Shard(s, out),
                (None, false, _) => StudyMode::Merge(merge),
                (None, true, true) => StudyMode::Manifest,
                (None, true, false) => StudyMode::Whole,
            };
            return finish(run_study(&study, fmi, threads, quiet, mode));
        }
        Command::ExportSsp { system, out, fmi } => {
            return finish(export_ssp(&system, fmi, out));
        }
        Command::Compare {
            system,
            set,
            stop,
            step,
            fmi,
        } => {
            let set = match set_pairs(&set) {
                Ok(p) => p,
                Err(code) => return code,
            };
            let opts = RunOptions {
                set,
                stop,
                step,
                logging: cli.verbose,
                ..RunOptions::default()
            };
            return finish(compare(&system, fmi, &opts));
        }
    };
    match result {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

/// End quietly when stdout is a closed pipe (`cosim info X.fmu | head`), as Unix tools do:
/// the Rust runtime ignores SIGPIPE, so every `println!` after the reader left would panic
/// ("failed printing to stdout: Broken pipe"). With the default disposition the process
/// ends by the signal, silently, like `cat` or `yes`.
fn restore_sigpipe() {
    #[cfg(unix)]
    // SAFETY: called first in `main`, before any other thread exists; SIG_DFL is a valid
    // disposition for SIGPIPE.
    unsafe {
        libc::signal(libc::SIGPIPE, libc::SIG_DFL);
    }
}

fn finish(r: Result<(), String>) -> ExitCode {
    match r {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
