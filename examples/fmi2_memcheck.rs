//! One full lifecycle, with misuse, of every built FMU's shared library, through the exported
//! `fmi2*` symbols: the driver `tools/memcheck.sh` runs under valgrind memcheck (CI), where
//! any memory error or definite leak fails. Usage: `fmi2_memcheck DIR` with the
//! `lib<Identifier>.so` files that `cargo xtask fmus` built and packaged (`target/release`).
//!
//! The calls are those of the test harness (`tests/support`); the lifecycle covers every
//! entry point that allocates or frees: instances, the logger, states got, serialized,
//! deserialized, restored, freed, updated in place and left open at `fmi2FreeInstance`, a
//! state freed after its instance, rejected calls of every kind, a failed step, reset.

#[path = "../tests/support/mod.rs"]
mod support;

use std::process::ExitCode;

use support::*;
use suspension::components::FMUS;
use suspension::model::Causality;

fn lifecycle(target: Target) {
    let id = target.identifier;
    let h = target.step;
    let f = Fmu::new(target);
    assert_eq!(f.logging(true), FMI2_OK);
    assert_eq!(
        f.step(0.0, h),
        FMI2_ERROR,
        "{id}: doStep before initialization"
    );
    // The refusal left the instance in the Error state: a reset starts over.
    assert_eq!(f.reset(), FMI2_OK, "{id}");
    f.initialize();
    for k in 0..20 {
        assert_eq!(f.drive(k, h), [FMI2_OK; 3], "{id}: {:?}", f.messages());
    }
    let seen = f.observe();
    let mut s = f.get_state();
    let bytes = f.serialize(s);
    let (st, s2) = f.deserialize(&bytes);
    assert_eq!(st, FMI2_OK, "{id}");
    assert_eq!(f.drive(20, h), [FMI2_OK; 3]);
    assert_eq!(f.set_state(s2), FMI2_OK);
    assert!(f.observe() == seen, "{id}: the deserialized state differs");
    assert_eq!(f.update_state(&mut s), FMI2_OK);
    // Rejected calls: unknown and wrong variables, a multi-value set with a bad value,
    // bad derivatives, a corrupt state, status kinds without a pending step. Each leaves the
    // instance in the Error state, from which the state `s` brings it back.
    let input = target.vrs(Causality::Input, true)[0];
    assert_eq!(f.set_reals(&[input, u32::MAX], &[0.0, 1.0]), FMI2_ERROR);
    assert_eq!(f.set_state(s), FMI2_OK);
    assert_eq!(
        f.set_input_derivatives(&[input, input], &[1, 2], &[1.0, 1.0]),
        FMI2_ERROR
    );
    assert_eq!(f.set_state(s), FMI2_OK);
    assert_eq!(f.get_reals(&[u32::MAX]).0, FMI2_ERROR);
    assert_eq!(f.set_state(s), FMI2_OK);
    assert_eq!(f.deserialize(&bytes[..bytes.len() / 2]).0, FMI2_ERROR);
    assert_eq!(f.set_state(s), FMI2_OK);
    assert_eq!(f.get_status(FMI2_DO_STEP_STATUS).0, FMI2_DISCARD);
    // A failed step, a restore, a reset and a second run.
    assert_eq!(f.step(21.0 * h, 1e300), FMI2_ERROR, "{id}");
    assert_eq!(f.set_state(s), FMI2_OK);
    assert_eq!(f.reset(), FMI2_OK);
    f.initialize();
    assert_eq!(f.drive(0, h), [FMI2_OK; 3]);
    let freed = f.get_state();
    f.free_state(freed);
    assert_eq!(f.terminate(), FMI2_OK);
    let (mut open1, mut open2) = (s, s2);
    let c = f.c;
    drop(f); // fmi2FreeInstance with two states open
    // The master frees them after the instance: detected, nothing touched.
    for open in [&mut open1, &mut open2] {
        let status = unsafe { (target.api.free_fmu_state)(c, open) };
        assert_eq!(status, FMI2_ERROR, "{id}: free after fmi2FreeInstance");
    }
    // A second fmi2FreeInstance is a no-op.
    unsafe { (target.api.free_instance)(c) };
}

fn main() -> ExitCode {
    let Some(dir) = std::env::args_os().nth(1).map(std::path::PathBuf::from) else {
        eprintln!("usage: fmi2_memcheck DIR (with the lib<Identifier>.so of every FMU)");
        return ExitCode::from(2);
    };
    for entry in FMUS {
        let path = dir.join(format!("lib{}.so", entry.identifier));
        // SAFETY: the FMU libraries of this workspace; their initializers are Rust's.
        let lib = match unsafe { libloading::Library::new(&path) } {
            Ok(lib) => lib,
            Err(e) => {
                eprintln!("{}: {e}", path.display());
                return ExitCode::FAILURE;
            }
        };
        // SAFETY: the symbols have the standard signatures; `lib` outlives the calls.
        let api = unsafe { Api::load(&lib) }.expect("every FMI 2.0 CS symbol");
        lifecycle(Target::new(api, entry));
        lifecycle(Target::new(api, entry));
        println!("{}: lifecycle ok", entry.identifier);
    }
    ExitCode::SUCCESS
}
