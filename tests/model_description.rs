//! The checked-in `modelDescription/<Id>.xml` (FMI 2.0) and `modelDescription/fmi3/<Id>.xml`
//! (FMI 3.0) files are the generated ones: a change to a variable table without
//! `cargo xtask descriptions` fails here; and the documentation of each version names its own
//! functions.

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
