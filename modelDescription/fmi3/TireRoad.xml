<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="TireRoad" instantiationToken="{22b9f5f4-8614-b4fc-ec73-66e4df890cc5}" description="Point-contact tire with the road inputs of H. Su (1990): harmonic, rounded step, half-round bump, random road, external" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="TireRoad" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
  <TypeDefinitions>
    <EnumerationType name="RoadKind" description="Road input under the tire">
      <Item name="flat" value="1" description="No excitation"/>
      <Item name="harmonic" value="2" description="X_1 sin(2 pi f t), optional logarithmic sweep to f_end over t_sweep"/>
      <Item name="rounded_step" value="3" description="Rounded step (3.38)"/>
      <Item name="half_round_bump" value="4" description="Half-round bump (5.10, 5.11) with filleted edges"/>
      <Item name="random" value="5" description="Random road from the PSD (5.33, 5.34), sum of sinusoids (5.29, 5.30)"/>
      <Item name="external" value="6" description="Road taken from the inputs x_r_in, xdot_r_in"/>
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
  <DefaultExperiment startTime="0" stopTime="2" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="x_u" valueReference="1" description="Vertical displacement of the wheel contact point from static equilibrium (5.2)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="xdot_u" valueReference="2" description="Vertical velocity of the wheel contact point (5.2)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="x_r_in" valueReference="3" description="Road elevation, used when road = external" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="xdot_r_in" valueReference="4" description="Road velocity, used when road = external" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="f" valueReference="5" description="Tire dynamic force, positive in tension: k_t (x_u - x_r) + c_t (xdot_u - xdot_r) (5.2, 5.5, 6.3)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="x_r" valueReference="6" description="Road elevation under the tire" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot_r" valueReference="7" description="Road elevation rate under the tire" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="xddot_r" valueReference="8" description="Road elevation acceleration under the tire" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Boolean name="contact" valueReference="9" description="False while the tire has lifted off (lift_off on)" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="k_t" valueReference="10" description="Tire stiffness (Table 5.1)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N/m" start="160000"/>
    <Float64 name="c_t" valueReference="11" description="Tire damping (Table 5.1: negligible; Table 5.2: 800, Table 6.1: 200)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N.s/m" start="0"/>
    <Boolean name="lift_off" valueReference="12" description="When true the tire cannot pull: the dynamic force is limited to F_static" causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="F_static" valueReference="13" description="Static tire load (Table 5.1: (m_s + m_u) g), the lift-off limit" causality="parameter" variability="fixed" initial="exact" min="0" unit="N" start="2707.56"/>
    <Enumeration name="road" valueReference="14" description="Road input under the tire" causality="parameter" variability="fixed" initial="exact" declaredType="RoadKind" start="1"/>
    <Float64 name="X_1" valueReference="15" description="Harmonic amplitude (section 5.3.1)" causality="parameter" variability="fixed" initial="exact" min="0" unit="m" start="0.0186"/>
    <Float64 name="f_exc" valueReference="16" description="Harmonic frequency, or start frequency of the sweep" causality="parameter" variability="fixed" initial="exact" min="0" unit="Hz" start="1"/>
    <Float64 name="f_end" valueReference="17" description="End frequency of a logarithmic sweep (0: no sweep)" causality="parameter" variability="fixed" initial="exact" min="0" unit="Hz" start="0"/>
    <Float64 name="t_sweep" valueReference="18" description="Duration of the logarithmic sweep (0: no sweep)" causality="parameter" variability="fixed" initial="exact" min="0" unit="s" start="0"/>
    <Float64 name="X_max" valueReference="19" description="Rounded step height (3.38)" causality="parameter" variability="fixed" initial="exact" min="0" unit="m" start="0.025"/>
    <Float64 name="eta" valueReference="20" description="Shock severity parameter of the rounded step (3.38)" causality="parameter" variability="fixed" initial="exact" min="1e-60" start="10"/>
    <Float64 name="omega_n" valueReference="21" description="Natural frequency scaling the rounded step (3.38); default sqrt(k/m) of Table 3.1" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="rad/s" start="7.844645405527362"/>
    <Float64 name="r" valueReference="22" description="Half-round bump radius (5.11)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m" start="0.1016"/>
    <Float64 name="u_0" valueReference="23" description="Initial position of the contact point relative to the bump centre (5.10)" causality="parameter" variability="fixed" initial="exact" unit="m" start="-0.2524"/>
    <Float64 name="v" valueReference="24" description="Vehicle speed (5.10, 5.34, 5.36)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m/s" start="20"/>
    <Float64 name="r_f" valueReference="25" description="Radius of the tangent fillet rounding the bump edges (not in the thesis: keeps the slope finite)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="m" start="0.01"/>
    <Float64 name="S_0" valueReference="26" description="Road roughness coefficient s(mu_0) (5.33, Table 5.3)" causality="parameter" variability="fixed" initial="exact" min="0" unit="m3/cycle" start="0.0002528"/>
    <Float64 name="w_1" valueReference="27" description="Waviness exponent below mu_0 (5.33, Table 5.3)" causality="parameter" variability="fixed" initial="exact" start="2.1"/>
    <Float64 name="w_2" valueReference="28" description="Waviness exponent above mu_0 (5.33, Table 5.3)" causality="parameter" variability="fixed" initial="exact" start="1.4"/>
    <Float64 name="f_min" valueReference="29" description="Lowest temporal frequency of the random road" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="Hz" start="0.5"/>
    <Float64 name="f_max" valueReference="30" description="Highest temporal frequency of the random road" causality="parameter" variability="fixed" initial="exact" unit="Hz" start="25"/>
    <Int32 name="n_freq" valueReference="31" description="Number of sinusoids of the random road (5.30)" causality="parameter" variability="fixed" initial="exact" min="1" max="100000" start="200"/>
    <Int32 name="seed" valueReference="32" description="Seed of the random phases" causality="parameter" variability="fixed" initial="exact" start="1"/>
    <Float64 name="delay" valueReference="33" description="The profile is evaluated at t - delay (rear wheel following the front, 5.36)" causality="parameter" variability="fixed" initial="exact" unit="s" start="0"/>
    <Float64 name="time" valueReference="34" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="6" dependencies="3" dependenciesKind="dependent"/>
    <Output valueReference="7" dependencies="4" dependenciesKind="dependent"/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="5" dependencies="1 2 3 4 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies="3 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies="4 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="8" dependencies="14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies="1 2 3 4 10 11 12 13 14 15 16 17 18 19 20 21 22 23 24 25 26 27 28 29 30 31 32 33" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
