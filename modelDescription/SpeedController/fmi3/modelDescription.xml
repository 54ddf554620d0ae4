<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SpeedController" instantiationToken="{1e131a38-803c-42c8-9868-835d5773d137}" description="Gain-scheduled speed controller for the air motor: PI with feed-forward at low speed, pole-assignment RST above" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="SpeedController" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000.0"/>
    </Unit>
    <Unit name="rev/min">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
      <DisplayUnit name="rad/s" factor="0.10471975511965977"/>
      <DisplayUnit name="rev/s" factor="0.016666666666666666"/>
    </Unit>
    <Unit name="count">
      <DisplayUnit name="%FS" factor="0.02442002442002442"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Model events: break-away, stick, direction reversal, region switch"/>
    <Category name="logStatusWarning" description="Calls that returned a warning"/>
    <Category name="logStatusError" description="Calls that failed, with the reason"/>
    <Category name="logStatusFatal" description="Internal failures after which the instance is unusable"/>
    <Category name="logCalls" description="Every call into the FMU with its arguments"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="10.0" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="setpoint" valueReference="1" description="Speed set-point, signed (the sign selects the direction)" causality="input" variability="continuous" unit="rev/min" start="0.0"/>
    <Float64 name="measured_adc" valueReference="2" description="Measured speed as ADC counts of the F2V voltage" causality="input" variability="continuous" unit="count" min="0.0" max="4095.0" start="800.0"/>
    <Float64 name="valve_command" valueReference="3" description="DAC command to the H-bridge valve, held between samples" causality="output" variability="continuous" initial="calculated" unit="count"/>
    <Int32 name="region" valueReference="4" description="Active local controller: 1 low, 2 medium, 3 high" causality="output" variability="discrete" initial="calculated" min="1" max="3"/>
    <Float64 name="sample_period" valueReference="5" description="Sample period of the controller." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0001" max="1.0" start="0.01"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
  </ModelStructure>
</fmiModelDescription>
