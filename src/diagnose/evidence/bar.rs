//! What a descent can still gain, by its own Gauss-Newton model at each Jacobian: the
//! reduction of the cost a full Gauss-Newton step promises. The stops follow from it.
//!
//! - **Done**: a promise below `CONVERGED_BIC` in BIC units moves no selection rule (their
//!   margins are 10 and more) and the values by far less than a standard error, so the
//!   descent ends there rather than spend more Jacobians confirming it. Ending on three
//!   promises in a row under 1 BIC unit instead (tier 2 rec07's winning pair spends 12 of
//!   its 21 Jacobians there) left the test suite's `faults_dead_time` contested without a
//!   next test to tell its two hypotheses apart.
//! - **Crawling**: `CRAWLS_THAT_END` Jacobians in a row, each gaining less than `CRAWL_SHARE`
//!   of the last one's promise, end a descent whose linear model is no guide (`Pace`).
//! - **Given up**: a fit with a bar (the score it must end below to be of any use to its caller,
//!   a selection taking the lowest BIC among those that convince) that its model says cannot
//!   get there, even granted `HOPELESS_SLACK` times the promise: its remaining iterations could
//!   only make a loser.

use super::replay::Trace;
use nalgebra::{DMatrix, DVector};

/// How much more than its linear model promises a descent is granted before it is given up:
/// the promise of one Gauss-Newton step is exact for a linear problem; in the library terms'
/// fits of tier 2 rec04 (independent recordings) the descent went on to gain at most 1.4 times
/// what its second Jacobian promised.
pub const HOPELESS_SLACK: f64 = 4.0;

/// The Jacobian (counted from 1) from which a descent may be given up: the first is taken at
/// the start, where a term at zero coefficient has no slope in its shape parameters.
pub const HOPELESS_FROM_JACOBIAN: usize = 2;

/// What a fit must end below: `ratio` times the training cost of the prediction it would
/// replace (`against`, a `fit::Prediction`), on whichever training rows it is fitted (all, or
/// a coarse fit's first ones).
#[derive(Clone, Copy)]
pub struct Bar<'p> {
    pub against: &'p Vec<Trace>,
    pub ratio: f64,
}

/// The ratio of mean squares at which a fit of `k` free values on `n` rows scores `bic`,
/// against one that scores `incumbent_bic` with `incumbent_k` (the inverse of `fit::bic`).
pub fn ratio_of_bic(bic: f64, k: usize, incumbent_bic: f64, incumbent_k: usize, n: usize) -> f64 {
    let n = n.max(1) as f64;
    ((bic - incumbent_bic - (k as f64 - incumbent_k as f64) * n.ln()) / n).exp()
}

/// A promise below this many BIC units ends a descent: a hundredth of the smallest margin a
/// selection rule reads (`compare::BIC_MARGIN`). At 0.5 a discovery of the trust suite
/// (`outside_position_seal`) chose the other of two terms 15 BIC units apart three members on,
/// and explained less: a hard fit can still find more after one small promise.
pub const CONVERGED_BIC: f64 = 0.1;

/// The share of a Jacobian's promise below which the descent's gain by the next Jacobian is a
/// crawl: the linear model is no guide there (a coordinate saturated at its bound whose column
/// still points somewhere, a curved valley), and the optimiser's steps are a sliver of it.
pub const CRAWL_SHARE: f64 = 0.01;

/// Crawls in a row that end a descent: in tier 2 rec02 of the independent recordings a stated
/// value's fit crawled 66 Jacobians (540 replays) for 1 % of its cost, and the retry from
/// inside its bounds then went lower in 4. A crawl or three in a row is common on the way to
/// an optimum (a third of that diagnosis's Jacobians); four ended no descent whose end moved a
/// verdict of either independent tier or of the test suite.
pub const CRAWLS_THAT_END: usize = 4;

/// Whether a descent crawled from one Jacobian (at `cost`, promised `promised`) to the next
/// (at `next_cost`): it gained less than `CRAWL_SHARE` of the promise (an unreadable
/// Jacobian's, infinite, says nothing).
pub fn crawled(cost: f64, promised: f64, next_cost: f64) -> bool {
    promised.is_finite() && cost - next_cost < CRAWL_SHARE * promised
}

/// How a descent goes, Jacobian by Jacobian: the cost and promise at the last one, how many in
/// a row up to it crawled (`crawled`), and whether it is done (`converged`).
#[derive(Clone, Copy, Debug)]
pub struct Pace {
    cost: f64,
    promised: f64,
    crawls: usize,
    done: bool,
}

impl Default for Pace {
    fn default() -> Self {
        Pace {
            cost: f64::INFINITY,
            promised: 0.0,
            crawls: 0,
            done: false,
        }
    }
}

impl Pace {
    /// The pace once a Jacobian at `cost` over `n` residuals promised `promised`.
    pub fn next(self, cost: f64, promised: f64, n: usize) -> Pace {
        let crawled = crawled(self.cost, self.promised, cost);
        Pace {
            cost,
            promised,
            crawls: if crawled { self.crawls + 1 } else { 0 },
            done: converged(cost, promised, n),
        }
    }

    /// Whether the descent ends at this Jacobian: done or crawling.
    pub fn ends(&self) -> bool {
        self.done || self.crawls >= CRAWLS_THAT_END
    }
}

/// A promise in BIC units: `n` ln of the mean square it would take off.
fn promise_in_bic(cost: f64, promised: f64, n: usize) -> f64 {
    n as f64 * (cost / (cost - promised).max(1e-300)).ln()
}

