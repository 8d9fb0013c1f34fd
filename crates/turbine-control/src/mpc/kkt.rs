//! The KKT shortcut: the equality-constrained QP on the last solution's binding rows (or the
//! slack's bound alone), accepted when it satisfies the KKT conditions, with the small
//! Cholesky solve of its Schur complement.

use super::Mpc;

impl Mpc {
    /// The shortcut (module docs): the last binding rows, then the slack's bound alone, as
    /// candidates; true with the minimiser in `self.z` when one satisfies the KKT conditions.
    pub(super) fn shortcut(&mut self) -> bool {
        if self.factor.is_none() {
            return false;
        }
        let slack_bound = self.b.len() - 1;
        if !self.binding.is_empty() && self.binding != [slack_bound] {
            self.candidate.clear();
            self.candidate.extend_from_slice(&self.binding);
            if self.try_candidate() {
                return true;
            }
        }
        self.candidate.clear();
        self.candidate.push(slack_bound);
        self.try_candidate()
    }

    /// The equality-constrained QP on the rows `self.candidate`; true (and `self.z`,
    /// `self.binding` set) when its solution is the QP's: every multiplier non-negative, every
    /// other row satisfied. Dependent rows (a singular `A_W P^-1 A_W'`) and NaN data fail.
    fn try_candidate(&mut self) -> bool {
        let (nz, m) = (self.nz, self.candidate.len());
        let Some(factor) = self.factor.as_ref() else {
            return false;
        };
        if m > nz.min(MAX_BINDING) {
            return false;
        }
        self.p_inv_q.copy_from_slice(&self.q);
        factor.solve_mut(&mut self.p_inv_q);
        for (c, &i) in self.candidate.iter().enumerate() {
            for j in 0..nz {
                self.p_inv_aw[(j, c)] = self.amat[(i, j)];
            }
        }
        factor.solve_mut(&mut self.p_inv_aw.columns_mut(0, m));
        // S = A_W P^-1 A_W' and its right-hand side -(b_W + A_W P^-1 q).
        for (r, &i) in self.candidate.iter().enumerate() {
            let row = self.amat.row(i);
            for c in 0..m {
                self.schur[r * m + c] = row.dot(&self.p_inv_aw.column(c).transpose());
            }
            self.multipliers[r] = -(self.b[i] + row.dot(&self.p_inv_q.transpose()));
        }
        if !cholesky_solve(&mut self.schur[..m * m], m, &mut self.multipliers[..m]) {
            return false;
        }
        if !self.multipliers[..m]
            .iter()
            .all(|l| l.is_finite() && *l >= 0.0)
        {
            return false;
        }
        // z = -P^-1 q - P^-1 A_W' l.
        self.z_try.copy_from(&self.p_inv_q);
        self.z_try.neg_mut();
        for c in 0..m {
            self.z_try
                .axpy(-self.multipliers[c], &self.p_inv_aw.column(c), 1.0);
        }
        // Stationarity, checked rather than trusted (a nearly singular P, from zero weights, or
        // nearly dependent rows would make the factors inaccurate): P z + q + A_W' l = 0.
        self.p_q.copy_from_slice(&self.q);
        self.p_q.gemv(1.0, &self.hess, &self.z_try, 1.0);
        let mut scale = self.q.iter().fold(1.0f64, |m, v| m.max(v.abs()));
        for (c, &i) in self.candidate.iter().enumerate() {
            let l = self.multipliers[c];
            scale = scale.max(l.abs());
            for j in 0..nz {
                self.p_q[j] += l * self.amat[(i, j)];
            }
        }
        if !self.p_q.iter().all(|r| r.abs() <= 1e-9 * scale) {
            return false;
        }
        self.az.gemv(1.0, &self.amat, &self.z_try, 0.0);
        for (i, (a, b)) in self.az.iter().zip(&self.b).enumerate() {
            let feasible = if self.candidate.contains(&i) {
                (a - b).abs() <= 1e-9 * (1.0 + b.abs())
            } else {
                *a <= *b
            };
            if !feasible {
                return false;
            }
        }
        self.z.copy_from_slice(self.z_try.as_slice());
        self.binding.clear();
        for (c, &i) in self.candidate.iter().enumerate() {
            if self.multipliers[c] > 0.0 {
                self.binding.push(i);
            }
        }
        true
    }
}

/// Most binding rows the shortcut tries as one candidate (more go to Clarabel).
pub(super) const MAX_BINDING: usize = 16;

/// Solves `S x = rhs` in place (`S`: `m x m` symmetric, row-major, overwritten by its Cholesky
/// factor; `rhs` by `x`); false when `S` is not numerically positive definite.
pub(super) fn cholesky_solve(s: &mut [f64], m: usize, rhs: &mut [f64]) -> bool {
    for j in 0..m {
        let scale = s[j * m + j].abs().max(f64::MIN_POSITIVE);
        let mut d = s[j * m + j];
        for k in 0..j {
            d -= s[j * m + k] * s[j * m + k];
        }
        if d.is_nan() || d <= 1e-12 * scale {
            return false;
        }
        let d = d.sqrt();
        s[j * m + j] = d;
        for i in j + 1..m {
            let mut v = s[i * m + j];
            for k in 0..j {
                v -= s[i * m + k] * s[j * m + k];
            }
            s[i * m + j] = v / d;
        }
    }
    for i in 0..m {
        let mut v = rhs[i];
        for k in 0..i {
            v -= s[i * m + k] * rhs[k];
        }
        rhs[i] = v / s[i * m + i];
    }
    for i in (0..m).rev() {
        let mut v = rhs[i];
        for k in i + 1..m {
            v -= s[k * m + i] * rhs[k];
        }
        rhs[i] = v / s[i * m + i];
    }
    true
}
