<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="LinearSystem" guid="{11126723-8f4b-ee62-bdac-30d8fefa050d}" description="Continuous-time SISO transfer function N(s)/D(s), strictly proper, order up to 8, discretised exactly for its held input" version="0.1.0" generationTool="airmotor" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="LinearSystem" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="s">
      <BaseUnit s="1"/>
      <DisplayUnit name="ms" factor="1000.0"/>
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
    <ScalarVariable name="u" valueReference="1" description="Input, held over each step" causality="input" variability="continuous">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="y" valueReference="2" description="Output y = C x of the transfer function&apos;s state" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="order" valueReference="3" description="Order n of the denominator (1 to 8); the numerator&apos;s degree is below it." causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="8" start="1"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="internal_step" valueReference="4" description="Internal step of the exact (zero-order-hold) discretisation." causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1e-9" max="1000.0" start="0.001"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="num0" valueReference="5" description="Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 0." causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="num1" valueReference="6" description="Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="num2" valueReference="7" description="Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 2." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="num3" valueReference="8" description="Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 3." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="num4" valueReference="9" description="Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 4." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="num5" valueReference="10" description="Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 5." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="num6" valueReference="11" description="Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 6." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="num7" valueReference="12" description="Numerator N(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 7." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="den0" valueReference="13" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 0." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="den1" valueReference="14" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 1." causality="parameter" variability="fixed" initial="exact">
      <Real start="1.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="den2" valueReference="15" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 2." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="den3" valueReference="16" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 3." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="den4" valueReference="17" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 4." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="den5" valueReference="18" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 5." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="den6" valueReference="19" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 6." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="den7" valueReference="20" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 7." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="den8" valueReference="21" description="Denominator D(s) of G(s) = N(s)/D(s): coefficient of s^i, i = 8." causality="parameter" variability="fixed" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="3"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
