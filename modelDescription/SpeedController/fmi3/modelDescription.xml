<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="SpeedController" instantiationToken="{3b4dfac8-34f9-b1ed-a86e-08fddd5f1b78}" description="Gain-scheduled speed controller for the air motor: PI with feed-forward at low speed, pole-assignment RST above" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured">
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
    <Unit name="count/(rev/min)">
    </Unit>
    <Unit name="count/(rev/min.s)">
    </Unit>
    <Unit name="rev/min/s">
      <BaseUnit s="-2" rad="1" factor="0.10471975511965977"/>
      <DisplayUnit name="rad/s2" factor="0.10471975511965977"/>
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
    <Float64 name="adc_offset" valueReference="6" description="ADC reading at standstill." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000000.0" start="800.0"/>
    <Float64 name="adc_per_rpm" valueReference="7" description="ADC counts per rev/min of shaft speed." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000.0" max="1000.0" start="1.0"/>
    <Float64 name="command_min" valueReference="8" description="Smallest command magnitude the controller outputs." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="command_max" valueReference="9" description="Largest command magnitude the controller outputs (the valve is fully open above)." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1500.0"/>
    <Float64 name="stop_speed" valueReference="10" description="Set-point magnitude below which the command is 0 and the controller resets." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="1.0"/>
    <Int32 name="schedule_variable" valueReference="11" description="Scheduling variable: 0 the set-point, 1 the measured speed." causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="low_medium_boundary" valueReference="12" description="Boundary between the low and medium regions." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="390.0"/>
    <Float64 name="low_medium_band" valueReference="13" description="Full width of the hysteresis band around the low/medium boundary." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="10.0"/>
    <Float64 name="medium_high_boundary" valueReference="14" description="Boundary between the medium and high regions." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="540.0"/>
    <Float64 name="medium_high_band" valueReference="15" description="Full width of the hysteresis band around the medium/high boundary." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="10.0"/>
    <Float64 name="low_kp" valueReference="16" description="Low region: proportional gain of the PI." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="0.0" max="1000.0" start="0.2"/>
    <Float64 name="low_ki" valueReference="17" description="Low region: integral gain of the PI." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min.s)" min="0.0" max="10000.0" start="1.0"/>
    <Float64 name="low_shaping_rate" valueReference="18" description="Low region: largest rate of the set-point fed to the feed-forward (0: no limit)." causality="parameter" variability="fixed" initial="exact" unit="rev/min/s" min="0.0" max="1000000.0" start="1500.0"/>
    <Float64 name="low_model_time_constant" valueReference="19" description="Low region: time constant of the expected response the PI compares the speed with." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="100.0" start="0.4"/>
    <Float64 name="low_transfer_time_constant" valueReference="20" description="Low region: time constant with which the offset taken over at a switch fades." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="100.0" start="0.1"/>
    <Float64 name="low_play" valueReference="21" description="Low region: width of the valve play the output inverts (0: none)." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000.0" start="10.0"/>
    <Float64 name="ff_speed1" valueReference="22" description="Feed-forward table, point 1: speed." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="ff_speed2" valueReference="23" description="Feed-forward table, point 2: speed." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="95.0"/>
    <Float64 name="ff_speed3" valueReference="24" description="Feed-forward table, point 3: speed." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="210.0"/>
    <Float64 name="ff_speed4" valueReference="25" description="Feed-forward table, point 4: speed." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="315.0"/>
    <Float64 name="ff_speed5" valueReference="26" description="Feed-forward table, point 5: speed." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="382.5"/>
    <Float64 name="ff_speed6" valueReference="27" description="Feed-forward table, point 6: speed." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="465.0"/>
    <Float64 name="ff_speed7" valueReference="28" description="Feed-forward table, point 7: speed." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="540.0"/>
    <Float64 name="ff_speed8" valueReference="29" description="Feed-forward table, point 8: speed." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="680.0"/>
    <Float64 name="ff_count1" valueReference="30" description="Feed-forward table, point 1: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="731.0"/>
    <Float64 name="ff_count2" valueReference="31" description="Feed-forward table, point 2: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="745.0"/>
    <Float64 name="ff_count3" valueReference="32" description="Feed-forward table, point 3: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="780.0"/>
    <Float64 name="ff_count4" valueReference="33" description="Feed-forward table, point 4: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="830.0"/>
    <Float64 name="ff_count5" valueReference="34" description="Feed-forward table, point 5: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="885.0"/>
    <Float64 name="ff_count6" valueReference="35" description="Feed-forward table, point 6: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="995.0"/>
    <Float64 name="ff_count7" valueReference="36" description="Feed-forward table, point 7: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1095.0"/>
    <Float64 name="ff_count8" valueReference="37" description="Feed-forward table, point 8: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1295.0"/>
    <Float64 name="medium_r1" valueReference="38" description="Medium region RST: coefficient r1 of R = (1 - q^-1)(1 + r1 q^-1)." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="-0.7524142752092018"/>
    <Float64 name="medium_s0" valueReference="39" description="Medium region RST: coefficient s0 of S." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="3.15055914103374"/>
    <Float64 name="medium_s1" valueReference="40" description="Medium region RST: coefficient s1 of S." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="-5.5632772889139215"/>
    <Float64 name="medium_s2" valueReference="41" description="Medium region RST: coefficient s2 of S." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="2.431071476057841"/>
    <Float64 name="high_r1" valueReference="42" description="High region RST: coefficient r1 of R = (1 - q^-1)(1 + r1 q^-1)." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="-0.8421200027842816"/>
    <Float64 name="high_s0" valueReference="43" description="High region RST: coefficient s0 of S." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="1.342546497427199"/>
    <Float64 name="high_s1" valueReference="44" description="High region RST: coefficient s1 of S." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="-2.555934848877006"/>
    <Float64 name="high_s2" valueReference="45" description="High region RST: coefficient s2 of S." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="1.2191669879997578"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
