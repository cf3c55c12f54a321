<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <AlwaysSuccess/>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_yellow_2"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_pink_2"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_brown_2"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><Restack/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><PlaceCake plate="plate_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><GoTo place="center"/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
</root>
