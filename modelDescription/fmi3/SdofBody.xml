<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SdofBody" instantiationToken="{993b1ea6-4279-bad4-3b78-d06c9363a695}" description="Base-excited single-degree-of-freedom isolator of H. Su (1990), ch. 2-4: mass, spring, optional damper, element forces as inputs" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="SdofBody" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Float64 name="f_1" valueReference="1" description="Element force between mass and base, positive in tension (pulls the mass down), e.g. the damper force f_ds (3.1, 4.1) or the actuator force f_ca (2.1)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_2" valueReference="2" description="Second element force between mass and base, positive in tension (2.1, 3.1)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="f_3" valueReference="3" description="Third element force between mass and base, positive in tension (2.1, 3.1)" causality="input" variability="continuous" unit="N" start="0"/>
    <Float64 name="x_1" valueReference="4" description="Base displacement from static equilibrium, up positive (2.3)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="xdot_1" valueReference="5" description="Base velocity (keep it consistent with the rate of x_1)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="xddot_1" valueReference="6" description="Base acceleration, used only for the output zddot" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="x" valueReference="7" description="Displacement of the mass from static equilibrium, up positive (2.1)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="xdot" valueReference="8" description="Velocity of the mass" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="xddot" valueReference="9" description="Acceleration of the mass, -(k z + c zdot + f_1 + f_2 + f_3) / m (2.1, 3.1, 4.1)" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="z" valueReference="10" description="Relative displacement z = x - x_1, extension positive (2.3)" causality="output" variability="continuous" initial="calculated" unit="m"/>
    <Float64 name="zdot" valueReference="11" description="Relative velocity zdot = xdot - xdot_1 (2.3)" causality="output" variability="continuous" initial="calculated" unit="m/s"/>
    <Float64 name="zddot" valueReference="12" description="Relative acceleration zddot = xddot - xddot_1" causality="output" variability="continuous" initial="calculated" unit="m/s2"/>
    <Float64 name="m" valueReference="13" description="Isolated mass (Table 3.1; Table 4.1 uses 365 kg)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="kg" start="65"/>
    <Float64 name="k" valueReference="14" description="Linear spring (2.2, 3.2; Table 3.1; Table 4.1 uses 18730 N/m)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N/m" start="4000"/>
    <Float64 name="c" valueReference="15" description="Linear viscous damper (2.2); 0 for Table 3.1, whose damping is the damper element force" causality="parameter" variability="fixed" initial="exact" min="0" unit="N.s/m" start="0"/>
    <Float64 name="time" valueReference="16" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <Output valueReference="10" dependencies="4" dependenciesKind="dependent"/>
    <Output valueReference="11" dependencies="5" dependenciesKind="dependent"/>
    <Output valueReference="12" dependencies="1 2 3 4 5 6" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies="1 2 3 4 5 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="10" dependencies="4" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="11" dependencies="5" dependenciesKind="dependent"/>
    <InitialUnknown valueReference="12" dependencies="1 2 3 4 5 6 13 14 15" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
