<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexibleJointNdcController" guid="{a755a27c-b75e-055d-831b-5f2a1b05741a}" description="Sampled-data nonlinear damping controller (PI + nonlinear motor-velocity feedback) for a flexible-joint arm" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointNdcController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <SimpleType name="IntegralGain">
      <Real quantity="IntegralGain" unit="N.m/(rad.s)"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    </SimpleType>
    <SimpleType name="InverseSquaredAngle">
      <Real quantity="InverseSquaredAngle" unit="1/rad2"/>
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
    <ScalarVariable name="omega_ref" valueReference="1" description="Not used by this law (kept so that the controller FMUs are interchangeable)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="theta_l" valueReference="2" description="Measured link angle" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="omega_l" valueReference="3" description="Not used by this law (kept so that the controller FMUs are interchangeable)" causality="input" variability="continuous">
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
    <ScalarVariable name="tau_max" valueReference="6" description="Symmetric torque limit |tau_m| &lt;= tau_max, with anti-windup (conditional integration); 0 means no limit" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Torque" unit="N.m" start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="Kp" valueReference="7" description="NDC proportional gain K_p" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="11.237"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="Ki" valueReference="8" description="NDC integral gain K_i" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="IntegralGain" unit="N.m/(rad.s)" start="5.503"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="Kd" valueReference="9" description="NDC linear motor-velocity damping K_d" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="-0.436"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="Kn" valueReference="10" description="NDC nonlinear damping gain K_n, scaled by Gamma(e) = 1 + tanh(-beta e^2)" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.467"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="beta" valueReference="11" description="NDC shape beta of Gamma(e); beta &lt; 0 raises the damping with |e|" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="InverseSquaredAngle" unit="1/rad2" start="-50.553"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="1 3 5" dependenciesKind="dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
