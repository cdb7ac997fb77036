//! LU factorisation with partial pivoting of a small fixed-size matrix, stored row-major on the
//! stack. nalgebra's generic LU and triangular solves took half of the integrator's time on the
//! 7 x 7 iteration matrix (perf, default regular sea); this straight loop does the same
//! arithmetic without the generic bookkeeping.
//!
//! Where the integrator keeps one factorisation over several steps of three solves each (a
//! kept Jacobian), the factorisation also forms the inverse (N sweeps, once) and a solve is a
//! product with it: independent multiply-adds instead of two triangular sweeps whose sums and
//! divisions wait on each other (16 % of a co-simulation step before). The product's rounding
//! is that of the inverse, of the order of the condition number times the machine epsilon, as
//! the sweeps'. A factorisation used for one step only keeps the sweeps.

/// `W = LU` of a square `N x N` matrix, with the row permutation, and `W^-1` by columns.
#[derive(Clone, Debug)]
pub struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    perm: [usize; N],
    inverse_columns: Option<[[f64; N]; N]>,
}

impl<const N: usize> Lu<N> {
    /// Factorises `a`; `None` when a pivot is zero or not finite.
    #[cfg(test)]
    pub fn new(a: [[f64; N]; N]) -> Option<Self> {
        let mut lu = Self::unfactorised();
        lu.factorise_from(|w| *w = a, false).then_some(lu)
    }

    /// [`Lu::new`] with the inverse formed, for a factorisation solved with many times.
    #[cfg(test)]
    pub fn with_inverse(a: [[f64; N]; N]) -> Option<Self> {
        let mut lu = Self::unfactorised();
        lu.factorise_from(|w| *w = a, true).then_some(lu)
    }

    /// Storage for [`Lu::factorise_from`] (not a factorisation of anything yet).
    pub fn unfactorised() -> Self {
        Lu {
            lu: [[0.0; N]; N],
            perm: [0; N],
            inverse_columns: None,
        }
    }

    /// Factorises, in this storage, the matrix `fill` writes into it, with the inverse if
    /// `inverse`: the integrator refactorises at every step, and building each factorisation
    /// in a new value moved a kilobyte three times (6 % of a diagnosis). False when a pivot is
    /// zero or not finite; the storage then holds no factorisation.
    pub fn factorise_from(&mut self, fill: impl FnOnce(&mut [[f64; N]; N]), inverse: bool) -> bool {
        fill(&mut self.lu);
        if !self.factorise() {
            return false;
        }
        if !inverse {
            self.inverse_columns = None;
            return true;
        }
        let rows = self.sweep_units();
        if rows.iter().flatten().any(|v| !v.is_finite()) {
            return false;
        }
        let columns = self.inverse_columns.get_or_insert([[0.0; N]; N]);
        for (i, row) in rows.iter().enumerate() {
            for (j, v) in row.iter().enumerate() {
                columns[j][i] = *v;
            }
        }
        true
    }

    /// The factorisation of `self.lu` in place, with partial pivoting.
    fn factorise(&mut self) -> bool {
        let (a, perm) = (&mut self.lu, &mut self.perm);
        for (i, p) in perm.iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..N {
            let mut p = k;
            let mut best = a[k][k].abs();
            for (i, row) in a.iter().enumerate().skip(k + 1) {
                if row[k].abs() > best {
                    best = row[k].abs();
                    p = i;
                }
            }
            if best == 0.0 || !best.is_finite() {
                return false;
            }
            if p != k {
                a.swap(p, k);
                perm.swap(p, k);
            }
            let inv_pivot = 1.0 / a[k][k];
            let (upper, lower) = a.split_at_mut(k + 1);
            let row_k = &upper[k][k + 1..];
            for row in lower.iter_mut() {
                let f = row[k] * inv_pivot;
                row[k] = f;
                // The iteration matrix is sparse (spool block, supply row): skip zero multipliers.
                if f != 0.0 {
                    for (x, &u) in row[k + 1..].iter_mut().zip(row_k) {
                        *x -= f * u;
                    }
                }
            }
        }
        true
    }

