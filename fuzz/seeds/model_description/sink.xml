<?xml version="1.0" encoding="UTF-8"?>
<fmiModelDescription fmiVersion="2.0" modelName="sink" guid="{shapes-0001}"
    description="The shapes binary described with inputs and a parameter only: an FMU with no outputs" generationTool="hand-written C">
  <CoSimulation modelIdentifier="shapes" canHandleVariableCommunicationStepSize="true"/>
  <ModelVariables>
    <ScalarVariable name="u" valueReference="0" causality="input" variability="continuous"><Real start="0"/></ScalarVariable>
    <ScalarVariable name="gain" valueReference="10" causality="parameter" variability="tunable" initial="exact"><Real start="1"/></ScalarVariable>
  </ModelVariables>
  <ModelStructure/>
</fmiModelDescription>
