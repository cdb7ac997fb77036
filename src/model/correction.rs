//! Correction terms: generic additions to the balance equations, off by default, that a
//! diagnosis adds when the missing physics is in no vocabulary (docs/diagnosis.md, "Beyond the
//! vocabulary"). Each balance has `SLOTS` slots; a slot holds a form of the library below, a
//! coefficient in the balance's unit, and (periodic forms) a frequency and a phase:
//!
//! ```text
//! spool:   dw_v/dt += omega_n^2 k_s c phi        c in V: the command the valve acts as if it got
//! flow_a:  dp_A/dt += beta_e(p_A) / V_A c phi    c in m3/s: flow into chamber A
//! flow_b:  dp_B/dt += beta_e(p_B) / V_B c phi    c in m3/s: flow into chamber B
//! force:   m dv/dt += c phi                      c in N: force on the rod, + pushes to +y
//! supply:  p_S     += c phi                      c in Pa: the pressure at the valve's P port
//! ```
//!
//! A form phi is dimensionless: a shape of one model variable over its reference scale
//! (`Scales`), that shape times the sign of a velocity (friction-like terms), a constant, a
//! drift over `DRIFT_S`, a sinusoid, either of the first two times the drift (a coefficient
//! that grows in time, as when the oil or a coil warms), or a variable's excess beyond a knee
//! (a saturation of a value or a rate: with the coefficient against it, a limit), or a form with
//! memory: a variable's deflection through a play of a given width (a hysteresis loop, a load
//! behind a clearance), or its rate while inside that play (what a load behind the clearance
//! does not feel).
//! Time-dependent forms use the time of the last controller sample, and the play's memory moves
//! at controller samples only, so that every interface sees the same right-hand side
//! (docs/fmu.md).

use super::chamber::piston_areas;
use super::orifice::Orifices;
use super::params::{param, ModelError, Parameters};
use super::state;
use super::N_STATES;
use super::{Drive, State};

/// Slots per balance.
pub const SLOTS: usize = 2;
/// Every slot of every balance: the length of the play memory (`Memory`).
pub const ALL_SLOTS: usize = 5 * SLOTS;
/// Where each slot's play stands, over its variable's scale (unused by forms without memory):
/// a discrete state, moved at controller samples (`Corrections::advance_memory`).
pub type Memory = [f64; ALL_SLOTS];
/// The time over which a drift term changes by its coefficient, s.
pub const DRIFT_S: f64 = 10.0;
/// Velocity scale of the rod, m/s (about half what the valve can deliver).
pub const VELOCITY_REF: f64 = 0.1;
/// Smoothing of a shape at zero, in reference units.
const SMOOTH: f64 = 1e-3;
/// Width of the sign of a variable, in reference units (0.1 % of its scale: 0.5 mm/s of spool
/// velocity, 0.1 bar, 0.25 mm of rod travel).
const SIGN_WIDTH: f64 = 1e-3;

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Balance {
    Spool,
    FlowA,
    FlowB,
    Force,
    Supply,
}

pub const BALANCES: [Balance; 5] = [
    Balance::Spool,
    Balance::FlowA,
    Balance::FlowB,
    Balance::Force,
    Balance::Supply,
];

impl Balance {
    /// The name in reports and in the `correction.*` parameters (measurement.md, "Version 3").
    pub fn name(self) -> &'static str {
        match self {
            Balance::Spool => "spool",
            Balance::FlowA => "flow_a",
            Balance::FlowB => "flow_b",
            Balance::Force => "force",
            Balance::Supply => "supply",
        }
    }

    pub fn unit(self) -> &'static str {
        match self {
            Balance::Spool => "V",
            Balance::FlowA | Balance::FlowB => "m3/s",
            Balance::Force => "N",
            Balance::Supply => "Pa",
        }
    }

    fn index(self) -> usize {
        self as usize
    }

    /// The most this rig can do in the balance, in its unit: the command limit (spool), the
    /// fully open valve's edge at supply pressure (flows), the supply pressure on the larger
    /// piston area (force) and the supply pressure itself (supply). A correction term larger
    /// than that asks more of the equation than the hardware holds, so it bounds the fit.
    pub fn rig_limit(self, p: &Parameters) -> f64 {
        let p_s = p.get(param::SUPPLY_PRESSURE);
        match self {
            Balance::Spool => p.get(param::VALVE_COMMAND_LIMIT),
            Balance::FlowA | Balance::FlowB => {
                let dp = p_s - p.get(param::SUPPLY_TANK_PRESSURE);
                Orifices::new(p).full_open_flow(p.get(param::VALVE_MAX_STROKE), dp)
            }
            Balance::Force => {
                let (a_a, a_b) = piston_areas(p);
                p_s * a_a.max(a_b)
            }
            Balance::Supply => p_s,
        }
    }

    /// The index of `correction.<balance>_<slot>_form`; the coefficient, frequency and phase
    /// follow it (the model description lists them in this order).
    pub fn slot_parameter(self, slot: usize) -> usize {
        param::CORRECTION_SPOOL_1_FORM + 4 * (SLOTS * self.index() + slot)
    }
}

