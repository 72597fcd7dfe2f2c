//! SSP 1.0 archives: every example system exported and run again from the archive gives
//! the same CSV byte for byte; an archive written by hand the way other tools write them
//! (external `.ssv`, `ssc:LinearTransformation`, only OMSimulator's annotation) runs as the
//! JSON system it describes; bad archives and unexportable systems are refused with the
//! place named and nothing written outside the output path.
//! Needs the FMUs of `cargo xtask fmus`.

use std::io::Write;
use std::path::{Path, PathBuf};

use cosim::{RunOptions, System, SystemFile};

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("..")
}

fn csv(sys: &System, opts: &RunOptions) -> Vec<u8> {
    let (rec, res) = sys.run(opts);
    res.unwrap_or_else(|e| panic!("{e}"));
    let mut out = Vec::new();
    rec.unwrap().write_csv(&mut out).unwrap();
    out
}

/// The first `steps` communication steps of `sys` (the examples run for seconds; the
/// identity of the two runs shows in any prefix).
fn short(sys: &System, steps: f64) -> RunOptions {
    let e = &sys.file.experiment;
    RunOptions {
        stop: Some(e.start + steps * e.step),
        ..RunOptions::default()
    }
}

#[test]
fn every_example_round_trips_through_an_archive_to_the_same_csv() {
    let dir = tempfile::tempdir().unwrap();
    let mut names: Vec<PathBuf> = std::fs::read_dir(root().join("examples"))
        .unwrap()
        .map(|e| e.unwrap().path())
        .filter(|p| p.extension().is_some_and(|e| e == "json"))
        .collect();
    names.sort();
    assert!(names.len() >= 7, "{names:?}");
    for json in names {
        let sys = System::load(&json).unwrap();
        let ssp = dir
            .path()
            .join(json.file_stem().unwrap())
            .with_extension("ssp");
        cosim::ssp::export(&sys, &json, &ssp).unwrap();
        // The same system gives the same bytes (fixed timestamps, sorted parameters).
        let again = dir.path().join("again.ssp");
        cosim::ssp::export(&sys, &json, &again).unwrap();
        assert_eq!(std::fs::read(&ssp).unwrap(), std::fs::read(&again).unwrap());
        let back = System::load(&ssp).unwrap_or_else(|e| panic!("{}: {e}", ssp.display()));
        let opts = short(&sys, 300.0);
        let (a, b) = (csv(&sys, &opts), csv(&back, &opts));
        assert!(a.len() > 1000, "{}", json.display());
        assert!(a == b, "{}: the CSV of the archive differs", json.display());
    }
}

/// An archive with `entries` (name, bytes).
fn write_zip(path: &Path, entries: &[(&str, Vec<u8>)]) {
    let mut z = zip::ZipWriter::new(std::fs::File::create(path).unwrap());
    for (name, bytes) in entries {
        // Stored: deflating the FMUs again would only slow the test.
        let opts = zip::write::SimpleFileOptions::default()
            .compression_method(zip::CompressionMethod::Stored);
        z.start_file(*name, opts).unwrap();
        z.write_all(bytes).unwrap();
    }
    z.finish().unwrap();
}

fn fmu(id: &str) -> Vec<u8> {
    std::fs::read(cosim::system::workspace_fmu_dir().join(format!("{id}.fmu"))).unwrap()
}

