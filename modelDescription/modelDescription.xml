<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="SixDof" guid="{2d0106b3-493c-dc09-d9b0-60c88b592cbe}" description="Verified 6-DOF spacecraft dynamics of the NESC orbital check cases" version="0.1.0" generationTool="sixdof 0.1.0" variableNamingConvention="flat" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="SixDof" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="true" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="1">
      <BaseUnit/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
    </Unit>
    <Unit name="m2">
      <BaseUnit m="2"/>
    </Unit>
    <Unit name="m/s2">
      <BaseUnit m="1" s="-2"/>
    </Unit>
    <Unit name="kg">
      <BaseUnit kg="1"/>
    </Unit>
    <Unit name="kg/m3">
      <BaseUnit kg="1" m="-3"/>
    </Unit>
    <Unit name="kg.m2">
      <BaseUnit kg="1" m="2"/>
    </Unit>
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
    </Unit>
    <Unit name="K">
      <BaseUnit K="1"/>
    </Unit>
    <Unit name="rad">
      <BaseUnit rad="1"/>
    </Unit>
    <Unit name="rad/s">
      <BaseUnit s="-1" rad="1"/>
    </Unit>
    <Unit name="deg">
      <BaseUnit rad="1" factor="0.017453292519943295"/>
    </Unit>
    <Unit name="deg/s">
      <BaseUnit s="-1" rad="1" factor="0.017453292519943295"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logStatusError" description="Calls that return fmi2Error, with the reason"/>
    <Category name="logStatusWarning" description="Calls that return fmi2Warning"/>
    <Category name="logStatusDiscard" description="Calls that return fmi2Discard"/>
    <Category name="logAll" description="Everything, including a trace of the calls"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="28800" stepSize="60"/>
  <ModelVariables>
    <ScalarVariable name="case" valueReference="1" description="Embedded NESC case id (e.g. 2, 3B, 9D); ignored when scenarioFile is set" causality="parameter" variability="fixed" initial="exact">
      <String start="2"/>
    </ScalarVariable>
    <ScalarVariable name="scenarioFile" valueReference="2" description="Path of a scenario TOML file; overrides case when non-empty" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="gravityField" valueReference="3" description="ICGEM gravity-field file of the spherical harmonics: a name in the FMU's resources (earth_GGM05C.gfc, the reference's; earth_GEMT1.gfc, the originating paper's; earth_EGM2008_120.gfc) or an absolute path (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <String start="earth_GGM05C.gfc"/>
    </ScalarVariable>
    <ScalarVariable name="ephemerisKernels" valueReference="4" description="SPICE kernels for the Sun and Moon (SPK, binary PCK, or a meta-kernel), separated by commas or semicolons, relative names in the FMU resources; replaces the scenario's third_body.kernels when non-empty" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <ScalarVariable name="initialPositionEi_m_X" valueReference="10" description="Initial CoM position, J2000, X (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-4292653.41"/>
    </ScalarVariable>
    <ScalarVariable name="initialPositionEi_m_Y" valueReference="11" description="Initial CoM position, J2000, Y (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="955168.47"/>
    </ScalarVariable>
    <ScalarVariable name="initialPositionEi_m_Z" valueReference="12" description="Initial CoM position, J2000, Z (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="5139356.57"/>
    </ScalarVariable>
    <ScalarVariable name="initialVelocityEi_m_s_X" valueReference="13" description="Initial CoM velocity, J2000, X (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="109.649663"/>
    </ScalarVariable>
    <ScalarVariable name="initialVelocityEi_m_s_Y" valueReference="14" description="Initial CoM velocity, J2000, Y (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="-7527.72649"/>
    </ScalarVariable>
    <ScalarVariable name="initialVelocityEi_m_s_Z" valueReference="15" description="Initial CoM velocity, J2000, Z (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" start="1484.521489"/>
    </ScalarVariable>
    <ScalarVariable name="initialEulerLvlh_deg_Roll" valueReference="16" description="Initial roll relative to LVLH (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initialEulerLvlh_deg_Pitch" valueReference="17" description="Initial pitch relative to LVLH (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" start="-11.6"/>
    </ScalarVariable>
    <ScalarVariable name="initialEulerLvlh_deg_Yaw" valueReference="18" description="Initial yaw relative to LVLH (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="mass_kg" valueReference="20" description="Vehicle mass (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg" start="400000"/>
    </ScalarVariable>
    <ScalarVariable name="cmStructural_m_X" valueReference="21" description="Centre of mass in the structural frame, X (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-3"/>
    </ScalarVariable>
    <ScalarVariable name="cmStructural_m_Y" valueReference="22" description="Centre of mass in the structural frame, Y (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="-1.5"/>
    </ScalarVariable>
    <ScalarVariable name="cmStructural_m_Z" valueReference="23" description="Centre of mass in the structural frame, Z (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" start="4"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_XX" valueReference="24" description="Inertia about the CoM, structural axes, XX (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="102000000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_YY" valueReference="25" description="Inertia about the CoM, structural axes, YY (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="91000000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_ZZ" valueReference="26" description="Inertia about the CoM, structural axes, ZZ (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="164000000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_XY" valueReference="27" description="Inertia about the CoM, structural axes, XY = YX (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="-6960000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_XZ" valueReference="28" description="Inertia about the CoM, structural axes, XZ = ZX (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="-5480000"/>
    </ScalarVariable>
    <ScalarVariable name="inertia_kg_m2_YZ" valueReference="29" description="Inertia about the CoM, structural axes, YZ = ZY (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="kg.m2" start="590000"/>
    </ScalarVariable>
    <ScalarVariable name="integrationStep_s" valueReference="30" description="Integration step (RK4) or maximum step (adaptive). RK4: a doStep that is a multiple of it takes that many steps; any other doStep of at least one step takes full steps and a final partial step landing on the communication point (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0.03125"/>
    </ScalarVariable>
    <ScalarVariable name="gravityDegree" valueReference="40" description="Spherical-harmonic degree of the Earth's gravity field; 0 = point mass (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravityOrder" valueReference="41" description="Spherical-harmonic order of the Earth's gravity field (&lt;= degree) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravityGradientDegree" valueReference="42" description="Degree of the non-spherical terms in the gravity-gradient torque's tensor (&lt;= gravityDegree; 0 = central field only, the reference's default) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravityGradientOrder" valueReference="43" description="Order of the non-spherical terms in the gravity-gradient torque's tensor (&lt;= gravityGradientDegree, &lt;= gravityOrder) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Integer start="0"/>
    </ScalarVariable>
    <ScalarVariable name="gravityGradientTorque" valueReference="50" description="Gravity-gradient torque on the vehicle (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="sunGravity" valueReference="51" description="Third-body gravity of the Sun (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="moonGravity" valueReference="52" description="Third-body gravity of the Moon (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="drag" valueReference="53" description="Aerodynamic drag (needs the scenario's atmosphere) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <ScalarVariable name="dragCoefficient" valueReference="31" description="Drag coefficient Cd (needs drag on) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="dragArea_m2" valueReference="32" description="Drag reference area (needs drag on) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m2" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="metF107" valueReference="33" description="MET atmosphere: solar flux F10.7, solar flux units (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="128.8"/>
    </ScalarVariable>
    <ScalarVariable name="metF107Avg" valueReference="34" description="MET atmosphere: 81-day mean of F10.7, solar flux units (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="128.8"/>
    </ScalarVariable>
    <ScalarVariable name="metAp" valueReference="35" description="MET atmosphere: geomagnetic index Ap (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="15.7"/>
    </ScalarVariable>
    <ScalarVariable name="initialQuaternionEiToBody_W" valueReference="60" description="Initial attitude quaternion J2000 to body (Hamilton, scalar first), W; replaces the Euler attitude when set (set all four: a unit quaternion) and makes the initial rate the body rate w.r.t. inertial (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.23681063652375572"/>
    </ScalarVariable>
    <ScalarVariable name="initialQuaternionEiToBody_X" valueReference="61" description="Initial attitude quaternion J2000 to body (Hamilton, scalar first), X; replaces the Euler attitude when set (set all four: a unit quaternion) and makes the initial rate the body rate w.r.t. inertial (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="-0.7173117043670278"/>
    </ScalarVariable>
    <ScalarVariable name="initialQuaternionEiToBody_Y" valueReference="62" description="Initial attitude quaternion J2000 to body (Hamilton, scalar first), Y; replaces the Euler attitude when set (set all four: a unit quaternion) and makes the initial rate the body rate w.r.t. inertial (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="0.6140880728910786"/>
    </ScalarVariable>
    <ScalarVariable name="initialQuaternionEiToBody_Z" valueReference="63" description="Initial attitude quaternion J2000 to body (Hamilton, scalar first), Z; replaces the Euler attitude when set (set all four: a unit quaternion) and makes the initial rate the body rate w.r.t. inertial (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" start="-0.22864925090672145"/>
    </ScalarVariable>
    <ScalarVariable name="initialBodyRateWrtEi_deg_s_X" valueReference="64" description="Initial body angular velocity w.r.t. J2000, body axes, X, deg/s (rate mode inertial-body; the other components keep the scenario's initial rate) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="initialBodyRateWrtEi_deg_s_Y" valueReference="65" description="Initial body angular velocity w.r.t. J2000, body axes, Y, deg/s (rate mode inertial-body; the other components keep the scenario's initial rate) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg/s" start="-0.06499944198233777"/>
    </ScalarVariable>
    <ScalarVariable name="initialBodyRateWrtEi_deg_s_Z" valueReference="66" description="Initial body angular velocity w.r.t. J2000, body axes, Z, deg/s (rate mode inertial-body; the other components keep the scenario's initial rate) (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="deg/s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="internalLoads" valueReference="59" description="Apply the scenario's scheduled loads internally; false drops them so a master applies them through the inputs" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <ScalarVariable name="load0Value_X" valueReference="200" description="Scheduled load loads[0] of the scenario: value X (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load0Value_Y" valueReference="201" description="Scheduled load loads[0] of the scenario: value Y (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load0Value_Z" valueReference="202" description="Scheduled load loads[0] of the scenario: value Z (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load0Start_s" valueReference="203" description="Scheduled load loads[0] of the scenario: start time, s; setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load0End_s" valueReference="204" description="Scheduled load loads[0] of the scenario: end time, s; setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load1Value_X" valueReference="210" description="Scheduled load loads[1] of the scenario: value X (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load1Value_Y" valueReference="211" description="Scheduled load loads[1] of the scenario: value Y (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load1Value_Z" valueReference="212" description="Scheduled load loads[1] of the scenario: value Z (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load1Start_s" valueReference="213" description="Scheduled load loads[1] of the scenario: start time, s; setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load1End_s" valueReference="214" description="Scheduled load loads[1] of the scenario: end time, s; setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load2Value_X" valueReference="220" description="Scheduled load loads[2] of the scenario: value X (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load2Value_Y" valueReference="221" description="Scheduled load loads[2] of the scenario: value Y (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load2Value_Z" valueReference="222" description="Scheduled load loads[2] of the scenario: value Z (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load2Start_s" valueReference="223" description="Scheduled load loads[2] of the scenario: start time, s; setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load2End_s" valueReference="224" description="Scheduled load loads[2] of the scenario: end time, s; setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load3Value_X" valueReference="230" description="Scheduled load loads[3] of the scenario: value X (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load3Value_Y" valueReference="231" description="Scheduled load loads[3] of the scenario: value Y (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load3Value_Z" valueReference="232" description="Scheduled load loads[3] of the scenario: value Z (N or N.m in the load's frame); setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load3Start_s" valueReference="233" description="Scheduled load loads[3] of the scenario: start time, s; setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="load3End_s" valueReference="234" description="Scheduled load loads[3] of the scenario: end time, s; setting it on a scenario with fewer loads is an error (overrides the scenario when set)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forceBody_N_X" valueReference="100" description="External force through the CoM, body X" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forceBody_N_Y" valueReference="101" description="External force through the CoM, body Y" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forceBody_N_Z" valueReference="102" description="External force through the CoM, body Z" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torqueBody_Nm_X" valueReference="103" description="External torque about the CoM, body X" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torqueBody_Nm_Y" valueReference="104" description="External torque about the CoM, body Y" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="torqueBody_Nm_Z" valueReference="105" description="External torque about the CoM, body Z" causality="input" variability="continuous">
      <Real unit="N.m" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forceEi_N_X" valueReference="106" description="External force through the CoM, J2000 X" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forceEi_N_Y" valueReference="107" description="External force through the CoM, J2000 Y" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="forceEi_N_Z" valueReference="108" description="External force through the CoM, J2000 Z" causality="input" variability="continuous">
      <Real unit="N" start="0"/>
    </ScalarVariable>
    <ScalarVariable name="eiPosition_m_X" valueReference="1001" description="CoM position, J2000, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="eiPosition_m_Y" valueReference="1002" description="CoM position, J2000, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="eiPosition_m_Z" valueReference="1003" description="CoM position, J2000, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="eiVelocity_m_s_X" valueReference="1004" description="CoM velocity, J2000, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="eiVelocity_m_s_Y" valueReference="1005" description="CoM velocity, J2000, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="eiVelocity_m_s_Z" valueReference="1006" description="CoM velocity, J2000, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="eiAccel_m_s2_X" valueReference="1007" description="Total CoM acceleration, J2000, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="eiAccel_m_s2_Y" valueReference="1008" description="Total CoM acceleration, J2000, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="eiAccel_m_s2_Z" valueReference="1009" description="Total CoM acceleration, J2000, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="eiGravitation_m_s2_X" valueReference="1010" description="Gravitational acceleration, J2000, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="eiGravitation_m_s2_Y" valueReference="1011" description="Gravitational acceleration, J2000, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="eiGravitation_m_s2_Z" valueReference="1012" description="Gravitational acceleration, J2000, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="gePosition_m_X" valueReference="1013" description="CoM position, Earth-fixed, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gePosition_m_Y" valueReference="1014" description="CoM position, Earth-fixed, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gePosition_m_Z" valueReference="1015" description="CoM position, Earth-fixed, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="semiMajorAxis_m" valueReference="1016" description="Osculating semi-major axis (vis-viva, point-mass mu)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="gast_rad" valueReference="1017" description="Greenwich apparent sidereal angle" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="latitude_rad" valueReference="1018" description="Geodetic latitude (WGS-84)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="longitude_rad" valueReference="1019" description="Longitude, east positive" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="altitudeMsl_m" valueReference="1020" description="Geodetic altitude above the WGS-84 ellipsoid" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="airDensity_kg_m3" valueReference="1021" description="Atmospheric density at the CoM" causality="output" variability="continuous" initial="calculated">
      <Real unit="kg/m3"/>
    </ScalarVariable>
    <ScalarVariable name="ambientTemperature_dgK" valueReference="1022" description="Atmospheric temperature at the CoM" causality="output" variability="continuous" initial="calculated">
      <Real unit="K"/>
    </ScalarVariable>
    <ScalarVariable name="eulerAngle_rad_Roll" valueReference="1023" description="Roll of the body relative to LVLH" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eulerAngle_rad_Pitch" valueReference="1024" description="Pitch of the body relative to LVLH" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eulerAngle_rad_Yaw" valueReference="1025" description="Yaw of the body relative to LVLH" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eulerAngleWrtEi_rad_Roll" valueReference="1026" description="Roll of the body relative to J2000" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eulerAngleWrtEi_rad_Pitch" valueReference="1027" description="Pitch of the body relative to J2000" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="eulerAngleWrtEi_rad_Yaw" valueReference="1028" description="Yaw of the body relative to J2000" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularVelocityWrtEi_rad_s_Roll" valueReference="1029" description="Body rate wrt J2000, body X" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularVelocityWrtEi_rad_s_Pitch" valueReference="1030" description="Body rate wrt J2000, body Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularVelocityWrtEi_rad_s_Yaw" valueReference="1031" description="Body rate wrt J2000, body Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s"/>
    </ScalarVariable>
    <ScalarVariable name="q_eiToBody_s" valueReference="1032" description="Attitude quaternion J2000 to body (Hamilton, scalar)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_eiToBody_x" valueReference="1033" description="Attitude quaternion J2000 to body, x" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_eiToBody_y" valueReference="1034" description="Attitude quaternion J2000 to body, y" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="q_eiToBody_z" valueReference="1035" description="Attitude quaternion J2000 to body, z" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="elapsedTime_s" valueReference="1036" description="Simulation time since the scenario epoch" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="j2000UtcTime_s" valueReference="1037" description="UTC seconds since J2000 (2000-01-01 12:00 UTC)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="j2000TtTime_s" valueReference="1038" description="TT seconds since J2000" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="j2000TdbTime_s" valueReference="1039" description="TDB seconds since J2000 (periodic series from TT)" causality="output" variability="continuous" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <ScalarVariable name="miPosition_m_X" valueReference="1040" description="CoM position, central-body inertial (MI), X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="miPosition_m_Y" valueReference="1041" description="CoM position, central-body inertial (MI), Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="miPosition_m_Z" valueReference="1042" description="CoM position, central-body inertial (MI), Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <ScalarVariable name="miVelocity_m_s_X" valueReference="1043" description="CoM velocity, MI, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="miVelocity_m_s_Y" valueReference="1044" description="CoM velocity, MI, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="miVelocity_m_s_Z" valueReference="1045" description="CoM velocity, MI, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <ScalarVariable name="miAccel_m_s2_X" valueReference="1046" description="Total CoM acceleration, MI, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="miAccel_m_s2_Y" valueReference="1047" description="Total CoM acceleration, MI, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="miAccel_m_s2_Z" valueReference="1048" description="Total CoM acceleration, MI, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s2"/>
    </ScalarVariable>
    <ScalarVariable name="quaternionWrtMi_W" valueReference="1049" description="Attitude quaternion MI to body (Hamilton), scalar, W &gt;= 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quaternionWrtMi_X" valueReference="1050" description="Attitude quaternion MI to body, X" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quaternionWrtMi_Y" valueReference="1051" description="Attitude quaternion MI to body, Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="quaternionWrtMi_Z" valueReference="1052" description="Attitude quaternion MI to body, Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularRateWrtMi_deg_s_Roll" valueReference="1053" description="Body rate wrt MI, body X" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularRateWrtMi_deg_s_Pitch" valueReference="1054" description="Body rate wrt MI, body Y" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg/s"/>
    </ScalarVariable>
    <ScalarVariable name="bodyAngularRateWrtMi_deg_s_Yaw" valueReference="1055" description="Body rate wrt MI, body Z" causality="output" variability="continuous" initial="calculated">
      <Real unit="deg/s"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="75"/>
      <Unknown index="76"/>
      <Unknown index="77"/>
      <Unknown index="78"/>
      <Unknown index="79"/>
      <Unknown index="80"/>
      <Unknown index="81"/>
      <Unknown index="82"/>
      <Unknown index="83"/>
      <Unknown index="84"/>
      <Unknown index="85"/>
      <Unknown index="86"/>
      <Unknown index="87"/>
      <Unknown index="88"/>
      <Unknown index="89"/>
      <Unknown index="90"/>
      <Unknown index="91"/>
      <Unknown index="92"/>
      <Unknown index="93"/>
      <Unknown index="94"/>
      <Unknown index="95"/>
      <Unknown index="96"/>
      <Unknown index="97"/>
      <Unknown index="98"/>
      <Unknown index="99"/>
      <Unknown index="100"/>
      <Unknown index="101"/>
      <Unknown index="102"/>
      <Unknown index="103"/>
      <Unknown index="104"/>
      <Unknown index="105"/>
      <Unknown index="106"/>
      <Unknown index="107"/>
      <Unknown index="108"/>
      <Unknown index="109"/>
      <Unknown index="110"/>
      <Unknown index="111"/>
      <Unknown index="112"/>
      <Unknown index="113"/>
      <Unknown index="114"/>
      <Unknown index="115"/>
      <Unknown index="116"/>
      <Unknown index="117"/>
      <Unknown index="118"/>
      <Unknown index="119"/>
      <Unknown index="120"/>
      <Unknown index="121"/>
      <Unknown index="122"/>
      <Unknown index="123"/>
      <Unknown index="124"/>
      <Unknown index="125"/>
      <Unknown index="126"/>
      <Unknown index="127"/>
      <Unknown index="128"/>
      <Unknown index="129"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