/// Whether a descent at `cost` over `n` residuals, promised `promised`, cannot reach
/// `ceiling`: its cost less `HOPELESS_SLACK` times the promise is still above it.
pub fn out_of_reach(ceiling: f64, cost: f64, promised: f64) -> bool {
    cost - HOPELESS_SLACK * promised > ceiling
}

/// Whether a descent at `cost` over `n` residuals, promised `promised`, is done: the promise in
/// BIC units (`n` ln of the mean square) is below `CONVERGED_BIC`.
pub fn converged(cost: f64, promised: f64, n: usize) -> bool {
    promise_in_bic(cost, promised, n) < CONVERGED_BIC
}

/// The reduction of the cost `|r|^2` a full Gauss-Newton step promises: `|P r|^2`, `P` the
/// projection onto the span of `j`'s columns (from the normal equations, lightly regularised
/// so that a column without slope does not make them singular). Infinite when they cannot be
/// solved, so that nothing is given up on a Jacobian that cannot be read.
pub fn promised_reduction(j: &DMatrix<f64>, r: &DVector<f64>) -> f64 {
    let mut a = j.tr_mul(j);
    let g = j.tr_mul(r);
    let ridge = 1e-12 * (0..a.nrows()).map(|i| a[(i, i)]).fold(0.0, f64::max);
    for i in 0..a.nrows() {
        a[(i, i)] += ridge.max(1e-300);
    }
    match a.cholesky() {
        Some(c) => {
            let reduction = g.dot(&c.solve(&g));
            if reduction.is_finite() {
                reduction
            } else {
                f64::INFINITY
            }
        }
        None => f64::INFINITY,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn a_linear_problem_is_promised_its_exact_reduction() {
        // r(x) = A x - b at x = 0: the least-squares remainder is what the promise leaves.
        let a = DMatrix::from_row_slice(4, 2, &[1.0, 0.0, 0.0, 1.0, 1.0, 1.0, 2.0, -1.0]);
        let b = DVector::from_vec(vec![1.0, 2.0, 2.5, 0.5]);
        let r = -&b;
        let x = a.clone().svd(true, true).solve(&b, 1e-12).unwrap();
        let remainder = (&a * x - &b).norm_squared();
        let promised = promised_reduction(&a, &r);
        assert!((r.norm_squared() - promised - remainder).abs() < 1e-9);
    }

    #[test]
    fn a_bar_is_out_of_reach_only_beyond_the_slack() {
        let j = DMatrix::from_column_slice(2, 1, &[1.0, 0.0]);
        let r = DVector::from_vec(vec![1.0, 3.0]);
        let (cost, promised) = (r.norm_squared(), promised_reduction(&j, &r));
        // cost 10, promised 1: reachable down to 10 - 4 = 6.
        assert!(cost == 10.0 && (promised - 1.0).abs() < 1e-9);
        assert!(out_of_reach(5.9, cost, promised));
        assert!(!out_of_reach(6.1, cost, promised));
    }

    #[test]
    fn the_ratio_of_a_bic_inverts_it() {
        let n = 1000usize;
        let bic = |ms: f64, k: usize| n as f64 * ms.ln() + k as f64 * (n as f64).ln();
        let r = ratio_of_bic(bic(0.6, 5), 5, bic(0.8, 3), 3, n);
        assert!((r - 0.75).abs() < 1e-12);
    }

    #[test]
    fn a_promise_under_a_tenth_of_a_bic_unit_is_done() {
        // 1000 residuals at a mean square of 2: a tenth of a BIC unit is a cost drop of 0.2.
        assert!(converged(2000.0, 0.19, 1000));
        assert!(!converged(2000.0, 0.21, 1000));
    }

    #[test]
    fn a_gain_under_a_hundredth_of_the_promise_is_a_crawl() {
        assert!(crawled(1000.0, 500.0, 995.1));
        assert!(!crawled(1000.0, 500.0, 994.9));
        assert!(!crawled(1000.0, f64::INFINITY, 1000.0));
    }

    #[test]
    fn a_descent_ends_on_its_pace() {
        let n = 1000;
        let run = |steps: &[(f64, f64)]| {
            let mut pace = Pace::default();
            steps
                .iter()
                .map(|&(cost, promised)| {
                    pace = pace.next(cost, promised, n);
                    pace.ends()
                })
                .collect::<Vec<bool>>()
        };
        // Crawling: a hundredth of a large promise gained, four times in a row.
        let crawl: Vec<(f64, f64)> = (0..5).map(|i| (3000.0 - i as f64, 900.0)).collect();
        assert_eq!(run(&crawl), [false, false, false, false, true]);
        // Promises of half a BIC unit (a cost drop of 1.5 at a mean square of 3), gained: on.
        let settling = [(3000.0, 1.5), (2999.0, 1.5), (2998.0, 1.5)];
        assert_eq!(run(&settling), [false, false, false]);
        // Getting somewhere: neither.
        let going = [(3000.0, 900.0), (2500.0, 600.0), (2100.0, 300.0)];
        assert_eq!(run(&going), [false, false, false]);
        // Done at once below a tenth of a BIC unit.
        assert_eq!(run(&[(3000.0, 0.2)]), [true]);
    }

    #[test]
    fn an_unreadable_jacobian_gives_nothing_up() {
        let j = DMatrix::from_element(2, 1, f64::NAN);
        let r = DVector::from_vec(vec![1.0, 3.0]);
        let promised = promised_reduction(&j, &r);
        assert!(!out_of_reach(0.0, r.norm_squared(), promised));
        assert!(!converged(r.norm_squared(), promised, 2));
    }
}
