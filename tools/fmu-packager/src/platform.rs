//! The platforms the FMUs are built for, and where each one's binary goes inside an FMU: the
//! one table of `cargo xtask` (what to build, with which linker), its packager (what to put
//! where) and the tests (what to run or inspect), compiled into each with `#[path]`.
//!
//! Directory names: FMI 2.0 section 2.3 (`binaries/win64`, `linux64`, `darwin64`; the
//! standard has no name for 64-bit ARM) and the platform tuples `<arch>-<sys>` of the
//! `binaries` directory, FMI 3.0 section 2.5.1 (`x86_64-linux`, `aarch64-linux`,
//! `x86_64-windows`, `x86_64-darwin`, `aarch64-darwin`). FMI 2.0's `darwin64` holds a universal (x86-64 and arm64) library, so
//! that a 2.0 importer on either kind of Mac loads it natively; FMI 3.0 has a directory per
//! architecture.

use std::path::{Path, PathBuf};

/// How the libraries of a [`Build`] are linked.
#[derive(Clone, Copy, PartialEq, Eq, Debug)]
pub enum Linker {
    /// The host toolchain: `cargo build`, no `--target`.
    Host,
    /// `cargo build --target`, with the MinGW-w64 GCC as linker (`.cargo/config.toml`).
    MinGw,
    /// `cargo zigbuild --target`: zig links for the target, no sysroot needed.
    Zig,
    /// LLVM's Mach-O linker `ld64.lld` (`cargo build --target`, linker flavor `ld64.lld`),
    /// against the `libSystem.tbd` stubs that PyPI's zig ships, so no Apple SDK is needed.
    /// Not zig itself: its Mach-O linker refuses `-exported_symbols_list`, which cargo-zigbuild
    /// then drops, so every Rust symbol would be exported.
    Ld64,
}

/// One cargo invocation of `cargo xtask fmus`: every FMU crate for one Rust target (both
/// macOS ones in one invocation, whose libraries `llvm-lipo` then merges into the universal
/// ones of FMI 2.0's `darwin64`).
#[derive(Clone, Copy, Debug)]
pub struct Build {
    /// Its name in `FMU_PLATFORMS` and in messages.
    pub name: &'static str,
    /// The `--target` arguments and rustup targets (none: the host).
    pub rust_targets: &'static [&'static str],
    pub linker: Linker,
    /// The platforms its libraries are for.
    pub platforms: &'static [Platform],
}

/// One platform of an FMU: where its library is built and where it goes in the archive.
#[derive(Clone, Copy, Debug)]
pub struct Platform {
    /// The FMI 3.0 platform tuple (directory `binaries/<tuple>` of a 3.0 FMU).
    pub tuple: &'static str,
    /// The FMI 2.0 platform directory, where FMI 2.0 has one for this platform.
    pub fmi2_dir: Option<&'static str>,
    /// The target directory's subdirectory holding the library (`None`: `release/`).
    pub target_subdir: Option<&'static str>,
    /// Where the FMI 2.0 library comes from when it is not this platform's own (`darwin64`:
    /// the universal library).
    pub fmi2_subdir: Option<&'static str>,
    /// The library file name's prefix and extension (`lib<Id>.so`, `<Id>.dll`,
    /// `lib<Id>.dylib`).
    pub prefix: &'static str,
    pub extension: &'static str,
}

const LINUX: Platform = Platform {
    tuple: "x86_64-linux",
    fmi2_dir: Some("linux64"),
    target_subdir: None,
    fmi2_subdir: None,
    prefix: "lib",
    extension: "so",
};
const LINUX_AARCH64: Platform = Platform {
    tuple: "aarch64-linux",
    fmi2_dir: None,
    target_subdir: Some("aarch64-unknown-linux-gnu"),
    fmi2_subdir: None,
    prefix: "lib",
    extension: "so",
};
const WINDOWS: Platform = Platform {
    tuple: "x86_64-windows",
    fmi2_dir: Some("win64"),
    target_subdir: Some("x86_64-pc-windows-gnu"),
    fmi2_subdir: None,
    prefix: "",
    extension: "dll",
};
const MACOS_X86_64: Platform = Platform {
    tuple: "x86_64-darwin",
    fmi2_dir: Some("darwin64"),
    target_subdir: Some("x86_64-apple-darwin"),
    fmi2_subdir: Some(UNIVERSAL_APPLE_DARWIN),
    prefix: "lib",
    extension: "dylib",
};
const MACOS_AARCH64: Platform = Platform {
    tuple: "aarch64-darwin",
    fmi2_dir: None,
    target_subdir: Some("aarch64-apple-darwin"),
    fmi2_subdir: None,
    prefix: "lib",
    extension: "dylib",
};

/// The target directory's subdirectory of the universal (x86-64 and arm64) macOS libraries,
/// which `cargo xtask` merges from the two targets' (`release/` in it, as cargo's).
pub const UNIVERSAL_APPLE_DARWIN: &str = "universal-apple-darwin";

/// Every build, the host's first.
pub const BUILDS: [Build; 4] = [
    Build {
        name: "linux",
        rust_targets: &[],
        linker: Linker::Host,
        platforms: &[LINUX],
    },
    Build {
        name: "windows",
        rust_targets: &["x86_64-pc-windows-gnu"],
        linker: Linker::MinGw,
        platforms: &[WINDOWS],
    },
    Build {
        name: "linux-aarch64",
        rust_targets: &["aarch64-unknown-linux-gnu"],
        linker: Linker::Zig,
        platforms: &[LINUX_AARCH64],
    },
    Build {
        name: "macos",
        rust_targets: &["x86_64-apple-darwin", "aarch64-apple-darwin"],
        linker: Linker::Ld64,
        platforms: &[MACOS_X86_64, MACOS_AARCH64],
    },
];

/// The build of this name.
pub fn build(name: &str) -> Option<&'static Build> {
    BUILDS.iter().find(|b| b.name == name)
}

/// The shared library of FMU `id` (for FMI 3.0: `fmi3`) for `platform` in `target`, and
/// its path inside the FMU; `None` where the version has no directory for the platform.
pub fn library(
    target: &Path,
    platform: &Platform,
    id: &str,
    fmi3: bool,
) -> Option<(PathBuf, String)> {
    let (dir, subdir) = if fmi3 {
        (platform.tuple, platform.target_subdir)
    } else {
        (
            platform.fmi2_dir?,
            platform.fmi2_subdir.or(platform.target_subdir),
        )
    };
    let mut path = target.to_path_buf();
    if let Some(sub) = subdir {
        path.push(sub);
    }
    let (prefix, ext) = (platform.prefix, platform.extension);
    let crate_lib = if fmi3 {
        format!("{id}_fmi3")
    } else {
        id.to_owned()
    };
    path.push("release");
    path.push(format!("{prefix}{crate_lib}.{ext}"));
    Some((path, format!("binaries/{dir}/{id}.{ext}")))
}
