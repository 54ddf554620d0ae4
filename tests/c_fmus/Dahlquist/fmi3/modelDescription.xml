<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Dahlquist"
  instantiationToken="{4a5b6c7d-8e9f-4a0b-9c1d-2e3f4a5b6c7d}"
  description="The test equation x' = -k x (co-simulation with a fixed Euler step of 0.1, and model exchange): a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured">

  <ModelExchange
    modelIdentifier="Dahlquist"
    needsCompletedIntegratorStep="true"
    canGetAndSetFMUState="false"
    canSerializeFMUState="false"/>

  <CoSimulation
    modelIdentifier="Dahlquist"
    canHandleVariableCommunicationStepSize="true"
    canGetAndSetFMUState="false"
    canSerializeFMUState="false"
    hasEventMode="false"/>

  <LogCategories>
    <Category name="logEvents" description="Events"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="x" valueReference="1" causality="output" variability="continuous" initial="exact" start="1"/>
    <Float64 name="der(x)" valueReference="2" causality="local" variability="continuous" initial="calculated" derivative="1"/>
    <Float64 name="k" valueReference="3" causality="parameter" variability="fixed" start="1"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="1" dependencies="1"/>
    <ContinuousStateDerivative valueReference="2" dependencies="1"/>
    <InitialUnknown valueReference="2" dependencies="1 3"/>
  </ModelStructure>

</fmiModelDescription>