/// A model variable a form is built from.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Var {
    SpoolPosition,
    SpoolVelocity,
    Command,
    PressureA,
    PressureB,
    LoadPressure,
    SupplyPressure,
    Position,
    Velocity,
}

pub const VARS: [Var; 9] = [
    Var::SpoolPosition,
    Var::SpoolVelocity,
    Var::Command,
    Var::PressureA,
    Var::PressureB,
    Var::LoadPressure,
    Var::SupplyPressure,
    Var::Position,
    Var::Velocity,
];

impl Var {
    /// The variable that is this one's rate, where a state is: the rod's and the spool's
    /// velocities (a `Slack` form needs one).
    pub fn rate(self) -> Option<Var> {
        match self {
            Var::Position => Some(Var::Velocity),
            Var::SpoolPosition => Some(Var::SpoolVelocity),
            _ => None,
        }
    }

    /// The variable over its reference scale, as the docs write it.
    pub fn symbol(self) -> &'static str {
        match self {
            Var::SpoolPosition => "x_v / x_max (spool position over valve.max_stroke)",
            Var::SpoolVelocity => "w_v / (omega_n x_max) (spool velocity)",
            Var::Command => "u / u_max (valve command over valve.command_limit)",
            Var::PressureA => "p_A / p_S0 (chamber A over supply.pressure)",
            Var::PressureB => "p_B / p_S0 (chamber B)",
            Var::LoadPressure => "(p_B - p_A) / p_S0 (load pressure)",
            Var::SupplyPressure => "p_S / p_S0 (supply line)",
            Var::Position => "y / (L/2) (rod position over half the stroke)",
            Var::Velocity => "v / (0.1 m/s) (rod velocity)",
        }
    }
}

/// How a variable enters: its value, magnitude, signed square or root, sign, or one side.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Shape {
    Linear,
    Abs,
    SignedSquare,
    SignedRoot,
    Sign,
    PositivePart,
    NegativePart,
}

pub const SHAPES: [Shape; 7] = [
    Shape::Linear,
    Shape::Abs,
    Shape::SignedSquare,
    Shape::SignedRoot,
    Shape::Sign,
    Shape::PositivePart,
    Shape::NegativePart,
];

/// The velocity whose sign a friction-like form takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Rate {
    Velocity,
    SpoolVelocity,
}

pub const RATES: [Rate; 2] = [Rate::Velocity, Rate::SpoolVelocity];

#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub enum Form {
    Constant,
    /// t / DRIFT_S.
    Drift,
    /// sin(2 pi f t + phase).
    Periodic,
    Unary(Var, Shape),
    /// shape(var) times the sign of the rate.
    Signed(Var, Shape, Rate),
    /// shape(var), times the sign of the rate where one is given, times t / DRIFT_S.
    Drifting(Var, Shape, Option<Rate>),
    /// sign(z) max(|z| - knee, 0) of z = var over its scale, the knee in hundredths of the scale.
    Beyond(Var, u8),
    /// The deflection through a play (backlash) of this width, in thousandths of var's scale:
    /// d = clamp((z - m) / r, -1, 1) with r half the width and m where the play stands (it
    /// follows z once z pushes against either side). A hysteresis loop of that width.
    Play(Var, u8),
    /// The rate of var while inside its play, (dz/dt over its scale) (1 - |d|^8): what a load
    /// behind the clearance misses of the rod's motion (only the rod position has a rate state).
    Slack(Var, u8),
}

