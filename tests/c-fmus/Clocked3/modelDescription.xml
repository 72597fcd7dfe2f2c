<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Clocked3" instantiationToken="{7d2e1c0b-3a4f-4b5c-8d6e-clocked3}"
  description="A test description: Scheduled Execution only (a clocked model partition), no Co-Simulation"
  generationTool="hand-written (tests/c-fmus)">
  <ScheduledExecution modelIdentifier="Clocked3"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Clock name="tick" valueReference="1" causality="input" intervalVariability="constant" intervalDecimal="0.1"/>
    <Float64 name="x" valueReference="2" causality="output" variability="discrete" clocks="1" description="counts the ticks"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2"/>
    <InitialUnknown valueReference="2"/>
  </ModelStructure>
</fmiModelDescription>
