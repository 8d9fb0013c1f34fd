<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="farm_controller" guid="{3f4eadd0-7582-59fa-8673-5c721ec4e9fc}" description="Wind farm controller in the loop (3 turbines): free-stream estimate, re-optimisation trigger, pattern search for the target layout, staged transitions" version="0.1.0" generationTool="fowf-fmu fmi2 (Rust)" variableNamingConvention="structured" numberOfEventIndicators="0">
  <CoSimulation modelIdentifier="farm_controller" needsExecutionTool="false" canHandleVariableCommunicationStepSize="true" canInterpolateInputs="false" maxOutputDerivativeOrder="0" canRunAsynchronuously="false" canBeInstantiatedOnlyOncePerProcess="false" canNotUseMemoryManagementFunctions="true" canGetAndSetFMUstate="true" canSerializeFMUstate="false" providesDirectionalDerivative="false"/>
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
    <Unit name="W">
      <BaseUnit kg="1" m="2" s="-3"/>
      <DisplayUnit name="kW" factor="0.001"/>
      <DisplayUnit name="MW" factor="1e-6"/>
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
  <DefaultExperiment startTime="0" stopTime="3600" stepSize="1"/>
  <ModelVariables>
    <!-- index 1 -->
    <ScalarVariable name="estimate.speed" valueReference="1" description="Free-stream speed estimated from the unwaked turbines, mean over trigger.window" causality="output" variability="discrete" initial="calculated">
      <Real unit="m/s"/>
    </ScalarVariable>
    <!-- index 2 -->
    <ScalarVariable name="estimate.direction" valueReference="2" description="Free-stream direction from the x axis toward +y, estimated from the unwaked turbines&apos; nacelle directions, mean over trigger.window" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 3 -->
    <ScalarVariable name="reoptimisations" valueReference="3" description="Optimisations so far, the start-up one included" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 4 -->
    <ScalarVariable name="last_optimisation_time" valueReference="4" description="Time of the last optimisation" causality="output" variability="discrete" initial="calculated">
      <Real unit="s"/>
    </ScalarVariable>
    <!-- index 5 -->
    <ScalarVariable name="transition.stages_pending" valueReference="5" description="Transition stages not started yet: platforms wait while others move, to keep min_spacing" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 6 -->
    <ScalarVariable name="refused_layouts" valueReference="6" description="Optimised layouts refused because no order of moves keeps min_spacing (the old targets kept)" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 7 -->
    <ScalarVariable name="episodes" valueReference="7" description="Objective evaluations (episodes) of all optimisations" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 8 -->
    <ScalarVariable name="objective_value" valueReference="8" description="The last optimisation&apos;s objective: sum of rotor-normal winds [m/s], power [MW], or the demand&apos;s cost" causality="output" variability="discrete" initial="calculated">
      <Real/>
    </ScalarVariable>
    <!-- index 9 -->
    <ScalarVariable name="predicted_gain" valueReference="9" description="The last optimisation&apos;s predicted power of the chosen layout over the unyawed one, as a share of the unyawed farm&apos;s (expected over the measured speed spread)" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 10 -->
    <ScalarVariable name="layout_choice" valueReference="28" description="The last optimisation&apos;s layout: 0 the search&apos;s, 1 the one held (no other predicts min_gain more), 2 unyawed (no yawed layout predicts min_gain more, the demand met unyawed, or reposition = false); -1 before the first" causality="output" variability="discrete" initial="calculated">
      <Integer/>
    </ScalarVariable>
    <!-- index 11 -->
    <ScalarVariable name="objective" valueReference="10" description="0: maximise the sum of rotor-normal winds (the paper&apos;s scenario 1); 1: maximise the power the turbine controllers can deliver; 2: meet demand with the least yaw (scenario 2)" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="2" start="0"/>
    </ScalarVariable>
    <!-- index 12 -->
    <ScalarVariable name="demand" valueReference="11" description="Farm power demand of objective 2" causality="parameter" variability="fixed" initial="exact">
      <Real unit="W" displayUnit="MW" min="0" max="100000000000" start="13000000"/>
    </ScalarVariable>
    <!-- index 13 -->
    <ScalarVariable name="method" valueReference="12" description="Objective evaluation: 0 the steady state (default, milliseconds per evaluation); 1 the paper&apos;s 2000-s episodes" causality="parameter" variability="fixed" initial="exact">
      <Integer min="0" max="1" start="0"/>
    </ScalarVariable>
    <!-- index 14 -->
    <ScalarVariable name="regulated_episodes" valueReference="27" description="Evaluate layouts with each rotor&apos;s thrust as its power regulator sets it (the induction of the steady operating point at each wind, capped at rated power) instead of a = 0.3" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="false"/>
    </ScalarVariable>
    <!-- index 15 -->
    <ScalarVariable name="reoptimise" valueReference="13" description="Re-optimise when the trigger fires (false: the start-up optimisation only, the one-shot layout)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 16 -->
    <ScalarVariable name="reposition" valueReference="29" description="Move the platforms (false: the static farm, unyawed, with the power targets dispatched for the estimated wind)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 17 -->
    <ScalarVariable name="min_gain" valueReference="30" description="Least predicted gain of a yawed layout over the unyawed one, as a share of the farm&apos;s power: below it the unyawed layout is kept (the steady model&apos;s error in the closed loop)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0" max="1" start="0.01"/>
    </ScalarVariable>
    <!-- index 18 -->
    <ScalarVariable name="calibrate" valueReference="31" description="Correct the model by the measured rotor winds: after a window with every platform at its target, each rotor&apos;s predicted winds are scaled by its measured mean incident speed over the model&apos;s (in [0.8, 1.2]) in the layouts&apos; scores, the demand&apos;s check and the dispatch" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 19 -->
    <ScalarVariable name="trigger.window" valueReference="14" description="Averaging window of the estimate the trigger compares (the 10-min mean)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="1" max="86400" start="600"/>
    </ScalarVariable>
    <!-- index 20 -->
    <ScalarVariable name="trigger.direction" valueReference="15" description="Re-optimise when the mean direction moved by more than this since the last optimisation" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0" max="0.5" start="0.03490658503988659"/>
    </ScalarVariable>
    <!-- index 21 -->
    <ScalarVariable name="trigger.speed" valueReference="16" description="Re-optimise when the mean speed moved by more than this" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m/s" min="0" max="20" start="1"/>
    </ScalarVariable>
    <!-- index 22 -->
    <ScalarVariable name="trigger.min_interval" valueReference="17" description="Least time between two optimisations" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="86400" start="300"/>
    </ScalarVariable>
    <!-- index 23 -->
    <ScalarVariable name="optimise_window" valueReference="18" description="The wind a re-optimisation is made for: the mean estimate over this last span (at most trigger.window)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0" max="86400" start="120"/>
    </ScalarVariable>
    <!-- index 24 -->
    <ScalarVariable name="free_share" valueReference="19" description="Turbines within this share of the fastest incident speed count as unwaked in the estimate" causality="parameter" variability="fixed" initial="exact">
      <Real unit="1" min="0.5" max="1" start="0.98"/>
    </ScalarVariable>
    <!-- index 25 -->
    <ScalarVariable name="min_spacing" valueReference="20" description="Least distance between platforms during a transition: moves that would come closer wait for each other" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0" max="10000" start="252"/>
    </ScalarVariable>
    <!-- index 26 -->
    <ScalarVariable name="arrival_tolerance" valueReference="21" description="A moving platform has arrived within this distance of its target (the next stage starts)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="0.01" max="1000" start="10"/>
    </ScalarVariable>
    <!-- index 27 -->
    <ScalarVariable name="sample_time" valueReference="22" description="Sample time of the estimate and the trigger" causality="parameter" variability="fixed" initial="exact">
      <Real unit="s" min="0.01" max="3600" start="1"/>
    </ScalarVariable>
    <!-- index 28 -->
    <ScalarVariable name="search.max_episodes" valueReference="23" description="Episode budget of one optimisation" causality="parameter" variability="fixed" initial="exact">
      <Integer min="1" max="100000" start="200"/>
    </ScalarVariable>
    <!-- index 29 -->
    <ScalarVariable name="search.yaw_bound" valueReference="24" description="Yaw bound of the search" causality="parameter" variability="fixed" initial="exact">
      <Real unit="rad" displayUnit="deg" min="0.01" max="1.5" start="0.5235987755982988"/>
    </ScalarVariable>
    <!-- index 30 -->
    <ScalarVariable name="search.complete_poll" valueReference="25" description="Complete polls (MATLAB&apos;s default) or opportunistic sweeps (faster for many turbines)" causality="parameter" variability="fixed" initial="exact">
      <Boolean start="true"/>
    </ScalarVariable>
    <!-- index 31 -->
    <ScalarVariable name="mooring.line_length" valueReference="26" description="Mooring line length of the farm model the targets come from (the plant&apos;s parameter of the same name)" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="187" max="2454.4596627567544" start="920"/>
    </ScalarVariable>
    <!-- index 32 -->
    <ScalarVariable name="turbine[1].x" valueReference="1001" description="Measured platform x" causality="input" variability="continuous">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 33 -->
    <ScalarVariable name="turbine[1].y" valueReference="1002" description="Measured platform y" causality="input" variability="continuous">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 34 -->
    <ScalarVariable name="turbine[1].wind_speed" valueReference="1003" description="Incident wind speed at the rotor" causality="input" variability="continuous">
      <Real unit="m/s" min="0" max="80" start="14"/>
    </ScalarVariable>
    <!-- index 35 -->
    <ScalarVariable name="turbine[1].wind_direction" valueReference="1004" description="Nacelle wind direction from the x axis toward +y" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <!-- index 36 -->
    <ScalarVariable name="turbine[1].neutral_x" valueReference="1010" description="Neutral position x (centre of the anchor pattern) in the farm model" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 37 -->
    <ScalarVariable name="turbine[1].neutral_y" valueReference="1011" description="Neutral position y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 38 -->
    <ScalarVariable name="turbine[1].target_x" valueReference="1020" description="Target platform x for the turbine controller" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 39 -->
    <ScalarVariable name="turbine[1].target_y" valueReference="1021" description="Target platform y" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 40 -->
    <ScalarVariable name="turbine[1].power_target" valueReference="1022" description="Power target for the turbine controller: its capacity (objectives 0, 1) or its share of the demand (2)" causality="output" variability="discrete" initial="calculated">
      <Real unit="W" displayUnit="MW"/>
    </ScalarVariable>
    <!-- index 41 -->
    <ScalarVariable name="turbine[1].model_correction" valueReference="1024" description="The model correction of this rotor&apos;s winds now (1: none yet); renewed at each optimisation and once per trigger.window with the platforms at their targets" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 42 -->
    <ScalarVariable name="turbine[1].yaw_plan" valueReference="1023" description="The yaw the optimised layout was found with (the turbine controller chooses its own)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 43 -->
    <ScalarVariable name="turbine[2].x" valueReference="2001" description="Measured platform x" causality="input" variability="continuous">
      <Real unit="m" min="-1000000" max="1000000" start="882"/>
    </ScalarVariable>
    <!-- index 44 -->
    <ScalarVariable name="turbine[2].y" valueReference="2002" description="Measured platform y" causality="input" variability="continuous">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 45 -->
    <ScalarVariable name="turbine[2].wind_speed" valueReference="2003" description="Incident wind speed at the rotor" causality="input" variability="continuous">
      <Real unit="m/s" min="0" max="80" start="14"/>
    </ScalarVariable>
    <!-- index 46 -->
    <ScalarVariable name="turbine[2].wind_direction" valueReference="2004" description="Nacelle wind direction from the x axis toward +y" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <!-- index 47 -->
    <ScalarVariable name="turbine[2].neutral_x" valueReference="2010" description="Neutral position x (centre of the anchor pattern) in the farm model" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="882"/>
    </ScalarVariable>
    <!-- index 48 -->
    <ScalarVariable name="turbine[2].neutral_y" valueReference="2011" description="Neutral position y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 49 -->
    <ScalarVariable name="turbine[2].target_x" valueReference="2020" description="Target platform x for the turbine controller" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 50 -->
    <ScalarVariable name="turbine[2].target_y" valueReference="2021" description="Target platform y" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 51 -->
    <ScalarVariable name="turbine[2].power_target" valueReference="2022" description="Power target for the turbine controller: its capacity (objectives 0, 1) or its share of the demand (2)" causality="output" variability="discrete" initial="calculated">
      <Real unit="W" displayUnit="MW"/>
    </ScalarVariable>
    <!-- index 52 -->
    <ScalarVariable name="turbine[2].model_correction" valueReference="2024" description="The model correction of this rotor&apos;s winds now (1: none yet); renewed at each optimisation and once per trigger.window with the platforms at their targets" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 53 -->
    <ScalarVariable name="turbine[2].yaw_plan" valueReference="2023" description="The yaw the optimised layout was found with (the turbine controller chooses its own)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
    <!-- index 54 -->
    <ScalarVariable name="turbine[3].x" valueReference="3001" description="Measured platform x" causality="input" variability="continuous">
      <Real unit="m" min="-1000000" max="1000000" start="1764"/>
    </ScalarVariable>
    <!-- index 55 -->
    <ScalarVariable name="turbine[3].y" valueReference="3002" description="Measured platform y" causality="input" variability="continuous">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 56 -->
    <ScalarVariable name="turbine[3].wind_speed" valueReference="3003" description="Incident wind speed at the rotor" causality="input" variability="continuous">
      <Real unit="m/s" min="0" max="80" start="14"/>
    </ScalarVariable>
    <!-- index 57 -->
    <ScalarVariable name="turbine[3].wind_direction" valueReference="3004" description="Nacelle wind direction from the x axis toward +y" causality="input" variability="continuous">
      <Real unit="rad" displayUnit="deg" min="-3.141592653589793" max="3.141592653589793" start="0"/>
    </ScalarVariable>
    <!-- index 58 -->
    <ScalarVariable name="turbine[3].neutral_x" valueReference="3010" description="Neutral position x (centre of the anchor pattern) in the farm model" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="1764"/>
    </ScalarVariable>
    <!-- index 59 -->
    <ScalarVariable name="turbine[3].neutral_y" valueReference="3011" description="Neutral position y" causality="parameter" variability="fixed" initial="exact">
      <Real unit="m" min="-1000000" max="1000000" start="0"/>
    </ScalarVariable>
    <!-- index 60 -->
    <ScalarVariable name="turbine[3].target_x" valueReference="3020" description="Target platform x for the turbine controller" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 61 -->
    <ScalarVariable name="turbine[3].target_y" valueReference="3021" description="Target platform y" causality="output" variability="discrete" initial="calculated">
      <Real unit="m"/>
    </ScalarVariable>
    <!-- index 62 -->
    <ScalarVariable name="turbine[3].power_target" valueReference="3022" description="Power target for the turbine controller: its capacity (objectives 0, 1) or its share of the demand (2)" causality="output" variability="discrete" initial="calculated">
      <Real unit="W" displayUnit="MW"/>
    </ScalarVariable>
    <!-- index 63 -->
    <ScalarVariable name="turbine[3].model_correction" valueReference="3024" description="The model correction of this rotor&apos;s winds now (1: none yet); renewed at each optimisation and once per trigger.window with the platforms at their targets" causality="output" variability="discrete" initial="calculated">
      <Real unit="1"/>
    </ScalarVariable>
    <!-- index 64 -->
    <ScalarVariable name="turbine[3].yaw_plan" valueReference="3023" description="The yaw the optimised layout was found with (the turbine controller chooses its own)" causality="output" variability="discrete" initial="calculated">
      <Real unit="rad" displayUnit="deg"/>
    </ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
    </Outputs>
    <InitialUnknowns>
      <Unknown index="1"/>
      <Unknown index="2"/>
      <Unknown index="3"/>
      <Unknown index="4"/>
      <Unknown index="5"/>
      <Unknown index="6"/>
      <Unknown index="7"/>
      <Unknown index="8"/>
      <Unknown index="9"/>
      <Unknown index="10"/>
      <Unknown index="38"/>
      <Unknown index="39"/>
      <Unknown index="40"/>
      <Unknown index="41"/>
      <Unknown index="42"/>
      <Unknown index="49"/>
      <Unknown index="50"/>
      <Unknown index="51"/>
      <Unknown index="52"/>
      <Unknown index="53"/>
      <Unknown index="60"/>
      <Unknown index="61"/>
      <Unknown index="62"/>
      <Unknown index="63"/>
      <Unknown index="64"/>
    </InitialUnknowns>
  </ModelStructure>
</fmiModelDescription>
