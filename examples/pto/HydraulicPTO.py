"""A third-party power take-off for the HydroWave rig, written with pythonfmu: a hydraulic PTO
after the chain WEC-Sim's PTO-Sim describes (a double-acting PTO cylinder, a check-valve
rectifier, a high-pressure gas accumulator, a hydraulic motor driving a generator, a
low-pressure boost reservoir), with a plain damper mode.

Co-simulation interface: inputs `position`, `velocity` (the rig's rod); output `force`, the load
on the rod in the sign of the rig's `pto_force` (positive opposes positive motion).

Hydraulic mode (mode = 1). Chamber 1 is compressed by positive velocity, chamber 2 by negative:
  dp1/dt = beta / V_c ( A v - Q1_hp + Q1_lp),  dp2/dt = beta / V_c (-A v - Q2_hp + Q2_lp)
  Qi_hp = G_cv max(0, p_i - p_hp)     check valve chamber i -> HP accumulator
  Qi_lp = G_cv max(0, p_lp - p_i)     check valve LP reservoir -> chamber i
  F = A (p1 - p2)
  HP accumulator: dV_oil/dt = Q1_hp + Q2_hp - D w,  p_hp = p0 (V0 / (V0 - V_oil))^n (polytropic gas)
  motor and generator: J dw/dt = D (p_hp - p_lp) - (k_gen + b_m) w,   P_gen = k_gen w^2
The chambers' compliance (oil and hoses) keeps the force continuous: a check valve opens only
once the chamber pressure passes the accumulator's, as on a real rectifier.
Energy, exactly for these equations: F v = d/dt [sum V_c p_i^2 / (2 beta)] + d/dt E_gas
  + d/dt (J w^2 / 2) + P_gen + b_m w^2 + valve losses + p_lp d/dt V_lp,
with E_gas = (p_hp V_gas - p0 V0) / (n - 1) and V_lp the oil the LP reservoir has received. Each
term is integrated (Simpson's rule on the RK4 sub-steps) and given as an output.
(`mechanical_energy` is what the PTO absorbs at its own force; the rig sees the force held over
each communication step, so the two differ by the coupling error.)
"""
from pythonfmu import Fmi2Causality, Fmi2Slave, Fmi2Variability, Integer, Real

PARAMETERS = ("piston_area", "chamber_volume", "bulk_modulus", "check_valve_conductance", "low_pressure",
              "precharge_pressure", "accumulator_volume", "initial_pressure", "polytropic_index",
              "motor_displacement", "motor_inertia", "motor_friction", "generator_constant")
OUTPUTS = ("high_pressure", "chamber_pressure_1", "chamber_pressure_2", "motor_speed", "generator_power",
           "mechanical_energy", "generator_energy", "loss_energy", "stored_energy")


