<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Feedthrough"
  instantiationToken="{8e1f5a2c-3b6d-4c7e-9f80-a1b2c3d4e5f6}"
  description="Every FMI 3.0 type from input to output: a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured">

  <CoSimulation
    modelIdentifier="Feedthrough"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="false"
    canSerializeFMUState="false"
    hasEventMode="false"/>

  <TypeDefinitions>
    <EnumerationType name="Option">
      <Item name="Option 1" value="1" description="First option"/>
      <Item name="Option 2" value="2" description="Second option"/>
    </EnumerationType>
  </TypeDefinitions>

  <LogCategories>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="2" stepSize="0.1"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float32 name="Float32_continuous_input" valueReference="1" causality="input" variability="continuous" start="0"/>
    <Float32 name="Float32_continuous_output" valueReference="2" causality="output" variability="continuous" initial="calculated"/>
    <Float32 name="Float32_discrete_input" valueReference="3" causality="input" variability="discrete" start="0"/>
    <Float32 name="Float32_discrete_output" valueReference="4" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="Float64_fixed_parameter" valueReference="5" causality="parameter" variability="fixed" start="0"/>
    <Float64 name="Float64_fixed_output" valueReference="6" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="Float64_tunable_parameter" valueReference="7" causality="parameter" variability="tunable" start="0"/>
    <Float64 name="Float64_tunable_output" valueReference="8" causality="output" variability="discrete" initial="calculated"/>
    <Float64 name="Float64_continuous_input" valueReference="9" causality="input" variability="continuous" start="0"/>
    <Float64 name="Float64_continuous_output" valueReference="10" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="Float64_discrete_input" valueReference="11" causality="input" variability="discrete" start="0"/>
    <Float64 name="Float64_discrete_output" valueReference="12" causality="output" variability="discrete" initial="calculated"/>
    <Int8 name="Int8_input" valueReference="13" causality="input" variability="discrete" start="0"/>
    <Int8 name="Int8_output" valueReference="14" causality="output" variability="discrete" initial="calculated"/>
    <UInt8 name="UInt8_input" valueReference="15" causality="input" variability="discrete" start="0"/>
    <UInt8 name="UInt8_output" valueReference="16" causality="output" variability="discrete" initial="calculated"/>
    <Int16 name="Int16_input" valueReference="17" causality="input" variability="discrete" start="0"/>
    <Int16 name="Int16_output" valueReference="18" causality="output" variability="discrete" initial="calculated"/>
    <UInt16 name="UInt16_input" valueReference="19" causality="input" variability="discrete" start="0"/>
    <UInt16 name="UInt16_output" valueReference="20" causality="output" variability="discrete" initial="calculated"/>
    <Int32 name="Int32_input" valueReference="21" causality="input" variability="discrete" start="0"/>
    <Int32 name="Int32_output" valueReference="22" causality="output" variability="discrete" initial="calculated"/>
    <UInt32 name="UInt32_input" valueReference="23" causality="input" variability="discrete" start="0"/>
    <UInt32 name="UInt32_output" valueReference="24" causality="output" variability="discrete" initial="calculated"/>
    <Int64 name="Int64_input" valueReference="25" causality="input" variability="discrete" start="0"/>
    <Int64 name="Int64_output" valueReference="26" causality="output" variability="discrete" initial="calculated"/>
    <UInt64 name="UInt64_input" valueReference="27" causality="input" variability="discrete" start="0"/>
    <UInt64 name="UInt64_output" valueReference="28" causality="output" variability="discrete" initial="calculated"/>
    <Boolean name="Boolean_input" valueReference="29" causality="input" variability="discrete" start="false"/>
    <Boolean name="Boolean_output" valueReference="30" causality="output" variability="discrete" initial="calculated"/>
    <String name="String_input" valueReference="31" causality="input" variability="discrete">
      <Start value=""/>
    </String>
    <String name="String_output" valueReference="32" causality="output" variability="discrete" initial="calculated"/>
    <Binary name="Binary_input" valueReference="33" causality="input" variability="discrete">
      <Start value="666f6f"/>
    </Binary>
    <Binary name="Binary_output" valueReference="34" causality="output" variability="discrete" initial="calculated"/>
    <Enumeration name="Enumeration_input" valueReference="35" causality="input" variability="discrete" declaredType="Option" start="1"/>
    <Enumeration name="Enumeration_output" valueReference="36" causality="output" variability="discrete" declaredType="Option" initial="calculated"/>
    <Float64 name="Float64_array_input" valueReference="37" causality="input" variability="continuous" start="0 0 0">
      <Dimension start="3"/>
    </Float64>
    <Float64 name="Float64_array_output" valueReference="38" causality="output" variability="continuous" initial="calculated">
      <Dimension start="3"/>
    </Float64>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="2" dependencies="1" dependenciesKind="constant"/>
    <Output valueReference="4" dependencies="3" dependenciesKind="constant"/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="10" dependencies="9" dependenciesKind="constant"/>
    <Output valueReference="12" dependencies="11" dependenciesKind="constant"/>
    <Output valueReference="14" dependencies="13" dependenciesKind="constant"/>
    <Output valueReference="16" dependencies="15" dependenciesKind="constant"/>
    <Output valueReference="18" dependencies="17" dependenciesKind="constant"/>
    <Output valueReference="20" dependencies="19" dependenciesKind="constant"/>
    <Output valueReference="22" dependencies="21" dependenciesKind="constant"/>
    <Output valueReference="24" dependencies="23" dependenciesKind="constant"/>
    <Output valueReference="26" dependencies="25" dependenciesKind="constant"/>
    <Output valueReference="28" dependencies="27" dependenciesKind="constant"/>
    <Output valueReference="30" dependencies="29" dependenciesKind="constant"/>
    <Output valueReference="32" dependencies="31" dependenciesKind="constant"/>
    <Output valueReference="34" dependencies="33" dependenciesKind="constant"/>
    <Output valueReference="36" dependencies="35" dependenciesKind="constant"/>
    <Output valueReference="38" dependencies="37" dependenciesKind="constant"/>
    <InitialUnknown valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="4" dependencies="3"/>
    <InitialUnknown valueReference="6" dependencies="5"/>
    <InitialUnknown valueReference="8" dependencies="7"/>
    <InitialUnknown valueReference="10" dependencies="9"/>
    <InitialUnknown valueReference="12" dependencies="11"/>
    <InitialUnknown valueReference="14" dependencies="13"/>
    <InitialUnknown valueReference="16" dependencies="15"/>
    <InitialUnknown valueReference="18" dependencies="17"/>
    <InitialUnknown valueReference="20" dependencies="19"/>
    <InitialUnknown valueReference="22" dependencies="21"/>
    <InitialUnknown valueReference="24" dependencies="23"/>
    <InitialUnknown valueReference="26" dependencies="25"/>
    <InitialUnknown valueReference="28" dependencies="27"/>
    <InitialUnknown valueReference="30" dependencies="29"/>
    <InitialUnknown valueReference="32" dependencies="31"/>
    <InitialUnknown valueReference="34" dependencies="33"/>
    <InitialUnknown valueReference="36" dependencies="35"/>
    <InitialUnknown valueReference="38" dependencies="37"/>
  </ModelStructure>

</fmiModelDescription>
