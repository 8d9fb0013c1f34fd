<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="shapes" guid="{shapes-0001}"
    description="A hand-written C test FMU with every FMI 2.0 variable type" generationTool="hand-written C">
  <CoSimulation modelIdentifier="shapes" canHandleVariableCommunicationStepSize="true"/>
  <UnitDefinitions><Unit name="m/s"><BaseUnit m="1" s="-1"/></Unit></UnitDefinitions>
  <TypeDefinitions>
    <SimpleType name="Speed"><Real quantity="Velocity" unit="m/s" min="-100" max="100"/></SimpleType>
    <SimpleType name="Mode"><Enumeration><Item name="slow" value="1"/><Item name="fast" value="2"/></Enumeration></SimpleType>
  </TypeDefinitions>
  <DefaultExperiment startTime="0" stopTime="5" stepSize="1"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real declaredType="Speed" start="0"/></ScalarVariable>
    <ScalarVariable name="y" valueReference="1" causality="output" variability="continuous"><Real declaredType="Speed" min="-1e9" max="1e9"/></ScalarVariable>
    <ScalarVariable name="n" valueReference="2" causality="input" variability="discrete"><Integer start="0"/></ScalarVariable>
    <ScalarVariable name="count" valueReference="3" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="enable" valueReference="4" causality="input" variability="discrete"><Boolean start="false"/></ScalarVariable>
    <ScalarVariable name="odd" valueReference="5" causality="output" variability="discrete"><Boolean/></ScalarVariable>
    <ScalarVariable name="mode" valueReference="6" causality="parameter" variability="fixed" initial="exact"><Enumeration declaredType="Mode" start="1"/></ScalarVariable>
    <ScalarVariable name="tag" valueReference="7" causality="parameter" variability="fixed" initial="exact"><String start="t"/></ScalarVariable>
    <ScalarVariable name="label" valueReference="8" causality="output" variability="discrete"><String/></ScalarVariable>
    <ScalarVariable name="stop_at" valueReference="9" causality="parameter" variability="fixed" initial="exact"><Real start="1e300"/></ScalarVariable>
    <ScalarVariable name="gain" valueReference="10" causality="parameter" variability="tunable" initial="exact"><Real start="1" min="0" max="10"/></ScalarVariable>
    <ScalarVariable name="mode_out" valueReference="11" causality="output" variability="discrete"><Integer/></ScalarVariable>
    <ScalarVariable name="fail_at" valueReference="12" causality="parameter" variability="fixed" initial="exact"><Real start="1e300"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure>
    <Outputs>
      <Unknown index="2" dependencies="1 3 5"/>
      <Unknown index="4" dependencies=""/>
      <Unknown index="6" dependencies=""/>
      <Unknown index="9" dependencies=""/>
      <Unknown index="12" dependencies=""/>
    </Outputs>
  </ModelStructure>
</fmiModelDescription>
