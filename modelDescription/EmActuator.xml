<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="EmActuator" guid="{4abc06c7-2e08-3172-255d-8f4db45842b5}" description="Electro-magnetic active force generator of H. Su (1990), ch. 2: armature R-L circuit, external voltage or general control law (2.15), optional voltage and current limits" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="EmActuator" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="true" maxOutputDerivativeOrder="1" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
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
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="A">
      <BaseUnit A="1"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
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
    <Unit name="N/A">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="Ohm">
      <BaseUnit kg="1" m="2" s="-3" A="-2"/>
    </Unit>
    <Unit name="H">
      <BaseUnit kg="1" m="2" s="-2" A="-2"/>
    </Unit>
    <Unit name="V.s/m">
      <BaseUnit kg="1" m="1" s="-2" A="-1"/>
    </Unit>
    <Unit name="V/m">
      <BaseUnit kg="1" m="1" s="-3" A="-1"/>
    </Unit>
    <Unit name="V.s2/m">
      <BaseUnit kg="1" m="1" s="-1" A="-1"/>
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
  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="v_in" valueReference="0" description="External control voltage, used when control_mode = external (2.7)" causality="input" variability="continuous">
      <Real unit="V" start="0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="x" valueReference="1" description="Absolute displacement of the isolated mass from static equilibrium, up positive (2.15)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="xdot" valueReference="2" description="Absolute velocity of the isolated mass (2.15)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="xddot" valueReference="3" description="Absolute acceleration of the isolated mass (2.15)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="z" valueReference="4" description="Relative displacement z = x - x_1, extension positive (2.3, 2.15)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="zdot" valueReference="5" description="Relative velocity (2.15); also drives the counter-emf e = -K_e zdot" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="zddot" valueReference="6" description="Relative acceleration (2.15)" causality="input" variability="continuous">
      <Real unit="m/s2" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="f" valueReference="7" description="Active force f_ca = K_a i_a, positive in tension: pulls the mass down and the base up (2.6, 2.1)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="i_a" valueReference="8" description="Armature current, L di_a/dt + R i_a + e = v (2.7)" causality="output" variability="continuous" initial="calculated">
      <Real unit="A"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="v" valueReference="9" description="Armature terminal voltage: the demanded voltage clamped to v_max, or R i_a + e while the current limit holds i_a" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="P_el" valueReference="10" description="Electrical power delivered by the amplifier, v i_a" causality="output" variability="continuous" initial="calculated">
      <Real unit="W"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="saturated" valueReference="11" description="True while the voltage limit v_max or the current limit i_max is active" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="m_plant" valueReference="12" description="Isolated mass m the loop is closed around, for the Routh-Hurwitz check (2.22) at initialization; 0 = unknown, no check" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="kg" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="k_plant" valueReference="13" description="Passive stiffness k of that isolator (2.2), for the check (2.22); 0 = unknown, no check" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N/m" start="0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="c_plant" valueReference="14" description="Passive damping c of that isolator (2.2), for the check (2.22)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="N.s/m" start="0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="control_mode" valueReference="15" description="Source of the control voltage: the input v_in, or the general law (2.15) [1 = external, 2 = general_law]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="K_a" valueReference="16" description="Force constant K_a = A_1 A_2 i_f (2.4-2.6); the thesis gives no value (our choice)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="N/A" start="100"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="R" valueReference="17" description="Armature resistance (2.7), &gt; 0; the thesis gives no value (our choice)" causality="parameter" variability="fixed" initial="exact">
      <Real min="1e-60" unit="Ohm" start="1"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="L" valueReference="18" description="Armature inductance (2.7), &gt;= 0; 0 = ideal generator (tau = 0). Default: tau&apos; = L w_n / R = 0.3 (section 2.5) on the Table 3.1 plant" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="H" start="0.03824264635194588"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="K_e" valueReference="19" description="Counter-emf constant, e = -K_e zdot (K_e &gt;= 0: a shorted coil damps; K_e = K_a for an ideal machine; 0 = neglected, as in the thesis)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="V.s/m" start="0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="k_1" valueReference="20" description="Absolute position gain (2.15); default nu_x = 0.5 (section 2.6.5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" start="20"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="k_2" valueReference="21" description="Absolute velocity gain (2.15); default zeta_x = 1 (section 2.6.5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" start="10.19803902718557"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="k_3" valueReference="22" description="Absolute acceleration gain (2.15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" start="0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="k_4" valueReference="23" description="Relative position gain (2.15); default nu_z = -0.5 (section 2.6.5)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/m" start="-20"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="k_5" valueReference="24" description="Relative velocity gain (2.15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s/m" start="0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="k_6" valueReference="25" description="Relative acceleration gain (2.15)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="V.s2/m" start="0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="v_max" valueReference="26" description="Amplifier voltage limit |v| &lt;= v_max; 0 = none (thesis)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="V" start="0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="i_max" valueReference="27" description="Amplifier current limit |i_a| &lt;= i_max; 0 = none (thesis)" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" unit="A" start="0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="8" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="1 2 3 4 5 6 7 16 17 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="9" dependencies="1 2 3 4 5 6 7 16 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="10" dependencies="1 2 3 4 5 6 7 16 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="11" dependencies="1 2 3 4 5 6 7 16 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 16 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
