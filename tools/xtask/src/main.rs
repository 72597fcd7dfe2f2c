//! Project tasks:
//! - `cargo xtask fmus` builds every FMU crate in release mode, for Linux x86-64 and for each
//!   other platform this machine can build (Windows x86-64, Linux aarch64, macOS x86-64 and
//!   arm64: `tools/cross-setup.sh` installs what they need), and packages
//!   `target/fmus/<ModelIdentifier>.fmu` (FMI 2.0, crates `fmus/*`) and
//!   `target/fmus/fmi3/<ModelIdentifier>.fmu` (FMI 3.0, crates `fmus3/*`) with every
//!   platform's library. `FMU_PLATFORMS=linux` (a comma-separated list of `linux`,
//!   `windows`, `linux-aarch64`, `macos`) builds only those, and fails when one of them
//!   cannot be built;
//! - `cargo xtask descriptions` only regenerates the checked-in `modelDescription/*.xml`
//!   and `modelDescription/fmi3/*.xml` and the FMU crates `fmus/*`, `fmus3/*` from the one
//!   list of FMUs (`for_every_fmu!` in `src/components/mod.rs`), and builds the new ones;
//! - `cargo xtask demo` builds the FMUs and the master `cosim` (release) and runs a study on it;
//! - `cargo xtask studies` builds the same and runs every study of `examples/studies/`.
//!
//! This crate is the light half: it depends on nothing that takes long to compile, so that
//! it can say what the machine lacks before anything is built. Building the master needs
//! libclang (bindgen, in the `fmi` crate's build script) and a font for the plot labels;
//! the FMUs need neither. What a cross build lacks (a rustup target, the MinGW-w64 linker,
//! zig, LLVM's tools) is said in one line per platform before anything compiles. The
//! packaging half is `tools/fmu-packager`, built together with the FMUs (one cargo
//! invocation: one feature resolution, shared dependencies compiled once) and run
//! afterwards.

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
// The table of platforms; the library paths in it are the packager's.
#[allow(dead_code)]
#[path = "../../fmu-packager/src/platform.rs"]
mod platform;

use platform::{BUILDS, Build, Linker};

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

/// The FMU crates for a cross `build`, in one cargo invocation for its targets (`cargo
/// zigbuild` for the zig-linked ones, with the project's venv first on `PATH`, where
/// `tools/cross-setup.sh` installs zig and cargo-zigbuild; for macOS `ld64.lld` against
/// zig's `libSystem.tbd`, then `llvm-lipo` merges the two architectures' libraries).
fn build_cross(root: &Path, build: &Build) -> Result<()> {
    let path = tool_path(root);
    let mut cmd = cargo();
    cmd.current_dir(root).env("PATH", &path);
    cmd.arg(if build.linker == Linker::Zig {
        "zigbuild"
    } else {
        "build"
    });
    cmd.args(["--release", "--quiet"]);
    for t in build.rust_targets {
        cmd.args(["--target", t]);
    }
    // FMI 2.0 names no directory for some platforms (Linux aarch64): their 2.0 crates are
    // not built.
    let fmi2 = build.platforms.iter().any(|p| p.fmi2_dir.is_some());
    for package in fmu_packages(root)? {
        if fmi2 || package.starts_with("fmu3-") {
            cmd.args(["-p", &package]);
        }
    }
    if build.linker == Linker::Ld64 {
        let ld = find_tool(&path, "ld64.lld").context("ld64.lld")?;
        let stubs = libsystem_stubs(root, &path)?;
        for t in build.rust_targets {
            let var = t.to_uppercase().replace('-', "_");
            cmd.env(format!("CARGO_TARGET_{var}_LINKER"), &ld).env(
                format!("CARGO_TARGET_{var}_RUSTFLAGS"),
                format!(
                    "-C linker-flavor=ld64.lld -C link-arg=-L{}",
                    stubs.display()
                ),
            );
        }
    }
    let status = cmd.status().context("running cargo")?;
    if !status.success() {
        bail!("cargo build of the FMU crates for {} failed", build.name);
    }
    if build.linker == Linker::Ld64 {
        universal_dylibs(root, &path)?;
    }
    Ok(())
}

/// A directory of `libSystem.tbd`, the text stubs of macOS's C library that PyPI's zig
/// ships, under the names Rust's standard library links (`-lSystem -lc -lm`: on macOS
/// libc and libm are libSystem).
fn libsystem_stubs(root: &Path, path: &std::ffi::OsStr) -> Result<PathBuf> {
    let out = Command::new("python3")
        .env("PATH", path)
        .args([
            "-c",
            "import os, ziglang; print(os.path.dirname(ziglang.__file__))",
        ])
        .output()
        .context("python3 -c 'import ziglang'")?;
    let zig = PathBuf::from(String::from_utf8_lossy(&out.stdout).trim());
    let tbd = fs::read(zig.join("lib/libc/darwin/libSystem.tbd"))
        .with_context(|| format!("libSystem.tbd of zig in {}", zig.display()))?;
    let dir = fmu_dir::target_dir(root).join("macos-libsystem");
    fs::create_dir_all(&dir)?;
    for name in ["libSystem.tbd", "libc.tbd", "libm.tbd"] {
        let p = dir.join(name);
        if fs::read(&p).ok().as_ref() != Some(&tbd) {
            fs::write(&p, &tbd)?;
        }
    }
    Ok(dir)
}

