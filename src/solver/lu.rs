//! LU factorisation with partial pivoting of a small fixed-size matrix, stored row-major on the
//! stack. nalgebra's generic LU and triangular solves took half of the integrator's time on the
//! 7 x 7 iteration matrix (perf, default regular sea); this straight loop does the same
//! arithmetic without the generic bookkeeping.

/// `W = LU` of a square `N x N` matrix, with the row permutation.
#[derive(Clone, Debug)]
pub struct Lu<const N: usize> {
    lu: [[f64; N]; N],
    perm: [usize; N],
}

impl<const N: usize> Lu<N> {
    /// Factorises `a`; `None` when a pivot is zero or not finite.
    pub fn new(mut a: [[f64; N]; N]) -> Option<Self> {
        let mut perm = [0; N];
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
                return None;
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
        Some(Lu { lu: a, perm })
    }

    /// Solves `W x = b`.
    pub fn solve(&self, b: &[f64; N]) -> [f64; N] {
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
        let x = Lu::new(a).unwrap().solve(&[b[0], b[1], b[2]]);
        for i in 0..3 {
            assert!((x[i] - x_true[i]).abs() < 1e-14);
        }
        assert!(Lu::new([[1.0, 2.0], [2.0, 4.0]]).is_none());
    }
}
