<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleJointPlant" instantiationToken="{f86da2a4-f305-f597-ed1f-462783c42615}" description="Single-link robot arm with a flexible joint: two-mass model (motor and link inertia, shaft stiffness and damping, gravity, load torque)" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <ModelExchange modelIdentifier="FlexibleJointPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" needsCompletedIntegratorStep="false"/>
  <CoSimulation modelIdentifier="FlexibleJointPlant" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="true" providesAdjointDerivatives="true" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
    <Float64Type name="Inertia" quantity="Inertia" unit="kg.m2"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad"/>
    <Float64Type name="RotationalDampingConstant" quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    <Float64Type name="Mass" quantity="Mass" unit="kg"/>
    <Float64Type name="Length" quantity="Length" unit="m"/>
    <Float64Type name="Acceleration" quantity="Acceleration" unit="m/s2"/>
    <Float64Type name="AngularAcceleration" quantity="AngularAcceleration" unit="rad/s2"/>
    <EnumerationType name="Stepping">
      <Item name="ExactWhenLinear" value="1" description="Exact steps (matrix exponential) while the plant is linear (m_link = 0), DOP853 with gravity"/>
      <Item name="Dop853" value="2" description="DOP853 at the experiment&apos;s tolerance always"/>
    </EnumerationType>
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
    <Float64 name="tau_m" valueReference="0" description="Motor torque" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Float64 name="tau_l" valueReference="1" description="External load torque on the link (opposes positive link motion)" causality="input" variability="continuous" declaredType="Torque" unit="N.m" start="0.0"/>
    <Float64 name="theta_l" valueReference="2" description="Link angle" causality="output" variability="continuous" initial="calculated" declaredType="Angle" unit="rad"/>
    <Float64 name="omega_l" valueReference="3" description="Link angular velocity" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="theta_m" valueReference="4" description="Motor angle" causality="output" variability="continuous" initial="calculated" declaredType="Angle" unit="rad"/>
    <Float64 name="omega_m" valueReference="5" description="Motor angular velocity" causality="output" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s"/>
    <Float64 name="tau_s" valueReference="6" description="Shaft torque K(theta_m - theta_l) + C(omega_m - omega_l)" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Float64 name="J_m" valueReference="7" description="Motor-side inertia (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.00143" min="0.0"/>
    <Float64 name="J_l" valueReference="8" description="Link-side inertia (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="Inertia" unit="kg.m2" start="0.00173" min="0.0"/>
    <Float64 name="K" valueReference="9" description="Shaft stiffness (&gt; 0)" causality="parameter" variability="fixed" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="10.658" min="0.0"/>
    <Float64 name="C" valueReference="10" description="Shaft damping" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.0" min="0.0"/>
    <Float64 name="m_link" valueReference="11" description="Link mass for the gravity torque m g (d/2) sin(theta_l); 0 is a horizontal arm" causality="parameter" variability="tunable" initial="exact" declaredType="Mass" unit="kg" start="0.0" min="0.0"/>
    <Float64 name="d_link" valueReference="12" description="Link length (centre of mass at d/2)" causality="parameter" variability="fixed" initial="exact" declaredType="Length" unit="m" start="0.5" min="0.0"/>
    <Float64 name="g" valueReference="13" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact" declaredType="Acceleration" unit="m/s2" start="9.81"/>
    <Float64 name="theta_l_start" valueReference="14" description="Initial link angle" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_l_start" valueReference="15" description="Initial link angular velocity" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="theta_m_start" valueReference="16" description="Initial motor angle" causality="parameter" variability="fixed" initial="exact" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_m_start" valueReference="17" description="Initial motor angular velocity" causality="parameter" variability="fixed" initial="exact" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="der(theta_l)" valueReference="18" description="Time derivative of theta_l (= omega_l)" causality="local" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s" derivative="2"/>
    <Float64 name="der(omega_l)" valueReference="19" description="Time derivative of omega_l: link acceleration" causality="local" variability="continuous" initial="calculated" declaredType="AngularAcceleration" unit="rad/s2" derivative="3"/>
    <Float64 name="der(theta_m)" valueReference="20" description="Time derivative of theta_m (= omega_m)" causality="local" variability="continuous" initial="calculated" declaredType="AngularVelocity" unit="rad/s" derivative="4"/>
    <Float64 name="der(omega_m)" valueReference="21" description="Time derivative of omega_m: motor acceleration" causality="local" variability="continuous" initial="calculated" declaredType="AngularAcceleration" unit="rad/s2" derivative="5"/>
    <Enumeration name="stepping" valueReference="22" description="How Co-Simulation steps the plant: exactly while it is linear, or DOP853 always" causality="parameter" variability="fixed" initial="exact" declaredType="Stepping" start="1"/>
  </ModelVariables>
  <ModelStructure>
    <Output valueReference="2" dependencies="2" dependenciesKind="constant"/>
    <Output valueReference="3" dependencies="3" dependenciesKind="constant"/>
    <Output valueReference="4" dependencies="4" dependenciesKind="constant"/>
    <Output valueReference="5" dependencies="5" dependenciesKind="constant"/>
    <Output valueReference="6" dependencies="2 3 4 5" dependenciesKind="fixed tunable fixed tunable"/>
    <ContinuousStateDerivative valueReference="18" dependencies="3" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="19" dependencies="1 2 3 4 5" dependenciesKind="fixed dependent tunable fixed tunable"/>
    <ContinuousStateDerivative valueReference="20" dependencies="5" dependenciesKind="constant"/>
    <ContinuousStateDerivative valueReference="21" dependencies="0 2 3 4 5" dependenciesKind="fixed fixed tunable fixed tunable"/>
    <InitialUnknown valueReference="2"/>
    <InitialUnknown valueReference="3"/>
    <InitialUnknown valueReference="4"/>
    <InitialUnknown valueReference="5"/>
    <InitialUnknown valueReference="6"/>
    <InitialUnknown valueReference="18"/>
    <InitialUnknown valueReference="19"/>
    <InitialUnknown valueReference="20"/>
    <InitialUnknown valueReference="21"/>
  </ModelStructure>
</fmiModelDescription>
