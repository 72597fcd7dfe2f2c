<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="TunableDamper" instantiationToken="{6bdc6579-9706-1872-8485-aa64633ca747}" description="Monotube hydraulic damper with gas spring of H. Su (1990): fixed orifice, ideal tunable pressure-limited, semi-active on-off I and II (ch. 3); higher-order relief-valve damper with compliance, with valves active or closed (ch. 4)" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="TunableDamper" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="Pa">
      <BaseUnit kg="1" m="-1" s="-2"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="DamperModel" description="Damper variant of chapters 3 and 4">
      <Item name="fixed_orifice" value="1" description="Passive fixed-orifice damper with gas spring (3.22)-(3.24)"/>
      <Item name="ideal_pressure_limited" value="2" description="Ideal tunable pressure-limited damper (3.29)-(3.31), (3.37)"/>
      <Item name="on_off_I" value="3" description="Semi-active on-off scheme I, relative-displacement switching (3.25)"/>
      <Item name="on_off_II" value="4" description="Semi-active on-off scheme II, skyhook-type switching (3.27)"/>
      <Item name="higher_order_tunable" value="5" description="Higher-order tunable damper: relief-valve dynamics and compliance (4.1)-(4.44)"/>
      <Item name="higher_order_fixed_orifice" value="6" description="Higher-order fixed-orifice damper: compliance, relief valves closed (4.1)-(4.44)"/>
    </EnumerationType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events and informational messages of the model"/>
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Messages with status fmi3Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" tolerance="0.0003" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="z" valueReference="1" description="Relative displacement across the damper from static equilibrium, extension positive: z = x - x_1 (3.3)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="zdot" valueReference="2" description="Relative velocity across the damper, extension positive (3.3)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="xdot" valueReference="3" description="Absolute velocity of the upper (sprung) mass; used by on-off scheme II only (3.27)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="f" valueReference="4" description="Total dynamic damper force from static equilibrium, tension positive: f = f_d + f_a (3.1), (3.4), (4.1), (5.1)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_d" valueReference="5" description="Damping force f_d = p_12 A_p + p_32 A_r (3.10), (3.23), (3.25), (3.27), (3.31), (4.5)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="f_a" valueReference="6" description="Gas-spring force f_a = (p_0 - p_3) A_r (3.21), (3.24), (4.4)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="p_1" valueReference="7" description="Absolute pressure in chamber I (rod side)" causality="output" variability="continuous" initial="calculated" unit="Pa"/>
    <Float64 name="p_2" valueReference="8" description="Absolute pressure in chamber II (full bore)" causality="output" variability="continuous" initial="calculated" unit="Pa"/>
    <Float64 name="p_3" valueReference="9" description="Absolute gas pressure in chamber III (3.19), (4.43)" causality="output" variability="continuous" initial="calculated" unit="Pa"/>
    <Float64 name="p_12" valueReference="10" description="Pressure differential across the piston p_1 - p_2 (3.17), limited by (3.31)" causality="output" variability="continuous" initial="calculated" unit="Pa"/>
    <Float64 name="y_c" valueReference="11" description="Compression relief-valve spool displacement (4.6); 0 for variants 1-4" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="y_e" valueReference="12" description="Extension relief-valve spool displacement (4.7); 0 for variants 1-4" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="a_e" valueReference="13" description="Relief-valve opening area (4.31)-(4.40); 0 for variants 1-4" causality="output" variability="continuous" initial="calculated" unit="m2"/>
    <Float64 name="X_st" valueReference="14" description="Static deflection, compression positive (3.5), (3.7)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m"/>
    <Float64 name="p_0" valueReference="15" description="Static absolute gas and fluid pressure (3.6)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="Pa"/>
    <Float64 name="V_0" valueReference="16" description="Static gas volume (3.6), (3.7)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="m3"/>
    <Float64 name="p_12_0" valueReference="17" description="Limiting pressure (p_12)_0 in use: p_12_0_set if &gt; 0, else the tuning rule nu k X_1 / alpha (3.36), (3.37)" causality="calculatedParameter" variability="fixed" initial="calculated" unit="Pa"/>
    <Enumeration name="damper_model" valueReference="18" description="Damper variant (ch. 3, 4)" causality="parameter" variability="fixed" initial="exact" declaredType="DamperModel" start="2"/>
    <Float64 name="m" valueReference="19" description="Static load mass of the static balance (3.5) and the tuning rule (Table 4.1; Table 3.1: 65)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="365"/>
    <Float64 name="k" valueReference="20" description="Parallel spring stiffness of the static balance (3.5) and the tuning rule (3.37) (Table 4.1; Table 3.1: 4000)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="N/m" start="18730"/>
    <Float64 name="rho" valueReference="21" description="Fluid mass density (3.11), (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg/m3" start="797"/>
    <Float64 name="A_p" valueReference="22" description="Area of the piston on the rod side (chamber I annulus) (Table 4.1; Table 3.1: 2.03e-3)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m2" start="0.0025"/>
    <Float64 name="A_r" valueReference="23" description="Rod cross-section area (Table 4.1; Table 3.1: 1.27e-4)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m2" start="0.000314"/>
    <Float64 name="C_d1" valueReference="24" description="Discharge coefficient of the piston orifices (3.11) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" max="1" start="0.7"/>
    <Float64 name="C_d2" valueReference="25" description="Discharge coefficient of the cylinder orifice (3.12) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" max="1" start="0.7"/>
    <Float64 name="a_1" valueReference="26" description="Area of one piston orifice (3.11) (Table 4.1; Table 3.1: 1.35e-5)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m2" start="3.14e-6"/>
    <Float64 name="a_2" valueReference="27" description="Area of the cylinder orifice (3.12) (Table 4.1; Table 3.1: 1.35e-5)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m2" start="6.28e-6"/>
    <Int32 name="n" valueReference="28" description="Number of piston orifices (3.11) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact" min="1" start="4"/>
    <Float64 name="gamma" valueReference="29" description="Polytropic exponent of the gas (3.6), (3.19) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact" min="1" max="1.6666666666666667" start="1.4"/>
    <Float64 name="p_a" valueReference="30" description="Absolute gas charge pressure at V_a (3.6) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="Pa" start="1500000"/>
    <Float64 name="V_a" valueReference="31" description="Gas charge volume (3.6), (3.7) (Table 4.1; Table 3.1: 2.8e-4)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m3" start="0.0003"/>
    <Float64 name="p_at" valueReference="32" description="Atmospheric pressure on the rod end, static balance (3.5) only (Tables 3.1, 4.1); 0 gives the thesis&apos;s literal (3.5)" causality="parameter" variability="fixed" initial="exact" min="0" unit="Pa" start="101300"/>
    <Float64 name="nu" valueReference="33" description="Tuning factor of the limiting pressure (3.37); nu = 1 is the rule (3.36) of section 3.7" causality="parameter" variability="fixed" initial="exact" min="1e-60" start="1"/>
    <Float64 name="X_1" valueReference="34" description="Design amplitude of the tuning rule (3.36), (3.37) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m" start="0.05"/>
    <Float64 name="p_12_0_set" valueReference="35" description="Limiting pressure (p_12)_0 set directly when &gt; 0; 0 uses the tuning rule (3.37) (not a thesis quantity)" causality="parameter" variability="fixed" initial="exact" min="0" unit="Pa" start="0"/>
    <Float64 name="epsilon" valueReference="36" description="Force-reduction coefficient of the on-off &apos;off&apos; state (3.25), (3.27), in [0, 1]; not given in the thesis, calibrated on section 3.7" causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0.3"/>
    <Float64 name="l" valueReference="37" description="Damper stroke (4.25) (Table 4.1); the admissible z is [X_st - l, X_st]" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m" start="0.4"/>
    <Float64 name="g" valueReference="38" description="Gravitational acceleration of the static balance (3.5) (not stated in the thesis)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m/s2" start="9.81"/>
    <Float64 name="u_t" valueReference="39" description="Laminar-turbulent transition jet velocity of the regularized orifice law (not in the thesis); 0 gives the pure square-root law (3.11), (3.12) in variants 1-4 and the default 0.10 m/s (Re_t = 10) in variants 5, 6, which need a finite slope" causality="parameter" variability="fixed" initial="exact" min="0" unit="m/s" start="0"/>
    <Float64 name="beta_e1" valueReference="40" description="Effective bulk modulus of chamber I (4.18), (4.19) (Table 4.2); variants 5, 6" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="Pa" start="6.9e8"/>
    <Float64 name="beta_e2" valueReference="41" description="Effective bulk modulus of chamber II (4.23), (4.24) (Table 4.2); variants 5, 6" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="Pa" start="6.9e8"/>
    <Float64 name="V_ro" valueReference="42" description="Equivalent volume of the connecting pipes, in each of chambers I and II (4.20), (4.25) (Table 4.2); variants 5, 6" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m3" start="5e-6"/>
    <Boolean name="conserve_mass" valueReference="43" description="Variants 5, 6: liquid mass balance instead of the thesis&apos;s volume balances (4.21), (4.26), which create liquid at -(loop integral of V dp)/beta_e per dissipative cycle (drifting mean deflection and gas force); not a thesis option" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="m_r_c" valueReference="44" description="Spool mass of the compression relief valve (4.6) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="0.056"/>
    <Float64 name="k_r_c" valueReference="45" description="Spring stiffness of the compression relief valve (4.6), (4.15) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="N/m" start="2000"/>
    <Float64 name="c_r_c" valueReference="46" description="Viscous damping of the compression relief-valve spool (4.6) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="0" unit="N.s/m" start="8.5"/>
    <Float64 name="a_r_c" valueReference="47" description="Spool end area of the compression relief valve (4.8), (4.14) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m2" start="0.0002"/>
    <Float64 name="R_r_c" valueReference="48" description="Port arc radius of the compression relief valve (4.31)-(4.40) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m" start="0.0025"/>
    <Float64 name="L_r_c" valueReference="49" description="Distance between the port arc centres of the compression relief valve (4.35)-(4.40) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="0" unit="m" start="0.02"/>
    <Float64 name="C_dr_c" valueReference="50" description="Discharge coefficient of the compression relief-valve opening (4.14) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" max="1" start="0.7"/>
    <Float64 name="y_max_c" valueReference="51" description="Spool stop of the compression relief valve: travel beyond the overlap Y_0 (4.15); not in the thesis, default L_r + 2 R_r (port fully open, (4.40)) + 8 mm; variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m" start="0.033"/>
    <Float64 name="p_12_0_set_c" valueReference="52" description="Preset pressure (p_12)_0 of the compression relief valve, setting its overlap Y_0 = (p_12)_0 a_r / k_r (4.15), when &gt; 0; 0 uses p_12_0; variant 5" causality="parameter" variability="fixed" initial="exact" min="0" unit="Pa" start="0"/>
    <Float64 name="m_r_e" valueReference="53" description="Spool mass of the extension relief valve (4.7) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="0.056"/>
    <Float64 name="k_r_e" valueReference="54" description="Spring stiffness of the extension relief valve (4.7), (4.15) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="N/m" start="2000"/>
    <Float64 name="c_r_e" valueReference="55" description="Viscous damping of the extension relief-valve spool (4.7) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="0" unit="N.s/m" start="8.5"/>
    <Float64 name="a_r_e" valueReference="56" description="Spool end area of the extension relief valve (4.9), (4.14) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m2" start="0.0002"/>
    <Float64 name="R_r_e" valueReference="57" description="Port arc radius of the extension relief valve (4.31)-(4.40) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m" start="0.0025"/>
    <Float64 name="L_r_e" valueReference="58" description="Distance between the port arc centres of the extension relief valve (4.35)-(4.40) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="0" unit="m" start="0.02"/>
    <Float64 name="C_dr_e" valueReference="59" description="Discharge coefficient of the extension relief-valve opening (4.14) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" max="1" start="0.7"/>
    <Float64 name="y_max_e" valueReference="60" description="Spool stop of the extension relief valve: travel beyond the overlap Y_0 (4.15); not in the thesis, default L_r + 2 R_r (port fully open, (4.40)) + 8 mm; variant 5" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m" start="0.033"/>
    <Float64 name="p_12_0_set_e" valueReference="61" description="Preset pressure (p_12)_0 of the extension relief valve, setting its overlap Y_0 = (p_12)_0 a_r / k_r (4.15), when &gt; 0; 0 uses p_12_0; variant 5" causality="parameter" variability="fixed" initial="exact" min="0" unit="Pa" start="0"/>
    <Float64 name="time" valueReference="62" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="5" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="6" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="7" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="8" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="9" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="10" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies="1 2 3 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="5" dependencies="1 2 3 18 20 21 22 23 24 25 26 27 28 33 34 35 36 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="1 18 19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies="1 2 3 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="8" dependencies="1 2 3 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies="1 18 19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="10" dependencies="1 2 3 18 20 21 22 23 24 25 26 27 28 33 34 35 36 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="11" dependencies=""/>
    <InitialUnknown valueReference="12" dependencies=""/>
    <InitialUnknown valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="14" dependencies="19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="15" dependencies="19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="16" dependencies="19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="17" dependencies="20 22 23 24 25 26 27 28 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
