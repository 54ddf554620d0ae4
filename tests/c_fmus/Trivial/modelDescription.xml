<?xml version="1.0" encoding="UTF-8"?>
<!-- Trivial: y = u and nothing else, a C test FMU for importer benchmarks (tests/c_fmus/Trivial/Trivial.c). -->
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Trivial"
  guid="{7c0e5b1a-4f2d-4e8b-b3a6-2d9f1c8e0a57}"
  description="y = u, no internal work: a C test FMU that measures an importer's own cost per step"
  generationTool="airmotor tests/c_fmus (hand-written C)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="Trivial"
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
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"
      description="The input">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous" initial="calculated"
      description="y = u">
      <Real/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1" dependenciesKind="constant"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="2" dependencies="1"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
