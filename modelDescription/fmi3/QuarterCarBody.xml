<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="QuarterCarBody" instantiationToken="{866dafd0-c932-e158-da1d-e084be1c2049}" description="Quarter vehicle of H. Su (1990), ch. 5: sprung and unsprung mass with suspension spring; suspension and tire forces as inputs" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="QuarterCarBody" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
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
    <Float64 name="f_s" valueReference="1" description="Suspension element force between sprung and unsprung mass, positive in tension, e.g. f_a + f_d (5.1, 5.2)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_t" valueReference="2" description="Tire force on the wheel, positive in tension (pulls the wheel down), k_t (x_u - x_r) in (5.2)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="x_s" valueReference="3" description="Sprung-mass displacement from static equilibrium, up positive (x of 5.1)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot_s" valueReference="4" description="Sprung-mass velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="xddot_s" valueReference="5" description="Sprung-mass acceleration, -(k_s z + c_s zdot + f_s) / m_s (5.1)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="x_u" valueReference="6" description="Unsprung-mass (wheel) displacement from static equilibrium, up positive (5.2)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot_u" valueReference="7" description="Unsprung-mass velocity" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="xddot_u" valueReference="8" description="Unsprung-mass acceleration, (k_s z + c_s zdot + f_s - f_t) / m_u (5.2)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="z" valueReference="9" description="Suspension deflection z = x_s - x_u, extension positive" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zdot" valueReference="10" description="Suspension deflection rate zdot = xdot_s - xdot_u" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="m_s" valueReference="11" description="Sprung mass (Table 5.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="240"/>
    <Float64 name="m_u" valueReference="12" description="Unsprung mass (Table 5.1)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="36"/>
    <Float64 name="k_s" valueReference="13" description="Suspension spring (Table 5.1)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N/m" start="16000"/>
    <Float64 name="c_s" valueReference="14" description="Optional linear suspension damper; not in the thesis, whose damping is the shock-absorber element force f_s" causality="parameter" variability="fixed" initial="exact" min="0" unit="N.s/m" start="0"/>
    <Float64 name="time" valueReference="15" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies="1" dependenciesKind="dependent"/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies="1 2" dependenciesKind="dependent dependent"/>
    <Output valueReference="9" dependencies=""/>
    <Output valueReference="10" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies="1 11" dependenciesKind="dependent dependent"/>
    <InitialUnknown valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies="1 2 12" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="10" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
