<root BTCPP_format="4">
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
</root>
