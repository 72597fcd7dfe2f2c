//! Project tasks:
//! - `cargo xtask fmus` builds every FMU crate in release mode and packages
//!   `target/fmus/<ModelIdentifier>.fmu`;
//! - `cargo xtask descriptions` only regenerates the checked-in `modelDescription/*.xml`;
//! - `cargo xtask demo` builds everything and runs a study on the bundled master `cosim`.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use anyhow::{Context, Result, bail};
use suspension::components::{FMUS, FmuEntry};
use zip::write::SimpleFileOptions;

fn root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .ancestors()
        .nth(2)
        .unwrap()
        .to_path_buf()
}

fn write_descriptions(root: &Path) -> Result<()> {
    let dir = root.join("modelDescription");
    fs::create_dir_all(&dir)?;
    for fmu in FMUS {
        let xml = (fmu.model_description)().map_err(anyhow::Error::msg)?;
        let path = dir.join(format!("{}.xml", fmu.identifier));
        if fs::read_to_string(&path).ok().as_deref() != Some(xml.as_str()) {
            fs::write(&path, xml)?;
            eprintln!("wrote {}", path.display());
        }
    }
    Ok(())
}

fn build(root: &Path) -> Result<PathBuf> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let mut cmd = Command::new(cargo);
    cmd.current_dir(root)
        // The whole workspace (not only the FMU crates): one feature resolution for every
        // crate, so that the master and the FMUs share their compiled dependencies.
        .args([
            "build",
            "--release",
            "--quiet",
            "--workspace",
            "--exclude",
            "xtask",
        ]);
    let status = cmd.status().context("running cargo build")?;
    if !status.success() {
        bail!("cargo build of the FMU crates failed");
    }
    let target = std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| root.join("target"));
    Ok(target)
}

/// Entries in a fixed order with a fixed timestamp and mode: the same inputs give the
/// same bytes.
fn package(root: &Path, target: &Path, fmu: &FmuEntry) -> Result<PathBuf> {
    let so = target
        .join("release")
        .join(format!("lib{}.so", fmu.identifier));
    let binary = fs::read(&so).with_context(|| format!("reading {}", so.display()))?;
    let mut files: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            (fmu.model_description)()
                .map_err(anyhow::Error::msg)?
                .into_bytes(),
        ),
        (format!("binaries/linux64/{}.so", fmu.identifier), binary),
        (
            "documentation/index.html".into(),
            (fmu.documentation)().into_bytes(),
        ),
    ];
    let crate_dir = root
        .join("fmus")
        .join(fmu.package.trim_start_matches("fmu-").replace('-', "_"));
    let resources = crate_dir.join("resources");
    if resources.is_dir() {
        let mut found = Vec::new();
        collect(&resources, &mut found)?;
        found.sort();
        for p in found {
            let rel = p
                .strip_prefix(&crate_dir)?
                .to_string_lossy()
                .replace('\\', "/");
            files.push((rel, fs::read(&p)?));
        }
    }
    let out_dir = target.join("fmus");
    fs::create_dir_all(&out_dir)?;
    let out = out_dir.join(format!("{}.fmu", fmu.identifier));
    let mut zip = zip::ZipWriter::new(fs::File::create(&out)?);
    let options = SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated)
        .last_modified_time(zip::DateTime::default())
        .unix_permissions(0o644);
    for (name, data) in &files {
        zip.start_file(name.as_str(), options)?;
        zip.write_all(data)?;
    }
    zip.finish()?;
    Ok(out)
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

fn collect(dir: &Path, out: &mut Vec<PathBuf>) -> Result<()> {
    for e in fs::read_dir(dir)? {
        let p = e?.path();
        if p.is_dir() {
            collect(&p, out)?
        } else {
            out.push(p)
        }
    }
    Ok(())
}

/// Write the model descriptions, build the workspace and package every FMU: returns the
/// target directory and the `.fmu` paths.
fn fmus(root: &Path) -> Result<(PathBuf, Vec<PathBuf>)> {
    write_descriptions(root)?;
    let target = build(root)?;
    let out = FMUS
        .iter()
        .map(|fmu| package(root, &target, fmu))
        .collect::<Result<Vec<_>>>()?;
    Ok((target, out))
}

fn main() -> Result<()> {
    let root = root();
    let task = std::env::args().nth(1).unwrap_or_default();
    match task.as_str() {
        "descriptions" => write_descriptions(&root),
        "fmus" => {
            for out in fmus(&root)?.1 {
                println!("{}", out.display());
            }
            Ok(())
        }
        "demo" => demo(&root, &fmus(&root)?.0),
        "studies" => studies(&root, &fmus(&root)?.0),
        _ => bail!("usage: cargo xtask fmus | descriptions | demo | studies"),
    }
}