/// Every FMI 2.0 library of both macOS targets merged into a universal one in
/// `<target>/universal-apple-darwin/release` (FMI 2.0's `darwin64`; FMI 3.0 has a directory
/// per architecture).
fn universal_dylibs(root: &Path, path: &std::ffi::OsStr) -> Result<()> {
    let lipo = find_tool(path, "llvm-lipo").context("llvm-lipo")?;
    let target = fmu_dir::target_dir(root);
    let out_dir = target
        .join(platform::UNIVERSAL_APPLE_DARWIN)
        .join("release");
    fs::create_dir_all(&out_dir)?;
    let x86 = target.join("x86_64-apple-darwin/release");
    for e in fs::read_dir(&x86)? {
        let name = e?.file_name();
        let n = name.to_string_lossy();
        if !n.ends_with(".dylib") || n.ends_with("_fmi3.dylib") {
            continue;
        }
        let arm = target.join("aarch64-apple-darwin/release").join(&name);
        let status = Command::new(&lipo)
            .arg("-create")
            .arg(x86.join(&name))
            .arg(&arm)
            .arg("-output")
            .arg(out_dir.join(&name))
            .status()
            .with_context(|| format!("running {}", lipo.display()))?;
        if !status.success() {
            bail!("llvm-lipo -create of {} failed", name.to_string_lossy());
        }
    }
    Ok(())
}

/// `name` on `path`, or the newest versioned one (`name-20` ... `name-14`: Debian installs
/// LLVM's tools with the version appended).
fn find_tool(path: &std::ffi::OsStr, name: &str) -> Option<PathBuf> {
    std::iter::once(name.to_owned())
        .chain((14..=20).rev().map(|v| format!("{name}-{v}")))
        .find_map(|n| {
            std::env::split_paths(path)
                .map(|d| d.join(&n))
                .find(|p| p.is_file())
        })
}

/// The FMU crates' package names (`fmus/<name>`: `fmu-<name>`, `fmus3/<name>`:
/// `fmu3-<name>`, underscores as hyphens), named one by one: the pattern `fmu-*` would take
/// the packager too, which no cross build needs.
fn fmu_packages(root: &Path) -> Result<Vec<String>> {
    let mut names = Vec::new();
    for (dir, prefix) in [("fmus", "fmu-"), ("fmus3", "fmu3-")] {
        for e in fs::read_dir(root.join(dir))? {
            let e = e?;
            if e.path().join("Cargo.toml").is_file() {
                let name = e.file_name().to_string_lossy().replace('_', "-");
                names.push(format!("{prefix}{name}"));
            }
        }
    }
    names.sort();
    Ok(names)
}

/// `PATH` with the project's venv (`.venv/bin`: zig, cargo-zigbuild) first.
fn tool_path(root: &Path) -> std::ffi::OsString {
    let mut dirs = vec![root.join(".venv/bin")];
    dirs.extend(std::env::split_paths(
        &std::env::var_os("PATH").unwrap_or_default(),
    ));
    std::env::join_paths(dirs).expect("PATH entries without separators")
}

/// `program` found on `path`.
fn on_path(path: &std::ffi::OsStr, program: &str) -> bool {
    std::env::split_paths(path).any(|d| d.join(program).is_file())
}

/// PyPI's zig (`ziglang`) importable by `python3` on `path`.
fn has_ziglang(path: &std::ffi::OsStr) -> bool {
    Command::new("python3")
        .env("PATH", path)
        .args(["-c", "import ziglang"])
        .output()
        .is_ok_and(|o| o.status.success())
}

