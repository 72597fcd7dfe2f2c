<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="Foreign3" instantiationToken="{0c5e3f4a-9b1d-4e2f-8a7c-foreign3}"
  description="A C test FMU: every FMI 3.0 type but Clock, arrays, ends itself at t_end, units from declared types"
  generationTool="hand-written (tests/c-fmus)">
  <CoSimulation modelIdentifier="Foreign3" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions>
    <Unit name="m"><BaseUnit m="1"/></Unit>
    <Unit name="N"><BaseUnit kg="1" m="1" s="-2"/></Unit>
    <Unit name="s"><BaseUnit s="1"/></Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Time" quantity="Time" unit="s"/>
    <Float64Type name="Force" quantity="Force" unit="N"/>
    <Float64Type name="Position" quantity="Length" unit="m"/>
    <EnumerationType name="Mode">
      <Item name="a" value="1"/>
      <Item name="b" value="2"/>
      <Item name="c" value="3"/>
    </EnumerationType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous" description="time"/>
    <Float64 name="t_end" valueReference="1" causality="parameter" variability="tunable" declaredType="Time" start="1e9" description="the FMU ends the simulation at the first communication point at or after this time"/>
    <Float32 name="u_f32" valueReference="2" causality="input" start="1.5"/>
    <Float32 name="y_f32" valueReference="3" causality="output" description="2 u_f32 + time"/>
    <Float64 name="u_f64" valueReference="4" causality="input" declaredType="Force" start="0.25"/>
    <Float64 name="y_f64" valueReference="5" causality="output" declaredType="Position" description="x, x' = 2 u_f64"/>
    <Int8 name="u_i8" valueReference="6" causality="input" start="-3"/>
    <Int8 name="y_i8" valueReference="7" causality="output" description="u_i8 + steps"/>
    <UInt8 name="u_u8" valueReference="8" causality="input" start="200"/>
    <UInt8 name="y_u8" valueReference="9" causality="output" description="u_u8 + steps"/>
    <Int16 name="u_i16" valueReference="10" causality="input" start="-300"/>
    <Int16 name="y_i16" valueReference="11" causality="output" description="u_i16 + steps"/>
    <UInt16 name="u_u16" valueReference="12" causality="input" start="60000"/>
    <UInt16 name="y_u16" valueReference="13" causality="output" description="u_u16 + steps"/>
    <Int32 name="u_i32" valueReference="14" causality="input" start="-70000"/>
    <Int32 name="y_i32" valueReference="15" causality="output" description="u_i32 + steps"/>
    <UInt32 name="u_u32" valueReference="16" causality="input" start="4000000000"/>
    <UInt32 name="y_u32" valueReference="17" causality="output" description="u_u32 + steps"/>
    <Int64 name="u_i64" valueReference="18" causality="input" start="-5000000000"/>
    <Int64 name="y_i64" valueReference="19" causality="output" description="u_i64 + steps"/>
    <UInt64 name="u_u64" valueReference="20" causality="input" start="10000000000"/>
    <UInt64 name="y_u64" valueReference="21" causality="output" description="u_u64 + steps"/>
    <Boolean name="u_bool" valueReference="22" causality="input" start="false"/>
    <Boolean name="y_bool" valueReference="23" causality="output" description="u_bool xor (steps odd)"/>
    <String name="prefix" valueReference="24" causality="parameter" variability="tunable"><Start value="step"/></String>
    <String name="label" valueReference="25" causality="output" description="prefix, steps and time, with a comma and quotes"/>
    <Binary name="u_bin" valueReference="26" causality="input"><Start value="0a0b"/></Binary>
    <Binary name="y_bin" valueReference="27" causality="output" description="each byte of u_bin + steps"/>
    <Enumeration name="mode" valueReference="28" causality="output" declaredType="Mode" description="1 + steps mod 3"/>
    <Float64 name="gains" valueReference="29" causality="parameter" variability="tunable" start="1 2 3"><Dimension start="3"/></Float64>
    <Float64 name="v" valueReference="30" causality="output" description="gains time"><Dimension start="3"/></Float64>
    <UInt64 name="n_w" valueReference="31" causality="structuralParameter" variability="fixed" start="2" description="size of w"/>
    <Int32 name="w" valueReference="32" causality="output" description="steps (i + 1)"><Dimension valueReference="31"/></Int32>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies="2"/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="7" dependencies="6"/>
    <Output valueReference="9" dependencies="8"/>
    <Output valueReference="11" dependencies="10"/>
    <Output valueReference="13" dependencies="12"/>
    <Output valueReference="15" dependencies="14"/>
    <Output valueReference="17" dependencies="16"/>
    <Output valueReference="19" dependencies="18"/>
    <Output valueReference="21" dependencies="20"/>
    <Output valueReference="23" dependencies="22"/>
    <Output valueReference="25" dependencies=""/>
    <Output valueReference="27" dependencies="26"/>
    <Output valueReference="28" dependencies=""/>
    <Output valueReference="30" dependencies=""/>
    <Output valueReference="32" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies="2"/>
    <InitialUnknown valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies="6"/>
    <InitialUnknown valueReference="9" dependencies="8"/>
    <InitialUnknown valueReference="11" dependencies="10"/>
    <InitialUnknown valueReference="13" dependencies="12"/>
    <InitialUnknown valueReference="15" dependencies="14"/>
    <InitialUnknown valueReference="17" dependencies="16"/>
    <InitialUnknown valueReference="19" dependencies="18"/>
    <InitialUnknown valueReference="21" dependencies="20"/>
    <InitialUnknown valueReference="23" dependencies="22"/>
    <InitialUnknown valueReference="25" dependencies=""/>
    <InitialUnknown valueReference="27" dependencies="26"/>
    <InitialUnknown valueReference="28" dependencies=""/>
    <InitialUnknown valueReference="30" dependencies=""/>
    <InitialUnknown valueReference="32" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
