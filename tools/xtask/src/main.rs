//! Project tasks:
//! - `cargo xtask fmus` builds every FMU crate in release mode and packages
//!   `target/fmus/<ModelIdentifier>.fmu` (FMI 2.0, crates `fmus/*`) and
//!   `target/fmus/fmi3/<ModelIdentifier>.fmu` (FMI 3.0, crates `fmus3/*`);
//! - `cargo xtask descriptions` only regenerates the checked-in `modelDescription/*.xml`
//!   and `modelDescription/fmi3/*.xml`;
//! - `cargo xtask demo` builds the FMUs and the master `cosim` (release) and runs a study on it;
//! - `cargo xtask studies` builds the same and runs every study of `examples/studies/`.
//!
//! This crate is the light half: it depends on nothing that takes long to compile, so that
//! it can say what the machine lacks before anything is built. Building the master needs
//! libclang (bindgen, in the `fmi` crate's build script) and a font for the plot labels;
//! the FMUs need neither. The packaging half is `tools/fmu-packager`, built together with
//! the FMUs (one cargo invocation: one feature resolution, shared dependencies compiled
//! once) and run afterwards.

use std::fs;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};

// The packager writes into `fmu_dir::fmu_dir` and `fmu3_dir`; here only `target_dir` is
// needed.
#[allow(dead_code)]
#[path = "../../../master/src/fmu_dir.rs"]
mod fmu_dir;
#[path = "../../../master/src/font_path.rs"]
mod font_path;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .unwrap()
        .to_path_buf()
}

/// The Debian/Ubuntu packages of what building and running the master needs and this
/// machine lacks, with what each is for. libclang is looked for by `clang-sys`, the search
/// bindgen itself does (`LIBCLANG_PATH`, `llvm-config`, the usual library directories).
fn missing_for_master() -> Vec<(&'static str, &'static str)> {
    let mut missing = Vec::new();
    if clang_sys::load().is_err() {
        missing.push((
            "libclang-dev",
            "libclang, for bindgen in the master's fmi crate",
        ));
    }
    if font_path::find_font().is_none() {
        missing.push((
            "fonts-dejavu-core",
            "the DejaVu font, for the labels of the plots (or set COSIM_FONT)",
        ));
    }
    missing
}

/// One line: what is missing and the command that installs it.
fn missing_line(missing: &[(&str, &str)]) -> String {
    let what: Vec<&str> = missing.iter().map(|m| m.1).collect();
    let packages: Vec<&str> = missing.iter().map(|m| m.0).collect();
    format!(
        "missing {}; install with `apt-get install {}` (Debian, Ubuntu)",
        what.join(" and "),
        packages.join(" ")
    )
}

fn cargo() -> Command {
    Command::new(std::env::var("CARGO").unwrap_or_else(|_| "cargo".into()))
}

/// Build the FMU crates and the packager in release mode: one cargo invocation over exactly
/// these crates, so one feature resolution, whoever calls it (`fmus`, `descriptions`, `demo`,
/// `studies`): the FMUs that `tools/test.sh` tests are byte for byte the ones `demo` ships,
/// and a second call finds everything fresh. The master is not in it: `tools/test.sh` runs
/// the master that `cargo test` builds (dev profile), and compiling it and its dependencies
/// (fmi, bindgen, plotters, zip) optimized here took 147 s of the 301 s of this build on the
/// CI machine; see [`build_master`].
fn build(root: &Path) -> Result<PathBuf> {
    let status = cargo()
        .current_dir(root)
        .args(["build", "--release", "--quiet"])
        .args(["-p", "fmu-*", "-p", "fmu3-*", "-p", "fmu-packager"])
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build of the FMU crates failed");
    }
    Ok(fmu_dir::target_dir(root))
}

/// Build the master `cosim` in release mode (for `demo` and `studies`), in an invocation of
/// its own after [`build`]: a workspace-wide one would unify the features of the shared
/// dependencies (serde, num-traits, ...) differently, so the FMUs would be compiled again and
/// differ from the tested ones. `cargo build --release -p cosim` is the same invocation.
fn build_master(root: &Path) -> Result<()> {
    let status = cargo()
        .current_dir(root)
        .args(["build", "--release", "--quiet", "-p", "cosim"])
        .status()
        .context("running cargo build")?;
    if !status.success() {
        bail!("cargo build of the master cosim failed");
    }
    Ok(())
}

/// Run the packager built by [`build`] on the target directory.
fn packager(root: &Path, target: &Path, args: &[&str]) -> Result<()> {
    let exe = target.join("release").join("fmu-packager");
    let status = Command::new(&exe)
        .current_dir(root)
        .args(args)
        .status()
        .with_context(|| format!("running {}", exe.display()))?;
    if !status.success() {
        bail!("{} {} failed", exe.display(), args.join(" "));
    }
    Ok(())
}

