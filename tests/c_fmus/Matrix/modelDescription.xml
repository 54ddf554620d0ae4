<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Matrix"
  instantiationToken="{1c2d3e4f-5a6b-4c7d-8e9f-0a1b2c3d4e5f}"
  description="y = A u, the sizes set by structural parameters: a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured">

  <CoSimulation
    modelIdentifier="Matrix"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="false"
    canSerializeFMUState="false"
    hasEventMode="false"/>

  <LogCategories>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <UInt64 name="m" valueReference="1" causality="structuralParameter" variability="fixed" start="2" min="1" max="8"/>
    <UInt64 name="n" valueReference="2" causality="structuralParameter" variability="fixed" start="3" min="1" max="8"/>
    <Float64 name="A" valueReference="3" causality="parameter" variability="fixed" start="1 2 3 4 5 6" min="-100" max="100">
      <Dimension valueReference="1"/>
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="u" valueReference="4" causality="input" variability="continuous" start="0 0 0">
      <Dimension valueReference="2"/>
    </Float64>
    <Float64 name="y" valueReference="5" causality="output" variability="continuous" initial="calculated">
      <Dimension valueReference="1"/>
    </Float64>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="5" dependencies="4"/>
    <InitialUnknown valueReference="5" dependencies="3 4"/>
  </ModelStructure>

</fmiModelDescription>
