<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="RollPlaneBody" guid="{79f9b4ac-2ad2-360f-643d-e3d01a2fc16a}" description="Roll-plane vehicle with beam axle of H. Su (1990), ch. 6, with the steady-turning roll moment; strut and tire forces as inputs" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="RollPlaneBody" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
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
  <DefaultExperiment startTime="0" stopTime="4" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="f_l" valueReference="0" description="Left strut force f_kl + f_dl between body and axle, positive in tension (6.1-6.4)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="f_r" valueReference="1" description="Right strut force f_kr + f_dr between body and axle, positive in tension (6.1-6.4)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="f_tl" valueReference="2" description="Left tire force on the axle, positive in tension: k_tl z_tl + c_tl zdot_tl (6.3, 6.4, 6.12)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="f_tr" valueReference="3" description="Right tire force on the axle, positive in tension: k_tr z_tr + c_tr zdot_tr (6.3, 6.4, 6.12)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="a_lat_in" valueReference="4" description="External lateral acceleration, added to the built-in maneuver; positive toward the right side (6.135)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="x_s" valueReference="5" description="Bounce of the sprung-mass cg from static equilibrium, up positive (6.1, 6.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="xdot_s" valueReference="6" description="Sprung-mass bounce velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="xddot_s" valueReference="7" description="Sprung-mass bounce acceleration (6.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="phi_s" valueReference="8" description="Roll angle of the sprung mass, positive when the right side rises (6.2, 6.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="phidot_s" valueReference="9" description="Sprung-mass roll rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="phiddot_s" valueReference="10" description="Sprung-mass roll acceleration (6.2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="x_u" valueReference="11" description="Bounce of the axle (unsprung mass) cg, up positive (6.3, 6.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="xdot_u" valueReference="12" description="Axle bounce velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="xddot_u" valueReference="13" description="Axle bounce acceleration (6.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="phi_u" valueReference="14" description="Roll angle of the axle, positive when the right side rises (6.4, 6.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="phidot_u" valueReference="15" description="Axle roll rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="phiddot_u" valueReference="16" description="Axle roll acceleration (6.4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="z_l" valueReference="17" description="Left strut deflection, extension positive (6.8, 6.10)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="zdot_l" valueReference="18" description="Left strut deflection rate (6.10)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="z_r" valueReference="19" description="Right strut deflection, extension positive (6.8, 6.10)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="zdot_r" valueReference="20" description="Right strut deflection rate (6.10)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="x_tl" valueReference="21" description="Left tire upper (axle) point displacement x_u - l_wl phi_u (6.9, 6.11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="xdot_tl" valueReference="22" description="Left tire upper point velocity (6.11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="x_tr" valueReference="23" description="Right tire upper (axle) point displacement x_u + l_wr phi_u (6.9, 6.11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="xdot_tr" valueReference="24" description="Right tire upper point velocity (6.11)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="a_l" valueReference="25" description="Total lateral acceleration: built-in maneuver (rounded step 3.38) plus a_lat_in" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="T_sphi" valueReference="26" description="External roll moment on the sprung mass m_1 h_2 (a_l + g phi_s) (6.133-6.136)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="m_1" valueReference="27" description="Sprung mass (Table 6.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="1460"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="I_1" valueReference="28" description="Roll inertia of the sprung mass (Table 6.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg.m2" start="2020"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="m_2" valueReference="29" description="Unsprung (beam axle) mass (Table 6.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="120"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="I_2" valueReference="30" description="Roll inertia of the axle (Table 6.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg.m2" start="140"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="l_l" valueReference="31" description="Lateral distance of the left strut from the cg (Table 6.1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.6"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="l_r" valueReference="32" description="Lateral distance of the right strut from the cg (Table 6.1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="0.6"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="l_wl" valueReference="33" description="Lateral distance of the left tire from the axle cg (Table 6.1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.25"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="l_wr" valueReference="34" description="Lateral distance of the right tire from the axle cg (Table 6.1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.25"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="h_1" valueReference="35" description="Height of the sprung-mass cg above ground (Table 6.1); not used by any equation of the model, listed for the interface" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.2"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="h_2" valueReference="36" description="Height of the sprung-mass cg above the roll centre (Table 6.1; 6.135, 6.136)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.4"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="g" valueReference="37" description="Acceleration of gravity in (6.136) (not stated in the thesis)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="a_lat" valueReference="38" description="Steady lateral acceleration of the built-in turn (0: no turn; Figs. 6.8, 6.9, 6.13, 6.14: 0.5; Figs. 6.10-6.12, 6.15: 1.0)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="t_turn" valueReference="39" description="Onset time of the built-in turn" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="t_rise" valueReference="40" description="Time for the turn&apos;s rounded step (3.38) to reach 99 % of a_lat (assumed: Fig. 6.7 is lost)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="s" start="0.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="1 2" dependenciesKind="dependent dependent"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="1 2 5" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="27" dependencies="5" dependenciesKind="dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="1 2 28" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies="1 2 5 28 29 32 33 37" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies=""/>
      <Unknown index="14" dependencies="1 2 3 4 30" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="16" dependencies=""/>
      <Unknown index="17" dependencies="1 2 3 4 31 32 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
      <Unknown index="21" dependencies=""/>
      <Unknown index="22" dependencies=""/>
      <Unknown index="23" dependencies=""/>
      <Unknown index="24" dependencies=""/>
      <Unknown index="25" dependencies=""/>
      <Unknown index="26" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="27" dependencies="5 28 37" dependenciesKind="dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
