<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexibleJointPpiController" guid="{61a08689-7e61-4b1d-12b6-53275c08d231}" description="Sampled-data cascaded P-PI position controller (inner PI loop on the motor velocity) for a flexible-joint arm" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointPpiController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
    <Unit name="N.m.s/rad">
      <BaseUnit kg="1" m="2" s="-1" rad="-1"/>
    </Unit>
    <Unit name="N.m/rad">
      <BaseUnit kg="1" m="2" s="-2" rad="-1"/>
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
    <SimpleType name="PositionLoopGain">
      <Real quantity="PositionLoopGain" unit="1/s"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    </SimpleType>
    <SimpleType name="RotationalSpringConstant">
      <Real quantity="RotationalSpringConstant" unit="N.m/rad"/>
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
    <ScalarVariable name="omega_ref" valueReference="1" description="Reference velocity r&apos; (velocity feedforward k_vff)" causality="input" variability="continuous">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="theta_l" valueReference="2" description="Measured link angle" causality="input" variability="continuous">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="omega_l" valueReference="3" description="Not used by this law: the inner loop closes on omega_m (kept so that the controller FMUs are interchangeable)" causality="input" variability="continuous">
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
    <ScalarVariable name="kpp" valueReference="12" description="P-PI position-loop gain k_pp" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="PositionLoopGain" unit="1/s" start="33.453"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="kvp" valueReference="13" description="P-PI velocity-loop proportional gain k_vp" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.183"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="kvi" valueReference="14" description="P-PI velocity-loop integral gain k_vi" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="0.432"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="kvff" valueReference="15" description="P-PI velocity feedforward gain k_vff on omega_ref" causality="parameter" variability="tunable" initial="exact">
      <Real start="0.0"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="6" dependencies="1 2 3 5" dependenciesKind="dependent dependent dependent dependent"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="6"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
