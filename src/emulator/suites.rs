//! The suites of synthetic recordings the diagnosis is tested on.

use super::physics::Hidden;
use super::spec::{Declared, Excitation, Faults, Spec};
use crate::effects::Effect;
use crate::model::params::param;
use crate::model::Parameters;

/// The hidden-effect suite: every effect at two magnitudes and two noise levels, on excitations
/// an engineer would choose for it, plus recordings with no effect.
pub fn suite(duration_s: f64) -> Vec<Spec> {
    use Excitation::*;
    let mut specs = vec![];
    let mut seed = 100;
    let tests: [(Effect, [Excitation; 2]); 6] = [
        (Effect::CoulombFriction, [OpenTriangle, ClosedMultisine]),
        (Effect::ValveDeadTime, [OpenSteps, ClosedSteps]),
        (Effect::SpoolOverlap, [OpenCentre, OpenTriangle]),
        (Effect::InternalLeakage, [OpenSteps, ClosedSteps]),
        (Effect::EntrainedAir, [OpenSteps, ClosedSteps]),
        (Effect::SupplyPressureDroop, [OpenSteps, OpenTriangle]),
    ];
    for (effect, ex) in tests {
        for magnitude in 0..2 {
            for noise in 0..2 {
                seed += 1;
                specs.push(Spec {
                    name: format!("{}_m{magnitude}_n{noise}", effect.name()),
                    effects: vec![effect],
                    magnitude,
                    excitation: ex[(magnitude + noise) % 2],
                    noise,
                    duration_s,
                    sample_rate_hz: if seed % 2 == 0 { 1000.0 } else { 500.0 },
                    seed,
                    uncertain_viscous: seed % 3 == 0,
                    ..Spec::plain()
                });
            }
        }
    }
    for (i, ex) in [OpenSteps, OpenTriangle, ClosedSteps, ClosedMultisine]
        .into_iter()
        .enumerate()
    {
        specs.push(Spec {
            name: format!("none_{}", ex.name()),
            effects: vec![],
            magnitude: 0,
            excitation: ex,
            noise: i % 2,
            duration_s,
            sample_rate_hz: if i % 2 == 0 { 1000.0 } else { 500.0 },
            seed: 900 + i as u64,
            uncertain_viscous: i == 1,
            ..Spec::plain()
        });
    }
    specs
}

