//! `cosim`: run and inspect FMI 2.0 Co-Simulation FMUs. A thin shell over the library.

use std::io::{BufWriter, Write};
use std::path::PathBuf;
use std::process::ExitCode;

use clap::{Parser, Subcommand};
use cosim::{Fmu, RunConfig, run_single};

#[derive(Parser)]
#[command(version, about = "Co-simulation master for FMI 2.0 Co-Simulation FMUs")]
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
    /// List the variables of an FMU.
    Info { fmu: PathBuf },
    /// Simulate one FMU and write the chosen variables as CSV.
    Run {
        fmu: PathBuf,
        /// Instance name (default: the model identifier); CSV columns are <instance>.<name>.
        #[arg(long)]
        instance: Option<String>,
        /// Set a parameter (or input start value) before initialization: name=value.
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
        /// Output CSV (default: stdout).
        #[arg(long)]
        out: Option<PathBuf>,
        /// Recording interval, a multiple of the step (default: every step).
        #[arg(long)]
        interval: Option<f64>,
    },
}

fn info(path: &PathBuf) -> Result<(), cosim::Error> {
    let fmu = Fmu::open(path)?;
    let i = &fmu.info;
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
    println!(
        "{:<12} {:>4}  {:<20} {:<11} {:<24} {:<9} {:<10} description",
        "name", "vr", "causality", "variability", "type", "unit", "start"
    );
    for v in &i.variables {
        let ty = match &v.declared_type {
            Some(d) => format!("{}({d})", v.kind.as_str()),
            None => v.kind.as_str().to_owned(),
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
        } => {
            let mut pairs = Vec::new();
            for s in &set {
                match s.split_once('=') {
                    Some((k, v)) => pairs.push((k.trim().to_owned(), v.trim().to_owned())),
                    None => {
                        eprintln!("error: --set {s}: expected VAR=VALUE");
                        return ExitCode::from(2);
                    }
                }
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
            run_single(&cfg, &mut w).map(|_| ())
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
