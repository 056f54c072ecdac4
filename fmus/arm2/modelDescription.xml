<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexibleJointArm2" guid="{768929da-fa41-82de-433f-ecb87719054e}" description="Planar two-link arm in the vertical plane with elastic joints (Spong&apos;s model): link and rotor inertias, joint stiffnesses, gravity" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="FlexibleJointArm2" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="FlexibleJointArm2" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </SimpleType>
    <SimpleType name="Mass">
      <Real quantity="Mass" unit="kg"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="Inertia">
      <Real quantity="Inertia" unit="kg.m2"/>
    </SimpleType>
    <SimpleType name="RotationalSpringConstant">
      <Real quantity="RotationalSpringConstant" unit="N.m/rad"/>
    </SimpleType>
    <SimpleType name="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
    </SimpleType>
    <SimpleType name="AngularAcceleration">
      <Real quantity="AngularAcceleration" unit="rad/s2"/>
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
    <ScalarVariable name="tau_m1" valueReference="0" description="Motor torque of joint 1" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="tau_m2" valueReference="1" description="Motor torque of joint 2" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="q1" valueReference="2" description="Link 1 angle, from the horizontal" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="q2" valueReference="3" description="Link 2 angle, relative to link 1" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="dq1" valueReference="4" description="Link 1 angular velocity" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="dq2" valueReference="5" description="Link 2 angular velocity (relative)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="theta1" valueReference="6" description="Rotor 1 angle (link side of the gear)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="theta2" valueReference="7" description="Rotor 2 angle (link side of the gear)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="dtheta1" valueReference="8" description="Rotor 1 angular velocity" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="dtheta2" valueReference="9" description="Rotor 2 angular velocity" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="m1" valueReference="10" description="Mass of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" unit="kg" start="1.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="m2" valueReference="11" description="Mass of link 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Mass" unit="kg" start="1.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="l1" valueReference="12" description="Length of link 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" start="0.4" min="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="l2" valueReference="13" description="Length of link 2 (&gt; 0); it does not enter the dynamics" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" start="0.4" min="0.0"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="lc1" valueReference="14" description="Joint 1 to centre of mass of link 1" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" start="0.2" min="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="lc2" valueReference="15" description="Joint 2 to centre of mass of link 2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" start="0.2" min="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="I1" valueReference="16" description="Inertia of link 1 about its centre of mass (default m l^2/12)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" unit="kg.m2" start="0.013333333333333336" min="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="I2" valueReference="17" description="Inertia of link 2 about its centre of mass (default m l^2/12)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" unit="kg.m2" start="0.013333333333333336" min="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="J1" valueReference="18" description="Rotor inertia of joint 1, seen after the gear (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" unit="kg.m2" start="0.05" min="0.0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="J2" valueReference="19" description="Rotor inertia of joint 2, seen after the gear (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" unit="kg.m2" start="0.05" min="0.0"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="Kj1" valueReference="20" description="Stiffness of joint 1 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="1000.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="Kj2" valueReference="21" description="Stiffness of joint 2 (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="1000.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="g" valueReference="22" description="Gravitational acceleration (acting along -y; q1 = -pi/2 hangs)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Acceleration" unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="q1_start" valueReference="23" description="Initial q1 (default: hanging)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="q2_start" valueReference="24" description="Initial q2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="dq1_start" valueReference="25" description="Initial q1&apos;" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="dq2_start" valueReference="26" description="Initial q2&apos;" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="theta1_start" valueReference="27" description="Initial theta1 (default: hanging, joint relaxed)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" start="-1.5707963267948966"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="theta2_start" valueReference="28" description="Initial theta2" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="dtheta1_start" valueReference="29" description="Initial theta1&apos;" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="dtheta2_start" valueReference="30" description="Initial theta2&apos;" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="der(q1)" valueReference="31" description="Time derivative of q1 (= dq1)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" derivative="3"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="der(q2)" valueReference="32" description="Time derivative of q2 (= dq2)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" derivative="4"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="der(dq1)" valueReference="33" description="Link 1 angular acceleration" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="5"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="der(dq2)" valueReference="34" description="Link 2 angular acceleration (relative)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="6"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="der(theta1)" valueReference="35" description="Time derivative of theta1 (= dtheta1)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" derivative="7"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="der(theta2)" valueReference="36" description="Time derivative of theta2 (= dtheta2)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" derivative="8"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="der(dtheta1)" valueReference="37" description="Rotor 1 angular acceleration (u1 + K1(q1 - theta1))/J1" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="9"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="der(dtheta2)" valueReference="38" description="Rotor 2 angular acceleration (u2 + K2(q2 - theta2))/J2" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="10"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="3" dependenciesKind="constant"/>
      <Unknown index="4" dependencies="4" dependenciesKind="constant"/>
      <Unknown index="5" dependencies="5" dependenciesKind="constant"/>
      <Unknown index="6" dependencies="6" dependenciesKind="constant"/>
      <Unknown index="7" dependencies="7" dependenciesKind="constant"/>
      <Unknown index="8" dependencies="8" dependenciesKind="constant"/>
      <Unknown index="9" dependencies="9" dependenciesKind="constant"/>
      <Unknown index="10" dependencies="10" dependenciesKind="constant"/>
    </Outputs>
    <Derivatives>
      <Unknown index="32" dependencies="5" dependenciesKind="constant"/>
      <Unknown index="33" dependencies="6" dependenciesKind="constant"/>
      <Unknown index="34" dependencies="3 4 5 6 7 8" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="35" dependencies="3 4 5 6 7 8" dependenciesKind="dependent dependent dependent dependent dependent dependent"/>
      <Unknown index="36" dependencies="9" dependenciesKind="constant"/>
      <Unknown index="37" dependencies="10" dependenciesKind="constant"/>
      <Unknown index="38" dependencies="1 3 7" dependenciesKind="fixed fixed fixed"/>
      <Unknown index="39" dependencies="2 4 8" dependenciesKind="fixed fixed fixed"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
      <Unknown index="34"/>
      <Unknown index="35"/>
      <Unknown index="36"/>
      <Unknown index="37"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
