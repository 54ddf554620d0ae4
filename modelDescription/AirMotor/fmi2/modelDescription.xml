<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="AirMotor" guid="{a32cfc3e-ac45-4216-d470-36bf3124d9eb}" description="Radial-piston air motor driven through a pneumatic H-bridge valve, with encoder, F2V and ADC" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="AirMotor" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="valve_command" valueReference="1" description="Signed DAC command to the H-bridge valve; the sign selects the direction" causality="input" variability="continuous">
      <Real unit="count" min="-4095.0" max="4095.0" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="load_torque" valueReference="2" description="External load torque on the shaft: positive against forward rotation, negative assisting it" causality="input" variability="continuous">
      <Real unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="supply_pressure" valueReference="3" description="Supply pressure after the regulator (gauge)" causality="input" variability="continuous">
      <Real unit="bar" min="0.0" max="10.0" start="4.5"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="speed" valueReference="4" description="Shaft speed measured by the encoder, signed" causality="output" variability="continuous" initial="calculated">
      <Real unit="rev/min"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="adc_speed" valueReference="5" description="ADC reading of the F2V voltage (800 at rest)" causality="output" variability="continuous" initial="calculated">
      <Real unit="count"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="f2v_voltage" valueReference="6" description="Output of the frequency-to-voltage converter" causality="output" variability="continuous" initial="calculated">
      <Real unit="V"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="chamber_pressure" valueReference="7" description="Pressure in the driving chamber (gauge)" causality="output" variability="continuous" initial="calculated">
      <Real unit="bar"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="valve_pressure" valueReference="8" description="Pressure the valve regulates to, after its lag (gauge)" causality="output" variability="continuous" initial="calculated">
      <Real unit="bar"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="motor_torque" valueReference="9" description="Torque of the air on the shaft, signed" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="internal_step" valueReference="10" description="Internal integration step." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-6" max="0.01" start="0.001"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="dac_limit" valueReference="11" description="Largest DAC command magnitude (12-bit converter)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="1.0" max="1000000.0" start="4095.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="valve_play" valueReference="12" description="Width of the valve&apos;s play (backlash) on the command magnitude." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="1000.0" start="10.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="dead_band" valueReference="13" description="Command magnitude up to which the valve gives no pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="700.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="valve_x1" valueReference="14" description="Valve characteristic, point 1: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="745.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="valve_x2" valueReference="15" description="Valve characteristic, point 2: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="780.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="valve_x3" valueReference="16" description="Valve characteristic, point 3: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="830.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="valve_x4" valueReference="17" description="Valve characteristic, point 4: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="885.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="valve_x5" valueReference="18" description="Valve characteristic, point 5: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="995.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="valve_x6" valueReference="19" description="Valve characteristic, point 6: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="1095.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="valve_x7" valueReference="20" description="Valve characteristic, point 7: command." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="1295.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="valve_x8" valueReference="21" description="Valve characteristic, point 8: command (flat beyond)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="4095.0" start="1500.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="valve_p1" valueReference="22" description="Valve characteristic, point 1: static gauge pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="100.0" start="0.7322"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="valve_p2" valueReference="23" description="Valve characteristic, point 2: static gauge pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="100.0" start="1.0931"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="valve_p3" valueReference="24" description="Valve characteristic, point 3: static gauge pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="100.0" start="1.521"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="valve_p4" valueReference="25" description="Valve characteristic, point 4: static gauge pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="100.0" start="1.8526"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="valve_p5" valueReference="26" description="Valve characteristic, point 5: static gauge pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="100.0" start="2.3291"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="valve_p6" valueReference="27" description="Valve characteristic, point 6: static gauge pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="100.0" start="2.8429"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="valve_p7" valueReference="28" description="Valve characteristic, point 7: static gauge pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="100.0" start="4.0658"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="valve_p8" valueReference="29" description="Valve characteristic, point 8: static gauge pressure." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="100.0" start="4.4051"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="valve_time_constant" valueReference="30" description="Time constant of the valve&apos;s pressure response." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.06"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="dead_time" valueReference="31" description="H-bridge dead time on a direction change, both ports venting." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="1.0" start="0.02"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="valve_conductance" valueReference="32" description="ISO 6358 sonic conductance of the valve to port path." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/(s.Pa)" min="0.0" max="1e-5" start="6e-9"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="exhaust_conductance" valueReference="33" description="ISO 6358 sonic conductance of the port to exhaust path." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/(s.Pa)" min="0.0" max="1e-5" start="1.6e-8"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="critical_ratio" valueReference="34" description="ISO 6358 critical pressure ratio of both flow paths." causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.3"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="laminar_ratio" valueReference="35" description="Pressure ratio above which the flow is linearised (laminar) for stable integration." causality="parameter" variability="fixed" initial="exact">
      <Real min="0.0" max="1.0" start="0.995"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="ambient_pressure" valueReference="36" description="Ambient (exhaust) pressure, absolute." causality="parameter" variability="fixed" initial="exact">
      <Real unit="bar" min="0.0" max="10.0" start="1.01325"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="chamber_volume" valueReference="37" description="Volume of each motor port chamber with its manifold and hose." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3" min="0.0" max="1.0" start="5e-5"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="displacement" valueReference="38" description="Motor displacement (torque per pressure difference)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="m3/rad" min="0.0" max="1.0" start="5e-6"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="inertia" valueReference="39" description="Rotor inertia including the load." causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" min="0.0" max="100.0" start="0.006"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="coulomb_torque" valueReference="40" description="Coulomb (kinetic) friction torque." causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" max="100.0" start="0.25"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="breakaway_torque" valueReference="41" description="Breakaway (static) friction torque, at least the Coulomb torque." causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" min="0.0" max="100.0" start="0.35"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="viscous_friction" valueReference="42" description="Viscous friction coefficient." causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" min="0.0" max="100.0" start="0.01"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="quadratic_drag" valueReference="43" description="Quadratic drag coefficient." causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s2/rad2" min="0.0" max="100.0" start="0.000126"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="f2v_time_constant" valueReference="44" description="Time constant of the frequency-to-voltage converter." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="10.0" start="0.03"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="f2v_gain" valueReference="45" description="Frequency-to-voltage converter gain." causality="parameter" variability="fixed" initial="exact">
      <Real unit="V/(rev/min)" min="-1.0" max="1.0" start="0.001220703125"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="adc_gain" valueReference="46" description="A/D converter gain." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count/V" min="-1000000.0" max="1000000.0" start="819.2"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="adc_offset" valueReference="47" description="A/D converter reading at 0 V (shaft at rest)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="1000000.0" start="800.0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="adc_max" valueReference="48" description="Largest A/D converter reading (12-bit converter)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="1.0" max="1000000.0" start="4095.0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="noise_enabled" valueReference="49" description="Whether measurement noise is added to the ADC reading." causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="noise_sigma" valueReference="50" description="Standard deviation of the ADC measurement noise." causality="parameter" variability="fixed" initial="exact">
      <Real unit="count" min="0.0" max="1000.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="noise_seed" valueReference="51" description="Seed of the measurement noise generator." causality="parameter" variability="fixed" initial="exact">
      <Integer min="-2147483648" max="2147483647" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies="48"/>
      <Unknown index="7" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="10" dependencies=""/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
