<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="2.0"
  modelName="Allocator"
  guid="{5a0c3e9d-2b71-4f68-8d4e-c19a7b6f3e20}"
  description="Allocates everything through the importer's memory callbacks, unchecked, and can leak or free twice: a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="flat"
  numberOfEventIndicators="0">

  <CoSimulation
    modelIdentifier="Allocator"
    needsExecutionTool="false"
    canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="false"
    maxOutputDerivativeOrder="0"
    canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canNotUseMemoryManagementFunctions="false"
    canGetAndSetFMUstate="false"
    canSerializeFMUstate="false"
    providesDirectionalDerivative="false"/>

  <LogCategories>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.1"/>

  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="blocks" valueReference="0" causality="parameter" variability="fixed" initial="exact"
      description="Blocks allocated at fmi2ExitInitializationMode (0 to 64)">
      <Integer start="4"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="size" valueReference="1" causality="parameter" variability="fixed" initial="exact"
      description="Doubles per block (&gt; 0)">
      <Integer start="100"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="leak" valueReference="2" causality="parameter" variability="fixed" initial="exact"
      description="Blocks not freed at fmi2FreeInstance">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="double_free" valueReference="3" causality="parameter" variability="fixed" initial="exact"
      description="Free the first block twice at fmi2FreeInstance">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="zeros" valueReference="4" causality="output" variability="discrete" initial="calculated"
      description="Sum of the magnitudes of the allocated doubles (0 with calloc semantics)">
      <Real/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="u" valueReference="5" causality="input" variability="continuous"
      description="An input">
      <Real start="0"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="y" valueReference="6" causality="output" variability="continuous" initial="calculated"
      description="u + zeros">
      <Real/>
    </ScalarVariable>
  </ModelVariables>

  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies="1 2"/>
      <Unknown index="7" dependencies="1 2 6"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies="1 2"/>
      <Unknown index="7" dependencies="1 2 6"/>
    </InitialUnknowns>
  </ModelStructure>

</fmiModelDescription>