impl Form {
    /// The integer of `correction.*_form`: 1 constant, 2 drift, 3 periodic, 100 + 10 var + shape,
    /// 1000 + 100 rate + 10 var + shape, 3000 + 100 var + knee (in hundredths, 1 to 99), and
    /// `DRIFTING` + the code of the form that drifts (0 is off).
    pub fn code(self) -> i64 {
        let pos = |v: Var| VARS.iter().position(|&x| x == v).unwrap_or(0) as i64;
        let sh = |s: Shape| SHAPES.iter().position(|&x| x == s).unwrap_or(0) as i64;
        match self {
            Form::Constant => 1,
            Form::Drift => 2,
            Form::Periodic => 3,
            Form::Unary(v, s) => 100 + 10 * pos(v) + sh(s),
            Form::Signed(v, s, r) => {
                let r = RATES.iter().position(|&x| x == r).unwrap_or(0) as i64;
                1000 + 100 * r + 10 * pos(v) + sh(s)
            }
            Form::Drifting(..) => DRIFTING + self.steady().code(),
            Form::Beyond(v, knee) => 3000 + 100 * pos(v) + i64::from(knee),
            Form::Play(v, w) => PLAY + 100 * pos(v) + i64::from(w),
            Form::Slack(v, w) => SLACK + 100 * pos(v) + i64::from(w),
        }
    }

    pub fn from_code(code: i64) -> Option<Form> {
        let var = |i: i64| VARS.get(usize::try_from(i).ok()?).copied();
        let shape = |i: i64| SHAPES.get(usize::try_from(i).ok()?).copied();
        match code {
            1 => Some(Form::Constant),
            2 => Some(Form::Drift),
            3 => Some(Form::Periodic),
            100..=199 => Some(Form::Unary(var((code - 100) / 10)?, shape(code % 10)?)),
            1000..=1199 => {
                let rate = RATES
                    .get(usize::try_from((code - 1000) / 100).ok()?)
                    .copied()?;
                Some(Form::Signed(
                    var((code % 100) / 10)?,
                    shape(code % 10)?,
                    rate,
                ))
            }
            3000..=3999 if (1..=99).contains(&(code % 100)) => Some(Form::Beyond(
                var((code - 3000) / 100)?,
                u8::try_from(code % 100).ok()?,
            )),
            c if (PLAY..SLACK + 1000).contains(&c) && (1..=99).contains(&(code % 100)) => {
                let v = var((c % 1000) / 100)?;
                let w = u8::try_from(code % 100).ok()?;
                match c / 1000 * 1000 {
                    PLAY => Some(Form::Play(v, w)),
                    _ if v.rate().is_some() => Some(Form::Slack(v, w)),
                    _ => None,
                }
            }
            c if c > DRIFTING && c < PLAY => match Form::from_code(c - DRIFTING)? {
                Form::Unary(v, s) => Some(Form::Drifting(v, s, None)),
                Form::Signed(v, s, r) => Some(Form::Drifting(v, s, Some(r))),
                _ => None,
            },
            _ => None,
        }
    }

    pub fn depends_on_time(self) -> bool {
        matches!(self, Form::Drift | Form::Periodic | Form::Drifting(..))
    }

    /// The same form with its coefficient growing as t / DRIFT_S, where it has one.
    pub fn drifting(self) -> Option<Form> {
        match self {
            Form::Unary(v, s) => Some(Form::Drifting(v, s, None)),
            Form::Signed(v, s, r) => Some(Form::Drifting(v, s, Some(r))),
            _ => None,
        }
    }

    /// The form a drifting one is the growing twin of (any other form: itself).
    pub fn steady(self) -> Form {
        match self {
            Form::Drifting(v, s, None) => Form::Unary(v, s),
            Form::Drifting(v, s, Some(r)) => Form::Signed(v, s, r),
            f => f,
        }
    }

    /// For a form with memory: the variable its play is on, and half the play's width over
    /// that variable's scale.
    pub fn play(self) -> Option<(Var, f64)> {
        match self {
            Form::Play(v, w) | Form::Slack(v, w) => Some((v, f64::from(w) / 2000.0)),
            _ => None,
        }
    }

    /// A saturation's knee over the variable's scale.
    pub fn knee(self) -> Option<f64> {
        match self {
            Form::Beyond(_, k) => Some(f64::from(k) / 100.0),
            _ => None,
        }
    }
}

/// What a drifting form adds to the code of the form that drifts.
const DRIFTING: i64 = 4000;
/// The codes of a play's deflection and of the rate inside it: + 100 var + width.
const PLAY: i64 = 6000;
const SLACK: i64 = 7000;

