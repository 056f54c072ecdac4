<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleJointArm2ModelBasedController" instantiationToken="{1f936ca4-f707-6db6-6772-c4d26e65d248}" description="Variable-structure (sliding-mode) controller with PD feedback, fast-mode damping and the nominal-model term for a two-link arm with elastic joints" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointArm2ModelBasedController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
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
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="AngularAcceleration" quantity="AngularAcceleration" unit="rad/s2"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad"/>
    <Float64Type name="RotationalDampingConstant" quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg"/>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Inertia" quantity="Inertia" unit="kg.m2"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the FMI API, invalid values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" tolerance="1e-10" stepSize="0.0001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="33" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="q_ref1" valueReference="0" description="Reference of q1" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="q_ref2" valueReference="1" description="Reference of q2" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="dq_ref1" valueReference="2" description="Reference velocity of q1" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="dq_ref2" valueReference="3" description="Reference velocity of q2" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="ddq_ref1" valueReference="4" description="Reference acceleration of q1 (in the model-based term)" causality="input" variability="continuous" declaredType="AngularAcceleration" unit="rad/s2" start="0.0"/>
    <Float64 name="ddq_ref2" valueReference="5" description="Reference acceleration of q2 (in the model-based term)" causality="input" variability="continuous" declaredType="AngularAcceleration" unit="rad/s2" start="0.0"/>
    <Float64 name="q1" valueReference="6" description="Measured link 1 angle" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="q2" valueReference="7" description="Measured link 2 angle" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="dq1" valueReference="8" description="Measured link 1 velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="dq2" valueReference="9" description="Measured link 2 velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="dtheta1" valueReference="10" description="Measured rotor 1 velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="dtheta2" valueReference="11" description="Measured rotor 2 velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="tau_m1" valueReference="12" description="Motor torque command of joint 1" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="tau_m2" valueReference="13" description="Motor torque command of joint 2" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="kp" valueReference="14" description="Proportional gain k_p (both joints)" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="100.0"/>
    <Float64 name="kv" valueReference="15" description="Derivative gain k_v (&gt; 0); s = (k_p/k_v) e + e&apos;" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="10.0" min="0.0"/>
    <Float64 name="gamma0" valueReference="16" description="Switching gain gamma0" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" start="1.0" min="0.0"/>
    <Float64 name="gamma1" valueReference="17" description="Switching gain gamma1 on ||x||_1" causality="parameter" variability="tunable" initial="exact" start="0.0" min="0.0"/>
    <Float64 name="gamma2" valueReference="18" description="Switching gain gamma2 on ||x||_1^2" causality="parameter" variability="tunable" initial="exact" start="0.0" min="0.0"/>
    <Float64 name="phi" valueReference="19" description="Boundary layer of sat(s/phi); 0 is the pure switching law sgn(s)" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity" unit="rad/s" start="0.0" min="0.0"/>
    <Float64 name="K2" valueReference="20" description="Fast-mode damping -K2 (theta&apos; - q&apos;) (both joints)" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="10.0" min="0.0"/>
    <Float64 name="m1_hat" valueReference="22" description="Nominal mass of link 1" causality="parameter" variability="tunable" initial="exact" declaredType="Mass" unit="kg" start="1.0" min="0.0"/>
    <Float64 name="m2_hat" valueReference="23" description="Nominal mass of link 2" causality="parameter" variability="tunable" initial="exact" declaredType="Mass" unit="kg" start="1.0" min="0.0"/>
    <Float64 name="l1_hat" valueReference="24" description="Nominal length of link 1" causality="parameter" variability="tunable" initial="exact" declaredType="Length" unit="m" start="0.4" min="0.0"/>
    <Float64 name="lc1_hat" valueReference="25" description="Nominal centre of mass of link 1" causality="parameter" variability="tunable" initial="exact" declaredType="Length" unit="m" start="0.2" min="0.0"/>
    <Float64 name="lc2_hat" valueReference="26" description="Nominal centre of mass of link 2" causality="parameter" variability="tunable" initial="exact" declaredType="Length" unit="m" start="0.2" min="0.0"/>
    <Float64 name="I1_hat" valueReference="27" description="Nominal inertia of link 1 about its centre of mass" causality="parameter" variability="tunable" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.013333333333333336" min="0.0"/>
    <Float64 name="I2_hat" valueReference="28" description="Nominal inertia of link 2 about its centre of mass" causality="parameter" variability="tunable" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.013333333333333336" min="0.0"/>
    <Float64 name="J1_hat" valueReference="29" description="Nominal rotor inertia of joint 1" causality="parameter" variability="tunable" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.05" min="0.0"/>
    <Float64 name="J2_hat" valueReference="30" description="Nominal rotor inertia of joint 2" causality="parameter" variability="tunable" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.05" min="0.0"/>
    <Float64 name="g_hat" valueReference="31" description="Nominal gravitational acceleration" causality="parameter" variability="tunable" initial="exact" declaredType="Acceleration" unit="m/s2" start="9.81"/>
    <Float64 name="l2_hat" valueReference="32" description="Nominal length of link 2 (does not enter the law)" causality="parameter" variability="tunable" initial="exact" declaredType="Length" unit="m" start="0.4" min="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="12" dependencies="0 1 2 3 4 5 6 7 8 9 10 11" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <Output valueReference="13" dependencies="0 1 2 3 4 5 6 7 8 9 10 11" dependenciesKind="dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="12"/>
    <InitialUnknown valueReference="13"/>
  </ModelStructure>
</fmiModelDescription>
