<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleJointNdcController" instantiationToken="{ae9cd03a-5326-7e7a-01ac-016b51833e79}" description="Sampled-data nonlinear damping controller (PI + nonlinear motor-velocity feedback) for a flexible-joint arm" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointNdcController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m/(rad.s)">
      <BaseUnit kg="1" m="2" s="-3" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="1/rad2">
      <BaseUnit rad="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad"/>
    <Float64Type name="IntegralGain" quantity="IntegralGain" unit="N.m/(rad.s)"/>
    <Float64Type name="RotationalDampingConstant" quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    <Float64Type name="InverseSquaredAngle" quantity="InverseSquaredAngle" unit="1/rad2"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the FMI API, invalid values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" tolerance="1e-10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="12" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="theta_ref" valueReference="0" description="Position reference r" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_ref" valueReference="1" description="Not used by this law (kept so that the controller FMUs are interchangeable)" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="theta_l" valueReference="2" description="Measured link angle" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_l" valueReference="3" description="Not used by this law (kept so that the controller FMUs are interchangeable)" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="omega_m" valueReference="4" description="Measured motor angular velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="tau_m" valueReference="5" description="Motor torque command, from the inputs at this communication point" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="tau_max" valueReference="6" description="Symmetric torque limit |tau_m| &lt;= tau_max, with anti-windup (conditional integration); 0 means no limit" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" start="0.0" min="0.0"/>
    <Float64 name="Kp" valueReference="7" description="NDC proportional gain K_p" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="11.237"/>
    <Float64 name="Ki" valueReference="8" description="NDC integral gain K_i" causality="parameter" variability="tunable" initial="exact" declaredType="IntegralGain" unit="N.m/(rad.s)" start="5.503"/>
    <Float64 name="Kd" valueReference="9" description="NDC linear motor-velocity damping K_d" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="-0.436"/>
    <Float64 name="Kn" valueReference="10" description="NDC nonlinear damping gain K_n, scaled by Gamma(e) = 1 + tanh(-beta e^2)" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.467"/>
    <Float64 name="beta" valueReference="11" description="NDC shape beta of Gamma(e); beta &lt; 0 raises the damping with |e|" causality="parameter" variability="tunable" initial="exact" declaredType="InverseSquaredAngle" unit="1/rad2" start="-50.553"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="0 2 4" dependenciesKind="dependent dependent dependent"/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>
