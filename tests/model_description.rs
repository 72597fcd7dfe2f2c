//! The checked-in `modelDescription/<Id>.xml` (FMI 2.0) and `modelDescription/fmi3/<Id>.xml`
//! (FMI 3.0) files are the generated ones: a change to a variable table without
//! `cargo xtask descriptions` fails here, and so does an FMU crate that is not the generated
//! one; and the documentation of each version names its own functions.

use suspension::components::FMUS;
use suspension::description::Fmi;

#[test]
fn checked_in_model_descriptions_are_not_stale() {
    assert!(!FMUS.is_empty());
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    for (fmi, dir, token) in [
        (Fmi::V2, root.clone(), "guid"),
        (Fmi::V3, root.join("fmi3"), "instantiationToken"),
    ] {
        for fmu in FMUS {
            let path = dir.join(format!("{}.xml", fmu.identifier));
            let generated = (fmu.model_description)(fmi).unwrap();
            let checked_in = std::fs::read_to_string(&path).unwrap_or_else(|e| {
                panic!("{}: {e}; run `cargo xtask descriptions`", path.display())
            });
            assert!(
                generated == checked_in,
                "{} is stale: run `cargo xtask descriptions` and commit the result",
                path.display()
            );
            let guid = (fmu.guid)();
            assert!(
                checked_in.contains(&format!("{token}=\"{guid}\"")),
                "{}: {token} {guid} missing",
                path.display()
            );
            let version = format!("fmiVersion=\"{}\"", fmi.version());
            assert!(
                checked_in.contains(&version),
                "{}: no {version}",
                path.display()
            );
        }
    }
}

/// The FMU crates `fmus/<dir>/` and `fmus3/<dir>/` are the ones `FmuEntry::crate_files`
/// generates from the one list (`for_every_fmu!`): a component added to the list without
/// `cargo xtask descriptions`, or a crate edited by hand, fails here. No crate and no checked-in
/// description is left of a component that is not in the list.
#[test]
fn fmu_crates_and_descriptions_follow_the_list() {
    let root = std::path::Path::new(env!("CARGO_MANIFEST_DIR"));
    for fmu in FMUS {
        for fmi in [Fmi::V2, Fmi::V3] {
            for (path, generated) in fmu.crate_files(fmi) {
                let checked_in = std::fs::read_to_string(root.join(&path))
                    .unwrap_or_else(|e| panic!("{path}: {e}; run `cargo xtask descriptions`"));
                assert!(
                    generated == checked_in,
                    "{path} is stale: run `cargo xtask descriptions` and commit the result"
                );
            }
        }
    }
    let listed = |name: &str| FMUS.iter().any(|f| f.dir == name || f.identifier == name);
    for dir in ["fmus", "fmus3", "modelDescription", "modelDescription/fmi3"] {
        for e in std::fs::read_dir(root.join(dir)).unwrap() {
            let path = e.unwrap().path();
            let stem = path.file_stem().unwrap().to_string_lossy().into_owned();
            let generated =
                path.join("Cargo.toml").is_file() || path.extension().is_some_and(|x| x == "xml");
            assert!(
                !generated || listed(&stem),
                "{}: no such FMU in `for_every_fmu!` (src/components/mod.rs); delete it",
                path.display()
            );
        }
    }
}

/// Each version's `documentation/index.html` speaks of its own API only: the 3.0 pages name
/// no `fmi2` function (their input-derivative passages are the 3.0 halves of the marked
/// text), the 2.0 pages no `fmi3` one, and no version mark is left in either.
#[test]
fn documentation_names_the_functions_of_its_own_version() {
    for fmu in FMUS {
        for (fmi, other) in [(Fmi::V2, "fmi3"), (Fmi::V3, "fmi2")] {
            let html = (fmu.documentation)(fmi);
            let id = fmu.identifier;
            assert!(
                !html.contains("<!--fmi") && !html.contains("<!--/fmi"),
                "{id} {fmi:?}: a version mark is left"
            );
            if let Some(at) = html.find(other) {
                panic!(
                    "{id} {fmi:?} names {other}: ...{}...",
                    &html[at.saturating_sub(60)..(at + 60).min(html.len())]
                );
            }
            assert!(
                html.contains(&format!("FMI {} Co-Simulation FMU", fmi.version())),
                "{id} {fmi:?}"
            );
        }
    }
    // The marked passage of a stepping model: 2.0 follows the input derivatives, 3.0 holds.
    let damper = FMUS
        .iter()
        .find(|f| f.identifier == "TunableDamper")
        .unwrap();
    assert!((damper.documentation)(Fmi::V2).contains("fmi2SetRealInputDerivatives"));
    assert!(
        (damper.documentation)(Fmi::V3)
            .contains("held over a step (FMI 3.0 Co-Simulation has no input derivatives)")
    );
    assert!((damper.documentation)(Fmi::V3).contains("<code>fmi3GetFMUState</code>"));
}

