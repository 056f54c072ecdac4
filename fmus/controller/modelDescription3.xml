<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="3.0" modelName="FlexibleJointController" instantiationToken="{9e3ee851-0748-5374-2d54-bc1a19786899}" description="Sampled-data position controller for a flexible-joint arm: nonlinear damping (PI + nonlinear motor-velocity feedback), cascaded P-PI, or sliding mode" generationTool="fmu-framework 0.1.0 (Rust)" version="0.1.0" variableNamingConvention="flat">
  <CoSimulation modelIdentifier="FlexibleJointController" needsExecutionTool="false" canBeInstantiatedOnlyOncePerProcess="false" canGetAndSetFMUState="true" canSerializeFMUState="true" providesDirectionalDerivatives="false" providesAdjointDerivatives="false" canHandleVariableCommunicationStepSize="true" maxOutputDerivativeOrder="0" providesIntermediateUpdate="false" mightReturnEarlyFromDoStep="false" canReturnEarlyAfterIntermediateUpdate="false" hasEventMode="false"/>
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
    <Unit name="1/s">
      <BaseUnit s="-1"/>
    </Unit>
  </UnitDefinitions>
  <TypeDefinitions>
    <Float64Type name="Angle" quantity="Angle" unit="rad" displayUnit="deg"/>
    <Float64Type name="AngularVelocity" quantity="AngularVelocity" unit="rad/s" displayUnit="rpm"/>
    <Float64Type name="Torque" quantity="Torque" unit="N.m"/>
    <Float64Type name="RotationalSpringConstant" quantity="RotationalSpringConstant" unit="N.m/rad"/>
    <Float64Type name="IntegralGain" quantity="IntegralGain" unit="N.m/(rad.s)"/>
    <Float64Type name="RotationalDampingConstant" quantity="RotationalDampingConstant" unit="N.m.s/rad"/>
    <Float64Type name="InverseSquaredAngle" quantity="InverseSquaredAngle" unit="1/rad2"/>
    <Float64Type name="PositionLoopGain" quantity="PositionLoopGain" unit="1/s"/>
    <EnumerationType name="ControllerMode">
      <Item name="NonlinearDamping" value="1" description="PI with nonlinear motor-velocity damping (paper 1, eqs. 4-6)"/>
      <Item name="CascadePPI" value="2" description="Cascaded P position loop and PI velocity loop (paper 1, Fig. 4)"/>
      <Item name="SlidingMode" value="3" description="Variable-structure control with fast-mode damping (paper 2, eqs. 3-8)"/>
    </EnumerationType>
    <EnumerationType name="VelocityFeedback">
      <Item name="Motor" value="1" description="Motor-side encoder (semi-closed inner loop)"/>
      <Item name="Link" value="2" description="Link-side encoder"/>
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
    <Float64 name="time" valueReference="25" description="Simulation time" causality="independent" variability="continuous"/>
    <Float64 name="theta_ref" valueReference="0" description="Position reference r" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_ref" valueReference="1" description="Reference velocity r&apos; (P-PI feedforward, sliding mode)" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="theta_l" valueReference="2" description="Measured link angle" causality="input" variability="continuous" declaredType="Angle" unit="rad" start="0.0"/>
    <Float64 name="omega_l" valueReference="3" description="Measured link angular velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="omega_m" valueReference="4" description="Measured motor angular velocity" causality="input" variability="continuous" declaredType="AngularVelocity" unit="rad/s" start="0.0"/>
    <Float64 name="tau_m" valueReference="5" description="Motor torque command, from the inputs at this communication point" causality="output" variability="continuous" initial="calculated" declaredType="Torque" unit="N.m"/>
    <Enumeration name="mode" valueReference="23" description="Control law" causality="parameter" variability="fixed" initial="exact" declaredType="ControllerMode" start="1"/>
    <Float64 name="tau_max" valueReference="6" description="Symmetric torque limit |tau_m| &lt;= tau_max, with anti-windup (conditional integration); 0 means no limit" causality="parameter" variability="tunable" initial="exact" declaredType="Torque" unit="N.m" start="0.0" min="0.0"/>
    <Float64 name="Kp" valueReference="7" description="NDC proportional gain K_p" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="11.237"/>
    <Float64 name="Ki" valueReference="8" description="NDC integral gain K_i" causality="parameter" variability="tunable" initial="exact" declaredType="IntegralGain" unit="N.m/(rad.s)" start="5.503"/>
    <Float64 name="Kd" valueReference="9" description="NDC linear motor-velocity damping K_d" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="-0.436"/>
    <Float64 name="Kn" valueReference="10" description="NDC nonlinear damping gain K_n, scaled by Gamma(e) = 1 + tanh(-beta e^2)" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.467"/>
    <Float64 name="beta" valueReference="11" description="NDC shape beta of Gamma(e); beta &lt; 0 raises the damping with |e|" causality="parameter" variability="tunable" initial="exact" declaredType="InverseSquaredAngle" unit="1/rad2" start="-50.553"/>
    <Float64 name="kpp" valueReference="12" description="P-PI position-loop gain k_pp" causality="parameter" variability="tunable" initial="exact" declaredType="PositionLoopGain" unit="1/s" start="33.453"/>
    <Float64 name="kvp" valueReference="13" description="P-PI velocity-loop proportional gain k_vp" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalDampingConstant" unit="N.m.s/rad" start="0.183"/>
    <Float64 name="kvi" valueReference="14" description="P-PI velocity-loop integral gain k_vi" causality="parameter" variability="tunable" initial="exact" declaredType="RotationalSpringConstant" unit="N.m/rad" start="0.432"/>
    <Float64 name="kvff" valueReference="15" description="P-PI velocity feedforward gain k_vff on omega_ref" causality="parameter" variability="tunable" initial="exact" start="0.0"/>
    <Enumeration name="velocity_feedback" valueReference="24" description="Velocity of the P-PI inner loop" causality="parameter" variability="fixed" initial="exact" declaredType="VelocityFeedback" start="1"/>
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
