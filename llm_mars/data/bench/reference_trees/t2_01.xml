<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_yellow_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><GoTo place="wp_3"/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <AlwaysSuccess/>
  </BehaviorTree>
</root>