/// The base-excited SDOF of `examples/sdof_base_excited.json` as another tool would
/// write it: the road's parameters in an external `.ssv` (with a prefix), the body's
/// inline, the road displacement doubled by a linear transformation, only OMSimulator's
/// annotation (no `cosim` one: Jacobi, inputs held), connectors without units.
fn foreign_ssd(connector_x1: &str, road_source: &str) -> String {
    format!(
        r#"<?xml version="1.0" encoding="UTF-8"?>
<ssd:SystemStructureDescription xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" xmlns:oms="https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd" name="base" version="1.0">
  <ssd:System name="root">
    <ssd:Elements>
      <ssd:Component name="road" type="application/x-fmu-sharedlibrary" source="{road_source}">
        <ssd:Connectors>
          <ssd:Connector name="x_r" kind="output"><ssc:Real/><ssd:ConnectorGeometry x="1" y="0.5"/></ssd:Connector>
          <ssd:Connector name="xdot_r" kind="output"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="contact" kind="output"><ssc:Boolean/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding source="resources/road.ssv" prefix="road."/>
        </ssd:ParameterBindings>
      </ssd:Component>
      <ssd:Component name="body" type="application/x-fmu-sharedlibrary" source="resources/0002_SdofBody.fmu">
        <ssd:Connectors>
          <ssd:Connector name="x_1" kind="input">{connector_x1}</ssd:Connector>
          <ssd:Connector name="xdot_1" kind="input"><ssc:Real/></ssd:Connector>
          <ssd:Connector name="x" kind="output"><ssc:Real/></ssd:Connector>
        </ssd:Connectors>
        <ssd:ParameterBindings>
          <ssd:ParameterBinding>
            <ssd:ParameterValues>
              <ssv:ParameterSet version="1.0" name="p">
                <ssv:Parameters>
                  <ssv:Parameter name="m"><ssv:Real value="65"/></ssv:Parameter>
                  <ssv:Parameter name="k"><ssv:Real value="4000"/></ssv:Parameter>
                  <ssv:Parameter name="c"><ssv:Real value="200"/></ssv:Parameter>
                  <ssv:Parameter name="not_a_variable"><ssv:Real value="1"/></ssv:Parameter>
                </ssv:Parameters>
              </ssv:ParameterSet>
            </ssd:ParameterValues>
          </ssd:ParameterBinding>
        </ssd:ParameterBindings>
      </ssd:Component>
    </ssd:Elements>
    <ssd:Connections>
      <ssd:Connection startElement="road" startConnector="x_r" endElement="body" endConnector="x_1">
        <ssc:LinearTransformation factor="2" offset="0.001"/>
      </ssd:Connection>
      <ssd:Connection startElement="road" startConnector="xdot_r" endElement="body" endConnector="xdot_1" suppressUnitConversion="true"/>
    </ssd:Connections>
    <ssd:Annotations>
      <ssc:Annotation type="org.openmodelica">
        <oms:Annotations><oms:SimulationInformation><oms:FixedStepMaster description="oms-ma" stepSize="0.001" relativeTolerance="1e-6"/></oms:SimulationInformation></oms:Annotations>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:System>
  <ssd:DefaultExperiment startTime="0" stopTime="0.5">
    <ssd:Annotations>
      <ssc:Annotation type="org.openmodelica">
        <oms:Annotations><oms:SimulationInformation resultFile="base_res.mat"/></oms:Annotations>
      </ssc:Annotation>
    </ssd:Annotations>
  </ssd:DefaultExperiment>
</ssd:SystemStructureDescription>
"#
    )
}

const ROAD_SSV: &str = r#"<?xml version="1.0" encoding="UTF-8"?>
<ssv:ParameterSet xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" version="1.0" name="road">
  <ssv:Parameters>
    <ssv:Parameter name="road.road"><ssv:Integer value="2"/></ssv:Parameter>
    <ssv:Parameter name="road.X_1"><ssv:Real value="0.01"/></ssv:Parameter>
    <ssv:Parameter name="road.f_exc"><ssv:Real value="2.0"/></ssv:Parameter>
  </ssv:Parameters>
</ssv:ParameterSet>
"#;

fn foreign(path: &Path, ssd: &str) {
    write_zip(
        path,
        &[
            ("SystemStructure.ssd", ssd.as_bytes().to_vec()),
            ("resources/road.ssv", ROAD_SSV.as_bytes().to_vec()),
            ("resources/0001_TireRoad.fmu", fmu("TireRoad")),
            ("resources/0002_SdofBody.fmu", fmu("SdofBody")),
        ],
    );
}

const REAL: &str = "<ssc:Real/>";
const ROAD: &str = "resources/0001_TireRoad.fmu";

