//! What a synthetic recording is made of: the test (excitation or a played input file), the
//! hidden truth, the sensors and the faults of the data acquisition.

use super::input::InputSignal;
use super::physics::Hidden;
use super::truth::apply_truth;
use crate::effects::Effect;
use crate::model::params::param;
use crate::model::Parameters;

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Excitation {
    /// Open loop: voltage pulses +a, 0, -a, 0 of random height.
    OpenSteps,
    /// Open loop: a +-5 V triangle, 2 s period.
    OpenTriangle,
    /// Open loop: small commands around centre (+-1 V triangle and +-0.6 V pulses).
    OpenCentre,
    /// Closed loop: reference steps to random levels.
    ClosedSteps,
    /// Closed loop: a four-tone multisine reference.
    ClosedMultisine,
}

impl Excitation {
    pub fn name(self) -> &'static str {
        match self {
            Excitation::OpenSteps => "open_steps",
            Excitation::OpenTriangle => "open_triangle",
            Excitation::OpenCentre => "open_centre",
            Excitation::ClosedSteps => "closed_steps",
            Excitation::ClosedMultisine => "closed_multisine",
        }
    }

    pub(super) fn closed(self) -> bool {
        matches!(self, Excitation::ClosedSteps | Excitation::ClosedMultisine)
    }
}

#[derive(Clone, Debug)]
pub struct Spec {
    pub name: String,
    /// The hidden effects of the vocabulary, most important first (none, one, two or three).
    pub effects: Vec<Effect>,
    /// Hidden physics outside the vocabulary.
    pub hidden: Vec<Hidden>,
    /// 0 or 1: the smaller or the larger magnitude of the effects.
    pub magnitude: usize,
    pub excitation: Excitation,
    /// 0 or 1: quiet or noisy sensors.
    pub noise: usize,
    pub duration_s: f64,
    pub sample_rate_hz: f64,
    pub seed: u64,
    /// Whether the sidecar declares the viscous friction uncertain (and the rig's differs).
    pub uncertain_viscous: bool,
    /// Data-acquisition faults written into the recording.
    pub faults: Faults,
    /// A stated value the sidecar gets wrong: (parameter index, value written in the sidecar).
    pub wrong_stated: Option<(usize, f64)>,
    /// The rig's own geometry and load where it is not the paper's (a differential cylinder, an
    /// inclined load): true, and stated in the sidecar unless `wrong_stated` says otherwise.
    pub rig: Vec<(usize, f64)>,
    /// Record the position only (no pressure channels).
    pub position_only: bool,
    /// Play these inputs instead of the excitation (a next_test.csv).
    pub input: Option<InputSignal>,
    /// Seconds the rig ran before the log starts, as a lab's logger started mid-run: 0 = the log
    /// starts with the run and the sidecar states the initial values; more = the rod is in
    /// motion at the first row and the sidecar states none (the log cannot know them).
    pub lead_in_s: f64,
    /// Values the sidecar states at the model's default and declares uncertain over a range,
    /// while the rig has its own (a leakage that grows, an oil that warms across a test day).
    pub declared: Vec<Declared>,
}

/// A value a rig's file declares uncertain: the rig's true value and the declared range.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Declared {
    pub index: usize,
    pub truth: f64,
    pub range: [f64; 2],
}

/// The faults of a data acquisition (spec: never to be named as effects).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Faults {
    /// Outlier spikes per channel, 30-100 noise standard deviations, at random rows.
    pub spikes: usize,
    /// Empty cells: this many random single cells plus one stretch of 0.3 s in every channel.
    pub dropouts: usize,
    /// Sample times jittered uniformly by up to +-this many seconds.
    pub jitter_s: f64,
}

impl Spec {
    /// A 8 s open-loop step recording without effect, faults or mistakes, to build on.
    pub fn plain() -> Spec {
        Spec {
            name: "plain".into(),
            effects: vec![],
            hidden: vec![],
            magnitude: 0,
            excitation: Excitation::OpenSteps,
            noise: 0,
            duration_s: 8.0,
            sample_rate_hz: 500.0,
            seed: 1,
            uncertain_viscous: false,
            faults: Faults::default(),
            wrong_stated: None,
            rig: vec![],
            position_only: false,
            input: None,
            lead_in_s: 0.0,
            declared: vec![],
        }
    }

    pub(super) fn closed(&self) -> bool {
        match &self.input {
            Some(i) => i.closed_loop,
            None => self.excitation.closed(),
        }
    }

    /// Whether its truth holds physics outside the diagnosis's vocabulary.
    pub fn outside_vocabulary(&self) -> bool {
        !self.hidden.is_empty()
    }

    /// The same rig and hidden truth playing `input` instead (the next test of a diagnosis).
    /// `round` counts the tests played after the first recording (its noise is drawn anew).
    pub fn playing(&self, name: &str, input: InputSignal, round: u64) -> Spec {
        Spec {
            name: name.to_string(),
            duration_s: input.duration(),
            seed: self.seed + 5000 * round,
            faults: Faults::default(),
            input: Some(input),
            // A next test is played on purpose, from rest, and logged from its start.
            lead_in_s: 0.0,
            ..self.clone()
        }
    }

    /// The values the recording's truth was generated with (effect parameter, value).
    pub fn truths(&self) -> Vec<(usize, f64)> {
        let mut p = Parameters::default();
        let mut out = vec![];
        for e in &self.effects {
            match apply_truth(*e, self.magnitude, &mut p) {
                Some(l) => out.push((param::FRICTION_COULOMB, l.coulomb)),
                None => out.push((e.parameters()[0].index, p.get(e.parameters()[0].index))),
            }
        }
        out
    }
}
