<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="PiController" instantiationToken="{7eabf4b3-9666-1e58-7408-a5a692984687}" description="Discrete PI controller with feed-forward, clamped output and a choice of anti-windup (none, conditional integration, back-calculation)" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="PiController" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000.0"/>
    </Unit>
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: break-away, stick, direction reversal, region switch"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that failed, with the reason"/>
    <Category name="logStatusFatal" description="Internal failures after which the instance is unusable"/>
    <Category name="logCalls" description="Every call into the FMU with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="setpoint" valueReference="1" description="Reference r" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="measurement" valueReference="2" description="Measured output y" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="feed_forward" valueReference="3" description="Added to the PI&apos;s output before the clamp" causality="input" variability="continuous" start="0.0"/>
    <Float64 name="u" valueReference="4" description="Clamped output, held between samples" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="error" valueReference="5" description="Error r - y at the last sample" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="integral" valueReference="6" description="Integral term of the PI" causality="output" variability="continuous" initial="calculated"/>
    <Float64 name="kp" valueReference="7" description="Proportional gain kp." causality="parameter" variability="fixed" initial="exact" min="-1000000000.0" max="1000000000.0" start="2.0"/>
    <Float64 name="ki" valueReference="8" description="Integral gain ki (per second)." causality="parameter" variability="fixed" initial="exact" unit="1/s" min="-1000000000.0" max="1000000000.0" start="4.0"/>
    <Float64 name="sample_period" valueReference="9" description="Sample period of the discrete law (u is held between samples)." causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-9" max="1000.0" start="0.001"/>
    <Float64 name="output_min" valueReference="10" description="Smallest output." causality="parameter" variability="fixed" initial="exact" start="-0.05"/>
    <Float64 name="output_max" valueReference="11" description="Largest output." causality="parameter" variability="fixed" initial="exact" start="0.05"/>
    <Int32 name="antiwindup" valueReference="12" description="Anti-windup: 0 none, 1 conditional integration, 2 back-calculation." causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="1"/>
    <Float64 name="tracking_time" valueReference="13" description="Tracking time constant of the back-calculation (antiwindup = 2)." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="1000000.0" start="0.5"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
  </ModelStructure>
</fmiModelDescription>
