<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="VanDerPol"
  guid="{2f4e6a8c-1b3d-4f5e-8a7c-9b0d1e2f3a4c}"
  description="The Van der Pol oscillator (model exchange): a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured"
  numberOfEventIndicators="0">

  <ModelExchange
    modelIdentifier="VanDerPol"
    completedIntegratorStepNotNeeded="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"/>

  <LogCategories>
    <Category name="logEvents" description="Events"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="20" stepSize="0.1"/>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="x0" valueReference="1" causality="output" variability="continuous" initial="exact">
      <Real start="2"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="der(x0)" valueReference="2" causality="local" variability="continuous" initial="calculated">
      <Real derivative="2"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="x1" valueReference="3" causality="output" variability="continuous" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="der(x1)" valueReference="4" causality="local" variability="continuous" initial="calculated">
      <Real derivative="4"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="mu" valueReference="5" causality="parameter" variability="fixed" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="2"/>
      <Unknown index="4" dependencies="4"/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="5" dependencies="2 4"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="5" dependencies="2 4 6"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
