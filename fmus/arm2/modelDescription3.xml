<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleJointArm2" instantiationToken="{838c456f-144b-c5fc-22ea-192d1f247444}" description="Planar two-link arm in the vertical plane with elastic joints (Spong&apos;s model): link and rotor inertias, joint stiffnesses, gravity" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="FlexibleJointArm2" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="FlexibleJointArm2" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
  <UnitDefinitions>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
      <DisplayUnit name="deg" factor="57.29577951308232"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
      <DisplayUnit name="rpm" factor="9.549296585513721"/>
      <DisplayUnit name="deg/s" factor="57.29577951308232"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="rad/s2">
      <BaseUnit s="-2" rad="1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Torque" quantity="Torque" unit="N.m"/>
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg"/>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Inertia" quantity="Inertia" unit="kg.m2"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
    <Float64Type name="AngularAcceleration" quantity="AngularAcceleration" unit="rad/s2"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the FMI API, invalid values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" tolerance="1e-10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="39" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="tau_m1" valueReference="0" description="Motor torque of joint 1" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Float64 name="tau_m2" valueReference="1" description="Motor torque of joint 2" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Float64 name="q1" valueReference="2" description="Link 1 angle, from the horizontal" causality="output" variability="continuous" initial="calculated" declaredType="Angle" unit="rad"/>
    <Float64 name="q2" valueReference="3" description="Link 2 angle, relative to link 1" causality="output" variability="continuous" initial="calculated" declaredType="Angle" unit="rad"/>
    <Float64 name="dq1" valueReference="4" description="Link 1 angular velocity" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="dq2" valueReference="5" description="Link 2 angular velocity (relative)" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="theta1" valueReference="6" description="Rotor 1 angle (link side of the gear)" causality="output" variability="continuous" initial="calculated" declaredType="Angle" unit="rad"/>
    <Float64 name="theta2" valueReference="7" description="Rotor 2 angle (link side of the gear)" causality="output" variability="continuous" initial="calculated" declaredType="Angle" unit="rad"/>
    <Float64 name="dtheta1" valueReference="8" description="Rotor 1 angular velocity" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="dtheta2" valueReference="9" description="Rotor 2 angular velocity" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="m1" valueReference="10" description="Mass of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Mass" unit="kg" start="1.0" min="0.0"/>
    <Float64 name="m2" valueReference="11" description="Mass of link 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Mass" unit="kg" start="1.0" min="0.0"/>
    <Float64 name="l1" valueReference="12" description="Length of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" start="0.4" min="0.0"/>
    <Float64 name="l2" valueReference="13" description="Length of link 2 (&gt; 0); it does not enter the dynamics" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" start="0.4" min="0.0"/>
    <Float64 name="lc1" valueReference="14" description="Joint 1 to centre of mass of link 1" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" start="0.2" min="0.0"/>
    <Float64 name="lc2" valueReference="15" description="Joint 2 to centre of mass of link 2" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" start="0.2" min="0.0"/>
    <Float64 name="I1" valueReference="16" description="Inertia of link 1 about its centre of mass (default m l^2/12)" causality="parameter" variability="fixed" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.013333333333333336" min="0.0"/>
    <Float64 name="I2" valueReference="17" description="Inertia of link 2 about its centre of mass (default m l^2/12)" causality="parameter" variability="fixed" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.013333333333333336" min="0.0"/>
    <Float64 name="J1" valueReference="18" description="Rotor inertia of joint 1, seen after the gear (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.05" min="0.0"/>
    <Float64 name="J2" valueReference="19" description="Rotor inertia of joint 2, seen after the gear (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.05" min="0.0"/>
    <Float64 name="Kj1" valueReference="20" description="Stiffness of joint 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="1000.0" min="0.0"/>
    <Float64 name="Kj2" valueReference="21" description="Stiffness of joint 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="1000.0" min="0.0"/>
    <Float64 name="g" valueReference="22" description="Gravitational acceleration (acting along -y; q1 = -pi/2 hangs)" causality="parameter" variability="fixed" initial="exact" declaredType="Acceleration" unit="m/s2" start="9.81"/>
    <Float64 name="q1_start" valueReference="23" description="Initial q1 (default: hanging)" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" unit="rad" start="-1.5707963267948966"/>
    <Float64 name="q2_start" valueReference="24" description="Initial q2" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="dq1_start" valueReference="25" description="Initial q1&apos;" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="dq2_start" valueReference="26" description="Initial q2&apos;" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="theta1_start" valueReference="27" description="Initial theta1 (default: hanging, joint relaxed)" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" unit="rad" start="-1.5707963267948966"/>
    <Float64 name="theta2_start" valueReference="28" description="Initial theta2" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="dtheta1_start" valueReference="29" description="Initial theta1&apos;" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="dtheta2_start" valueReference="30" description="Initial theta2&apos;" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="der(q1)" valueReference="31" description="Time derivative of q1 (= dq1)" causality="local" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s" derivative="2"/>
    <Float64 name="der(q2)" valueReference="32" description="Time derivative of q2 (= dq2)" causality="local" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s" derivative="3"/>
    <Float64 name="der(dq1)" valueReference="33" description="Link 1 angular acceleration" causality="local" variability="continuous" initial="calculated" declaredType="AngularAcceleration" unit="rad/s2" derivative="4"/>
    <Float64 name="der(dq2)" valueReference="34" description="Link 2 angular acceleration (relative)" causality="local" variability="continuous" initial="calculated" declaredType="AngularAcceleration" unit="rad/s2" derivative="5"/>
    <Float64 name="der(theta1)" valueReference="35" description="Time derivative of theta1 (= dtheta1)" causality="local" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s" derivative="6"/>
    <Float64 name="der(theta2)" valueReference="36" description="Time derivative of theta2 (= dtheta2)" causality="local" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s" derivative="7"/>
    <Float64 name="der(dtheta1)" valueReference="37" description="Rotor 1 angular acceleration (u1 + K1(q1 - theta1))/J1" causality="local" variability="continuous" initial="calculated" declaredType="AngularAcceleration" unit="rad/s2" derivative="8"/>
    <Float64 name="der(dtheta2)" valueReference="38" description="Rotor 2 angular acceleration (u2 + K2(q2 - theta2))/J2" causality="local" variability="continuous" initial="calculated" declaredType="AngularAcceleration" unit="rad/s2" derivative="9"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="2" dependenciesKind="constant"/>
    <Output valueReference="3" dependencies="3" dependenciesKind="constant"/>
    <Output valueReference="4" dependencies="4" dependenciesKind="constant"/>
    <Output valueReference="5" dependencies="5" dependenciesKind="constant"/>
    <Output valueReference="6" dependencies="6" dependenciesKind="constant"/>
    <Output valueReference="7" dependencies="7" dependenciesKind="constant"/>
    <Output valueReference="8" dependencies="8" dependenciesKind="constant"/>
    <Output valueReference="9" dependencies="9" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="31" dependencies="4" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="32" dependencies="5" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="33" dependencies="2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="34" dependencies="2 3 4 5 6 7" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
    <ContinuousStateDerivative valueReference="35" dependencies="8" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="36" dependencies="9" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="37" dependencies="0 2 6" dependenciesKind="fixed fixed fixed"/>
    <ContinuousStateDerivative valueReference="38" dependencies="1 3 7" dependenciesKind="fixed fixed fixed"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="7"/>
    <InitialUnknown valueReference="8"/>
    <InitialUnknown valueReference="9"/>
    <InitialUnknown valueReference="31"/>
    <InitialUnknown valueReference="32"/>
    <InitialUnknown valueReference="33"/>
    <InitialUnknown valueReference="34"/>
    <InitialUnknown valueReference="35"/>
    <InitialUnknown valueReference="36"/>
    <InitialUnknown valueReference="37"/>
    <InitialUnknown valueReference="38"/>
  </ModelStructure>
</fmiModelDescription>
