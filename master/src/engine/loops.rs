//! What the engine iterates: algebraic loops at communication points (relaxed fixed-point
//! iteration or Newton's method with a forward-difference Jacobian and nalgebra's LU), and
//! iterative (strong) coupling, which repeats a Jacobi step from saved states.

use super::Engine;
use crate::Error;
use crate::system::{CouplingSpec, LoopMethod};

impl Engine {
    /// Repeat the Jacobi step `[t, t + h]` from the saved states, with the inputs
    /// interpolated between the sources' outputs at `t` and `t + h`, until the linked
    /// outputs agree with those of the previous iteration.
    pub(super) fn iterate_step(
        &mut self,
        t: f64,
        h: f64,
        spec: &CouplingSpec,
    ) -> Result<(), Error> {
        let order1 = std::mem::replace(&mut self.order1, true);
        let mut change = f64::INFINITY;
        for _ in 0..spec.max_iterations {
            for n in &mut self.nodes {
                n.b.y_iter.clone_from(&n.b.y);
            }
            for d in 0..self.nodes.len() {
                let s = self.states[d].expect("saved");
                self.nodes[d].slave.set_state(s)?;
                self.set_inputs(d, t, h)?;
            }
            for d in 0..self.nodes.len() {
                self.nodes[d].slave.do_step_retractable(t, h)?;
                self.read_outputs(d, None)?;
            }
            self.stats.coupling_iterations += 1;
            change = self
                .nodes
                .iter()
                .flat_map(|n| n.b.y.iter().zip(&n.b.y_iter))
                .map(|(a, b)| (a - b).abs() / (1.0 + a.abs()))
                .fold(0.0, f64::max);
            if change <= spec.tolerance {
                self.order1 = order1;
                return Ok(());
            }
        }
        self.order1 = order1;
        Err(Error::new(
            "system",
            "iterative coupling",
            format!(
                "no convergence after {} iterations (largest relative change {change:e}, \
                 tolerance {:e})",
                spec.max_iterations, spec.tolerance
            ),
        )
        .at(t))
    }

    /// The loop links' values from the current outputs (order 0): `g(x)`.
    fn loop_targets(&mut self, links: &[usize], x: &[f64], g: &mut [f64]) -> Result<(), Error> {
        for (&k, &v) in links.iter().zip(x) {
            let l = &self.rlinks[k];
            let n = &mut self.nodes[l.dst];
            n.b.u[l.slot] = v;
            n.slave.set_real(&n.b.u_vrs[l.slot..=l.slot], &[v])?;
        }
        for d in 0..self.nodes.len() {
            if links
                .iter()
                .any(|&k| self.rlinks[k].terms.iter().any(|t| t.0 == d))
            {
                self.read_outputs(d, None)?;
            }
        }
        for (gi, &k) in g.iter_mut().zip(links) {
            let l = &self.rlinks[k];
            let s: f64 = l.terms.iter().map(|&(s, j)| self.nodes[s].b.y[j]).sum();
            *gi = l.factor * s + l.offset;
        }
        Ok(())
    }

    /// Solve the algebraic loops at time `t`.
    pub(super) fn solve_loops(&mut self, t: f64, links: &[usize]) -> Result<(), Error> {
        let spec = self.settings.loops.clone();
        let n = links.len();
        let mut x: Vec<f64> = links
            .iter()
            .map(|&k| self.nodes[self.rlinks[k].dst].b.u[self.rlinks[k].slot])
            .collect();
        let (mut g, mut gp) = (vec![0.0; n], vec![0.0; n]);
        let mut jac = vec![0.0; n * n];
        let mut worst = f64::INFINITY;
        for it in 1..=spec.max_iterations as usize {
            self.loop_targets(links, &x, &mut g)?;
            let r: Vec<f64> = g.iter().zip(&x).map(|(g, x)| g - x).collect();
            worst = r
                .iter()
                .zip(&x)
                .map(|(r, x)| r.abs() / (1.0 + x.abs()))
                .fold(0.0, f64::max);
            if !worst.is_finite() {
                break;
            }
            if worst <= spec.tolerance {
                self.stats.loop_iterations += it;
                self.stats.max_loop_iterations = self.stats.max_loop_iterations.max(it);
                return Ok(());
            }
            match spec.method {
                LoopMethod::Newton => {
                    // J = I - dg/dx by forward differences; solve J dx = r.
                    for j in 0..n {
                        let dx = 1e-7 * (1.0 + x[j].abs());
                        let mut xp = x.clone();
                        xp[j] += dx;
                        self.loop_targets(links, &xp, &mut gp)?;
                        for i in 0..n {
                            jac[i * n + j] = (i == j) as i32 as f64 - (gp[i] - g[i]) / dx;
                        }
                    }
                    let step = solve_dense(&jac, r.clone(), n)
                        .ok_or_else(|| self.loop_error(t, links, "singular Jacobian".into()))?;
                    x.iter_mut().zip(step).for_each(|(x, s)| *x += s);
                }
                _ => {
                    let w = spec.relaxation;
                    x.iter_mut().zip(&r).for_each(|(x, r)| *x += w * r);
                }
            }
        }
        Err(self.loop_error(
            t,
            links,
            format!(
                "no convergence after {} iterations (largest relative residual {worst:e}, \
                 tolerance {:e})",
                spec.max_iterations, spec.tolerance
            ),
        ))
    }

    fn loop_error(&self, t: f64, links: &[usize], msg: String) -> Error {
        let names: Vec<String> = links.iter().map(|&k| self.rlinks[k].to.clone()).collect();
        Error::new(
            "system",
            "algebraic loop",
            format!("inputs {}: {msg}", names.join(", ")),
        )
        .at(t)
    }
}

/// `a x = b` for the row-major `n x n` matrix `a` by nalgebra's LU with partial pivoting;
/// `None` if singular.
fn solve_dense(a: &[f64], b: Vec<f64>, n: usize) -> Option<Vec<f64>> {
    let lu = nalgebra::DMatrix::from_row_slice(n, n, a).lu();
    lu.solve(&nalgebra::DVector::from_vec(b))
        .filter(|x| x.iter().all(|v| v.is_finite()))
        .map(|x| x.data.into())
}