/// The reference scale of each variable and the smoothing of the signs, from the parameters.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Scales {
    pub spool_m: f64,
    pub spool_velocity_m_s: f64,
    pub command_v: f64,
    pub pressure_pa: f64,
    pub position_m: f64,
    pub velocity_m_s: f64,
    pub velocity_smoothing_m_s: f64,
}

impl Scales {
    pub fn new(p: &Parameters) -> Self {
        let stroke = p.get(param::VALVE_MAX_STROKE);
        Scales {
            spool_m: stroke,
            spool_velocity_m_s: stroke * p.get(param::VALVE_OMEGA_N),
            command_v: p.get(param::VALVE_COMMAND_LIMIT),
            pressure_pa: p.get(param::SUPPLY_PRESSURE),
            position_m: p.get(param::CYLINDER_STROKE) / 2.0,
            velocity_m_s: VELOCITY_REF,
            velocity_smoothing_m_s: p.get(param::FRICTION_SMOOTHING_VELOCITY),
        }
    }

    /// The reference scale of `v`, in its unit.
    pub fn of(&self, v: Var) -> f64 {
        match v {
            Var::SpoolPosition => self.spool_m,
            Var::SpoolVelocity => self.spool_velocity_m_s,
            Var::Command => self.command_v,
            Var::PressureA | Var::PressureB | Var::LoadPressure | Var::SupplyPressure => {
                self.pressure_pa
            }
            Var::Position => self.position_m,
            Var::Velocity => self.velocity_m_s,
        }
    }
}

/// A variable over its scale, and the gradient of that over the states.
fn variable(v: Var, x: &State, command_v: f64, sc: &Scales) -> (f64, State) {
    use state::*;
    let mut g = [0.0; N_STATES];
    let s = sc.of(v);
    let one = |g: &mut State, i: usize, sign: f64| g[i] = sign / s;
    let value = match v {
        Var::SpoolPosition => {
            one(&mut g, SPOOL_POSITION, 1.0);
            x[SPOOL_POSITION]
        }
        Var::SpoolVelocity => {
            one(&mut g, SPOOL_VELOCITY, 1.0);
            x[SPOOL_VELOCITY]
        }
        Var::Command => command_v,
        Var::PressureA => {
            one(&mut g, PRESSURE_A, 1.0);
            x[PRESSURE_A]
        }
        Var::PressureB => {
            one(&mut g, PRESSURE_B, 1.0);
            x[PRESSURE_B]
        }
        Var::LoadPressure => {
            one(&mut g, PRESSURE_B, 1.0);
            one(&mut g, PRESSURE_A, -1.0);
            x[PRESSURE_B] - x[PRESSURE_A]
        }
        Var::SupplyPressure => {
            one(&mut g, SUPPLY_PRESSURE, 1.0);
            x[SUPPLY_PRESSURE]
        }
        Var::Position => {
            one(&mut g, POSITION, 1.0);
            x[POSITION]
        }
        Var::Velocity => {
            one(&mut g, VELOCITY, 1.0);
            x[VELOCITY]
        }
    };
    (value / s, g)
}

impl Shape {
    /// The shape of z, as the docs write it.
    pub fn formula(self) -> &'static str {
        match self {
            Shape::Linear => "z",
            Shape::Abs => "|z|",
            Shape::SignedSquare => "z |z|",
            Shape::SignedRoot => "sign(z) sqrt|z|",
            Shape::Sign => "sign(z) (tanh over 0.001)",
            Shape::PositivePart => "max(z, 0)",
            Shape::NegativePart => "min(z, 0)",
        }
    }

    /// The shape at `s` and its slope.
    pub fn at(self, s: f64) -> (f64, f64) {
        let d = SMOOTH;
        match self {
            Shape::Linear => (s, 1.0),
            Shape::Abs => {
                let r = (s * s + d * d).sqrt();
                (r, s / r)
            }
            Shape::SignedSquare => (s * s.abs(), 2.0 * s.abs()),
            Shape::SignedRoot => {
                // s / (s^2 + d^2)^(1/4): sign(s) sqrt|s| away from 0, linear through it.
                let q = (s * s + d * d).powf(0.25);
                (s / q, (0.5 * s * s + d * d) / (q * q * q * q * q))
            }
            Shape::Sign => {
                let t = (s / SIGN_WIDTH).tanh();
                (t, (1.0 - t * t) / SIGN_WIDTH)
            }
            Shape::PositivePart => {
                let r = (s * s + d * d).sqrt();
                (0.5 * (s + r), 0.5 * (1.0 + s / r))
            }
            Shape::NegativePart => {
                let r = (s * s + d * d).sqrt();
                (0.5 * (s - r), 0.5 * (1.0 - s / r))
            }
        }
    }
}

