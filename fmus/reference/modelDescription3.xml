<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleJointReference" instantiationToken="{6a051985-86d3-f88f-3843-7c5fd200d426}" description="Reference trajectory: offset plus step, sine and (1 - cos) profiles from a start time, with its velocity and acceleration" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointReference" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="AngularAcceleration" quantity="AngularAcceleration" unit="rad/s2"/>
    <Float64Type name="Frequency" quantity="Frequency" unit="Hz"/>
    <Float64Type name="Time" quantity="Time" unit="s"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the FMI API, invalid values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" tolerance="1e-10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="9" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="theta_ref" valueReference="0" description="Reference position at the FMU&apos;s current time" causality="output" variability="continuous" initial="calculated" declaredType="Angle" unit="rad"/>
    <Float64 name="omega_ref" valueReference="1" description="Reference velocity, the exact derivative of theta_ref (0 for the step)" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="alpha_ref" valueReference="2" description="Reference acceleration, the exact derivative of omega_ref" causality="output" variability="continuous" initial="calculated" declaredType="AngularAcceleration" unit="rad/s2"/>
    <Float64 name="offset" valueReference="3" description="Value of theta_ref before t_start, to which the profiles add" causality="parameter" variability="tunable" initial="exact" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="step_amplitude" valueReference="4" description="Step of this height at t_start" causality="parameter" variability="tunable" initial="exact" declaredType="Angle" unit="rad" start="1.0"/>
    <Float64 name="sine_amplitude" valueReference="5" description="Amplitude A of A sin(2 pi f (t - t_start))" causality="parameter" variability="tunable" initial="exact" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="cosine_amplitude" valueReference="6" description="Amplitude A of the smooth rise A (1 - cos(2 pi f (t - t_start)))" causality="parameter" variability="tunable" initial="exact" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="frequency" valueReference="7" description="Frequency f of the sine and the (1 - cos) profiles" causality="parameter" variability="tunable" initial="exact" declaredType="Frequency" unit="Hz" start="1.0" min="0.0"/>
    <Float64 name="t_start" valueReference="8" description="Time t_start at which the profiles start (on at t = t_start)" causality="parameter" variability="tunable" initial="exact" declaredType="Time" unit="s" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="0" dependencies=""/>
    <Output valueReference="1" dependencies=""/>
    <Output valueReference="2" dependencies=""/>
    <InitialUnknown valueReference="0"/>
    <InitialUnknown valueReference="1"/>
    <InitialUnknown valueReference="2"/>
  </ModelStructure>
</fmiModelDescription>
