<?xml version="1.0" encoding="UTF-8"?>
<!-- A hand-written FMI 2.0 model description using every variable type and most features. -->
<fmiModelDescription
  xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance"
  fmiVersion="2.0"
  modelName="Full2"
  guid="{8c4e810f-3df3-4a00-8276-176fa3c9f000}"
  description="Every FMI 2.0 feature"
  author="A. Author"
  version="1.2"
  copyright="(c) nobody"
  license="MIT"
  generationTool="hand"
  generationDateAndTime="2024-01-01T00:00:00Z"
  variableNamingConvention="structured"
  numberOfEventIndicators="1"
  vendorAttribute="ignored">
  <ModelExchange modelIdentifier="Full2_me" completedIntegratorStepNotNeeded="true" canGetAndSetFMUstate="true">
    <SourceFiles><File name="a.c"/><File name="b.c"/></SourceFiles>
  </ModelExchange>
  <CoSimulation modelIdentifier="Full2" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true"
    canInterpolateInputs="true" maxOutputDerivativeOrder="2" canRunAsynchronuously="false"
    canBeInstantiatedOnlyOncePerProcess="1" canNotUseMemoryManagementFunctions="true"
    canGetAndSetFMUstate="true" canSerializeFMUstate="false" providesDirectionalDerivative="true"
    unknownFlag="whatever"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/><DisplayUnit name="ms" factor="1000"/></Unit>
    <Unit name="K"><BaseUnit K="1"/><DisplayUnit name="degC" factor="1" offset="-273.15"/></Unit>
    <Unit name="bar"><BaseUnit kg="1" m="-1" s="-2" factor="1e5"/><DisplayUnit name="kPa" factor="100"/></Unit>
    <Unit name="mol/(A.cd.rad)"><BaseUnit mol="1" A="-1" cd="-1" rad="-1" offset="0"/></Unit>
    <Unit name="1"/>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Temperature" description="A temperature">
      <Real quantity="ThermodynamicTemperature" unit="K" displayUnit="degC" min="0" nominal="300" relativeQuantity="false" unbounded="false"/>
    </SimpleType>
    <SimpleType name="Mode">
      <Enumeration quantity="Mode">
        <Item name="off" value="0" description="Off"/>
        <Item name="on" value="1"/>
        <Item name="auto" value="2"/>
      </Enumeration>
    </SimpleType>
    <SimpleType name="Count"><Integer min="0" max="100"/></SimpleType>
    <SimpleType name="Switch"><Boolean/></SimpleType>
    <SimpleType name="Text"><String/></SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logAll" description="everything"/>
    <Category name="logNone"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="2.5" tolerance="1e-6" stepSize="0.001"/>
  <VendorAnnotations>
    <Tool name="vendor"><Anything deep="1"><x/>text &amp; more</Anything></Tool>
  </VendorAnnotations>
  <ModelVariables>
    <!-- 1 -->
    <ScalarVariable name="time" valueReference="0" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- 2 -->
    <ScalarVariable name="T" valueReference="1" description="inlet temperature" causality="input" variability="continuous">
      <Real declaredType="Temperature" start="293.15"/>
    </ScalarVariable>
    <!-- 3 -->
    <ScalarVariable name="x" valueReference="2" causality="local" variability="continuous" initial="exact">
      <Real start="1" unit="bar" displayUnit="kPa" min="-INF" max="1e3"/>
    </ScalarVariable>
    <!-- 4 -->
    <ScalarVariable name="der(x)" valueReference="3" causality="local" variability="continuous">
      <Real derivative="3" reinit="false"/>
    </ScalarVariable>
    <!-- 5 -->
    <ScalarVariable name="n" valueReference="0" causality="parameter" variability="fixed" initial="exact">
      <Integer declaredType="Count" start="3"/>
    </ScalarVariable>
    <!-- 6 -->
    <ScalarVariable name="flag" valueReference="0" causality="input" variability="discrete">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- 7 -->
    <ScalarVariable name="label" valueReference="0" causality="parameter" variability="fixed">
      <String declaredType="Text" start="hello &amp; bye"/>
    </ScalarVariable>
    <!-- 8 -->
    <ScalarVariable name="mode" valueReference="1" causality="parameter" variability="tunable">
      <Enumeration declaredType="Mode" start="2"/>
    </ScalarVariable>
    <!-- 9 -->
    <ScalarVariable name="y" valueReference="4" causality="output" variability="continuous" initial="calculated" canHandleMultipleSetPerTimeInstant="false">
      <Real unit="K"/>
    </ScalarVariable>
    <!-- 10: an alias of y (same base type and value reference) -->
    <ScalarVariable name="y_alias" valueReference="4" causality="local" variability="continuous">
      <Real unit="K"/>
    </ScalarVariable>
    <!-- 11 -->
    <ScalarVariable name="count" valueReference="2" causality="output" variability="discrete" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <!-- 12 -->
    <ScalarVariable name="on" valueReference="1" causality="output" variability="discrete">
      <Boolean declaredType="Switch"/>
    </ScalarVariable>
    <!-- 13 -->
    <ScalarVariable name="p_calc" valueReference="5" causality="calculatedParameter" variability="fixed">
      <Real/>
    </ScalarVariable>
    <!-- 14 -->
    <ScalarVariable name="k" valueReference="6" causality="parameter" variability="fixed" extra="1">
      <Real start="2" unit="1"/>
      <Annotations><Tool name="t"><Whatever/></Tool></Annotations>
    </ScalarVariable>
    <!-- 15 -->
    <ScalarVariable name="c" valueReference="7" variability="constant">
      <Real start="3.14"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="9" dependencies="2 6" dependenciesKind="dependent constant"/>
      <Unknown index="11" dependencies=""/>
      <Unknown index="12"/>
    </Outputs>
    <Derivatives>
      <Unknown index="4" dependencies="3"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="4" dependencies="3"/>
      <Unknown index="9" dependencies="2 3"/>
      <Unknown index="12"/>
      <Unknown index="13" dependencies="5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
