<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="TireRoad" guid="{22b9f5f4-8614-b4fc-ec73-66e4df890cc5}" description="Point-contact tire with the road inputs of H. Su (1990): harmonic, rounded step, half-round bump, random road, external" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="TireRoad" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="m3/cycle">
      <BaseUnit m="3"/>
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
  <DefaultExperiment startTime="0" stopTime="2" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="x_u" valueReference="0" description="Vertical displacement of the wheel contact point from static equilibrium (5.2)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="xdot_u" valueReference="1" description="Vertical velocity of the wheel contact point (5.2)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="x_r_in" valueReference="2" description="Road elevation, used when road = external" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="xdot_r_in" valueReference="3" description="Road velocity, used when road = external" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="f" valueReference="4" description="Tire dynamic force, positive in tension: k_t (x_u - x_r) + c_t (xdot_u - xdot_r) (5.2, 5.5, 6.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="x_r" valueReference="5" description="Road elevation under the tire" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="xdot_r" valueReference="6" description="Road elevation rate under the tire" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="xddot_r" valueReference="7" description="Road elevation acceleration under the tire" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="contact" valueReference="8" description="False while the tire has lifted off (lift_off on)" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="k_t" valueReference="9" description="Tire stiffness (Table 5.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N/m" start="160000"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="c_t" valueReference="10" description="Tire damping (Table 5.1: negligible; Table 5.2: 800, Table 6.1: 200)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N.s/m" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="lift_off" valueReference="11" description="When true the tire cannot pull: the dynamic force is limited to F_static" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="F_static" valueReference="12" description="Static tire load (Table 5.1: (m_s + m_u) g), the lift-off limit" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N" start="2707.56"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="road" valueReference="13" description="Road input under the tire [1 = flat, 2 = harmonic, 3 = rounded_step, 4 = half_round_bump, 5 = random, 6 = external]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="6" start="1"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="X_1" valueReference="14" description="Harmonic amplitude (section 5.3.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="m" start="0.0186"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="f_exc" valueReference="15" description="Harmonic frequency, or start frequency of the sweep" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="Hz" start="1"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="f_end" valueReference="16" description="End frequency of a logarithmic sweep (0: no sweep)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="Hz" start="0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="t_sweep" valueReference="17" description="Duration of the logarithmic sweep (0: no sweep)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="X_max" valueReference="18" description="Rounded step height (3.38)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="m" start="0.025"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="eta" valueReference="19" description="Shock severity parameter of the rounded step (3.38)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" start="10"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="omega_n" valueReference="20" description="Natural frequency scaling the rounded step (3.38); default sqrt(k/m) of Table 3.1" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="rad/s" start="7.844645405527362"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="r" valueReference="21" description="Half-round bump radius (5.11)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m" start="0.1016"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="u_0" valueReference="22" description="Initial position of the contact point relative to the bump centre (5.10)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-0.2524"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="v" valueReference="23" description="Vehicle speed (5.10, 5.34, 5.36)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m/s" start="20"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="r_f" valueReference="24" description="Radius of the tangent fillet rounding the bump edges (not in the thesis: keeps the slope finite)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="m" start="0.01"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="S_0" valueReference="25" description="Road roughness coefficient s(mu_0) (5.33, Table 5.3)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="m3/cycle" start="0.0002528"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="w_1" valueReference="26" description="Waviness exponent below mu_0 (5.33, Table 5.3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="2.1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="w_2" valueReference="27" description="Waviness exponent above mu_0 (5.33, Table 5.3)" causality="parameter" variability="fixed" initial="exact">
      <Real start="1.4"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="f_min" valueReference="28" description="Lowest temporal frequency of the random road" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="Hz" start="0.5"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="f_max" valueReference="29" description="Highest temporal frequency of the random road" causality="parameter" variability="fixed" initial="exact">
      <Real unit="Hz" start="25"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="n_freq" valueReference="30" description="Number of sinusoids of the random road (5.30)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="100000" start="200"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="seed" valueReference="31" description="Seed of the random phases" causality="parameter" variability="fixed" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="delay" valueReference="32" description="The profile is evaluated at t - delay (rear wheel following the front, 5.36)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="3" dependenciesKind="dependent"/>
      <Unknown index="7" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="1 2 3 4 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="6" dependencies="3 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="7" dependencies="4 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="8" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 2 3 4 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
