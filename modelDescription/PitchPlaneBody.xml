<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PitchPlaneBody" guid="{2f0b2511-6b5b-d065-f616-85ae0601d478}" description="Bounce-pitch two-axle vehicle of H. Su (1990), ch. 5: sprung mass with pitch, two wheels, suspension springs; suspension and tire forces as inputs" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PitchPlaneBody" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="f_s1" valueReference="0" description="Front shock-absorber (suspension element) force, positive in tension (5.3-5.5, 5.9)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="f_s2" valueReference="1" description="Rear shock-absorber (suspension element) force, positive in tension (5.3, 5.4, 5.6, 5.9)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="f_t1" valueReference="2" description="Front tire force on the front wheel, positive in tension: k_t1 (x_1 - x_11) + c_t1 (xdot_1 - xdot_11) (5.5)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="f_t2" valueReference="3" description="Rear tire force on the rear wheel, positive in tension: k_t2 (x_2 - x_21) + c_t2 (xdot_2 - xdot_21) (5.6)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="x_s" valueReference="4" description="Bounce of the sprung-mass cg from static equilibrium, up positive (5.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="theta_p" valueReference="5" description="Pitch angle of the sprung mass, positive when the rear rises / front goes down (5.4, 5.7, 5.8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="x_1" valueReference="6" description="Front wheel (unsprung mass) displacement, up positive: upper point of the front tire (5.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="x_2" valueReference="7" description="Rear wheel (unsprung mass) displacement, up positive: upper point of the rear tire (5.6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="xdot_s" valueReference="8" description="Bounce velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="thetadot_p" valueReference="9" description="Pitch rate" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="xdot_1" valueReference="10" description="Front wheel velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="xdot_2" valueReference="11" description="Rear wheel velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="xddot_s" valueReference="12" description="Bounce acceleration (5.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="thetaddot_p" valueReference="13" description="Pitch acceleration (5.4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="xddot_1" valueReference="14" description="Front wheel acceleration (5.5)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="xddot_2" valueReference="15" description="Rear wheel acceleration (5.6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="z_1" valueReference="16" description="Front suspension deflection z_1 = x_s - l_f theta_p - x_1, extension positive (5.7)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="z_2" valueReference="17" description="Rear suspension deflection z_2 = x_s + l_r theta_p - x_2, extension positive (5.8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="zdot_1" valueReference="18" description="Front suspension deflection rate (5.7)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="zdot_2" valueReference="19" description="Rear suspension deflection rate (5.8)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="m_s" valueReference="20" description="Sprung mass (Table 5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="1460"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="I_s" valueReference="21" description="Pitch moment of inertia of the sprung mass (Table 5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg.m2" start="2460"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="m_u1" valueReference="22" description="Front unsprung mass (Table 5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="80"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="m_u2" valueReference="23" description="Rear unsprung mass (Table 5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="71"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="k_s1" valueReference="24" description="Front suspension spring (Table 5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N/m" start="39920"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="k_s2" valueReference="25" description="Rear suspension spring (Table 5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N/m" start="35500"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="c_s1" valueReference="26" description="Optional linear front suspension damper; not in the thesis (damping is the element force f_s1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N.s/m" start="0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="c_s2" valueReference="27" description="Optional linear rear suspension damper; not in the thesis (damping is the element force f_s2)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N.s/m" start="0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="l_f" valueReference="28" description="Distance of the front axle from the sprung-mass cg (Table 5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.01"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="l_r" valueReference="29" description="Distance of the rear axle from the sprung-mass cg (Table 5.2)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="1.803"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies="1 2" dependenciesKind="dependent dependent"/>
      <Unknown index="14" dependencies="1 2" dependenciesKind="dependent dependent"/>
      <Unknown index="15" dependencies="1 3" dependenciesKind="dependent dependent"/>
      <Unknown index="16" dependencies="2 4" dependenciesKind="dependent dependent"/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12" dependencies=""/>
      <Unknown index="13" dependencies="1 2 21" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="14" dependencies="1 2 22 29 30" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="15" dependencies="1 3 23" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="16" dependencies="2 4 24" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="17" dependencies=""/>
      <Unknown index="18" dependencies=""/>
      <Unknown index="19" dependencies=""/>
      <Unknown index="20" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
