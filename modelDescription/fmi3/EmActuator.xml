<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="EmActuator" instantiationToken="{4abc06c7-2e08-3172-255d-8f4db45842b5}" description="Electro-magnetic active force generator of H. Su (1990), ch. 2: armature R-L circuit, external voltage or general control law (2.15), optional voltage and current limits" author="suspension project (after H. Su, Concordia University, 1990)" version="0.1.0" license="MIT OR Apache-2.0" generationTool="suspension xtask" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="EmActuator" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="1" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <EnumerationType name="ControlMode" description="Source of the armature control voltage">
      <Item name="external" value="1" description="v = v_in"/>
      <Item name="general_law" value="2" description="v = k_1 x + k_2 xdot + k_3 xddot + k_4 z + k_5 zdot + k_6 zddot (2.15)"/>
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
  <DefaultExperiment startTime="0" stopTime="1" tolerance="1e-6" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="v_in" valueReference="1" description="External control voltage, used when control_mode = external (2.7)" causality="input" variability="continuous" unit="V" start="0"/>
    <Float64 name="x" valueReference="2" description="Absolute displacement of the isolated mass from static equilibrium, up positive (2.15)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="xdot" valueReference="3" description="Absolute velocity of the isolated mass (2.15)" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="xddot" valueReference="4" description="Absolute acceleration of the isolated mass (2.15)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="z" valueReference="5" description="Relative displacement z = x - x_1, extension positive (2.3, 2.15)" causality="input" variability="continuous" unit="m" start="0"/>
    <Float64 name="zdot" valueReference="6" description="Relative velocity (2.15); also drives the counter-emf e = -K_e zdot" causality="input" variability="continuous" unit="m/s" start="0"/>
    <Float64 name="zddot" valueReference="7" description="Relative acceleration (2.15)" causality="input" variability="continuous" unit="m/s2" start="0"/>
    <Float64 name="f" valueReference="8" description="Active force f_ca = K_a i_a, positive in tension: pulls the mass down and the base up (2.6, 2.1)" causality="output" variability="continuous" initial="calculated" unit="N"/>
    <Float64 name="i_a" valueReference="9" description="Armature current, L di_a/dt + R i_a + e = v (2.7)" causality="output" variability="continuous" initial="calculated" unit="A"/>
    <Float64 name="v" valueReference="10" description="Armature terminal voltage: the demanded voltage clamped to v_max, or R i_a + e while the current limit holds i_a" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="P_el" valueReference="11" description="Electrical power delivered by the amplifier, v i_a" causality="output" variability="continuous" initial="calculated" unit="W"/>
    <Boolean name="saturated" valueReference="12" description="True while the voltage limit v_max or the current limit i_max is active" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="m_plant" valueReference="13" description="Isolated mass m the loop is closed around, for the Routh-Hurwitz check (2.22) at initialization; 0 = unknown, no check" causality="parameter" variability="fixed" initial="exact" min="0" unit="kg" start="0"/>
    <Float64 name="k_plant" valueReference="14" description="Passive stiffness k of that isolator (2.2), for the check (2.22); 0 = unknown, no check" causality="parameter" variability="fixed" initial="exact" min="0" unit="N/m" start="0"/>
    <Float64 name="c_plant" valueReference="15" description="Passive damping c of that isolator (2.2), for the check (2.22)" causality="parameter" variability="fixed" initial="exact" min="0" unit="N.s/m" start="0"/>
    <Enumeration name="control_mode" valueReference="16" description="Source of the control voltage: the input v_in, or the general law (2.15)" causality="parameter" variability="fixed" initial="exact" declaredType="ControlMode" start="1"/>
    <Float64 name="K_a" valueReference="17" description="Force constant K_a = A_1 A_2 i_f (2.4-2.6); the thesis gives no value (our choice)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="N/A" start="100"/>
    <Float64 name="R" valueReference="18" description="Armature resistance (2.7), &gt; 0; the thesis gives no value (our choice)" causality="parameter" variability="fixed" initial="exact" min="1e-60" unit="Ohm" start="1"/>
    <Float64 name="L" valueReference="19" description="Armature inductance (2.7), &gt;= 0; 0 = ideal generator (tau = 0). Default: tau&apos; = L w_n / R = 0.3 (section 2.5) on the Table 3.1 plant" causality="parameter" variability="fixed" initial="exact" min="0" unit="H" start="0.03824264635194588"/>
    <Float64 name="K_e" valueReference="20" description="Counter-emf constant, e = -K_e zdot (K_e &gt;= 0: a shorted coil damps; K_e = K_a for an ideal machine; 0 = neglected, as in the thesis)" causality="parameter" variability="fixed" initial="exact" min="0" unit="V.s/m" start="0"/>
    <Float64 name="k_1" valueReference="21" description="Absolute position gain (2.15); default nu_x = 0.5 (section 2.6.5)" causality="parameter" variability="fixed" initial="exact" unit="V/m" start="20"/>
    <Float64 name="k_2" valueReference="22" description="Absolute velocity gain (2.15); default zeta_x = 1 (section 2.6.5)" causality="parameter" variability="fixed" initial="exact" unit="V.s/m" start="10.19803902718557"/>
    <Float64 name="k_3" valueReference="23" description="Absolute acceleration gain (2.15)" causality="parameter" variability="fixed" initial="exact" unit="V.s2/m" start="0"/>
    <Float64 name="k_4" valueReference="24" description="Relative position gain (2.15); default nu_z = -0.5 (section 2.6.5)" causality="parameter" variability="fixed" initial="exact" unit="V/m" start="-20"/>
    <Float64 name="k_5" valueReference="25" description="Relative velocity gain (2.15)" causality="parameter" variability="fixed" initial="exact" unit="V.s/m" start="0"/>
    <Float64 name="k_6" valueReference="26" description="Relative acceleration gain (2.15)" causality="parameter" variability="fixed" initial="exact" unit="V.s2/m" start="0"/>
    <Float64 name="v_max" valueReference="27" description="Amplifier voltage limit |v| &lt;= v_max; 0 = none (thesis)" causality="parameter" variability="fixed" initial="exact" min="0" unit="V" start="0"/>
    <Float64 name="i_max" valueReference="28" description="Amplifier current limit |i_a| &lt;= i_max; 0 = none (thesis)" causality="parameter" variability="fixed" initial="exact" min="0" unit="A" start="0"/>
    <Float64 name="time" valueReference="29" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="8" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="9" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="10" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="11" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="12" dependencies="1 2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="8" dependencies="1 2 3 4 5 6 7 16 17 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="9" dependencies="1 2 3 4 5 6 7 16 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="10" dependencies="1 2 3 4 5 6 7 16 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="11" dependencies="1 2 3 4 5 6 7 16 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="12" dependencies="1 2 3 4 5 6 7 16 18 19 20 21 22 23 24 25 26 27 28" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
  </ModelStructure>
</fmiModelDescription>