/// The trust suite beyond one effect at a time: two and three effects at once, data-acquisition
/// faults, wrong stated values (load, PTO, supply, valve) and look-alikes in position-only
/// closed loop.
pub fn trust_suite(duration_s: f64) -> Vec<Spec> {
    use Excitation::*;
    let base = |name: &str, seed: u64, excitation| Spec {
        name: name.into(),
        excitation,
        duration_s,
        seed,
        ..Spec::plain()
    };
    let effect = |name: &str, seed, ex, e: Effect, m: usize| Spec {
        effects: vec![e],
        magnitude: m,
        ..base(name, seed, ex)
    };
    let wrong = |name: &str, seed, ex, index: usize, stated: f64| Spec {
        wrong_stated: Some((index, stated)),
        ..base(name, seed, ex)
    };
    let faults = Faults {
        spikes: 20,
        dropouts: 40,
        jitter_s: 0.0,
    };
    vec![
        Spec {
            effects: vec![Effect::ValveDeadTime, Effect::InternalLeakage],
            ..effect(
                "pair_dead_time_leakage",
                1201,
                OpenSteps,
                Effect::ValveDeadTime,
                1,
            )
        },
        Spec {
            effects: vec![Effect::SupplyPressureDroop, Effect::ValveDeadTime],
            ..effect(
                "pair_droop_dead_time",
                1202,
                OpenSteps,
                Effect::SupplyPressureDroop,
                1,
            )
        },
        Spec {
            effects: vec![Effect::EntrainedAir, Effect::InternalLeakage],
            ..base("pair_air_leakage", 1203, ClosedSteps)
        },
        Spec {
            effects: vec![
                Effect::ValveDeadTime,
                Effect::InternalLeakage,
                Effect::EntrainedAir,
            ],
            magnitude: 1,
            ..base("triple_dead_time_leakage_air", 1211, OpenSteps)
        },
        Spec {
            effects: vec![
                Effect::SupplyPressureDroop,
                Effect::SpoolOverlap,
                Effect::ValveDeadTime,
            ],
            magnitude: 1,
            ..base("triple_droop_overlap_dead_time", 1212, OpenSteps)
        },
        Spec {
            // Every channel recorded (both chambers and the supply): each of the three shows
            // where the others do not.
            effects: vec![
                Effect::ValveDeadTime,
                Effect::InternalLeakage,
                Effect::SupplyPressureDroop,
            ],
            magnitude: 1,
            ..base("triple_dead_time_leakage_droop", 1213, OpenSteps)
        },
        Spec {
            faults: faults.clone(),
            ..base("faults_none_open_steps", 1301, OpenSteps)
        },
        Spec {
            faults: faults.clone(),
            noise: 1,
            ..base("faults_none_closed_multisine", 1302, ClosedMultisine)
        },
        Spec {
            faults: Faults {
                jitter_s: 0.3e-3,
                ..Faults::default()
            },
            sample_rate_hz: 1000.0,
            ..base("jitter_none_closed_steps", 1303, ClosedSteps)
        },
        Spec {
            faults,
            ..effect(
                "faults_dead_time",
                1304,
                OpenSteps,
                Effect::ValveDeadTime,
                0,
            )
        },
        wrong(
            "wrong_pto_damping",
            1401,
            ClosedSteps,
            param::PTO_DAMPING,
            10000.0,
        ),
        wrong("wrong_load_mass", 1402, OpenSteps, param::LOAD_MASS, 60.0),
        wrong(
            "wrong_supply_pressure",
            1403,
            OpenTriangle,
            param::SUPPLY_PRESSURE,
            1.3e7,
        ),
        wrong(
            "wrong_valve_gain",
            1404,
            OpenSteps,
            param::VALVE_GAIN,
            0.8 * Parameters::default().get(param::VALVE_GAIN),
        ),
        Spec {
            // A lab's vertical differential cylinder (no rod through chamber A) logged with the
            // paper's double-rod geometry: the stated cylinder.rod_a is what to check.
            rig: vec![
                (param::CYLINDER_ROD_A, 0.0),
                (param::LOAD_INCLINATION, std::f64::consts::FRAC_PI_2),
                (param::LOAD_MASS, 60.0),
            ],
            ..wrong(
                "differential_declared_double_rod",
                1406,
                OpenSteps,
                param::CYLINDER_ROD_A,
                0.03,
            )
        },
        Spec {
            // A rig mounted at 30 degrees whose log says horizontal: the weight along the rod
            // is the stated load.inclination's to check, not a discovered force.
            rig: vec![
                (param::LOAD_INCLINATION, std::f64::consts::FRAC_PI_6),
                (param::LOAD_MASS, 80.0),
            ],
            ..wrong(
                "inclined_declared_horizontal",
                1407,
                ClosedSteps,
                param::LOAD_INCLINATION,
                0.0,
            )
        },
        Spec {
            wrong_stated: Some((param::PTO_DAMPING, 10000.0)),
            ..effect(
                "dead_time_and_wrong_pto_damping",
                1405,
                ClosedSteps,
                Effect::ValveDeadTime,
                1,
            )
        },
        Spec {
            position_only: true,
            noise: 1,
            ..effect(
                "position_only_friction",
                1501,
                ClosedMultisine,
                Effect::CoulombFriction,
                1,
            )
        },
        Spec {
            position_only: true,
            noise: 1,
            ..effect(
                "position_only_leakage",
                1502,
                ClosedMultisine,
                Effect::InternalLeakage,
                0,
            )
        },
    ]
}

