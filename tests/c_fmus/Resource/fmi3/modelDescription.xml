<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Resource"
  instantiationToken="{7e8f9a0b-1c2d-4e3f-8a4b-5c6d7e8f9a0b}"
  description="Reads its output from resources/y.txt: a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured">

  <CoSimulation
    modelIdentifier="Resource"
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
    <Int32 name="y" valueReference="1" causality="output" variability="discrete" initial="calculated"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
    <InitialUnknown valueReference="1" dependencies=""/>
  </ModelStructure>

</fmiModelDescription>
