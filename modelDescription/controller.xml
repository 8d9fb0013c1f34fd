<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="controller" guid="{366f6b1f-faf8-5a5c-9a66-8747712d80b5}" description="Floating wind turbine controller: constant-power regulator (eq 12) and gain-scheduled MPC on Clarabel moving the platform with pitch and yaw (eq 17, Table 1)" version="0.1.0" generationTool="fowf-fmu fmi2 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>
  <UnitDefinitions>
    <Unit name="m">
      <BaseUnit m="1"/>
    </Unit>
    <Unit name="s">
      <BaseUnit s="1"/>
    </Unit>
    <Unit name="m/s">
      <BaseUnit m="1" s="-1"/>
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
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kN.m" factor="0.001"/>
    </Unit>
    <Unit name="N.m/s">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kN.m/s" factor="0.001"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
      <DisplayUnit name="MW" factor="1e-6"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
  </UnitDefinitions>
  <LogCategories>
    <Category name="logEvents" description="Initialisation, parameter and mode changes"/>
    <Category name="logStatusWarning" description="Warnings (clipped inputs, fallbacks)"/>
    <Category name="logStatusDiscard" description="Discarded steps"/>
    <Category name="logStatusError" description="Errors (illegal calls, bad inputs)"/>
    <Category name="logStatusFatal" description="Fatal errors"/>
    <Category name="logAll" description="Everything, including per-step debug messages"/>
  </LogCategories>
  <DefaultExperiment startTime="0" stopTime="600" stepSize="1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="x" valueReference="1" description="Measured platform x" causality="input" variability="continuous">
      <Real unit="m" start="84"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="y" valueReference="2" description="Measured platform y" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="vx" valueReference="3" description="Measured platform velocity x" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="vy" valueReference="4" description="Measured platform velocity y" causality="input" variability="continuous">
      <Real unit="m/s" start="0"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="rotor_speed" valueReference="5" description="Measured rotor speed" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" start="1.2671090369478832"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="generator_speed" valueReference="6" description="Measured generator speed" causality="input" variability="continuous">
      <Real unit="rad/s" displayUnit="rpm" start="122.90957658394468"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="wind_speed" valueReference="7" description="Incident wind speed at the rotor (plant turbine[i].wind_speed)" causality="input" variability="continuous">
      <Real unit="m/s" start="14"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="wind_direction" valueReference="8" description="Direction of the incident wind from the x axis (plant turbine[i].wind_direction; 0 if not connected)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" start="0"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="target_x" valueReference="10" description="Target x (constrained, not tracked)" causality="input" variability="continuous">
      <Real unit="m" start="84"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="target_y" valueReference="11" description="Target y" causality="input" variability="continuous">
      <Real unit="m" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="power_target" valueReference="12" description="Electrical power target" causality="input" variability="continuous">
      <Real unit="W" displayUnit="MW" start="5000000"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="pitch" valueReference="20" description="Collective pitch command" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="generator_torque" valueReference="21" description="Generator torque command (HSS, eq 12)" causality="output" variability="discrete" initial="calculated">
      <Real unit="N.m" displayUnit="kN.m"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="yaw" valueReference="22" description="Nacelle yaw command" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="solver_status" valueReference="30" description="0 solved, 1 almost solved, 2 fallback, 3 holding, 4 invalid measurement, 5 cut out, 6 parked" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="solve_iterations" valueReference="31" description="Interior-point iterations of the last QP (0: solved by the qp_shortcut, no Clarabel call)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="solve_time" valueReference="32" description="Wall time of estimator + QP at the last sample (local: not reproducible)" causality="local" variability="discrete" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="fallback_count" valueReference="33" description="QPs not solved so far" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="guard_samples" valueReference="38" description="Samples so far at which the speed guard moved the pitch away from the MPC&apos;s" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="cut_out" valueReference="39" description="1 while cut out (mean wind above cut_out_speed until below cut_in_speed), else 0" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="operating_state" valueReference="41" description="0 operating, 1 holding (start delay, or no measurement yet), 2 parked (below idle_wind_speed, or no operating point yet), 3 cut out, 4 sensor fault (parked), 5 start-up (spinning up into the generator-speed range)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="invalid_samples" valueReference="42" description="Samples so far with an unusable measurement (not finite or outside its physical range)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="schedule_index" valueReference="34" description="Active linearisation point (0 = start position)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="target_y_used" valueReference="35" description="Target y used: the request clipped to the range reachable in the design wind (a lull may hold a closer point meanwhile)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="target_y_requested" valueReference="139" description="Target y the controller works toward before clipping (the target_y input; the start position before start_delay)" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="power_target_used" valueReference="36" description="Power target after limiting to the available power" causality="output" variability="discrete" initial="calculated">
      <Real unit="W" displayUnit="MW"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="slack" valueReference="37" description="Soft-constraint slack of the last QP" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="model" valueReference="100" description="Prediction model: 0 reduced 5-state (plant-consistent), 1 15-state floating turbine" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="sample_time" valueReference="101" description="Controller sample time T_s" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.05" max="10" start="1"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="prediction_horizon" valueReference="102" description="Prediction horizon N_p [samples]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="2000" start="150"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="control_horizon" valueReference="103" description="Control horizon N_m [blocks, move blocking]" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="2000" start="6"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="weight_y" valueReference="104" description="Q: sway weight [1/m]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100000000" start="1"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="weight_generator_speed" valueReference="105" description="Q: generator-speed weight [1/(rad/s)]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100000000" start="3.8197186342054885"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="weight_pitch_rate" valueReference="106" description="R: pitch-rate weight [1/(rad/s)]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100000000" start="28.64788975654116"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="weight_yaw_rate" valueReference="107" description="R: yaw-rate weight [1/(rad/s)]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100000000" start="572.9577951308232"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="weight_pitch" valueReference="108" description="S: pitch deviation weight [1/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100000000" start="11.459155902616464"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="weight_yaw" valueReference="109" description="S: yaw deviation weight [1/rad]" causality="parameter" variability="fixed" initial="exact">
      <Real min="0" max="100000000" start="11.459155902616464"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="pitch_min" valueReference="110" description="Pitch lower limit (Table 1: -30 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0" start="-0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="pitch_max" valueReference="111" description="Pitch upper limit (Table 1: 0 deg, stall side only)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="0"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="pitch_rate_max" valueReference="112" description="Pitch rate limit (8 deg/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="0.0001" max="1" start="0.13962634015954636"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="yaw_max" valueReference="113" description="Yaw limit (60 deg)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.001" max="1.5707963267948966" start="1.0471975511965976"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="yaw_rate_max" valueReference="114" description="Yaw rate limit (0.3 deg/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="deg/s" min="1e-5" max="0.2" start="0.005235987755982988"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="yaw_excursion_max" valueReference="115" description="Largest planned yaw beyond the target trim yaw" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.001" max="1.5707963267948966" start="0.13962634015954636"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="torque_max" valueReference="116" description="Generator torque limit (47.402 kN m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="kN.m" min="1" max="1000000" start="47402.91"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="torque_rate_max" valueReference="117" description="Generator torque rate limit (15 kN m/s)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m/s" displayUnit="kN.m/s" min="1" max="10000000" start="15000"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="generator_speed_min" valueReference="118" description="Generator speed lower limit (669.3 rpm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="rpm" min="0" max="1000" start="70.08893210158827"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="generator_speed_max" valueReference="119" description="Generator speed upper limit (1173.7 rpm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="rpm" min="1" max="1000" start="122.90957658394467"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="generator_speed_ref" valueReference="120" description="Generator speed reference (1130 rpm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="rpm" min="0" max="1000" start="118.33332328521554"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="surge_min" valueReference="121" description="Surge offset lower limit from neutral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-500" max="500" start="0"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="surge_max" valueReference="122" description="Surge offset upper limit from neutral" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-500" max="500" start="95"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="start_delay" valueReference="123" description="Hold the start position until this time (paper: 500 s for turbine 3)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="neutral_x" valueReference="124" description="Neutral position x of this turbine (anchor-pattern centre)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="neutral_y" valueReference="125" description="Neutral position y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="initial_pitch" valueReference="126" description="Pitch output before the first sample" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1" start="-0.12842132636174275"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="initial_generator_torque" valueReference="127" description="Torque output before the first sample" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.m" displayUnit="kN.m" min="0" max="1000000" start="43093.55150917838"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="initial_yaw" valueReference="128" description="Yaw output before the first sample" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="mooring.line_length" valueReference="129" description="Mooring line length of the prediction model (the plant&apos;s parameter of the same name)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="187" max="2454.4596627567544" start="920"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="platform.linear_damping" valueReference="130" description="Linear damper of the prediction model (the plant&apos;s parameter of the same name)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="10000000000" start="1000000"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="schedule_points" valueReference="131" description="Linearisation points from the start to the target position" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="20" start="4"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="rated_power" valueReference="133" description="Rated electrical power: a power target above it is clipped to it and reported" causality="parameter" variability="fixed" initial="exact">
      <Real unit="W" displayUnit="MW" min="100000" max="100000000" start="5000000"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="command_delay" valueReference="134" description="Samples between a command and its effect on the plant: 0 under a controllers-first Gauss-Seidel master, 1 under a Jacobi master (compensated in the estimator, the MPC&apos;s initial state and the torque law)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="speed_guard" valueReference="135" description="Speed guard: the pitch moves, within its rate limit, when the rotor speed predicted over the coming interval(s) would leave the band the MPC plans in" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="cut_out_speed" valueReference="136" description="Cut-out above this mean wind over cut_out_window: no repositioning, rotor slowed (pitch to pitch_min, torque to 0 at their rate limits)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1" max="100" start="25"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="cut_in_speed" valueReference="137" description="Resume normal operation when the mean wind over cut_out_window falls below this" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0.5" max="100" start="20"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="cut_out_window" valueReference="138" description="Averaging window of the cut-out decision (the 10-min mean)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1" max="86400" start="600"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="max_invalid_samples" valueReference="132" description="Consecutive unusable measurements during which the last plan is followed; then the turbine parks until they return" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1000" start="3"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="idle_wind_speed" valueReference="141" description="Park below this low-passed wind (the turbine&apos;s cut-in): rotor idling on the stalled pitch, no torque" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="20" start="3"/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="start_wind_speed" valueReference="142" description="A parked turbine starts up above this low-passed wind (hysteresis above idle_wind_speed)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="25" start="3.5"/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="qp_shortcut" valueReference="140" description="Before Clarabel, solve the QP with the last solution&apos;s binding rows as equalities (then with the slack&apos;s bound alone); a candidate meeting the KKT conditions is the exact QP minimiser and Clarabel is not called (solve_iterations 0); false: Clarabel every sample" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="12" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="13" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="14" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="15" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="16" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="18" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="19" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="20" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="21" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="22" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="23" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="24" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="25" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="26" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
      <Unknown index="27" dependencies="1 2 3 4 5 6 7 8 9 10 11"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="12"/>
      <Unknown index="13"/>
      <Unknown index="14"/>
      <Unknown index="15"/>
      <Unknown index="16"/>
      <Unknown index="18"/>
      <Unknown index="19"/>
      <Unknown index="20"/>
      <Unknown index="21"/>
      <Unknown index="22"/>
      <Unknown index="23"/>
      <Unknown index="24"/>
      <Unknown index="25"/>
      <Unknown index="26"/>
      <Unknown index="27"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