/// The sign of a rate (tanh, as the friction law has it) and its gradient over the states.
fn sign_of(rate: Rate, x: &State, sc: &Scales) -> (f64, State) {
    let (i, eps) = match rate {
        Rate::Velocity => (state::VELOCITY, sc.velocity_smoothing_m_s),
        Rate::SpoolVelocity => (state::SPOOL_VELOCITY, SIGN_WIDTH * sc.spool_velocity_m_s),
    };
    let t = (x[i] / eps).tanh();
    let mut g = [0.0; N_STATES];
    g[i] = (1.0 - t * t) / eps;
    (t, g)
}

/// The state that is `v`'s rate (`Var::rate`), and that rate's scale.
fn rate_of(v: Var, sc: &Scales) -> Option<(usize, f64)> {
    let rate = v.rate()?;
    let i = match rate {
        Var::SpoolVelocity => state::SPOOL_VELOCITY,
        _ => state::VELOCITY,
    };
    Some((i, sc.of(rate)))
}

/// A play's deflection at z standing at m (both over their scale), radius r, and its slope dz.
fn deflection(z: f64, m: f64, r: f64) -> (f64, f64) {
    let d = (z - m) / r;
    if d.abs() < 1.0 {
        (d, 1.0 / r)
    } else {
        (d.signum(), 0.0)
    }
}

/// One active correction term.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Term {
    pub balance: Balance,
    pub form: Form,
    pub coefficient: f64,
    pub frequency_hz: f64,
    pub phase_rad: f64,
    /// Its slot over all balances: where its play's memory is kept (`Memory`).
    pub slot: usize,
}

impl Term {
    /// phi at state `x` under `drive` (its command, sample time and play memory), and its
    /// gradient over the states.
    pub fn form_value(&self, x: &State, drive: &Drive, sc: &Scales) -> (f64, State) {
        let zero = [0.0; N_STATES];
        let (command_v, t_s) = (drive.command_v, drive.time_s);
        match self.form {
            Form::Constant => (1.0, zero),
            Form::Drift => (t_s / DRIFT_S, zero),
            Form::Periodic => (
                (2.0 * std::f64::consts::PI * self.frequency_hz * t_s + self.phase_rad).sin(),
                zero,
            ),
            Form::Unary(v, s) => {
                let (z, gz) = variable(v, x, command_v, sc);
                let (f, df) = s.at(z);
                (f, gz.map(|g| g * df))
            }
            Form::Signed(v, s, r) => {
                let (z, gz) = variable(v, x, command_v, sc);
                let (f, df) = s.at(z);
                let (t, gt) = sign_of(r, x, sc);
                let g = std::array::from_fn(|i| df * gz[i] * t + f * gt[i]);
                (f * t, g)
            }
            Form::Drifting(..) => {
                let steady = Term {
                    form: self.form.steady(),
                    ..*self
                };
                let (f, g) = steady.form_value(x, drive, sc);
                let k = t_s / DRIFT_S;
                (f * k, g.map(|gi| gi * k))
            }
            Form::Beyond(v, knee) => {
                let (z, gz) = variable(v, x, command_v, sc);
                let k = f64::from(knee) / 100.0;
                let (above, da) = Shape::PositivePart.at(z - k);
                let (below, db) = Shape::NegativePart.at(z + k);
                (above + below, gz.map(|g| g * (da + db)))
            }
            Form::Play(..) | Form::Slack(..) => self.through_play(x, drive, sc),
        }
    }

