//! Opening an FMU: reading its version and description, loading its library, instantiating.

use std::ffi::{CString, c_void};
use std::fs::File;
use std::io::Read;
use std::path::Path;
use std::sync::Arc;

use fmi::fmi2::CallbackFunctions;
use fmi::fmi2::binding as b2;
use fmi::fmi2::import::Fmi2Import;
use fmi::traits::FmiImport;
use quick_xml::events::Event;

use super::{Api, Hot2, Hot3, Import, Slave, fmi3};
use crate::Error;
use crate::logger::{self, LogBuffer};
use crate::model::{FmiVersion, Kind, ModelInfo, Type, attr};

/// An opened FMU: its model description, the parts of the archive an importer needs
/// unpacked into a temporary directory ([`unpack`]), ready to instantiate (any number of
/// times).
pub struct Fmu {
    pub info: Arc<ModelInfo>,
    import: Arc<Import>,
    /// The platform directories of the archive's `binaries/` (for the error when this
    /// platform's is missing).
    platforms: Vec<String>,
}

/// The name of the description in an FMU archive (FMI 2.0 section 2.3, 3.0 section 2.5).
const DESCRIPTION: &str = "modelDescription.xml";

/// The FMU archive at `path`, and its `modelDescription.xml`.
fn read_description(
    path: &Path,
    ctx: &dyn Fn(String) -> Error,
) -> Result<(zip::ZipArchive<File>, String), Error> {
    let file = File::open(path).map_err(|e| ctx(format!("cannot read: {e}")))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| ctx(format!("cannot read: {e}")))?;
    let mut xml = String::new();
    zip.by_name(DESCRIPTION)
        .map_err(|e| ctx(format!("{DESCRIPTION}: {e}")))?
        .read_to_string(&mut xml)
        .map_err(|e| ctx(format!("{DESCRIPTION}: {e}")))?;
    Ok((zip, xml))
}

/// The FMI version a description declares: the `fmiVersion` attribute of its root element
/// (`fmiModelDescription`, FMI 2.0 section 2.2.1, 3.0 section 2.4.1), read without parsing
/// the rest.
fn version_of(xml: &str) -> Result<FmiVersion, String> {
    let mut reader = quick_xml::Reader::from_str(xml);
    let root = loop {
        match reader.read_event() {
            Ok(Event::Start(e) | Event::Empty(e)) => break e,
            Ok(Event::Eof) => return Err(format!("{DESCRIPTION}: no root element")),
            Ok(_) => continue,
            Err(e) => return Err(format!("{DESCRIPTION}: {e}")),
        }
    };
    if root.local_name().as_ref() != "fmiModelDescription" {
        return Err(format!(
            "{DESCRIPTION}: root element <{}>, expected <fmiModelDescription>",
            root.name().as_ref()
        ));
    }
    let v = attr(&root, "fmiVersion")?
        .ok_or_else(|| format!("{DESCRIPTION}: no fmiVersion attribute"))?;
    match v.trim().split('.').next() {
        Some("2") => Ok(FmiVersion::V2),
        Some("3") => Ok(FmiVersion::V3),
        _ => Err(format!("fmiVersion \"{v}\": cosim imports FMI 2.0 and 3.0")),
    }
}

/// The FMI version of the FMU at `path`, from its `modelDescription.xml` alone (nothing
/// else is unzipped).
pub fn fmi_version(path: impl AsRef<Path>) -> Result<FmiVersion, Error> {
    let path = path.as_ref();
    let ctx = |m: String| Error::new(path.display().to_string(), "open", m);
    let (_, xml) = read_description(path, &ctx)?;
    version_of(&xml).map_err(ctx)
}

