<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleJointSlidingModeController" instantiationToken="{9dfa235a-398a-1178-cb06-4006ab14b73c}" description="Sampled-data sliding-mode (variable-structure) controller with fast-mode damping for a flexible-joint arm" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointSlidingModeController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad"/>
    <Float64Type name="RotationalDampingConstant" quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the FMI API, invalid values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" tolerance="1e-10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="23" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="theta_ref" valueReference="0" description="Position reference r" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_ref" valueReference="1" description="Reference velocity r&apos;" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="theta_l" valueReference="2" description="Measured link angle" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_l" valueReference="3" description="Measured link angular velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="omega_m" valueReference="4" description="Measured motor angular velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="tau_m" valueReference="5" description="Motor torque command, from the inputs at this communication point" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="tau_max" valueReference="6" description="Symmetric torque limit |tau_m| &lt;= tau_max; 0 means no limit" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" start="0.0" min="0.0"/>
    <Float64 name="kp_s" valueReference="16" description="Sliding mode proportional gain k_p" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="2.0"/>
    <Float64 name="kv_s" valueReference="17" description="Sliding mode derivative gain k_v (&gt; 0); the surface is s = (k_p/k_v) e + de/dt" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.1" min="0.0"/>
    <Float64 name="gamma0" valueReference="18" description="Sliding mode switching gain gamma0" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" start="0.05" min="0.0"/>
    <Float64 name="gamma1" valueReference="19" description="Sliding mode switching gain gamma1 on ||x||_1 (N.m per unit of |e| + |de/dt|)" causality="parameter" variability="tunable" initial="exact" start="0.0" min="0.0"/>
    <Float64 name="gamma2" valueReference="20" description="Sliding mode switching gain gamma2 on ||x||_1^2" causality="parameter" variability="tunable" initial="exact" start="0.0" min="0.0"/>
    <Float64 name="phi" valueReference="21" description="Boundary layer: sat(s/phi) replaces sgn(s); 0 is the pure switching law" causality="parameter" variability="tunable" initial="exact" declaredType="AngularVelocity" unit="rad/s" start="0.0" min="0.0"/>
    <Float64 name="K2" valueReference="22" description="Fast-mode damping of the joint deflection rate, -K2 (omega_m - omega_l)" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.1" min="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="0 1 2 3 4" dependenciesKind="dependent dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>