/// FMI 3.0 value references are the 1-based positions in `ModelVariables`
/// (`suspension::fmi3::value_reference`), `time` the last: a `dependencies` list then names
/// the same variables read as 3.0 value references and read as FMI 2.0-style indices, the
/// way OMSimulator reads it. Checked on the generated description of every FMU: every
/// reference is its position, and every listed dependency of an output is an input under
/// both readings.
#[test]
fn fmi3_value_references_are_positions_in_model_variables() {
    use quick_xml::events::Event;
    for fmu in FMUS {
        let xml = (fmu.model_description)(Fmi::V3).unwrap();
        let mut reader = quick_xml::Reader::from_str(&xml);
        let (mut in_vars, mut in_structure) = (false, false);
        // (name, valueReference, causality) in document order.
        let mut vars: Vec<(String, u32, String)> = Vec::new();
        let mut unknowns: Vec<(String, u32, Vec<u32>)> = Vec::new();
        let attr = |e: &quick_xml::events::BytesStart, k: &str| {
            e.try_get_attribute(k).unwrap().map(|a| a.value.to_string())
        };
        loop {
            match reader.read_event().unwrap() {
                Event::Start(e) | Event::Empty(e) => {
                    let name = e.name().as_ref().to_owned();
                    match name.as_str() {
                        "ModelVariables" => in_vars = true,
                        "ModelStructure" => in_structure = true,
                        _ if in_vars && attr(&e, "valueReference").is_some() => vars.push((
                            attr(&e, "name").unwrap(),
                            attr(&e, "valueReference").unwrap().parse().unwrap(),
                            attr(&e, "causality").unwrap_or_default(),
                        )),
                        _ if in_structure => unknowns.push((
                            name,
                            attr(&e, "valueReference").unwrap().parse().unwrap(),
                            attr(&e, "dependencies")
                                .unwrap_or_default()
                                .split_whitespace()
                                .map(|d| d.parse().unwrap())
                                .collect(),
                        )),
                        _ => {}
                    }
                }
                Event::End(e) => match e.name().as_ref() {
                    "ModelVariables" => in_vars = false,
                    "ModelStructure" => in_structure = false,
                    _ => {}
                },
                Event::Eof => break,
                _ => {}
            }
        }
        let id = fmu.identifier;
        assert!(vars.len() > 2, "{id}");
        for (position, (name, vr, _)) in (1..).zip(&vars) {
            assert_eq!(*vr, position, "{id}: {name}");
        }
        let (last, vr, causality) = vars.last().unwrap();
        assert_eq!(
            (last.as_str(), causality.as_str()),
            ("time", "independent"),
            "{id}"
        );
        assert_eq!(*vr as usize, vars.len(), "{id}");
        let by_vr = |r: u32| vars.iter().find(|v| v.1 == r);
        let by_index = |i: u32| vars.get(i as usize - 1);
        assert!(!unknowns.is_empty(), "{id}");
        for (element, vr, deps) in &unknowns {
            assert_eq!(
                by_vr(*vr).map(|v| &v.0),
                by_index(*vr).map(|v| &v.0),
                "{id}"
            );
            for &d in deps {
                let (a, b) = (by_vr(d).unwrap(), by_index(d).unwrap());
                assert_eq!(a.0, b.0, "{id}: {element} {vr} depends on {d}");
                if element == "Output" {
                    assert_eq!(a.2, "input", "{id}: {element} {vr} depends on {}", a.0);
                }
            }
        }
    }
}
