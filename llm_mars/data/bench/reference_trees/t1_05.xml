<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><FunnyAction/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <AlwaysSuccess/>
  </BehaviorTree>
</root>
