<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="AirMotor" instantiationToken="{a32cfc3e-ac45-4216-d470-36bf3124d9eb}" description="Radial-piston air motor driven through a pneumatic H-bridge valve, with encoder, F2V and ADC" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured">
  <CoSimulation modelIdentifier="AirMotor" canHandleVariableCommunicationStepSize="true" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" providesPerElementDependencies="false" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false" providesEvaluateDiscreteStates="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000.0"/>
    </Unit>
    <Unit name="count">
      <DisplayUnit name="%FS" factor="0.02442002442002442"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="N.cm" factor="100.0"/>
    </Unit>
    <Unit name="bar">
      <BaseUnit kg="1" m="-1" s="-2" factor="100000.0"/>
      <DisplayUnit name="kPa" factor="100.0"/>
      <DisplayUnit name="psi" factor="14.503773773020923"/>
    </Unit>
    <Unit name="rev/min">
      <BaseUnit s="-1" rad="1" factor="0.10471975511965977"/>
      <DisplayUnit name="rad/s" factor="0.10471975511965977"/>
      <DisplayUnit name="rev/s" factor="0.016666666666666666"/>
    </Unit>
    <Unit name="V">
      <BaseUnit kg="1" m="2" s="-3" A="-1"/>
      <DisplayUnit name="mV" factor="1000.0"/>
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
    <Float64 name="valve_command" valueReference="1" description="Signed DAC command to the H-bridge valve; the sign selects the direction" causality="input" variability="continuous" unit="count" min="-4095.0" max="4095.0" start="0.0"/>
    <Float64 name="load_torque" valueReference="2" description="External load torque on the shaft: positive against forward rotation, negative assisting it" causality="input" variability="continuous" unit="N.m" start="0.0"/>
    <Float64 name="supply_pressure" valueReference="3" description="Supply pressure after the regulator (gauge)" causality="input" variability="continuous" unit="bar" min="0.0" max="10.0" start="4.5"/>
    <Float64 name="speed" valueReference="4" description="Shaft speed measured by the encoder, signed" causality="output" variability="continuous" initial="calculated" unit="rev/min"/>
    <Float64 name="adc_speed" valueReference="5" description="ADC reading of the F2V voltage (800 at rest)" causality="output" variability="continuous" initial="calculated" unit="count"/>
    <Float64 name="f2v_voltage" valueReference="6" description="Output of the frequency-to-voltage converter" causality="output" variability="continuous" initial="calculated" unit="V"/>
    <Float64 name="chamber_pressure" valueReference="7" description="Pressure in the driving chamber (gauge)" causality="output" variability="continuous" initial="calculated" unit="bar"/>
    <Float64 name="valve_pressure" valueReference="8" description="Pressure the valve regulates to, after its lag (gauge)" causality="output" variability="continuous" initial="calculated" unit="bar"/>
    <Float64 name="motor_torque" valueReference="9" description="Torque of the air on the shaft, signed" causality="output" variability="continuous" initial="calculated" unit="N.m"/>
    <Float64 name="internal_step" valueReference="10" description="Internal integration step." causality="parameter" variability="fixed" initial="exact" unit="s" min="1e-6" max="0.01" start="0.001"/>
    <Float64 name="dac_limit" valueReference="11" description="Largest DAC command magnitude (12-bit converter)." causality="parameter" variability="fixed" initial="exact" unit="count" min="1.0" max="1000000.0" start="4095.0"/>
    <Float64 name="valve_play" valueReference="12" description="Width of the valve&apos;s play (backlash) on the command magnitude." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000.0" start="10.0"/>
    <Float64 name="dead_band" valueReference="13" description="Command magnitude up to which the valve gives no pressure." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="700.0"/>
    <Float64 name="valve_x1" valueReference="14" description="Valve characteristic, point 1: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="745.0"/>
    <Float64 name="valve_x2" valueReference="15" description="Valve characteristic, point 2: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="780.0"/>
    <Float64 name="valve_x3" valueReference="16" description="Valve characteristic, point 3: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="830.0"/>
    <Float64 name="valve_x4" valueReference="17" description="Valve characteristic, point 4: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="885.0"/>
    <Float64 name="valve_x5" valueReference="18" description="Valve characteristic, point 5: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="995.0"/>
    <Float64 name="valve_x6" valueReference="19" description="Valve characteristic, point 6: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1095.0"/>
    <Float64 name="valve_x7" valueReference="20" description="Valve characteristic, point 7: command." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1295.0"/>
    <Float64 name="valve_x8" valueReference="21" description="Valve characteristic, point 8: command (flat beyond)." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="4095.0" start="1500.0"/>
    <Float64 name="valve_p1" valueReference="22" description="Valve characteristic, point 1: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="0.7322"/>
    <Float64 name="valve_p2" valueReference="23" description="Valve characteristic, point 2: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="1.0931"/>
    <Float64 name="valve_p3" valueReference="24" description="Valve characteristic, point 3: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="1.521"/>
    <Float64 name="valve_p4" valueReference="25" description="Valve characteristic, point 4: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="1.8526"/>
    <Float64 name="valve_p5" valueReference="26" description="Valve characteristic, point 5: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="2.3291"/>
    <Float64 name="valve_p6" valueReference="27" description="Valve characteristic, point 6: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="2.8429"/>
    <Float64 name="valve_p7" valueReference="28" description="Valve characteristic, point 7: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="4.0658"/>
    <Float64 name="valve_p8" valueReference="29" description="Valve characteristic, point 8: static gauge pressure." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="100.0" start="4.4051"/>
    <Float64 name="valve_time_constant" valueReference="30" description="Time constant of the valve&apos;s pressure response." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="10.0" start="0.06"/>
    <Float64 name="dead_time" valueReference="31" description="H-bridge dead time on a direction change, both ports venting." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="1.0" start="0.02"/>
    <Float64 name="valve_conductance" valueReference="32" description="ISO 6358 sonic conductance of the valve to port path." causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" min="0.0" max="1e-5" start="6e-9"/>
    <Float64 name="exhaust_conductance" valueReference="33" description="ISO 6358 sonic conductance of the port to exhaust path." causality="parameter" variability="fixed" initial="exact" unit="m3/(s.Pa)" min="0.0" max="1e-5" start="1.6e-8"/>
    <Float64 name="critical_ratio" valueReference="34" description="ISO 6358 critical pressure ratio of both flow paths." causality="parameter" variability="fixed" initial="exact" min="0.0" max="1.0" start="0.3"/>
    <Float64 name="laminar_ratio" valueReference="35" description="Pressure ratio above which the flow is linearised (laminar) for stable integration." causality="parameter" variability="fixed" initial="exact" min="0.0" max="1.0" start="0.995"/>
    <Float64 name="ambient_pressure" valueReference="36" description="Ambient (exhaust) pressure, absolute." causality="parameter" variability="fixed" initial="exact" unit="bar" min="0.0" max="10.0" start="1.01325"/>
    <Float64 name="chamber_volume" valueReference="37" description="Volume of each motor port chamber with its manifold and hose." causality="parameter" variability="fixed" initial="exact" unit="m3" min="0.0" max="1.0" start="5e-5"/>
    <Float64 name="displacement" valueReference="38" description="Motor displacement (torque per pressure difference)." causality="parameter" variability="fixed" initial="exact" unit="m3/rad" min="0.0" max="1.0" start="5e-6"/>
    <Float64 name="inertia" valueReference="39" description="Rotor inertia including the load." causality="parameter" variability="fixed" initial="exact" unit="kg.m2" min="0.0" max="100.0" start="0.006"/>
    <Float64 name="coulomb_torque" valueReference="40" description="Coulomb (kinetic) friction torque." causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" max="100.0" start="0.25"/>
    <Float64 name="breakaway_torque" valueReference="41" description="Breakaway (static) friction torque, at least the Coulomb torque." causality="parameter" variability="fixed" initial="exact" unit="N.m" min="0.0" max="100.0" start="0.35"/>
    <Float64 name="viscous_friction" valueReference="42" description="Viscous friction coefficient." causality="parameter" variability="fixed" initial="exact" unit="N.m.s/rad" min="0.0" max="100.0" start="0.01"/>
    <Float64 name="quadratic_drag" valueReference="43" description="Quadratic drag coefficient." causality="parameter" variability="fixed" initial="exact" unit="N.m.s2/rad2" min="0.0" max="100.0" start="0.000126"/>
    <Float64 name="f2v_time_constant" valueReference="44" description="Time constant of the frequency-to-voltage converter." causality="parameter" variability="fixed" initial="exact" unit="s" min="0.0" max="10.0" start="0.03"/>
    <Float64 name="f2v_gain" valueReference="45" description="Frequency-to-voltage converter gain." causality="parameter" variability="fixed" initial="exact" unit="V/(rev/min)" min="-1.0" max="1.0" start="0.001220703125"/>
    <Float64 name="adc_gain" valueReference="46" description="A/D converter gain." causality="parameter" variability="fixed" initial="exact" unit="count/V" min="-1000000.0" max="1000000.0" start="819.2"/>
    <Float64 name="adc_offset" valueReference="47" description="A/D converter reading at 0 V (shaft at rest)." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000000.0" start="800.0"/>
    <Float64 name="adc_max" valueReference="48" description="Largest A/D converter reading (12-bit converter)." causality="parameter" variability="fixed" initial="exact" unit="count" min="1.0" max="1000000.0" start="4095.0"/>
    <Boolean name="noise_enabled" valueReference="49" description="Whether measurement noise is added to the ADC reading." causality="parameter" variability="fixed" initial="exact" start="false"/>
    <Float64 name="noise_sigma" valueReference="50" description="Standard deviation of the ADC measurement noise." causality="parameter" variability="fixed" initial="exact" unit="count" min="0.0" max="1000.0" start="2.0"/>
    <Int32 name="noise_seed" valueReference="51" description="Seed of the measurement noise generator." causality="parameter" variability="fixed" initial="exact" min="-2147483648" max="2147483647" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="4" dependencies=""/>
    <Output valueReference="5" dependencies=""/>
    <Output valueReference="6" dependencies=""/>
    <Output valueReference="7" dependencies=""/>
    <Output valueReference="8" dependencies=""/>
    <Output valueReference="9" dependencies=""/>
    <InitialUnknown valueReference="4" dependencies=""/>
    <InitialUnknown valueReference="5" dependencies="47"/>
    <InitialUnknown valueReference="6" dependencies=""/>
    <InitialUnknown valueReference="7" dependencies=""/>
    <InitialUnknown valueReference="8" dependencies=""/>
    <InitialUnknown valueReference="9" dependencies=""/>
  </ModelStructure>
</fmiModelDescription>
