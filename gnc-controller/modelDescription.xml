<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="GncController" guid="{15ba1e3c-8218-50c9-1b68-e01d14d6ae9e}" description="Example GN&amp;C flight software: LVLH-hold attitude controller (quaternion-feedback PD with rate damping, gyroscopic feed-forward, actuator saturation) for SixDof.fmu" version="0.1.0" generationTool="gnc-controller 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="GncController" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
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
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi2Error, with the reason"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard"/>
    <Category name="logAll" description="Everything, including a trace of the calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="7200" stepSize="1"/>
  <ModelVariables>
    <ScalarVariable name="kp_Nm_rad" valueReference="1" description="Attitude gain: torque per rad of 2·(vector part of the LVLH-to-body error quaternion)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/rad" start="10000"/>
    </ScalarVariable>
    <ScalarVariable name="kd_Nms_rad" valueReference="2" description="Rate gain: torque per rad/s of body rate relative to LVLH" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m.s/rad" start="2000000"/>
    </ScalarVariable>
    <ScalarVariable name="torqueLimit_Nm" valueReference="3" description="Actuator limit: each torque axis is clamped to +-torqueLimit_Nm when saturate is true" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" start="2000"/>
    </ScalarVariable>
    <ScalarVariable name="saturate" valueReference="4" description="Clamp each torque axis to +-torqueLimit_Nm" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="feedForward" valueReference="5" description="Add the feed-forward w x (J w) + J dw_ref/dt: gyroscopic torque and LVLH-rate change (needs the vehicle inertia parameters)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_XX" valueReference="10" description="Vehicle inertia about the CoM, body axes, for the feed-forward (default: the NESC station)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="102000000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_YY" valueReference="11" description="Vehicle inertia about the CoM, body axes, for the feed-forward (default: the NESC station)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="91000000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_ZZ" valueReference="12" description="Vehicle inertia about the CoM, body axes, for the feed-forward (default: the NESC station)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="164000000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_XY" valueReference="13" description="Vehicle inertia about the CoM, body axes, for the feed-forward (default: the NESC station)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="-6960000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_XZ" valueReference="14" description="Vehicle inertia about the CoM, body axes, for the feed-forward (default: the NESC station)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="-5480000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_YZ" valueReference="15" description="Vehicle inertia about the CoM, body axes, for the feed-forward (default: the NESC station)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="590000"/>
    </ScalarVariable>
    <ScalarVariable name="q_eiToBody_s" valueReference="100" description="Attitude quaternion J2000 to body, scalar (the dynamics output of the same name)" causality="input" variability="continuous">
      <Real unit="1" start="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_eiToBody_x" valueReference="101" description="Attitude quaternion J2000 to body, x (the dynamics output of the same name)" causality="input" variability="continuous">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_eiToBody_y" valueReference="102" description="Attitude quaternion J2000 to body, y (the dynamics output of the same name)" causality="input" variability="continuous">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="q_eiToBody_z" valueReference="103" description="Attitude quaternion J2000 to body, z (the dynamics output of the same name)" causality="input" variability="continuous">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularVelocityWrtEi_rad_s_Roll" valueReference="104" description="Body angular velocity wrt J2000, body X (the dynamics output of the same name)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularVelocityWrtEi_rad_s_Pitch" valueReference="105" description="Body angular velocity wrt J2000, body Y (the dynamics output of the same name)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularVelocityWrtEi_rad_s_Yaw" valueReference="106" description="Body angular velocity wrt J2000, body Z (the dynamics output of the same name)" causality="input" variability="continuous">
      <Real unit="rad/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="eiPosition_m_X" valueReference="107" description="CoM position, J2000, X (for the LVLH target)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="eiPosition_m_Y" valueReference="108" description="CoM position, J2000, Y (for the LVLH target)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="eiPosition_m_Z" valueReference="109" description="CoM position, J2000, Z (for the LVLH target)" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="eiVelocity_m_s_X" valueReference="110" description="CoM velocity, J2000, X (for the LVLH target)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="eiVelocity_m_s_Y" valueReference="111" description="CoM velocity, J2000, Y (for the LVLH target)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="eiVelocity_m_s_Z" valueReference="112" description="CoM velocity, J2000, Z (for the LVLH target)" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torqueBody_Nm_X" valueReference="1000" description="Commanded body torque, X (connect to the dynamics input of the same name)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="torqueBody_Nm_Y" valueReference="1001" description="Commanded body torque, Y (connect to the dynamics input of the same name)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="torqueBody_Nm_Z" valueReference="1002" description="Commanded body torque, Z (connect to the dynamics input of the same name)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N.m"/>
    </ScalarVariable>
    <ScalarVariable name="pointingError_deg" valueReference="1003" description="Angle between the body axes and LVLH" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg"/>
    </ScalarVariable>
    <ScalarVariable name="rateErrorBody_rad_s_X" valueReference="1004" description="Body angular velocity relative to LVLH, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rateErrorBody_rad_s_Y" valueReference="1005" description="Body angular velocity relative to LVLH, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="rateErrorBody_rad_s_Z" valueReference="1006" description="Body angular velocity relative to LVLH, body axes" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="saturated" valueReference="1007" description="Whether a torque axis is clamped at the limit" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
    <ScalarVariable name="measurementsValid" valueReference="1008" description="Whether the inputs define a command (unit quaternion; position and velocity finite, non-zero, not parallel). When false the torque is 0, pointingError_deg and rateErrorBody_* are NaN and fmi2DoStep returns fmi2Warning saying why" causality="output" variability="discrete" initial="calculated">
      <Boolean/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
      <Unknown index="28"/>
      <Unknown index="29"/>
      <Unknown index="30"/>
      <Unknown index="31"/>
      <Unknown index="32"/>
      <Unknown index="33"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
