//! The iteration matrix `W = g I - J` of a system whose Jacobian is block diagonal after a
//! permutation of its states (independent subsystems coupled only through the inputs, such
//! as the two hydraulic circuits of the interconnected struts): `B` dense `M x M` blocks,
//! each factored by an LU with partial pivoting on the stack, for
//! [`StiffSystem::factor_structured`](super::StiffSystem::factor_structured) and
//! [`StiffSystem::solve_structured`](super::StiffSystem::solve_structured).
//!
//! Written here rather than taken from nalgebra because the factorization must live in the
//! integrator's `n x n` scratch slice (the `factor` argument of the hooks), with the blocks
//! gathered from and scattered to arbitrary state indices; nalgebra's fixed-size LU keeps
//! its permutation in a type of its own. The loops run over compile-time sizes (no bounds
//! checks, unrolled), the pivots' reciprocals are stored so that a solve only multiplies.
//!
//! Layout of `factor`: block `k` at `k (M M + M)`: the `M x M` LU row-major (unit lower
//! triangle below the diagonal, the reciprocal of `U`'s diagonal on it, `U` above), then the
//! `M` pivot rows as `f64` (exact small integers).

/// Factor the blocks `W[b, b]`, `b = blocks[k]`, of `W = g I - J` (`jac` column-major,
/// `n x n`) into `factor`. `false` if a block is singular (a zero or non-finite pivot).
/// The entries of `J` outside the blocks are not read: the caller guarantees they are zero.
pub fn factor_blocks<const B: usize, const M: usize>(
    blocks: &[[usize; M]; B],
    g: f64,
    jac: &[f64],
    factor: &mut [f64],
) -> bool {
    let n = blocks.len() * M;
    if jac.len() < n * n || factor.len() < B * (M * M + M) {
        return false;
    }
    for (k, idx) in blocks.iter().enumerate() {
        let mut a = [[0.0; M]; M];
        for (r, row) in a.iter_mut().enumerate() {
            for (c, x) in row.iter_mut().enumerate() {
                let diag = if r == c { g } else { 0.0 };
                *x = diag - jac[idx[r] + n * idx[c]];
            }
        }
        let mut piv = [0usize; M];
        for col in 0..M {
            let mut p = col;
            let mut best = a[col][col].abs();
            for (r, row) in a.iter().enumerate().skip(col + 1) {
                if row[col].abs() > best {
                    (p, best) = (r, row[col].abs());
                }
            }
            if !(best > 0.0 && best.is_finite()) {
                return false;
            }
            piv[col] = p;
            a.swap(p, col);
            let d = 1.0 / a[col][col];
            a[col][col] = d;
            let pivot_row = a[col];
            for row in a.iter_mut().skip(col + 1) {
                let l = row[col] * d;
                row[col] = l;
                for c in col + 1..M {
                    row[c] -= l * pivot_row[c];
                }
            }
        }
        let f = &mut factor[k * (M * M + M)..(k + 1) * (M * M + M)];
        for (r, row) in a.iter().enumerate() {
            f[r * M..(r + 1) * M].copy_from_slice(row);
        }
        for (r, &p) in piv.iter().enumerate() {
            f[M * M + r] = p as f64;
        }
    }
    true
}

/// Solve `W x = b` in place with the factorization of [`factor_blocks`].
pub fn solve_blocks<const B: usize, const M: usize>(
    blocks: &[[usize; M]; B],
    factor: &[f64],
    b: &mut [f64],
) -> bool {
    if b.len() < B * M || factor.len() < B * (M * M + M) {
        return false;
    }
    for (k, idx) in blocks.iter().enumerate() {
        let f = &factor[k * (M * M + M)..(k + 1) * (M * M + M)];
        let mut x: [f64; M] = std::array::from_fn(|r| b[idx[r]]);
        // P b (the rows were exchanged whole, L with them), then L and U.
        for col in 0..M {
            x.swap(col, f[M * M + col] as usize);
        }
        for col in 0..M {
            for r in col + 1..M {
                x[r] -= f[r * M + col] * x[col];
            }
        }
        for r in (0..M).rev() {
            let mut s = x[r];
            for c in r + 1..M {
                s -= f[r * M + c] * x[c];
            }
            x[r] = s * f[r * M + r];
        }
        for (r, &i) in idx.iter().enumerate() {
            b[i] = x[r];
        }
    }
    true
}

#[cfg(test)]
mod tests {
    use super::*;
    use nalgebra::DMatrix;

    /// Against nalgebra's dense LU on a random block-diagonal `J` (blocks interleaved over
    /// the states, some pivots forced), including a block that needs row exchanges.
    #[test]
    fn block_solve_equals_the_dense_solve() {
        const BLOCKS: [[usize; 3]; 2] = [[1, 2, 3], [4, 5, 0]];
        let n = 6;
        let mut seed = 7u64;
        let mut next = || {
            seed = seed
                .wrapping_mul(6364136223846793005)
                .wrapping_add(1442695040888963407);
            (seed >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
        };
        for case in 0..50 {
            let mut jac = vec![0.0; n * n];
            for blk in &BLOCKS {
                for &r in blk {
                    for &c in blk {
                        jac[r + n * c] = 1e3 * next();
                    }
                }
            }
            // g equal to a diagonal entry of J: W has a zero there, so the LU must pivot.
            let g = if case % 2 == 0 { jac[1 + n] } else { 10.0 };
            let mut factor = vec![0.0; n * n];
            assert!(factor_blocks(&BLOCKS, g, &jac, &mut factor));
            let w = DMatrix::from_fn(n, n, |r, c| (if r == c { g } else { 0.0 }) - jac[r + n * c]);
            let rhs: Vec<f64> = (0..n).map(|_| next()).collect();
            let mut x = rhs.clone();
            assert!(solve_blocks(&BLOCKS, &factor, &mut x));
            let dense = w
                .clone()
                .lu()
                .solve(&nalgebra::DVector::from_vec(rhs))
                .unwrap();
            for i in 0..n {
                assert!(
                    (x[i] - dense[i]).abs() <= 1e-10 * dense.amax(),
                    "case {case}, x[{i}] = {} vs {}",
                    x[i],
                    dense[i]
                );
            }
        }
        // A singular block is reported.
        let jac = vec![0.0; n * n];
        let mut factor = vec![0.0; n * n];
        assert!(!factor_blocks(&BLOCKS, 0.0, &jac, &mut factor));
    }
}
