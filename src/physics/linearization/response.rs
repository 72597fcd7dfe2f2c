//! Frequency response of the linear equivalent vehicle (5.39) from the body matrices.
#![allow(non_snake_case)]

use super::*;

pub(super) fn output_names(vehicle: &Vehicle) -> Vec<&'static str> {
    todo!("{vehicle:?}")
}

pub(super) fn frequency_response(
    vehicle: &Vehicle,
    coefficients: &[Coefficients],
    f: f64,
) -> PResult<DMatrix<C64>> {
    todo!("{vehicle:?} {coefficients:?} {f}")
}
