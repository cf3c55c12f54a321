<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <AlwaysSuccess/>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><StealCake from_plate="opponent_plate_2" to_plate="plate_1"/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
</root>