#[test]
fn a_foreign_archive_runs_as_the_json_system_it_describes() {
    let dir = tempfile::tempdir().unwrap();
    let ssp = dir.path().join("base.ssp");
    foreign(&ssp, &foreign_ssd(REAL, ROAD));
    let sys = System::load(&ssp).unwrap_or_else(|e| panic!("{e}"));
    let warnings = &sys.archive.as_ref().unwrap().warnings;
    assert!(
        warnings.len() == 1 && warnings[0].contains("not_a_variable"),
        "{warnings:?}"
    );
    let json = r#"{
      "components": [
        { "name": "road", "fmu": "TireRoad", "parameters": { "road": 2, "X_1": 0.01, "f_exc": 2.0 } },
        { "name": "body", "fmu": "SdofBody", "parameters": { "m": 65, "k": 4000, "c": 200 } } ],
      "connections": [
        { "from": "road.x_r", "to": "body.x_1", "factor": 2, "offset": 0.001 },
        { "from": "road.xdot_r", "to": "body.xdot_1" } ],
      "experiment": { "stop": 0.5, "step": 0.001, "tolerance": 1e-6 } }"#;
    let reference = System::new(SystemFile::parse(json).unwrap(), root()).unwrap();
    let opts = RunOptions::default();
    let (a, b) = (csv(&reference, &opts), csv(&sys, &opts));
    assert_eq!(a.iter().filter(|&&c| c == b'\n').count(), 502);
    assert!(a == b, "the foreign archive runs differently from its JSON");
}

fn import_error(ssd: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let ssp = dir.path().join("bad.ssp");
    foreign(&ssp, ssd);
    match System::load(&ssp) {
        Ok(_) => panic!("accepted"),
        Err(e) => e.to_string(),
    }
}