/// Physics outside the vocabulary, one kind per recording, each visible in the position: what
/// the diagnosis must characterise and add without naming an effect of the vocabulary.
pub fn outside_suite(duration_s: f64) -> Vec<Spec> {
    use Excitation::*;
    let case = |seed: u64, excitation, hidden: Hidden| Spec {
        name: format!("outside_{}", hidden.name()),
        excitation,
        duration_s,
        seed,
        hidden: vec![hidden],
        ..Spec::plain()
    };
    vec![
        case(1601, OpenTriangle, Hidden::ValveHysteresis { width_v: 0.8 }),
        case(
            1602,
            OpenSteps,
            Hidden::PositionSeal {
                extra_n: 600.0,
                at_m: 0.03,
            },
        ),
        case(
            1603,
            ClosedSteps,
            Hidden::TurbulentLeakA { coefficient: 2e-9 },
        ),
        case(1604, OpenSteps, Hidden::WornEdgePb { loss: 0.15 }),
        case(
            1605,
            OpenSteps,
            Hidden::SupplyOscillation {
                amplitude_pa: 8e5,
                frequency_hz: 3.0,
            },
        ),
        case(1606, OpenSteps, Hidden::NullDrift { v_per_s: 0.05 }),
        case(1607, OpenSteps, Hidden::Weight { force_n: 300.0 }),
        case(1608, OpenSteps, Hidden::PressureSensorGain { gain: 1.03 }),
        case(1609, OpenSteps, Hidden::CoilWarming { loss_per_10s: 0.05 }),
        case(
            1610,
            OpenSteps,
            Hidden::ReliefA {
                crack_pa: 51e5,
                conductance: 4e-12,
            },
        ),
        case(
            1611,
            OpenTriangle,
            Hidden::SpeedDamper {
                knee_m_s: 0.043,
                damping: 4e4,
            },
        ),
        // A clevis with 3 mm of clearance: a stiff PTO damper (stated) behind it, on 10 of the
        // 25 kg.
        Spec {
            rig: vec![(param::PTO_DAMPING, 3e4)],
            ..case(
                1613,
                OpenSteps,
                Hidden::RodLoadPlay {
                    gap_m: 3e-3,
                    load_kg: 10.0,
                },
            )
        },
        // More than the 5 kN a force term is searched within first: its range widens to what
        // the rig reaches (supply pressure on the piston, 12.6 kN).
        Spec {
            name: "outside_heavy_weight".into(),
            ..case(1612, OpenSteps, Hidden::Weight { force_n: 6000.0 })
        },
    ]
}

/// A vocabulary effect beside physics outside the vocabulary, each visible in the position:
/// what a real rig gives. The diagnosis must name the effect (never another one), say what is
/// still missing, and carry a model no worse than the effect alone.
pub fn mixed_suite(duration_s: f64) -> Vec<Spec> {
    use Excitation::*;
    let case = |name: &str, seed: u64, excitation, effect: Effect, hidden: Hidden| Spec {
        name: name.into(),
        excitation,
        duration_s,
        seed,
        effects: vec![effect],
        magnitude: 1,
        hidden: vec![hidden],
        ..Spec::plain()
    };
    vec![
        case(
            "mixed_dead_time_spool_rate_limit",
            1801,
            OpenSteps,
            Effect::ValveDeadTime,
            Hidden::SpoolRateLimit { max_m_s: 0.1 },
        ),
        case(
            "mixed_droop_accumulator",
            1802,
            OpenSteps,
            Effect::SupplyPressureDroop,
            Hidden::SupplyAccumulator {
                gas_m3: 0.1e-3,
                precharge_pa: 70e5,
            },
        ),
        case(
            "mixed_air_drifting_viscous_friction",
            1803,
            ClosedSteps,
            Effect::EntrainedAir,
            Hidden::DriftingViscous {
                n_s_m_per_10s: 600.0,
            },
        ),
    ]
}

