<statemachine name="schema">
  <state type="move"><movement>free</movement></state>
  <state name="done" type="success"/>
</statemachine>