    /// A play's deflection (`Form::Play`) or the rate inside it (`Form::Slack`).
    fn through_play(&self, x: &State, drive: &Drive, sc: &Scales) -> (f64, State) {
        let Some((v, r)) = self.form.play() else {
            return (0.0, [0.0; N_STATES]);
        };
        let (z, gz) = variable(v, x, drive.command_v, sc);
        let (d, dd) = deflection(z, drive.memory[self.slot], r);
        if let Form::Play(..) = self.form {
            return (d, gz.map(|g| g * dd));
        }
        let Some((i, scale)) = rate_of(v, sc) else {
            return (0.0, [0.0; N_STATES]);
        };
        // Engaged as |d| reaches 1: the eighth power leaves the middle of the play free and
        // closes it over its last tenth, smoothly enough for the implicit integrator.
        let engaged = d.powi(8);
        let rate = x[i] / scale;
        let mut g = gz.map(|g| -rate * 8.0 * d.powi(7) * dd * g);
        g[i] += (1.0 - engaged) / scale;
        (rate * (1.0 - engaged), g)
    }
}

/// Every active correction of a rig.
#[derive(Clone, Debug, PartialEq)]
pub struct Corrections {
    pub terms: Vec<Term>,
    pub scales: Scales,
}

/// The sum of the terms of each balance (in `Balance` order) and its gradient over the states.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Amounts {
    pub value: [f64; 5],
    pub gradient: [State; 5],
}

/// What the terms add to each balance, indexed by [`Balance::index`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct BalanceValues(pub [f64; 5]);

impl BalanceValues {
    pub fn of(&self, b: Balance) -> f64 {
        self.0[b.index()]
    }
}

impl Amounts {
    pub fn of(&self, b: Balance) -> f64 {
        self.value[b.index()]
    }

    pub fn gradient_of(&self, b: Balance) -> &State {
        &self.gradient[b.index()]
    }
}

impl Corrections {
    /// The active slots of `p` (form code not 0); an unknown form code is an error.
    pub fn new(p: &Parameters) -> Result<Self, ModelError> {
        let mut terms = vec![];
        for b in BALANCES {
            for slot in 0..SLOTS {
                let i = b.slot_parameter(slot);
                let code = p.get(i) as i64;
                if code == 0 {
                    continue;
                }
                let form = Form::from_code(code).ok_or_else(|| {
                    ModelError::Inconsistent(format!(
                        "{} = {code} is not a form of the correction library (docs/diagnosis.md lists the codes)",
                        super::params::parameter_info(i).name
                    ))
                })?;
                terms.push(Term {
                    balance: b,
                    form,
                    coefficient: p.get(i + 1),
                    frequency_hz: p.get(i + 2),
                    phase_rad: p.get(i + 3),
                    slot: SLOTS * b.index() + slot,
                });
            }
        }
        Ok(Corrections {
            terms,
            scales: Scales::new(p),
        })
    }

    pub fn is_empty(&self) -> bool {
        self.terms.is_empty()
    }

    /// Whether a term depends on time (then the drive must carry the sample time).
    pub fn depend_on_time(&self) -> bool {
        self.terms.iter().any(|t| t.form.depends_on_time())
    }

    /// What the terms add to each balance at `x` under `drive`, without the gradients: the
    /// right-hand side's part of [`Corrections::amounts`] (zeroing and moving the gradients
    /// at every evaluation was 5 % of a co-simulation step).
    pub fn values(&self, x: &State, drive: &Drive) -> BalanceValues {
        let mut v = BalanceValues::default();
        for term in &self.terms {
            let (f, _) = term.form_value(x, drive, &self.scales);
            v.0[term.balance.index()] += term.coefficient * f;
        }
        v
    }

    /// What the terms add to each balance at `x` under `drive`, with their gradients.
    pub fn amounts(&self, x: &State, drive: &Drive) -> Amounts {
        let mut a = Amounts::default();
        for term in &self.terms {
            let (f, g) = term.form_value(x, drive, &self.scales);
            let k = term.balance.index();
            a.value[k] += term.coefficient * f;
            for (acc, gi) in a.gradient[k].iter_mut().zip(g) {
                *acc += term.coefficient * gi;
            }
        }
        a
    }
}

impl Corrections {
    /// Each play centred on its variable's value at `x` with command `command_v` (the start).
    pub fn initial_memory(&self, x: &State, command_v: f64) -> Memory {
        let mut m = [0.0; ALL_SLOTS];
        for (term, v, _) in self.plays() {
            m[term.slot] = variable(v, x, command_v, &self.scales).0;
        }
        m
    }

    /// The memory after a controller sample at `x` under `drive`: each play pushed along by
    /// its variable where that stands against either side (a play operator, sampled).
    pub fn advance_memory(&self, x: &State, drive: &Drive) -> Memory {
        let mut m = drive.memory;
        for (term, v, r) in self.plays() {
            let z = variable(v, x, drive.command_v, &self.scales).0;
            m[term.slot] = m[term.slot].clamp(z - r, z + r);
        }
        m
    }

