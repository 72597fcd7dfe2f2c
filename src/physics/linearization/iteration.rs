//! The iteration of section 5.4.3 per discrete frequency, (5.29)-(5.32).
#![allow(non_snake_case)]

use super::*;

/// The linearized response PSDs of `vehicle` on `road` at the frequencies of `grid`
/// (section 5.4.3, (5.29)-(5.32), (5.39), (5.40)). Errors: invalid parameters, a grid
/// outside `(0, inf)`; non-convergence is not an error (see [`LinearizedPsd::converged`]).
pub fn linearized_psd(
    vehicle: &Vehicle,
    road: &RoadInput,
    grid: &FrequencyGrid,
    options: &LinearizationOptions,
) -> PResult<LinearizedPsd> {
    todo!("{vehicle:?} {road:?} {grid:?} {options:?}")
}
