//! LU factorisation with partial pivoting of a small fixed-size matrix, stored row-major on the
//! stack. nalgebra's generic LU and triangular solves took half of the integrator's time on the
//! 7 x 7 iteration matrix (perf, default regular sea); this straight loop does the same
//! arithmetic without the generic bookkeeping.
//!
//! A state that is constant in this rig (the pump line with an ideal supply, the counterbalance
//! line without one, the bristles of a rigid friction) has a unit row and column in the
//! iteration matrix: its solution is its right-hand side and it enters no other. Only the live
//! block is factorised and solved, gathered into the leading rows and columns: the nominal
//! rig's 6 x 6 of 9 x 9 (the solves were 30 % of a diagnosis; the arithmetic on the live block
//! is the same, term for term, since a unit row is never a pivot and gives no multiplier).
//!
//! Where the integrator keeps one factorisation over several steps of three solves each (a
//! kept Jacobian), the factorisation also forms the inverse (N sweeps, once) and a solve is a
//! product with it: independent multiply-adds instead of two triangular sweeps whose sums and
//! divisions wait on each other (16 % of a co-simulation step before). The product's rounding
//! is that of the inverse, of the order of the condition number times the machine epsilon, as
//! the sweeps'. A factorisation used for one step only keeps the sweeps.

