<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Counter"
  guid="{3f1a9c52-7d4e-4b8a-9c61-5e2f0d8b7a13}"
  description="A discrete counter with Boolean and String variables, discard and terminate requests: a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="Counter"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"
    providesDirectionalDerivative="false"/>

  <LogCategories>
    <Category name="logEvents" description="Every counter increment"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logStatusDiscard" description="Discarded steps"/>
    <Category name="logStatusError" description="Errors"/>
    <Category name="logAll" description="All of the above"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="counter" valueReference="0" causality="output" variability="discrete" initial="exact"
      description="Increments every period seconds while enabled">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="period" valueReference="1" causality="parameter" variability="fixed" initial="exact"
      description="Time between increments (below 0.01 draws a warning)">
      <Real start="0.1"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="enabled" valueReference="2" causality="input" variability="discrete"
      description="While false the counter holds">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="flag" valueReference="3" causality="output" variability="discrete" initial="exact"
      description="Toggles at every increment">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="label" valueReference="4" causality="parameter" variability="fixed" initial="exact"
      description="Prefix of echo">
      <String start="counter"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="echo" valueReference="5" causality="output" variability="discrete" initial="calculated"
      description="label:counter">
      <String/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="terminate_at" valueReference="6" causality="parameter" variability="fixed" initial="exact"
      description="The step that reaches this time returns fmi2Discard with fmi2Terminated = true">
      <Real start="1e9"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="discard_at" valueReference="7" causality="parameter" variability="fixed" initial="exact"
      description="The step containing this time returns fmi2Discard once, computed up to it">
      <Real start="1e9"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="x" valueReference="8" causality="output" variability="continuous" initial="calculated"
      description="The FMU's time">
      <Real/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="9" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6" dependencies="5" dependenciesKind="dependent"/>
      <Unknown index="9" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
