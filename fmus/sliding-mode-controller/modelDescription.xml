<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexibleJointSlidingModeController" guid="{dad2bf48-fd01-c93d-1fc1-d34be53bbb1c}" description="Sampled-data sliding-mode (variable-structure) controller with fast-mode damping for a flexible-joint arm" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointSlidingModeController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </SimpleType>
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="RotationalSpringConstant">
      <Real quantity="RotationalSpringConstant" unit="N.m/rad"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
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
    <ScalarVariable name="theta_ref" valueReference="0" description="Position reference r" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="omega_ref" valueReference="1" description="Reference velocity r&apos;" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="theta_l" valueReference="2" description="Measured link angle" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="omega_l" valueReference="3" description="Measured link angular velocity" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="omega_m" valueReference="4" description="Measured motor angular velocity" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="tau_m" valueReference="5" description="Motor torque command, from the inputs at this communication point" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="tau_max" valueReference="6" description="Symmetric torque limit |tau_m| &lt;= tau_max; 0 means no limit" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Torque" unit="N.m" start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="kp_s" valueReference="16" description="Sliding mode proportional gain k_p" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="2.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="kv_s" valueReference="17" description="Sliding mode derivative gain k_v (&gt; 0); the surface is s = (k_p/k_v) e + de/dt" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.1" min="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="gamma0" valueReference="18" description="Sliding mode switching gain gamma0" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Torque" unit="N.m" start="0.05" min="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="gamma1" valueReference="19" description="Sliding mode switching gain gamma1 on ||x||_1 (N.m per unit of |e| + |de/dt|)" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="gamma2" valueReference="20" description="Sliding mode switching gain gamma2 on ||x||_1^2" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="phi" valueReference="21" description="Boundary layer: sat(s/phi) replaces sgn(s); 0 is the pure switching law" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="K2" valueReference="22" description="Fast-mode damping of the joint deflection rate, -K2 (omega_m - omega_l)" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.1" min="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="1 2 3 4 5" dependenciesKind="dependent dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
