<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Stair"
  instantiationToken="{9d8c7b6a-5f4e-4d3c-8b2a-1f0e9d8c7b6a}"
  description="A counter stepping up every second by time or step events (model exchange): a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured">

  <ModelExchange
    modelIdentifier="Stair"
    needsCompletedIntegratorStep="true"
    canGetAndSetFMUState="false"
    canSerializeFMUState="false"/>

  <LogCategories>
    <Category name="logEvents" description="Events"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.2"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Int32 name="counter" valueReference="1" causality="output" variability="discrete" initial="exact" start="1"/>
    <Int32 name="stop_count" valueReference="2" causality="parameter" variability="fixed" start="0"/>
    <Boolean name="step_events" valueReference="3" causality="parameter" variability="fixed" start="false"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="1" dependencies=""/>
  </ModelStructure>

</fmiModelDescription>
