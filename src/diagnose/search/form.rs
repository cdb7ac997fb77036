//! The friction's form. Model.md's friction is a Stribeck curve through a tanh: a rigid contact.
//! A seal's contact deflects before it slides (LuGre bristles, `model::rod`), which shows at
//! every reversal as a pre-sliding spring and damper. The single friction effect is refitted on
//! bristles when its Stribeck form is the best single effect and leaves a residual (friction
//! beside a larger effect keeps the rigid form: its form matters less than the larger effect,
//! and a trial costs a fit of four parameters); the bristles are kept when they convince
//! over the Stribeck form by the rule every added part meets (`compare::Comparison`), and then
//! every structure with friction is fitted on bristles, started at the values found here. Two
//! more parameters are paid for only where the data asks for them: a closed loop that reaches
//! the noise with either form keeps the rigid one. A trial that cannot reach the bar of
//! convincing (`compare::bar_over` the Stribeck fit) is given up at its second Jacobian: it
//! could only be rejected, and on bristles each replay costs more (tier 2 rec07 of the
//! independent recordings: 20 s of a 70 s diagnosis, alone on one core).

use crate::diagnose::evidence::compare::{self, Comparison};
use crate::diagnose::evidence::fit::{fit_below, Dataset, Fitted};
use crate::diagnose::evidence::hypothesis::Hypothesis;
use crate::effects::Effect;
use crate::model::param;
use crate::recording::Recording;

/// The pre-sliding travels at the Coulomb level (m) and micro-dampings (N s/m) the bristle fit
/// starts from: a stiff and a soft seal.
const STARTS: [(f64, f64); 3] = [(0.2e-3, 500.0), (0.6e-3, 1000.0), (1.5e-3, 3000.0)];

/// `recs` with their stated friction on bristles of `compliance` (m/N) and `damping` (N s/m).
/// Without friction (the nominal model) the bristles change nothing.
pub fn on_bristles(recs: &[Recording], compliance: f64, damping: f64) -> Option<Vec<Recording>> {
    recs.iter()
        .map(|r| {
            let mut r = r.clone();
            r.params
                .set(param::FRICTION_BRISTLE_COMPLIANCE, compliance)
                .ok()?;
            r.params
                .set(param::FRICTION_BRISTLE_DAMPING, damping)
                .ok()?;
            Some(r)
        })
        .collect()
}

/// The single friction fitted on bristles, and the recordings on them when the bristles
/// convince over the Stribeck form (None: the Stribeck form is kept).
pub struct BristleTrial {
    pub fit: Fitted,
    pub recs: Option<Vec<Recording>>,
}

/// The trial of bristles for the Stribeck friction of `singles` (sorted best first), when it
/// is worth one (module doc).
pub fn bristle_friction(
    recs: &[Recording],
    data: &Dataset,
    singles: &[Fitted],
) -> Option<BristleTrial> {
    let h = Hypothesis::Effects(vec![Effect::CoulombFriction]);
    let stribeck = singles.first().filter(|f| f.hypothesis == h)?;
    let stated = &recs.first()?.params;
    if crate::effects::on_bristles(stated)
        || stribeck.at_absent_bound()
        || !compare::leaves_residual(stribeck)
    {
        return None;
    }
    let coulomb_n = stribeck.value_of(param::FRICTION_COULOMB)?;
    let start = |travel: f64, damping: f64| {
        let mut v = stribeck.values[..2].to_vec();
        v.extend([travel / coulomb_n, damping]);
        v.extend(&stribeck.values[2..]);
        v
    };
    let starts: Vec<Vec<f64>> = STARTS.iter().map(|&(x, d)| start(x, d)).collect();
    let (travel, damping) = STARTS[1];
    let trial = on_bristles(recs, travel / coulomb_n, damping)?;
    let on_trial = data.of_same(&trial);
    let bar = compare::bar_over(stribeck, on_trial.free(&h).len(), f64::INFINITY);
    let fit = fit_below(&on_trial, &h, &starts, Some(bar))?;
    if !Comparison::of(data, &fit, stribeck).convincing() {
        return Some(BristleTrial { fit, recs: None });
    }
    let compliance = fit.value_of(param::FRICTION_BRISTLE_COMPLIANCE)?;
    let damping = fit.value_of(param::FRICTION_BRISTLE_DAMPING)?;
    let recs = on_bristles(recs, compliance, damping);
    Some(BristleTrial { fit, recs })
}
