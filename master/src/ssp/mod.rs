//! SSP 1.0 ("System Structure and Parameterization", Modelica Association): a coupled
//! system as one `.ssp` archive, `SystemStructure.ssd` (components, typed connectors,
//! connections, parameter bindings) with the FMUs under `resources/`, both ways:
//!
//! - [`export`] writes a [`System`](crate::System) read from JSON as an archive that
//!   OMSimulator, libcosim and FMPy run unchanged, with what only `cosim` runs (the
//!   master's algorithm, extrapolation, loops, coupling, multi-rate, recording) in a vendor
//!   annotation that the others skip;
//! - [`import`] reads an archive (ours or another tool's: external `.ssv` parameter files,
//!   `ssc:LinearTransformation` on connections, other vendors' annotations) into a
//!   [`SystemFile`](crate::SystemFile) that runs on the master's own engine.
//!
//! What is written and read, what is refused and why: `docs/ssp.md`.

pub mod export;
pub mod import;
mod xml;

pub use export::export;
pub use import::{Archive, import};

/// The namespaces of SSP 1.0 and their prefixes. OMSimulator and libcosim match the
/// prefixed names literally (`ssd:Component`), so these exact prefixes are written.
pub(crate) const NAMESPACES: [(&str, &str); 3] = [
    (
        "xmlns:ssd",
        "http://ssp-standard.org/SSP1/SystemStructureDescription",
    ),
    (
        "xmlns:ssc",
        "http://ssp-standard.org/SSP1/SystemStructureCommon",
    ),
    (
        "xmlns:ssv",
        "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
    ),
];

/// The vendor annotation `cosim` writes and reads back (`ssc:Annotation type=...`): the
/// master settings that SSP 1.0 has no element for.
pub(crate) const VENDOR_TYPE: &str = "io.github.suspension-fmus.cosim";
pub(crate) const VENDOR_NS: (&str, &str) = (
    "xmlns:cosim",
    "https://github.com/suspension-fmus/cosim/ssp-annotation/1",
);
/// OMSimulator's annotation type and namespace (its `FixedStepMaster`).
pub(crate) const OMS_TYPE: &str = "org.openmodelica";
pub(crate) const OMS_NS: (&str, &str) = (
    "xmlns:oms",
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd",
);
/// libcosim's annotation type and namespace (its `FixedStepAlgorithm`).
pub(crate) const OSP_TYPE: &str = "com.opensimulationplatform";
pub(crate) const OSP_NS: (&str, &str) = (
    "xmlns:osp",
    "http://opensimulationplatform.com/SSP/OSPAnnotations",
);

/// The component type of an FMU in SSP (FMI 2.0 and 3.0 alike).
pub(crate) const FMU_TYPE: &str = "application/x-fmu-sharedlibrary";
/// The system description inside the archive.
pub(crate) const SSD: &str = "SystemStructure.ssd";

/// A name the three masters accept for a system or component: `[A-Za-z][A-Za-z0-9_]*`
/// (OMSimulator takes `.` as its path separator and rejects other characters).
pub fn valid_name(s: &str) -> bool {
    let mut c = s.chars();
    c.next().is_some_and(|f| f.is_ascii_alphabetic())
        && c.all(|ch| ch.is_ascii_alphanumeric() || ch == '_')
}
