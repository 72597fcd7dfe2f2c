//! The Rosenbrock-Wanner tableaus: ROS34PW2, RODAS4, ROS3 and ROS2, in the transformed
//! form of the module doc of [`super`], and the choice between them ([`StiffMethod`]).

use serde::{Deserialize, Serialize};

/// Coefficients of a Rosenbrock-Wanner method with `S` stages in the transformed form of
/// the module doc.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Tableau<const S: usize> {
    /// Name (for messages and benchmarks).
    pub name: &'static str,
    /// Diagonal `gamma` of the iteration matrix `I/(h gamma) - J`.
    pub gamma: f64,
    /// Stage positions `a_ij` (strictly lower).
    pub a: [[f64; S]; S],
    /// Stage couplings `c_ij` (strictly lower).
    pub c: [[f64; S]; S],
    /// Stage times `alpha_i` (row sums of the original `alpha_ij`).
    pub alpha: [f64; S],
    /// `gamma_i` (row sums of the original `gamma_ij`, diagonal included): weight of `df/dt`.
    pub gamma_i: [f64; S],
    /// Solution weights `m_i`.
    pub m: [f64; S],
    /// Error weights `m_i - mhat_i`.
    pub e: [f64; S],
    /// Exponent of the step-size controller: `1 / (embedded order + 1)`.
    pub exponent: f64,
    /// Stage `i` evaluates the right-hand side (`true`) or reuses that of stage `i - 1`,
    /// whose argument it shares (`false`: the same row of `a` and the same `alpha`).
    pub new_f: [bool; S],
}

impl<const S: usize> Tableau<S> {
    /// The transformed coefficients from the original ones (Hairer & Wanner IV.7):
    /// `alpha` and `gamma_off` strictly lower, `b`, `bhat` the weights; with `Gamma` the
    /// lower triangular matrix with `gamma` on its diagonal, `a = alpha Gamma^-1`,
    /// `c = diag(1/gamma) - Gamma^-1`, `m = b Gamma^-1`, `mhat = bhat Gamma^-1`.
    pub const fn from_original(
        name: &'static str,
        gamma: f64,
        alpha: [[f64; S]; S],
        gamma_off: [[f64; S]; S],
        b: [f64; S],
        bhat: [f64; S],
        embedded_order: u32,
    ) -> Self {
        // Gamma^-1 of the lower triangular Gamma, column by column (forward substitution).
        let mut inv = [[0.0; S]; S];
        let mut j = 0;
        while j < S {
            inv[j][j] = 1.0 / gamma;
            let mut i = j + 1;
            while i < S {
                let mut s = 0.0;
                let mut k = j;
                while k < i {
                    s += gamma_off[i][k] * inv[k][j];
                    k += 1;
                }
                inv[i][j] = -s / gamma;
                i += 1;
            }
            j += 1;
        }
        let mut a = [[0.0; S]; S];
        let mut c = [[0.0; S]; S];
        let mut alpha_i = [0.0; S];
        let mut gamma_i = [0.0; S];
        let mut m = [0.0; S];
        let mut e = [0.0; S];
        let mut i = 0;
        while i < S {
            let mut j = 0;
            while j < S {
                let mut s = 0.0;
                let mut k = 0;
                while k < S {
                    s += alpha[i][k] * inv[k][j];
                    k += 1;
                }
                a[i][j] = s;
                if j < i {
                    c[i][j] = -inv[i][j];
                }
                alpha_i[i] += alpha[i][j];
                gamma_i[i] += gamma_off[i][j];
                m[i] += b[j] * inv[j][i];
                e[i] += (b[j] - bhat[j]) * inv[j][i];
                j += 1;
            }
            gamma_i[i] += gamma;
            i += 1;
        }
        Tableau {
            name,
            gamma,
            a,
            c,
            alpha: alpha_i,
            gamma_i,
            m,
            e,
            exponent: 1.0 / (embedded_order as f64 + 1.0),
            new_f: [true; S],
        }
    }
}

/// ROS34PW2 of J. Rang and L. Angermann, BIT 45 (2005) 761-787: order 3 (embedded 2),
/// L-stable, stiffly accurate W-method. Original coefficients of the paper.
#[allow(clippy::excessive_precision)]
pub const ROS34PW2: Tableau<4> = Tableau::from_original(
    "ROS34PW2",
    4.3586652150845900e-1,
    [
        [0.0; 4],
        [8.7173304301691801e-1, 0.0, 0.0, 0.0],
        [8.4457060015369423e-1, -1.1299064236484185e-1, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0],
    ],
    [
        [0.0; 4],
        [-8.7173304301691801e-1, 0.0, 0.0, 0.0],
        [-9.0338057013044082e-1, 5.4180672388095326e-2, 0.0, 0.0],
        [
            2.4212380706095346e-1,
            -1.2232505839045147,
            5.4526025533510214e-1,
            0.0,
        ],
    ],
    [
        2.4212380706095346e-1,
        -1.2232505839045147,
        1.5452602553351020,
        4.3586652150845900e-1,
    ],
    [
        3.7810903145819369e-1,
        -9.6042292212423178e-2,
        0.5,
        2.1793326075422950e-1,
    ],
    2,
);

