//! Position references (model.md section 7): step, regular wave and irregular sea from a JONSWAP
//! spectrum, given at full scale and Froude-scaled to the rig, with a cosine ramp.
//!
//! Froude scaling by `wave.scale` = s: lengths / s, times / sqrt(s).
//! Ramp: g(t) = (1 - cos(pi t / T_r)) / 2 for t < T_r, else 1 (T_r at model scale).
//!
//! Irregular-sea discretisation (the implementation's choice, model.md section 7): the band
//! [0.5 f_p, 3.5 f_p] is cut into `wave.components` equal bins; each component sits at a uniformly
//! random point inside its bin (so the record does not repeat with period 1 / df) and has a
//! uniformly random phase; both are drawn, in that order per component, from ChaCha8 seeded with
//! `wave.seed`. Amplitudes a_i = sqrt(2 S(f_i) df) are then scaled so that sum a_i^2 / 2 equals
//! Hs^2 / 16 exactly: the synthesised elevation has Hm0 = 4 sqrt(m0) = Hs.

use super::params::{param, Parameters};
use rand::{Rng, SeedableRng};
use std::f64::consts::PI;
use wide::f64x4;

/// Lower and upper edges of the synthesised band, as multiples of the peak frequency.
pub const BAND_LOW_FP: f64 = 0.5;
pub const BAND_HIGH_FP: f64 = 3.5;

/// exp(i (phase + k step)) for k = 0, 1, ... by recurrence: one complex product per sample
/// instead of a sine and a cosine. Its rounding grows by about 1e-16 relative per step, so a
/// caller restarts it from an exact phase every chunk (`SAMPLE_CHUNK`) or segment.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Rotation {
    pub sin: f64,
    pub cos: f64,
    step_sin: f64,
    step_cos: f64,
}

impl Rotation {
    pub fn new(phase: f64, step: f64) -> Self {
        let (sin, cos) = phase.sin_cos();
        let (step_sin, step_cos) = step.sin_cos();
        Rotation {
            sin,
            cos,
            step_sin,
            step_cos,
        }
    }

    /// On by one step.
    #[inline]
    pub fn advance(&mut self) {
        let sin = self.sin * self.step_cos + self.cos * self.step_sin;
        self.cos = self.cos * self.step_cos - self.sin * self.step_sin;
        self.sin = sin;
    }
}

/// Samples per chunk of the rotated irregular sea: each chunk restarts from exact phases, so the
/// rotation's rounding never grows beyond about 1e-13 relative.
pub const SAMPLE_CHUNK: usize = 1024;

/// Controller samples per knot of the irregular sea's interpolation ([`Reference::samples`]).
pub const EXACT_EVERY: usize = 8;

/// Cubic Hermite interpolation of (value, rate) at the fraction `s` of a knot interval `h`
/// seconds long (at s = 0 the first knot exactly), as its basis weights. Every knot interval
/// of a sea has the same `EXACT_EVERY` fractions, so the weights are made once per chunk
/// instead of per sample (the same products, hence the same bits).
#[derive(Clone, Copy, Debug)]
struct HermiteWeights {
    value: [f64; 4],
    rate: [f64; 3],
}

impl HermiteWeights {
    fn at(s: f64, h: f64) -> Self {
        let (s2, s3) = (s * s, s * s * s);
        HermiteWeights {
            value: [
                2.0 * s3 - 3.0 * s2 + 1.0,
                (s3 - 2.0 * s2 + s) * h,
                3.0 * s2 - 2.0 * s3,
                (s3 - s2) * h,
            ],
            rate: [
                (6.0 * s2 - 6.0 * s) / h,
                3.0 * s2 - 4.0 * s + 1.0,
                3.0 * s2 - 2.0 * s,
            ],
        }
    }

    fn apply(&self, (y0, d0): (f64, f64), (y1, d1): (f64, f64)) -> (f64, f64) {
        let [a, b, c, d] = self.value;
        let [e, f, g] = self.rate;
        (
            a * y0 + b * d0 + c * y1 + d * d1,
            e * (y0 - y1) + f * d0 + g * d1,
        )
    }
}

/// JONSWAP spectral density S(f) in m^2/Hz for significant height `hs` (m), peak period `tp`
/// (s) and peak enhancement `gamma` (IEC 62600-2 form; gamma = 1 gives Pierson-Moskowitz).
/// The normalising factor makes m0 = hs^2 / 16 over f in (0, inf).
pub fn jonswap_density(f: f64, hs: f64, tp: f64, gamma: f64) -> f64 {
    if f <= 0.0 {
        return 0.0;
    }
    let sigma = if f <= 1.0 / tp { 0.07 } else { 0.09 };
    let c_gamma = 1.0 - 0.287 * gamma.ln();
    let ftp = f * tp;
    let peak = gamma.powf((-(ftp - 1.0).powi(2) / (2.0 * sigma * sigma)).exp());
    0.3125 * hs * hs * tp.powi(-4) * f.powi(-5) * (-1.25 * ftp.powi(-4)).exp() * c_gamma * peak
}

