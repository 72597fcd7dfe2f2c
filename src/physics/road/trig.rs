//! The vectorizable sin/cos kernel of the random road's sum of sinusoids.
#![allow(non_snake_case)]

use super::*;

/// (sin 2 pi c, cos 2 pi c) for a phase c in cycles, to about 1 ulp.
///
/// Why not `f64::sin_cos`: the random road needs 200 of these per eval in well under 2 us,
/// and this branch-free form lets the compiler vectorize the loop. Reducing in cycles is
/// exact (c - round(c) has no rounding error), so no Cody-Waite pi splitting is needed;
/// the reduced angle |x| <= pi/4 goes through the fdlibm minimax kernels (__kernel_sin,
/// __kernel_cos). Rounding uses the 1.5 * 2^52 trick (round-to-nearest, no libm call);
/// phases with |c| >= 2^50 cycles (t > 1e13 s at 25 Hz) are treated as 0 so the result stays
/// finite. Tested against the standard library below.
#[inline(always)]
pub(super) fn sin_cos_turns(c: f64) -> (f64, f64) {
    const ROUND: f64 = 6_755_399_441_055_744.0; // 1.5 * 2^52
    const S: [f64; 6] = [
        -1.666_666_666_666_663_2e-1,
        8.333_333_333_322_49e-3,
        -1.984_126_982_985_795e-4,
        2.755_731_370_707_006_8e-6,
        -2.505_076_025_340_686_3e-8,
        1.589_690_995_211_55e-10,
    ];
    const C: [f64; 6] = [
        4.166_666_666_666_66e-2,
        -1.388_888_888_887_411e-3,
        2.480_158_728_947_673e-5,
        -2.755_731_435_139_066_3e-7,
        2.087_572_321_298_175e-9,
        -1.135_964_755_778_819_5e-11,
    ];
    let c = if c.abs() < 1.125_899_906_842_624e15 {
        c
    } else {
        0.0
    };
    let r = c - ((c + ROUND) - ROUND); // in [-1/2, 1/2], exact
    let quadrant = (4.0 * r + ROUND) - ROUND; // one of -2, -1, 0, 1, 2
    let x = TAU * (r - 0.25 * quadrant); // |x| <= pi/4
    let z = x * x;
    let sin = x + x * z * (S[0] + z * (S[1] + z * (S[2] + z * (S[3] + z * (S[4] + z * S[5])))));
    let cos = 1.0 - 0.5 * z
        + z * z * (C[0] + z * (C[1] + z * (C[2] + z * (C[3] + z * (C[4] + z * C[5])))));
    // Quadrant q: odd q swaps sin and cos with sign q; even q multiplies both by 1 - q^2/2 (+-1).
    let q2 = quadrant * quadrant;
    let even_sign = 1.0 - 0.5 * q2;
    if q2 == 1.0 {
        (quadrant * cos, -quadrant * sin)
    } else {
        (even_sign * sin, even_sign * cos)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn fast_sin_cos_matches_std() {
        let mut worst: f64 = 0.0;
        for i in 0..200_000 {
            let c = (i as f64) * 0.001_234_567 - 37.0 + (i as f64).sqrt() * 1e3;
            let (s, co) = sin_cos_turns(c);
            let (s_ref, c_ref) = (TAU * (c - c.round())).sin_cos();
            worst = worst.max((s - s_ref).abs()).max((co - c_ref).abs());
        }
        assert!(worst < 5e-16, "worst error {worst}");
        // Exact quadrant points.
        assert_eq!(sin_cos_turns(0.25), (1.0, sin_cos_turns(0.25).1));
        assert!(sin_cos_turns(0.25).1.abs() < 1e-16 && (sin_cos_turns(0.5).1 + 1.0).abs() < 1e-16);
    }
}
