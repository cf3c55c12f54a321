<!-- Two-robot strategy: each robot builds three legendary cakes on its own side, puts a cherry on each,
     black_samurai baskets the rest, orange_shogun builds three more from the stacks on the far side for
     our plate 2. Work stops with 15 s (18 s) left; both do the funny action and park in the home zone:
     black_samurai by the basket, orange_shogun (which waits until 14 s are left, out of the way) beside
     it, 0.48 m apart. black_samurai announces its estimate. -->
<root BTCPP_format="4" main_tree_to_execute="black_samurai">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <ReactiveFallback>
        <Inverter>
          <TimeLeft seconds="15"/>
        </Inverter>
        <ForceSuccess>
          <Sequence>
            <SubTree ID="legendary_cakes" first="stack_pink_3" second="stack_yellow_3" third="stack_brown_3" plate="plate_3"/>
            <SubTree ID="cherries_on_cakes" support="support_blue" count="10" plate="plate_3"/>
          </Sequence>
        </ForceSuccess>
      </ReactiveFallback>
      <ForceSuccess>
        <FunnyAction/>
      </ForceSuccess>
      <ForceSuccess>
        <RetryUntilSuccessful num_attempts="3">
          <GoToPoint x="0.18" y="2.82" yaw="0.0"/>
        </RetryUntilSuccessful>
      </ForceSuccess>
      <AnnounceScore/>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <ReactiveFallback>
        <Inverter>
          <TimeLeft seconds="18"/>
        </Inverter>
        <ForceSuccess>
          <Sequence>
            <SubTree ID="legendary_cakes" first="stack_yellow_1" second="stack_pink_1" third="stack_brown_1" plate="plate_1"/>
            <SubTree ID="cherries_on_cakes" support="support_south" count="3" plate="plate_1"/>
            <SubTree ID="legendary_cakes" first="stack_pink_2" second="stack_yellow_2" third="stack_brown_2" plate="plate_2"/>
          </Sequence>
        </ForceSuccess>
      </ReactiveFallback>
      <ForceSuccess>
        <FunnyAction/>
      </ForceSuccess>
      <ReactiveFallback>
        <Inverter>
          <TimeLeft seconds="14"/>
        </Inverter>
        <Wait seconds="100"/>
      </ReactiveFallback>
      <ForceSuccess>
        <RetryUntilSuccessful num_attempts="3">
          <GoToPoint x="0.52" y="2.48" yaw="0.0"/>
        </RetryUntilSuccessful>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="legendary_cakes">
    <Sequence>
      <ForceSuccess>
        <RetryUntilSuccessful num_attempts="2">
          <TakeStack stack="{first}"/>
        </RetryUntilSuccessful>
      </ForceSuccess>
      <ForceSuccess>
        <RetryUntilSuccessful num_attempts="2">
          <TakeStack stack="{second}"/>
        </RetryUntilSuccessful>
      </ForceSuccess>
      <ForceSuccess>
        <RetryUntilSuccessful num_attempts="2">
          <TakeStack stack="{third}"/>
        </RetryUntilSuccessful>
      </ForceSuccess>
      <ForceSuccess>
        <Sequence>
          <HoldingLayers min="3"/>
          <ForceSuccess>
            <RetryUntilSuccessful num_attempts="2">
              <Restack/>
            </RetryUntilSuccessful>
          </ForceSuccess>
        </Sequence>
      </ForceSuccess>
      <ForceSuccess>
        <Repeat num_cycles="4">
          <Sequence>
            <HoldingLayers min="1"/>
            <ForceSuccess>
              <PlaceCake plate="{plate}"/>
            </ForceSuccess>
          </Sequence>
        </Repeat>
      </ForceSuccess>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="cherries_on_cakes">
    <Sequence>
      <ForceSuccess>
        <RetryUntilSuccessful num_attempts="2">
          <CollectCherries support="{support}" count="{count}"/>
        </RetryUntilSuccessful>
      </ForceSuccess>
      <ForceSuccess>
        <Repeat num_cycles="3">
          <Sequence>
            <HoldingCherries min="1"/>
            <ForceSuccess>
              <DropCherry plate="{plate}"/>
            </ForceSuccess>
          </Sequence>
        </Repeat>
      </ForceSuccess>
      <ForceSuccess>
        <Sequence>
          <HoldingCherries min="1"/>
          <ForceSuccess>
            <RetryUntilSuccessful num_attempts="2">
              <FillBasket/>
            </RetryUntilSuccessful>
          </ForceSuccess>
        </Sequence>
      </ForceSuccess>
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
      <input_port name="from_plate" type="std::string"/>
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
