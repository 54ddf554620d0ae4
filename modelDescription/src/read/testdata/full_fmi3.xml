<?xml version="1.0" encoding="UTF-8"?>
<!-- A hand-written FMI 3.0 model description using every variable type and most features. -->
<fmiModelDescription fmiVersion="3.0.1" modelName="Full3" instantiationToken="{3a9b2b1e-0000-4000-8000-000000000003}"
  description="Every FMI 3.0 feature" author="B. Author" version="3" copyright="none" license="BSD"
  generationTool="hand" generationDateAndTime="2024-02-02T00:00:00Z" variableNamingConvention="flat" someVendorAttribute="1">
  <ModelExchange modelIdentifier="Full3_me" needsCompletedIntegratorStep="true" providesEvaluateDiscreteStates="true"/>
  <CoSimulation modelIdentifier="Full3" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true"
    providesAdjointDerivatives="true" providesPerElementDependencies="false"
    canHandleVariableCommunicationStepSize="true" fixedInternalStepSize="0.001" maxOutputDerivativeOrder="1"
    recommendedIntermediateInputSmoothness="1" providesIntermediateUpdate="true" mightReturnEarlyFromDoStep="true"
    canReturnEarlyAfterIntermediateUpdate="true" hasEventMode="true" providesEvaluateDiscreteStates="false"/>
  <ScheduledExecution modelIdentifier="Full3_se"/>
  <UnitDefinitions>
    <Unit name="s"><BaseUnit s="1"/></Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="s/rad" inverse="true"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm" nominal="100"/>
    <Float32Type name="Ratio" min="0" max="1"/>
    <Int8Type name="Small" min="-10" max="10"/>
    <UInt64Type name="Big"/>
    <BooleanType name="Flag"/>
    <StringType name="Text" description="some text"/>
    <BinaryType name="Blob" mimeType="application/octet-stream" maxSize="16"/>
    <EnumerationType name="Color" quantity="Color">
      <Item name="red" value="1"/>
      <Item name="green" value="2" description="Green"/>
    </EnumerationType>
    <ClockType name="Tick" intervalVariability="constant" intervalDecimal="0.1"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logEvents"/>
  </LogCategories>
  <DefaultExperiment startTime="1" stopTime="3" stepSize="0.5"/>
  <Annotations><Annotation type="x"><free>form</free></Annotation></Annotations>
  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="w" valueReference="1" causality="input" declaredType="AngularVelocity" start="0"/>
    <Float32 name="f32" valueReference="2" causality="parameter" variability="fixed" declaredType="Ratio" start="0.5"/>
    <Int8 name="i8" valueReference="3" causality="parameter" variability="fixed" declaredType="Small" start="-5"/>
    <UInt8 name="u8" valueReference="4" causality="parameter" variability="fixed" start="255"/>
    <Int16 name="i16" valueReference="5" causality="input" start="-300"/>
    <UInt16 name="u16" valueReference="6" causality="output"/>
    <Int32 name="i32" valueReference="7" initial="exact" start="1"/>
    <UInt32 name="n" valueReference="8" causality="structuralParameter" variability="fixed" start="3"/>
    <Int64 name="i64" valueReference="9" causality="parameter" variability="tunable" start="-9223372036854775808"/>
    <UInt64 name="u64" valueReference="10" causality="parameter" variability="fixed" declaredType="Big" start="18446744073709551615"/>
    <Boolean name="b" valueReference="11" causality="input" start="true" declaredType="Flag"/>
    <String name="s" valueReference="12" causality="parameter" variability="fixed" declaredType="Text">
      <Start value="hello"/>
    </String>
    <Binary name="bin" valueReference="13" causality="parameter" variability="fixed" declaredType="Blob" mimeType="application/octet-stream" maxSize="16">
      <Start value="0aff"/>
    </Binary>
    <Enumeration name="color" valueReference="14" causality="parameter" variability="fixed" declaredType="Color" start="2"/>
    <Clock name="tick" valueReference="15" causality="input" declaredType="Tick" intervalVariability="constant" intervalDecimal="0.1" canBeDeactivated="false" priority="0"/>
    <Float64 name="x" valueReference="16" initial="exact" start="1">
      <Alias name="x_alias" description="another name" displayUnit="rpm"/>
    </Float64>
    <Float64 name="der(x)" valueReference="17" derivative="16"/>
    <Float64 name="arr" valueReference="18" causality="parameter" variability="fixed" start="1 2 3">
      <Dimension valueReference="8"/>
    </Float64>
    <Float64 name="mat" valueReference="19" causality="parameter" variability="fixed" start="1 2 3 4">
      <Dimension start="2"/>
      <Dimension start="2"/>
    </Float64>
    <Float64 name="y" valueReference="20" causality="output" initial="calculated" unit="rad/s" displayUnit="s/rad"/>
    <Int32 name="yc" valueReference="21" causality="output" clocks="15"/>
    <Float64 name="ev" valueReference="22" someAttribute="ignored">
      <Annotations><Annotation type="t">anything <goes/></Annotation></Annotations>
    </Float64>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="20" dependencies="1 11" dependenciesKind="dependent constant"/>
    <Output valueReference="21"/>
    <ContinuousStateDerivative valueReference="17" dependencies="16"/>
    <ClockedState valueReference="7"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="17"/>
    <InitialUnknown valueReference="20" dependencies="1 16"/>
    <EventIndicator valueReference="22" dependencies="16"/>
  </ModelStructure>
</fmiModelDescription>
