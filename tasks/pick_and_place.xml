<!-- Pick and place (the paper's Fig. 14): approach, grasp, lift, transport, place, release,
     retreat. Every state has a timeout; losing the object while carrying it goes back to the
     approach and tries again (the grasp_lost recovery). -->
<statemachine name="pick_and_place" initial="approach">
  <environment>
    <surface>
      <position>0.2 0.55</position>
      <size>1.0 0.8</size>
      <height>0.0</height>
    </surface>
    <object name="box">
      <shape>box</shape>
      <size>0.05 0.05 0.10</size>
      <mass>0.15</mass>
      <position>0.2 0.6 0.05</position>
      <approach>0 0 -1</approach>
    </object>
  </environment>
  <state name="approach" type="move">
    <movement>free</movement>
    <hand_shape>open</hand_shape>
    <object>box</object>
    <distance>0.15</distance>
  </state>
  <state name="preshape_hand" type="move">
    <movement>guarded</movement>
    <hand_shape>cylindrical_preshape</hand_shape>
    <object>box</object>
    <velocity>0.1</velocity>
  </state>
  <state name="grasp_object" type="grasp">
    <hand_shape>cylindrical</hand_shape>
    <object>box</object>
    <grip_force>15</grip_force>
  </state>
  <state name="lift_object" type="transport">
    <movement>guarded</movement>
    <path>
      <position>0.2 0.6 0.25</position>
    </path>
    <velocity>0.15</velocity>
  </state>
  <state name="carry_object" type="transport">
    <movement>constrained</movement>
    <fixed_axes>x y</fixed_axes>
    <path>
      <position>0.05 0.55 0.25</position>
      <position>0.0 0.5 0.2</position>
    </path>
    <velocity>0.2</velocity>
    <acceleration>0.5</acceleration>
  </state>
  <state name="place_object" type="place">
    <movement>guarded</movement>
    <velocity>0.05</velocity>
    <force_threshold>4</force_threshold>
  </state>
  <state name="release_object" type="release">
    <hand_shape>open</hand_shape>
    <distance>0.08</distance>
  </state>
  <state name="retreat" type="move">
    <movement>free</movement>
    <path>
      <position>0.0 0.5 0.3</position>
    </path>
  </state>
  <state name="success_end" type="success"/>
  <state name="fail_end" type="failure"/>

  <transition origin="approach" destination="preshape_hand"><success/></transition>
  <transition origin="approach" destination="fail_end"><timeout duration="15"/></transition>
  <transition origin="preshape_hand" destination="grasp_object"><success/></transition>
  <transition origin="preshape_hand" destination="fail_end"><timeout duration="10"/></transition>
  <transition origin="grasp_object" destination="lift_object"><success/><grasp_stable/></transition>
  <transition origin="grasp_object" destination="fail_end"><grasp_lost/></transition>
  <transition origin="grasp_object" destination="fail_end"><timeout duration="15"/></transition>
  <transition origin="lift_object" destination="carry_object"><success/><grasp_stable/></transition>
  <transition origin="lift_object" destination="approach"><grasp_lost/></transition>
  <transition origin="lift_object" destination="fail_end"><timeout duration="10"/><grasp_stable/></transition>
  <transition origin="carry_object" destination="place_object"><success/><grasp_stable/></transition>
  <transition origin="carry_object" destination="approach"><grasp_lost/></transition>
  <transition origin="carry_object" destination="fail_end"><timeout duration="15"/><grasp_stable/></transition>
  <transition origin="place_object" destination="release_object"><success/></transition>
  <transition origin="place_object" destination="fail_end"><timeout duration="10"/></transition>
  <transition origin="release_object" destination="retreat"><success/></transition>
  <transition origin="release_object" destination="fail_end"><timeout duration="10"/></transition>
  <transition origin="retreat" destination="success_end"><success/></transition>
  <transition origin="retreat" destination="fail_end"><timeout duration="10"/></transition>
</statemachine>
