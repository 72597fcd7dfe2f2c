//! The checked-in `modelDescription/<Id>.xml` files are the generated ones: a change to a
//! variable table without `cargo xtask descriptions` fails here.

use suspension::components::FMUS;

#[test]
fn checked_in_model_descriptions_are_not_stale() {
    assert!(!FMUS.is_empty());
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("modelDescription");
    for fmu in FMUS {
        let path = dir.join(format!("{}.xml", fmu.identifier));
        let generated = (fmu.model_description)().unwrap();
        let checked_in = std::fs::read_to_string(&path)
            .unwrap_or_else(|e| panic!("{}: {e}; run `cargo xtask descriptions`", path.display()));
        assert!(
            generated == checked_in,
            "{} is stale: run `cargo xtask descriptions` and commit the result",
            path.display()
        );
        let guid = (fmu.guid)();
        assert!(
            checked_in.contains(&format!("guid=\"{guid}\"")),
            "{}: GUID {guid} missing",
            fmu.identifier
        );
    }
}
