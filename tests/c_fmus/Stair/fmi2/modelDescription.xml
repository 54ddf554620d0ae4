<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Stair"
  guid="{9d8c7b6a-5f4e-4d3c-8b2a-1f0e9d8c7b6a}"
  description="A counter stepping up every second by time or step events (model exchange): a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="Stair"
    completedIntegratorStepNotNeeded="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"/>

  <LogCategories>
    <Category name="logEvents" description="Events"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.2"/>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="counter" valueReference="1" causality="output" variability="discrete" initial="exact">
      <Integer start="1"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="stop_count" valueReference="2" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="step_events" valueReference="3" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies=""/>
    </Outputs>
  </ModelStructure>

</fmiModelDescription>
