<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <AlwaysSuccess/>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_brown_1"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_yellow_1"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_pink_1"/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
</root>
