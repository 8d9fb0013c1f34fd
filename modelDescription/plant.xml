<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="plant" guid="{86cbed04-32c5-51d5-8cb1-7075eedb3860}" description="FOWFSim-Dyn floating offshore wind farm plant (3 turbines): dynamic wakes, surge/sway platforms on catenary moorings, NREL 5-MW rotors" version="0.1.0" generationTool="fowf-fmu fmi2 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="plant" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>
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
    <Unit name="N">
      <BaseUnit kg="1" m="1" s="-2"/>
      <DisplayUnit name="kN" factor="0.001"/>
    </Unit>
    <Unit name="N.m">
      <BaseUnit kg="1" m="2" s="-2"/>
      <DisplayUnit name="kN.m" factor="0.001"/>
    </Unit>
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
      <DisplayUnit name="MW" factor="1e-6"/>
    </Unit>
    <Unit name="N.s/m">
      <BaseUnit kg="1" s="-1"/>
    </Unit>
    <Unit name="1">
      <BaseUnit/>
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
  <DefaultExperiment startTime="0" stopTime="3600" stepSize="4"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="farm.power" valueReference="1" description="Farm power, sum of turbine powers (eq 9)" causality="output" variability="continuous" initial="calculated">
      <Real unit="W" displayUnit="MW"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="wind.u" valueReference="2" description="Free-stream wind, downwind component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="wind.v" valueReference="3" description="Free-stream wind, lateral component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="wind_in.u" valueReference="4" description="Free-stream U when wind.source = 2 (inputs)" causality="input" variability="continuous">
      <Real unit="m/s" min="0" max="80" start="14"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="wind_in.v" valueReference="5" description="Free-stream V when wind.source = 2 (inputs)" causality="input" variability="continuous">
      <Real unit="m/s" min="-40" max="40" start="0"/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="wind_mean_in.speed" valueReference="7" description="Mean wind speed when wind.mean_source = 2 (inputs), held over the step; the turbulence of wind.source rides on it" causality="input" variability="continuous">
      <Real unit="m/s" min="1" max="60" start="14"/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="wind_mean_in.direction" valueReference="8" description="Mean wind direction from the x axis, toward +y, when wind.mean_source = 2 (inputs); a warning beyond 15 deg, where the 1-D wakes along x err by more than 3.5 %" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="0"/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="wind.mean_speed" valueReference="9" description="Mean wind speed now (the schedule or inputs of wind.mean_source, else the source&apos;s mean), without turbulence" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="wind.mean_direction" valueReference="70" description="Mean wind direction now, from the x axis toward +y, without turbulence" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="wind.mean_source" valueReference="71" description="Changing mean wind, with the turbulence of wind.source on top: 0: none (the source&apos;s mean); 1: one change by the wind.change parameters; 2: the inputs wind_mean_in.speed/direction" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="wind.change.start" valueReference="72" description="Start of the mean wind&apos;s change (wind.mean_source = 1)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="-1000000000" max="1000000000" start="1800"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="wind.change.duration" valueReference="73" description="Duration of the change, a linear ramp in speed and direction (0: a step)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10000000" start="600"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="wind.change.speed" valueReference="74" description="Mean wind speed after the change" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1" max="60" start="14"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="wind.change.direction" valueReference="75" description="Mean wind direction after the change, from the x axis toward +y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="0.13962634015954636"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="farm.table_clamps" valueReference="6" description="Count of Cp/Ct lookups clamped to the table range (rotor mode)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="actuation_mode" valueReference="10" description="0: axial induction and yaw (FOWFSim-Dyn, default); 1: rotor (pitch, generator torque, yaw; Cp/Ct table)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="wind.source" valueReference="11" description="0: constant; 1: Von Karman generator (seeded); 2: inputs wind_in.u/v; 3: stored 1-h reference series; 4: the series in wind.file" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="4" start="1"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="wind.mean_u" valueReference="12" description="Mean downwind wind speed" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1" max="60" start="14"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="wind.mean_v" valueReference="13" description="Mean lateral wind speed" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="-20" max="20" start="0"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="wind.turbulence_intensity" valueReference="14" description="Turbulence intensity sigma/U (Von Karman, isotropic)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="0.5" start="0.036"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="wind.length_scale" valueReference="15" description="Longitudinal integral length scale (Von Karman)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1" max="10000" start="170"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="wind.seed" valueReference="16" description="Seed of the Von Karman phases (ChaCha8)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2147483647" start="1"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="wind.duration" valueReference="17" description="Period of the synthesised series (it repeats)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="10" max="86400" start="3600"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="wind.sample_interval" valueReference="18" description="Sample interval of the synthesised series" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.01" max="10" start="0.5"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="wind.file" valueReference="19" description="CSV wind series for wind.source = 4: columns t, u, v [, du_dt, dv_dt] in s, m/s, m/s^2, uniform from t = 0 (periodic)" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="mooring.line_length" valueReference="20" description="Unstretched mooring line length (paper 920 m, OC4 835.5 m)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="187" max="2454.4596627567544" start="920"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="platform.linear_damping" valueReference="21" description="Linear surge/sway damper of FOWFSim-Dyn" causality="parameter" variability="fixed" initial="exact">
      <Real unit="N.s/m" min="0" max="10000000000" start="1000000"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="rotor.initial_rotor_speed" valueReference="23" description="Rotor speed of every turbine at the start time (paper: rated, 12.1 rpm)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad/s" displayUnit="rpm" min="0" max="10" start="1.2671090369478832"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="platform.fixed" valueReference="22" description="Hold every platform at its initial position" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="wake.expansion_constant" valueReference="30" description="Diametral wake expansion constant k_D (k_t = k_D U_ref)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.0001" max="1" start="0.08"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="wake.reference_speed" valueReference="31" description="U_ref in k_t = k_D U_ref (the mean wind speed)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="1" max="60" start="14"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="wake.sigma_slope" valueReference="32" description="Gaussian width b = D (slope x/D + intercept)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.0250176061678923"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="wake.sigma_intercept" valueReference="33" description="Gaussian width intercept" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.01" max="5" start="0.396350723166689"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="wake.central_differences" valueReference="34" description="Central (true) or first-order upwind (false) advection stencil" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="wake.rotor_points" valueReference="35" description="Radial quadrature points of the rotor average (10 = FOWFSim-Dyn)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="2" max="10000" start="10"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="wake.fowfsim_rotor_average" valueReference="36" description="Integrate the whole profile with the quadrature, as FOWFSim-Dyn (false: the deficit only)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="wake.clamp_ct" valueReference="37" description="Clamp Ct &lt;= 1 in the rotor boundary condition" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="wake.boundary_model" valueReference="38" description="Rotor boundary condition: 0 Jimenez (FOWFSim-Dyn default), 1 Bastankhah" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="wake.steady_initial" valueReference="39" description="Start from the analytic steady wakes (false: FOWFSim-Dyn free-stream start)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="wake.freestream_acceleration" valueReference="40" description="Include dV/dt of the free stream in the wake equation (FOWFSim-Dyn: off)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="wake.added_mixing" valueReference="41" description="Wake-added mixing k_m: a wake&apos;s width slope is slope (1 + k_m deficit of the shedding turbine&apos;s inflow); 0 = FOWFSim-Dyn" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="50" start="0"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="wake.initial_diameter_factor" valueReference="42" description="Initial wake diameter / D (near-wake expansion; the momentum deficit scales with its square); 1 = FOWFSim-Dyn" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.5" max="3" start="1"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="wake.superposition" valueReference="43" description="Combination of the wakes at a rotor: 0 root sum of squares (eq 4, FOWFSim-Dyn), 1 linear sum, 2 largest deficit" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="solver.max_step" valueReference="50" description="Largest internal RK4 step" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.001" max="2" start="0.5"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="snapshot.time" valueReference="60" description="Write the farm&apos;s velocity field to snapshot.file at the first step ending at or after this time (&lt; 0: never; see snapshot.every)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="-1" max="10000000" start="-1"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="snapshot.file" valueReference="61" description="CSV file for the velocity snapshot (x, y, u, v); empty: none" causality="parameter" variability="fixed" initial="exact">
      <String start=""/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="snapshot.spacing" valueReference="62" description="Grid spacing of the velocity snapshot" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="1" max="1000" start="10"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="snapshot.every" valueReference="63" description="Repeat the snapshot every this many seconds after snapshot.time (0: once); &apos;{t}&apos; in snapshot.file becomes each snapshot&apos;s time in whole seconds" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="10000000" start="0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="turbine[1].axial_induction" valueReference="1001" description="Axial induction factor (actuation_mode 0)" causality="input" variability="continuous">
      <Real min="0" max="0.5" start="0.3"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="turbine[1].pitch" valueReference="1002" description="Collective blade pitch, + toward feather (actuation_mode 1)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="-0.12842132636174275"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="turbine[1].generator_torque" valueReference="1003" description="Generator torque on the high-speed shaft (actuation_mode 1)" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m" min="0" max="1000000" start="43093.55150917838"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="turbine[1].yaw" valueReference="1004" description="Nacelle yaw from +x, positive toward +y" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="turbine[1].initial_x" valueReference="1010" description="Initial platform x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="84"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="turbine[1].initial_y" valueReference="1011" description="Initial platform y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="turbine[1].neutral_x" valueReference="1012" description="Neutral position x (centre of the anchor pattern)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="turbine[1].neutral_y" valueReference="1013" description="Neutral position y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="turbine[1].x" valueReference="1020" description="Platform x (surge, downwind)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="turbine[1].y" valueReference="1021" description="Platform y (sway)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="turbine[1].vx" valueReference="1022" description="Platform velocity x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="turbine[1].vy" valueReference="1023" description="Platform velocity y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="turbine[1].wind_normal" valueReference="1024" description="Rotor-normal relative wind V_perp = |V_rel| cos(yaw - theta_rel)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="turbine[1].wind_speed" valueReference="1025" description="Incident effective wind speed |V_i| (eq 4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="turbine[1].rotor_speed" valueReference="1026" description="Rotor speed (0 in actuation_mode 0, which has no rotor dynamics)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="turbine[1].generator_speed" valueReference="1027" description="Generator speed (gearbox 97; 0 in actuation_mode 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 65 -->
    <ScalarVariable name="turbine[1].thrust" valueReference="1028" description="Thrust magnitude (eq 6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <!-- index 66 -->
    <ScalarVariable name="turbine[1].power" valueReference="1029" description="Power: eq 10 in actuation_mode 1; aerodynamic, uncapped, in mode 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="W" displayUnit="MW"/>
    </ScalarVariable>
    <!-- index 67 -->
    <ScalarVariable name="turbine[1].ct" valueReference="1030" description="Thrust coefficient" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 68 -->
    <ScalarVariable name="turbine[1].cp" valueReference="1031" description="Power coefficient" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 69 -->
    <ScalarVariable name="turbine[1].relative_yaw" valueReference="1032" description="Yaw relative to the relative wind" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 70 -->
    <ScalarVariable name="turbine[1].inflow_u" valueReference="1033" description="Incident effective wind, x component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 71 -->
    <ScalarVariable name="turbine[1].inflow_v" valueReference="1034" description="Incident effective wind, y component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 72 -->
    <ScalarVariable name="turbine[1].tip_speed_ratio" valueReference="1035" description="Tip-speed ratio lambda = w_r R / V_perp (rotor mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 73 -->
    <ScalarVariable name="turbine[1].wind_direction" valueReference="1036" description="Direction of the incident effective wind from the x axis, atan2(V_y, V_x) (a nacelle vane&apos;s reading plus the yaw)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 74 -->
    <ScalarVariable name="turbine[2].axial_induction" valueReference="2001" description="Axial induction factor (actuation_mode 0)" causality="input" variability="continuous">
      <Real min="0" max="0.5" start="0.3"/>
    </ScalarVariable>
    <!-- index 75 -->
    <ScalarVariable name="turbine[2].pitch" valueReference="2002" description="Collective blade pitch, + toward feather (actuation_mode 1)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="-0.12842132636174275"/>
    </ScalarVariable>
    <!-- index 76 -->
    <ScalarVariable name="turbine[2].generator_torque" valueReference="2003" description="Generator torque on the high-speed shaft (actuation_mode 1)" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m" min="0" max="1000000" start="43093.55150917838"/>
    </ScalarVariable>
    <!-- index 77 -->
    <ScalarVariable name="turbine[2].yaw" valueReference="2004" description="Nacelle yaw from +x, positive toward +y" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <!-- index 78 -->
    <ScalarVariable name="turbine[2].initial_x" valueReference="2010" description="Initial platform x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="966"/>
    </ScalarVariable>
    <!-- index 79 -->
    <ScalarVariable name="turbine[2].initial_y" valueReference="2011" description="Initial platform y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 80 -->
    <ScalarVariable name="turbine[2].neutral_x" valueReference="2012" description="Neutral position x (centre of the anchor pattern)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="882"/>
    </ScalarVariable>
    <!-- index 81 -->
    <ScalarVariable name="turbine[2].neutral_y" valueReference="2013" description="Neutral position y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 82 -->
    <ScalarVariable name="turbine[2].x" valueReference="2020" description="Platform x (surge, downwind)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 83 -->
    <ScalarVariable name="turbine[2].y" valueReference="2021" description="Platform y (sway)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 84 -->
    <ScalarVariable name="turbine[2].vx" valueReference="2022" description="Platform velocity x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 85 -->
    <ScalarVariable name="turbine[2].vy" valueReference="2023" description="Platform velocity y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 86 -->
    <ScalarVariable name="turbine[2].wind_normal" valueReference="2024" description="Rotor-normal relative wind V_perp = |V_rel| cos(yaw - theta_rel)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 87 -->
    <ScalarVariable name="turbine[2].wind_speed" valueReference="2025" description="Incident effective wind speed |V_i| (eq 4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 88 -->
    <ScalarVariable name="turbine[2].rotor_speed" valueReference="2026" description="Rotor speed (0 in actuation_mode 0, which has no rotor dynamics)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 89 -->
    <ScalarVariable name="turbine[2].generator_speed" valueReference="2027" description="Generator speed (gearbox 97; 0 in actuation_mode 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 90 -->
    <ScalarVariable name="turbine[2].thrust" valueReference="2028" description="Thrust magnitude (eq 6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <!-- index 91 -->
    <ScalarVariable name="turbine[2].power" valueReference="2029" description="Power: eq 10 in actuation_mode 1; aerodynamic, uncapped, in mode 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="W" displayUnit="MW"/>
    </ScalarVariable>
    <!-- index 92 -->
    <ScalarVariable name="turbine[2].ct" valueReference="2030" description="Thrust coefficient" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 93 -->
    <ScalarVariable name="turbine[2].cp" valueReference="2031" description="Power coefficient" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 94 -->
    <ScalarVariable name="turbine[2].relative_yaw" valueReference="2032" description="Yaw relative to the relative wind" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 95 -->
    <ScalarVariable name="turbine[2].inflow_u" valueReference="2033" description="Incident effective wind, x component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 96 -->
    <ScalarVariable name="turbine[2].inflow_v" valueReference="2034" description="Incident effective wind, y component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 97 -->
    <ScalarVariable name="turbine[2].tip_speed_ratio" valueReference="2035" description="Tip-speed ratio lambda = w_r R / V_perp (rotor mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 98 -->
    <ScalarVariable name="turbine[2].wind_direction" valueReference="2036" description="Direction of the incident effective wind from the x axis, atan2(V_y, V_x) (a nacelle vane&apos;s reading plus the yaw)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 99 -->
    <ScalarVariable name="turbine[3].axial_induction" valueReference="3001" description="Axial induction factor (actuation_mode 0)" causality="input" variability="continuous">
      <Real min="0" max="0.5" start="0.3"/>
    </ScalarVariable>
    <!-- index 100 -->
    <ScalarVariable name="turbine[3].pitch" valueReference="3002" description="Collective blade pitch, + toward feather (actuation_mode 1)" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-0.5235987755982988" max="0.5235987755982988" start="-0.12842132636174275"/>
    </ScalarVariable>
    <!-- index 101 -->
    <ScalarVariable name="turbine[3].generator_torque" valueReference="3003" description="Generator torque on the high-speed shaft (actuation_mode 1)" causality="input" variability="continuous">
      <Real unit="N.m" displayUnit="kN.m" min="0" max="1000000" start="43093.55150917838"/>
    </ScalarVariable>
    <!-- index 102 -->
    <ScalarVariable name="turbine[3].yaw" valueReference="3004" description="Nacelle yaw from +x, positive toward +y" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-1.5707963267948966" max="1.5707963267948966" start="0"/>
    </ScalarVariable>
    <!-- index 103 -->
    <ScalarVariable name="turbine[3].initial_x" valueReference="3010" description="Initial platform x" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="1848"/>
    </ScalarVariable>
    <!-- index 104 -->
    <ScalarVariable name="turbine[3].initial_y" valueReference="3011" description="Initial platform y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 105 -->
    <ScalarVariable name="turbine[3].neutral_x" valueReference="3012" description="Neutral position x (centre of the anchor pattern)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="1764"/>
    </ScalarVariable>
    <!-- index 106 -->
    <ScalarVariable name="turbine[3].neutral_y" valueReference="3013" description="Neutral position y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 107 -->
    <ScalarVariable name="turbine[3].x" valueReference="3020" description="Platform x (surge, downwind)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 108 -->
    <ScalarVariable name="turbine[3].y" valueReference="3021" description="Platform y (sway)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 109 -->
    <ScalarVariable name="turbine[3].vx" valueReference="3022" description="Platform velocity x" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 110 -->
    <ScalarVariable name="turbine[3].vy" valueReference="3023" description="Platform velocity y" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 111 -->
    <ScalarVariable name="turbine[3].wind_normal" valueReference="3024" description="Rotor-normal relative wind V_perp = |V_rel| cos(yaw - theta_rel)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 112 -->
    <ScalarVariable name="turbine[3].wind_speed" valueReference="3025" description="Incident effective wind speed |V_i| (eq 4)" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 113 -->
    <ScalarVariable name="turbine[3].rotor_speed" valueReference="3026" description="Rotor speed (0 in actuation_mode 0, which has no rotor dynamics)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 114 -->
    <ScalarVariable name="turbine[3].generator_speed" valueReference="3027" description="Generator speed (gearbox 97; 0 in actuation_mode 0)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad/s" displayUnit="rpm"/>
    </ScalarVariable>
    <!-- index 115 -->
    <ScalarVariable name="turbine[3].thrust" valueReference="3028" description="Thrust magnitude (eq 6)" causality="output" variability="continuous" initial="calculated">
      <Real unit="N" displayUnit="kN"/>
    </ScalarVariable>
    <!-- index 116 -->
    <ScalarVariable name="turbine[3].power" valueReference="3029" description="Power: eq 10 in actuation_mode 1; aerodynamic, uncapped, in mode 0" causality="output" variability="continuous" initial="calculated">
      <Real unit="W" displayUnit="MW"/>
    </ScalarVariable>
    <!-- index 117 -->
    <ScalarVariable name="turbine[3].ct" valueReference="3030" description="Thrust coefficient" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 118 -->
    <ScalarVariable name="turbine[3].cp" valueReference="3031" description="Power coefficient" causality="output" variability="continuous" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 119 -->
    <ScalarVariable name="turbine[3].relative_yaw" valueReference="3032" description="Yaw relative to the relative wind" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 120 -->
    <ScalarVariable name="turbine[3].inflow_u" valueReference="3033" description="Incident effective wind, x component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 121 -->
    <ScalarVariable name="turbine[3].inflow_v" valueReference="3034" description="Incident effective wind, y component" causality="output" variability="continuous" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 122 -->
    <ScalarVariable name="turbine[3].tip_speed_ratio" valueReference="3035" description="Tip-speed ratio lambda = w_r R / V_perp (rotor mode)" causality="output" variability="continuous" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 123 -->
    <ScalarVariable name="turbine[3].wind_direction" valueReference="3036" description="Direction of the incident effective wind from the x axis, atan2(V_y, V_x) (a nacelle vane&apos;s reading plus the yaw)" causality="output" variability="continuous" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1" dependencies=""/>
      <Unknown index="2" dependencies=""/>
      <Unknown index="3" dependencies=""/>
      <Unknown index="8" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="15" dependencies=""/>
      <Unknown index="57" dependencies=""/>
      <Unknown index="58" dependencies=""/>
      <Unknown index="59" dependencies=""/>
      <Unknown index="60" dependencies=""/>
      <Unknown index="61" dependencies=""/>
      <Unknown index="62" dependencies=""/>
      <Unknown index="63" dependencies=""/>
      <Unknown index="64" dependencies=""/>
      <Unknown index="65" dependencies=""/>
      <Unknown index="66" dependencies=""/>
      <Unknown index="67" dependencies=""/>
      <Unknown index="68" dependencies=""/>
      <Unknown index="69" dependencies=""/>
      <Unknown index="70" dependencies=""/>
      <Unknown index="71" dependencies=""/>
      <Unknown index="72" dependencies=""/>
      <Unknown index="73" dependencies=""/>
      <Unknown index="82" dependencies=""/>
      <Unknown index="83" dependencies=""/>
      <Unknown index="84" dependencies=""/>
      <Unknown index="85" dependencies=""/>
      <Unknown index="86" dependencies=""/>
      <Unknown index="87" dependencies=""/>
      <Unknown index="88" dependencies=""/>
      <Unknown index="89" dependencies=""/>
      <Unknown index="90" dependencies=""/>
      <Unknown index="91" dependencies=""/>
      <Unknown index="92" dependencies=""/>
      <Unknown index="93" dependencies=""/>
      <Unknown index="94" dependencies=""/>
      <Unknown index="95" dependencies=""/>
      <Unknown index="96" dependencies=""/>
      <Unknown index="97" dependencies=""/>
      <Unknown index="98" dependencies=""/>
      <Unknown index="107" dependencies=""/>
      <Unknown index="108" dependencies=""/>
      <Unknown index="109" dependencies=""/>
      <Unknown index="110" dependencies=""/>
      <Unknown index="111" dependencies=""/>
      <Unknown index="112" dependencies=""/>
      <Unknown index="113" dependencies=""/>
      <Unknown index="114" dependencies=""/>
      <Unknown index="115" dependencies=""/>
      <Unknown index="116" dependencies=""/>
      <Unknown index="117" dependencies=""/>
      <Unknown index="118" dependencies=""/>
      <Unknown index="119" dependencies=""/>
      <Unknown index="120" dependencies=""/>
      <Unknown index="121" dependencies=""/>
      <Unknown index="122" dependencies=""/>
      <Unknown index="123" dependencies=""/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="15"/>
      <Unknown index="57"/>
      <Unknown index="58"/>
      <Unknown index="59"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
      <Unknown index="65"/>
      <Unknown index="66"/>
      <Unknown index="67"/>
      <Unknown index="68"/>
      <Unknown index="69"/>
      <Unknown index="70"/>
      <Unknown index="71"/>
      <Unknown index="72"/>
      <Unknown index="73"/>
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
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