/// One cosine of the irregular sea at full scale.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Component {
    pub amplitude_m: f64,
    pub frequency_hz: f64,
    pub phase_rad: f64,
}

/// The synthesised components of a JONSWAP sea (full scale).
pub fn jonswap_components(hs: f64, tp: f64, gamma: f64, n: usize, seed: u64) -> Vec<Component> {
    let mut rng = rand_chacha::ChaCha8Rng::seed_from_u64(seed);
    let fp = 1.0 / tp;
    let (f_lo, f_hi) = (BAND_LOW_FP * fp, BAND_HIGH_FP * fp);
    let df = (f_hi - f_lo) / n as f64;
    let mut comps: Vec<Component> = (0..n)
        .map(|i| {
            let jitter: f64 = rng.gen();
            let phase: f64 = rng.gen::<f64>() * 2.0 * PI;
            let f = f_lo + (i as f64 + jitter) * df;
            Component {
                amplitude_m: (2.0 * jonswap_density(f, hs, tp, gamma) * df).sqrt(),
                frequency_hz: f,
                phase_rad: phase,
            }
        })
        .collect();
    let m0: f64 = comps
        .iter()
        .map(|c| 0.5 * c.amplitude_m * c.amplitude_m)
        .sum();
    if m0 > 0.0 {
        let k = (hs * hs / 16.0 / m0).sqrt();
        for c in &mut comps {
            c.amplitude_m *= k;
        }
    }
    comps
}

/// Full-scale elevation and its time derivative at full-scale time `t_full`.
pub fn elevation(components: &[Component], t_full: f64) -> (f64, f64) {
    components.iter().fold((0.0, 0.0), |(e, de), c| {
        let w = 2.0 * PI * c.frequency_hz;
        let (s, co) = (w * t_full + c.phase_rad).sin_cos();
        (e + c.amplitude_m * co, de - c.amplitude_m * w * s)
    })
}

/// The reference the controller follows.
#[derive(Clone, Debug, PartialEq)]
pub enum Reference {
    /// The input `position_reference`.
    External,
    Step {
        initial_m: f64,
        size_m: f64,
        time_s: f64,
    },
    Regular {
        amplitude_m: f64,
        omega_rad_s: f64,
        ramp_s: f64,
    },
    Irregular {
        components: Vec<Component>,
        scale: f64,
        ramp_s: f64,
    },
}

/// Cosine ramp g(t) and its derivative.
fn ramp(t: f64, ramp_s: f64) -> (f64, f64) {
    if ramp_s <= 0.0 || t >= ramp_s {
        (1.0, 0.0)
    } else if t <= 0.0 {
        (0.0, 0.0)
    } else {
        let a = PI * t / ramp_s;
        (0.5 * (1.0 - a.cos()), PI / (2.0 * ramp_s) * a.sin())
    }
}

impl Reference {
    pub fn new(p: &Parameters) -> Self {
        let scale = p.get(param::WAVE_SCALE);
        let ramp_s = p.get(param::WAVE_RAMP_TIME);
        let h = p.get(param::WAVE_HEIGHT);
        let period = p.get(param::WAVE_PERIOD);
        match p.get(param::REFERENCE_KIND) as i32 {
            0 => Reference::External,
            1 => Reference::Step {
                initial_m: p.get(param::INITIAL_POSITION),
                size_m: p.get(param::REFERENCE_STEP_SIZE),
                time_s: p.get(param::REFERENCE_STEP_TIME),
            },
            2 => Reference::Regular {
                amplitude_m: h / scale / 2.0,
                omega_rad_s: 2.0 * PI / (period / scale.sqrt()),
                ramp_s,
            },
            _ => Reference::Irregular {
                components: jonswap_components(
                    h,
                    period,
                    p.get(param::WAVE_GAMMA),
                    p.get(param::WAVE_COMPONENTS) as usize,
                    p.get(param::WAVE_SEED) as u64,
                ),
                scale,
                ramp_s,
            },
        }
    }

    /// The largest |r| and |dr/dt| over the `n` sample instants j ts from t = 0, in chunks of
    /// `SAMPLE_CHUNK` (each from exact phases, two cores at a time); `None` for the external
    /// reference.
    pub fn largest_over_samples(&self, ts: f64, n: usize) -> Option<(f64, f64)> {
        use rayon::prelude::*;
        let chunks: Vec<usize> = (0..n).step_by(SAMPLE_CHUNK).collect();
        chunks
            .par_iter()
            .map(|&first| {
                let len = SAMPLE_CHUNK.min(n - first);
                let values = self.samples(first as f64 * ts, ts, len)?;
                Some(values.iter().fold((0.0f64, 0.0f64), |(r, v), (a, b)| {
                    (r.max(a.abs()), v.max(b.abs()))
                }))
            })
            .try_reduce(|| (0.0, 0.0), |a, b| Some((a.0.max(b.0), a.1.max(b.1))))
    }

