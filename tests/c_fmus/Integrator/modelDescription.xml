<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription
  fmiVersion="3.0"
  modelName="Integrator"
  instantiationToken="{b2d4e6f8-1a3c-4e5f-8a7b-9c0d1e2f3a4b}"
  description="y = integral of u by explicit Euler with a fixed internal step, with stop, failure and warning requests: a C test FMU for importers"
  generationTool="airmotor tests/c_fmus (hand-written C)"
  variableNamingConvention="flat">

  <CoSimulation
    modelIdentifier="Integrator"
    needsExecutionTool="false"
    canBeInstantiatedOnlyOncePerProcess="false"
    canGetAndSetFMUState="false"
    canSerializeFMUState="false"
    providesDirectionalDerivatives="false"
    providesAdjointDerivatives="false"
    providesPerElementDependencies="false"
    canHandleVariableCommunicationStepSize="true"
    maxOutputDerivativeOrder="0"
    providesIntermediateUpdate="false"
    mightReturnEarlyFromDoStep="false"
    canReturnEarlyAfterIntermediateUpdate="false"
    hasEventMode="false"
    providesEvaluateDiscreteStates="false"/>

  <LogCategories>
    <Category name="logEvents" description="The stop request"/>
    <Category name="logStatusWarning" description="Warnings (warn = true)"/>
    <Category name="logStatusError" description="Errors"/>
  </LogCategories>

  <DefaultExperiment startTime="0" stopTime="1" stepSize="0.01"/>

  <ModelVariables>
    <Float64 name="time" valueReference="0" causality="independent" variability="continuous"
      description="Simulation time"/>
    <Float64 name="u" valueReference="1" causality="input" variability="continuous" start="1"
      description="The integrand"/>
    <Float64 name="y" valueReference="2" causality="output" variability="continuous" initial="calculated"
      description="Integral of u (0 at the start time)"/>
    <Float64 name="h" valueReference="3" causality="parameter" variability="fixed" start="0.001"
      description="Fixed internal step of explicit Euler"/>
    <Int32 name="k" valueReference="4" causality="parameter" variability="fixed" start="2"
      description="An Int32 parameter (not used by the equations)"/>
    <Int32 name="n" valueReference="5" causality="output" variability="discrete" initial="calculated"
      description="Number of internal steps so far"/>
    <Boolean name="positive" valueReference="6" causality="output" variability="discrete" initial="calculated"
      description="y &gt; 0"/>
    <String name="name" valueReference="7" causality="parameter" variability="fixed"
      description="A String parameter">
      <Start value="int"/>
    </String>
    <Float64 name="stop_at" valueReference="8" causality="parameter" variability="fixed" start="1e9"
      description="fmi3DoStep sets terminateSimulation once the time reaches this"/>
    <Float64 name="fail_at" valueReference="9" causality="parameter" variability="fixed" start="1e9"
      description="fmi3DoStep returns fmi3Error once the time reaches this"/>
    <Boolean name="warn" valueReference="10" causality="parameter" variability="tunable" start="false"
      description="Every fmi3DoStep logs a warning and returns fmi3Warning"/>
  </ModelVariables>

  <ModelStructure>
    <Output valueReference="2" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies=""/>
  </ModelStructure>

</fmiModelDescription>
