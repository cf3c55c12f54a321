<root BTCPP_format="4">
  <BehaviorTree ID="black_samurai">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_brown_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_yellow_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><TakeStack stack="stack_pink_3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><Restack/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><PlaceCake plate="plate_2"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><CollectCherries support="support_south" count="3"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><PlaceCake plate="plate_1"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><DropCherry plate="plate_1"/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
  <BehaviorTree ID="orange_shogun">
    <Sequence>
      <RetryUntilSuccessful num_attempts="3"><CollectCherries support="support_blue"/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><FillBasket/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><FunnyAction/></RetryUntilSuccessful>
      <RetryUntilSuccessful num_attempts="3"><ReturnHome/></RetryUntilSuccessful>
    </Sequence>
  </BehaviorTree>
</root>
