<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="QuarterCarBody" guid="{866dafd0-c932-e158-da1d-e084be1c2049}" description="Quarter vehicle of H. Su (1990), ch. 5: sprung and unsprung mass with suspension spring; suspension and tire forces as inputs" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="QuarterCarBody" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="f_s" valueReference="0" description="Suspension element force between sprung and unsprung mass, positive in tension, e.g. f_a + f_d (5.1, 5.2)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="f_t" valueReference="1" description="Tire force on the wheel, positive in tension (pulls the wheel down), k_t (x_u - x_r) in (5.2)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="x_s" valueReference="2" description="Sprung-mass displacement from static equilibrium, up positive (x of 5.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="xdot_s" valueReference="3" description="Sprung-mass velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="xddot_s" valueReference="4" description="Sprung-mass acceleration, -(k_s z + c_s zdot + f_s) / m_s (5.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="x_u" valueReference="5" description="Unsprung-mass (wheel) displacement from static equilibrium, up positive (5.2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="xdot_u" valueReference="6" description="Unsprung-mass velocity" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="xddot_u" valueReference="7" description="Unsprung-mass acceleration, (k_s z + c_s zdot + f_s - f_t) / m_u (5.2)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="z" valueReference="8" description="Suspension deflection z = x_s - x_u, extension positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="zdot" valueReference="9" description="Suspension deflection rate zdot = xdot_s - xdot_u" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="m_s" valueReference="10" description="Sprung mass (Table 5.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="240"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="m_u" valueReference="11" description="Unsprung mass (Table 5.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="36"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="k_s" valueReference="12" description="Suspension spring (Table 5.1)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N/m" start="16000"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="c_s" valueReference="13" description="Optional linear suspension damper; not in the thesis, whose damping is the shock-absorber element force f_s" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N.s/m" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="1" dependenciesKind="dependent"/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="1 2" dependenciesKind="dependent dependent"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies="1 11" dependenciesKind="dependent dependent"/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies="1 2 12" dependenciesKind="dependent dependent dependent"/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
