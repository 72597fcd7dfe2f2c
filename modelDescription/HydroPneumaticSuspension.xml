<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="HydroPneumaticSuspension" guid="{57df5a37-d7f9-6e2d-c33a-4675415bc434}" description="Left and right hydro-pneumatic struts of H. Su (1990), ch. 6: independent, interconnected, tunable (ideal and higher order), compliant" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="HydroPneumaticSuspension" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="m3/s">
      <BaseUnit m="3" s="-1"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="Pa.s">
      <BaseUnit kg="1" m="-1" s="-1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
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
  <DefaultExperiment startTime="0" stopTime="10" tolerance="0.001" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="z_l" valueReference="0" description="Left strut deflection from static equilibrium, extension positive" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="zdot_l" valueReference="1" description="Left strut deflection rate, extension positive" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="z_r" valueReference="2" description="Right strut deflection from static equilibrium, extension positive" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="zdot_r" valueReference="3" description="Right strut deflection rate, extension positive" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="f_l" valueReference="4" description="Left total dynamic strut force from static equilibrium, tension positive: -f_ds of (6.28), (6.78), (6.125)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="f_r" valueReference="5" description="Right total dynamic strut force from static equilibrium, tension positive: -f_ds of (6.29), (6.79), (6.126)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="p_1l" valueReference="6" description="Gauge pressure in chamber I (annulus) of the left strut; 0 (vented) for independent struts (6.61), (6.115)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="p_2l" valueReference="7" description="Gauge pressure in chamber II (full bore) of the left strut (6.72), (6.117)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="p_3l" valueReference="8" description="Gauge gas pressure in the left accumulator (6.21), (6.70), (6.119)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="p_1r" valueReference="9" description="Gauge pressure in chamber I of the right strut (6.62), (6.116)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="p_2r" valueReference="10" description="Gauge pressure in chamber II of the right strut (6.73), (6.118)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="p_3r" valueReference="11" description="Gauge gas pressure in the right accumulator (6.71), (6.120)" causality="output" variability="continuous" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="y_l" valueReference="12" description="Left valve spool displacement (6.129); 0 without spools (variants 1, 2, 3, 5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="y_r" valueReference="13" description="Right valve spool displacement (6.131); 0 without spools" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="Q_pipe_l" valueReference="14" description="Pipe flow from chamber II_l to chamber I_r (6.63), (6.92); 0 for independent struts" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="Q_pipe_r" valueReference="15" description="Pipe flow from chamber II_r to chamber I_l (6.64), (6.93); 0 for independent struts" causality="output" variability="continuous" initial="calculated">
      <Real unit="m3/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="X_stl" valueReference="16" description="Left static deflection from the charge state, compression positive (6.16), (6.38)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="X_str" valueReference="17" description="Right static deflection from the charge state, compression positive (6.16), (6.39)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="p_0l" valueReference="18" description="Static gauge pressure of the left strut (6.13) / of circuit II_l-III_l-I_r (6.30), (6.32)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="p_0r" valueReference="19" description="Static gauge pressure of the right strut (6.13) / of circuit II_r-III_r-I_l (6.31), (6.33)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="V_0l" valueReference="20" description="Static gas volume of the left accumulator (6.15), (6.34)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="V_0r" valueReference="21" description="Static gas volume of the right accumulator (6.15), (6.35)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="m3"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="p_23_0l" valueReference="22" description="Limiting pressure of the left valves in use: p_23_0_set if &gt; 0, else the tuning rule (variants 3, 4)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="p_23_0r" valueReference="23" description="Limiting pressure of the right valves in use (variants 3, 4)" causality="calculatedParameter" variability="fixed" initial="calculated">
      <Real unit="Pa"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="suspension_model" valueReference="24" description="Strut variant (ch. 6) [1 = independent, 2 = interconnected, 3 = tunable_ideal, 4 = tunable_higher_order, 5 = interconnected_compliant]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="5" start="2"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="W_l" valueReference="25" description="Static load on the left strut (6.14): m_1 g l_r/(l_l + l_r) with Table 6.1 (m_1 = 1460 kg, l_l = l_r = 0.6 m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="7161.3"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="W_r" valueReference="26" description="Static load on the right strut (6.14) with Table 6.1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N" start="7161.3"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="rho" valueReference="27" description="Fluid density (Tables 6.2-6.4)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg/m3" start="797"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="mu" valueReference="28" description="Absolute fluid viscosity of the laminar pipe law (6.42)-(6.44) (Table 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa.s" start="0.006"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="D" valueReference="29" description="Inside diameter of the connecting pipes (6.42) (Table 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.02"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="L" valueReference="30" description="Length of each connecting pipe (6.42) (Table 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.2"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="C_d" valueReference="31" description="Discharge coefficient of orifices and valve ports (6.18), (6.40), (6.90) (Tables 6.2, 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.7"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="gamma" valueReference="32" description="Polytropic exponent of the gas, in [1, 5/3] (6.15), (6.34) (Table 6.2)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.4"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="p_at" valueReference="33" description="Atmospheric pressure: gas laws on absolute pressure p + p_at (Table 6.2); 0 gives the thesis&apos;s literal equations" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="101300"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="A_cl" valueReference="34" description="Left piston area (Tables 6.2, 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.0095"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="A_cr" valueReference="35" description="Right piston area (Tables 6.2, 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.0095"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="A_rl" valueReference="36" description="Left rod area; chamber I is the annulus A_cl - A_rl (Table 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.005"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="A_rr" valueReference="37" description="Right rod area (Table 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.005"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="a_1l" valueReference="38" description="Left strut-to-accumulator orifice area of the independent strut (6.18) (Table 6.2); variant 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="5.1e-5"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="a_1r" valueReference="39" description="Right orifice area of the independent strut (6.18) (Table 6.2); variant 1" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="5.1e-5"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="a_2l" valueReference="40" description="Left strut-to-accumulator orifice area of the interconnected strut (6.40), (6.88) (Table 6.3); variants 2-5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="5.1e-5"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="a_2r" valueReference="41" description="Right orifice area of the interconnected strut (6.41), (6.89) (Table 6.3); variants 2-5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="5.1e-5"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="p_al" valueReference="42" description="Left accumulator charge pressure, gauge (Tables 6.2, 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="1200000"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="p_ar" valueReference="43" description="Right accumulator charge pressure, gauge (Tables 6.2, 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="1200000"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="V_al" valueReference="44" description="Left accumulator charge gas volume (Tables 6.2, 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" start="0.0015"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="V_ar" valueReference="45" description="Right accumulator charge gas volume (Tables 6.2, 6.3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" start="0.0015"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="beta_e" valueReference="46" description="Effective bulk modulus (6.98) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="6.9e8"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="a_rl" valueReference="47" description="Left spool end area (6.90), (6.129) (Table 6.4); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.00055"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="a_rr" valueReference="48" description="Right spool end area (6.91), (6.131) (Table 6.4); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0.00055"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="m_rl" valueReference="49" description="Left spool mass (6.129) (Table 6.4); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="0.05"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="m_rr" valueReference="50" description="Right spool mass (6.131) (Table 6.4); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="0.05"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="k_rl" valueReference="51" description="Left valve spring rate (6.129), (4.15) (Table 6.4); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="3000"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="k_rr" valueReference="52" description="Right valve spring rate (6.131), (4.15) (Table 6.4); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N/m" start="3000"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="c_rl" valueReference="53" description="Left spool viscous damping (6.129) (Table 6.4); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="9.7"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="c_rr" valueReference="54" description="Right spool viscous damping (6.131) (Table 6.4); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" start="9.7"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="V_r01l" valueReference="55" description="Equivalent pipe volume added to chamber I_l (6.99) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" start="5e-5"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="V_r02l" valueReference="56" description="Equivalent pipe volume added to chamber II_l (6.107) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" start="5e-5"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="V_r01r" valueReference="57" description="Equivalent pipe volume added to chamber I_r (6.100) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" start="5e-5"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="V_r02r" valueReference="58" description="Equivalent pipe volume added to chamber II_r (6.108) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" start="5e-5"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="l_1l" valueReference="59" description="Length of chamber I_l at the charge state (6.99) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="l_1r" valueReference="60" description="Length of chamber I_r at the charge state (6.100) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="l_2l" valueReference="61" description="Length of chamber II_l at the charge state (6.107) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="l_2r" valueReference="62" description="Length of chamber II_r at the charge state (6.108) (Table 6.4); variants 4, 5" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.25"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="R_r" valueReference="63" description="Valve port arc radius (4.31)-(4.40) (Table 4.2; Table 6.4 gives none); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0025"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="L_r" valueReference="64" description="Distance between the port arc centres (4.35)-(4.40) (Table 4.2); variant 4" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.02"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="nu" valueReference="65" description="Tuning factor of the limiting pressure (3.37): p_23_0 = nu gamma (p_0 + p_at) alpha X_1 / V_0 (alpha = A_r, A_c independent)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="X_1" valueReference="66" description="Design amplitude of the tuning rule: equivalent vertical excitation (6.138) of X_1r = 0.025 m (section 6.7)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.0125"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="p_23_0_set" valueReference="67" description="Limiting pressure p_23_0 of both sides set directly when &gt; 0; 0 uses the tuning rule (not a thesis quantity)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Pa" start="0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="conserve_mass" valueReference="68" description="Variants 4, 5: liquid mass balance instead of the thesis&apos;s volume balance (6.115)-(6.122), which creates liquid at -(loop integral of V dp)/beta_e per dissipative cycle (slow ride-height drift); not a thesis option" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="6" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="7" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="8" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="11" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="16" dependencies="2" dependenciesKind="dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="1 2 3 4 25 26 27 28 29 30 31 32 33 34 35 36 37 38 39 41 42 43 44 45 46 66 67 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="1 2 3 4 25 26 27 28 29 30 31 32 33 34 35 36 37 38 40 41 42 43 44 45 46 66 67 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="7" dependencies="1 2 3 4 25 26 27 28 29 30 31 32 33 34 35 36 37 38 42 44 46 66 67 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="1 2 3 4 25 26 27 28 32 33 34 35 36 37 38 39 41 43 45 66 67 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 3 25 26 27 33 34 35 36 37 38 43 45" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 4 25 26 27 28 29 30 31 32 33 34 35 36 37 38 41 43 45 66 67 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="1 2 3 4 25 26 27 28 32 33 34 35 36 37 38 40 42 44 46 66 67 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 3 25 26 27 33 34 35 36 37 38 44 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies=""/>
      <Unknown index="15" dependencies="4 25 36 38" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="16" dependencies="2 25 35 37" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="17" dependencies="25 26 27 33 34 35 36 37 38 43 44 45 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies="25 26 27 33 34 35 36 37 38 43 44 45 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="19" dependencies="25 26 27 35 36 37 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="20" dependencies="25 26 27 35 36 37 38" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="21" dependencies="25 26 27 33 34 35 36 37 38 43 45" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="22" dependencies="25 26 27 33 34 35 36 37 38 44 46" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="23" dependencies="25 26 27 33 34 35 36 37 38 43 45 66 67 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="24" dependencies="25 26 27 33 34 35 36 37 38 44 46 66 67 68" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
