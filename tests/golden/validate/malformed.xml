<statemachine>
  <state name="approach" type="move">
    <movement>free</movement>
  </stat>
</statemachine>
