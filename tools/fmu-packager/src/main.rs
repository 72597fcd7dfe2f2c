//! The packaging half of `cargo xtask` (see `tools/xtask`), in a crate of its own so that
//! the task runner compiles nothing heavy before it has checked the machine:
//! - `fmu-packager descriptions <root>` regenerates the checked-in
//!   `<root>/modelDescription/*.xml` (FMI 2.0) and `<root>/modelDescription/fmi3/*.xml`,
//!   and the FMU crates `<root>/fmus/<dir>/` and `<root>/fmus3/<dir>/` of every entry of
//!   `FMUS` ([`FmuEntry::crate_files`]);
//! - `fmu-packager package <root> <build>...` does that and zips every FMU into
//!   `fmus/<ModelIdentifier>.fmu` (FMI 2.0) and `fmus/fmi3/<ModelIdentifier>.fmu` (FMI 3.0)
//!   with the libraries of the named builds (`platform.rs`: `linux`, `windows`,
//!   `linux-aarch64`, `macos`), each in its platform's directory, printing the paths; the
//!   target directory is the one `master/src/fmu_dir.rs` names.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use suspension::components::{FMUS, FmuEntry};
use suspension::description::Fmi;
use zip::write::SimpleFileOptions;

#[path = "../../../master/src/fmu_dir.rs"]
mod fmu_dir;
// The table of platforms; what to build with which linker is the xtask's.
#[allow(dead_code)]
mod platform;

use platform::Platform;

/// Both versions of every FMU.
const VERSIONS: [Fmi; 2] = [Fmi::V2, Fmi::V3];

/// The checked-in descriptions of `fmi` under `<root>/modelDescription`.
fn description_dir(root: &Path, fmi: Fmi) -> PathBuf {
    let dir = root.join("modelDescription");
    match fmi {
        Fmi::V2 => dir,
        Fmi::V3 => dir.join("fmi3"),
    }
}

/// Where the `.fmu` files of `fmi` go.
fn fmus_dir(root: &Path, fmi: Fmi) -> PathBuf {
    match fmi {
        Fmi::V2 => fmu_dir::fmu_dir(root),
        Fmi::V3 => fmu_dir::fmu3_dir(root),
    }
}

/// The shared libraries cargo builds for `fmu` (2.0: crate `fmus/<name>`, lib `<Id>`; 3.0:
/// crate `fmus3/<name>`, lib `<Id>_fmi3`, so that the two outputs do not collide) on
/// `platforms`, with their paths inside the `.fmu` (the platform directories of each
/// standard, [`platform::library`]).
fn binaries(
    root: &Path,
    fmu: &FmuEntry,
    fmi: Fmi,
    platforms: &[Platform],
) -> Vec<(PathBuf, String)> {
    let target = fmu_dir::target_dir(root);
    platforms
        .iter()
        .filter_map(|p| platform::library(&target, p, fmu.identifier, fmi == Fmi::V3))
        .collect()
}

/// `text` into `path` unless it already holds it (an unchanged file keeps its time stamp, so
/// cargo rebuilds nothing).
fn write_if_changed(path: &Path, text: &str) -> Result<()> {
    if fs::read_to_string(path).ok().as_deref() != Some(text) {
        if let Some(dir) = path.parent() {
            fs::create_dir_all(dir)?;
        }
        fs::write(path, text).with_context(|| format!("writing {}", path.display()))?;
        eprintln!("wrote {}", path.display());
    }
    Ok(())
}

/// The model descriptions and the FMU crates of every entry of `FMUS`.
fn write_descriptions(root: &Path) -> Result<()> {
    for fmi in VERSIONS {
        let dir = description_dir(root, fmi);
        for fmu in FMUS {
            let xml = (fmu.model_description)(fmi).map_err(anyhow::Error::msg)?;
            write_if_changed(&dir.join(format!("{}.xml", fmu.identifier)), &xml)?;
            for (path, text) in fmu.crate_files(fmi) {
                write_if_changed(&root.join(path), &text)?;
            }
        }
    }
    Ok(())
}

/// Entries in a fixed order with a fixed timestamp and mode: the same inputs give the
/// same bytes.
fn package(root: &Path, fmu: &FmuEntry, fmi: Fmi, platforms: &[Platform]) -> Result<PathBuf> {
    let mut files: Vec<(String, Vec<u8>)> = vec![(
        "modelDescription.xml".into(),
        (fmu.model_description)(fmi)
            .map_err(anyhow::Error::msg)?
            .into_bytes(),
    )];
    for (lib, entry) in binaries(root, fmu, fmi, platforms) {
        let bytes = fs::read(&lib).with_context(|| format!("reading {}", lib.display()))?;
        files.push((entry, bytes));
    }
    files.push((
        "documentation/index.html".into(),
        (fmu.documentation)(fmi).into_bytes(),
    ));
    // Resources of the 2.0 crate, the same for both versions.
    let crate_dir = root.join("fmus").join(fmu.dir);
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
    let out_dir = fmus_dir(root, fmi);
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
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args
        .iter()
        .map(String::as_str)
        .collect::<Vec<_>>()
        .as_slice()
    {
        ["descriptions", root] => write_descriptions(Path::new(root)),
        ["package", root, builds @ ..] => {
            let root = Path::new(root);
            let mut platforms = Vec::new();
            for name in builds {
                let Some(build) = platform::build(name) else {
                    bail!("unknown build {name}");
                };
                platforms.extend_from_slice(build.platforms);
            }
            if platforms.is_empty() {
                bail!("package: no build named, so no binaries for the FMUs");
            }
            write_descriptions(root)?;
            for fmi in VERSIONS {
                for fmu in FMUS {
                    println!("{}", package(root, fmu, fmi, &platforms)?.display());
                }
            }
            Ok(())
        }
        _ => bail!("usage: fmu-packager descriptions <root> | package <root> <build>..."),
    }
}
