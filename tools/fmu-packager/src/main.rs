//! The packaging half of `cargo xtask` (see `tools/xtask`), in a crate of its own so that
//! the task runner compiles nothing heavy before it has checked the machine:
//! - `fmu-packager descriptions <root>` regenerates the checked-in
//!   `<root>/modelDescription/*.xml`;
//! - `fmu-packager package <root> <target-dir>` does that and zips every FMU built in
//!   `<target-dir>/release` into `<target-dir>/fmus/<ModelIdentifier>.fmu`, printing the paths.

use std::fs;
use std::io::Write;
use std::path::{Path, PathBuf};

use anyhow::{Context, Result, bail};
use suspension::components::{FMUS, FmuEntry};
use zip::write::SimpleFileOptions;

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
        ["package", root, target] => {
            let root = Path::new(root);
            write_descriptions(root)?;
            for fmu in FMUS {
                println!("{}", package(root, Path::new(target), fmu)?.display());
            }
            Ok(())
        }
        _ => bail!("usage: fmu-packager descriptions <root> | package <root> <target-dir>"),
    }
}
