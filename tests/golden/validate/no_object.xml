<statemachine name="no_object">
  <state name="approach" type="move"><movement>free</movement><distance>0.1</distance></state>
  <state name="done" type="success"/>
  <state name="failed" type="failure"/>
  <transition origin="approach" destination="done"><success/></transition>
  <transition origin="approach" destination="failed"><timeout duration="10"/></transition>
</statemachine>