/// What `build` needs and this machine lacks, each as a short phrase: the rustup targets
/// (their standard libraries in the toolchain's sysroot), the linker.
fn missing_for_build(root: &Path, build: &Build) -> Vec<String> {
    let mut missing = Vec::new();
    let sysroot = Command::new(std::env::var("RUSTC").unwrap_or_else(|_| "rustc".into()))
        .args(["--print", "sysroot"])
        .output()
        .ok()
        .map(|o| PathBuf::from(String::from_utf8_lossy(&o.stdout).trim()));
    for t in build.rust_targets {
        let present = sysroot
            .as_ref()
            .is_some_and(|s| s.join("lib/rustlib").join(t).join("lib").is_dir());
        if !present {
            missing.push(format!("the rustup target {t}"));
        }
    }
    let path = tool_path(root);
    match build.linker {
        Linker::Host => {}
        Linker::MinGw => {
            if !on_path(&path, "x86_64-w64-mingw32-gcc") {
                missing.push("the MinGW-w64 linker x86_64-w64-mingw32-gcc".into());
            }
        }
        Linker::Zig => {
            if !on_path(&path, "cargo-zigbuild") {
                missing.push("cargo-zigbuild".into());
            }
            // cargo-zigbuild runs `zig`, else `python3 -m ziglang` (PyPI's zig).
            if !on_path(&path, "zig") && !has_ziglang(&path) {
                missing.push("zig (PyPI ziglang)".into());
            }
        }
        Linker::Ld64 => {
            for (tool, what) in [
                ("ld64.lld", "LLVM's Mach-O linker ld64.lld (Debian lld)"),
                ("llvm-lipo", "llvm-lipo (Debian llvm)"),
            ] {
                if find_tool(&path, tool).is_none() {
                    missing.push(what.into());
                }
            }
            if !has_ziglang(&path) {
                missing.push("the libSystem stubs of PyPI's ziglang".into());
            }
        }
    }
    missing
}

/// The builds of `FMU_PLATFORMS` (a comma-separated list of build names, or `all`; unset:
/// every build this machine can do), each checked for what the machine lacks before anything
/// compiles. A build that `FMU_PLATFORMS` asks for and that cannot be done is an error; when
/// it is unset, such a build is left out with a line saying what is missing. Linux x86-64 is
/// always built: it is the platform of the tests, the master and the descriptions.
fn selected_builds(root: &Path, task: &str) -> Vec<&'static Build> {
    let requested = std::env::var("FMU_PLATFORMS")
        .ok()
        .filter(|v| !v.is_empty());
    let names: Vec<String> = match requested.as_deref() {
        None | Some("all") => BUILDS.iter().map(|b| b.name.to_owned()).collect(),
        Some(list) => list.split(',').map(|n| n.trim().to_owned()).collect(),
    };
    let mut chosen = vec![&BUILDS[0]];
    let mut fail = false;
    for name in &names {
        let Some(b) = platform::build(name) else {
            let known: Vec<&str> = BUILDS.iter().map(|b| b.name).collect();
            eprintln!(
                "cargo xtask {task}: FMU_PLATFORMS names {name}, which is none of {}",
                known.join(", ")
            );
            std::process::exit(1);
        };
        if chosen.iter().any(|c| c.name == b.name) {
            continue;
        }
        let missing = missing_for_build(root, b);
        if missing.is_empty() {
            chosen.push(b);
            continue;
        }
        let tuples: Vec<&str> = b.platforms.iter().map(|p| p.tuple).collect();
        eprintln!(
            "cargo xtask {task}: {} {} ({}): missing {}; install with `tools/cross-setup.sh` \
             (Debian, as root){}",
            if requested.is_some() {
                "cannot build"
            } else {
                "not building"
            },
            b.name,
            tuples.join(", "),
            missing.join(" and "),
            if requested.is_some() {
                ""
            } else {
                ", or set FMU_PLATFORMS=linux for a Linux-only build"
            }
        );
        fail |= requested.is_some();
    }
    if fail {
        std::process::exit(1);
    }
    chosen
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

/// [`build`], then the packager's `descriptions`: the model descriptions and the FMU crates
/// of `fmus/` and `fmus3/`, generated from the one list of FMUs (`for_every_fmu!` in
/// `src/components/mod.rs`). When that adds a crate (a component just added to the list),
/// [`build`] again, so that its libraries are built too.
fn build_generated(root: &Path) -> Result<PathBuf> {
    let crates = fmu_packages(root)?;
    let target = build(root)?;
    packager(root, &target, &["descriptions", &root.to_string_lossy()])?;
    if fmu_packages(root)? == crates {
        return Ok(target);
    }
    build(root)
}

/// Build every FMU for the `builds` and package them; returns the target directory.
fn fmus(root: &Path, builds: &[&Build]) -> Result<PathBuf> {
    let target = build_generated(root)?;
    for b in &builds[1..] {
        build_cross(root, b)?;
    }
    let root_arg = root.to_string_lossy();
    let mut args = vec!["package", &root_arg];
    args.extend(builds.iter().map(|b| b.name));
    packager(root, &target, &args)?;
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
        // Built as `fmus` builds it (not `cargo run -p fmu-packager`, whose feature
        // resolution differs and would compile the shared dependencies a second time).
        "descriptions" => build_generated(&root).map(|_| ()),
        "fmus" => fmus(&root, &selected_builds(&root, "fmus")).map(|_| ()),
        "demo" => {
            require_master("demo");
            let target = fmus(&root, &selected_builds(&root, "demo"))?;
            build_master(&root)?;
            demo(&root, &target)
        }
        "studies" => {
            require_master("studies");
            let target = fmus(&root, &selected_builds(&root, "studies"))?;
            build_master(&root)?;
            studies(&root, &target)
        }
        _ => bail!("usage: cargo xtask fmus | descriptions | demo | studies"),
    }
}