    /// The memory after the rod is moved by `moved_m` (a replay put back where a log starts).
    pub fn moved_memory(&self, memory: &Memory, moved_m: f64) -> Memory {
        let mut m = *memory;
        for (term, v, _) in self.plays() {
            if v == Var::Position {
                m[term.slot] += moved_m / self.scales.position_m;
            }
        }
        m
    }

    /// Whether a term has memory (then its play moves at every controller sample).
    pub fn have_memory(&self) -> bool {
        self.plays().next().is_some()
    }

    /// Each term with memory, the variable of its play and the play's half width.
    fn plays(&self) -> impl Iterator<Item = (&Term, Var, f64)> {
        self.terms
            .iter()
            .filter_map(|t| t.form.play().map(|(v, r)| (t, v, r)))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_form_code_reads_back_and_unknown_codes_do_not() {
        let mut forms = vec![Form::Constant, Form::Drift, Form::Periodic];
        for v in VARS {
            forms.extend([Form::Beyond(v, 1), Form::Beyond(v, 37), Form::Beyond(v, 99)]);
            forms.extend([Form::Play(v, 1), Form::Play(v, 99)]);
            for s in SHAPES {
                forms.push(Form::Unary(v, s));
                forms.push(Form::Drifting(v, s, None));
                for r in RATES {
                    forms.push(Form::Signed(v, s, r));
                    forms.push(Form::Drifting(v, s, Some(r)));
                }
            }
        }
        forms.extend([Var::Position, Var::SpoolPosition].map(|v| Form::Slack(v, 8)));
        for f in &forms {
            assert_eq!(Form::from_code(f.code()), Some(*f), "{f:?}");
            assert!(f.code() <= 9999, "{f:?}: the model description's range");
        }
        for bad in [
            0, 4, 99, 190, 197, 999, 1090, 1200, -3, 3000, 3100, 3900, 4001, 4003, 4190, 5200,
            6000, 6900, 7108, 7808, 8000,
        ] {
            assert_eq!(Form::from_code(bad), None, "{bad}");
        }
    }

    #[test]
    fn shape_slopes_match_their_values() {
        for s in SHAPES {
            for z in [-0.7, -0.02, -1e-4, 0.0, 3e-4, 0.05, 1.3] {
                let h = 1e-7;
                let numeric = (s.at(z + h).0 - s.at(z - h).0) / (2.0 * h);
                let (_, slope) = s.at(z);
                assert!(
                    (numeric - slope).abs() < 1e-5 * (1.0 + slope.abs()),
                    "{s:?} at {z}: {slope} against {numeric}"
                );
            }
        }
    }
}

#[cfg(test)]
mod form_tests {
    use super::*;

    fn value(form: Form, x: &State, t_s: f64) -> f64 {
        let p = Parameters::default();
        let term = Term {
            balance: Balance::Force,
            form,
            coefficient: 1.0,
            frequency_hz: 0.0,
            phase_rad: 0.0,
            slot: 0,
        };
        let drive = Drive {
            time_s: t_s,
            ..Drive::default()
        };
        term.form_value(x, &drive, &Scales::new(&p)).0
    }

    #[test]
    fn a_saturation_is_nothing_inside_its_knee_and_the_excess_beyond_it_either_way() {
        let sc = Scales::new(&Parameters::default());
        let at = |share: f64| {
            let mut x = [0.0; N_STATES];
            x[state::PRESSURE_A] = share * sc.pressure_pa;
            value(Form::Beyond(Var::PressureA, 60), &x, 0.0)
        };
        assert!(at(0.3).abs() < 1e-6 && at(-0.59).abs() < 1e-3);
        assert!((at(0.8) - 0.2).abs() < 1e-5, "{}", at(0.8));
        assert!((at(-0.9) + 0.3).abs() < 1e-5, "{}", at(-0.9));
        assert_eq!(Form::Beyond(Var::PressureA, 60).knee(), Some(0.6));
    }

