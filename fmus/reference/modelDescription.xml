<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexibleJointReference" guid="{e31e7894-a0dd-a5ca-c1c4-38426b2ff5d6}" description="Reference trajectory: offset plus step, sine and (1 - cos) profiles from a start time, with its velocity and acceleration" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointReference" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
    <Unit name="Hz">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </SimpleType>
    <SimpleType name="AngularAcceleration">
      <Real quantity="AngularAcceleration" unit="rad/s2"/>
    </SimpleType>
    <SimpleType name="Frequency">
      <Real quantity="Frequency" unit="Hz"/>
    </SimpleType>
    <SimpleType name="Time">
      <Real quantity="Time" unit="s"/>
    </SimpleType>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the FMI API, invalid values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" tolerance="1e-10" stepSize="0.001"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="theta_ref" valueReference="0" description="Reference position at the FMU&apos;s current time" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="omega_ref" valueReference="1" description="Reference velocity, the exact derivative of theta_ref (0 for the step)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="alpha_ref" valueReference="2" description="Reference acceleration, the exact derivative of omega_ref" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularAcceleration" unit="rad/s2"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="offset" valueReference="3" description="Value of theta_ref before t_start, to which the profiles add" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="step_amplitude" valueReference="4" description="Step of this height at t_start" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Angle" unit="rad" start="1.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="sine_amplitude" valueReference="5" description="Amplitude A of A sin(2 pi f (t - t_start))" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="cosine_amplitude" valueReference="6" description="Amplitude A of the smooth rise A (1 - cos(2 pi f (t - t_start)))" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="frequency" valueReference="7" description="Frequency f of the sine and the (1 - cos) profiles" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Frequency" unit="Hz" start="1.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="t_start" valueReference="8" description="Time t_start at which the profiles start (on at t = t_start)" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Time" unit="s" start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
