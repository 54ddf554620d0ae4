<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SpeedController" guid="{d534f6c1-ee24-16d4-ba20-3fe27e653a8d}" description="Gain-scheduled speed controller for the air motor: PI with feed-forward at low speed, pole-assignment RST above" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured" numberOfEventIndicators="0">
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
    <ScalarVariable name="low_antiwindup" valueReference="18" description="Low region: anti-windup of the PI: 0 none, 1 conditional integration, 2 back-calculation." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="low_tracking_time" valueReference="19" description="Low region: tracking time constant of the back-calculation (low_antiwindup = 2)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="100.0" start="0.2"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="low_shaping_rate" valueReference="20" description="Low region: largest rate of the set-point fed to the feed-forward (0: no limit)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min/s" min="0.0" max="1000000.0" start="1500.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="low_model_time_constant" valueReference="21" description="Low region: time constant of the expected response the PI compares the speed with." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="100.0" start="0.4"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="low_transfer_time_constant" valueReference="22" description="Low region: time constant with which the offset taken over at a switch fades." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="100.0" start="0.1"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="low_play" valueReference="23" description="Low region: width of the valve play the output inverts (0: none)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="1000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="ff_points" valueReference="24" description="Number of points of the feed-forward table in use (ff_speed1.., ff_count1..)." causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="16" start="8"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="medium_nr" valueReference="25" description="Medium region: degree nr of R&apos; (R = (1 - q^-1) R&apos;, R&apos; = 1 + r1 q^-1 + ... + r_nr q^-nr)." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="8" start="1"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="medium_ns" valueReference="26" description="Medium region: degree ns of S = s0 + s1 q^-1 + ... + s_ns q^-ns." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="8" start="2"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="medium_nt" valueReference="27" description="Medium region: degree nt of T = t0 + t1 q^-1 + ... (used when medium_t_from_s is false)." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="8" start="0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="medium_t_from_s" valueReference="28" description="Medium region: whether T = S(1) (unit static gain; the t coefficients are then unused)." causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="high_nr" valueReference="29" description="High region: degree nr of R&apos; (R = (1 - q^-1) R&apos;, R&apos; = 1 + r1 q^-1 + ... + r_nr q^-nr)." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="8" start="1"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="high_ns" valueReference="30" description="High region: degree ns of S = s0 + s1 q^-1 + ... + s_ns q^-ns." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="8" start="2"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="high_nt" valueReference="31" description="High region: degree nt of T = t0 + t1 q^-1 + ... (used when high_t_from_s is false)." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="8" start="0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="high_t_from_s" valueReference="32" description="High region: whether T = S(1) (unit static gain; the t coefficients are then unused)." causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="ff_speed1" valueReference="33" description="Feed-forward table (inverse static map): speed of point 1." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="ff_speed2" valueReference="34" description="Feed-forward table (inverse static map): speed of point 2." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="95.0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="ff_speed3" valueReference="35" description="Feed-forward table (inverse static map): speed of point 3." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="210.0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="ff_speed4" valueReference="36" description="Feed-forward table (inverse static map): speed of point 4." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="315.0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="ff_speed5" valueReference="37" description="Feed-forward table (inverse static map): speed of point 5." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="382.5"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="ff_speed6" valueReference="38" description="Feed-forward table (inverse static map): speed of point 6." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="465.0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="ff_speed7" valueReference="39" description="Feed-forward table (inverse static map): speed of point 7." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="540.0"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="ff_speed8" valueReference="40" description="Feed-forward table (inverse static map): speed of point 8." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="680.0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="ff_speed9" valueReference="41" description="Feed-forward table (inverse static map): speed of point 9." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="ff_speed10" valueReference="42" description="Feed-forward table (inverse static map): speed of point 10." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="ff_speed11" valueReference="43" description="Feed-forward table (inverse static map): speed of point 11." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="ff_speed12" valueReference="44" description="Feed-forward table (inverse static map): speed of point 12." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="ff_speed13" valueReference="45" description="Feed-forward table (inverse static map): speed of point 13." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="ff_speed14" valueReference="46" description="Feed-forward table (inverse static map): speed of point 14." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="ff_speed15" valueReference="47" description="Feed-forward table (inverse static map): speed of point 15." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="ff_speed16" valueReference="48" description="Feed-forward table (inverse static map): speed of point 16." causality="parameter" variability="fixed" initial="exact">
      <Real unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="ff_count1" valueReference="49" description="Feed-forward table (inverse static map): command of point 1." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="731.0"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="ff_count2" valueReference="50" description="Feed-forward table (inverse static map): command of point 2." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="745.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="ff_count3" valueReference="51" description="Feed-forward table (inverse static map): command of point 3." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="780.0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="ff_count4" valueReference="52" description="Feed-forward table (inverse static map): command of point 4." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="830.0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="ff_count5" valueReference="53" description="Feed-forward table (inverse static map): command of point 5." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="885.0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="ff_count6" valueReference="54" description="Feed-forward table (inverse static map): command of point 6." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="995.0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="ff_count7" valueReference="55" description="Feed-forward table (inverse static map): command of point 7." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="1095.0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="ff_count8" valueReference="56" description="Feed-forward table (inverse static map): command of point 8." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="1295.0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="ff_count9" valueReference="57" description="Feed-forward table (inverse static map): command of point 9." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="ff_count10" valueReference="58" description="Feed-forward table (inverse static map): command of point 10." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="ff_count11" valueReference="59" description="Feed-forward table (inverse static map): command of point 11." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="ff_count12" valueReference="60" description="Feed-forward table (inverse static map): command of point 12." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="ff_count13" valueReference="61" description="Feed-forward table (inverse static map): command of point 13." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="ff_count14" valueReference="62" description="Feed-forward table (inverse static map): command of point 14." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="ff_count15" valueReference="63" description="Feed-forward table (inverse static map): command of point 15." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="ff_count16" valueReference="64" description="Feed-forward table (inverse static map): command of point 16." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="medium_r1" valueReference="65" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="-0.7524142752092018"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="medium_r2" valueReference="66" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="medium_r3" valueReference="67" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="medium_r4" valueReference="68" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="medium_r5" valueReference="69" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="medium_r6" valueReference="70" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="medium_r7" valueReference="71" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="medium_r8" valueReference="72" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="medium_s0" valueReference="73" description="Medium region RST: coefficient of S (of q^-i), i = 0." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="3.15055914103374"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="medium_s1" valueReference="74" description="Medium region RST: coefficient of S (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="-5.5632772889139215"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="medium_s2" valueReference="75" description="Medium region RST: coefficient of S (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="2.431071476057841"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="medium_s3" valueReference="76" description="Medium region RST: coefficient of S (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="medium_s4" valueReference="77" description="Medium region RST: coefficient of S (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="medium_s5" valueReference="78" description="Medium region RST: coefficient of S (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="medium_s6" valueReference="79" description="Medium region RST: coefficient of S (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="medium_s7" valueReference="80" description="Medium region RST: coefficient of S (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="medium_s8" valueReference="81" description="Medium region RST: coefficient of S (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="medium_t0" valueReference="82" description="Medium region RST: coefficient of T (of q^-i), i = 0." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="medium_t1" valueReference="83" description="Medium region RST: coefficient of T (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="medium_t2" valueReference="84" description="Medium region RST: coefficient of T (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="medium_t3" valueReference="85" description="Medium region RST: coefficient of T (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="medium_t4" valueReference="86" description="Medium region RST: coefficient of T (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="medium_t5" valueReference="87" description="Medium region RST: coefficient of T (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="medium_t6" valueReference="88" description="Medium region RST: coefficient of T (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="medium_t7" valueReference="89" description="Medium region RST: coefficient of T (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="medium_t8" valueReference="90" description="Medium region RST: coefficient of T (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="high_r1" valueReference="91" description="High region RST: coefficient of R&apos; (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="-0.8421200027842816"/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="high_r2" valueReference="92" description="High region RST: coefficient of R&apos; (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="high_r3" valueReference="93" description="High region RST: coefficient of R&apos; (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="high_r4" valueReference="94" description="High region RST: coefficient of R&apos; (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="high_r5" valueReference="95" description="High region RST: coefficient of R&apos; (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="high_r6" valueReference="96" description="High region RST: coefficient of R&apos; (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="high_r7" valueReference="97" description="High region RST: coefficient of R&apos; (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="high_r8" valueReference="98" description="High region RST: coefficient of R&apos; (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000.0" max="1000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="high_s0" valueReference="99" description="High region RST: coefficient of S (of q^-i), i = 0." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="1.342546497427199"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="high_s1" valueReference="100" description="High region RST: coefficient of S (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="-2.555934848877006"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="high_s2" valueReference="101" description="High region RST: coefficient of S (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="1.2191669879997578"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="high_s3" valueReference="102" description="High region RST: coefficient of S (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="high_s4" valueReference="103" description="High region RST: coefficient of S (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="high_s5" valueReference="104" description="High region RST: coefficient of S (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="high_s6" valueReference="105" description="High region RST: coefficient of S (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="high_s7" valueReference="106" description="High region RST: coefficient of S (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="high_s8" valueReference="107" description="High region RST: coefficient of S (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="high_t0" valueReference="108" description="High region RST: coefficient of T (of q^-i), i = 0." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="high_t1" valueReference="109" description="High region RST: coefficient of T (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="high_t2" valueReference="110" description="High region RST: coefficient of T (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="high_t3" valueReference="111" description="High region RST: coefficient of T (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="high_t4" valueReference="112" description="High region RST: coefficient of T (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="high_t5" valueReference="113" description="High region RST: coefficient of T (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="high_t6" valueReference="114" description="High region RST: coefficient of T (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="high_t7" valueReference="115" description="High region RST: coefficient of T (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="high_t8" valueReference="116" description="High region RST: coefficient of T (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="4" dependencies=""/>
      <Unknown index="5" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="4"/>
      <Unknown index="5"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
