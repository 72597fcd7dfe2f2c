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
        .args(["build", "--release", "--quiet"]);
    for fmu in FMUS {
        cmd.args(["-p", fmu.package]);
    }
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

/// The half-round bump of section 5.3.2 (r = 0.1016 m, u_0 = -0.2524 m) under a tire of
/// Table 5.1 at 10 and 5 m/s, run on `cosim`; prints the peak road velocity and tire force.
fn demo(root: &Path, target: &Path) -> Result<()> {
    let cargo = std::env::var("CARGO").unwrap_or_else(|_| "cargo".into());
    let status = Command::new(cargo)
        .current_dir(root)
        .args(["build", "--release", "--quiet", "-p", "cosim"])
        .status()?;
    if !status.success() {
        bail!("building cosim failed");
    }
    let cosim = target.join("release").join("cosim");
    let fmu = target.join("fmus").join("TireRoad.fmu");
    let out_dir = root.join("results").join("demo");
    fs::create_dir_all(&out_dir)?;
    println!("half-round bump r = 0.1016 m (thesis 5.3.2), point-contact tire k_t = 160000 N/m");
    for v in [10.0, 5.0] {
        let csv = out_dir.join(format!("tire_road_bump_{v}ms.csv"));
        let stop = (0.2524 + 0.1016 + 0.05) / v;
        let status = Command::new(&cosim)
            .args(["run", fmu.to_str().unwrap(), "--set", "road=4", "--set"])
            .arg(format!("v={v}"))
            .args([
                "--stop",
                &format!("{stop}"),
                "--step",
                "1e-4",
                "--record",
                "x_r,xdot_r,f",
            ])
            .args(["--out", csv.to_str().unwrap()])
            .status()?;
        if !status.success() {
            bail!("cosim run failed");
        }
        let text = fs::read_to_string(&csv)?;
        let mut lines = text.lines();
        let header: Vec<&str> = lines.next().unwrap_or_default().split(',').collect();
        let col = |name: &str| header.iter().position(|h| h.ends_with(name));
        let (ix, iv, i_f) = (col(".x_r"), col(".xdot_r"), col(".f"));
        let (mut x_max, mut v_max, mut f_min) = (0.0f64, 0.0f64, 0.0f64);
        for l in lines {
            let row: Vec<f64> = l.split(',').filter_map(|c| c.parse().ok()).collect();
            let get = |i: Option<usize>| i.and_then(|i| row.get(i)).copied().unwrap_or(0.0);
            x_max = x_max.max(get(ix));
            v_max = v_max.max(get(iv).abs());
            f_min = f_min.min(get(i_f));
        }
        println!(
            "  v = {v:4} m/s: peak road elevation {x_max:.4} m, peak road velocity {v_max:.2} m/s, \
             peak tire compression force {:.0} N  -> {}",
            -f_min,
            csv.display()
        );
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

fn main() -> Result<()> {
    let root = root();
    let task = std::env::args().nth(1).unwrap_or_default();
    match task.as_str() {
        "descriptions" => write_descriptions(&root),
        "fmus" => {
            write_descriptions(&root)?;
            let target = build(&root)?;
            for fmu in FMUS {
                let out = package(&root, &target, fmu)?;
                println!("{}", out.display());
            }
            Ok(())
        }
        "demo" => {
            write_descriptions(&root)?;
            let target = build(&root)?;
            for fmu in FMUS {
                package(&root, &target, fmu)?;
            }
            demo(&root, &target)
        }
        _ => bail!("usage: cargo xtask fmus | descriptions | demo"),
    }
}
