<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><StealCake from_plate="opponent_plate_2" to_plate="plate_1"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><AnnounceScore/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><StealCake from_plate="opponent_plate_4" to_plate="plate_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><CollectCherries support="support_blue" count="4"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><DropCherry plate="plate_3"/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
</root>