class HydraulicPTO(Fmi2Slave):
    author = "HydroWave examples"
    description = "Hydraulic PTO (check-valve rectifier, gas accumulator, motor, generator) or plain damper"

    def __init__(self, **kwargs):
        super().__init__(**kwargs)
        self.position = 0.0
        self.velocity = 0.0
        self.force = 0.0
        self.mode = 1
        self.damping = 2000.0
        self.piston_area = 5.0e-4            # m2, 25 mm bore
        self.chamber_volume = 5.0e-4         # m3 per side, cylinder and hoses
        self.bulk_modulus = 1.0e9            # Pa, oil and hoses
        self.check_valve_conductance = 5e-10  # m3/(s Pa): 1 bar at 3 L/min
        self.low_pressure = 2.0e5            # Pa, boost reservoir
        self.precharge_pressure = 30.0e5     # Pa
        self.accumulator_volume = 1.0e-3     # m3
        self.initial_pressure = 35.0e5       # Pa
        self.polytropic_index = 1.4
        self.motor_displacement = 1.0e-6     # m3/rad (6.3 cm3/rev)
        self.motor_inertia = 0.01            # kg m2, motor and generator
        self.motor_friction = 0.002          # N m s
        self.generator_constant = 0.08       # N m s: the generator's torque per speed
        self.substeps = 10
        for name in OUTPUTS:
            setattr(self, name, 0.0)
        self._state = None

        for name in ("position", "velocity"):
            self.register_variable(Real(name, causality=Fmi2Causality.input))
        self.register_variable(Real("force", causality=Fmi2Causality.output))
        self.register_variable(Integer("mode", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Real("damping", causality=Fmi2Causality.parameter, variability=Fmi2Variability.tunable))
        for name in PARAMETERS:
            self.register_variable(Real(name, causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        self.register_variable(Integer("substeps", causality=Fmi2Causality.parameter, variability=Fmi2Variability.fixed))
        for name in OUTPUTS:
            self.register_variable(Real(name, causality=Fmi2Causality.output))

    def _gas(self, oil):
        v_gas = self.accumulator_volume - oil
        p = self.precharge_pressure * (self.accumulator_volume / v_gas) ** self.polytropic_index
        energy = (p * v_gas - self.precharge_pressure * self.accumulator_volume) / (self.polytropic_index - 1.0)
        return p, energy

    def _start(self):
        ratio = (self.precharge_pressure / self.initial_pressure) ** (1.0 / self.polytropic_index)
        oil = self.accumulator_volume * (1.0 - ratio)
        p = self.low_pressure
        self._state = [p, p, oil, 0.0]
        self._stored0 = self._stored(self._state, 0.0)
        self._to_lp = 0.0

    def _stored(self, s, to_lp):
        p1, p2, oil, w = s
        chambers = self.chamber_volume * (p1 * p1 + p2 * p2) / (2.0 * self.bulk_modulus)
        return chambers + self._gas(oil)[1] + 0.5 * self.motor_inertia * w * w + self.low_pressure * to_lp

    def _rates(self, s, v):
        """State derivatives and the power terms (mechanical in, generator, losses, flow to LP)."""
        p1, p2, oil, w = s
        g, a, d = self.check_valve_conductance, self.piston_area, self.motor_displacement
        p_hp = self._gas(oil)[0]
        p_lp = self.low_pressure
        q1h, q2h = g * max(0.0, p1 - p_hp), g * max(0.0, p2 - p_hp)
        q1l, q2l = g * max(0.0, p_lp - p1), g * max(0.0, p_lp - p2)
        k = self.bulk_modulus / self.chamber_volume
        rates = (k * (a * v - q1h + q1l), k * (-a * v - q2h + q2l), q1h + q2h - d * w,
                 (d * (p_hp - p_lp) - (self.generator_constant + self.motor_friction) * w) / self.motor_inertia)
        valve_loss = q1h * (p1 - p_hp) + q2h * (p2 - p_hp) + q1l * (p_lp - p1) + q2l * (p_lp - p2)
        powers = (a * (p1 - p2) * v, self.generator_constant * w * w, valve_loss + self.motor_friction * w * w,
                  d * w - q1l - q2l)
        return rates, powers

    def do_step(self, current_time, step_size):
        v = self.velocity
        if self.mode == 0:
            self.force = self.damping * v
            e = self.force * v * step_size
            self.mechanical_energy += e
            self.loss_energy += e
            return True
        if self._state is None:
            self._start()
        n = max(1, int(self.substeps))
        dt = step_size / n
        s = self._state
        for _ in range(n):
            # Classical RK4 with the rod velocity held over the step (zero-order hold).
            k1, w1 = self._rates(s, v)
            s2 = [x + 0.5 * dt * r for x, r in zip(s, k1)]
            k2, w2 = self._rates(s2, v)
            s3 = [x + 0.5 * dt * r for x, r in zip(s, k2)]
            k3, w3 = self._rates(s3, v)
            s4 = [x + dt * r for x, r in zip(s, k3)]
            k4, w4 = self._rates(s4, v)
            s = [x + dt / 6.0 * (a + 2 * b + 2 * c + e) for x, a, b, c, e in zip(s, k1, k2, k3, k4)]
            # The power terms with RK4's own weights, consistent with the state update.
            p = [dt / 6.0 * (a + 2 * b + 2 * c + e) for a, b, c, e in zip(w1, w2, w3, w4)]
            self.mechanical_energy += p[0]
            self.generator_energy += p[1]
            self.loss_energy += p[2]
            self._to_lp += p[3]
        self._state = s
        p1, p2, oil, w = s
        self.chamber_pressure_1, self.chamber_pressure_2 = p1, p2
        self.high_pressure = self._gas(oil)[0]
        self.motor_speed = w
        self.generator_power = self.generator_constant * w * w
        self.stored_energy = self._stored(s, self._to_lp) - self._stored0
        self.force = self.piston_area * (p1 - p2)
        return True