    #[test]
    fn the_rig_limits_are_the_command_limit_the_open_valve_and_the_supply_on_the_piston() {
        let p = Parameters::default();
        let lim = |b: Balance| b.rig_limit(&p);
        assert_eq!(lim(Balance::Spool), 10.0);
        assert_eq!(lim(Balance::Supply), 100e5);
        let area = std::f64::consts::FRAC_PI_4 * (0.05f64.powi(2) - 0.03f64.powi(2));
        assert!(
            (lim(Balance::Force) - 100e5 * area).abs() < 1e-6,
            "{}",
            lim(Balance::Force)
        );
        // Two fully open edges in series across the supply, with no load, drop half of it each:
        // the rod's velocity capacity times the piston area is the limit over sqrt(2).
        let rig = crate::model::Rig::new(p.clone()).expect("defaults are valid");
        let q = rig.velocity_capacity_m_s() * area;
        let flow = lim(Balance::FlowA);
        assert!(
            (q * 2f64.sqrt() / flow - 1.0).abs() < 1e-3,
            "{q} against {flow}"
        );
        assert!((60e3 * flow - 20.7).abs() < 0.1, "{} L/min", 60e3 * flow);
        assert_eq!(flow, lim(Balance::FlowB));
    }

    #[test]
    fn a_play_deflects_over_its_width_and_moves_only_when_pushed_against_a_side() {
        let mut p = Parameters::default();
        let slot = Balance::Force.slot_parameter(1);
        p.set(slot, Form::Play(Var::Position, 8).code() as f64)
            .expect("a form code");
        p.set(slot + 1, 1.0).expect("a coefficient");
        let c = Corrections::new(&p).expect("a valid correction");
        // 8 thousandths of the 0.25 m half stroke: 2 mm of play, 1 mm either side.
        let at = |y_m: f64, memory: Memory| {
            let mut x = [0.0; N_STATES];
            x[state::POSITION] = y_m;
            let drive = Drive {
                memory,
                ..Drive::default()
            };
            (
                c.amounts(&x, &drive).of(Balance::Force),
                c.advance_memory(&x, &drive),
            )
        };
        let start = c.initial_memory(&[0.0; N_STATES], 0.0);
        let (d, m) = at(0.5e-3, start);
        assert!(
            (d - 0.5).abs() < 1e-12 && m == start,
            "{d}: inside, the play stays"
        );
        let (d, pushed) = at(3e-3, m);
        assert_eq!(d, 1.0);
        assert!(
            (pushed[7] * 0.25 - 2e-3).abs() < 1e-15,
            "{pushed:?}: pushed along"
        );
        // Back by 1 mm: half-way through the play, the other way.
        let (d, _) = at(2e-3, pushed);
        assert!(d.abs() < 1e-12, "{d}");
        assert_eq!(at(0.5e-3, pushed).0, -1.0);
        // The rate inside the play: all of it in the middle, none against a side.
        let slack = Term {
            balance: Balance::Force,
            form: Form::Slack(Var::Position, 8),
            coefficient: 1.0,
            frequency_hz: 0.0,
            phase_rad: 0.0,
            slot: 7,
        };
        let rate = |y_m: f64| {
            let mut x = [0.0; N_STATES];
            x[state::POSITION] = y_m;
            x[state::VELOCITY] = 0.05;
            let drive = Drive {
                memory: pushed,
                ..Drive::default()
            };
            slack.form_value(&x, &drive, &c.scales).0
        };
        assert!((rate(2e-3) - 0.5).abs() < 1e-12, "{}", rate(2e-3));
        assert_eq!(rate(3.5e-3), 0.0);
        let moved = c.moved_memory(&pushed, 0.01);
        assert!((moved[7] - pushed[7] - 0.04).abs() < 1e-15);
    }

    #[test]
    fn a_drifting_form_is_its_steady_form_grown_over_the_drift_time() {
        let mut x = [0.0; N_STATES];
        x[state::VELOCITY] = 0.05;
        let steady = value(Form::Unary(Var::Velocity, Shape::SignedSquare), &x, 7.0);
        let drifting = value(
            Form::Drifting(Var::Velocity, Shape::SignedSquare, None),
            &x,
            7.0,
        );
        assert!((drifting - steady * 7.0 / DRIFT_S).abs() < 1e-15);
        assert_eq!(
            value(
                Form::Drifting(Var::Velocity, Shape::Sign, Some(Rate::Velocity)),
                &x,
                0.0
            ),
            0.0
        );
        assert!(Form::Drifting(Var::Velocity, Shape::Sign, None).depends_on_time());
        assert_eq!(Form::Constant.drifting(), None);
    }
}
