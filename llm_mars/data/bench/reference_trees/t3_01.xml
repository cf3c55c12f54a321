<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_brown_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_yellow_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_pink_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><CollectCherries support="support_north" count="4"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><Restack/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><PlaceCake plate="plate_4"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><DropCherry plate="plate_4"/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><AnnounceScore/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
</root>