/// Unpack into `root` the entries of `zip` an importer needs: the `resources/` directory
/// (which the FMU reads at its `fmuResourceLocation` / `resourcePath`) and `lib_dir`, this
/// platform's `binaries/<platform>/` (`None`: the `fmi` crate knows no directory for this
/// platform, whose error [`Fmu::instantiate`] reports). FMI 2.0 section 2.3 and 3.0 section
/// 2.5 require nothing else to be available to the FMU: the documentation, the sources and
/// the other platforms' binaries (most of an FMU built for several platforms) stay in the
/// archive, uninflated. `modelDescription.xml`, already read, is written from `xml`.
/// Returns the platform directories the archive has under `binaries/`.
///
/// Why by hand and not `fmi::import::from_path`: that extracts the whole archive
/// (`ZipArchive::extract`), and neither it nor the zip crate takes a filter; the `fmi`
/// crate's importers take an unpacked directory ([`FmiImport::new`]), so the selection is
/// made here and the rest (the platform directory, the library loading, the resource
/// location) stays the crate's.
///
/// An entry whose path would leave `root` through `..` ("zip slip", refused by the zip
/// crate's `enclosed_name`) is an error, anywhere in the archive, as with the crate's own
/// `extract` (a leading `/` is the archive's root, as there); so is a symbolic
/// link among the unpacked entries, whose target could lie outside `root`. Unix
/// permissions stored in the archive are kept (as by `extract`).
fn unpack(
    zip: &mut zip::ZipArchive<File>,
    root: &Path,
    xml: &str,
    lib_dir: Option<&Path>,
) -> Result<Vec<String>, String> {
    std::fs::write(root.join(DESCRIPTION), xml).map_err(|e| format!("{DESCRIPTION}: {e}"))?;
    let mut platforms: Vec<String> = Vec::new();
    for i in 0..zip.len() {
        let mut entry = zip.by_index(i).map_err(|e| format!("entry {i}: {e}"))?;
        let name = entry.enclosed_name().ok_or_else(|| {
            format!(
                "entry {:?}: its path leaves the archive's directory",
                entry.name()
            )
        })?;
        let mut parts = name.components();
        if parts.next().is_some_and(|c| c.as_os_str() == "binaries")
            && let Some(p) = parts.next()
            && (entry.is_dir() || parts.next().is_some())
        {
            let p = p.as_os_str().to_string_lossy();
            if !platforms.iter().any(|q| *q == p) {
                platforms.push(p.into_owned());
            }
        }
        let wanted = name.starts_with("resources") || lib_dir.is_some_and(|d| name.starts_with(d));
        if !wanted {
            continue;
        }
        let out = root.join(&name);
        let fail = |e: std::io::Error| format!("{}: {e}", name.display());
        if entry.is_symlink() {
            return Err(format!("{}: a symbolic link", name.display()));
        }
        if entry.is_dir() {
            std::fs::create_dir_all(&out).map_err(fail)?;
            continue;
        }
        if let Some(parent) = out.parent() {
            std::fs::create_dir_all(parent).map_err(fail)?;
        }
        let mut file = File::create(&out).map_err(fail)?;
        std::io::copy(&mut entry, &mut file).map_err(fail)?;
        #[cfg(unix)]
        if let Some(mode) = entry.unix_mode() {
            use std::os::unix::fs::PermissionsExt;
            file.set_permissions(std::fs::Permissions::from_mode(mode & 0o777))
                .map_err(fail)?;
        }
    }
    Ok(platforms)
}

/// Names of the functions of `list` that the library does not export.
/// `[(name, exported), ...]` of the bindings' functions `f, ...`, for [`missing`]: each name
/// written once.
macro_rules! exported {
    ($binding:ident; $($f:ident),+ $(,)?) => {
        [$((stringify!($f), $binding.$f.is_ok())),+]
    };
}