#[test]
fn bad_archives_are_refused_with_the_place_named() {
    let good = foreign_ssd(REAL, ROAD);
    // Malformed XML: the line of the unclosed element.
    let cut = &good[..good.find("<ssd:Connections>").unwrap()];
    let e = import_error(cut);
    assert!(
        e.contains("SystemStructure.ssd") && e.contains("line"),
        "{e}"
    );
    // A connector naming a variable the FMU lacks.
    let e = import_error(&good.replace(
        r#"name="xdot_r" kind="output""#,
        r#"name="xdot_q" kind="output""#,
    ));
    assert!(
        e.contains("xdot_q") && e.contains("TireRoad has no variable"),
        "{e}"
    );
    // A missing FMU.
    let e = import_error(&foreign_ssd(REAL, "resources/Missing.fmu"));
    assert!(
        e.contains("resources/Missing.fmu: no such file in the archive"),
        "{e}"
    );
    // A connector type that is not the variable's.
    let e = import_error(&foreign_ssd("<ssc:Boolean/>", ROAD));
    assert!(
        e.contains("x_1") && e.contains("ssc:Boolean") && e.contains("Real"),
        "{e}"
    );
    // A Boolean output into a Real input.
    let e = import_error(&good.replace(r#"startConnector="x_r""#, r#"startConnector="contact""#));
    assert!(
        e.contains("type mismatch: road.contact is Boolean, body.x_1 is Real"),
        "{e}"
    );
    // Different units without suppressUnitConversion: cosim converts none.
    let e = import_error(&good.replace(
        r#"startConnector="x_r" endElement="body" endConnector="x_1""#,
        r#"startConnector="xdot_r" endElement="body" endConnector="x_1""#,
    ));
    assert!(
        e.contains("from unit m/s to unit m") && e.contains("suppressUnitConversion"),
        "{e}"
    );
    // An output connected to an output: the JSON check, located in the archive.
    let e = import_error(&good.replace(r#"endConnector="x_1""#, r#"endConnector="x""#));
    assert!(
        e.contains("SystemStructure.ssd line") && e.contains("body.x is not an input"),
        "{e}"
    );
    // A component name the system format does not allow.
    let e = import_error(
        &good
            .replace(r#"name="road""#, r#"name="road-1""#)
            .replace(r#"startElement="road""#, r#"startElement="road-1""#),
    );
    assert!(
        e.contains("road-1") && e.contains("component road-1"),
        "{e}"
    );
    // A source outside the archive.
    let e = import_error(&foreign_ssd(REAL, "../TireRoad.fmu"));
    assert!(e.contains("leaves the archive"), "{e}");
}

#[test]
fn an_entry_escaping_the_archive_is_refused_and_nothing_is_written() {
    let dir = tempfile::tempdir().unwrap();
    let inner = dir.path().join("a/b");
    std::fs::create_dir_all(&inner).unwrap();
    let ssp = inner.join("evil.ssp");
    write_zip(
        &ssp,
        &[
            ("SystemStructure.ssd", foreign_ssd(REAL, ROAD).into_bytes()),
            ("../../escaped.fmu", fmu("TireRoad")),
        ],
    );
    let e = System::load(&ssp)
        .map(|_| ())
        .expect_err("accepted")
        .to_string();
    assert!(
        e.contains("\"../../escaped.fmu\" leaves the archive"),
        "{e}"
    );
    assert!(!dir.path().join("escaped.fmu").exists());
    assert_eq!(std::fs::read_dir(&inner).unwrap().count(), 1);
}

fn export_error(json: &str) -> String {
    let dir = tempfile::tempdir().unwrap();
    let sys = System::new(SystemFile::parse(json).unwrap(), root()).unwrap();
    let out = dir.path().join("x.ssp");
    let e = cosim::ssp::export(&sys, &dir.path().join("x.json"), &out)
        .expect_err("exported")
        .to_string();
    // Nothing written: no archive, no temporary file.
    assert_eq!(std::fs::read_dir(dir.path()).unwrap().count(), 0, "{e}");
    e
}

#[test]
fn what_ssp_cannot_carry_is_refused_with_its_json_path() {
    let sys = |name: &str, conn: &str| {
        format!(
            r#"{{ "components": [ {{ "name": "{name}", "fmu": "TireRoad" }},
                {{ "name": "body", "fmu": "SdofBody" }}, {{ "name": "b2", "fmu": "SdofBody" }} ],
              "connections": [ {conn} ], "experiment": {{ "stop": 1, "step": 0.001 }} }}"#
        )
    };
    let e = export_error(&sys(
        "road",
        r#"{ "from": ["body.x", "b2.x"], "to": "road.x_u" }"#,
    ));
    assert!(
        e.contains("$.connections[0].from") && e.contains("a sum of 2 outputs"),
        "{e}"
    );
    let e = export_error(&sys(
        "road",
        r#"{ "from": "road.x_r", "to": "body.x_1", "factor": 2 }"#,
    ));
    assert!(
        e.contains("$.connections[0].factor") && e.contains("LinearTransformation"),
        "{e}"
    );
    let e = export_error(&sys(
        "road",
        r#"{ "from": "road.x_r", "to": "body.x_1", "offset": 1 }"#,
    ));
    assert!(e.contains("$.connections[0].offset"), "{e}");
    let e = export_error(&sys(
        "_road",
        r#"{ "from": "_road.x_r", "to": "body.x_1" }"#,
    ));
    assert!(
        e.contains("$.components[0].name") && e.contains("[A-Za-z][A-Za-z0-9_]*"),
        "{e}"
    );
}

/// A study of an archive is the study of the JSON it was exported from, number for number.
#[test]
fn a_study_runs_on_an_archive_as_on_its_json() {
    let dir = tempfile::tempdir().unwrap();
    let json = root().join("examples/quarter_car_bump.json");
    let sys = System::load(&json).unwrap();
    cosim::ssp::export(&sys, &json, &dir.path().join("qc.ssp")).unwrap();
    let study = |system: &str| {
        let text = format!(
            r#"{{ "system": "{system}", "stop": 0.05, "csv": "out.csv",
                 "grid": [{{ "parameter": "damper.damper_model", "values": [1, 2] }}],
                 "analysis": {{ "type": "transient",
                   "reductions": [{{ "name": "peak_x_s", "of": "body.x_s", "reduce": "peak" }}] }} }}"#
        );
        let p = dir.path().join("study.json");
        std::fs::write(&p, text).unwrap();
        let s = cosim::Study::load(&p).unwrap_or_else(|e| panic!("{e}"));
        let r = s.run(Some(1), true).unwrap();
        r.runs.iter().map(|r| r.numbers.clone()).collect::<Vec<_>>()
    };
    let (a, b) = (study(&json.display().to_string()), study("qc.ssp"));
    assert_eq!(a.len(), 2);
    assert!(a[0][0] > 0.0 && a[0][0] != a[1][0], "{a:?}");
    assert_eq!(a, b);
}