/// Recordings of a rig that is not the sidecar's, logged the way labs log: at 100 Hz from a
/// logger started mid-run (the rod in motion at the first row, no initial values stated), and
/// valves and lines the sidecar does not describe (a pressure-compensated valve, a
/// counterbalance valve in line B; and the same recordings with them described), and a differential cylinder declared double-rod logged that
/// way (the stated-geometry cases logged at 1 kHz from rest, that differential and an inclined
/// load declared horizontal, are in `trust_suite`). Each must end
/// honestly: never worse than the nominal model, nothing carried at a bound, no name from the
/// vocabulary for hardware outside it.
pub fn foreign_suite(duration_s: f64) -> Vec<Spec> {
    use Excitation::*;
    let logged = |name: &str, seed, excitation, lead_in_s| Spec {
        name: name.into(),
        excitation,
        duration_s,
        seed,
        sample_rate_hz: 100.0,
        lead_in_s,
        ..Spec::plain()
    };
    let hardware = |seed, hidden: Hidden| Spec {
        name: format!("foreign_{}", hidden.name()),
        excitation: OpenSteps,
        duration_s,
        seed,
        hidden: vec![hidden],
        ..Spec::plain()
    };
    vec![
        logged("log_100hz_moving_none", 1701, ClosedMultisine, 2.37),
        Spec {
            effects: vec![Effect::ValveDeadTime],
            magnitude: 1,
            ..logged("log_100hz_moving_dead_time", 1702, OpenTriangle, 0.63)
        },
        Spec {
            // The lab's vertical differential cylinder of `trust_suite`, logged at 100 Hz from
            // mid-run: the stated cylinder.rod_a is still what to check.
            rig: vec![
                (param::CYLINDER_ROD_A, 0.0),
                (param::LOAD_INCLINATION, std::f64::consts::FRAC_PI_2),
                (param::LOAD_MASS, 60.0),
            ],
            wrong_stated: Some((param::CYLINDER_ROD_A, 0.03)),
            ..logged("log_100hz_moving_differential", 1705, OpenSteps, 1.41)
        },
        hardware(1703, COMPENSATED),
        hardware(1704, COUNTERBALANCED),
        // The same hardware stated in the sidecar: nothing is missing.
        stated(1703, COMPENSATED, duration_s),
        stated(1704, COUNTERBALANCED, duration_s),
    ]
}

const COMPENSATED: Hidden = Hidden::PressureCompensated { margin_pa: 20e5 };
const COUNTERBALANCED: Hidden = Hidden::CounterbalanceB {
    crack_pa: 80e5,
    pilot_ratio: 1.0,
};

/// The recording of `hardware(seed, hidden)` with its sidecar stating that hardware.
fn stated(seed: u64, hidden: Hidden, duration_s: f64) -> Spec {
    Spec {
        name: format!("stated_{}", hidden.name()),
        excitation: Excitation::OpenSteps,
        duration_s,
        seed,
        rig: hidden.hardware(),
        ..Spec::plain()
    }
}

/// The runs of one test day, `duration_s` each, in the order they were made: the same rig in
/// open and closed loop, its piston seal wearing (the internal leakage grows run by run) while
/// the oil warms (its viscous friction falls, as the viscosity does), both declared uncertain by
/// the rig's file; the seventh run has a transient fault, a spool that lags by 12 ms.
pub fn test_day(duration_s: f64) -> Vec<Spec> {
    use Excitation::*;
    let kinds = [OpenSteps, ClosedSteps, OpenTriangle, ClosedMultisine];
    (0..TEST_DAY_RUNS)
        .map(|k| {
            let (leakage, viscous) = test_day_truth(k);
            Spec {
                name: format!("run{:02}_{}", k + 1, kinds[k % kinds.len()].name()),
                effects: if k == TEST_DAY_FAULT_RUN {
                    vec![Effect::ValveDeadTime]
                } else {
                    vec![]
                },
                magnitude: 1,
                excitation: kinds[k % kinds.len()],
                duration_s,
                seed: 3100 + k as u64,
                declared: vec![
                    Declared {
                        index: param::CYLINDER_INTERNAL_LEAKAGE,
                        truth: leakage,
                        range: [1e-13, 4e-11],
                    },
                    Declared {
                        index: param::LOAD_VISCOUS_FRICTION,
                        truth: viscous,
                        range: [300.0, 4000.0],
                    },
                ],
                ..Spec::plain()
            }
        })
        .collect()
}

/// How many runs a test day has, and which of them (from 0) has the fault.
pub const TEST_DAY_RUNS: usize = 12;
pub const TEST_DAY_FAULT_RUN: usize = 6;

/// The rig's true internal leakage, m^3/(s Pa), and viscous friction, N s/m, in run `k` of the
/// test day: the leakage grows sixfold over the day, the friction falls from 2800 towards 1000 as
/// the oil warms (an exponential approach, the way a tank's temperature settles).
pub fn test_day_truth(k: usize) -> (f64, f64) {
    let day = k as f64 / (TEST_DAY_RUNS - 1) as f64;
    let leakage = 2e-12 * 6f64.powf(day);
    let viscous = 1000.0 + 1800.0 * (-2.5 * day).exp();
    (leakage, viscous)
}
