<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SdofBody" guid="{993b1ea6-4279-bad4-3b78-d06c9363a695}" description="Base-excited single-degree-of-freedom isolator of H. Su (1990), ch. 2-4: mass, spring, optional damper, element forces as inputs" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SdofBody" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <ScalarVariable name="f_1" valueReference="0" description="Element force between mass and base, positive in tension (pulls the mass down), e.g. the damper force f_ds (3.1, 4.1) or the actuator force f_ca (2.1)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="f_2" valueReference="1" description="Second element force between mass and base, positive in tension (2.1, 3.1)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="f_3" valueReference="2" description="Third element force between mass and base, positive in tension (2.1, 3.1)" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="x_1" valueReference="3" description="Base displacement from static equilibrium, up positive (2.3)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="xdot_1" valueReference="4" description="Base velocity (keep it consistent with the rate of x_1)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="xddot_1" valueReference="5" description="Base acceleration, used only for the output zddot" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="x" valueReference="6" description="Displacement of the mass from static equilibrium, up positive (2.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="xdot" valueReference="7" description="Velocity of the mass" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="xddot" valueReference="8" description="Acceleration of the mass, -(k z + c zdot + f_1 + f_2 + f_3) / m (2.1, 3.1, 4.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="z" valueReference="9" description="Relative displacement z = x - x_1, extension positive (2.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="zdot" valueReference="10" description="Relative velocity zdot = xdot - xdot_1 (2.3)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="zddot" valueReference="11" description="Relative acceleration zddot = xddot - xddot_1" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="m" valueReference="12" description="Isolated mass (Table 3.1; Table 4.1 uses 365 kg)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="kg" start="65"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="k" valueReference="13" description="Linear spring (2.2, 3.2; Table 3.1; Table 4.1 uses 18730 N/m)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N/m" start="4000"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="c" valueReference="14" description="Linear viscous damper (2.2); 0 for Table 3.1, whose damping is the damper element force" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N.s/m" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="11" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies="1 2 3 4 5 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="4" dependenciesKind="dependent"/>
      <Unknown index="11" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