/// RODAS4 of Hairer & Wanner (`rodas.f`, `METH = 1`): order 4 (embedded 3), L-stable,
/// stiffly accurate. Transformed coefficients as published; the last stage is the solution,
/// the error estimate is the last stage increment.
#[allow(clippy::excessive_precision)]
pub const RODAS4: Tableau<6> = {
    let (a51, a52, a53, a54) = (
        1.221224509226641,
        6.019134481288629,
        12.53708332932087,
        -0.6878860361058950,
    );
    Tableau {
        name: "RODAS4",
        gamma: 0.25,
        a: [
            [0.0; 6],
            [1.544, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.9466785280815826, 0.2557011698983284, 0.0, 0.0, 0.0, 0.0],
            [
                3.314825187068521,
                2.896124015972201,
                0.9986419139977817,
                0.0,
                0.0,
                0.0,
            ],
            [a51, a52, a53, a54, 0.0, 0.0],
            [a51, a52, a53, a54, 1.0, 0.0],
        ],
        c: [
            [0.0; 6],
            [-5.6688, 0.0, 0.0, 0.0, 0.0, 0.0],
            [-2.430093356833875, -0.2063599157091915, 0.0, 0.0, 0.0, 0.0],
            [
                -0.1073529058151375,
                -9.594562251023355,
                -20.47028614809616,
                0.0,
                0.0,
                0.0,
            ],
            [
                7.496443313967647,
                -10.24680431464352,
                -33.99990352819905,
                11.70890893206160,
                0.0,
                0.0,
            ],
            [
                8.083246795921522,
                -7.981132988064893,
                -31.52159432874371,
                16.31930543123136,
                -6.058818238834054,
                0.0,
            ],
        ],
        alpha: [0.0, 0.386, 0.21, 0.63, 1.0, 1.0],
        gamma_i: [0.25, -0.1043, 0.1035, -0.3620000000000023e-01, 0.0, 0.0],
        m: [a51, a52, a53, a54, 1.0, 1.0],
        e: [0.0, 0.0, 0.0, 0.0, 0.0, 1.0],
        exponent: 0.25,
        new_f: [true; 6],
    }
};

/// ROS3 of A. Sandu, J. G. Verwer, J. G. Blom, E. J. Spee, G. R. Carmichael and F. A. Potra,
/// Atmos. Environ. 31 (1997) 3459-3472: 3 stages, order 3 (embedded 2), L-stable, the same
/// `gamma` as ROS34PW2. Its third stage has the argument of the second, so a step costs two
/// right-hand sides (the first comes with the Jacobian) against ROS34PW2's four.
/// Transformed coefficients as in KPP's `Ros3` (`rosenbrock.f90`, Sandu's implementation).
#[allow(clippy::excessive_precision)]
pub const ROS3: Tableau<3> = Tableau {
    name: "ROS3",
    gamma: 0.43586652150845899941601945119356,
    a: [[0.0; 3], [1.0, 0.0, 0.0], [1.0, 0.0, 0.0]],
    c: [
        [0.0; 3],
        [-1.0156171083877702091975600115545, 0.0, 0.0],
        [
            4.0759956452537699824805835358067,
            9.2076794298330791242156818474003,
            0.0,
        ],
    ],
    alpha: [
        0.0,
        0.43586652150845899941601945119356,
        0.43586652150845899941601945119356,
    ],
    gamma_i: [
        0.43586652150845899941601945119356,
        0.24291996454816804366592249683314,
        2.1851380027664058511513169485832,
    ],
    m: [
        1.0,
        6.1697947043828245592553615689730,
        -0.42772256543218573326238373806514,
    ],
    e: [
        0.5,
        -2.9079558716805469821718236208017,
        0.22354069897811569627360909276199,
    ],
    exponent: 1.0 / 3.0,
    new_f: [true, true, false],
};

/// `1 + 1/sqrt(2)`, the `gamma` of [`ROS2`].
const ROS2_GAMMA: f64 = 1.0 + std::f64::consts::FRAC_1_SQRT_2;

/// ROS2 of J. G. Verwer, E. J. Spee, J. G. Blom and W. Hundsdorfer, SIAM J. Sci. Comput. 20
/// (1999) 1456-1480: 2 stages, order 2 (embedded 1), L-stable, `gamma = 1 + 1/sqrt(2)`; one
/// right-hand side per step besides the one that comes with the Jacobian. Transformed
/// coefficients as in KPP's `Ros2`.
pub const ROS2: Tableau<2> = Tableau {
    name: "ROS2",
    gamma: ROS2_GAMMA,
    a: [[0.0; 2], [1.0 / ROS2_GAMMA, 0.0]],
    c: [[0.0; 2], [-2.0 / ROS2_GAMMA, 0.0]],
    alpha: [0.0, 1.0],
    gamma_i: [ROS2_GAMMA, -ROS2_GAMMA],
    m: [3.0 / (2.0 * ROS2_GAMMA), 1.0 / (2.0 * ROS2_GAMMA)],
    e: [1.0 / (2.0 * ROS2_GAMMA), 1.0 / (2.0 * ROS2_GAMMA)],
    exponent: 0.5,
    new_f: [true, true],
};

/// Which Rosenbrock tableau to use (see the module doc for the choice).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize, Deserialize)]
pub enum StiffMethod {
    /// ROS34PW2 (order 3, 4 stages): the default.
    Ros34Pw2,
    /// RODAS4 (order 4, 6 stages).
    Rodas4,
    /// ROS3 (order 3, 3 stages, 2 right-hand sides per step).
    Ros3,
    /// ROS2 (order 2, 2 stages).
    Ros2,
}

impl StiffMethod {
    /// Every method, in the order of the work-precision tables.
    pub const ALL: [StiffMethod; 4] = [Self::Ros2, Self::Ros3, Self::Ros34Pw2, Self::Rodas4];

    /// The tableau's name.
    pub fn name(self) -> &'static str {
        match self {
            Self::Ros34Pw2 => ROS34PW2.name,
            Self::Rodas4 => RODAS4.name,
            Self::Ros3 => ROS3.name,
            Self::Ros2 => ROS2.name,
        }
    }
}
