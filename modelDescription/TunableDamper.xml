<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TunableDamper" guid="{6bdc6579-9706-1872-8485-aa64633ca747}" description="Monotube hydraulic damper with gas spring of H. Su (1990): fixed orifice, ideal tunable pressure-limited, semi-active on-off I and II (ch. 3); higher-order relief-valve damper with compliance, with valves active or closed (ch. 4)" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TunableDamper" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Events and informational messages of the model"/>
    <Category name="logStatusWarning" description="Messages with status fmi2Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi2Discard"/>
    <Category name="logStatusError" description="Messages with status fmi2Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi2Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2" tolerance="0.0003" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="z" valueReference="0" description="Relative displacement across the damper from static equilibrium, extension positive: z = x - x_1 (3.3)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="zdot" valueReference="1" description="Relative velocity across the damper, extension positive (3.3)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="xdot" valueReference="2" description="Absolute velocity of the upper (sprung) mass; used by on-off scheme II only (3.27)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="f" valueReference="3" description="Total dynamic damper force from static equilibrium, tension positive: f = f_d + f_a (3.1), (3.4), (4.1), (5.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="f_d" valueReference="4" description="Damping force f_d = p_12 A_p + p_32 A_r (3.10), (3.23), (3.25), (3.27), (3.31), (4.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="f_a" valueReference="5" description="Gas-spring force f_a = (p_0 - p_3) A_r (3.21), (3.24), (4.4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="p_1" valueReference="6" description="Absolute pressure in chamber I (rod side)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="p_2" valueReference="7" description="Absolute pressure in chamber II (full bore)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="p_3" valueReference="8" description="Absolute gas pressure in chamber III (3.19), (4.43)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="p_12" valueReference="9" description="Pressure differential across the piston p_1 - p_2 (3.17), limited by (3.31)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="y_c" valueReference="10" description="Compression relief-valve spool displacement (4.6); 0 for variants 1-4" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="y_e" valueReference="11" description="Extension relief-valve spool displacement (4.7); 0 for variants 1-4" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="a_e" valueReference="12" description="Relief-valve opening area (4.31)-(4.40); 0 for variants 1-4" causality="output" variability="continuous" initial="calculated">
      <Real unit="m2"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="X_st" valueReference="13" description="Static deflection, compression positive (3.5), (3.7)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="p_0" valueReference="14" description="Static absolute gas and fluid pressure (3.6)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="V_0" valueReference="15" description="Static gas volume (3.6), (3.7)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="p_12_0" valueReference="16" description="Limiting pressure (p_12)_0 in use: p_12_0_set if &gt; 0, else the tuning rule nu k X_1 / alpha (3.36), (3.37)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="damper_model" valueReference="17" description="Damper variant (ch. 3, 4) [1 = fixed_orifice, 2 = ideal_pressure_limited, 3 = on_off_I, 4 = on_off_II, 5 = higher_order_tunable, 6 = higher_order_fixed_orifice]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="6" start="2"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="m" valueReference="18" description="Static load mass of the static balance (3.5) and the tuning rule (Table 4.1; Table 3.1: 65)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="365"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="k" valueReference="19" description="Parallel spring stiffness of the static balance (3.5) and the tuning rule (3.37) (Table 4.1; Table 3.1: 4000)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="N/m" start="18730"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="rho" valueReference="20" description="Fluid mass density (3.11), (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg/m3" start="797"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="A_p" valueReference="21" description="Area of the piston on the rod side (chamber I annulus) (Table 4.1; Table 3.1: 2.03e-3)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m2" start="0.0025"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="A_r" valueReference="22" description="Rod cross-section area (Table 4.1; Table 3.1: 1.27e-4)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m2" start="0.000314"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="C_d1" valueReference="23" description="Discharge coefficient of the piston orifices (3.11) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" max="1" start="0.7"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="C_d2" valueReference="24" description="Discharge coefficient of the cylinder orifice (3.12) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" max="1" start="0.7"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="a_1" valueReference="25" description="Area of one piston orifice (3.11) (Table 4.1; Table 3.1: 1.35e-5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m2" start="3.14e-6"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="a_2" valueReference="26" description="Area of the cylinder orifice (3.12) (Table 4.1; Table 3.1: 1.35e-5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m2" start="6.28e-6"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="n" valueReference="27" description="Number of piston orifices (3.11) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" start="4"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="gamma" valueReference="28" description="Polytropic exponent of the gas (3.6), (3.19) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1" max="1.6666666666666667" start="1.4"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="p_a" valueReference="29" description="Absolute gas charge pressure at V_a (3.6) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="Pa" start="1500000"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="V_a" valueReference="30" description="Gas charge volume (3.6), (3.7) (Table 4.1; Table 3.1: 2.8e-4)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m3" start="0.0003"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="p_at" valueReference="31" description="Atmospheric pressure on the rod end, static balance (3.5) only (Tables 3.1, 4.1); 0 gives the thesis&apos;s literal (3.5)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="Pa" start="101300"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="nu" valueReference="32" description="Tuning factor of the limiting pressure (3.37); nu = 1 is the rule (3.36) of section 3.7" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" start="1"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="X_1" valueReference="33" description="Design amplitude of the tuning rule (3.36), (3.37) (Tables 3.1, 4.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m" start="0.05"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="p_12_0_set" valueReference="34" description="Limiting pressure (p_12)_0 set directly when &gt; 0; 0 uses the tuning rule (3.37) (not a thesis quantity)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="Pa" start="0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="epsilon" valueReference="35" description="Force-reduction coefficient of the on-off &apos;off&apos; state (3.25), (3.27), in [0, 1]; not given in the thesis, calibrated on section 3.7" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="1" start="0.3"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="l" valueReference="36" description="Damper stroke (4.25) (Table 4.1); the admissible z is [X_st - l, X_st]" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m" start="0.4"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="g" valueReference="37" description="Gravitational acceleration of the static balance (3.5) (not stated in the thesis)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="u_t" valueReference="38" description="Laminar-turbulent transition jet velocity of the regularized orifice law (not in the thesis); 0 gives the pure square-root law (3.11), (3.12) in variants 1-4 and the default 0.10 m/s (Re_t = 10) in variants 5, 6, which need a finite slope" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="beta_e1" valueReference="39" description="Effective bulk modulus of chamber I (4.18), (4.19) (Table 4.2); variants 5, 6" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="Pa" start="6.9e8"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="beta_e2" valueReference="40" description="Effective bulk modulus of chamber II (4.23), (4.24) (Table 4.2); variants 5, 6" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="Pa" start="6.9e8"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="V_ro" valueReference="41" description="Equivalent volume of the connecting pipes, in each of chambers I and II (4.20), (4.25) (Table 4.2); variants 5, 6" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m3" start="5e-6"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="conserve_mass" valueReference="42" description="Variants 5, 6: liquid mass balance instead of the thesis&apos;s volume balances (4.21), (4.26), which create liquid at -(loop integral of V dp)/beta_e per dissipative cycle (drifting mean deflection and gas force); not a thesis option" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="m_r_c" valueReference="43" description="Spool mass of the compression relief valve (4.6) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="0.056"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="k_r_c" valueReference="44" description="Spring stiffness of the compression relief valve (4.6), (4.15) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="N/m" start="2000"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="c_r_c" valueReference="45" description="Viscous damping of the compression relief-valve spool (4.6) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N.s/m" start="8.5"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="a_r_c" valueReference="46" description="Spool end area of the compression relief valve (4.8), (4.14) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m2" start="0.0002"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="R_r_c" valueReference="47" description="Port arc radius of the compression relief valve (4.31)-(4.40) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m" start="0.0025"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="L_r_c" valueReference="48" description="Distance between the port arc centres of the compression relief valve (4.35)-(4.40) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="m" start="0.02"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="C_dr_c" valueReference="49" description="Discharge coefficient of the compression relief-valve opening (4.14) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" max="1" start="0.7"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="y_max_c" valueReference="50" description="Spool stop of the compression relief valve: travel beyond the overlap Y_0 (4.15); not in the thesis, default L_r + 2 R_r (port fully open, (4.40)) + 8 mm; variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m" start="0.033"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="p_12_0_set_c" valueReference="51" description="Preset pressure (p_12)_0 of the compression relief valve, setting its overlap Y_0 = (p_12)_0 a_r / k_r (4.15), when &gt; 0; 0 uses p_12_0; variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="Pa" start="0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="m_r_e" valueReference="52" description="Spool mass of the extension relief valve (4.7) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="0.056"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="k_r_e" valueReference="53" description="Spring stiffness of the extension relief valve (4.7), (4.15) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="N/m" start="2000"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="c_r_e" valueReference="54" description="Viscous damping of the extension relief-valve spool (4.7) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N.s/m" start="8.5"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="a_r_e" valueReference="55" description="Spool end area of the extension relief valve (4.9), (4.14) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m2" start="0.0002"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="R_r_e" valueReference="56" description="Port arc radius of the extension relief valve (4.31)-(4.40) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m" start="0.0025"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="L_r_e" valueReference="57" description="Distance between the port arc centres of the extension relief valve (4.35)-(4.40) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="m" start="0.02"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="C_dr_e" valueReference="58" description="Discharge coefficient of the extension relief-valve opening (4.14) (Table 4.2); variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" max="1" start="0.7"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="y_max_e" valueReference="59" description="Spool stop of the extension relief valve: travel beyond the overlap Y_0 (4.15); not in the thesis, default L_r + 2 R_r (port fully open, (4.40)) + 8 mm; variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m" start="0.033"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="p_12_0_set_e" valueReference="60" description="Preset pressure (p_12)_0 of the extension relief valve, setting its overlap Y_0 = (p_12)_0 a_r / k_r (4.15), when &gt; 0; 0 uses p_12_0; variant 5" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="Pa" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="5" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="6" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="8" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="9" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="10" dependencies="1 2 3" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies="1 2 3 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="5" dependencies="1 2 3 18 20 21 22 23 24 25 26 27 28 33 34 35 36 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="1 18 19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="7" dependencies="1 2 3 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="1 2 3 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33 34 35 36 38 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 18 19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 18 20 21 22 23 24 25 26 27 28 33 34 35 36 39" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="16" dependencies="19 20 23 29 30 31 32 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="20 22 23 24 25 26 27 28 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