    /// (r, dr/dt) at the `n` instants t0 + j ts, j = 0..n; `None` for the external reference.
    ///
    /// The irregular sea is summed exactly at every `EXACT_EVERY`-th instant and interpolated
    /// between (cubic Hermite from r and dr/dt at both ends): its 200 cosines were a fifth of
    /// a 1 ms co-simulation step. The sea's band ends at 3.5 f_p, so between knots 8 ms apart
    /// the interpolation is off by about 3e-10 m in r and 1e-7 m/s in dr/dt on the 600 s
    /// JONSWAP sea of Hs 1.5 m (tests/waves.rs), four orders below the sensors' noise.
    pub fn samples(&self, t0: f64, ts: f64, n: usize) -> Option<Vec<(f64, f64)>> {
        if !matches!(self, Reference::Irregular { .. }) {
            return (0..n)
                .map(|j| self.value_and_rate(t0 + j as f64 * ts))
                .collect();
        }
        let knot_step = ts * EXACT_EVERY as f64;
        let knots = self.summed_samples(t0, knot_step, n.div_ceil(EXACT_EVERY) + 1)?;
        let weights: [HermiteWeights; EXACT_EVERY] =
            std::array::from_fn(|i| HermiteWeights::at(i as f64 / EXACT_EVERY as f64, knot_step));
        Some(
            (0..n)
                .map(|j| {
                    let k = j / EXACT_EVERY;
                    weights[j % EXACT_EVERY].apply(knots[k], knots[k + 1])
                })
                .collect(),
        )
    }

    /// [`Reference::samples`] of the irregular sea, every instant summed: one exact phase per
    /// component at t0, then rotated instant by instant (one complex product instead of a sine
    /// and a cosine); over a chunk of 1024 instants this agrees with `value_and_rate` to about
    /// 1e-13 relative.
    fn summed_samples(&self, t0: f64, ts: f64, n: usize) -> Option<Vec<(f64, f64)>> {
        let Reference::Irregular {
            components,
            scale,
            ramp_s,
        } = self
        else {
            return None;
        };
        let sq = scale.sqrt();
        let (mut e, mut de) = (vec![0.0; n], vec![0.0; n]);
        // Four components at a time, their rotations in SIMD lanes (each lane the scalar
        // `Rotation::advance`); the four terms are added in lane order, as one at a time.
        const LANES: usize = 4;
        for group in components.chunks(LANES) {
            let mut z = [Rotation::default(); LANES];
            let (mut a, mut aw) = ([0.0; LANES], [0.0; LANES]);
            for (l, c) in group.iter().enumerate() {
                // Model-scale angular frequency: full-scale times are sqrt(scale) longer.
                let w = 2.0 * PI * c.frequency_hz * sq;
                z[l] = Rotation::new(w * t0 + c.phase_rad, w * ts);
                a[l] = c.amplitude_m / scale;
                aw[l] = a[l] * w;
            }
            let (mut sin, mut cos) = (f64x4::from(z.map(|r| r.sin)), f64x4::from(z.map(|r| r.cos)));
            let step_sin = f64x4::from(z.map(|r| r.step_sin));
            let step_cos = f64x4::from(z.map(|r| r.step_cos));
            let (a, aw) = (f64x4::from(a), f64x4::from(aw));
            for (ej_sum, dej_sum) in e.iter_mut().zip(de.iter_mut()) {
                let [p0, p1, p2, p3] = (a * cos).to_array();
                let [q0, q1, q2, q3] = (aw * sin).to_array();
                *ej_sum += 0.0 + p0 + p1 + p2 + p3;
                *dej_sum += 0.0 - q0 - q1 - q2 - q3;
                let next_sin = sin * step_cos + cos * step_sin;
                cos = cos * step_cos - sin * step_sin;
                sin = next_sin;
            }
        }
        Some(
            (0..n)
                .map(|j| {
                    let (g, dg) = ramp(t0 + j as f64 * ts, *ramp_s);
                    (g * e[j], dg * e[j] + g * de[j])
                })
                .collect(),
        )
    }

    /// (r, dr/dt) at model time `t`; `None` for the external reference.
    pub fn value_and_rate(&self, t: f64) -> Option<(f64, f64)> {
        match self {
            Reference::External => None,
            Reference::Step {
                initial_m,
                size_m,
                time_s,
            } => Some((
                if t >= *time_s {
                    initial_m + size_m
                } else {
                    *initial_m
                },
                0.0,
            )),
            Reference::Regular {
                amplitude_m,
                omega_rad_s,
                ramp_s,
            } => {
                let (g, dg) = ramp(t, *ramp_s);
                let (s, c) = (omega_rad_s * t).sin_cos();
                Some((
                    g * amplitude_m * s,
                    dg * amplitude_m * s + g * amplitude_m * omega_rad_s * c,
                ))
            }
            Reference::Irregular {
                components,
                scale,
                ramp_s,
            } => {
                let (g, dg) = ramp(t, *ramp_s);
                let sq = scale.sqrt();
                let (e, de) = elevation(components, t * sq);
                Some((g * e / scale, dg * e / scale + g * de * sq / scale))
            }
        }
    }
}
