<statemachine>
  <state name="approach" type="move">
    <movement>free</movement>
    <hand_shape>open</hand_shape>
  </state>
  <state name="preshape_hand" type="move">
    <movement>guarded</movement>
    <hand_shape>pinch_grasp_preshape</hand_shape>
  </state>
  <state name="grasp_object" type="grasp">
    <movement>guarded</movement>
    <hand_shape>pinch_grasp</hand_shape>
  </state>
  <state name="lift_object" type="transport">
    <movement>guarded</movement>
    <hand_shape>pinch_grasp</hand_shape>
    <path>
      <position>0.2 0.6 0.25</position>
    </path>
  </state>
  <state name="success_end" type="success">
  </state>
  <state name="fail_end" type="failure">
  </state>
  <transition origin="approach" destination="preshape_hand">
    <success/>
  </transition>
  <transition origin="preshape_hand" destination="grasp_object">
    <success/>
  </transition>
  <transition origin="grasp_object" destination="lift_object">
    <success/>
    <grasp_stable/>
  </transition>
  <transition origin="lift_object" destination="fail_end">
    <grasp_lost/>
  </transition>
  <transition origin="lift_object" destination="success_end">
    <success/>
    <grasp_stable/>
  </transition>
</statemachine>
