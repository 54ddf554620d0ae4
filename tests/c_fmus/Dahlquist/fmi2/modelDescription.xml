<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Dahlquist"
  guid="{4a5b6c7d-8e9f-4a0b-9c1d-2e3f4a5b6c7d}"
  description="The test equation x' = -k x (co-simulation with a fixed Euler step of 0.1, and model exchange): a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="Dahlquist"
    completedIntegratorStepNotNeeded="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"/>

  <CoSimulation
    modelIdentifier="Dahlquist"
    canHandleVariableCommunicationStepSize="true"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"/>

  <LogCategories>
    <Category name="logEvents" description="Events"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="10" stepSize="0.1"/>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="x" valueReference="1" causality="output" variability="continuous" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="der(x)" valueReference="2" causality="local" variability="continuous" initial="calculated">
      <Real derivative="2"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="k" valueReference="3" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="2"/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="2"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="2 4"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