fn missing(list: &[(&'static str, bool)]) -> Result<(), String> {
    let m: Vec<&str> = list
        .iter()
        .filter_map(|&(f, ok)| (!ok).then_some(f))
        .collect();
    if m.is_empty() {
        Ok(())
    } else {
        Err(format!("the library does not export {}", m.join(", ")))
    }
}

impl Fmu {
    /// Read the description of the FMU at `path`, as FMI 2.0 or 3.0 (whichever it is), and
    /// unpack what an importer needs ([`unpack`]) into a temporary directory, removed when
    /// the last user (this or a [`Slave`] of it) is dropped. The archive is opened and
    /// `modelDescription.xml` inflated once.
    pub fn open(path: impl AsRef<Path>) -> Result<Fmu, Error> {
        let path = path.as_ref();
        let ctx = |m: String| Error::new(path.display().to_string(), "open", m);
        let (mut zip, xml) = read_description(path, &ctx)?;
        let version = version_of(&xml).map_err(ctx)?;
        let dir = tempfile::Builder::new()
            .prefix("fmi-rs")
            .tempdir()
            .map_err(|e| ctx(format!("cannot create a temporary directory: {e}")))?;
        let cannot = |e: fmi::Error| ctx(format!("cannot import: {e}"));
        let (info, import) = match version {
            FmiVersion::V2 => {
                let import = Fmi2Import::new(dir, &xml).map_err(cannot)?;
                let info = ModelInfo::new(import.model_description(), &xml).map_err(ctx)?;
                (info, Import::V2(import))
            }
            FmiVersion::V3 => {
                let import = fmi3::Archive::new(dir, &xml).map_err(cannot)?;
                let info = import.model_description().0.clone();
                (info, Import::V3(import))
            }
        };
        let (root, lib) = match &import {
            Import::V2(i) => (i.archive_path(), i.shared_lib_path(&info.model_identifier)),
            Import::V3(a) => (a.archive_path(), a.shared_lib_path(&info.model_identifier)),
        };
        let lib_dir = lib.ok().and_then(|l| l.parent().map(Path::to_path_buf));
        let platforms = unpack(&mut zip, root, &xml, lib_dir.as_deref()).map_err(ctx)?;
        Ok(Fmu {
            info: Arc::new(info),
            import: Arc::new(import),
            platforms,
        })
    }

    /// The FMI version of this FMU.
    pub fn version(&self) -> FmiVersion {
        self.info.fmi_version
    }

    /// Instantiate a Co-Simulation slave named `name` (`fmi2Instantiate` /
    /// `fmi3InstantiateCoSimulation`). With `logging_on` the FMU logs all categories.
    /// FMI 2.0 FMUs log warnings and errors in any case (the master filters); an FMI 3.0
    /// FMU sends nothing at all with `loggingOn = false` (section 2.3.1), errors included,
    /// so 3.0 slaves are always instantiated with logging on: their messages are captured
    /// (the last [`logger::MAX_LINES`]) for the error reports and echoed only when verbose.
    pub fn instantiate(&self, name: &str, logging_on: bool) -> Result<Slave, Error> {
        let api = match &*self.import {
            Import::V2(i) => self.instantiate2(i, name, logging_on)?,
            Import::V3(a) => self.instantiate3(a, name)?,
        };
        let (api, instance, log) = api;
        let v3 = self.info.fmi_version == FmiVersion::V3;
        Ok(Slave {
            name: name.to_owned(),
            instance,
            api,
            states: Vec::new(),
            log,
            mixed_int: v3
                && self.info.variables.iter().any(|v| {
                    matches!(v.kind, Kind::Integer | Kind::Enumeration) && v.ty != Type::Int32
                }),
            mixed_real: v3 && self.info.variables.iter().any(|v| v.ty == Type::Float32),
            run_plans: Default::default(),
            info: self.info.clone(),
            _import: self.import.clone(),
        })
    }

    /// This platform's library of the FMU, loaded; without one in the archive, an error
    /// naming the file looked for and the platforms the archive has.
    fn load<I: FmiImport>(
        &self,
        import: &I,
        fail: &dyn Fn(String) -> Error,
    ) -> Result<I::Binding, Error> {
        let id = &self.info.model_identifier;
        let cannot = |e: fmi::Error| fail(format!("cannot load the library of {id}: {e}"));
        let lib = import.shared_lib_path(id).map_err(cannot)?;
        if !import.archive_path().join(&lib).is_file() {
            let own = lib.parent().and_then(Path::file_name);
            let has = if self.platforms.is_empty() {
                "it has no binaries".to_owned()
            } else if let Some(o) = own.filter(|o| self.platforms.iter().any(|p| **p == **o)) {
                format!("its binaries/{} holds no library named {id}", o.display())
            } else {
                format!("it has binaries for {}", self.platforms.join(", "))
            };
            return Err(fail(format!(
                "no binary for this platform: the FMU has no {} ({has})",
                lib.display()
            )));
        }
        import.binding(id).map_err(cannot)
    }

    /// The instance name (unique among live instances, for the log) as a C string, and
    /// its log; unregistered again on failure by [`Registered::fail`].
    fn register(&self, name: &str, fail: &dyn Fn(String) -> Error) -> Result<Registered, Error> {
        let (instance, log) = logger::register(name);
        match CString::new(instance.as_str()) {
            Ok(c_name) => Ok(Registered {
                instance,
                log,
                c_name,
            }),
            Err(_) => {
                logger::unregister(&instance, &log);
                Err(fail("instance name contains NUL".into()))
            }
        }
    }

    fn instantiate2(
        &self,
        import: &Fmi2Import,
        name: &str,
        logging_on: bool,
    ) -> Result<(Api, String, LogBuffer), Error> {
        let fail = |m: String| Error::new(name, "fmi2Instantiate", m);
        let binding = self.load(import, &fail)?;
        missing(&exported!(binding;
            fmi2GetTypesPlatform, fmi2GetVersion, fmi2Instantiate, fmi2FreeInstance,
            fmi2SetupExperiment, fmi2EnterInitializationMode, fmi2ExitInitializationMode,
            fmi2Terminate, fmi2GetReal, fmi2GetInteger, fmi2GetBoolean, fmi2SetReal,
            fmi2SetInteger, fmi2SetBoolean, fmi2DoStep,
        ))
        .map_err(fail)?;
        // SAFETY: both functions exist (checked above) and return static C strings.
        let (platform, version) = unsafe {
            (
                std::ffi::CStr::from_ptr(binding.fmi2GetTypesPlatform())
                    .to_string_lossy()
                    .into_owned(),
                std::ffi::CStr::from_ptr(binding.fmi2GetVersion())
                    .to_string_lossy()
                    .into_owned(),
            )
        };
        if platform != "default" || version != "2.0" {
            return Err(fail(format!(
                "types platform {platform:?}, version {version:?}: expected \"default\", \"2.0\""
            )));
        }
        let guid =
            CString::new(self.info.guid.as_str()).map_err(|_| fail("GUID contains NUL".into()))?;
        let resources = CString::new(import.canonical_resource_path_string())
            .map_err(|_| fail("resource path contains NUL".into()))?;
        let r = self.register(name, &fail)?;
        // The logger is `fmi`'s C-variadic `callback_logger_handler` (see [`crate::logger`]).
        let callbacks = Box::<CallbackFunctions>::default();
        // SAFETY: all pointers are valid C strings / a live callback struct that outlives the
        // component (it is stored in the Slave, which frees the component first).
        let component = unsafe {
            binding.fmi2Instantiate(
                r.c_name.as_ptr(),
                b2::fmi2Type_fmi2CoSimulation,
                guid.as_ptr(),
                resources.as_ptr(),
                &*callbacks as *const CallbackFunctions as *const b2::fmi2CallbackFunctions,
                0,
                logging_on as b2::fmi2Boolean,
            )
        };
        if component.is_null() {
            return Err(r.fail(fail("the FMU returned NULL".into())));
        }
        let hot = Hot2::of(&binding).expect("required functions checked above");
        Ok((
            Api::V2 {
                binding,
                c: component,
                hot,
                _callbacks: callbacks,
            },
            r.instance,
            r.log,
        ))
    }

    fn instantiate3(
        &self,
        import: &fmi3::Archive,
        name: &str,
    ) -> Result<(Api, String, LogBuffer), Error> {
        let fail = |m: String| Error::new(name, "fmi3InstantiateCoSimulation", m);
        let binding = self.load(import, &fail)?;
        missing(&exported!(binding;
            fmi3GetVersion, fmi3InstantiateCoSimulation, fmi3FreeInstance,
            fmi3EnterInitializationMode, fmi3ExitInitializationMode, fmi3Terminate,
            fmi3GetFloat64, fmi3GetInt32, fmi3GetInt64, fmi3GetBoolean, fmi3SetFloat64,
            fmi3SetInt32, fmi3SetInt64, fmi3SetBoolean, fmi3DoStep,
        ))
        .map_err(fail)?;
        // SAFETY: the function exists (checked above) and returns a static C string.
        let version = unsafe { std::ffi::CStr::from_ptr(binding.fmi3GetVersion()) }
            .to_string_lossy()
            .into_owned();
        if !version.starts_with("3.") {
            return Err(fail(format!("version {version:?}: expected \"3.x\"")));
        }
        let token = CString::new(self.info.guid.as_str())
            .map_err(|_| fail("instantiationToken contains NUL".into()))?;
        let resources = CString::new(import.canonical_resource_path_string())
            .map_err(|_| fail("resource path contains NUL".into()))?;
        let r = self.register(name, &fail)?;
        let env = Box::new(logger::Environment {
            instance: r.instance.clone(),
            buffer: r.log.clone(),
        });
        // SAFETY: all pointers are valid C strings; `env` is boxed and stored in the Slave,
        // which frees the instance before it (the FMU may log until fmi3FreeInstance).
        let instance = unsafe {
            binding.fmi3InstantiateCoSimulation(
                r.c_name.as_ptr(),
                token.as_ptr(),
                resources.as_ptr(),
                false,
                true,
                false,
                false,
                std::ptr::null(),
                0,
                &*env as *const logger::Environment as *mut c_void,
                Some(logger::fmi3_log),
                None,
            )
        };
        if instance.is_null() {
            return Err(r.fail(fail("the FMU returned NULL".into())));
        }
        let hot = Hot3::of(&binding).expect("required functions checked above");
        Ok((
            Api::V3 {
                binding,
                c: instance,
                hot,
                _env: env,
                experiment: (None, 0.0, None),
            },
            r.instance,
            r.log,
        ))
    }
}

/// An instance name registered with the logger, not yet owned by a [`Slave`].
struct Registered {
    instance: String,
    log: LogBuffer,
    c_name: CString,
}

impl Registered {
    /// `e` with the log captured so far; the name is unregistered.
    fn fail(self, mut e: Error) -> Error {
        e.log = self.log.lock().map(|l| l.clone()).unwrap_or_default();
        logger::unregister(&self.instance, &self.log);
        e
    }
}

#[cfg(test)]
mod tests {
    use std::io::Write;
    use std::path::PathBuf;

    use super::*;
    use crate::system::workspace_fmu;

    /// TireRoad of version `v` repacked: its files, less those `keep` refuses, plus `extra`
    /// (name, bytes), in an archive in `dir`.
    fn repack(
        v: FmiVersion,
        dir: &Path,
        keep: impl Fn(&str) -> bool,
        extra: &[(&str, Vec<u8>)],
    ) -> PathBuf {
        let mut src = zip::ZipArchive::new(File::open(workspace_fmu(v, "TireRoad")).unwrap())
            .expect("the workspace's TireRoad.fmu (cargo xtask fmus)");
        let out = dir.join("TireRoad.fmu");
        let mut z = zip::ZipWriter::new(File::create(&out).unwrap());
        // Stored: deflating the FMU again would only slow the test.
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        for i in 0..src.len() {
            let mut e = src.by_index(i).unwrap();
            if e.is_dir() || !keep(e.name()) {
                continue;
            }
            let mut bytes = Vec::new();
            e.read_to_end(&mut bytes).unwrap();
            z.start_file(e.name(), opts).unwrap();
            z.write_all(&bytes).unwrap();
        }
        for (name, bytes) in extra {
            z.start_file(*name, opts).unwrap();
            z.write_all(bytes).unwrap();
        }
        z.finish().unwrap();
        out
    }

    /// This platform's library of TireRoad (`binaries/<platform>/TireRoad.so`).
    fn library(v: FmiVersion) -> String {
        match v {
            FmiVersion::V2 => "binaries/linux64/TireRoad.so",
            FmiVersion::V3 => "binaries/x86_64-linux/TireRoad.so",
        }
        .to_owned()
    }

    /// The bytes of entry `name` of the workspace's TireRoad of version `v`.
    fn entry(v: FmiVersion, name: &str) -> Vec<u8> {
        let mut z =
            zip::ZipArchive::new(File::open(workspace_fmu(v, "TireRoad")).unwrap()).unwrap();
        let mut bytes = Vec::new();
        z.by_name(name).unwrap().read_to_end(&mut bytes).unwrap();
        bytes
    }

    /// Every file under `root`, relative, sorted.
    fn files(root: &Path) -> Vec<String> {
        fn walk(root: &Path, d: &Path, out: &mut Vec<String>) {
            for e in std::fs::read_dir(d).unwrap() {
                let p = e.unwrap().path();
                if p.is_dir() {
                    walk(root, &p, out);
                } else {
                    let rel = p.strip_prefix(root).unwrap();
                    out.push(rel.to_string_lossy().into_owned());
                }
            }
        }
        let mut out = Vec::new();
        walk(root, root, &mut out);
        out.sort();
        out
    }

    fn root(fmu: &Fmu) -> PathBuf {
        match &*fmu.import {
            Import::V2(i) => i.archive_path().to_path_buf(),
            Import::V3(a) => a.archive_path().to_path_buf(),
        }
    }

    /// The resource directory the FMU is given (2.0 `fmuResourceLocation`, a `file://` URL;
    /// 3.0 `resourcePath`, a path ending in a separator), as a path.
    fn resource_dir(fmu: &Fmu) -> PathBuf {
        match &*fmu.import {
            Import::V2(i) => {
                let url = i.canonical_resource_path_string();
                PathBuf::from(url.strip_prefix("file://").expect("a file:// URL"))
            }
            Import::V3(a) => {
                let p = a.canonical_resource_path_string();
                assert!(p.ends_with('/'), "{p}: resourcePath ends in a separator");
                PathBuf::from(p)
            }
        }
    }

    #[test]
    fn only_the_description_resources_and_this_platforms_binaries_are_unpacked() {
        for v in [FmiVersion::V2, FmiVersion::V3] {
            let tmp = tempfile::tempdir().unwrap();
            let lib = entry(v, &library(v));
            // Only this platform's library of the workspace's FMU (built for every platform
            // when the cross tools are installed), then the other platforms added.
            let own = library(v);
            let path = repack(
                v,
                tmp.path(),
                |n| !n.starts_with("binaries/") || n == own,
                &[
                    ("resources/road.csv", b"x,z\n0,0\n1,0.1\n".to_vec()),
                    ("resources/tables/k.txt", b"160000".to_vec()),
                    ("binaries/win64/TireRoad.dll", lib.clone()),
                    ("binaries/aarch64-darwin/TireRoad.dylib", lib.clone()),
                    ("sources/tire_road.c", b"/* not unpacked */".to_vec()),
                ],
            );
            let fmu = Fmu::open(&path).unwrap();
            let root = root(&fmu);
            assert_eq!(
                files(&root),
                [
                    library(v).as_str(),
                    "modelDescription.xml",
                    "resources/road.csv",
                    "resources/tables/k.txt"
                ],
                "{v:?}: the documentation, the sources and the other platforms stay packed"
            );
            let (own, _) = library(v)
                .strip_prefix("binaries/")
                .unwrap()
                .split_once('/')
                .map(|(p, f)| (p.to_owned(), f.to_owned()))
                .unwrap();
            let mut platforms = fmu.platforms.clone();
            platforms.sort();
            let mut expected = vec![own, "aarch64-darwin".into(), "win64".into()];
            expected.sort();
            assert_eq!(platforms, expected, "{v:?}");
            assert_eq!(
                std::fs::read(root.join(library(v))).unwrap(),
                lib,
                "{v:?}: the library unpacked whole"
            );
            // The location the FMU is instantiated with holds the resources.
            let res = resource_dir(&fmu);
            assert_eq!(
                std::fs::read_to_string(res.join("tables/k.txt")).unwrap(),
                "160000",
                "{v:?}"
            );
            assert_eq!(
                std::fs::read_to_string(root.join(DESCRIPTION)).unwrap(),
                read_description(&path, &|m| Error::new("", "", m))
                    .unwrap()
                    .1
            );
            fmu.instantiate("tire", false).unwrap();
        }
    }

    #[test]
    fn a_missing_binary_of_this_platform_is_named_with_the_platforms_the_fmu_has() {
        for v in [FmiVersion::V2, FmiVersion::V3] {
            let tmp = tempfile::tempdir().unwrap();
            let lib = library(v);
            let path = repack(
                v,
                tmp.path(),
                |n| !n.starts_with("binaries/"),
                &[("binaries/win64/TireRoad.dll", b"MZ".to_vec())],
            );
            // Opening needs no library (`cosim info` reads the description alone) ...
            let fmu = Fmu::open(&path).unwrap();
            assert_eq!(fmu.info.model_identifier, "TireRoad");
            // ... instantiating does.
            let e = fmu
                .instantiate("tire", false)
                .err()
                .expect("no library")
                .to_string();
            assert!(
                e.contains(&format!(
                    "no binary for this platform: the FMU has no {lib}"
                )) && e.contains("it has binaries for win64")
                    && e.contains("component \"tire\""),
                "{v:?}: {e}"
            );
            let bare = repack(v, tmp.path(), |n| !n.starts_with("binaries/"), &[]);
            let e = Fmu::open(&bare)
                .unwrap()
                .instantiate("tire", false)
                .err()
                .unwrap();
            assert!(e.to_string().contains("(it has no binaries)"), "{v:?}: {e}");
            let (dir, _) = lib.rsplit_once('/').unwrap();
            let other = format!("{dir}/Tire.so");
            let renamed = repack(
                v,
                tmp.path(),
                |n| !n.starts_with("binaries/"),
                &[(other.as_str(), b"ELF".to_vec())],
            );
            let e = Fmu::open(&renamed)
                .unwrap()
                .instantiate("tire", false)
                .err()
                .unwrap();
            let expected = format!("(its {dir} holds no library named TireRoad)");
            assert!(e.to_string().contains(&expected), "{v:?}: {e}");
        }
    }

    #[test]
    fn an_entry_leaving_the_directory_is_refused() {
        let tmp = tempfile::tempdir().unwrap();
        for name in ["../escaped.txt", "resources/../../escaped.txt"] {
            let path = repack(
                FmiVersion::V2,
                tmp.path(),
                |_| true,
                &[(name, b"out".to_vec())],
            );
            let e = Fmu::open(&path).err().expect("zip slip").to_string();
            assert!(
                e.contains("leaves the archive's directory") && e.contains(name),
                "{e}"
            );
            assert!(!tmp.path().join("escaped.txt").exists());
            assert!(!std::env::temp_dir().join("escaped.txt").exists());
        }
        // A leading separator is the archive's root, as for the zip crate.
        let name = "/resources/absolute.txt";
        let path = repack(
            FmiVersion::V2,
            tmp.path(),
            |_| true,
            &[(name, b"in".to_vec())],
        );
        let fmu = Fmu::open(&path).unwrap();
        assert!(root(&fmu).join("resources/absolute.txt").is_file());
    }

    #[test]
    fn the_directory_is_removed_when_the_last_user_drops() {
        for v in [FmiVersion::V2, FmiVersion::V3] {
            let fmu = Fmu::open(workspace_fmu(v, "TireRoad")).unwrap();
            let root = root(&fmu);
            let a = fmu.instantiate("a", false).unwrap();
            let b = fmu.instantiate("b", false).unwrap();
            drop(fmu);
            assert!(root.join(library(v)).is_file(), "{v:?}: slaves alive");
            drop(a);
            assert!(root.join(library(v)).is_file(), "{v:?}: one slave alive");
            drop(b);
            assert!(!root.exists(), "{v:?}: {} left behind", root.display());
        }
    }

    #[test]
    fn the_version_is_the_root_elements_fmi_version() {
        let v = |xml: &str| version_of(xml);
        let md =
            |a: &str| format!("<?xml version=\"1.0\"?>\n<!-- c -->\n<fmiModelDescription {a}/>");
        assert_eq!(v(&md("fmiVersion=\"2.0\"")), Ok(FmiVersion::V2));
        assert_eq!(
            v(&md("modelName=\"m\" fmiVersion=\"3.0\"")),
            Ok(FmiVersion::V3)
        );
        assert_eq!(v(&md("fmiVersion=\"3.0-beta.2\"")), Ok(FmiVersion::V3));
        assert!(
            v(&md("fmiVersion=\"1.0\""))
                .unwrap_err()
                .contains("imports FMI 2.0 and 3.0")
        );
        assert!(
            v(&md("modelName=\"m\""))
                .unwrap_err()
                .contains("no fmiVersion")
        );
        assert!(
            v("<other fmiVersion=\"2.0\"/>")
                .unwrap_err()
                .contains("<other>")
        );
        assert!(v("").unwrap_err().contains("no root element"));
    }
}
