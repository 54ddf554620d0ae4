<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SpeedController" guid="{3b4dfac8-34f9-b1ed-a86e-08fddd5f1b78}" description="Gain-scheduled speed controller for the air motor: PI with feed-forward at low speed, pole-assignment RST above" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SpeedController" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="setpoint" valueReference="1" description="Speed set-point, signed (the sign selects the direction)" causality="input" variability="continuous">
      <Real unit="rev/min" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="measured_adc" valueReference="2" description="Measured speed as ADC counts of the F2V voltage" causality="input" variability="continuous">
      <Real unit="count" min="0.0" max="4095.0" start="800.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="valve_command" valueReference="3" description="DAC command to the H-bridge valve, held between samples" causality="output" variability="continuous" initial="calculated">
      <Real unit="count"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="region" valueReference="4" description="Active local controller: 1 low, 2 medium, 3 high" causality="output" variability="discrete" initial="calculated">
      <Integer min="1" max="3"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="sample_period" valueReference="5" description="Sample period of the controller." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0001" max="1.0" start="0.01"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="adc_offset" valueReference="6" description="ADC reading at standstill." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="1000000.0" start="800.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="adc_per_rpm" valueReference="7" description="ADC counts per rev/min of shaft speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000.0" max="1000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="command_min" valueReference="8" description="Smallest command magnitude the controller outputs." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="command_max" valueReference="9" description="Largest command magnitude the controller outputs (the valve is fully open above)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="1500.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="stop_speed" valueReference="10" description="Set-point magnitude below which the command is 0 and the controller resets." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="schedule_variable" valueReference="11" description="Scheduling variable: 0 the set-point, 1 the measured speed." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="low_medium_boundary" valueReference="12" description="Boundary between the low and medium regions." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="390.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="low_medium_band" valueReference="13" description="Full width of the hysteresis band around the low/medium boundary." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="medium_high_boundary" valueReference="14" description="Boundary between the medium and high regions." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="540.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="medium_high_band" valueReference="15" description="Full width of the hysteresis band around the medium/high boundary." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="low_kp" valueReference="16" description="Low region: proportional gain of the PI." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="0.0" max="1000.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="low_ki" valueReference="17" description="Low region: integral gain of the PI." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min.s)" min="0.0" max="10000.0" start="1.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="low_shaping_rate" valueReference="18" description="Low region: largest rate of the set-point fed to the feed-forward (0: no limit)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min/s" min="0.0" max="1000000.0" start="1500.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="low_model_time_constant" valueReference="19" description="Low region: time constant of the expected response the PI compares the speed with." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="100.0" start="0.4"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="low_transfer_time_constant" valueReference="20" description="Low region: time constant with which the offset taken over at a switch fades." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="100.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="low_play" valueReference="21" description="Low region: width of the valve play the output inverts (0: none)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="1000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="ff_speed1" valueReference="22" description="Feed-forward table, point 1: speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="ff_speed2" valueReference="23" description="Feed-forward table, point 2: speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="95.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="ff_speed3" valueReference="24" description="Feed-forward table, point 3: speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="210.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="ff_speed4" valueReference="25" description="Feed-forward table, point 4: speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="315.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="ff_speed5" valueReference="26" description="Feed-forward table, point 5: speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="382.5"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="ff_speed6" valueReference="27" description="Feed-forward table, point 6: speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="465.0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="ff_speed7" valueReference="28" description="Feed-forward table, point 7: speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="540.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="ff_speed8" valueReference="29" description="Feed-forward table, point 8: speed." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="680.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="ff_count1" valueReference="30" description="Feed-forward table, point 1: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="731.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="ff_count2" valueReference="31" description="Feed-forward table, point 2: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="745.0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="ff_count3" valueReference="32" description="Feed-forward table, point 3: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="780.0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="ff_count4" valueReference="33" description="Feed-forward table, point 4: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="830.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="ff_count5" valueReference="34" description="Feed-forward table, point 5: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="885.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="ff_count6" valueReference="35" description="Feed-forward table, point 6: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="995.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="ff_count7" valueReference="36" description="Feed-forward table, point 7: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="1095.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="ff_count8" valueReference="37" description="Feed-forward table, point 8: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="1295.0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="medium_r1" valueReference="38" description="Medium region RST: coefficient r1 of R = (1 - q^-1)(1 + r1 q^-1)." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="-0.7524142752092018"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="medium_s0" valueReference="39" description="Medium region RST: coefficient s0 of S." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="3.15055914103374"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="medium_s1" valueReference="40" description="Medium region RST: coefficient s1 of S." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="-5.5632772889139215"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="medium_s2" valueReference="41" description="Medium region RST: coefficient s2 of S." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="2.431071476057841"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="high_r1" valueReference="42" description="High region RST: coefficient r1 of R = (1 - q^-1)(1 + r1 q^-1)." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="-0.8421200027842816"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="high_s0" valueReference="43" description="High region RST: coefficient s0 of S." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="1.342546497427199"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="high_s1" valueReference="44" description="High region RST: coefficient s1 of S." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="-2.555934848877006"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="high_s2" valueReference="45" description="High region RST: coefficient s2 of S." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="1.2191669879997578"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
