<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="BouncingBall"
  instantiationToken="{6b3e1a9f-0c2d-4e5f-9a8b-7c6d5e4f3a2b}"
  description="A ball bouncing on the ground: state events (model exchange): a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C on the harness)"
  variableNamingConvention="structured">

  <ModelExchange
    modelIdentifier="BouncingBall"
    needsCompletedIntegratorStep="true"
    canGetAndSetFMUState="false"
    canSerializeFMUState="false"/>

  <LogCategories>
    <Category name="logEvents" description="Events"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="3" stepSize="0.01"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"/>
    <Float64 name="h" valueReference="1" causality="output" variability="continuous" initial="exact" start="1"/>
    <Float64 name="der(h)" valueReference="2" causality="local" variability="continuous" initial="calculated" derivative="1"/>
    <Float64 name="v" valueReference="3" causality="output" variability="continuous" initial="exact" start="0"/>
    <Float64 name="der(v)" valueReference="4" causality="local" variability="continuous" initial="calculated" derivative="3"/>
    <Float64 name="g" valueReference="5" causality="parameter" variability="fixed" start="9.81"/>
    <Float64 name="e" valueReference="6" causality="parameter" variability="tunable" start="0.7"/>
    <Float64 name="v_min" valueReference="7" causality="parameter" variability="fixed" start="0.1"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="1" dependencies="1"/>
    <Output valueReference="3" dependencies="3"/>
    <ContinuousStateDerivative valueReference="2" dependencies="3"/>
    <ContinuousStateDerivative valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies="3"/>
    <InitialUnknown valueReference="4" dependencies="5"/>
    <EventIndicator valueReference="1" dependencies="1"/>
  </ModelStructure>

</fmiModelDescription>