/// Build and package every FMU; returns the target directory.
fn fmus(root: &Path) -> Result<PathBuf> {
    let target = build(root)?;
    packager(root, &target, &["package", &root.to_string_lossy()])?;
    Ok(target)
}

/// The study of Figs. 5.7-5.9: the quarter car of Table 5.1 over the half-round bump at
/// 10 m/s with the fixed-orifice and the tunable (ideal pressure-limited) damper, run on
/// `cosim study`; prints the peak sprung-mass displacement and velocity of each next to the
/// values the thesis states (section 5.3.2).
fn demo(root: &Path, target: &Path) -> Result<()> {
    let cosim = target.join("release").join("cosim");
    let study = root.join("examples/studies/fig5_7_quarter_car_bump.json");
    let status = Command::new(&cosim)
        .arg("study")
        .arg(&study)
        .arg("--quiet")
        .status()
        .context("running cosim")?;
    if !status.success() {
        bail!("cosim study {} failed", study.display());
    }
    let csv = root.join("results/fig5_7_quarter_car_bump.csv");
    let text = fs::read_to_string(&csv).with_context(|| csv.display().to_string())?;
    let mut lines = text.lines();
    let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
    let col = |name: &str| header.iter().position(|h| *h == name);
    let (Some(im), Some(ix), Some(iv)) = (
        col("damper.damper_model"),
        col("peak_x_s"),
        col("peak_xdot_s"),
    ) else {
        bail!("{}: unexpected columns {header:?}", csv.display());
    };
    println!();
    println!("Quarter car over the bump at 10 m/s (Table 5.1, nu = 1):");
    println!("  damper                   peak x_s (m)  thesis   peak xdot_s (m/s)  thesis");
    for l in lines {
        let row: Vec<&str> = l.split(',').collect();
        let (name, thesis) = match row[im] {
            "1" => ("fixed orifice", (0.036, 0.88)),
            "2" => ("tunable, ideal (3.31)", (0.020, 0.36)),
            other => bail!("unexpected damper_model {other}"),
        };
        let x: f64 = row[ix].parse()?;
        let v: f64 = row[iv].parse()?;
        println!(
            "  {name:<24} {x:>12.4}  {:>6.3}   {v:>17.3}  {:>6.2}",
            thesis.0, thesis.1
        );
    }
    println!("Plots: results/fig5_7_x_s.png, results/fig5_8_xdot_s.png, results/fig5_9_x_u.png");
    println!("Differences from the thesis are discussed in docs/validation.md.");
    Ok(())
}

/// Every study in `examples/studies/`, in name order.
fn studies(root: &Path, target: &Path) -> Result<()> {
    let cosim = target.join("release").join("cosim");
    let mut files: Vec<PathBuf> = fs::read_dir(root.join("examples/studies"))?
        .filter_map(|e| e.ok().map(|e| e.path()))
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    files.sort();
    let mut failed = Vec::new();
    for f in &files {
        println!("== {}", f.display());
        let status = Command::new(&cosim).arg("study").arg(f).status()?;
        if !status.success() {
            failed.push(f.display().to_string());
        }
    }
    if !failed.is_empty() {
        bail!("studies failed: {}", failed.join(", "));
    }
    Ok(())
}

/// The master's prerequisites for `task`, checked before anything is compiled: when one is
/// missing, that one line and exit status 1 (no error chain or backtrace to read through).
fn require_master(task: &str) {
    let missing = missing_for_master();
    if !missing.is_empty() {
        eprintln!("cargo xtask {task}: {}", missing_line(&missing));
        std::process::exit(1);
    }
}

fn main() -> Result<()> {
    let root = root();
    let task = std::env::args().nth(1).unwrap_or_default();
    match task.as_str() {
        "descriptions" => {
            // Built as `fmus` builds it (not `cargo run -p fmu-packager`, whose feature
            // resolution differs and would compile the shared dependencies a second time).
            let target = build(&root)?;
            packager(&root, &target, &["descriptions", &root.to_string_lossy()])
        }
        "fmus" => fmus(&root).map(|_| ()),
        "demo" => {
            require_master("demo");
            let target = fmus(&root)?;
            build_master(&root)?;
            demo(&root, &target)
        }
        "studies" => {
            require_master("studies");
            let target = fmus(&root)?;
            build_master(&root)?;
            studies(&root, &target)
        }
        _ => bail!("usage: cargo xtask fmus | descriptions | demo | studies"),
    }
}
