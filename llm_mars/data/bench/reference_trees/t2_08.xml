<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <AlwaysSuccess/>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><StealCake from_plate="opponent_plate_4" to_plate="plate_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><AnnounceScore/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
</root>
