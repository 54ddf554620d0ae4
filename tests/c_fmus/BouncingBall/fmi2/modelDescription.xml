<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="BouncingBall"
  guid="{6b3e1a9f-0c2d-4e5f-9a8b-7c6d5e4f3a2b}"
  description="A ball bouncing on the ground: state events (model exchange): a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured"
  numberOfEventIndicators="1">

  <ModelExchange
    modelIdentifier="BouncingBall"
    completedIntegratorStepNotNeeded="false"
    canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"/>

  <LogCategories>
    <Category name="logEvents" description="Events"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous">
      <Real/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="h" valueReference="1" causality="output" variability="continuous" initial="exact">
      <Real start="1"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated">
      <Real derivative="2"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="v" valueReference="3" causality="output" variability="continuous" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="der(v)" valueReference="4" causality="local" variability="continuous" initial="calculated">
      <Real derivative="4"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="g" valueReference="5" causality="parameter" variability="fixed" initial="exact">
      <Real start="9.81"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="e" valueReference="6" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.7"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="v_min" valueReference="7" causality="parameter" variability="fixed" initial="exact">
      <Real start="0.1"/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="2"/>
      <Unknown index="4" dependencies="4"/>
    </Outputs>
    <Derivatives>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="5" dependencies=""/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3" dependencies="4"/>
      <Unknown index="5" dependencies="6"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
