<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><CollectCherries support="support_north" count="5"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><CollectCherries support="support_south" count="5"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><FillBasket/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><FunnyAction/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><ReturnHome/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <AlwaysSuccess/>
  </BehaviorTree>
</root>
