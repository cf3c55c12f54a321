<root BTCPP_format="4" main_tree_to_execute="black_samurai">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><Wait seconds="2"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><GoTo place="center"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><ReturnHome/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><GoTo place="wp_1"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><GoTo place="wp_2"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><FunnyAction/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <TreeNodesModel>
    <Action ID="AnnounceScore">
      <input_port name="estimate" type="int" default="-1">-1: the robot's own estimate</input_port>
      <MetadataFields><Metadata description="Announce a score estimate."/></MetadataFields>
    </Action>
    <Action ID="CollectCherries">
      <input_port name="support" type="std::string"/>
      <input_port name="count" type="int" default="10"/>
      <MetadataFields><Metadata description="Drive to a cherry support and suck up cherries into the collector."/></MetadataFields>
    </Action>
    <Action ID="DropCherry">
      <input_port name="plate" type="std::string">a plate, e.g. plate_2</input_port>
      <MetadataFields><Metadata description="Drive to a plate and drop one cherry on the cake there."/></MetadataFields>
    </Action>
    <Condition ID="ElementAvailable">
      <input_port name="element" type="std::string"/>
      <MetadataFields><Metadata description="SUCCESS when the stack or support still has elements and no teammate claimed it."/></MetadataFields>
    </Condition>
    <Action ID="FillBasket">
      <input_port name="count" type="int" default="0">0: all held cherries</input_port>
      <MetadataFields><Metadata description="Drive to our basket and put cherries in it."/></MetadataFields>
    </Action>
    <Action ID="FunnyAction">
      <MetadataFields><Metadata description="Put on the disguise (end-of-match funny action)."/></MetadataFields>
    </Action>
    <Action ID="GoTo">
      <input_port name="place" type="std::string">a named place</input_port>
      <MetadataFields><Metadata description="Drive to a named place of the field."/></MetadataFields>
    </Action>
    <Action ID="GoToPoint">
      <input_port name="x" type="double">[m] across the 2 m side</input_port>
      <input_port name="y" type="double">[m] along the 3 m side</input_port>
      <input_port name="yaw" type="double" default="0.0">[rad]</input_port>
      <MetadataFields><Metadata description="Drive to field coordinates."/></MetadataFields>
    </Action>
    <Condition ID="HoldingCherries">
      <input_port name="min" type="int" default="1"/>
      <MetadataFields><Metadata description="SUCCESS when the collector holds at least min cherries."/></MetadataFields>
    </Condition>
    <Condition ID="HoldingLayers">
      <input_port name="min" type="int" default="1"/>
      <MetadataFields><Metadata description="SUCCESS when the grippers hold at least min layers."/></MetadataFields>
    </Condition>
    <Action ID="PlaceCake">
      <input_port name="plate" type="std::string">a plate, e.g. plate_2</input_port>
      <input_port name="recipe" type="std::string" default="">the held cake to put down: its colours from the bottom, e.g. brown;pink</input_port>
      <MetadataFields><Metadata description="Drive to a plate and put down the best held cake (or the one of a recipe)."/></MetadataFields>
    </Action>
    <Condition ID="PlateFree">
      <input_port name="plate" type="std::string">a plate, e.g. plate_2</input_port>
      <MetadataFields><Metadata description="SUCCESS when no cake stands on the plate."/></MetadataFields>
    </Condition>
    <Action ID="Restack">
      <input_port name="recipe" type="std::string" default="">colours from the bottom, e.g. brown;pink (empty: legendary, brown;yellow;pink)</input_port>
      <MetadataFields><Metadata description="Re-stack the held layers into cakes of a recipe (legendary unless told)."/></MetadataFields>
    </Action>
    <Action ID="ReturnHome">
      <MetadataFields><Metadata description="Drive into our home zone."/></MetadataFields>
    </Action>
    <Action ID="StealCake">
      <input_port name="from_plate" type="std::string">any: the nearest of their plates where the camera sees a cake</input_port>
      <input_port name="to_plate" type="std::string"/>
      <MetadataFields><Metadata description="Take a cake from an opponent's plate and put it on one of ours."/></MetadataFields>
    </Action>
    <Action ID="TakeLayers">
      <input_port name="color" type="std::string"/>
      <MetadataFields><Metadata description="Take the nearest available stack of a colour."/></MetadataFields>
    </Action>
    <Action ID="TakeStack">
      <input_port name="stack" type="std::string">e.g. stack_brown_1</input_port>
      <MetadataFields><Metadata description="Drive to a cake stack and grip its layers with a free gripper."/></MetadataFields>
    </Action>
    <Condition ID="TimeLeft">
      <input_port name="seconds" type="double"/>
      <MetadataFields><Metadata description="SUCCESS while at least that much match time is left."/></MetadataFields>
    </Condition>
    <Action ID="Wait">
      <input_port name="seconds" type="double"/>
      <MetadataFields><Metadata description="Wait in place."/></MetadataFields>
    </Action>
  </TreeNodesModel>
</root>
