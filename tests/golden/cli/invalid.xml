<statemachine initial="approach">
  <state name="approach" type="move">
    <movement>free</movement>
    <path><position>0.2 0.6 0.3</position></path>
  </state>
  <state name="grab_it" type="grab">
    <hand_shape>pinch_grasp</hand_shape>
  </state>
  <state name="approach" type="move">
    <movement>guarded</movement>
    <path><position>0.2 0.6 0.2</position></path>
  </state>
  <state name="lift" type="transport">
    <movement>guarded</movement>
    <path><position>0.2 0.6 0.3</position></path>
  </state>
  <state name="orphan" type="move">
    <movement>free</movement>
    <path><position>0.1 0.5 0.3</position></path>
  </state>
  <state name="stuck" type="release"/>
  <state name="done" type="success"/>
  <state name="failed" type="failure"/>
  <transition origin="approach" destination="grab_it"><success/></transition>
  <transition origin="approach" destination="failed"><timeout duration="5"/></transition>
  <transition origin="grab_it" destination="lift"><success/><grasp_stable/></transition>
  <transition origin="grab_it" destination="stuck"><success/></transition>
  <transition origin="grab_it" destination="failed"><timeout duration="5"/></transition>
  <transition origin="lift" destination="done"><sucess/></transition>
  <transition origin="lift" destination="fail"><timeout duration="5"/></transition>
  <transition origin="done" destination="failed"><success/></transition>
  <transition origin="orphan" destination="lift"><success/></transition>
</statemachine>
