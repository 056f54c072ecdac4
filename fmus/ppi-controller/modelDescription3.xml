<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleJointPpiController" instantiationToken="{ca878936-ae04-c0d7-78cc-be06f82f839b}" description="Sampled-data cascaded P-PI position controller (inner PI loop on the motor velocity) for a flexible-joint arm" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointPpiController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m"/>
    <Float64Type name="PositionLoopGain" quantity="PositionLoopGain" unit="1/s"/>
    <Float64Type name="RotationalDampingConstant" quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad"/>
  </TypeDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Errors: misuse of the FMI API, invalid values, failed steps (always logged)"/>
    <Category name="logStatusWarning" description="Warnings"/>
    <Category name="logCalls" description="Every FMI function call with its scalar arguments"/>
    <Category name="logAll" description="All of the categories above"/>
  </LogCategories>
  <DefaultExperiment startTime="0.0" stopTime="2.0" tolerance="1e-10" stepSize="0.001"/>
  <ModelVariables>
    <Float64 name="time" valueReference="16" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="theta_ref" valueReference="0" description="Position reference r" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_ref" valueReference="1" description="Reference velocity r&apos; (velocity feedforward k_vff)" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="theta_l" valueReference="2" description="Measured link angle" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_l" valueReference="3" description="Not used by this law: the inner loop closes on omega_m (kept so that the controller FMUs are interchangeable)" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="omega_m" valueReference="4" description="Measured motor angular velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="tau_m" valueReference="5" description="Motor torque command, from the inputs at this communication point" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="tau_max" valueReference="6" description="Symmetric torque limit |tau_m| &lt;= tau_max, with anti-windup (conditional integration); 0 means no limit" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" start="0.0" min="0.0"/>
    <Float64 name="kpp" valueReference="12" description="P-PI position-loop gain k_pp" causality="parameter" variability="tunable" initial="exact" declaredType="PositionLoopGain" unit="1/s" start="33.453"/>
    <Float64 name="kvp" valueReference="13" description="P-PI velocity-loop proportional gain k_vp" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.183"/>
    <Float64 name="kvi" valueReference="14" description="P-PI velocity-loop integral gain k_vi" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="0.432"/>
    <Float64 name="kvff" valueReference="15" description="P-PI velocity feedforward gain k_vff on omega_ref" causality="parameter" variability="tunable" initial="exact" start="0.0"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="5" dependencies="0 1 2 4" dependenciesKind="dependent dependent dependent dependent"/>
    <InitialUnknown valueReference="5"/>
  </ModelStructure>
</fmiModelDescription>