/// `W = LU` of the live block of a square `N x N` matrix, with the row permutation, and `W^-1`
/// by columns; all indexed within the block (`live` maps them to the matrix's).
#[derive(Clone, Debug)]
pub struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    perm: [usize; N],
    /// The matrix's index of each of the block's `m` rows and columns, increasing.
    live: [usize; N],
    m: usize,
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
            live: [0; N],
            m: 0,
            inverse_columns: None,
        }
    }

    /// Factorises, in this storage, the matrix `fill` writes into it, with the inverse if
    /// `inverse`: the integrator refactorises at every step, and building each factorisation
    /// in a new value moved a kilobyte three times (6 % of a diagnosis). False when a pivot is
    /// zero or not finite; the storage then holds no factorisation.
    pub fn factorise_from(&mut self, fill: impl FnOnce(&mut [[f64; N]; N]), inverse: bool) -> bool {
        fill(&mut self.lu);
        self.gather_live();
        if !self.factorise() {
            return false;
        }
        // The inverse of the matrix this storage held before is not this one's.
        self.inverse_columns = None;
        !inverse || self.form_inverse()
    }

    /// Forms `W^-1` from the factors if it is not there yet (false when it is not finite: the
    /// factorisation is then kept without it). A copy solved with many times, as a followed
    /// trajectory's step is (`StepLog`), then takes products.
    pub fn form_inverse(&mut self) -> bool {
        if self.inverse_columns.is_some() {
            return true;
        }
        let rows = self.sweep_units();
        let m = self.m;
        if rows[..m]
            .iter()
            .any(|r| r[..m].iter().any(|v| !v.is_finite()))
        {
            return false;
        }
        let columns = self.inverse_columns.get_or_insert([[0.0; N]; N]);
        for (i, row) in rows[..m].iter().enumerate() {
            for (j, v) in row[..m].iter().enumerate() {
                columns[j][i] = *v;
            }
        }
        true
    }

    /// Finds the rows and columns that are not unit ones and moves that block to the leading
    /// `m` rows and columns. In place: each entry moves up and left, and row by row no entry
    /// is overwritten before it has moved.
    fn gather_live(&mut self) {
        let a = &mut self.lu;
        let unit = |i: usize| {
            a[i][i] == 1.0 && (0..N).all(|j| j == i || (a[i][j] == 0.0 && a[j][i] == 0.0))
        };
        let mut m = 0;
        for i in 0..N {
            if !unit(i) {
                self.live[m] = i;
                m += 1;
            }
        }
        self.m = m;
        if m == N {
            return;
        }
        for r in 0..m {
            for c in 0..m {
                a[r][c] = a[self.live[r]][self.live[c]];
            }
        }
    }

    /// The factorisation of the live block in place, with partial pivoting.
    fn factorise(&mut self) -> bool {
        let m = self.m;
        let (a, perm) = (&mut self.lu, &mut self.perm);
        for (i, p) in perm[..m].iter_mut().enumerate() {
            *p = i;
        }
        for k in 0..m {
            let mut p = k;
            let mut best = a[k][k].abs();
            for (i, row) in a[..m].iter().enumerate().skip(k + 1) {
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
            let (upper, lower) = a[..m].split_at_mut(k + 1);
            let row_k = &upper[k][k + 1..m];
            for row in lower.iter_mut() {
                let f = row[k] * inv_pivot;
                row[k] = f;
                // The iteration matrix is sparse (spool block, supply row): skip zero multipliers.
                if f != 0.0 {
                    for (x, &u) in row[k + 1..m].iter_mut().zip(row_k) {
                        *x -= f * u;
                    }
                }
            }
        }
        true
    }

    /// `sweep` of every unit vector at once, as the rows of W^-1: row i of the result is x_i
    /// of each unit vector's solution. Each column's sums are `sweep`'s, term for term in the
    /// same order, but the block's columns' chains of additions run side by side.
    fn sweep_units(&self) -> [[f64; N]; N] {
        let m = self.m;
        let mut x = [[0.0; N]; N];
        for i in 0..m {
            let mut s = [-0.0; N];
            for (l, xj) in self.lu[i][..i].iter().zip(&x[..i]) {
                for (sc, xjc) in s[..m].iter_mut().zip(&xj[..m]) {
                    *sc += l * xjc;
                }
            }
            for (c, xi) in x[i][..m].iter_mut().enumerate() {
                let unit = if self.perm[i] == c { 1.0 } else { 0.0 };
                *xi = unit - s[c];
            }
        }
        for i in (0..m).rev() {
            let mut s = [-0.0; N];
            for (u, xj) in self.lu[i][i + 1..m].iter().zip(&x[i + 1..m]) {
                for (sc, xjc) in s[..m].iter_mut().zip(&xj[..m]) {
                    *sc += u * xjc;
                }
            }
            let pivot = self.lu[i][i];
            for (xi, sc) in x[i][..m].iter_mut().zip(&s[..m]) {
                *xi = (*xi - sc) / pivot;
            }
        }
        x
    }

    /// Solves `W x = b`: a unit row's x is its b; in the live block, with the inverse, the sum
    /// over j of b_j times its column j, else the sweeps.
    pub fn solve(&self, b: &[f64; N]) -> [f64; N] {
        let m = self.m;
        let mut block = [0.0; N];
        for (bi, &l) in block[..m].iter_mut().zip(&self.live[..m]) {
            *bi = b[l];
        }
        let y = match &self.inverse_columns {
            None => self.sweep(&block),
            Some(columns) => {
                let mut y = [0.0; N];
                for (column, &bj) in columns[..m].iter().zip(&block[..m]) {
                    for (yi, &c) in y[..m].iter_mut().zip(&column[..m]) {
                        *yi += c * bj;
                    }
                }
                y
            }
        };
        let mut x = *b;
        for (&l, &yi) in self.live[..m].iter().zip(&y[..m]) {
            x[l] = yi;
        }
        x
    }

    /// Solves the live block's `W y = b` by the forward and backward sweeps of the factors.
    fn sweep(&self, b: &[f64; N]) -> [f64; N] {
        let m = self.m;
        let mut x = [0.0; N];
        for i in 0..m {
            let row = &self.lu[i];
            let s: f64 = row[..i].iter().zip(&x[..i]).map(|(l, xj)| l * xj).sum();
            x[i] = b[self.perm[i]] - s;
        }
        for i in (0..m).rev() {
            let row = &self.lu[i];
            let s: f64 = row[i + 1..m]
                .iter()
                .zip(&x[i + 1..m])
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

    /// A unit row and column (a constant state) is solved as itself, and the rest as if it
    /// were not there, bit for bit.
    #[test]
    fn a_constant_state_is_left_out_of_the_factorisation() {
        let small = [[4.0, 1.0, 0.5], [2.0, -3.0, 0.0], [0.0, 1.0, 2.0]];
        let mut big = [[0.0; 5]; 5];
        let live = [0, 2, 4];
        for (r, &i) in live.iter().enumerate() {
            for (c, &j) in live.iter().enumerate() {
                big[i][j] = small[r][c];
            }
        }
        big[1][1] = 1.0;
        big[3][3] = 1.0;
        let b = [1.0, 7.0, -2.0, 0.25, 3.0];
        for inverse in [false, true] {
            let mut lu = Lu::<5>::unfactorised();
            assert!(lu.factorise_from(|w| *w = big, inverse));
            let mut lu3 = Lu::<3>::unfactorised();
            assert!(lu3.factorise_from(|w| *w = small, inverse));
            let (x, y) = (lu.solve(&b), lu3.solve(&[b[0], b[2], b[4]]));
            assert_eq!((x[1], x[3]), (7.0, 0.25));
            for (r, &i) in live.iter().enumerate() {
                assert_eq!(x[i].to_bits(), y[r].to_bits(), "{x:?} {y:?}");
            }
        }
    }
}