    /// `sweep` of every unit vector at once, as the rows of W^-1: row i of the result is x_i
    /// of each unit vector's solution. Each column's sums are `sweep`'s, term for term in the
    /// same order, but the N columns' chains of additions run side by side.
    fn sweep_units(&self) -> [[f64; N]; N] {
        let mut x = [[0.0; N]; N];
        for i in 0..N {
            let mut s = [-0.0; N];
            for (l, xj) in self.lu[i][..i].iter().zip(&x[..i]) {
                for (sc, xjc) in s.iter_mut().zip(xj) {
                    *sc += l * xjc;
                }
            }
            for (c, xi) in x[i].iter_mut().enumerate() {
                let unit = if self.perm[i] == c { 1.0 } else { 0.0 };
                *xi = unit - s[c];
            }
        }
        for i in (0..N).rev() {
            let mut s = [-0.0; N];
            for (u, xj) in self.lu[i][i + 1..].iter().zip(&x[i + 1..]) {
                for (sc, xjc) in s.iter_mut().zip(xj) {
                    *sc += u * xjc;
                }
            }
            let pivot = self.lu[i][i];
            for (xi, sc) in x[i].iter_mut().zip(&s) {
                *xi = (*xi - sc) / pivot;
            }
        }
        x
    }

    /// Solves `W x = b`: with the inverse, x = the sum over j of b_j times its column j.
    pub fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let Some(columns) = &self.inverse_columns else {
            return self.sweep(b);
        };
        let mut x = [0.0; N];
        for (column, &bj) in columns.iter().zip(b) {
            for (xi, &c) in x.iter_mut().zip(column) {
                *xi += c * bj;
            }
        }
        x
    }
    /// Solves `W x = b` by the forward and backward sweeps of the factors.
    fn sweep(&self, b: &[f64; N]) -> [f64; N] {
        let mut x = [0.0; N];
        for i in 0..N {
            let row = &self.lu[i];
            let s: f64 = row[..i].iter().zip(&x[..i]).map(|(l, xj)| l * xj).sum();
            x[i] = b[self.perm[i]] - s;
        }
        for i in (0..N).rev() {
            let row = &self.lu[i];
            let s: f64 = row[i + 1..]
                .iter()
                .zip(&x[i + 1..])
                .map(|(u, xj)| u * xj)
                .sum();
            x[i] = (x[i] - s) / row[i];
        }
        x
    }
}

#[cfg(test)]
mod tests {
    use super::Lu;

    #[test]
    fn solves_a_system_that_needs_pivoting() {
        let a = [[0.0, 2.0, 1.0], [1.0, 1.0, 0.0], [3.0, 0.0, 4.0]];
        let x_true = [1.0, -2.0, 0.5];
        let b: Vec<f64> = a
            .iter()
            .map(|r| r.iter().zip(&x_true).map(|(p, q)| p * q).sum())
            .collect();
        for lu in [Lu::new(a).unwrap(), Lu::with_inverse(a).unwrap()] {
            let x = lu.solve(&[b[0], b[1], b[2]]);
            for i in 0..3 {
                assert!((x[i] - x_true[i]).abs() < 1e-14, "{x:?}");
            }
        }
        assert!(Lu::new([[1.0, 2.0], [2.0, 4.0]]).is_none());
        assert!(Lu::with_inverse([[1.0, 2.0], [2.0, 4.0]]).is_none());
    }

    /// The inverse's columns, formed side by side, are the sweeps of the unit vectors bit for
    /// bit (a pivoting, sparse matrix like the iteration matrix's).
    #[test]
    fn the_inverse_is_the_sweeps_of_the_unit_vectors() {
        let a = [
            [0.5, -3.0, 0.0, 0.0, 0.1],
            [2.0, 1.0, 0.0, 0.0, 0.0],
            [-7.0, 0.0, 4.0, 1e-3, 0.0],
            [1.0, 0.0, -2.0, 9.0, 0.0],
            [0.0, 0.0, 0.0, 3.0, 1.0],
        ];
        let (sweeps, inverse) = (Lu::new(a).unwrap(), Lu::with_inverse(a).unwrap());
        for j in 0..5 {
            let mut unit = [0.0; 5];
            unit[j] = 1.0;
            let (x, y) = (sweeps.solve(&unit), inverse.solve(&unit));
            assert_eq!(x.map(f64::to_bits), y.map(f64::to_bits), "column {j}");
        }
    }
}
