<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="FlexibleJointPlant" guid="{da7ae5ec-010e-c8e4-4894-a898ec5b59a2}" description="Single-link robot arm with a flexible joint: two-mass model (motor and link inertia, shaft stiffness and damping, gravity, load torque)" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <ModelExchange modelIdentifier="FlexibleJointPlant" needsExecutionTool="false" completedIntegratorStepNotNeeded="true" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
  <CoSimulation modelIdentifier="FlexibleJointPlant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="true"/>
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
    <SimpleType name="Torque">
      <Real quantity="Torque" unit="N.m"/>
    </SimpleType>
    <SimpleType name="Angle">
      <Real quantity="Angle" unit="rad" displayUnit="deg"/>
    </SimpleType>
    <SimpleType name="AngularVelocity">
      <Real quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    </SimpleType>
    <SimpleType name="Inertia">
      <Real quantity="Inertia" unit="kg.m2"/>
    </SimpleType>
    <SimpleType name="RotationalSpringConstant">
      <Real quantity="RotationalSpringConstant" unit="N.m/rad"/>
    </SimpleType>
    <SimpleType name="RotationalDampingConstant">
      <Real quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    </SimpleType>
    <SimpleType name="Mass">
      <Real quantity="Mass" unit="kg"/>
    </SimpleType>
    <SimpleType name="Length">
      <Real quantity="Length" unit="m"/>
    </SimpleType>
    <SimpleType name="Acceleration">
      <Real quantity="Acceleration" unit="m/s2"/>
    </SimpleType>
    <SimpleType name="AngularAcceleration">
      <Real quantity="AngularAcceleration" unit="rad/s2"/>
    </SimpleType>
    <SimpleType name="Stepping">
      <Enumeration>
        <Item name="ExactWhenLinear" value="1" description="Exact steps (matrix exponential) while the plant is linear (m_link = 0), DOP853 with gravity"/>
        <Item name="Dop853" value="2" description="DOP853 at the experiment&apos;s tolerance always"/>
      </Enumeration>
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
    <ScalarVariable name="tau_m" valueReference="0" description="Motor torque" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="tau_l" valueReference="1" description="External load torque on the link (opposes positive link motion)" causality="input" variability="continuous">
      <Real declaredType="Torque" unit="N.m" start="0.0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="theta_l" valueReference="2" description="Link angle" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="omega_l" valueReference="3" description="Link angular velocity" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="theta_m" valueReference="4" description="Motor angle" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Angle" unit="rad"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="omega_m" valueReference="5" description="Motor angular velocity" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="tau_s" valueReference="6" description="Shaft torque K(theta_m - theta_l) + C(omega_m - omega_l)" causality="output" variability="continuous" initial="calculated">
      <Real declaredType="Torque" unit="N.m"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="J_m" valueReference="7" description="Motor-side inertia (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" unit="kg.m2" start="0.00143" min="0.0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="J_l" valueReference="8" description="Link-side inertia (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Inertia" unit="kg.m2" start="0.00173" min="0.0"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="K" valueReference="9" description="Shaft stiffness (&gt; 0)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="RotationalSpringConstant" unit="N.m/rad" start="10.658" min="0.0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="C" valueReference="10" description="Shaft damping" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="m_link" valueReference="11" description="Link mass for the gravity torque m g (d/2) sin(theta_l); 0 is a horizontal arm" causality="parameter" variability="tunable" initial="exact">
      <Real declaredType="Mass" unit="kg" start="0.0" min="0.0"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="d_link" valueReference="12" description="Link length (centre of mass at d/2)" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Length" unit="m" start="0.5" min="0.0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="g" valueReference="13" description="Gravitational acceleration" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Acceleration" unit="m/s2" start="9.81"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="theta_l_start" valueReference="14" description="Initial link angle" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="omega_l_start" valueReference="15" description="Initial link angular velocity" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="theta_m_start" valueReference="16" description="Initial motor angle" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="Angle" unit="rad" start="0.0"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="omega_m_start" valueReference="17" description="Initial motor angular velocity" causality="parameter" variability="fixed" initial="exact">
      <Real declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="der(theta_l)" valueReference="18" description="Time derivative of theta_l (= omega_l)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" derivative="3"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="der(omega_l)" valueReference="19" description="Time derivative of omega_l: link acceleration" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="4"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="der(theta_m)" valueReference="20" description="Time derivative of theta_m (= omega_m)" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularVelocity" unit="rad/s" derivative="5"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="der(omega_m)" valueReference="21" description="Time derivative of omega_m: motor acceleration" causality="local" variability="continuous" initial="calculated">
      <Real declaredType="AngularAcceleration" unit="rad/s2" derivative="6"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="stepping" valueReference="22" description="How Co-Simulation steps the plant: exactly while it is linear, or DOP853 always" causality="parameter" variability="fixed" initial="exact">
      <Enumeration declaredType="Stepping" start="1"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="3" dependencies="3" dependenciesKind="constant"/>
      <Unknown index="4" dependencies="4" dependenciesKind="constant"/>
      <Unknown index="5" dependencies="5" dependenciesKind="constant"/>
      <Unknown index="6" dependencies="6" dependenciesKind="constant"/>
      <Unknown index="7" dependencies="3 4 5 6" dependenciesKind="fixed tunable fixed tunable"/>
    </Outputs>
    <Derivatives>
      <Unknown index="19" dependencies="4" dependenciesKind="constant"/>
      <Unknown index="20" dependencies="2 3 4 5 6" dependenciesKind="fixed dependent tunable fixed tunable"/>
      <Unknown index="21" dependencies="6" dependenciesKind="constant"/>
      <Unknown index="22" dependencies="1 3 4 5 6" dependenciesKind="fixed fixed tunable fixed tunable"/>
    </Derivatives>
    <InitialUnknowns>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
