<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="PitchPlaneBody" instantiationToken="{2f0b2511-6b5b-d065-f616-85ae0601d478}" description="Bounce-pitch two-axle vehicle of H. Su (1990), ch. 5: sprung mass with pitch, two wheels, suspension springs; suspension and tire forces as inputs" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="PitchPlaneBody" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N/m">
      <BaseUnit kg="1" s="-2"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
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
  <DefaultExperiment startTime="0" stopTime="2" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="f_s1" valueReference="1" description="Front shock-absorber (suspension element) force, positive in tension (5.3-5.5, 5.9)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_s2" valueReference="2" description="Rear shock-absorber (suspension element) force, positive in tension (5.3, 5.4, 5.6, 5.9)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_t1" valueReference="3" description="Front tire force on the front wheel, positive in tension: k_t1 (x_1 - x_11) + c_t1 (xdot_1 - xdot_11) (5.5)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_t2" valueReference="4" description="Rear tire force on the rear wheel, positive in tension: k_t2 (x_2 - x_21) + c_t2 (xdot_2 - xdot_21) (5.6)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="x_s" valueReference="5" description="Bounce of the sprung-mass cg from static equilibrium, up positive (5.3)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="theta_p" valueReference="6" description="Pitch angle of the sprung mass, positive when the rear rises / front goes down (5.4, 5.7, 5.8)" causality="output" variability="continuous" initial="calculated" unit="rad"/>
    <Float64 name="x_1" valueReference="7" description="Front wheel (unsprung mass) displacement, up positive: upper point of the front tire (5.5)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="x_2" valueReference="8" description="Rear wheel (unsprung mass) displacement, up positive: upper point of the rear tire (5.6)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot_s" valueReference="9" description="Bounce velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="thetadot_p" valueReference="10" description="Pitch rate" causality="output" variability="continuous" initial="calculated" unit="rad/s"/>
    <Float64 name="xdot_1" valueReference="11" description="Front wheel velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="xdot_2" valueReference="12" description="Rear wheel velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="xddot_s" valueReference="13" description="Bounce acceleration (5.3)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="thetaddot_p" valueReference="14" description="Pitch acceleration (5.4)" causality="output" variability="continuous" initial="calculated" unit="rad/s2"/>
    <Float64 name="xddot_1" valueReference="15" description="Front wheel acceleration (5.5)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="xddot_2" valueReference="16" description="Rear wheel acceleration (5.6)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="z_1" valueReference="17" description="Front suspension deflection z_1 = x_s - l_f theta_p - x_1, extension positive (5.7)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="z_2" valueReference="18" description="Rear suspension deflection z_2 = x_s + l_r theta_p - x_2, extension positive (5.8)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zdot_1" valueReference="19" description="Front suspension deflection rate (5.7)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="zdot_2" valueReference="20" description="Rear suspension deflection rate (5.8)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="m_s" valueReference="21" description="Sprung mass (Table 5.2)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="1460"/>
    <Float64 name="I_s" valueReference="22" description="Pitch moment of inertia of the sprung mass (Table 5.2)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg.m2" start="2460"/>
    <Float64 name="m_u1" valueReference="23" description="Front unsprung mass (Table 5.2)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="80"/>
    <Float64 name="m_u2" valueReference="24" description="Rear unsprung mass (Table 5.2)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="71"/>
    <Float64 name="k_s1" valueReference="25" description="Front suspension spring (Table 5.2)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N/m" start="39920"/>
    <Float64 name="k_s2" valueReference="26" description="Rear suspension spring (Table 5.2)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N/m" start="35500"/>
    <Float64 name="c_s1" valueReference="27" description="Optional linear front suspension damper; not in the thesis (damping is the element force f_s1)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N.s/m" start="0"/>
    <Float64 name="c_s2" valueReference="28" description="Optional linear rear suspension damper; not in the thesis (damping is the element force f_s2)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N.s/m" start="0"/>
    <Float64 name="l_f" valueReference="29" description="Distance of the front axle from the sprung-mass cg (Table 5.2)" causality="parameter" variability="fixed" initial="exact" unit="m" start="1.01"/>
    <Float64 name="l_r" valueReference="30" description="Distance of the rear axle from the sprung-mass cg (Table 5.2)" causality="parameter" variability="fixed" initial="exact" unit="m" start="1.803"/>
    <Float64 name="time" valueReference="31" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <Output valueReference="11" dependencies=""/>
    <Output valueReference="12" dependencies=""/>
    <Output valueReference="13" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <Output valueReference="14" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <Output valueReference="15" dependencies="1 3" dependenciesKind="dependent dependent"/>
    <Output valueReference="16" dependencies="2 4" dependenciesKind="dependent dependent"/>
    <Output valueReference="17" dependencies=""/>
    <Output valueReference="18" dependencies=""/>
    <Output valueReference="19" dependencies=""/>
    <Output valueReference="20" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies=""/>
    <InitialUnknown valueReference="11" dependencies=""/>
    <InitialUnknown valueReference="12" dependencies=""/>
    <InitialUnknown valueReference="13" dependencies="1 2 21" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="14" dependencies="1 2 22 29 30" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="15" dependencies="1 3 23" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="16" dependencies="2 4 24" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="17" dependencies=""/>
    <InitialUnknown valueReference="18" dependencies=""/>
    <InitialUnknown valueReference="19" dependencies=""/>
    <InitialUnknown valueReference="20" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
