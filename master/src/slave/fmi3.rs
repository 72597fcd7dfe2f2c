//! An FMI 3.0 archive, unpacked by [`super::Fmu::open`] (the parts an importer needs) and
//! loaded with the `fmi` crate's [`Fmi3Binding`], its description read by
//! [`ModelInfo::from_fmi3`].
//!
//! Why not `fmi::fmi3::import::Fmi3Import`: it parses the description with `fmi-schema`
//! 0.8, which rejects every `Float64` with a `unit` (see [`crate::model`]), so it cannot open
//! our FMUs; and its `InstanceCS` passes a null `instanceEnvironment` and a logger that
//! drops the instance, so the log of one instance could not be told from another's. This
//! type implements the crate's [`FmiImport`] trait instead, which keeps the platform folder
//! and the library loading in the crate.

use std::path::{Path, PathBuf};

use fmi::fmi3::binding::Fmi3Binding;
use fmi::schema::traits::{DefaultExperiment, FmiModelDescription};
use fmi::schema::{self, MajorVersion};
use fmi::traits::FmiImport;

use crate::model::ModelInfo;

/// The description of an FMI 3.0 FMU, as the [`FmiImport`] trait wants it.
#[derive(Debug)]
pub struct Description(pub ModelInfo);

impl FmiModelDescription for Description {
    fn model_name(&self) -> &str {
        &self.0.model_name
    }

    fn version_string(&self) -> &str {
        "3.0"
    }

    fn deserialize(xml: &str) -> Result<Self, schema::Error> {
        ModelInfo::from_fmi3(xml)
            .map(Description)
            .map_err(schema::Error::Model)
    }

    fn serialize(&self) -> Result<String, schema::Error> {
        Err(schema::Error::Model(
            "cosim reads FMI 3.0 descriptions only".into(),
        ))
    }
}

impl DefaultExperiment for Description {
    fn start_time(&self) -> Option<f64> {
        self.0.default_experiment.0
    }
    fn stop_time(&self) -> Option<f64> {
        self.0.default_experiment.1
    }
    fn tolerance(&self) -> Option<f64> {
        self.0.default_experiment.2
    }
    fn step_size(&self) -> Option<f64> {
        self.0.default_experiment.3
    }
}

/// An unpacked FMI 3.0 FMU (the directory is removed when this is dropped).
pub struct Archive {
    dir: tempfile::TempDir,
    description: Description,
}

impl FmiImport for Archive {
    const MAJOR_VERSION: MajorVersion = MajorVersion::FMI3;
    type ModelDescription = Description;
    type Binding = Fmi3Binding;
    type ValueRef = u32;

    fn new(dir: tempfile::TempDir, schema_xml: &str) -> Result<Self, fmi::Error> {
        Ok(Archive {
            dir,
            description: Description::deserialize(schema_xml)?,
        })
    }

    fn archive_path(&self) -> &Path {
        self.dir.path()
    }

    fn shared_lib_path(&self, model_identifier: &str) -> Result<PathBuf, fmi::Error> {
        use std::env::consts::{ARCH, DLL_SUFFIX, OS};
        Ok(PathBuf::from("binaries")
            .join(fmi::fmi3::platform_folder(OS, ARCH)?)
            .join(format!("{model_identifier}{DLL_SUFFIX}")))
    }

    /// The absolute path of `resources/` with a trailing separator (FMI 3.0 `resourcePath`).
    fn canonical_resource_path_string(&self) -> String {
        let mut p = std::path::absolute(self.resource_path())
            .unwrap_or_else(|_| self.resource_path())
            .display()
            .to_string();
        if !p.ends_with(std::path::MAIN_SEPARATOR) {
            p.push(std::path::MAIN_SEPARATOR);
        }
        p
    }

    fn model_description(&self) -> &Description {
        &self.description
    }

    fn binding(&self, model_identifier: &str) -> Result<Fmi3Binding, fmi::Error> {
        let lib = self
            .archive_path()
            .join(self.shared_lib_path(model_identifier)?);
        // SAFETY: loading a library runs its initializers; an FMU's library is trusted as
        // much as any FMU importer trusts it.
        unsafe { Fmi3Binding::new(lib) }.map_err(fmi::Error::from)
    }
}
