//! Where `cargo xtask fmus` puts what it builds: `<target>/fmus/<Id>.fmu` (FMI 2.0),
//! `<target>/fmus/fmi3/<Id>.fmu` (FMI 3.0) and `<target>/release/`, `<target>` being
//! `$CARGO_TARGET_DIR` when set (relative to the workspace root, where xtask runs cargo) and
//! `<workspace>/target` otherwise. The one lookup of the xtask and its packager (compiled
//! into them with `#[path]`), the master's model-identifier search and the tests;
//! `tests/python/target_paths.py` is its Python twin.

use std::path::{Path, PathBuf};

/// The cargo target directory of the workspace at `root`.
pub fn target_dir(root: &Path) -> PathBuf {
    match std::env::var_os("CARGO_TARGET_DIR") {
        Some(dir) => root.join(dir),
        None => root.join("target"),
    }
}

/// The directory of the packaged FMUs of the workspace at `root`.
pub fn fmu_dir(root: &Path) -> PathBuf {
    target_dir(root).join("fmus")
}

/// The directory of the packaged FMI 3.0 FMUs of the workspace at `root`.
pub fn fmu3_dir(root: &Path) -> PathBuf {
    fmu_dir(root).join("fmi3")
}
