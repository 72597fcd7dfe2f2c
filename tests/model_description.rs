//! The checked-in `modelDescription/<Id>.xml` (FMI 2.0) and `modelDescription/fmi3/<Id>.xml`
//! (FMI 3.0) files are the generated ones: a change to a variable table without
//! `cargo xtask descriptions` fails here.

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
