<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="PiController" guid="{7eabf4b3-9666-1e58-7408-a5a692984687}" description="Discrete PI controller with feed-forward, clamped output and a choice of anti-windup (none, conditional integration, back-calculation)" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="PiController" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <!-- index 1 -->
    <ScalarVariable name="time" valueReference="0" description="Simulation time" causality="independent" variability="continuous">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="setpoint" valueReference="1" description="Reference r" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="measurement" valueReference="2" description="Measured output y" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="feed_forward" valueReference="3" description="Added to the PI&apos;s output before the clamp" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="u" valueReference="4" description="Clamped output, held between samples" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="error" valueReference="5" description="Error r - y at the last sample" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="integral" valueReference="6" description="Integral term of the PI" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="kp" valueReference="7" description="Proportional gain kp." causality="parameter" variability="fixed" initial="exact">
      <Real min="-1000000000.0" max="1000000000.0" start="2.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="ki" valueReference="8" description="Integral gain ki (per second)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="1/s" min="-1000000000.0" max="1000000000.0" start="4.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="sample_period" valueReference="9" description="Sample period of the discrete law (u is held between samples)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-9" max="1000.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="output_min" valueReference="10" description="Smallest output." causality="parameter" variability="fixed" initial="exact">
      <Real start="-0.05"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="output_max" valueReference="11" description="Largest output." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.05"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="antiwindup" valueReference="12" description="Anti-windup: 0 none, 1 conditional integration, 2 back-calculation." causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="1"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="tracking_time" valueReference="13" description="Tracking time constant of the back-calculation (antiwindup = 2)." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.0" max="1000000.0" start="0.5"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="5" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="7" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
