<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="RollPlaneBody" instantiationToken="{79f9b4ac-2ad2-360f-643d-e3d01a2fc16a}" description="Roll-plane vehicle with beam axle of H. Su (1990), ch. 6, with the steady-turning roll moment; strut and tire forces as inputs" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="RollPlaneBody" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Category name="logStatusWarning" description="Messages with status fmi3Warning"/>
    <Category name="logStatusDiscard" description="Messages with status fmi3Discard"/>
    <Category name="logStatusError" description="Messages with status fmi3Error"/>
    <Category name="logStatusFatal" description="Messages with status fmi3Fatal"/>
    <Category name="logAll" description="All messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="4" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="f_l" valueReference="1" description="Left strut force f_kl + f_dl between body and axle, positive in tension (6.1-6.4)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_r" valueReference="2" description="Right strut force f_kr + f_dr between body and axle, positive in tension (6.1-6.4)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_tl" valueReference="3" description="Left tire force on the axle, positive in tension: k_tl z_tl + c_tl zdot_tl (6.3, 6.4, 6.12)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_tr" valueReference="4" description="Right tire force on the axle, positive in tension: k_tr z_tr + c_tr zdot_tr (6.3, 6.4, 6.12)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="a_lat_in" valueReference="5" description="External lateral acceleration, added to the built-in maneuver; positive toward the right side (6.135)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="x_s" valueReference="6" description="Bounce of the sprung-mass cg from static equilibrium, up positive (6.1, 6.5)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot_s" valueReference="7" description="Sprung-mass bounce velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="xddot_s" valueReference="8" description="Sprung-mass bounce acceleration (6.1)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="phi_s" valueReference="9" description="Roll angle of the sprung mass, positive when the right side rises (6.2, 6.5)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="phidot_s" valueReference="10" description="Sprung-mass roll rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="phiddot_s" valueReference="11" description="Sprung-mass roll acceleration (6.2)" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="x_u" valueReference="12" description="Bounce of the axle (unsprung mass) cg, up positive (6.3, 6.5)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot_u" valueReference="13" description="Axle bounce velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="xddot_u" valueReference="14" description="Axle bounce acceleration (6.3)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="phi_u" valueReference="15" description="Roll angle of the axle, positive when the right side rises (6.4, 6.5)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="phidot_u" valueReference="16" description="Axle roll rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="phiddot_u" valueReference="17" description="Axle roll acceleration (6.4)" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="z_l" valueReference="18" description="Left strut deflection, extension positive (6.8, 6.10)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zdot_l" valueReference="19" description="Left strut deflection rate (6.10)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="z_r" valueReference="20" description="Right strut deflection, extension positive (6.8, 6.10)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zdot_r" valueReference="21" description="Right strut deflection rate (6.10)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="x_tl" valueReference="22" description="Left tire upper (axle) point displacement x_u - l_wl phi_u (6.9, 6.11)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot_tl" valueReference="23" description="Left tire upper point velocity (6.11)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="x_tr" valueReference="24" description="Right tire upper (axle) point displacement x_u + l_wr phi_u (6.9, 6.11)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot_tr" valueReference="25" description="Right tire upper point velocity (6.11)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="a_l" valueReference="26" description="Total lateral acceleration: built-in maneuver (rounded step 3.38) plus a_lat_in" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="T_sphi" valueReference="27" description="External roll moment on the sprung mass m_1 h_2 (a_l + g phi_s) (6.133-6.136)" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="m_1" valueReference="28" description="Sprung mass (Table 6.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="1460"/>
    <Float64 name="I_1" valueReference="29" description="Roll inertia of the sprung mass (Table 6.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg.m2" start="2020"/>
    <Float64 name="m_2" valueReference="30" description="Unsprung (beam axle) mass (Table 6.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="120"/>
    <Float64 name="I_2" valueReference="31" description="Roll inertia of the axle (Table 6.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg.m2" start="140"/>
    <Float64 name="l_l" valueReference="32" description="Lateral distance of the left strut from the cg (Table 6.1)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.6"/>
    <Float64 name="l_r" valueReference="33" description="Lateral distance of the right strut from the cg (Table 6.1)" causality="parameter" variability="fixed" initial="exact" unit="m" start="0.6"/>
    <Float64 name="l_wl" valueReference="34" description="Lateral distance of the left tire from the axle cg (Table 6.1)" causality="parameter" variability="fixed" initial="exact" unit="m" start="1.25"/>
    <Float64 name="l_wr" valueReference="35" description="Lateral distance of the right tire from the axle cg (Table 6.1)" causality="parameter" variability="fixed" initial="exact" unit="m" start="1.25"/>
    <Float64 name="h_1" valueReference="36" description="Height of the sprung-mass cg above ground (Table 6.1); not used by any equation of the model, listed for the interface" causality="parameter" variability="fixed" initial="exact" unit="m" start="1.2"/>
    <Float64 name="h_2" valueReference="37" description="Height of the sprung-mass cg above the roll centre (Table 6.1; 6.135, 6.136)" causality="parameter" variability="fixed" initial="exact" unit="m" start="1.4"/>
    <Float64 name="g" valueReference="38" description="Acceleration of gravity in (6.136) (not stated in the thesis)" causality="parameter" variability="fixed" initial="exact" min="0" unit="m/s2" start="9.81"/>
    <Float64 name="a_lat" valueReference="39" description="Steady lateral acceleration of the built-in turn (0: no turn; Figs. 6.8, 6.9, 6.13, 6.14: 0.5; Figs. 6.10-6.12, 6.15: 1.0)" causality="parameter" variability="fixed" initial="exact" unit="m/s2" start="0"/>
    <Float64 name="t_turn" valueReference="40" description="Onset time of the built-in turn" causality="parameter" variability="fixed" initial="exact" unit="s" start="0"/>
    <Float64 name="t_rise" valueReference="41" description="Time for the turn&apos;s rounded step (3.38) to reach 99 % of a_lat (assumed: Fig. 6.7 is lost)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="s" start="0.5"/>
    <Float64 name="time" valueReference="42" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies="1 2 5" dependenciesKind="dependent dependent dependent"/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies=""/>
    <Output valueReference="14" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="15" dependencies=""/>
    <Output valueReference="16" dependencies=""/>
    <Output valueReference="17" dependencies="1 2 3 4" dependenciesKind="dependent dependent dependent dependent"/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <Output valueReference="21" dependencies=""/>
    <Output valueReference="22" dependencies=""/>
    <Output valueReference="23" dependencies=""/>
    <Output valueReference="24" dependencies=""/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="26" dependencies="5" dependenciesKind="dependent"/>
    <Output valueReference="27" dependencies="5" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies="1 2 28" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies=""/>
    <InitialUnknown valueReference="11" dependencies="1 2 5 28 29 32 33 37" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="12" dependencies=""/>
    <InitialUnknown valueReference="13" dependencies=""/>
    <InitialUnknown valueReference="14" dependencies="1 2 3 4 30" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="15" dependencies=""/>
    <InitialUnknown valueReference="16" dependencies=""/>
    <InitialUnknown valueReference="17" dependencies="1 2 3 4 31 32 33 34 35" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="18" dependencies=""/>
    <InitialUnknown valueReference="19" dependencies=""/>
    <InitialUnknown valueReference="20" dependencies=""/>
    <InitialUnknown valueReference="21" dependencies=""/>
    <InitialUnknown valueReference="22" dependencies=""/>
    <InitialUnknown valueReference="23" dependencies=""/>
    <InitialUnknown valueReference="24" dependencies=""/>
    <InitialUnknown valueReference="25" dependencies=""/>
    <InitialUnknown valueReference="26" dependencies="5" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="27" dependencies="5 28 37" dependenciesKind="dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
