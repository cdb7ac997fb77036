<?xml version="1.0" encoding="UTF-8"?>
<!-- The maintained source of both FMUs' interfaces. build.rs puts the version of Cargo.toml in place of
     CARGO_PKG_VERSION, so the packages, the CLI and the docs carry one version. -->
<fmiModelDescription fmiVersion="2.0" modelName="HydroWave" guid="{6d1f3a52-8c0e-4b7a-9e1d-2a4f5c6b7d83}"
  description="Electro-hydraulic wave simulator: Rexroth 4WRPEH6 proportional valve, cylinder (the paper's 50/30 mm double rod, or a differential one, horizontal or inclined), PTO damper and spring, discrete PID position loop (Gomaa, Aly, Mahmoud, Helwan University)"
  author="HydroWave" version="CARGO_PKG_VERSION" generationTool="HydroWave" variableNamingConvention="structured" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="HydroWave" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="HydroWave" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
      <DisplayUnit name="mm" factor="1000"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
      <DisplayUnit name="mm/s" factor="1000"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
      <DisplayUnit name="bar" factor="1.0000000000000001e-05"/>
    </Unit>
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
      <DisplayUnit name="L/min" factor="60000"/>
    </Unit>
    <Unit name="kg/m3"><BaseUnit kg="1" m="-3"/></Unit>
    <Unit name="V"><BaseUnit kg="1" m="2" s="-3" A="-1"/></Unit>
    <Unit name="m/V">
      <BaseUnit kg="-1" m="-1" s="3" A="1"/>
      <DisplayUnit name="mm/V" factor="1000"/>
    </Unit>
    <Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.295779513082323"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N/m"><BaseUnit kg="1" s="-2"/></Unit>
    <Unit name="N.s/m"><BaseUnit kg="1" s="-1"/></Unit>
    <Unit name="m/N"><BaseUnit kg="-1" s="2"/></Unit>
    <Unit name="kg"><BaseUnit kg="1"/></Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
      <DisplayUnit name="mm2" factor="1000000"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="L" factor="1000"/>
    </Unit>
    <Unit name="m3/(s.Pa)"><BaseUnit kg="-1" m="4" s="1"/></Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
    </Unit>
    <Unit name="V/m"><BaseUnit kg="1" m="1" s="-3" A="-1"/></Unit>
    <Unit name="V/(m.s)"><BaseUnit kg="1" m="1" s="-4" A="-1"/></Unit>
    <Unit name="V.s/m"><BaseUnit kg="1" m="1" s="-2" A="-1"/></Unit>
    <Unit name="m/s2"><BaseUnit m="1" s="-2"/></Unit>
    <Unit name="Pa/s"><BaseUnit kg="1" m="-1" s="-3"/></Unit>
    <Unit name="1"><BaseUnit/></Unit>
    <Unit name="Hz"><BaseUnit s="-1"/></Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Physical events: cavitation floor reached, end stop hit, command saturated"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusError" description="Errors: rejected calls and values"/>
    <Category name="logStatusFatal" description="Fatal errors"/>
    <Category name="logSolver" description="Integrator statistics per step"/>
    <Category name="logCalls" description="Every FMI call"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="30.0" tolerance="0.0001" stepSize="0.001"/>
  <ModelVariables>
    <!-- 1 --><ScalarVariable name="fluid.density" valueReference="1" causality="parameter" variability="fixed" description="Oil density rho (ISO VG46 mineral oil)">
      <Real unit="kg/m3" start="870" min="500" max="1500"/>
    </ScalarVariable>
    <!-- 2 --><ScalarVariable name="fluid.bulk_modulus" valueReference="2" causality="parameter" variability="fixed" description="Effective bulk modulus beta of oil and hoses">
      <Real unit="Pa" displayUnit="bar" start="1200000000" min="10000000" max="5000000000"/>
    </ScalarVariable>
    <!-- 3 --><ScalarVariable name="fluid.air_fraction" valueReference="3" causality="parameter" variability="fixed" description="Entrained air: volume ratio of air to liquid at atmospheric pressure (effect, 0 = off)">
      <Real start="0" min="0" max="0.5"/>
    </ScalarVariable>
    <!-- 4 --><ScalarVariable name="supply.model" valueReference="4" causality="parameter" variability="fixed" description="Supply model: 0 = ideal constant pressure, 1 = gear pump with relief valve and line volume">
      <Integer start="0" min="0" max="1"/>
    </ScalarVariable>
    <!-- 5 --><ScalarVariable name="supply.pressure" valueReference="5" causality="parameter" variability="tunable" description="Supply pressure (model 0) or relief valve setting (model 1)">
      <Real unit="Pa" displayUnit="bar" start="10000000" min="100000" max="35000000"/>
    </ScalarVariable>
    <!-- 6 --><ScalarVariable name="supply.tank_pressure" valueReference="6" causality="parameter" variability="fixed" description="Tank (return) pressure p_T">
      <Real unit="Pa" displayUnit="bar" start="0" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 7 --><ScalarVariable name="supply.pump_flow" valueReference="7" causality="parameter" variability="fixed" description="Pump delivery (model 1); 24 L/min gear pump">
      <Real unit="m3/s" displayUnit="L/min" start="0.00040000000000000002" min="0" max="0.002"/>
    </ScalarVariable>
    <!-- 8 --><ScalarVariable name="supply.line_volume" valueReference="8" causality="parameter" variability="fixed" description="Volume of the supply line between pump and valve (model 1)">
      <Real unit="m3" start="0.001" min="9.9999999999999995e-07" max="1"/>
    </ScalarVariable>
    <!-- 9 --><ScalarVariable name="supply.relief_conductance" valueReference="9" causality="parameter" variability="fixed" description="Relief valve flow per pressure above its setting (model 1)">
      <Real unit="m3/(s.Pa)" start="1.0000000000000001e-09" min="9.9999999999999998e-13" max="9.9999999999999995e-07"/>
    </ScalarVariable>
    <!-- 10 --><ScalarVariable name="valve.gain" valueReference="10" causality="parameter" variability="fixed" description="Spool stroke per command volt k_s">
      <Real unit="m/V" start="0.0001" min="9.9999999999999995e-07" max="0.01"/>
    </ScalarVariable>
    <!-- 11 --><ScalarVariable name="valve.omega_n" valueReference="11" causality="parameter" variability="fixed" description="Natural frequency of the spool dynamics">
      <Real unit="rad/s" start="535" min="1" max="10000"/>
    </ScalarVariable>
    <!-- 12 --><ScalarVariable name="valve.zeta" valueReference="12" causality="parameter" variability="fixed" description="Damping ratio of the spool dynamics">
      <Real start="0.52000000000000002" min="0.01" max="5"/>
    </ScalarVariable>
    <!-- 13 --><ScalarVariable name="valve.max_stroke" valueReference="13" causality="parameter" variability="fixed" description="Spool stroke limit used by the orifice areas">
      <Real unit="m" displayUnit="mm" start="0.001" min="1.0000000000000001e-05" max="0.01"/>
    </ScalarVariable>
    <!-- 14 --><ScalarVariable name="valve.command_limit" valueReference="14" causality="parameter" variability="fixed" description="Command clamp of the valve electronics">
      <Real unit="V" start="10" min="0.10000000000000001" max="100"/>
    </ScalarVariable>
    <!-- 15 --><ScalarVariable name="valve.dead_time" valueReference="15" causality="parameter" variability="fixed" description="Pure delay between command and spool (effect, 0 = off)">
      <Real unit="s" start="0" min="0" max="0.10000000000000001"/>
    </ScalarVariable>
    <!-- 16 --><ScalarVariable name="valve.overlap" valueReference="16" causality="parameter" variability="fixed" description="Spool overlap: dead band of each metering edge (effect, 0 = off)">
      <Real unit="m" displayUnit="mm" start="0" min="0" max="0.00050000000000000001"/>
    </ScalarVariable>
    <!-- 17 --><ScalarVariable name="valve.discharge_coefficient" valueReference="17" causality="parameter" variability="fixed" description="Orifice discharge coefficient C_d">
      <Real start="0.67800000000000005" min="0.10000000000000001" max="1"/>
    </ScalarVariable>
    <!-- 18 --><ScalarVariable name="valve.notch_width" valueReference="18" causality="parameter" variability="fixed" description="Width w of the metering notch (area slope for openings below notch_length)">
      <Real unit="m" displayUnit="mm" start="0.0028" min="0.0001" max="0.02"/>
    </ScalarVariable>
    <!-- 19 --><ScalarVariable name="valve.notch_length" valueReference="19" causality="parameter" variability="fixed" description="Opening s1 at which the chamfers begin">
      <Real unit="m" displayUnit="mm" start="0.00040000000000000002" min="0" max="0.0050000000000000001"/>
    </ScalarVariable>
    <!-- 20 --><ScalarVariable name="valve.chamfer_angle" valueReference="20" causality="parameter" variability="fixed" description="Chamfer angle phi (55 deg)">
      <Real unit="rad" displayUnit="deg" start="0.95993110000000004" min="0" max="1.5"/>
    </ScalarVariable>
    <!-- 21 --><ScalarVariable name="valve.spool_diameter" valueReference="21" causality="parameter" variability="fixed" description="Spool diameter d_s (leak area pi d_s c_r)">
      <Real unit="m" displayUnit="mm" start="0.0060000000000000001" min="0.001" max="0.050000000000000003"/>
    </ScalarVariable>
    <!-- 22 --><ScalarVariable name="valve.radial_clearance" valueReference="22" causality="parameter" variability="fixed" description="Radial clearance c_r between spool and sleeve">
      <Real unit="m" displayUnit="mm" start="1.9999999999999999e-06" min="0" max="5.0000000000000002e-05"/>
    </ScalarVariable>
    <!-- 23 --><ScalarVariable name="valve.transition_pressure" valueReference="23" causality="parameter" variability="fixed" description="Pressure drop of the laminar-turbulent transition of the orifice flow">
      <Real unit="Pa" displayUnit="bar" start="30000" min="1" max="1000000"/>
    </ScalarVariable>
    <!-- 24 --><ScalarVariable name="cylinder.bore" valueReference="24" causality="parameter" variability="fixed" description="Cylinder bore">
      <Real unit="m" displayUnit="mm" start="0.050000000000000003" min="0.0050000000000000001" max="0.5"/>
    </ScalarVariable>
    <!-- 25 --><ScalarVariable name="cylinder.rod" valueReference="25" causality="parameter" variability="fixed" description="Rod diameter through chamber B">
      <Real unit="m" displayUnit="mm" start="0.029999999999999999" min="0" max="0.48999999999999999"/>
    </ScalarVariable>
    <!-- 26 --><ScalarVariable name="cylinder.rod_a" valueReference="26" causality="parameter" variability="fixed" description="Rod diameter through chamber A (= cylinder.rod: double rod; 0: differential cylinder, full bore in A)">
      <Real unit="m" displayUnit="mm" start="0.029999999999999999" min="0" max="0.48999999999999999"/>
    </ScalarVariable>
    <!-- 27 --><ScalarVariable name="cylinder.stroke" valueReference="27" causality="parameter" variability="fixed" description="Stroke L; the piston moves in [-L/2, L/2]">
      <Real unit="m" displayUnit="mm" start="0.5" min="0.01" max="5"/>
    </ScalarVariable>
    <!-- 28 --><ScalarVariable name="cylinder.dead_volume" valueReference="28" causality="parameter" variability="fixed" description="Oil volume of each chamber at its end of stroke (ports and hoses)">
      <Real unit="m3" start="0.0001" min="9.9999999999999995e-08" max="0.10000000000000001"/>
    </ScalarVariable>
    <!-- 29 --><ScalarVariable name="cylinder.internal_leakage" valueReference="29" causality="parameter" variability="fixed" description="Leakage conductance across the piston G_i">
      <Real unit="m3/(s.Pa)" start="1e-13" min="0" max="1e-10"/>
    </ScalarVariable>
    <!-- 30 --><ScalarVariable name="cylinder.external_leakage" valueReference="30" causality="parameter" variability="fixed" description="Leakage conductance of each chamber to the outside G_e">
      <Real unit="m3/(s.Pa)" start="0" min="0" max="1e-10"/>
    </ScalarVariable>
    <!-- 31 --><ScalarVariable name="cylinder.end_stop_stiffness" valueReference="31" causality="parameter" variability="fixed" description="Stiffness of the end stops">
      <Real unit="N/m" start="100000000" min="1000" max="100000000000"/>
    </ScalarVariable>
    <!-- 32 --><ScalarVariable name="cylinder.end_stop_damping" valueReference="32" causality="parameter" variability="fixed" description="Damping of the end stops">
      <Real unit="N.s/m" start="20000" min="0" max="10000000"/>
    </ScalarVariable>
    <!-- 33 --><ScalarVariable name="load.mass" valueReference="33" causality="parameter" variability="fixed" description="Moving mass (rods, piston, coupling, load): also the weight along the rod with load.inclination">
      <Real unit="kg" start="25" min="0.01" max="1000000"/>
    </ScalarVariable>
    <!-- 34 --><ScalarVariable name="load.inclination" valueReference="34" causality="parameter" variability="fixed" description="Angle of +y above the horizontal (0: horizontal rig, pi/2: standing, the weight m g sin(inclination) pulls towards -y)">
      <Real unit="rad" displayUnit="deg" start="0" min="-1.5707963267948966" max="1.5707963267948966"/>
    </ScalarVariable>
    <!-- 35 --><ScalarVariable name="load.viscous_friction" valueReference="35" causality="parameter" variability="fixed" description="Viscous friction coefficient f_v">
      <Real unit="N.s/m" start="1500" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 36 --><ScalarVariable name="friction.coulomb" valueReference="36" causality="parameter" variability="fixed" description="Coulomb friction force F_C (effect, 0 = off)">
      <Real unit="N" start="0" min="0" max="100000"/>
    </ScalarVariable>
    <!-- 37 --><ScalarVariable name="friction.static" valueReference="37" causality="parameter" variability="fixed" description="Static (breakaway) friction force F_S (effect, 0 = off)">
      <Real unit="N" start="0" min="0" max="100000"/>
    </ScalarVariable>
    <!-- 38 --><ScalarVariable name="friction.stribeck_velocity" valueReference="38" causality="parameter" variability="fixed" description="Stribeck velocity v_S">
      <Real unit="m/s" start="0.01" min="1.0000000000000001e-05" max="1"/>
    </ScalarVariable>
    <!-- 39 --><ScalarVariable name="friction.smoothing_velocity" valueReference="39" causality="parameter" variability="fixed" description="Velocity v_eps of the tanh regularisation of friction">
      <Real unit="m/s" start="0.0001" min="9.9999999999999995e-08" max="0.10000000000000001"/>
    </ScalarVariable>
    <!-- 40 --><ScalarVariable name="pto.damping" valueReference="40" causality="parameter" variability="tunable" description="PTO damper coefficient">
      <Real unit="N.s/m" start="10000" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 41 --><ScalarVariable name="pto.stiffness" valueReference="41" causality="parameter" variability="tunable" description="PTO spring stiffness">
      <Real unit="N/m" start="0" min="0" max="100000000"/>
    </ScalarVariable>
    <!-- 42 --><ScalarVariable name="controller.mode" valueReference="42" causality="parameter" variability="fixed" description="0 = open loop (input valve_command), 1 = discrete PID position loop">
      <Integer start="1" min="0" max="1"/>
    </ScalarVariable>
    <!-- 43 --><ScalarVariable name="controller.sample_time" valueReference="43" causality="parameter" variability="fixed" description="Sample time Ts of the PID loop">
      <Real unit="s" start="0.001" min="1.0000000000000001e-05" max="0.10000000000000001"/>
    </ScalarVariable>
    <!-- 44 --><ScalarVariable name="controller.kp" valueReference="44" causality="parameter" variability="tunable" description="Proportional gain">
      <Real unit="V/m" start="500" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 45 --><ScalarVariable name="controller.ki" valueReference="45" causality="parameter" variability="tunable" description="Integral gain">
      <Real unit="V/(m.s)" start="100" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 46 --><ScalarVariable name="controller.kd" valueReference="46" causality="parameter" variability="tunable" description="Derivative gain">
      <Real unit="V.s/m" start="0" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 47 --><ScalarVariable name="controller.derivative_filter" valueReference="47" causality="parameter" variability="fixed" description="Time constant T_f of the derivative filter">
      <Real unit="s" start="0.0050000000000000001" min="0" max="1"/>
    </ScalarVariable>
    <!-- 48 --><ScalarVariable name="controller.feedforward" valueReference="48" causality="parameter" variability="tunable" description="Velocity feed-forward gain k_ff">
      <Real unit="V.s/m" start="60" min="-10000" max="10000"/>
    </ScalarVariable>
    <!-- 49 --><ScalarVariable name="reference.kind" valueReference="49" causality="parameter" variability="fixed" description="Reference: 0 = input position_reference, 1 = step, 2 = regular wave, 3 = irregular sea">
      <Integer start="2" min="0" max="3"/>
    </ScalarVariable>
    <!-- 50 --><ScalarVariable name="reference.step_size" valueReference="50" causality="parameter" variability="fixed" description="Step height (reference.kind = 1)">
      <Real unit="m" displayUnit="mm" start="0.37" min="-5" max="5"/>
    </ScalarVariable>
    <!-- 51 --><ScalarVariable name="reference.step_time" valueReference="51" causality="parameter" variability="fixed" description="Step time (reference.kind = 1)">
      <Real unit="s" start="0.10000000000000001" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 52 --><ScalarVariable name="wave.height" valueReference="52" causality="parameter" variability="fixed" description="Wave height H (regular) or significant height Hs (irregular), full scale">
      <Real unit="m" displayUnit="mm" start="0.80000000000000004" min="0" max="30"/>
    </ScalarVariable>
    <!-- 53 --><ScalarVariable name="wave.period" valueReference="53" causality="parameter" variability="fixed" description="Wave period T (regular) or peak period Tp (irregular), full scale">
      <Real unit="s" start="8" min="0.5" max="30"/>
    </ScalarVariable>
    <!-- 54 --><ScalarVariable name="wave.gamma" valueReference="54" causality="parameter" variability="fixed" description="JONSWAP peak enhancement (1 = Pierson-Moskowitz)">
      <Real start="3.2999999999999998" min="1" max="10"/>
    </ScalarVariable>
    <!-- 55 --><ScalarVariable name="wave.scale" valueReference="55" causality="parameter" variability="fixed" description="Froude scale factor: lengths / scale, times / sqrt(scale)">
      <Real start="5" min="1" max="1000"/>
    </ScalarVariable>
    <!-- 56 --><ScalarVariable name="wave.components" valueReference="56" causality="parameter" variability="fixed" description="Number of cosine components of the irregular sea">
      <Integer start="200" min="1" max="5000"/>
    </ScalarVariable>
    <!-- 57 --><ScalarVariable name="wave.seed" valueReference="57" causality="parameter" variability="fixed" description="Seed of the random phases of the irregular sea">
      <Integer start="1" min="0" max="2147483647"/>
    </ScalarVariable>
    <!-- 58 --><ScalarVariable name="wave.ramp_time" valueReference="58" causality="parameter" variability="fixed" description="Cosine ramp time at model scale (0 = no ramp)">
      <Real unit="s" start="10" min="0" max="10000"/>
    </ScalarVariable>
    <!-- 59 --><ScalarVariable name="initial.position" valueReference="59" causality="parameter" variability="fixed" description="Rod position at t = 0 (0 = mid-stroke)">
      <Real unit="m" displayUnit="mm" start="0" min="-2.5" max="2.5"/>
    </ScalarVariable>
    <!-- 60 --><ScalarVariable name="initial.pressure_a" valueReference="60" causality="parameter" variability="fixed" description="Chamber A pressure at t = 0">
      <Real unit="Pa" displayUnit="bar" start="5000000" min="-99000" max="100000000"/>
    </ScalarVariable>
    <!-- 61 --><ScalarVariable name="initial.pressure_b" valueReference="61" causality="parameter" variability="fixed" description="Chamber B pressure at t = 0">
      <Real unit="Pa" displayUnit="bar" start="5000000" min="-99000" max="100000000"/>
    </ScalarVariable>
    <!-- 62 --><ScalarVariable name="correction.spool_1_form" valueReference="62" causality="parameter" variability="fixed" description="Correction term 1 of the spool (an equivalent valve command: the valve moves as if its command were this much higher): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 63 --><ScalarVariable name="correction.spool_1_coefficient" valueReference="63" causality="parameter" variability="fixed" description="Correction term 1 of the spool (an equivalent valve command: the valve moves as if its command were this much higher): its coefficient (the form is dimensionless)">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <!-- 64 --><ScalarVariable name="correction.spool_1_frequency" valueReference="64" causality="parameter" variability="fixed" description="Correction term 1 of the spool (an equivalent valve command: the valve moves as if its command were this much higher): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 65 --><ScalarVariable name="correction.spool_1_phase" valueReference="65" causality="parameter" variability="fixed" description="Correction term 1 of the spool (an equivalent valve command: the valve moves as if its command were this much higher): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 66 --><ScalarVariable name="correction.spool_2_form" valueReference="66" causality="parameter" variability="fixed" description="Correction term 2 of the spool (an equivalent valve command: the valve moves as if its command were this much higher): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 67 --><ScalarVariable name="correction.spool_2_coefficient" valueReference="67" causality="parameter" variability="fixed" description="Correction term 2 of the spool (an equivalent valve command: the valve moves as if its command were this much higher): its coefficient (the form is dimensionless)">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <!-- 68 --><ScalarVariable name="correction.spool_2_frequency" valueReference="68" causality="parameter" variability="fixed" description="Correction term 2 of the spool (an equivalent valve command: the valve moves as if its command were this much higher): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 69 --><ScalarVariable name="correction.spool_2_phase" valueReference="69" causality="parameter" variability="fixed" description="Correction term 2 of the spool (an equivalent valve command: the valve moves as if its command were this much higher): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 70 --><ScalarVariable name="correction.flow_a_1_form" valueReference="70" causality="parameter" variability="fixed" description="Correction term 1 of the flow balance of chamber A (a flow into A): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 71 --><ScalarVariable name="correction.flow_a_1_coefficient" valueReference="71" causality="parameter" variability="fixed" description="Correction term 1 of the flow balance of chamber A (a flow into A): its coefficient (the form is dimensionless)">
      <Real unit="m3/s" start="0"/>
    </ScalarVariable>
    <!-- 72 --><ScalarVariable name="correction.flow_a_1_frequency" valueReference="72" causality="parameter" variability="fixed" description="Correction term 1 of the flow balance of chamber A (a flow into A): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 73 --><ScalarVariable name="correction.flow_a_1_phase" valueReference="73" causality="parameter" variability="fixed" description="Correction term 1 of the flow balance of chamber A (a flow into A): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 74 --><ScalarVariable name="correction.flow_a_2_form" valueReference="74" causality="parameter" variability="fixed" description="Correction term 2 of the flow balance of chamber A (a flow into A): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 75 --><ScalarVariable name="correction.flow_a_2_coefficient" valueReference="75" causality="parameter" variability="fixed" description="Correction term 2 of the flow balance of chamber A (a flow into A): its coefficient (the form is dimensionless)">
      <Real unit="m3/s" start="0"/>
    </ScalarVariable>
    <!-- 76 --><ScalarVariable name="correction.flow_a_2_frequency" valueReference="76" causality="parameter" variability="fixed" description="Correction term 2 of the flow balance of chamber A (a flow into A): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 77 --><ScalarVariable name="correction.flow_a_2_phase" valueReference="77" causality="parameter" variability="fixed" description="Correction term 2 of the flow balance of chamber A (a flow into A): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 78 --><ScalarVariable name="correction.flow_b_1_form" valueReference="78" causality="parameter" variability="fixed" description="Correction term 1 of the flow balance of chamber B (a flow into B): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 79 --><ScalarVariable name="correction.flow_b_1_coefficient" valueReference="79" causality="parameter" variability="fixed" description="Correction term 1 of the flow balance of chamber B (a flow into B): its coefficient (the form is dimensionless)">
      <Real unit="m3/s" start="0"/>
    </ScalarVariable>
    <!-- 80 --><ScalarVariable name="correction.flow_b_1_frequency" valueReference="80" causality="parameter" variability="fixed" description="Correction term 1 of the flow balance of chamber B (a flow into B): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 81 --><ScalarVariable name="correction.flow_b_1_phase" valueReference="81" causality="parameter" variability="fixed" description="Correction term 1 of the flow balance of chamber B (a flow into B): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 82 --><ScalarVariable name="correction.flow_b_2_form" valueReference="82" causality="parameter" variability="fixed" description="Correction term 2 of the flow balance of chamber B (a flow into B): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 83 --><ScalarVariable name="correction.flow_b_2_coefficient" valueReference="83" causality="parameter" variability="fixed" description="Correction term 2 of the flow balance of chamber B (a flow into B): its coefficient (the form is dimensionless)">
      <Real unit="m3/s" start="0"/>
    </ScalarVariable>
    <!-- 84 --><ScalarVariable name="correction.flow_b_2_frequency" valueReference="84" causality="parameter" variability="fixed" description="Correction term 2 of the flow balance of chamber B (a flow into B): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 85 --><ScalarVariable name="correction.flow_b_2_phase" valueReference="85" causality="parameter" variability="fixed" description="Correction term 2 of the flow balance of chamber B (a flow into B): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 86 --><ScalarVariable name="correction.force_1_form" valueReference="86" causality="parameter" variability="fixed" description="Correction term 1 of the rod's force balance (a force pushing the rod towards +y): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 87 --><ScalarVariable name="correction.force_1_coefficient" valueReference="87" causality="parameter" variability="fixed" description="Correction term 1 of the rod's force balance (a force pushing the rod towards +y): its coefficient (the form is dimensionless)">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 88 --><ScalarVariable name="correction.force_1_frequency" valueReference="88" causality="parameter" variability="fixed" description="Correction term 1 of the rod's force balance (a force pushing the rod towards +y): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 89 --><ScalarVariable name="correction.force_1_phase" valueReference="89" causality="parameter" variability="fixed" description="Correction term 1 of the rod's force balance (a force pushing the rod towards +y): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 90 --><ScalarVariable name="correction.force_2_form" valueReference="90" causality="parameter" variability="fixed" description="Correction term 2 of the rod's force balance (a force pushing the rod towards +y): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 91 --><ScalarVariable name="correction.force_2_coefficient" valueReference="91" causality="parameter" variability="fixed" description="Correction term 2 of the rod's force balance (a force pushing the rod towards +y): its coefficient (the form is dimensionless)">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- 92 --><ScalarVariable name="correction.force_2_frequency" valueReference="92" causality="parameter" variability="fixed" description="Correction term 2 of the rod's force balance (a force pushing the rod towards +y): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 93 --><ScalarVariable name="correction.force_2_phase" valueReference="93" causality="parameter" variability="fixed" description="Correction term 2 of the rod's force balance (a force pushing the rod towards +y): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 94 --><ScalarVariable name="correction.supply_1_form" valueReference="94" causality="parameter" variability="fixed" description="Correction term 1 of the supply (a pressure added at the valve's P port): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 95 --><ScalarVariable name="correction.supply_1_coefficient" valueReference="95" causality="parameter" variability="fixed" description="Correction term 1 of the supply (a pressure added at the valve's P port): its coefficient (the form is dimensionless)">
      <Real unit="Pa" start="0"/>
    </ScalarVariable>
    <!-- 96 --><ScalarVariable name="correction.supply_1_frequency" valueReference="96" causality="parameter" variability="fixed" description="Correction term 1 of the supply (a pressure added at the valve's P port): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 97 --><ScalarVariable name="correction.supply_1_phase" valueReference="97" causality="parameter" variability="fixed" description="Correction term 1 of the supply (a pressure added at the valve's P port): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 98 --><ScalarVariable name="correction.supply_2_form" valueReference="98" causality="parameter" variability="fixed" description="Correction term 2 of the supply (a pressure added at the valve's P port): its form, a code of the library in docs/diagnosis.md (0 = off)">
      <Integer start="0" min="0" max="9999"/>
    </ScalarVariable>
    <!-- 99 --><ScalarVariable name="correction.supply_2_coefficient" valueReference="99" causality="parameter" variability="fixed" description="Correction term 2 of the supply (a pressure added at the valve's P port): its coefficient (the form is dimensionless)">
      <Real unit="Pa" start="0"/>
    </ScalarVariable>
    <!-- 100 --><ScalarVariable name="correction.supply_2_frequency" valueReference="100" causality="parameter" variability="fixed" description="Correction term 2 of the supply (a pressure added at the valve's P port): frequency of a periodic form">
      <Real unit="Hz" start="0" min="0" max="1000"/>
    </ScalarVariable>
    <!-- 101 --><ScalarVariable name="correction.supply_2_phase" valueReference="101" causality="parameter" variability="fixed" description="Correction term 2 of the supply (a pressure added at the valve's P port): phase of a periodic form">
      <Real unit="rad" start="0" min="-10" max="10"/>
    </ScalarVariable>
    <!-- 102 --><ScalarVariable name="valve_command" valueReference="111" causality="input" variability="continuous" description="Valve command voltage (controller.mode = 0)">
      <Real unit="V" start="0.0"/>
    </ScalarVariable>
    <!-- 103 --><ScalarVariable name="position_reference" valueReference="112" causality="input" variability="continuous" description="Position reference (reference.kind = 0)">
      <Real unit="m" displayUnit="mm" start="0.0"/>
    </ScalarVariable>
    <!-- 104 --><ScalarVariable name="pto_force" valueReference="113" causality="input" variability="continuous" description="Load force of a co-simulated PTO, positive opposes positive motion">
      <Real unit="N" start="0.0"/>
    </ScalarVariable>
    <!-- 105 --><ScalarVariable name="position" valueReference="201" causality="output" variability="continuous" initial="calculated" description="Piston position y (0 = mid-stroke)">
      <Real nominal="0.1" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 106 --><ScalarVariable name="velocity" valueReference="202" causality="output" variability="continuous" initial="calculated" description="Piston velocity v">
      <Real nominal="0.1" unit="m/s"/>
    </ScalarVariable>
    <!-- 107 --><ScalarVariable name="spool_position" valueReference="203" causality="output" variability="continuous" initial="calculated" description="Spool position x_v">
      <Real nominal="0.001" unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 108 --><ScalarVariable name="spool_feedback" valueReference="204" causality="output" variability="continuous" initial="calculated" description="Spool LVDT signal x_v / k_s">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 109 --><ScalarVariable name="pressure_a" valueReference="205" causality="output" variability="continuous" initial="calculated" description="Chamber A pressure">
      <Real nominal="1e7" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 110 --><ScalarVariable name="pressure_b" valueReference="206" causality="output" variability="continuous" initial="calculated" description="Chamber B pressure">
      <Real nominal="1e7" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 111 --><ScalarVariable name="supply_pressure" valueReference="207" causality="output" variability="continuous" initial="calculated" description="Supply pressure p_S at the valve P port">
      <Real unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 112 --><ScalarVariable name="flow_a" valueReference="208" causality="output" variability="continuous" initial="calculated" description="Net valve flow into chamber A">
      <Real unit="m3/s" displayUnit="L/min"/>
    </ScalarVariable>
    <!-- 113 --><ScalarVariable name="flow_b" valueReference="209" causality="output" variability="continuous" initial="calculated" description="Net valve flow into chamber B">
      <Real unit="m3/s" displayUnit="L/min"/>
    </ScalarVariable>
    <!-- 114 --><ScalarVariable name="piston_force" valueReference="210" causality="output" variability="continuous" initial="calculated" description="Hydraulic force on the piston A_B p_B - A_A p_A">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- 115 --><ScalarVariable name="command" valueReference="211" causality="output" variability="continuous" initial="calculated" description="Valve command the last controller sample applied: at a communication point, what the valve was given over the step just ended">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- 116 --><ScalarVariable name="reference" valueReference="212" causality="output" variability="continuous" initial="calculated" description="Position reference r that the last controller sample followed (closed loop)">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 117 --><ScalarVariable name="tracking_error" valueReference="213" causality="output" variability="continuous" initial="calculated" description="Tracking error r - y that the last controller sample saw (closed loop)">
      <Real unit="m" displayUnit="mm"/>
    </ScalarVariable>
    <!-- 118 --><ScalarVariable name="pto_power" valueReference="214" causality="output" variability="continuous" initial="calculated" description="Power absorbed by the PTO, F_L v">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 119 --><ScalarVariable name="hydraulic_power" valueReference="215" causality="output" variability="continuous" initial="calculated" description="Hydraulic power drawn from the supply, p_S (Q_PA + Q_PB)">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- 120 --><ScalarVariable name="spool_velocity" valueReference="301" causality="local" variability="continuous" initial="calculated" description="Spool velocity dx_v/dt (a continuous state)">
      <Real unit="m/s" nominal="1"/>
    </ScalarVariable>
    <!-- 121 --><ScalarVariable name="pump_pressure" valueReference="302" causality="local" variability="continuous" initial="calculated" description="Pressure of the pump line volume (a continuous state with supply.model = 1; constant otherwise)">
      <Real unit="Pa" displayUnit="bar" nominal="1e7"/>
    </ScalarVariable>
    <!-- 122 --><ScalarVariable name="der(spool_position)" valueReference="401" causality="local" variability="continuous" initial="calculated" description="Spool velocity, as the state derivative">
      <Real unit="m/s" derivative="107"/>
    </ScalarVariable>
    <!-- 123 --><ScalarVariable name="der(spool_velocity)" valueReference="402" causality="local" variability="continuous" initial="calculated" description="Spool acceleration">
      <Real unit="m/s2" derivative="120"/>
    </ScalarVariable>
    <!-- 124 --><ScalarVariable name="der(pressure_a)" valueReference="403" causality="local" variability="continuous" initial="calculated" description="Rate of the chamber A pressure">
      <Real unit="Pa/s" derivative="109"/>
    </ScalarVariable>
    <!-- 125 --><ScalarVariable name="der(pressure_b)" valueReference="404" causality="local" variability="continuous" initial="calculated" description="Rate of the chamber B pressure">
      <Real unit="Pa/s" derivative="110"/>
    </ScalarVariable>
    <!-- 126 --><ScalarVariable name="der(position)" valueReference="405" causality="local" variability="continuous" initial="calculated" description="Piston velocity, as the state derivative">
      <Real unit="m/s" derivative="105"/>
    </ScalarVariable>
    <!-- 127 --><ScalarVariable name="der(velocity)" valueReference="406" causality="local" variability="continuous" initial="calculated" description="Piston acceleration">
      <Real unit="m/s2" derivative="106"/>
    </ScalarVariable>
    <!-- 128 --><ScalarVariable name="der(pump_pressure)" valueReference="407" causality="local" variability="continuous" initial="calculated" description="Rate of the pump line pressure">
      <Real unit="Pa/s" derivative="121"/>
    </ScalarVariable>
    <!-- 129 --><ScalarVariable name="valve.rated_flow" valueReference="501" causality="parameter" variability="fixed" description="Datasheet nominal flow Q_N of one fully open metering edge at valve.rated_pressure_drop: linear edges A_N s / (max_stroke - overlap) in place of the notched ones (0 = the notched edges of cylinder-rig geometry)">
      <Real unit="m3/s" displayUnit="L/min" start="0" min="0" max="0.01"/>
    </ScalarVariable>
    <!-- 130 --><ScalarVariable name="valve.rated_pressure_drop" valueReference="502" causality="parameter" variability="fixed" description="Pressure drop per metering edge at which the datasheet rates valve.rated_flow (commonly 35 bar, 70 bar across the valve)">
      <Real unit="Pa" displayUnit="bar" start="3500000" min="100000" max="35000000"/>
    </ScalarVariable>
    <!-- 131 --><ScalarVariable name="valve.compensator_margin" valueReference="503" causality="parameter" variability="fixed" description="Pressure compensator (load sensing): the drop it holds across each supply edge (0 = no compensator)">
      <Real unit="Pa" displayUnit="bar" start="0" min="0" max="10000000"/>
    </ScalarVariable>
    <!-- 132 --><ScalarVariable name="valve.float_centre_area" valueReference="504" causality="parameter" variability="fixed" description="Float (AB to T) centre: area of each port's edge to tank at the centre, closed beyond a tenth of the stroke (0 = closed centre)">
      <Real unit="m2" displayUnit="mm2" start="0" min="0" max="0.001"/>
    </ScalarVariable>
    <!-- 133 --><ScalarVariable name="counterbalance.line" valueReference="505" causality="parameter" variability="fixed" description="Counterbalance (load-holding) valve between a valve port and its chamber: 0 = none, 1 = line A, 2 = line B">
      <Integer start="0" min="0" max="2"/>
    </ScalarVariable>
    <!-- 134 --><ScalarVariable name="counterbalance.cracking_pressure" valueReference="506" causality="parameter" variability="fixed" description="Pressure (chamber plus pilot ratio times the other chamber) at which the counterbalance valve begins to open">
      <Real unit="Pa" displayUnit="bar" start="15000000" min="100000" max="50000000"/>
    </ScalarVariable>
    <!-- 135 --><ScalarVariable name="counterbalance.pilot_ratio" valueReference="507" causality="parameter" variability="fixed" description="Pilot ratio of the counterbalance valve: how much the other chamber's pressure helps open it">
      <Real start="3" min="0" max="20"/>
    </ScalarVariable>
    <!-- 136 --><ScalarVariable name="counterbalance.opening_range" valueReference="508" causality="parameter" variability="fixed" description="Pilot pressure span from cracking to fully open">
      <Real unit="Pa" displayUnit="bar" start="3000000" min="10000" max="50000000"/>
    </ScalarVariable>
    <!-- 137 --><ScalarVariable name="counterbalance.area" valueReference="509" causality="parameter" variability="fixed" description="Flow area of the fully open counterbalance valve (and of its check valve)">
      <Real unit="m2" displayUnit="mm2" start="2.0000000000000002e-05" min="1e-08" max="0.01"/>
    </ScalarVariable>
    <!-- 138 --><ScalarVariable name="counterbalance.volume" valueReference="510" causality="parameter" variability="fixed" description="Oil volume of the line between the valve port and the counterbalance valve">
      <Real unit="m3" displayUnit="L" start="2.0000000000000002e-05" min="1e-07" max="0.01"/>
    </ScalarVariable>
    <!-- 139 --><ScalarVariable name="port_pressure_a" valueReference="601" causality="output" variability="continuous" initial="calculated" description="Pressure at the valve's A port: the line pressure where line A has a counterbalance valve, the chamber A pressure otherwise">
      <Real nominal="1e7" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 140 --><ScalarVariable name="port_pressure_b" valueReference="602" causality="output" variability="continuous" initial="calculated" description="Pressure at the valve's B port: the line pressure where line B has a counterbalance valve, the chamber B pressure otherwise">
      <Real nominal="1e7" unit="Pa" displayUnit="bar"/>
    </ScalarVariable>
    <!-- 141 --><ScalarVariable name="line_pressure" valueReference="701" causality="local" variability="continuous" initial="calculated" description="Pressure of the line between the valve port and the counterbalance valve (a continuous state with counterbalance.line = 1 or 2; constant otherwise)">
      <Real unit="Pa" displayUnit="bar" nominal="1e7"/>
    </ScalarVariable>
    <!-- 142 --><ScalarVariable name="der(line_pressure)" valueReference="702" causality="local" variability="continuous" initial="calculated" description="Rate of the counterbalance line pressure">
      <Real unit="Pa/s" derivative="141"/>
    </ScalarVariable>
    <!-- 143 --><ScalarVariable name="friction.bristle_compliance" valueReference="801" causality="parameter" variability="fixed" description="Compliance 1/sigma_0 of the friction's bristles (LuGre, Canudas de Wit et al. 1995): how far the contact deflects per newton before it slides (0 = rigid bristles, the Stribeck friction of friction.coulomb and friction.static alone)">
      <Real unit="m/N" start="0" min="0" max="0.001"/>
    </ScalarVariable>
    <!-- 144 --><ScalarVariable name="friction.bristle_damping" valueReference="802" causality="parameter" variability="fixed" description="Damping sigma_1 of the bristles' deflection rate (LuGre micro-damping; used only with friction.bristle_compliance above 0)">
      <Real unit="N.s/m" start="0" min="0" max="1000000"/>
    </ScalarVariable>
    <!-- 145 --><ScalarVariable name="bristle_deflection" valueReference="803" causality="local" variability="continuous" initial="calculated" description="Deflection z of the friction's bristles (a continuous state with friction.bristle_compliance above 0; constant otherwise)">
      <Real unit="m" displayUnit="mm" nominal="1e-05"/>
    </ScalarVariable>
    <!-- 146 --><ScalarVariable name="der(bristle_deflection)" valueReference="804" causality="local" variability="continuous" initial="calculated" description="Rate of the bristles' deflection">
      <Real unit="m/s" derivative="145"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="105" dependencies="105"/>
      <Unknown index="106" dependencies="106"/>
      <Unknown index="107" dependencies="107"/>
      <Unknown index="108" dependencies="107"/>
      <Unknown index="109" dependencies="109"/>
      <Unknown index="110" dependencies="110"/>
      <Unknown index="111" dependencies="105 106 107 109 110 120 121 141"/>
      <Unknown index="112" dependencies="105 106 107 109 110 120 121 141"/>
      <Unknown index="113" dependencies="105 106 107 109 110 120 121 141"/>
      <Unknown index="114" dependencies="109 110"/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies="104 105 106 107 109 110 120 121 141"/>
      <Unknown index="119" dependencies="105 106 107 109 110 120 121 141"/>
      <Unknown index="139" dependencies="109 141"/>
      <Unknown index="140" dependencies="110 141"/>
    </Outputs>
    <Derivatives>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="142"/>
      <Unknown index="146"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="139"/>
      <Unknown index="140"/>
      <Unknown index="141"/>
      <Unknown index="142"/>
      <Unknown index="145"/>
      <Unknown index="146"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
