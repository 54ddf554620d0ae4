<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AirMotorServo" instantiationToken="{be76ebce-c12f-93bf-0807-ca22fe104f3e}" description="Air motor with its gain-scheduled speed controller in closed loop" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AirMotorServo" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="N.cm" factor="100.0"/>
    </Unit>
    <Unit name="count">
      <DisplayUnit name="%FS" factor="0.02442002442002442"/>
    </Unit>
    <Unit name="bar">
      <BaseUnit kg="1" m="-1" s="-2" factor="100000.0"/>
      <DisplayUnit name="kPa" factor="100.0"/>
      <DisplayUnit name="psi" factor="14.503773773020923"/>
    </Unit>
    <Unit name="m3/(s.Pa)">
      <BaseUnit kg="-1" m="4" s="1"/>
      <DisplayUnit name="dm3/(s.bar)" factor="100000000.0"/>
    </Unit>
    <Unit name="m3">
      <BaseUnit m="3"/>
      <DisplayUnit name="cm3" factor="1000000.0"/>
    </Unit>
    <Unit name="m3/rad">
      <BaseUnit m="3" rad="-1"/>
      <DisplayUnit name="cm3/rev" factor="6283185.307179586"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
      <DisplayUnit name="g.cm2" factor="10000000.0"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m.s2/rad2">
      <BaseUnit kg="1" m="2" rad="-2"/>
    </Unit>
    <Unit name="V/(rev/min)">
      <BaseUnit kg="1" m="2" s="-2" A="-1" rad="-1" factor="9.549296585513721"/>
    </Unit>
    <Unit name="count/V">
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
  <DefaultExperiment startTime="0.0" stopTime="5.0" stepSize="0.01"/>
  <ModelVariables>
    <Float64 name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous" unit="s"/>
    <Float64 name="setpoint" valueReference="1" description="Speed set-point, signed (the sign selects the direction)" causality="input" variability="continuous" unit="rev/min" start="450.0"/>
    <Float64 name="load_torque" valueReference="2" description="External load torque on the shaft: positive against forward rotation, negative assisting it" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="speed" valueReference="3" description="Shaft speed measured by the encoder, signed" causality="output" variability="continuous" initial="calculated" unit="rev/min"/>
    <Float64 name="valve_command" valueReference="4" description="DAC command the controller writes to the valve" causality="output" variability="continuous" initial="calculated" unit="count"/>
    <Int32 name="region" valueReference="5" description="Active local controller: 1 low, 2 medium, 3 high" causality="output" variability="discrete" initial="calculated" min="1" max="3"/>
    <Float64 name="adc_speed" valueReference="6" description="ADC reading the controller sees (800 at rest)" causality="output" variability="continuous" initial="calculated" unit="count"/>
    <Float64 name="chamber_pressure" valueReference="7" description="Pressure in the driving chamber (gauge)" causality="output" variability="continuous" initial="calculated" unit="bar"/>
    <Float64 name="supply_pressure" valueReference="8" description="Supply pressure feeding the valve (gauge)." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="4.5"/>
    <Float64 name="plant.internal_step" valueReference="9" description="Internal integration step." causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="0.01" start="0.001"/>
    <Float64 name="plant.dac_limit" valueReference="10" description="Largest DAC command magnitude (12-bit converter)." causality="parameter" variability="fixed" initial="exact" unit="count" min="1.0" max="1000000.0" start="4095.0"/>
    <Float64 name="plant.valve_play" valueReference="11" description="Width of the valve&apos;s play (backlash) on the command magnitude." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000.0" start="10.0"/>
    <Float64 name="plant.dead_band" valueReference="12" description="Command magnitude up to which the valve gives no pressure." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="700.0"/>
    <Float64 name="plant.valve_x1" valueReference="13" description="Valve characteristic, point 1: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="745.0"/>
    <Float64 name="plant.valve_x2" valueReference="14" description="Valve characteristic, point 2: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="780.0"/>
    <Float64 name="plant.valve_x3" valueReference="15" description="Valve characteristic, point 3: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="830.0"/>
    <Float64 name="plant.valve_x4" valueReference="16" description="Valve characteristic, point 4: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="885.0"/>
    <Float64 name="plant.valve_x5" valueReference="17" description="Valve characteristic, point 5: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="995.0"/>
    <Float64 name="plant.valve_x6" valueReference="18" description="Valve characteristic, point 6: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1095.0"/>
    <Float64 name="plant.valve_x7" valueReference="19" description="Valve characteristic, point 7: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1295.0"/>
    <Float64 name="plant.valve_x8" valueReference="20" description="Valve characteristic, point 8: command (flat beyond)." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1500.0"/>
    <Float64 name="plant.valve_p1" valueReference="21" description="Valve characteristic, point 1: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="0.7322"/>
    <Float64 name="plant.valve_p2" valueReference="22" description="Valve characteristic, point 2: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="1.0931"/>
    <Float64 name="plant.valve_p3" valueReference="23" description="Valve characteristic, point 3: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="1.521"/>
    <Float64 name="plant.valve_p4" valueReference="24" description="Valve characteristic, point 4: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="1.8526"/>
    <Float64 name="plant.valve_p5" valueReference="25" description="Valve characteristic, point 5: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="2.3291"/>
    <Float64 name="plant.valve_p6" valueReference="26" description="Valve characteristic, point 6: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="2.8429"/>
    <Float64 name="plant.valve_p7" valueReference="27" description="Valve characteristic, point 7: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="4.0658"/>
    <Float64 name="plant.valve_p8" valueReference="28" description="Valve characteristic, point 8: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="4.4051"/>
    <Float64 name="plant.valve_time_constant" valueReference="29" description="Time constant of the valve&apos;s pressure response." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="10.0" start="0.06"/>
    <Float64 name="plant.dead_time" valueReference="30" description="H-bridge dead time on a direction change, both ports venting." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="1.0" start="0.02"/>
    <Float64 name="plant.valve_conductance" valueReference="31" description="ISO 6358 sonic conductance of the valve to port path." causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" min="0.0" max="1e-5" start="6e-9"/>
    <Float64 name="plant.exhaust_conductance" valueReference="32" description="ISO 6358 sonic conductance of the port to exhaust path." causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" min="0.0" max="1e-5" start="1.6e-8"/>
    <Float64 name="plant.critical_ratio" valueReference="33" description="ISO 6358 critical pressure ratio of both flow paths." causality="parameter" variability="fixed" initial="exact" min="0.0" max="1.0" start="0.3"/>
    <Float64 name="plant.laminar_ratio" valueReference="34" description="Pressure ratio above which the flow is linearised (laminar) for stable integration." causality="parameter" variability="fixed" initial="exact" min="0.0" max="1.0" start="0.995"/>
    <Float64 name="plant.ambient_pressure" valueReference="35" description="Ambient (exhaust) pressure, absolute." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="10.0" start="1.01325"/>
    <Float64 name="plant.chamber_volume" valueReference="36" description="Volume of each motor port chamber with its manifold and hose." causality="parameter" variability="fixed" initial="exact" unit="m3" min="0.0" max="1.0" start="5e-5"/>
    <Float64 name="plant.displacement" valueReference="37" description="Motor displacement (torque per pressure difference)." causality="parameter" variability="fixed" initial="exact" unit="m3/rad" min="0.0" max="1.0" start="5e-6"/>
    <Float64 name="plant.inertia" valueReference="38" description="Rotor inertia including the load." causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" max="100.0" start="0.006"/>
    <Float64 name="plant.coulomb_torque" valueReference="39" description="Coulomb (kinetic) friction torque." causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" max="100.0" start="0.25"/>
    <Float64 name="plant.breakaway_torque" valueReference="40" description="Breakaway (static) friction torque, at least the Coulomb torque." causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" max="100.0" start="0.35"/>
    <Float64 name="plant.viscous_friction" valueReference="41" description="Viscous friction coefficient." causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0.0" max="100.0" start="0.01"/>
    <Float64 name="plant.quadratic_drag" valueReference="42" description="Quadratic drag coefficient." causality="parameter" variability="fixed" initial="exact" unit="N.m.s2/rad2" min="0.0" max="100.0" start="0.000126"/>
    <Float64 name="plant.f2v_time_constant" valueReference="43" description="Time constant of the frequency-to-voltage converter." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="10.0" start="0.03"/>
    <Float64 name="plant.f2v_gain" valueReference="44" description="Frequency-to-voltage converter gain." causality="parameter" variability="fixed" initial="exact" unit="V/(rev/min)" min="-1.0" max="1.0" start="0.001220703125"/>
    <Float64 name="plant.adc_gain" valueReference="45" description="A/D converter gain." causality="parameter" variability="fixed" initial="exact" unit="count/V" min="-1000000.0" max="1000000.0" start="819.2"/>
    <Float64 name="plant.adc_offset" valueReference="46" description="A/D converter reading at 0 V (shaft at rest)." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000000.0" start="800.0"/>
    <Float64 name="plant.adc_max" valueReference="47" description="Largest A/D converter reading (12-bit converter)." causality="parameter" variability="fixed" initial="exact" unit="count" min="1.0" max="1000000.0" start="4095.0"/>
    <Boolean name="plant.noise_enabled" valueReference="48" description="Whether measurement noise is added to the ADC reading." causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="plant.noise_sigma" valueReference="49" description="Standard deviation of the ADC measurement noise." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000.0" start="2.0"/>
    <Int32 name="plant.noise_seed" valueReference="50" description="Seed of the measurement noise generator." causality="parameter" variability="fixed" initial="exact" min="-2147483648" max="2147483647" start="1"/>
    <Float64 name="controller.sample_period" valueReference="51" description="Sample period of the controller." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0001" max="1.0" start="0.01"/>
    <Float64 name="controller.adc_offset" valueReference="52" description="ADC reading at standstill." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000000.0" start="800.0"/>
    <Float64 name="controller.adc_per_rpm" valueReference="53" description="ADC counts per rev/min of shaft speed." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000.0" max="1000.0" start="1.0"/>
    <Float64 name="controller.command_min" valueReference="54" description="Smallest command magnitude the controller outputs." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.command_max" valueReference="55" description="Largest command magnitude the controller outputs (the valve is fully open above)." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1500.0"/>
    <Float64 name="controller.stop_speed" valueReference="56" description="Set-point magnitude below which the command is 0 and the controller resets." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="1.0"/>
    <Int32 name="controller.schedule_variable" valueReference="57" description="Scheduling variable: 0 the set-point, 1 the measured speed." causality="parameter" variability="fixed" initial="exact" min="0" max="1" start="0"/>
    <Float64 name="controller.low_medium_boundary" valueReference="58" description="Boundary between the low and medium regions." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="390.0"/>
    <Float64 name="controller.low_medium_band" valueReference="59" description="Full width of the hysteresis band around the low/medium boundary." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="10.0"/>
    <Float64 name="controller.medium_high_boundary" valueReference="60" description="Boundary between the medium and high regions." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="540.0"/>
    <Float64 name="controller.medium_high_band" valueReference="61" description="Full width of the hysteresis band around the medium/high boundary." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="10.0"/>
    <Float64 name="controller.low_kp" valueReference="62" description="Low region: proportional gain of the PI." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="0.0" max="1000.0" start="0.2"/>
    <Float64 name="controller.low_ki" valueReference="63" description="Low region: integral gain of the PI." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min.s)" min="0.0" max="10000.0" start="1.0"/>
    <Int32 name="controller.low_antiwindup" valueReference="64" description="Low region: anti-windup of the PI: 0 none, 1 conditional integration, 2 back-calculation." causality="parameter" variability="fixed" initial="exact" min="0" max="2" start="1"/>
    <Float64 name="controller.low_tracking_time" valueReference="65" description="Low region: tracking time constant of the back-calculation (low_antiwindup = 2)." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="100.0" start="0.2"/>
    <Float64 name="controller.low_shaping_rate" valueReference="66" description="Low region: largest rate of the set-point fed to the feed-forward (0: no limit)." causality="parameter" variability="fixed" initial="exact" unit="rev/min/s" min="0.0" max="1000000.0" start="1500.0"/>
    <Float64 name="controller.low_model_time_constant" valueReference="67" description="Low region: time constant of the expected response the PI compares the speed with." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="100.0" start="0.4"/>
    <Float64 name="controller.low_transfer_time_constant" valueReference="68" description="Low region: time constant with which the offset taken over at a switch fades." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="100.0" start="0.1"/>
    <Float64 name="controller.low_play" valueReference="69" description="Low region: width of the valve play the output inverts (0: none)." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000.0" start="10.0"/>
    <Int32 name="controller.ff_points" valueReference="70" description="Number of points of the feed-forward table in use (ff_speed1.., ff_count1..)." causality="parameter" variability="fixed" initial="exact" min="2" max="16" start="8"/>
    <Int32 name="controller.medium_nr" valueReference="71" description="Medium region: degree nr of R&apos; (R = (1 - q^-1) R&apos;, R&apos; = 1 + r1 q^-1 + ... + r_nr q^-nr)." causality="parameter" variability="fixed" initial="exact" min="0" max="8" start="1"/>
    <Int32 name="controller.medium_ns" valueReference="72" description="Medium region: degree ns of S = s0 + s1 q^-1 + ... + s_ns q^-ns." causality="parameter" variability="fixed" initial="exact" min="0" max="8" start="2"/>
    <Int32 name="controller.medium_nt" valueReference="73" description="Medium region: degree nt of T = t0 + t1 q^-1 + ... (used when medium_t_from_s is false)." causality="parameter" variability="fixed" initial="exact" min="0" max="8" start="0"/>
    <Boolean name="controller.medium_t_from_s" valueReference="74" description="Medium region: whether T = S(1) (unit static gain; the t coefficients are then unused)." causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Int32 name="controller.high_nr" valueReference="75" description="High region: degree nr of R&apos; (R = (1 - q^-1) R&apos;, R&apos; = 1 + r1 q^-1 + ... + r_nr q^-nr)." causality="parameter" variability="fixed" initial="exact" min="0" max="8" start="1"/>
    <Int32 name="controller.high_ns" valueReference="76" description="High region: degree ns of S = s0 + s1 q^-1 + ... + s_ns q^-ns." causality="parameter" variability="fixed" initial="exact" min="0" max="8" start="2"/>
    <Int32 name="controller.high_nt" valueReference="77" description="High region: degree nt of T = t0 + t1 q^-1 + ... (used when high_t_from_s is false)." causality="parameter" variability="fixed" initial="exact" min="0" max="8" start="0"/>
    <Boolean name="controller.high_t_from_s" valueReference="78" description="High region: whether T = S(1) (unit static gain; the t coefficients are then unused)." causality="parameter" variability="fixed" initial="exact" start="true"/>
    <Float64 name="controller.ff_speed1" valueReference="79" description="Feed-forward table (inverse static map): speed of point 1." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_speed2" valueReference="80" description="Feed-forward table (inverse static map): speed of point 2." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="95.0"/>
    <Float64 name="controller.ff_speed3" valueReference="81" description="Feed-forward table (inverse static map): speed of point 3." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="210.0"/>
    <Float64 name="controller.ff_speed4" valueReference="82" description="Feed-forward table (inverse static map): speed of point 4." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="315.0"/>
    <Float64 name="controller.ff_speed5" valueReference="83" description="Feed-forward table (inverse static map): speed of point 5." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="382.5"/>
    <Float64 name="controller.ff_speed6" valueReference="84" description="Feed-forward table (inverse static map): speed of point 6." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="465.0"/>
    <Float64 name="controller.ff_speed7" valueReference="85" description="Feed-forward table (inverse static map): speed of point 7." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="540.0"/>
    <Float64 name="controller.ff_speed8" valueReference="86" description="Feed-forward table (inverse static map): speed of point 8." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="680.0"/>
    <Float64 name="controller.ff_speed9" valueReference="87" description="Feed-forward table (inverse static map): speed of point 9." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_speed10" valueReference="88" description="Feed-forward table (inverse static map): speed of point 10." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_speed11" valueReference="89" description="Feed-forward table (inverse static map): speed of point 11." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_speed12" valueReference="90" description="Feed-forward table (inverse static map): speed of point 12." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_speed13" valueReference="91" description="Feed-forward table (inverse static map): speed of point 13." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_speed14" valueReference="92" description="Feed-forward table (inverse static map): speed of point 14." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_speed15" valueReference="93" description="Feed-forward table (inverse static map): speed of point 15." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_speed16" valueReference="94" description="Feed-forward table (inverse static map): speed of point 16." causality="parameter" variability="fixed" initial="exact" unit="rev/min" min="0.0" max="10000.0" start="0.0"/>
    <Float64 name="controller.ff_count1" valueReference="95" description="Feed-forward table (inverse static map): command of point 1." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="731.0"/>
    <Float64 name="controller.ff_count2" valueReference="96" description="Feed-forward table (inverse static map): command of point 2." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="745.0"/>
    <Float64 name="controller.ff_count3" valueReference="97" description="Feed-forward table (inverse static map): command of point 3." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="780.0"/>
    <Float64 name="controller.ff_count4" valueReference="98" description="Feed-forward table (inverse static map): command of point 4." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="830.0"/>
    <Float64 name="controller.ff_count5" valueReference="99" description="Feed-forward table (inverse static map): command of point 5." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="885.0"/>
    <Float64 name="controller.ff_count6" valueReference="100" description="Feed-forward table (inverse static map): command of point 6." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="995.0"/>
    <Float64 name="controller.ff_count7" valueReference="101" description="Feed-forward table (inverse static map): command of point 7." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1095.0"/>
    <Float64 name="controller.ff_count8" valueReference="102" description="Feed-forward table (inverse static map): command of point 8." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1295.0"/>
    <Float64 name="controller.ff_count9" valueReference="103" description="Feed-forward table (inverse static map): command of point 9." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.ff_count10" valueReference="104" description="Feed-forward table (inverse static map): command of point 10." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.ff_count11" valueReference="105" description="Feed-forward table (inverse static map): command of point 11." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.ff_count12" valueReference="106" description="Feed-forward table (inverse static map): command of point 12." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.ff_count13" valueReference="107" description="Feed-forward table (inverse static map): command of point 13." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.ff_count14" valueReference="108" description="Feed-forward table (inverse static map): command of point 14." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.ff_count15" valueReference="109" description="Feed-forward table (inverse static map): command of point 15." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.ff_count16" valueReference="110" description="Feed-forward table (inverse static map): command of point 16." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="0.0"/>
    <Float64 name="controller.medium_r1" valueReference="111" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="-0.7524142752092018"/>
    <Float64 name="controller.medium_r2" valueReference="112" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.medium_r3" valueReference="113" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.medium_r4" valueReference="114" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.medium_r5" valueReference="115" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.medium_r6" valueReference="116" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.medium_r7" valueReference="117" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.medium_r8" valueReference="118" description="Medium region RST: coefficient of R&apos; (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.medium_s0" valueReference="119" description="Medium region RST: coefficient of S (of q^-i), i = 0." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="3.15055914103374"/>
    <Float64 name="controller.medium_s1" valueReference="120" description="Medium region RST: coefficient of S (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="-5.5632772889139215"/>
    <Float64 name="controller.medium_s2" valueReference="121" description="Medium region RST: coefficient of S (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="2.431071476057841"/>
    <Float64 name="controller.medium_s3" valueReference="122" description="Medium region RST: coefficient of S (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_s4" valueReference="123" description="Medium region RST: coefficient of S (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_s5" valueReference="124" description="Medium region RST: coefficient of S (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_s6" valueReference="125" description="Medium region RST: coefficient of S (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_s7" valueReference="126" description="Medium region RST: coefficient of S (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_s8" valueReference="127" description="Medium region RST: coefficient of S (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t0" valueReference="128" description="Medium region RST: coefficient of T (of q^-i), i = 0." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t1" valueReference="129" description="Medium region RST: coefficient of T (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t2" valueReference="130" description="Medium region RST: coefficient of T (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t3" valueReference="131" description="Medium region RST: coefficient of T (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t4" valueReference="132" description="Medium region RST: coefficient of T (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t5" valueReference="133" description="Medium region RST: coefficient of T (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t6" valueReference="134" description="Medium region RST: coefficient of T (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t7" valueReference="135" description="Medium region RST: coefficient of T (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.medium_t8" valueReference="136" description="Medium region RST: coefficient of T (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_r1" valueReference="137" description="High region RST: coefficient of R&apos; (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="-0.8421200027842816"/>
    <Float64 name="controller.high_r2" valueReference="138" description="High region RST: coefficient of R&apos; (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.high_r3" valueReference="139" description="High region RST: coefficient of R&apos; (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.high_r4" valueReference="140" description="High region RST: coefficient of R&apos; (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.high_r5" valueReference="141" description="High region RST: coefficient of R&apos; (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.high_r6" valueReference="142" description="High region RST: coefficient of R&apos; (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.high_r7" valueReference="143" description="High region RST: coefficient of R&apos; (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.high_r8" valueReference="144" description="High region RST: coefficient of R&apos; (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact" min="-1000.0" max="1000.0" start="0.0"/>
    <Float64 name="controller.high_s0" valueReference="145" description="High region RST: coefficient of S (of q^-i), i = 0." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="1.342546497427199"/>
    <Float64 name="controller.high_s1" valueReference="146" description="High region RST: coefficient of S (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="-2.555934848877006"/>
    <Float64 name="controller.high_s2" valueReference="147" description="High region RST: coefficient of S (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="1.2191669879997578"/>
    <Float64 name="controller.high_s3" valueReference="148" description="High region RST: coefficient of S (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_s4" valueReference="149" description="High region RST: coefficient of S (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_s5" valueReference="150" description="High region RST: coefficient of S (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_s6" valueReference="151" description="High region RST: coefficient of S (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_s7" valueReference="152" description="High region RST: coefficient of S (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_s8" valueReference="153" description="High region RST: coefficient of S (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t0" valueReference="154" description="High region RST: coefficient of T (of q^-i), i = 0." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t1" valueReference="155" description="High region RST: coefficient of T (of q^-i), i = 1." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t2" valueReference="156" description="High region RST: coefficient of T (of q^-i), i = 2." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t3" valueReference="157" description="High region RST: coefficient of T (of q^-i), i = 3." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t4" valueReference="158" description="High region RST: coefficient of T (of q^-i), i = 4." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t5" valueReference="159" description="High region RST: coefficient of T (of q^-i), i = 5." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t6" valueReference="160" description="High region RST: coefficient of T (of q^-i), i = 6." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t7" valueReference="161" description="High region RST: coefficient of T (of q^-i), i = 7." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
    <Float64 name="controller.high_t8" valueReference="162" description="High region RST: coefficient of T (of q^-i), i = 8." causality="parameter" variability="fixed" initial="exact" unit="count/(rev/min)" min="-1000000.0" max="1000000.0" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="3" dependencies=""/>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="3" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies=""/>
    <InitialUnknown valueReference="6" dependencies="46"/>
    <InitialUnknown valueReference="7" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
