<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="Foreign2" guid="{6a3c2b1e-f0e2-4d1c-9a1b-foreign2}"
  description="A C test FMU: ends itself at t_end, String outputs, units from declared types"
  generationTool="hand-written (tests/c-fmus)" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="Foreign2" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Position"><Real quantity="Length" unit="m"/></SimpleType>
    <SimpleType name="Force"><Real quantity="Force" unit="N"/></SimpleType>
    <SimpleType name="Time"><Real quantity="Time" unit="s"/></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <ScalarVariable name="t_end" valueReference="0" causality="parameter" variability="tunable" description="the FMU ends the simulation at the first communication point at or after this time">
      <Real declaredType="Time" start="1e9"/>
    </ScalarVariable>
    <ScalarVariable name="k" valueReference="1" causality="parameter" variability="tunable" description="gain of x' = k u">
      <Real start="2"/>
    </ScalarVariable>
    <ScalarVariable name="u" valueReference="2" causality="input" variability="continuous" description="input">
      <Real declaredType="Force" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="y" valueReference="3" causality="output" variability="continuous" initial="exact" description="y = x">
      <Real declaredType="Position" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="n" valueReference="4" causality="output" variability="discrete" initial="exact" description="steps taken">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="done" valueReference="5" causality="output" variability="discrete" initial="exact" description="time &gt;= t_end">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="prefix" valueReference="6" causality="parameter" variability="tunable" description="first word of label">
      <String start="step"/>
    </ScalarVariable>
    <ScalarVariable name="label" valueReference="7" causality="output" variability="discrete" initial="calculated" description="prefix, steps and time, with a comma and quotes">
      <String/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="8" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="8" dependencies="7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
